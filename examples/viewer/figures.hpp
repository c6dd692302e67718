// puppetry viewer — building the viewer's input from puppetry types (paper Sect. 3: what the
// performer does, what the character does, and the controller's DM / MC / HC decision): stick
// figures from tracker frames and from character poses, per-frame labels from an Intention, and
// the ground-truth timeline of a scripted performance (data/demo/performer.tsv). Core only.
#pragma once

#include "viewer_html.hpp"

#include <adapters/recording/performer_labels.hpp>

#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/intention.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace puppetry {
namespace viewer {

/// One row of performer.tsv (adapters/recording/performer_labels.hpp).
using TruthSegment = TimedLabel;

/// Reads performer.tsv; throws puppetry::Error naming the file and line.
inline std::vector<TruthSegment> read_truth(const std::string& path) { return recording::read_performer_labels(path); }

/// The ground truth as a timeline row (e.g. under the controller's decisions).
inline TimelineRow truth_row(const std::vector<TruthSegment>& truth, const std::string& name = "ground truth") {
  TimelineRow r;
  r.name = name;
  for (const auto& s : truth) r.bands.push_back({s.t0, s.t1, {s.mode, s.motion, s.user_parts}});
  return r;
}

/// Comma-separated names of a body part mask ("-" when empty).
inline std::string parts_text(BodyPartMask m) {
  std::string s;
  for (int p = 0; p < kBodyPartCount; ++p)
    if (m & (1u << p)) s += std::string(s.empty() ? "" : ",") + body_part_name(p);
  return s.empty() ? "-" : s;
}

/// The label of a controller decision; `motion_names[i]` names database motion i.
inline FrameLabel label_of(const Intention& in, const std::vector<std::string>& motion_names) {
  FrameLabel l;
  l.mode = mode_name(in.mode);
  l.motion = (in.mode != Mode::DM && in.motion >= 0 && in.motion < static_cast<int>(motion_names.size()))
                 ? motion_names[static_cast<std::size_t>(in.motion)]
                 : "-";
  l.user_parts = in.mode == Mode::MC ? "-" : parts_text(in.mode == Mode::DM ? kAllBodyParts : in.user_parts);
  return l;
}

/// Body part names in BodyPart order (ViewerData::body_parts).
inline std::vector<std::string> body_part_names() {
  std::vector<std::string> v;
  for (int p = 0; p < kBodyPartCount; ++p) v.push_back(body_part_name(p));
  return v;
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

}  // namespace viewer
}  // namespace puppetry
