// puppetry viewer — the demo preview: loads the material the repository ships (data/demo/:
// demo.asf + clips through the ASF/AMC adapter and INDEX.tsv, performer.jsonl through the
// recording adapter, performer.tsv ground truth) and drives the character from the *ground
// truth* timeline (no recogniser): MC plays the segment's clip with root motion, HC plays it and
// retargets the performer's parts onto it, DM retargets the whole performer (paper Sect. 3).
// It exercises the viewer end to end until the real puppet (examples/puppet/) drives it.
#pragma once

#include "figures.hpp"
#include "viewer_html.hpp"

#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>
#include <adapters/recording/recording.hpp>

#include <puppetry/control/retarget.hpp>
#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/clip.hpp>
#include <puppetry/core/joint_map.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace puppetry {
namespace viewer {

/// Everything in data/demo/, loaded.
struct DemoMaterial {
  std::filesystem::path dir;
  std::vector<asf::IndexRow> index;
  std::vector<Clip> clips;   ///< one per index row
  Skeleton skeleton;         ///< the character (demo.asf)
  recording::Recording performer;
  std::vector<TruthSegment> truth;
};

inline DemoMaterial load_demo_material(const std::filesystem::path& dir) {
  DemoMaterial m;
  m.dir = dir;
  m.index = asf::read_clip_index((dir / "INDEX.tsv").string());
  asf::ClipLoader loader;
  for (const auto& row : m.index) m.clips.push_back(loader.load(row));
  if (m.clips.empty()) throw Error((dir / "INDEX.tsv").string() + ": no clips");
  m.skeleton = m.clips[0].skeleton;
  m.performer = recording::read_recording((dir / "performer.jsonl").string());
  m.truth = read_truth((dir / "performer.tsv").string());
  return m;
}

namespace detail {
/// Heading (radians about +Y) of a root rotation's forward (+Z) axis.
inline double heading_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d z = q * Eigen::Vector3d::UnitZ();
  return std::atan2(z.x(), z.z());
}
/// A 2D rigid frame on the floor: yaw and horizontal position.
struct Floor2 {
  double yaw = 0;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  ///< y = 0
  Eigen::Quaterniond q() const { return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY())); }
  Floor2 operator*(const Floor2& b) const {
    Floor2 r;
    r.yaw = yaw + b.yaw;
    r.pos = pos + q() * b.pos;
    return r;
  }
  Floor2 inverse() const {
    Floor2 r;
    r.yaw = -yaw;
    r.pos = -(r.q() * pos);
    return r;
  }
};
inline Floor2 reference_of(const Pose& p) {
  Floor2 f;
  f.yaw = heading_of(p.local[0]);
  f.pos = Eigen::Vector3d(p.root.x(), 0, p.root.z());
  return f;
}
}  // namespace detail

/// Builds the preview: the character follows the ground truth timeline. `frame_step` > 1 keeps
/// every n-th performer frame (smaller pages).
inline ViewerData preview_viewer_data(const DemoMaterial& m, int frame_step = 1) {
  using detail::Floor2;
  ViewerData d;
  d.title = "puppetry demo";
  d.subtitle = "preview: character driven by the ground-truth timeline (data/demo/performer.tsv)";
  d.labels_name = "ground truth";
  d.body_parts = body_part_names();
  const Skeleton& s = m.skeleton;
  std::map<std::string, std::vector<int>> clips_of;
  for (std::size_t i = 0; i < m.index.size(); ++i) clips_of[m.index[i].cls].push_back(static_cast<int>(i));

  Retargeter rt(s, cmu_retarget_rig(s));
  const auto& frames = m.performer.frames;
  if (frames.empty()) throw Error("performer recording has no frames");
  const int calib = std::min<int>(static_cast<int>(frames.size()), static_cast<int>(1.5 * m.performer.header.rate));
  rt.calibrate(frames.data(), calib);

  std::vector<TrackerFrame> kept;
  d.character = character_figure_layout(s, "character (demo.asf)");
  Floor2 world;              // clip space -> world for the current segment / loop
  int seg = -1, clip = -1, loop = -1;
  std::map<std::string, int> uses;
  Floor2 here;               // the character's current floor frame
  Pose out(s.size()), base = Pose::rest(s), fade_from = Pose::rest(s);
  double fade_t0 = -1e9;
  const double fade = 0.3;
  std::vector<double> weights(static_cast<std::size_t>(s.size()), 0.0);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const TrackerFrame& f = frames[k];
    rt.update(f);
    int si = 0;
    while (si + 1 < static_cast<int>(m.truth.size()) && f.time >= m.truth[si].t1) ++si;
    const TruthSegment& ts = m.truth[si];
    if (si != seg) {
      seg = si;
      fade_from = out;
      fade_t0 = f.time;
      clip = -1;
      if (ts.mode != "DM") {
        auto it = clips_of.find(ts.motion);
        if (it == clips_of.end()) throw Error("performer.tsv: no clip of motion '" + ts.motion + "' in INDEX.tsv");
        clip = it->second[uses[ts.motion]++ % it->second.size()];
        loop = 0;
        world = here * detail::reference_of(m.clips[clip].frames[0]).inverse();
      }
    }
    const double tau = f.time - ts.t0;
    if (clip >= 0) {
      const Clip& c = m.clips[clip];
      const bool one_shot = ts.motion.rfind("jump", 0) == 0 || ts.motion == "idle";
      double local = tau;
      if (!one_shot && c.duration() > 0) {
        const int l = static_cast<int>(std::floor(tau / c.duration()));
        while (loop < l) {  // re-anchor: the next loop starts where this one ended
          world = world * detail::reference_of(c.frames.back()) * detail::reference_of(c.frames.front()).inverse();
          ++loop;
        }
        local = tau - l * c.duration();
      } else if (ts.motion == "idle" && c.duration() > 0) {
        // Idle: ping-pong through the clip (keeps it continuous).
        const double u = std::fmod(tau, 2 * c.duration());
        local = u <= c.duration() ? u : 2 * c.duration() - u;
      }
      c.sample(local, base, false);
      const Floor2 ref = detail::reference_of(base);
      const Floor2 w = world * ref;
      base.local[0] = (world.q() * base.local[0]).normalized();
      base.root = Eigen::Vector3d(w.pos.x(), base.root.y(), w.pos.z());
      here = w;
      if (ts.mode == "HC") {
        const BodyPartMask parts = parts_of(ts.user_parts);
        for (int j = 0; j < s.size(); ++j) {
          const int p = cmu_body_part(s.names[j]);
          weights[j] = (p >= 0 && (parts & (1u << p))) ? 1.0 : 0.0;
        }
        rt.solve(base, weights.data(), out, here.pos, here.q());
      } else {
        out = base;
      }
    } else {
      // DM: the whole performer, where the character stands.
      rt.solve(base, nullptr, out, here.pos, here.q());
    }
    if (f.time - fade_t0 < fade && fade_from.size() == out.size()) {
      const double w = (f.time - fade_t0) / fade;
      for (int j = 0; j < s.size(); ++j) out.local[j] = fade_from.local[j].slerp(w, out.local[j]).normalized();
      out.root = (1 - w) * fade_from.root + w * out.root;
    }
    if (k % static_cast<std::size_t>(std::max(1, frame_step)) != 0) continue;
    d.times.push_back(f.time);
    kept.push_back(f);
    add_character_frame(d.character, s, out);
    d.labels.push_back({ts.mode, ts.motion, ts.user_parts});
  }
  d.performer = tracker_figure(kept, "performer (performer.jsonl)");
  return d;
}

}  // namespace viewer
}  // namespace puppetry

namespace puppetry {
namespace viewer {

/// A page showing one clip `loops` times (left: in place, right: with its root motion).
inline ViewerData clip_viewer_data(const Clip& c, const std::string& motion, int loops = 3) {
  ViewerData d;
  d.title = "puppetry clip " + c.name;
  d.subtitle = motion + ", " + std::to_string(c.frame_count()) + " frames at " + std::to_string(static_cast<int>(c.fps)) + " fps";
  d.labels_name = "clip";
  d.body_parts = body_part_names();
  d.performer = character_figure_layout(c.skeleton, "in place");
  d.performer.follow = false;
  d.performer.color = "#2f7fd8";
  d.character = character_figure_layout(c.skeleton, "with root motion");
  const double dt = 1.0 / 60;
  const double dur = std::max(c.duration(), dt);
  Pose p(c.skeleton.size());
  detail::Floor2 world;
  int loop = 0;
  for (double t = 0; t <= dur * loops + 1e-9; t += dt) {
    const int l = std::min(loops - 1, static_cast<int>(std::floor(t / dur)));
    while (loop < l) {
      world = world * detail::reference_of(c.frames.back()) * detail::reference_of(c.frames.front()).inverse();
      ++loop;
    }
    c.sample(t - l * dur, p, false);
    Pose in_place = p;
    in_place.root.x() = 0;
    in_place.root.z() = 0;
    add_character_frame(d.performer, c.skeleton, in_place);
    const detail::Floor2 w = world * detail::reference_of(p);
    p.local[0] = (world.q() * p.local[0]).normalized();
    p.root = Eigen::Vector3d(w.pos.x(), p.root.y(), w.pos.z());
    add_character_frame(d.character, c.skeleton, p);
    d.times.push_back(t);
    d.labels.push_back({"MC", motion, "-"});
  }
  return d;
}

}  // namespace viewer
}  // namespace puppetry
