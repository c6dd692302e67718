// puppetry — Skeleton: named joints in topological order with rest offsets (paper Sect. 6.1:
// the character's skeleton, CMU ASF in the paper's implementation).
//
// Conventions (used everywhere in puppetry):
//   * units are metres, time is seconds;
//   * right-handed coordinates, +Y is up, the character's rest pose faces +Z, its left is +X;
//   * joint 0 is the root; parents[j] < j for every other joint (topological order);
//   * offsets[j] is the rest position of joint j in its parent's frame; all rest frames are
//     aligned with the world axes (a rest pose is the identity rotation on every joint),
//     which is what BVH files and the ASF adapter (after baking the ASF `axis`) produce;
//   * tips[j] is the end of joint j's own bone in j's frame (for a leaf, its end site; for an
//     inner joint, usually the offset of its first child); zero when the bone has no length.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace puppetry {

/// Thrown for any invalid library input; the message names what was wrong (joint, frame, file:line).
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A character or performer skeleton: joint names, parents, rest offsets and bone tips.
struct Skeleton {
  std::vector<std::string> names;          ///< joint names, unique
  std::vector<int> parents;                ///< -1 for the root (joint 0), else parents[j] < j
  std::vector<Eigen::Vector3d> offsets;    ///< rest offset from the parent joint, parent frame, metres
  std::vector<Eigen::Vector3d> tips;       ///< end of joint j's bone in j's frame (end site), metres

  int size() const { return static_cast<int>(names.size()); }

  /// Appends a joint; returns its index. `parent` must be an existing joint (or -1 for the root).
  int add(const std::string& name, int parent, const Eigen::Vector3d& offset,
          const Eigen::Vector3d& tip = Eigen::Vector3d::Zero()) {
    if (parent >= size() || (parent < 0 && size() > 0))
      throw Error("Skeleton::add: joint '" + name + "' has invalid parent " + std::to_string(parent));
    names.push_back(name);
    parents.push_back(parent);
    offsets.push_back(offset);
    tips.push_back(tip);
    return size() - 1;
  }

  /// Index of the joint called `name`, or -1.
  int find(const std::string& name) const {
    for (int j = 0; j < size(); ++j)
      if (names[j] == name) return j;
    return -1;
  }

  /// Index of the joint called `name`; throws puppetry::Error naming it when absent.
  int at(const std::string& name) const {
    const int j = find(name);
    if (j < 0) throw Error("skeleton has no joint '" + name + "'");
    return j;
  }

  /// Length of the bone from joint j's parent to j (0 for the root).
  double bone_length(int j) const { return parents[j] < 0 ? 0.0 : offsets[j].norm(); }

  /// Children of joint j, in index order.
  std::vector<int> children(int j) const {
    std::vector<int> c;
    for (int k = j + 1; k < size(); ++k)
      if (parents[k] == j) c.push_back(k);
    return c;
  }

  /// Checks the invariants above; throws puppetry::Error naming the first bad joint.
  void validate() const {
    const std::size_t n = names.size();
    if (n == 0) throw Error("skeleton has no joints");
    if (parents.size() != n || offsets.size() != n || tips.size() != n)
      throw Error("skeleton arrays have different sizes");
    if (parents[0] != -1) throw Error("skeleton joint 0 ('" + names[0] + "') must be the root");
    for (std::size_t j = 1; j < n; ++j) {
      if (parents[j] < 0 || parents[j] >= static_cast<int>(j))
        throw Error("skeleton joint '" + names[j] + "' has parent " + std::to_string(parents[j]) +
                    ", not an earlier joint");
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (!offsets[j].allFinite() || !tips[j].allFinite())
        throw Error("skeleton joint '" + names[j] + "' has a non-finite offset");
      for (std::size_t k = j + 1; k < n; ++k)
        if (names[j] == names[k]) throw Error("skeleton joint name '" + names[j] + "' is repeated");
    }
  }
};

}  // namespace puppetry
