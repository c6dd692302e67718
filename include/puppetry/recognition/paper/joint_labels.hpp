// puppetry — joint labels per motion: active joints (matched) and constrained joints (a gate on
// the performer's input, e.g. feet static), paper Sect. 4.2 and Fig. 7 / Table 1.
#pragma once

#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <string>
#include <vector>

namespace puppetry {

/// Every joint: e.g. the `still` mask that switches the constrained-joint gate off.
constexpr JointMask kAllJoints = ~JointMask(0);

/// One motion's labels. Masks are over the recogniser's joints (bit k = MotionLabels::joints[k]).
struct MotionLabel {
  std::string name;
  JointMask active = 0;       ///< joints matched against the motion's clips (Sect. 4.2, 4.3)
  JointMask constrained = 0;  ///< joints that must be static in the performer's input (gate)
};

/// Labels of every motion of a database, over one list of recogniser joints.
struct MotionLabels {
  std::vector<std::string> joints;  ///< recogniser joint names; bit k of every mask = joints[k]
  std::vector<MotionLabel> motions;
  std::string source = "<memory>";  ///< where the labels came from (file name), for error messages

  /// Empty labels over the 15 TrackerJoints (names as tracker_joint_name()).
  static MotionLabels tracker_joints() {
    MotionLabels l;
    for (int j = 0; j < kTrackerJointCount; ++j) l.joints.emplace_back(tracker_joint_name(j));
    return l;
  }

  /// The paper's configuration (Sect. 6.1, Table 1, read from Fig. 7), identical to the shipped
  /// data/labels/paper.json: 9 motions; idle/walk/run: 5 upper-body active joints (head, elbows,
  /// hands), feet constrained; jumps: 7 active joints (those 5 + knees), nothing constrained.
  /// Table size 472.
  static MotionLabels paper() {
    MotionLabels l = tracker_joints();
    l.source = "MotionLabels::paper()";
    const std::vector<std::string> upper = {"head", "left_elbow", "right_elbow", "left_hand", "right_hand"};
    const std::vector<std::string> jump = {"head", "left_elbow", "right_elbow", "left_hand", "right_hand", "left_knee", "right_knee"};
    const std::vector<std::string> feet = {"left_foot", "right_foot"};
    for (const char* m : {"idle", "walk_forward", "walk_right", "walk_left", "run_forward", "run_right", "run_left"})
      l.add(m, upper, feet);
    l.add("jump_low", jump, {});
    l.add("jump_high", jump, {});
    return l;
  }

  int size() const { return static_cast<int>(motions.size()); }
  int joint_count() const { return static_cast<int>(joints.size()); }

  /// Motion index by name, or -1.
  int find(const std::string& name) const {
    for (int i = 0; i < size(); ++i)
      if (motions[static_cast<std::size_t>(i)].name == name) return i;
    return -1;
  }
  /// Motion index by name; throws puppetry::Error naming it and the source when absent.
  int at(const std::string& name) const {
    const int i = find(name);
    if (i < 0) throw Error(source + ": no motion '" + name + "'");
    return i;
  }

  /// Joint index by name, or -1.
  int joint(const std::string& name) const {
    for (int k = 0; k < joint_count(); ++k)
      if (joints[static_cast<std::size_t>(k)] == name) return k;
    return -1;
  }

  /// Mask of named joints; throws puppetry::Error on an unknown joint (naming it, `what`, source).
  JointMask mask_of(const std::vector<std::string>& names, const std::string& what = "labels") const {
    JointMask m = 0;
    for (const std::string& n : names) {
      const int k = joint(n);
      if (k < 0) throw Error(source + ": " + what + ": unknown joint '" + n + "'" + known_joints());
      m |= JointMask(1) << k;
    }
    return m;
  }

  /// Names of the joints in a mask, in joint order.
  std::vector<std::string> names_of(JointMask m) const {
    std::vector<std::string> v;
    for (int k = 0; k < joint_count(); ++k)
      if (m & (JointMask(1) << k)) v.push_back(joints[static_cast<std::size_t>(k)]);
    return v;
  }

  /// Appends a motion by joint names (unknown joints throw). Returns its index.
  int add(const std::string& name, const std::vector<std::string>& active, const std::vector<std::string>& constrained) {
    MotionLabel m;
    m.name = name;
    m.active = mask_of(active, "motion '" + name + "' active");
    m.constrained = mask_of(constrained, "motion '" + name + "' constrained");
    motions.push_back(m);
    return size() - 1;
  }

  /// Active masks, one per motion (what CombinationTable is built from).
  std::vector<JointMask> active_masks() const {
    std::vector<JointMask> v;
    for (const MotionLabel& m : motions) v.push_back(m.active);
    return v;
  }
  /// Constrained masks, one per motion.
  std::vector<JointMask> constrained_masks() const {
    std::vector<JointMask> v;
    for (const MotionLabel& m : motions) v.push_back(m.constrained);
    return v;
  }

  /// Union of all constrained joints (what the stillness gate has to look at).
  JointMask all_constrained() const {
    JointMask u = 0;
    for (const MotionLabel& m : motions) u |= m.constrained;
    return u;
  }

  /// Throws puppetry::Error naming the source and the first problem: no joints / more than 32 /
  /// duplicate or empty joint names, no motions, empty or duplicate motion names, a motion with
  /// no active joint, a mask naming a joint beyond the joint list (unknown joint).
  void validate() const {
    if (joints.empty()) throw Error(source + ": no joints");
    if (joints.size() > 32) throw Error(source + ": " + std::to_string(joints.size()) + " joints (at most 32)");
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (joints[k].empty()) throw Error(source + ": joint " + std::to_string(k) + " has an empty name");
      for (std::size_t l = 0; l < k; ++l)
        if (joints[l] == joints[k]) throw Error(source + ": joint '" + joints[k] + "' listed twice");
    }
    if (motions.empty()) throw Error(source + ": no motions");
    const JointMask all = joints.size() == 32 ? ~JointMask(0) : (JointMask(1) << joints.size()) - 1;
    for (std::size_t i = 0; i < motions.size(); ++i) {
      const MotionLabel& m = motions[i];
      const std::string where = source + ": motion " + std::to_string(i) + (m.name.empty() ? "" : " '" + m.name + "'");
      if (m.name.empty()) throw Error(where + " has no name");
      for (std::size_t l = 0; l < i; ++l)
        if (motions[l].name == m.name) throw Error(source + ": duplicate motion '" + m.name + "'");
      if (m.active == 0) throw Error(where + " has no active joint");
      if (m.active & ~all) throw Error(where + ": active mask names unknown joint bit(s) beyond the " + std::to_string(joints.size()) + " joints");
      if (m.constrained & ~all)
        throw Error(where + ": constrained mask names unknown joint bit(s) beyond the " + std::to_string(joints.size()) + " joints");
    }
  }

 private:
  std::string known_joints() const {
    std::string s = " (known:";
    for (const std::string& n : joints) s += " " + n;
    return s + ")";
  }
};

}  // namespace puppetry
