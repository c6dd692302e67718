// puppetry — fixed-capacity per-joint storage for the controller's outputs (DESIGN.md "runtime
// jobs do not allocate", issue 13 item 3: CharacterState copies without allocating). A
// character has at most kMaxCharacterJoints joints (the composer's CharacterMask is 64 bits);
// the Controller checks it at construction with a clear error.
#pragma once

#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <string>

namespace puppetry {

/// Most joints a Controller's character may have (CharacterMask is one bit per joint).
constexpr int kMaxCharacterJoints = 64;

/// Throws puppetry::Error when `s` has more joints than kMaxCharacterJoints (`who` names the caller).
inline void check_joint_capacity(const Skeleton& s, const char* who) {
  if (s.size() > kMaxCharacterJoints)
    throw Error(std::string(who) + ": the character has " + std::to_string(s.size()) + " joints, at most " +
                std::to_string(kMaxCharacterJoints) + " are supported (kMaxCharacterJoints)");
}

/// Up to kMaxCharacterJoints values in place: a vector-like view (size, [], begin/end, data)
/// whose copy is a memcpy-sized copy, never an allocation.
template <class T>
class JointArray {
 public:
  JointArray() = default;
  JointArray(int n, const T& value) { assign(n, value); }

  void assign(int n, const T& value) {
    resize(n);
    for (int j = 0; j < n_; ++j) v_[j] = value;
  }
  /// Sets the size; throws puppetry::Error above the capacity.
  void resize(int n) {
    if (n < 0 || n > kMaxCharacterJoints)
      throw Error("JointArray: " + std::to_string(n) + " joints, at most " + std::to_string(kMaxCharacterJoints));
    n_ = n;
  }
  int size() const { return n_; }
  bool empty() const { return n_ == 0; }
  static constexpr int capacity() { return kMaxCharacterJoints; }
  T& operator[](int j) { return v_[j]; }
  const T& operator[](int j) const { return v_[j]; }
  T* data() { return v_.data(); }
  const T* data() const { return v_.data(); }
  T* begin() { return v_.data(); }
  T* end() { return v_.data() + n_; }
  const T* begin() const { return v_.data(); }
  const T* end() const { return v_.data() + n_; }

 private:
  std::array<T, kMaxCharacterJoints> v_{};
  int n_ = 0;
};

/// A Pose held in fixed-capacity storage (root position + local rotations, as Pose). Converts
/// to a Pose (allocating, for offline use) and from one.
struct FixedPose {
  Eigen::Vector3d root = Eigen::Vector3d::Zero();
  JointArray<Eigen::Quaterniond> local;

  FixedPose() = default;
  explicit FixedPose(const Pose& p) { *this = p; }
  FixedPose& operator=(const Pose& p) {
    root = p.root;
    local.resize(p.size());
    for (int j = 0; j < p.size(); ++j) local[j] = p.local[j];
    return *this;
  }
  int size() const { return local.size(); }
  Pose to_pose() const {
    Pose p(local.size());
    p.root = root;
    for (int j = 0; j < local.size(); ++j) p.local[j] = local[j];
    return p;
  }
  operator Pose() const { return to_pose(); }
  /// As Pose::valid: finite, unit rotations.
  bool valid(double tol = 1e-3) const {
    if (!root.allFinite()) return false;
    for (const auto& q : local)
      if (!q.coeffs().allFinite() || std::abs(q.squaredNorm() - 1.0) > tol) return false;
    return true;
  }
};

/// forward_kinematics (pose.hpp) on a FixedPose: no conversion, no allocation.
inline void forward_kinematics(const Skeleton& s, const FixedPose& pose, Eigen::Vector3d* positions,
                               Eigen::Quaterniond* orientations) {
  const int n = s.size();
  Eigen::Quaterniond stack_q[kMaxCharacterJoints];
  Eigen::Quaterniond* q = orientations ? orientations : stack_q;
  if (n > kMaxCharacterJoints || n > pose.size()) throw Error("forward_kinematics: the pose has fewer joints than the skeleton");
  for (int j = 0; j < n; ++j) {
    const int parent = s.parents[j];
    if (parent < 0) {
      q[j] = pose.local[j];
      if (positions) positions[j] = pose.root;
    } else {
      q[j] = q[parent] * pose.local[j];
      if (positions) positions[j] = positions[parent] + q[parent] * s.offsets[j];
    }
  }
}

}  // namespace puppetry
