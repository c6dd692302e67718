// puppetry — direction-based retargeting (paper Sect. 6.1, its ref. [43]): performer joint
// positions (the 15 TrackerJoints) drive character local rotations by aligning each character
// bone with the performer's bone direction, on the character's own bone lengths, so a child and a
// tall adult drive the same character. The root follows the performer's pelvis scaled by the
// height ratio; heading comes from the hip and shoulder lines.
//
// How it works (all rotations are world-from-local unit quaternions):
//   * Calibration (a few frames of a neutral stance) fixes R (sensor -> calibrated space: the
//     performer's up is +Y, their forward +Z), the origin (the hip midpoint), the height ratio
//     s = character height / performer height, limb lengths and the floor.
//   * Each frame the performer's joints go into calibrated space, q_j = R (p_j - origin)
//     (mirrored: x -> -x and left <-> right). Two body frames are built from them, each from a
//     left-right line and an up line: pelvis F_p (hips; hip midpoint -> torso) and chest F_c
//     (shoulders; torso -> neck). The character has the same frames at rest, C_p and C_c,
//     built from its own rest-pose tracker points.
//   * Root orientation G_root = F_p C_p^-1; spine (the joints between pelvis and chest) spreads
//     G_root^-1 G_chest evenly, with G_chest = G_root C_p (F_p^-1 F_c) C_c^-1.
//   * Each limb bone ("aim") follows one performer bone a->b, taken in its anchor's body frame
//     (chest for arms, clavicles and neck; pelvis for legs): d = F^-1 (q_b - q_a). The swing
//     S = rot(d_rest -> d) (d_rest: the same bone on the character at rest, in C) turns the
//     character's rest bone v_rest: target = G_anchor C S C^-1 v_rest, where G_anchor is the
//     anchor joint's orientation in the pose being composed. In direct manipulation that is the
//     performer's own body; in the hybrid controller it is the clip's torso, so a performer arm
//     follows the performer's direction in the character's body frame.
//   * Upper limbs (hip, shoulder) also get their twist from the bend plane (a->b x b->c) once
//     the limb is bent, so knees and elbows hinge the right way.
//   * Untracked joints (confidence below min_confidence) keep the last good direction (at first
//     the rest); joints without a performer bone (wrists, fingers, toes) keep the base rotation.
#pragma once

#include <puppetry/control/two_bone_ik.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace puppetry {

/// Which body frame a retargeted bone is expressed in.
enum class Anchor : std::uint8_t { Pelvis = 0, Chest = 1 };

/// One character bone aimed along one performer bone (tracker joints from -> to).
struct RetargetAim {
  int joint = -1;             ///< character joint whose rotation is set
  int from = 0, to = 0;       ///< performer bone (TrackerJoints)
  Anchor anchor = Anchor::Chest;
  int bend_to = -1;           ///< TrackerJoint ending the next bone, for the twist (-1: none)
  Eigen::Vector3d bend_dir = Eigen::Vector3d::Zero();  ///< rest-frame direction the next bone swings to when bent
};

/// The character side of retargeting: where its 15 tracker points are (a JointMap from the
/// character skeleton), its pelvis, spine and chest joints, and the aims.
struct RetargetRig {
  JointMap points;           ///< character skeleton -> 15 TrackerJoints (cmu_map for CMU)
  int pelvis = 0;            ///< the root joint
  std::vector<int> spine;    ///< joints from pelvis to chest, each the parent of the next; last = chest
  std::vector<RetargetAim> aims;
};

/// The rig of a CMU ASF skeleton (bone names of cmu_bone_names()). Throws puppetry::Error
/// naming a missing bone.
inline RetargetRig cmu_retarget_rig(const Skeleton& s) {
  RetargetRig r;
  r.points = cmu_map(s);
  r.pelvis = 0;
  r.spine = {s.at("lowerback"), s.at("upperback"), s.at("thorax")};
  const Eigen::Vector3d fwd(0, 0, 1), back(0, 0, -1);
  r.aims = {
      {s.at("lfemur"), kLeftHip, kLeftKnee, Anchor::Pelvis, kLeftFoot, back},
      {s.at("ltibia"), kLeftKnee, kLeftFoot, Anchor::Pelvis},
      {s.at("rfemur"), kRightHip, kRightKnee, Anchor::Pelvis, kRightFoot, back},
      {s.at("rtibia"), kRightKnee, kRightFoot, Anchor::Pelvis},
      {s.at("lowerneck"), kNeck, kHead, Anchor::Chest},
      {s.at("lclavicle"), kNeck, kLeftShoulder, Anchor::Chest},
      {s.at("lhumerus"), kLeftShoulder, kLeftElbow, Anchor::Chest, kLeftHand, fwd},
      {s.at("lradius"), kLeftElbow, kLeftHand, Anchor::Chest},
      {s.at("rclavicle"), kNeck, kRightShoulder, Anchor::Chest},
      {s.at("rhumerus"), kRightShoulder, kRightElbow, Anchor::Chest, kRightHand, fwd},
      {s.at("rradius"), kRightElbow, kRightHand, Anchor::Chest},
  };
  std::sort(r.aims.begin(), r.aims.end(), [](const RetargetAim& a, const RetargetAim& b) { return a.joint < b.joint; });
  return r;
}

struct RetargetOptions {
  bool mirror = false;          ///< swap left and right (the character mirrors the performer)
  float min_confidence = 0.3f;  ///< below this a tracker joint counts as untracked
  /// A joint exactly at (0,0,0) counts as untracked: how Kinect SDKs report "not tracked" in
  /// files without confidences (UTKinect); the tracker sits at the origin of its own frame.
  bool origin_untracked = true;
  double twist_bend_min = 0.15; ///< rad: below this limb bend the twist is not taken from the bend plane
  double twist_bend_full = 0.5; ///< rad: from this bend on it is taken fully
};

/// Result of calibration: sensor -> calibrated space, scale, limb lengths, floor.
struct RetargetCalibration {
  bool valid = false;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< R: sensor -> calibrated (up +Y, forward +Z)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();        ///< performer hip midpoint at calibration (sensor)
  double scale = 1.0;            ///< character height / performer height
  double performer_height = 0;   ///< head point over the foot points, metres
  double floor = 0;              ///< calibrated-space height of the floor (below the hip midpoint: negative)
  double foot_height = 0;        ///< calibrated-space height of the foot points at calibration
  std::array<double, kTrackerJointCount> limb_length{};  ///< performer bone parent->j lengths
};

namespace detail {
/// Rotation whose columns are (x, y, z): y = up, x = side made orthogonal to y, z = x cross y.
inline Eigen::Quaterniond frame_from_lines(const Eigen::Vector3d& side, const Eigen::Vector3d& up,
                                           const Eigen::Quaterniond& fallback) {
  const Eigen::Vector3d y = safe_normalized(up, Eigen::Vector3d::Zero());
  if (y.isZero()) return fallback;
  Eigen::Vector3d x = side - side.dot(y) * y;
  if (x.norm() < 1e-9) return fallback;
  x.normalize();
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = y;
  m.col(2) = x.cross(y);
  return Eigen::Quaterniond(m).normalized();
}
inline int mirror_joint(int j) {
  switch (j) {
    case kLeftShoulder: return kRightShoulder; case kRightShoulder: return kLeftShoulder;
    case kLeftElbow: return kRightElbow; case kRightElbow: return kLeftElbow;
    case kLeftHand: return kRightHand; case kRightHand: return kLeftHand;
    case kLeftHip: return kRightHip; case kRightHip: return kLeftHip;
    case kLeftKnee: return kRightKnee; case kRightKnee: return kLeftKnee;
    case kLeftFoot: return kRightFoot; case kRightFoot: return kLeftFoot;
    default: return j;
  }
}
/// q^t for a unit quaternion (slerp from identity).
inline Eigen::Quaterniond qpow(const Eigen::Quaterniond& q, double t) {
  return Eigen::Quaterniond::Identity().slerp(t, q).normalized();
}
}  // namespace detail

/// Performer positions -> character rotations. Construct once per character (allocates), then
/// update() and solve() every frame (no allocation).
class Retargeter {
 public:
  Retargeter(const Skeleton& character, RetargetRig rig, RetargetOptions opt = {})
      : skel_(character), rig_(std::move(rig)), opt_(opt) {
    skel_.validate();
    const int n = skel_.size();
    aim_of_.assign(n, -1);
    spine_index_.assign(n, -1);
    global_.resize(n);
    for (std::size_t k = 0; k < rig_.spine.size(); ++k) {
      const int j = rig_.spine[k];
      const int expect = k == 0 ? rig_.pelvis : rig_.spine[k - 1];
      if (j <= 0 || j >= n || skel_.parents[j] != expect)
        throw Error("RetargetRig: spine joint " + std::to_string(j) + " is not a child of the previous spine joint");
      spine_index_[j] = static_cast<int>(k);
    }
    if (rig_.spine.empty()) throw Error("RetargetRig: no spine joints");
    for (std::size_t k = 0; k < rig_.aims.size(); ++k) {
      const int j = rig_.aims[k].joint;
      if (j <= 0 || j >= n) throw Error("RetargetRig: aim joint out of range");
      aim_of_[j] = static_cast<int>(k);
    }
    // The character's own tracker points at rest.
    std::vector<Eigen::Vector3d> p(n);
    std::vector<Eigen::Quaterniond> q(n);
    Pose rest = Pose::rest(skel_);
    forward_kinematics(skel_, rest, p.data(), q.data());
    rig_.points.apply(p.data(), nullptr, rest_pt_.data(), nullptr, q.data(), &skel_);
    hip_mid_rest_ = 0.5 * (rest_pt_[kLeftHip] + rest_pt_[kRightHip]);
    root_from_hips_ = p[0] - hip_mid_rest_;
    const Eigen::Vector3d feet = 0.5 * (rest_pt_[kLeftFoot] + rest_pt_[kRightFoot]);
    char_height_ = rest_pt_[kHead].y() - feet.y();
    const double lowest = lowest_rest_point(p, q);
    foot_rest_height_ = feet.y() - lowest;
    stand_hip_height_ = hip_mid_rest_.y() - lowest;
    if (!(char_height_ > 1e-3)) throw Error("Retargeter: character head is not above its feet at rest");
    const Eigen::Quaterniond I = Eigen::Quaterniond::Identity();
    C_[0] = detail::frame_from_lines(rest_pt_[kLeftHip] - rest_pt_[kRightHip], rest_pt_[kTorso] - hip_mid_rest_, I);
    C_[1] = detail::frame_from_lines(rest_pt_[kLeftShoulder] - rest_pt_[kRightShoulder],
                                     rest_pt_[kNeck] - rest_pt_[kTorso], I);
    const int na = static_cast<int>(rig_.aims.size());
    d_rest_.resize(na);
    v_rest_.resize(na);
    n_rest_.resize(na);
    d_body_.resize(na);
    n_body_.resize(na);
    bend_w_.assign(na, 0.0);
    for (int k = 0; k < na; ++k) {
      const RetargetAim& a = rig_.aims[k];
      const Eigen::Quaterniond& C = C_[static_cast<int>(a.anchor)];
      d_rest_[k] = C.conjugate() * detail::safe_normalized(rest_pt_[a.to] - rest_pt_[a.from], Eigen::Vector3d::UnitY());
      v_rest_[k] = rest_pt_[a.to] - p[a.joint];  // in the joint's rest frame (= world at rest)
      n_rest_[k] = detail::safe_normalized(v_rest_[k].cross(a.bend_dir), Eigen::Vector3d::Zero());
      d_body_[k] = d_rest_[k];
      n_body_[k] = Eigen::Vector3d::Zero();
    }
    F_[0] = C_[0];
    F_[1] = C_[1];
    q_.fill(Eigen::Vector3d::Zero());
    for (int j = 0; j < kTrackerJointCount; ++j) q_[j] = rest_pt_[j] - hip_mid_rest_;
    tracked_.fill(false);
  }

  const Skeleton& skeleton() const { return skel_; }
  const RetargetRig& rig() const { return rig_; }
  const RetargetOptions& options() const { return opt_; }
  RetargetOptions& options() { return opt_; }
  const RetargetCalibration& calibration() const { return cal_; }
  void set_calibration(const RetargetCalibration& c) { cal_ = c; }

  /// Character height (head point over foot points at rest) and the foot points' rest height
  /// above the lowest point of the rest skeleton (the sole).
  double character_height() const { return char_height_; }
  double foot_rest_height() const { return foot_rest_height_; }
  /// Height of the hip midpoint above the sole when the character stands at rest.
  double stand_hip_height() const { return stand_hip_height_; }
  /// The character's own tracker points at rest (world, rest root position).
  const Eigen::Vector3d& rest_point(int tracker_joint) const { return rest_pt_[tracker_joint]; }

  /// Calibrates from frames of a neutral stance (offline; the mean over the frames of every
  /// tracked joint): up = foot midpoint -> neck, side = hip line + shoulder line, the height
  /// ratio, limb lengths and the floor. Throws puppetry::Error when a needed joint is never tracked.
  void calibrate(const TrackerFrame* frames, int n) {
    std::array<Eigen::Vector3d, kTrackerJointCount> m;
    std::array<int, kTrackerJointCount> cnt{};
    m.fill(Eigen::Vector3d::Zero());
    std::array<double, kTrackerJointCount> len{};
    std::array<int, kTrackerJointCount> len_n{};
    for (int f = 0; f < n; ++f)
      for (int j = 0; j < kTrackerJointCount; ++j)
        if (tracked(frames[f], j)) {
          m[j] += frames[f].position[j];
          ++cnt[j];
          const int pj = tracker_joint_parent(j);
          if (pj >= 0 && tracked(frames[f], pj)) {
            len[j] += (frames[f].position[j] - frames[f].position[pj]).norm();
            ++len_n[j];
          }
        }
    for (int j = 0; j < kTrackerJointCount; ++j) {
      if (cnt[j] == 0) throw Error(std::string("Retargeter::calibrate: joint '") + tracker_joint_name(j) + "' never tracked");
      m[j] /= cnt[j];
    }
    RetargetCalibration c;
    const Eigen::Vector3d hips = 0.5 * (m[kLeftHip] + m[kRightHip]);
    const Eigen::Vector3d feet = 0.5 * (m[kLeftFoot] + m[kRightFoot]);
    const Eigen::Vector3d side = (m[kLeftHip] - m[kRightHip]) + (m[kLeftShoulder] - m[kRightShoulder]);
    const Eigen::Quaterniond F = detail::frame_from_lines(side, m[kNeck] - feet, Eigen::Quaterniond::Identity());
    c.rotation = F.conjugate().toRotationMatrix();
    c.origin = hips;
    const Eigen::Vector3d up = F * Eigen::Vector3d::UnitY();
    c.performer_height = (m[kHead] - feet).dot(up);
    if (!(c.performer_height > 0.1)) throw Error("Retargeter::calibrate: performer head is not above the feet");
    c.scale = char_height_ / c.performer_height;
    c.foot_height = (feet - hips).dot(up);
    c.floor = c.foot_height - foot_rest_height_ / c.scale;
    for (int j = 0; j < kTrackerJointCount; ++j) c.limb_length[j] = len_n[j] ? len[j] / len_n[j] : 0.0;
    c.valid = true;
    cal_ = c;
  }

  /// Reads one performer frame (no allocation): joints into calibrated space, body frames and
  /// bone directions. Untracked joints keep their last value.
  void update(const TrackerFrame& f) {
    const Eigen::Matrix3d& R = cal_.rotation;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      const int src = opt_.mirror ? detail::mirror_joint(j) : j;
      tracked_[j] = tracked(f, src);
      if (!tracked_[j]) continue;
      Eigen::Vector3d v = R * (f.position[src] - cal_.origin);
      if (opt_.mirror) v.x() = -v.x();
      q_[j] = v;
    }
    const bool hips = tracked_[kLeftHip] && tracked_[kRightHip];
    if (hips && tracked_[kTorso])
      F_[0] = detail::frame_from_lines(q_[kLeftHip] - q_[kRightHip], q_[kTorso] - hip_mid(), F_[0]);
    if (tracked_[kLeftShoulder] && tracked_[kRightShoulder] && tracked_[kNeck] && tracked_[kTorso])
      F_[1] = detail::frame_from_lines(q_[kLeftShoulder] - q_[kRightShoulder], q_[kNeck] - q_[kTorso], F_[1]);
    for (std::size_t k = 0; k < rig_.aims.size(); ++k) {
      const RetargetAim& a = rig_.aims[k];
      const Eigen::Quaterniond& F = F_[static_cast<int>(a.anchor)];
      if (tracked_[a.from] && tracked_[a.to]) {
        const Eigen::Vector3d d = q_[a.to] - q_[a.from];
        if (d.norm() > 1e-6) d_body_[k] = F.conjugate() * d.normalized();
      }
      if (a.bend_to >= 0 && tracked_[a.from] && tracked_[a.to] && tracked_[a.bend_to]) {
        const Eigen::Vector3d u1 = q_[a.to] - q_[a.from], u2 = q_[a.bend_to] - q_[a.to];
        const double bend = std::atan2(u1.cross(u2).norm(), u1.dot(u2));
        bend_w_[k] = std::clamp((bend - opt_.twist_bend_min) / std::max(1e-6, opt_.twist_bend_full - opt_.twist_bend_min), 0.0, 1.0);
        n_body_[k] = F.conjugate() * detail::safe_normalized(u1.cross(u2), Eigen::Vector3d::Zero());
      }
    }
  }

  /// Writes the retargeted performer pose into `out`, blended per joint with `base`:
  /// out.local[j] = slerp(base.local[j], performer[j], weights[j]) in topological order, so that
  /// each performer rotation is taken relative to the already composed parents (anchors). The root
  /// (weights[0]) is placed relative to the character's world anchor (position on the floor, yaw):
  /// the calibrated hip midpoint maps to anchor_pos + standing hip height, offsets scaled by s.
  /// `weights` may be null (all 1). No allocation.
  void solve(const Pose& base, const double* weights, Pose& out,
             const Eigen::Vector3d& anchor_pos = Eigen::Vector3d::Zero(),
             const Eigen::Quaterniond& anchor_yaw = Eigen::Quaterniond::Identity()) {
    const int n = skel_.size();
    if (out.size() != n) out.local.resize(static_cast<std::size_t>(n));
    auto w_of = [&](int j) { return weights ? weights[j] : 1.0; };
    // Root.
    {
      const double w = w_of(0);
      const Eigen::Quaterniond g_root = (anchor_yaw * F_[0] * C_[0].conjugate()).normalized();
      const Eigen::Vector3d hips = point_from(hip_mid(), anchor_pos, anchor_yaw);
      const Eigen::Vector3d root = hips + g_root * root_from_hips_;
      out.local[0] = base.local[0].slerp(w, g_root).normalized();
      out.root = (1.0 - w) * base.root + w * root;
      global_[0] = out.local[0];
    }
    Eigen::Quaterniond spine_step = Eigen::Quaterniond::Identity();
    for (int j = 1; j < n; ++j) {
      const int parent = skel_.parents[j];
      const double w = w_of(j);
      if (spine_index_[j] == 0) {
        // G_chest relative to the composed pelvis, spread evenly over the spine joints.
        const Eigen::Quaterniond g_pel = global_[rig_.pelvis];
        const Eigen::Quaterniond g_chest = g_pel * C_[0] * F_[0].conjugate() * F_[1] * C_[1].conjugate();
        const Eigen::Quaterniond g_start = global_[parent];
        spine_step = detail::qpow((g_start.conjugate() * g_chest).normalized(), 1.0 / rig_.spine.size());
      }
      Eigen::Quaterniond local = base.local[j];
      if (w > 0.0) {
        Eigen::Quaterniond perf = base.local[j];
        if (spine_index_[j] >= 0) {
          perf = spine_step;
        } else if (aim_of_[j] >= 0) {
          perf = aim_local(aim_of_[j], global_[parent], base.local[j]);
        }
        local = w >= 1.0 ? perf : base.local[j].slerp(w, perf);
      }
      out.local[j] = local.normalized();
      global_[j] = (global_[parent] * out.local[j]).normalized();
    }
  }

  /// Performer joint j in the character's space (calibrated, scaled by the height ratio, the
  /// calibrated hip midpoint at the character's standing hip height above anchor_pos).
  Eigen::Vector3d point(int j, const Eigen::Vector3d& anchor_pos = Eigen::Vector3d::Zero(),
                        const Eigen::Quaterniond& anchor_yaw = Eigen::Quaterniond::Identity()) const {
    return point_from(q_[j], anchor_pos, anchor_yaw);
  }
  /// Height of performer foot (kLeftFoot / kRightFoot) above its calibrated height, in character
  /// metres (> 0: lifted; both feet lifted: the performer jumps).
  double foot_lift(int foot) const { return cal_.scale * (q_[foot].y() - cal_.foot_height); }
  /// Performer body frame (pelvis or chest) in calibrated space, and the character's at rest.
  const Eigen::Quaterniond& body_frame(Anchor a) const { return F_[static_cast<int>(a)]; }
  const Eigen::Quaterniond& rest_body_frame(Anchor a) const { return C_[static_cast<int>(a)]; }
  /// Whether tracker joint j was tracked in the last update.
  bool joint_tracked(int j) const { return tracked_[j]; }
  /// Performer heading in calibrated space (radians about +Y, 0 = facing the calibration
  /// forward), from the hip and shoulder lines together: forward = (side x up) on the floor.
  double heading() const {
    const Eigen::Vector3d side = (q_[kLeftHip] - q_[kRightHip]) + (q_[kLeftShoulder] - q_[kRightShoulder]);
    const Eigen::Vector3d z = side.cross(Eigen::Vector3d::UnitY());
    if (z.x() * z.x() + z.z() * z.z() < 1e-12) {
      const Eigen::Vector3d zp = F_[0] * Eigen::Vector3d::UnitZ();
      return std::atan2(zp.x(), zp.z());
    }
    return std::atan2(z.x(), z.z());
  }

 private:
  bool tracked(const TrackerFrame& f, int j) const {
    return j < f.joint_count && f.tracked(j) && f.confidence[j] >= opt_.min_confidence &&
           !(opt_.origin_untracked && f.position[j].x() == 0.0 && f.position[j].y() == 0.0 && f.position[j].z() == 0.0);
  }
  Eigen::Vector3d hip_mid() const { return 0.5 * (q_[kLeftHip] + q_[kRightHip]); }
  Eigen::Vector3d point_from(const Eigen::Vector3d& q, const Eigen::Vector3d& anchor_pos,
                             const Eigen::Quaterniond& anchor_yaw) const {
    return anchor_pos + Eigen::Vector3d(0, stand_hip_height_, 0) + anchor_yaw * (cal_.scale * q);
  }
  double lowest_rest_point(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Quaterniond>& q) const {
    double lo = p[0].y();
    for (int j = 0; j < skel_.size(); ++j) lo = std::min({lo, p[j].y(), tip_position(skel_, j, p.data(), q.data()).y()});
    return lo;
  }
  /// Local rotation of aim k's joint given its parent's composed orientation.
  Eigen::Quaterniond aim_local(int k, const Eigen::Quaterniond& g_parent, const Eigen::Quaterniond& base_local) const {
    const RetargetAim& a = rig_.aims[k];
    const int ai = static_cast<int>(a.anchor);
    const int anchor_joint = a.anchor == Anchor::Pelvis ? rig_.pelvis : rig_.spine.back();
    const Eigen::Quaterniond body = global_[anchor_joint] * C_[ai];  // character body frame, composed
    const Eigen::Quaterniond swing = detail::rotation_between(d_rest_[k], d_body_[k]);
    const Eigen::Vector3d target = body * (swing * (C_[ai].conjugate() * v_rest_[k]));
    const Eigen::Quaterniond g0 = g_parent * base_local;
    Eigen::Quaterniond g = (detail::rotation_between(g0 * v_rest_[k], target) * g0).normalized();
    if (bend_w_[k] > 0.0 && !n_rest_[k].isZero()) {
      // Twist about the bone so the character's bend normal meets the performer's.
      const Eigen::Vector3d axis = detail::safe_normalized(target, Eigen::Vector3d::UnitY());
      Eigen::Vector3d have = g * n_rest_[k], want = body * n_body_[k];
      have -= have.dot(axis) * axis;
      want -= want.dot(axis) * axis;
      if (have.norm() > 1e-6 && want.norm() > 1e-6) {
        const double ang = std::atan2(axis.dot(have.cross(want)), have.dot(want));
        g = (Eigen::Quaterniond(Eigen::AngleAxisd(bend_w_[k] * ang, axis)) * g).normalized();
      }
    }
    return (g_parent.conjugate() * g).normalized();
  }

  Skeleton skel_;
  RetargetRig rig_;
  RetargetOptions opt_;
  RetargetCalibration cal_;
  std::vector<int> aim_of_, spine_index_;
  std::vector<Eigen::Quaterniond> global_;
  std::array<Eigen::Vector3d, kTrackerJointCount> rest_pt_;
  Eigen::Vector3d hip_mid_rest_, root_from_hips_;
  double char_height_ = 1.0, foot_rest_height_ = 0.0, stand_hip_height_ = 0.0;
  Eigen::Quaterniond C_[2], F_[2];  ///< character rest body frames, performer body frames (pelvis, chest)
  std::vector<Eigen::Vector3d> d_rest_, v_rest_, n_rest_, d_body_, n_body_;
  std::vector<double> bend_w_;
  std::array<Eigen::Vector3d, kTrackerJointCount> q_;
  std::array<bool, kTrackerJointCount> tracked_;
};

}  // namespace puppetry
