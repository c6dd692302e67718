// puppetry — JointSet and JointMap: a tracker's joint set and its mapping onto the recogniser's
// 15 TrackerJoints (paper Sect. 6.1: Kinect skeleton in, CMU character; DESIGN.md "Real
// trackers": joint definitions differ more than body sizes, so the torso point is synthesised).
#pragma once

#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <string>
#include <vector>

namespace puppetry {

/// A named list of joints with bones (parent index per joint, -1 for roots) for drawing.
struct JointSet {
  std::string name;
  std::vector<std::string> joints;
  std::vector<int> parents;

  int size() const { return static_cast<int>(joints.size()); }
  int find(const std::string& n) const {
    for (int j = 0; j < size(); ++j)
      if (joints[j] == n) return j;
    return -1;
  }
};

/// Where one target joint comes from: (1-t)*P(a) + t*P(b), where P(b) is the tip of a's bone
/// when `tip` is set (needs a skeleton), else source joint b (b < 0: P(a) alone).
struct JointSource {
  int a = 0;
  int b = -1;
  double t = 0.0;
  bool tip = false;
};

/// Maps positions of a source joint set onto a target joint set (by default the 15
/// TrackerJoints). `apply` writes target positions with no allocation.
struct JointMap {
  JointSet source;
  JointSet target;
  std::vector<JointSource> entries;  ///< one per target joint

  /// Target positions from source positions. `orientations` and `skeleton` are needed only for
  /// entries with `tip` (skeleton sources); confidence of a target joint is the minimum of the
  /// confidences it is made from (pass null `conf_in` for all-1).
  void apply(const Eigen::Vector3d* positions, const float* conf_in, Eigen::Vector3d* out,
             float* conf_out, const Eigen::Quaterniond* orientations = nullptr,
             const Skeleton* skeleton = nullptr) const {
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const JointSource& e = entries[k];
      Eigen::Vector3d pa = positions[e.a];
      float c = conf_in ? conf_in[e.a] : 1.0f;
      if (e.tip) {
        if (!orientations || !skeleton) throw Error("JointMap '" + source.name + "': tip entry needs a skeleton");
        pa = (1.0 - e.t) * pa + e.t * tip_position(*skeleton, e.a, positions, orientations);
      } else if (e.b >= 0) {
        pa = (1.0 - e.t) * pa + e.t * positions[e.b];
        if (conf_in && conf_in[e.b] < c) c = conf_in[e.b];
      }
      out[k] = pa;
      if (conf_out) conf_out[k] = c;
    }
  }

  /// Maps a source frame (positions in source order) into a TrackerFrame of target joints.
  void apply(const TrackerFrame& in, TrackerFrame& out) const {
    out.time = in.time;
    out.joint_count = target.size();
    apply(in.position.data(), in.confidence.data(), out.position.data(), out.confidence.data());
  }

  /// Checks indices; throws puppetry::Error naming the map and target joint.
  void validate() const {
    if (static_cast<int>(entries.size()) != target.size())
      throw Error("JointMap '" + source.name + "': " + std::to_string(entries.size()) + " entries for " +
                  std::to_string(target.size()) + " target joints");
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const auto& e = entries[k];
      if (e.a < 0 || e.a >= source.size() || e.b >= source.size())
        throw Error("JointMap '" + source.name + "': target joint '" + target.joints[k] + "' names a missing source joint");
    }
  }
};

/// The 15 TrackerJoints as a JointSet (NiTE2 order).
inline JointSet tracker_joint_set() {
  JointSet s;
  s.name = "tracker15";
  for (int j = 0; j < kTrackerJointCount; ++j) {
    s.joints.push_back(tracker_joint_name(j));
    s.parents.push_back(tracker_joint_parent(j));
  }
  return s;
}

namespace detail {
inline JointMap make_map(const std::string& name, std::vector<std::string> joints, std::vector<int> parents,
                         const std::vector<JointSource>& entries) {
  JointMap m;
  m.source.name = name;
  m.source.joints = std::move(joints);
  m.source.parents = std::move(parents);
  m.target = tracker_joint_set();
  m.entries = entries;
  m.validate();
  return m;
}
}  // namespace detail

/// NiTE2 (OpenNI2) 15 joints: the identity map (Kinect v1 through NiTE2).
inline JointMap nite2_map() {
  std::vector<JointSource> e;
  for (int j = 0; j < kTrackerJointCount; ++j) e.push_back({j});
  JointSet s = tracker_joint_set();
  return detail::make_map("nite2", s.joints, s.parents, e);
}

/// Kinect v1 SDK 20 joints (UTKinect order). Torso = midpoint of HipCenter and ShoulderCenter,
/// foot = ankle (NiTE2's foot point sits at the ankle).
inline JointMap kinect_v1_map() {
  enum { HipC, Spine, ShC, Head, ShL, ElL, WrL, HaL, ShR, ElR, WrR, HaR, HiL, KnL, AnL, FoL, HiR, KnR, AnR, FoR };
  std::vector<std::string> j = {"HipCenter", "Spine",     "ShoulderCenter", "Head",       "ShoulderLeft",
                                "ElbowLeft", "WristLeft", "HandLeft",       "ShoulderRight", "ElbowRight",
                                "WristRight", "HandRight", "HipLeft",       "KneeLeft",   "AnkleLeft",
                                "FootLeft",  "HipRight",  "KneeRight",      "AnkleRight", "FootRight"};
  std::vector<int> p = {-1, HipC, Spine, ShC, ShC, ShL, ElL, WrL, ShC, ShR, ElR, WrR, HipC, HiL, KnL, AnL, HipC, HiR, KnR, AnR};
  return detail::make_map("kinect_v1", j, p,
                          {{Head}, {ShC}, {ShL}, {ShR}, {ElL}, {ElR}, {HaL}, {HaR}, {HipC, ShC, 0.5},
                           {HiL}, {HiR}, {KnL}, {KnR}, {AnL}, {AnR}});
}

/// Kinect v2 25 joints (SDK order).
inline JointMap kinect_v2_map() {
  enum { SpB, SpM, Neck, Head, ShL, ElL, WrL, HaL, ShR, ElR, WrR, HaR, HiL, KnL, AnL, FoL, HiR, KnR, AnR, FoR,
         SpS, TipL, ThL, TipR, ThR };
  std::vector<std::string> j = {"SpineBase", "SpineMid",   "Neck",      "Head",      "ShoulderLeft",
                                "ElbowLeft", "WristLeft",  "HandLeft",  "ShoulderRight", "ElbowRight",
                                "WristRight", "HandRight", "HipLeft",   "KneeLeft",  "AnkleLeft",
                                "FootLeft",  "HipRight",   "KneeRight", "AnkleRight", "FootRight",
                                "SpineShoulder", "HandTipLeft", "ThumbLeft", "HandTipRight", "ThumbRight"};
  std::vector<int> p = {-1,  SpB, SpS, Neck, SpS, ShL, ElL, WrL, SpS, ShR, ElR, WrR, SpB,
                        HiL, KnL, AnL, SpB, HiR, KnR, AnR, SpM, HaL, WrL, HaR, WrR};
  return detail::make_map("kinect_v2", j, p,
                          {{Head}, {SpS}, {ShL}, {ShR}, {ElL}, {ElR}, {HaL}, {HaR}, {SpB, SpS, 0.5},
                           {HiL}, {HiR}, {KnL}, {KnR}, {AnL}, {AnR}});
}

/// MSR Action3D 20 joints (its own order, see ../shared/data/kinect/msr_action3d/README.md).
inline JointMap msr_action3d_map() {
  enum { ShL, ShR, ShC, Spine, HiL, HiR, HipC, ElL, ElR, WrL, WrR, HaL, HaR, KnL, KnR, AnL, AnR, FoL, FoR, Head };
  std::vector<std::string> j = {"ShoulderLeft", "ShoulderRight", "ShoulderCenter", "Spine",     "HipLeft",
                                "HipRight",     "HipCenter",     "ElbowLeft",      "ElbowRight", "WristLeft",
                                "WristRight",   "HandLeft",      "HandRight",      "KneeLeft",  "KneeRight",
                                "AnkleLeft",    "AnkleRight",    "FootLeft",       "FootRight", "Head"};
  std::vector<int> p = {ShC, ShC, Spine, HipC, HipC, HipC, -1, ShL, ShR, ElL, ElR, WrL, WrR, HiL, HiR, KnL, KnR, AnL, AnR, ShC};
  return detail::make_map("msr_action3d", j, p,
                          {{Head}, {ShC}, {ShL}, {ShR}, {ElL}, {ElR}, {HaL}, {HaR}, {HipC, ShC, 0.5},
                           {HiL}, {HiR}, {KnL}, {KnR}, {AnL}, {AnR}});
}

/// The CMU ASF skeleton (31 bones: root + 30, ASF bone names) onto the TrackerJoints, by name.
/// A TrackerJoint is the start of a CMU bone (BVH-style joints), except: head = middle of the
/// `head` bone, torso = midpoint of root (pelvis) and `lowerneck`, hand = start of `lhand`
/// (0.30 m from the elbow, where Kinect's Hand sits), foot = start of `lfoot` (the ankle).
/// Throws puppetry::Error naming a missing bone. Needs orientations and the skeleton in apply().
inline JointMap cmu_map(const Skeleton& s) {
  JointSet src;
  src.name = "cmu";
  src.joints = s.names;
  src.parents = s.parents;
  const int root = 0, lowerneck = s.at("lowerneck");
  JointMap m;
  m.source = src;
  m.target = tracker_joint_set();
  m.entries = {{s.at("head"), -1, 0.5, true},
               {lowerneck},
               {s.at("lhumerus")},
               {s.at("rhumerus")},
               {s.at("lradius")},
               {s.at("rradius")},
               {s.at("lhand")},
               {s.at("rhand")},
               {root, lowerneck, 0.5},
               {s.at("lfemur")},
               {s.at("rfemur")},
               {s.at("ltibia")},
               {s.at("rtibia")},
               {s.at("lfoot")},
               {s.at("rfoot")}};
  m.validate();
  return m;
}

/// The names of the 31 CMU ASF bones in the conventional (ASF :hierarchy) order, root first.
inline const std::vector<std::string>& cmu_bone_names() {
  static const std::vector<std::string> n = {
      "root",     "lhipjoint", "lfemur",    "ltibia",    "lfoot",     "ltoes",     "rhipjoint", "rfemur",
      "rtibia",   "rfoot",     "rtoes",     "lowerback", "upperback", "thorax",    "lowerneck", "upperneck",
      "head",     "lclavicle", "lhumerus",  "lradius",   "lwrist",    "lhand",     "lfingers",  "lthumb",
      "rclavicle", "rhumerus", "rradius",   "rwrist",    "rhand",     "rfingers",  "rthumb"};
  return n;
}

/// Identity map of a skeleton's own joints (e.g. the full 31-bone CMU skeleton as "tracker").
inline JointMap skeleton_identity_map(const Skeleton& s) {
  JointMap m;
  m.source.name = "skeleton";
  m.source.joints = s.names;
  m.source.parents = s.parents;
  m.target = m.source;
  for (int j = 0; j < s.size(); ++j) m.entries.push_back({j});
  m.validate();
  return m;
}

/// Positions of `pose` on `s` mapped through `m` into a TrackerFrame (offline and simulator use;
/// stack storage for skeletons up to 64 joints, no allocation).
inline void pose_to_tracker(const Skeleton& s, const Pose& pose, const JointMap& m, double time, TrackerFrame& out) {
  if (s.size() > 64) throw Error("pose_to_tracker: skeleton over 64 joints");
  Eigen::Vector3d p[64];
  Eigen::Quaterniond q[64];
  forward_kinematics(s, pose, p, q);
  out.time = time;
  out.joint_count = m.target.size();
  m.apply(p, nullptr, out.position.data(), out.confidence.data(), q, &s);
}

}  // namespace puppetry
