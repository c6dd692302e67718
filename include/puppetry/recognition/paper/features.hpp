// puppetry — feature sets over a FeatureWindow: the FeatureSet concept and PaperFeatures, the
// paper's per-joint mean root-relative position and velocity magnitudes (Sect. 4.1, Eq. 1-2).
#pragma once

#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/recognition/feature_window.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace puppetry {

// ------------------------------------------------------------------------------------------------
// The FeatureSet concept (everything that turns a window into a feature vector satisfies it;
// recognisers, thresholds and searches are templates over it, never virtual).
//
//   using Scalar = float | double;
//       The type of the feature values.
//   int dimension() const;
//       D, the length of the feature vector. Fixed after construction.
//   int joint_count() const;
//       K <= 32, the number of "recogniser joints" the features are about. Recogniser joint k is
//       bit k of every JointMask the recogniser handles (labels, g_MC, g_U, validity masks).
//   int frame_joint(int k) const;
//       The TrackerFrame joint (index into TrackerFrame::position) recogniser joint k reads.
//       For the default 15-TrackerJoint sets this is the identity, so bit k = TrackerJoint k.
//   std::string joint_name(int k) const;
//       Name of recogniser joint k (labels JSON names joints by it).
//   int joint_of(int d) const;
//       The recogniser joint dimension d belongs to (0..K-1), or -1 for a global dimension
//       (root yaw rate, root height velocity, ...). Per-joint and per-body-part distances and
//       masks are sums over the dimensions of a joint (see FeatureLayout below).
//   int group_of(int d) const;
//       The feature group of dimension d (PaperFeatures: 0 position, 1 velocity). Groups are
//       what thresholds and normalisers are kept separately for (Sect. 4.4: "different threshold
//       values ... for the position and velocity").
//   JointMask compute(const FeatureWindow& w, Scalar* out) const;
//       Writes the D features of window w to out[0..D). Never allocates, never throws on data.
//       Untracked joints (TrackerFrame::tracked() false): a joint's dimensions are computed
//       from the frames (for velocities, the consecutive frame pairs) in which the joint and the
//       root are both tracked; when there is no such frame, its dimensions are quiet NaN.
//       Returns the mask of recogniser joints whose dimensions are valid (finite). A window with
//       fewer than 2 frames gives all-NaN and returns 0. Global dimensions that cannot be
//       computed are NaN as well. Consumers treat a NaN dimension as "no evidence": it is never
//       within a threshold (so an untracked joint cannot be in g_MC) and a search fed NaN
//       returns DM or throws puppetry::Error, never undefined behaviour.
// ------------------------------------------------------------------------------------------------

/// Which joint and group each dimension of a feature set belongs to, as flat arrays (offline;
/// lets hot loops sum per-joint distances without calling back into the feature set).
struct FeatureLayout {
  int dimension = 0;
  int joint_count = 0;
  std::vector<int> joint;  ///< joint[d] = joint_of(d), -1 for global dimensions
  std::vector<int> group;  ///< group[d] = group_of(d)

  /// Mask of the joints that have at least one dimension.
  JointMask joints() const {
    JointMask m = 0;
    for (int j : joint)
      if (j >= 0) m |= JointMask(1) << j;
    return m;
  }

  /// The dimensions of the joints in `mask` (ascending; offline), e.g. a body part's dimensions.
  std::vector<int> dims_of(JointMask mask) const {
    std::vector<int> v;
    for (int d = 0; d < dimension; ++d) {
      const int k = joint[static_cast<std::size_t>(d)];
      if (k >= 0 && (mask & (JointMask(1) << k))) v.push_back(d);
    }
    return v;
  }
};

/// Body part (BodyPart) of each recogniser joint of a feature set, found by name (a joint named
/// like a TrackerJoint gets that joint's part), -1 otherwise; entries beyond joint_count() are -1.
template <class FeatureSet>
std::array<int, 32> joint_body_parts(const FeatureSet& fs) {
  std::array<int, 32> parts;
  parts.fill(-1);
  for (int k = 0; k < fs.joint_count() && k < 32; ++k) {
    const std::string n = fs.joint_name(k);
    for (int j = 0; j < kTrackerJointCount; ++j)
      if (n == tracker_joint_name(j)) parts[static_cast<std::size_t>(k)] = body_part_of(j);
  }
  return parts;
}

/// Mask of the recogniser joints of body part `part`, from joint_body_parts().
inline JointMask part_joints(const std::array<int, 32>& parts, int part) {
  JointMask m = 0;
  for (int k = 0; k < 32; ++k)
    if (parts[static_cast<std::size_t>(k)] == part) m |= JointMask(1) << k;
  return m;
}

/// The layout of any FeatureSet.
template <class FeatureSet>
FeatureLayout layout_of(const FeatureSet& fs) {
  FeatureLayout l;
  l.dimension = fs.dimension();
  l.joint_count = fs.joint_count();
  l.joint.resize(static_cast<std::size_t>(l.dimension));
  l.group.resize(static_cast<std::size_t>(l.dimension));
  for (int d = 0; d < l.dimension; ++d) {
    l.joint[static_cast<std::size_t>(d)] = fs.joint_of(d);
    l.group[static_cast<std::size_t>(d)] = fs.group_of(d);
  }
  return l;
}

/// Per-joint squared distance between two feature vectors: out[k] = sum over the dimensions d of
/// joint k of (a[d] - b[d])^2 (out has layout.joint_count entries; global dims are skipped).
/// No allocation.
template <class Scalar>
void per_joint_squared_distances(const FeatureLayout& layout, const Scalar* a, const Scalar* b, Scalar* out) {
  for (int k = 0; k < layout.joint_count; ++k) out[k] = Scalar(0);
  for (int d = 0; d < layout.dimension; ++d) {
    const int k = layout.joint[static_cast<std::size_t>(d)];
    if (k < 0) continue;
    const Scalar e = a[d] - b[d];
    out[k] += e * e;
  }
}

/// Per-body-part squared distance: out[p] = sum of per-joint squared distances of the joints
/// whose part (parts[k], from joint_body_parts) is p; out has kBodyPartCount entries. No allocation.
template <class Scalar>
void per_part_squared_distances(const FeatureLayout& layout, const std::array<int, 32>& parts, const Scalar* a, const Scalar* b, Scalar* out) {
  for (int p = 0; p < kBodyPartCount; ++p) out[p] = Scalar(0);
  for (int d = 0; d < layout.dimension; ++d) {
    const int k = layout.joint[static_cast<std::size_t>(d)];
    if (k < 0 || k >= 32) continue;
    const int p = parts[static_cast<std::size_t>(k)];
    if (p < 0) continue;
    const Scalar e = a[d] - b[d];
    out[p] += e * e;
  }
}

/// Paper Eq. 1-2 as a FeatureSet. For recogniser joint k (frame joint j = frame_joint(k)):
///   out[k]     = p̄_k = mean_t |p_j(t) - p_root(t)|                       (t over the N frames)
///   out[K + k] = v̄_k = mean_t |v_j(t) - v_root(t)|,   v(t) = (p(t) - p(t-1)) / (time(t) - time(t-1))
/// (t over the N-1 consecutive pairs with a positive time step, at the frames' own timestamps).
/// The root is the midpoint of two frame joints (the two hips for the 15 TrackerJoints) or a
/// single joint (root_b < 0 or == root_a). Sums are taken in double and written as Scalar.
template <typename ScalarT = float>
class PaperFeatures {
 public:
  using Scalar = ScalarT;
  static constexpr int kPositionGroup = 0;
  static constexpr int kVelocityGroup = 1;

  /// The 15 TrackerJoints (identity), root = midpoint of kLeftHip and kRightHip.
  PaperFeatures() : PaperFeatures(identity_joints(kTrackerJointCount), kLeftHip, kRightHip) {}

  /// Any joint list (e.g. all 31 joints of a CMU skeleton frame): `frame_joints[k]` is the frame
  /// joint recogniser joint k reads; the root is the midpoint of frame joints root_a and root_b
  /// (root_b < 0: root_a alone). `names` (optional) names the recogniser joints; default: the
  /// TrackerJoint names when the frame joint is < 15, else "joint<j>".
  PaperFeatures(std::vector<int> frame_joints, int root_a, int root_b = -1, std::vector<std::string> names = {})
      : joints_(std::move(frame_joints)), names_(std::move(names)), root_a_(root_a), root_b_(root_b < 0 ? root_a : root_b) {
    if (joints_.empty()) throw Error("PaperFeatures: empty joint list");
    if (joints_.size() > 32) throw Error("PaperFeatures: " + std::to_string(joints_.size()) + " joints (at most 32)");
    for (std::size_t k = 0; k < joints_.size(); ++k) {
      if (joints_[k] < 0 || joints_[k] >= TrackerFrame::kMaxJoints)
        throw Error("PaperFeatures: joint " + std::to_string(k) + " reads frame joint " + std::to_string(joints_[k]) +
                    " (frames hold 0.." + std::to_string(TrackerFrame::kMaxJoints - 1) + ")");
      for (std::size_t l = 0; l < k; ++l)
        if (joints_[l] == joints_[k]) throw Error("PaperFeatures: frame joint " + std::to_string(joints_[k]) + " listed twice");
    }
    if (root_a_ < 0 || root_a_ >= TrackerFrame::kMaxJoints || root_b_ >= TrackerFrame::kMaxJoints)
      throw Error("PaperFeatures: root joints " + std::to_string(root_a) + ", " + std::to_string(root_b) + " out of range");
    if (!names_.empty() && names_.size() != joints_.size())
      throw Error("PaperFeatures: " + std::to_string(names_.size()) + " names for " + std::to_string(joints_.size()) + " joints");
  }

  /// Joints 0..n-1 of the frame (e.g. a whole skeleton_identity_map frame), root a single joint.
  static PaperFeatures all_joints(int n, int root, std::vector<std::string> names = {}) {
    return PaperFeatures(identity_joints(n), root, -1, std::move(names));
  }

  int joint_count() const { return static_cast<int>(joints_.size()); }
  int dimension() const { return 2 * joint_count(); }
  int frame_joint(int k) const { return joints_[static_cast<std::size_t>(k)]; }
  const std::vector<int>& frame_joints() const { return joints_; }
  int root_a() const { return root_a_; }
  int root_b() const { return root_b_; }
  std::string joint_name(int k) const {
    if (!names_.empty()) return names_[static_cast<std::size_t>(k)];
    const int j = frame_joint(k);
    return j < kTrackerJointCount ? std::string(tracker_joint_name(j)) : "joint" + std::to_string(j);
  }
  int joint_of(int d) const { return d % joint_count(); }
  int group_of(int d) const { return d / joint_count(); }
  int position_dim(int k) const { return k; }
  int velocity_dim(int k) const { return joint_count() + k; }

  /// Eq. 1-2 over window w into out[0 .. 2K). See the FeatureSet concept for untracked joints.
  JointMask compute(const FeatureWindow& w, Scalar* out) const {
    const int K = joint_count();
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
    JointMask valid = 0;
    const int n = w.size();
    for (int k = 0; k < K; ++k) {
      const int j = joints_[static_cast<std::size_t>(k)];
      double sp = 0.0, sv = 0.0;
      int np = 0, nv = 0;
      bool prev_ok = false;
      Eigen::Vector3d prev_rel = Eigen::Vector3d::Zero();
      double prev_t = 0.0;
      for (int t = 0; t < n; ++t) {
        const TrackerFrame& f = w[t];
        const bool ok = f.tracked(j) && f.tracked(root_a_) && f.tracked(root_b_);
        if (!ok) {
          prev_ok = false;
          continue;
        }
        const Eigen::Vector3d rel = f.position[static_cast<std::size_t>(j)] -
                                    0.5 * (f.position[static_cast<std::size_t>(root_a_)] + f.position[static_cast<std::size_t>(root_b_)]);
        sp += rel.norm();
        ++np;
        if (prev_ok) {
          const double dt = f.time - prev_t;
          if (dt > 0.0 && std::isfinite(dt)) {
            sv += (rel - prev_rel).norm() / dt;
            ++nv;
          }
        }
        prev_ok = true;
        prev_rel = rel;
        prev_t = f.time;
      }
      if (np > 0 && nv > 0 && std::isfinite(sp) && std::isfinite(sv)) {
        out[k] = static_cast<Scalar>(sp / np);
        out[K + k] = static_cast<Scalar>(sv / nv);
        valid |= JointMask(1) << k;
      } else {
        out[k] = nan;
        out[K + k] = nan;
      }
    }
    return valid;
  }

 private:
  static std::vector<int> identity_joints(int n) {
    if (n < 1 || n > TrackerFrame::kMaxJoints) throw Error("PaperFeatures: " + std::to_string(n) + " joints");
    std::vector<int> v(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) v[static_cast<std::size_t>(k)] = k;
    return v;
  }

  std::vector<int> joints_;
  std::vector<std::string> names_;
  int root_a_ = kLeftHip;
  int root_b_ = kRightHip;
};

}  // namespace puppetry
