// puppetry viewer — the demo preview: loads the material the repository ships (data/demo/:
// demo.asf + clips through the ASF/AMC adapter and INDEX.tsv, performer.jsonl through the
// recording adapter, performer.tsv ground truth) and drives the character from the *ground
// truth* timeline (no recogniser): MC plays the segment's clip with root motion, HC plays it and
// retargets the performer's parts onto it, DM retargets the whole performer (paper Sect. 3).
// It exercises the viewer end to end until the real puppet (examples/puppet/) drives it.
#pragma once

#include "viewer_html.hpp"

#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>
#include <adapters/recording/recording.hpp>

#include <puppetry/body_parts.hpp>
#include <puppetry/clip.hpp>
#include <puppetry/joint_map.hpp>
#include <puppetry/retarget.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace puppetry {
namespace viewer {

/// One row of performer.tsv.
struct TruthSegment {
  double t0 = 0, t1 = 0;
  std::string mode, motion, user_parts, note;
};

/// Reads performer.tsv (columns t0, t1, mode, motion, user_parts[, note]); throws puppetry::Error
/// naming the file and line.
inline std::vector<TruthSegment> read_truth(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(path + ": cannot open");
  std::vector<TruthSegment> v;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1 || line.empty()) continue;
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) c.push_back(cell);
    if (c.size() < 5) throw Error(path + ":" + std::to_string(n) + ": expected t0, t1, mode, motion, user_parts");
    TruthSegment s;
    try {
      s.t0 = std::stod(c[0]);
      s.t1 = std::stod(c[1]);
    } catch (const std::exception&) {
      throw Error(path + ":" + std::to_string(n) + ": t0 / t1 are not numbers");
    }
    s.mode = c[2];
    s.motion = c[3];
    s.user_parts = c[4];
    if (c.size() > 5) s.note = c[5];
    if (s.mode != "DM" && s.mode != "MC" && s.mode != "HC") throw Error(path + ":" + std::to_string(n) + ": mode '" + s.mode + "'");
    v.push_back(s);
  }
  return v;
}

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

/// Body part of a CMU bone for drawing and blending (the bone drawn from its parent to it).
inline int cmu_body_part(const std::string& n) {
  if (n == "upperneck" || n == "head") return kBodyHead;
  if (n == "root" || n == "lowerback" || n == "upperback" || n == "thorax" || n == "lowerneck") return kBodyTorso;
  const bool l = n[0] == 'l', r = n[0] == 'r';
  const std::string b = (l || r) ? n.substr(1) : n;
  if (b == "clavicle" || b == "humerus" || b == "radius" || b == "wrist" || b == "hand" || b == "fingers" || b == "thumb")
    return l ? kBodyLeftArm : kBodyRightArm;
  if (b == "hipjoint" || b == "femur" || b == "tibia" || b == "foot" || b == "toes") return l ? kBodyLeftLeg : kBodyRightLeg;
  return -1;
}

/// Body part mask from "right_arm,left_leg" ("-" = none).
inline BodyPartMask parts_of(const std::string& s) {
  BodyPartMask m = 0;
  std::stringstream ss(s);
  std::string p;
  while (std::getline(ss, p, ',')) {
    const int b = body_part_from_name(p);
    if (b >= 0) m |= BodyPartMask(1u << b);
  }
  return m;
}

/// The performer's 15 TrackerJoints as a viewer figure.
inline Figure tracker_figure(const std::vector<TrackerFrame>& frames, const std::string& label) {
  Figure f;
  f.label = label;
  f.color = "#2f7fd8";
  for (int j = 0; j < kTrackerJointCount; ++j) {
    f.joints.push_back(tracker_joint_name(j));
    f.parents.push_back(tracker_joint_parent(j));
    f.parts.push_back(body_part_of(j));
  }
  // Root first (the viewer follows joint 0): reorder so the torso is joint 0.
  std::vector<int> order = {kTorso};
  for (int j = 0; j < kTrackerJointCount; ++j)
    if (j != kTorso) order.push_back(j);
  std::vector<int> pos(kTrackerJointCount);
  for (int k = 0; k < kTrackerJointCount; ++k) pos[order[k]] = k;
  Figure g;
  g.label = f.label;
  g.color = f.color;
  for (int k = 0; k < kTrackerJointCount; ++k) {
    const int j = order[k];
    g.joints.push_back(f.joints[j]);
    g.parents.push_back(f.parents[j] < 0 ? -1 : pos[f.parents[j]]);
    g.parts.push_back(f.parts[j]);
  }
  for (const auto& fr : frames) {
    std::vector<Eigen::Vector3d> p;
    for (int k = 0; k < kTrackerJointCount; ++k) p.push_back(fr.position[order[k]]);
    g.frames.push_back(std::move(p));
  }
  return g;
}

/// A character figure layout: its joints plus end points of the head, toes and fingers.
inline Figure character_figure_layout(const Skeleton& s, const std::string& label) {
  Figure f;
  f.label = label;
  f.color = "#e07b22";
  f.follow = true;
  for (int j = 0; j < s.size(); ++j) {
    f.joints.push_back(s.names[j]);
    f.parents.push_back(s.parents[j]);
    f.parts.push_back(cmu_body_part(s.names[j]));
  }
  for (const char* n : {"head", "ltoes", "rtoes", "lfingers", "rfingers"}) {
    const int j = s.find(n);
    if (j < 0) continue;
    f.joints.push_back(std::string(n) + "_end");
    f.parents.push_back(j);
    f.parts.push_back(cmu_body_part(n));
  }
  return f;
}

/// Appends one character frame (joint positions + end points) to a layout from character_figure_layout.
inline void add_character_frame(Figure& f, const Skeleton& s, const Pose& pose) {
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(s.size()));
  std::vector<Eigen::Quaterniond> q(static_cast<std::size_t>(s.size()));
  forward_kinematics(s, pose, p.data(), q.data());
  for (const char* n : {"head", "ltoes", "rtoes", "lfingers", "rfingers"}) {
    const int j = s.find(n);
    if (j >= 0) p.push_back(tip_position(s, j, p.data(), q.data()));
  }
  f.frames.push_back(std::move(p));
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
  for (int p = 0; p < kBodyPartCount; ++p) d.body_parts.push_back(body_part_name(p));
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
  for (int p = 0; p < kBodyPartCount; ++p) d.body_parts.push_back(body_part_name(p));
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
