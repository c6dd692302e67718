// Test support: jitter and lag of the tracker filter on real UTKinect frames.
#pragma once

#include <adapters/datasets/datasets.hpp>
#include <puppetry/input/tracker_filter.hpp>

#include <cmath>
#include <vector>

namespace filter_metrics {

/// Frames of a UTKinect file mapped onto the 15 tracker joints, with ids.
struct Track {
  std::vector<puppetry::TrackerFrame> frames;
  std::vector<int> ids;
};

inline Track tracker15(const puppetry::datasets::DatasetFrames& d) {
  Track t;
  const auto m = puppetry::kinect_v1_map();
  puppetry::TrackerFrame f;
  for (std::size_t k = 0; k < d.size(); ++k) {
    m.apply(d.frames[k], f);
    t.frames.push_back(f);
    t.ids.push_back(d.frame_ids[k]);
  }
  return t;
}

inline std::vector<puppetry::TrackerFrame> filtered(const std::vector<puppetry::TrackerFrame>& in,
                                                    const puppetry::OneEuroParams& p) {
  puppetry::TrackerFilter f(p);
  std::vector<puppetry::TrackerFrame> out = in;
  for (auto& fr : out) f.apply(fr);
  return out;
}

/// Standing frames: outside every labelled range of the file and with the torso within `radius`
/// of its mean over the frames within +-0.5 s (the performer stands still).
inline std::vector<bool> standing(const Track& t, const std::vector<std::pair<int, int>>& labelled, double radius = 0.03) {
  std::vector<bool> st(t.frames.size(), false);
  for (std::size_t k = 0; k < t.frames.size(); ++k) {
    bool in = false;
    for (const auto& r : labelled) in |= t.ids[k] >= r.first && t.ids[k] <= r.second;
    if (in) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t i = 0; i < t.frames.size(); ++i)
      if (std::abs(t.frames[i].time - t.frames[k].time) <= 0.5) mean += t.frames[i].position[puppetry::kTorso], ++n;
    mean /= n;
    bool still = n >= 3;
    for (std::size_t i = 0; i < t.frames.size() && still; ++i)
      if (std::abs(t.frames[i].time - t.frames[k].time) <= 0.5)
        still = (t.frames[i].position[puppetry::kTorso] - mean).norm() < radius;
    st[k] = still;
  }
  return st;
}

/// Sum of squared second differences (p[k+1] - 2 p[k] + p[k-1], the high-frequency part) over
/// consecutive standing frames at most 0.5 s apart, and the count.
inline void jerk_standing(const std::vector<bool>& st, const std::vector<puppetry::TrackerFrame>& v, double& sum,
                          long& n, unsigned mask = ~0u) {
  for (std::size_t k = 1; k + 1 < v.size(); ++k) {
    if (!st[k - 1] || !st[k] || !st[k + 1] || v[k + 1].time - v[k - 1].time > 0.5) continue;
    for (int j = 0; j < v[k].joint_count; ++j) {
      if (!(mask & (1u << j))) continue;
      sum += (v[k + 1].position[j] - 2.0 * v[k].position[j] + v[k - 1].position[j]).squaredNorm();
      ++n;
    }
  }
}

/// Raw joint j position at time t by linear interpolation.
inline Eigen::Vector3d at(const std::vector<puppetry::TrackerFrame>& raw, int j, double t) {
  if (t <= raw.front().time) return raw.front().position[j];
  for (std::size_t k = 1; k < raw.size(); ++k)
    if (raw[k].time >= t) {
      const double w = (t - raw[k - 1].time) / (raw[k].time - raw[k - 1].time);
      return (1 - w) * raw[k - 1].position[j] + w * raw[k].position[j];
    }
  return raw.back().position[j];
}

/// The delay (s, 0..0.3) that best aligns the filtered trajectory with the raw one over frames with
/// ids in [first, last] (torso, hips, neck, head: the body's travel).
inline double lag(const Track& t, const std::vector<puppetry::TrackerFrame>& filt, int first, int last) {
  const int joints[] = {puppetry::kTorso, puppetry::kLeftHip, puppetry::kRightHip, puppetry::kNeck, puppetry::kHead};
  double best = 0, best_err = 1e300;
  for (int ms = 0; ms <= 300; ++ms) {
    const double tau = ms / 1000.0;
    double e = 0;
    for (std::size_t k = 0; k < filt.size(); ++k) {
      if (t.ids[k] < first || t.ids[k] > last) continue;
      for (int j : joints) e += (filt[k].position[j] - at(t.frames, j, filt[k].time - tau)).squaredNorm();
    }
    if (e < best_err) best_err = e, best = tau;
  }
  return best;
}

}  // namespace filter_metrics
