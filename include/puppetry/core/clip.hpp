// puppetry — Clip: a database motion (paper Sect. 4.1 "motion sequences s_i"), frames at a rate,
// sampled at any time with slerp, looped, and resampled to the tracker rate (DESIGN.md item 1).
#pragma once

#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace puppetry {

/// A motion clip on one skeleton. Frame k is at time k / fps; the clip lasts (frames-1)/fps.
struct Clip {
  std::string name;       ///< e.g. "16_15"
  Skeleton skeleton;      ///< the skeleton the frames are posed on
  double fps = 30.0;      ///< frames per second
  std::vector<Pose> frames;

  int frame_count() const { return static_cast<int>(frames.size()); }
  double duration() const { return frames.size() < 2 ? 0.0 : (frames.size() - 1) / fps; }

  /// Samples the pose at time t (seconds) into `out` (which must already hold skeleton.size()
  /// rotations; no allocation). With loop, t wraps around the duration (the last frame and the
  /// first are treated as consecutive, one frame period apart); else t is clamped.
  void sample(double t, Pose& out, bool loop = false) const {
    const int n = frame_count();
    if (n == 0) throw Error("Clip::sample: clip '" + name + "' has no frames");
    if (out.size() != skeleton.size()) out.local.resize(static_cast<std::size_t>(skeleton.size()));
    if (!std::isfinite(t)) t = 0.0;
    double f = t * fps;
    int a, b;
    double w;
    if (loop && n > 1) {
      const double period = static_cast<double>(n);  // n frames, wrap n-1 -> 0 takes one period
      f = std::fmod(f, period);
      if (f < 0) f += period;
      a = static_cast<int>(std::floor(f));
      if (a >= n) a = n - 1;
      w = f - a;
      b = (a + 1) % n;
    } else {
      f = std::clamp(f, 0.0, static_cast<double>(n - 1));
      a = static_cast<int>(std::floor(f));
      if (a >= n - 1) { a = n - 1; b = a; w = 0.0; }
      else { b = a + 1; w = f - a; }
    }
    const Pose& A = frames[a];
    const Pose& B = frames[b];
    if (loop && b == 0 && a == n - 1) {
      // Wrapping: keep the root continuous by carrying the last frame's step forward.
      const Eigen::Vector3d step = A.root - frames[std::max(0, n - 2)].root;
      out.root = A.root + w * step;
    } else {
      out.root = (1.0 - w) * A.root + w * B.root;
    }
    for (int j = 0; j < skeleton.size(); ++j) out.local[j] = A.local[j].slerp(w, B.local[j]);
  }

  /// Pose at time t (allocates).
  Pose at(double t, bool loop = false) const {
    Pose p(skeleton.size());
    sample(t, p, loop);
    return p;
  }

  /// A copy of this clip resampled to `new_fps` (e.g. CMU's 120 Hz to a tracker's 30 Hz) by
  /// slerp/lerp between the original frames; the duration is kept (frames = floor(d*fps)+1).
  Clip resampled(double new_fps) const {
    if (!(new_fps > 0) || !std::isfinite(new_fps))
      throw Error("Clip::resampled: invalid rate " + std::to_string(new_fps) + " for clip '" + name + "'");
    Clip c;
    c.name = name;
    c.skeleton = skeleton;
    c.fps = new_fps;
    const int n = static_cast<int>(std::floor(duration() * new_fps + 1e-9)) + 1;
    c.frames.reserve(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) c.frames.push_back(at(k / new_fps));
    return c;
  }

  /// Checks frames against the skeleton; throws puppetry::Error naming clip and frame.
  void validate() const {
    skeleton.validate();
    if (!(fps > 0) || !std::isfinite(fps)) throw Error("clip '" + name + "': invalid frame rate");
    for (int k = 0; k < frame_count(); ++k) {
      if (frames[k].size() != skeleton.size())
        throw Error("clip '" + name + "' frame " + std::to_string(k + 1) + ": " +
                    std::to_string(frames[k].size()) + " rotations for " +
                    std::to_string(skeleton.size()) + " joints");
      if (!frames[k].valid())
        throw Error("clip '" + name + "' frame " + std::to_string(k + 1) + ": non-finite or non-unit value");
    }
  }
};

}  // namespace puppetry
