// puppetry — performer simulator: plays a Clip as if a body tracker saw it (paper Sect. 6.1: the
// Kinect performer, adults or children; Sect. 4.4: the hybrid case, one body part doing
// something else), with
// documented, seeded tracker defects, so recogniser and controller can be tested on streams
// whose truth is known.
//
// Per output frame k (times k / rate, the clip resampled by Clip::sample's slerp/lerp):
//   1. forward kinematics of the clip's pose, mapped onto the output joint set: the 15 tracker
//      joints (cmu_map), Kinect v1's 20 (cmu_to_kinect_v1_map) or Kinect v2's 25
//      (cmu_to_kinect_v2_map); any other skeleton works with a JointMap passed in;
//   2. splice (optional): the joints of one body part come from a second clip B, placed relative
//      to the part's anchor joint (shoulder for an arm, hip for a leg, neck for the head) in the
//      root frame: p = pA(anchor) + RA * RB^-1 * (pB(j) - pB(anchor)), RA/RB the root joints'
//      world orientations; so B's arm (its reach, its angles relative to B's pelvis) sits on
//      A's body;
//   3. in_place (optional): the root's horizontal travel since frame 0 is removed (a performer
//      mimicking on the spot);
//   4. scale: every position about the floor point under the root, f = (root.x, floor_y,
//      root.z): p' = f + scale * (p - f) (0.6: a child; the root's path is not scaled);
//   5. offset, then the sensor transform (world -> sensor, e.g. sensor_pose() for a tilted
//      sensor; identity by default);
//   6. tracker defects, each from its own random stream derived from `seed` (a portable
//      xoshiro256** generator and Box-Muller, so a seed gives the same stream on every platform
//      and switching one defect on does not change the others):
//        noise    Gaussian, standard deviation `noise` metres per coordinate (or joint_noise[j]),
//                 independent per joint and frame;
//        jitter   the frame is sampled at t = k/rate + e, e Gaussian with sd `jitter` seconds,
//                 clamped to +-0.45/rate so times keep increasing; the timestamp is that t;
//        dropouts per joint, spans start at `dropout_rate` per second (Poisson) and last an
//                 exponential time of mean `dropout_duration` s; plus explicit `dropouts`. In a
//                 span the joint's confidence is 0 and its position holds the last tracked one;
//        confidence  per-joint confidence of tracked joints (default 1).
// next() does not allocate.
#pragma once

#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/clip.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace puppetry {

namespace detail {
/// An empty map from a CMU skeleton's joints onto `target`.
inline JointMap cmu_source_map(const Skeleton& s, const JointSet& target) {
  JointMap m;
  m.source.name = "cmu";
  m.source.joints = s.names;
  m.source.parents = s.parents;
  m.target = target;
  return m;
}

/// The 16 limb joints Kinect v1 and v2 share (indices 4-19 of both: shoulder, elbow, wrist,
/// hand left then right; hip, knee, ankle, foot left then right), from the CMU bones.
inline void append_cmu_limb_entries(const Skeleton& s, std::vector<JointSource>& out) {
  auto at = [&](const char* n) { return s.at(n); };
  for (const char* side : {"l", "r"})
    for (const char* bone : {"humerus", "radius", "wrist", "hand"})
      out.push_back({at((std::string(side) + bone).c_str())});
  for (const char* side : {"l", "r"}) {
    const std::string l(side);
    out.push_back({at((l + "femur").c_str())});
    out.push_back({at((l + "tibia").c_str())});
    out.push_back({at((l + "foot").c_str())});
    out.push_back({at((l + "foot").c_str()), -1, 0.5, true});
  }
}
}  // namespace detail

/// CMU ASF skeleton (bone names as cmu_bone_names()) onto Kinect v1's 20 joints (the source set
/// of kinect_v1_map(), so the result maps on to the 15 tracker joints like a real Kinect v1).
/// HipCenter = root (pelvis); Spine = middle of `lowerback` (Kinect's Spine sits 6-7 cm above
/// HipCenter); ShoulderCenter = start of `lowerneck`; Head = middle of `head`; Shoulder, Elbow,
/// Wrist, Hand = starts of `humerus`, `radius`, `wrist`, `hand`; Hip, Knee, Ankle = starts of
/// `femur`, `tibia`, `foot`; Foot = middle of `foot`. Same definitions as cmu_map() where the
/// sets overlap. Throws puppetry::Error naming a missing bone. Needs orientations and the
/// skeleton in apply() (tip entries).
inline JointMap cmu_to_kinect_v1_map(const Skeleton& s) {
  auto at = [&](const char* n) { return s.at(n); };
  JointMap m = detail::cmu_source_map(s, kinect_v1_map().source);
  m.entries = {{0}, {at("lowerback"), -1, 0.5, true}, {at("lowerneck")}, {at("head"), -1, 0.5, true}};
  detail::append_cmu_limb_entries(s, m.entries);
  m.validate();
  return m;
}

/// CMU ASF skeleton onto Kinect v2's 25 joints (the source set of kinect_v2_map()). As the v1 map,
/// with SpineBase = root, SpineMid = start of `thorax`, SpineShoulder = start of `lowerneck`,
/// Neck = start of `upperneck`, HandTip = end of `fingers`, Thumb = end of `thumb`.
inline JointMap cmu_to_kinect_v2_map(const Skeleton& s) {
  auto at = [&](const char* n) { return s.at(n); };
  JointMap m = detail::cmu_source_map(s, kinect_v2_map().source);
  m.entries = {{0}, {at("thorax")}, {at("upperneck")}, {at("head"), -1, 0.5, true}};
  detail::append_cmu_limb_entries(s, m.entries);
  m.entries.insert(m.entries.end(), {{at("lowerneck")},
                                     {at("lfingers"), -1, 1.0, true},
                                     {at("lthumb"), -1, 1.0, true},
                                     {at("rfingers"), -1, 1.0, true},
                                     {at("rthumb"), -1, 1.0, true}});
  m.validate();
  return m;
}

/// Joint sets the simulator can produce from a CMU skeleton.
enum class SimulatedJointSet { kTracker15, kKinectV1, kKinectV2 };

/// The map from a CMU skeleton onto a simulated joint set.
inline JointMap cmu_to_joint_set_map(const Skeleton& s, SimulatedJointSet set) {
  switch (set) {
    case SimulatedJointSet::kKinectV1: return cmu_to_kinect_v1_map(s);
    case SimulatedJointSet::kKinectV2: return cmu_to_kinect_v2_map(s);
    default: return cmu_map(s);
  }
}

/// Anchor joint and moved joints of a body part in a joint set ("tracker15", "kinect_v1",
/// "kinect_v2"), for splicing. Returns false when the set or part is not known (the torso
/// cannot be spliced: it is what the other parts hang on).
inline bool splice_joints(const JointSet& set, int part, int& anchor, JointMask& moved) {
  struct Entry {
    int part;
    const char* anchor;
    const char* moved[6];
  };
  static const Entry tracker[] = {
      {kBodyHead, "neck", {"head"}},
      {kBodyLeftArm, "left_shoulder", {"left_elbow", "left_hand"}},
      {kBodyRightArm, "right_shoulder", {"right_elbow", "right_hand"}},
      {kBodyLeftLeg, "left_hip", {"left_knee", "left_foot"}},
      {kBodyRightLeg, "right_hip", {"right_knee", "right_foot"}}};
  static const Entry kinect[] = {
      {kBodyHead, "ShoulderCenter", {"Head"}},
      {kBodyHead, "SpineShoulder", {"Neck", "Head"}},
      {kBodyLeftArm, "ShoulderLeft", {"ElbowLeft", "WristLeft", "HandLeft", "HandTipLeft", "ThumbLeft"}},
      {kBodyRightArm, "ShoulderRight", {"ElbowRight", "WristRight", "HandRight", "HandTipRight", "ThumbRight"}},
      {kBodyLeftLeg, "HipLeft", {"KneeLeft", "AnkleLeft", "FootLeft"}},
      {kBodyRightLeg, "HipRight", {"KneeRight", "AnkleRight", "FootRight"}}};
  const bool is_tracker = set.find("right_shoulder") >= 0;
  const Entry* table = is_tracker ? tracker : kinect;
  const int n = is_tracker ? 5 : 6;
  for (int e = 0; e < n; ++e) {
    if (table[e].part != part) continue;
    const int a = set.find(table[e].anchor);
    if (a < 0) continue;
    JointMask m = 0;
    for (const char* name : table[e].moved) {
      if (!name) break;
      const int j = set.find(name);
      if (j >= 0) m |= JointMask(1) << j;
    }
    if (!m) continue;
    anchor = a;
    moved = m;
    return true;
  }
  return false;
}

/// A joint's explicit dropout span: confidence 0 for begin <= t < end (seconds).
struct Dropout {
  int joint = 0;
  double begin = 0.0, end = 0.0;
};

struct SimulatorOptions {
  SimulatedJointSet joint_set = SimulatedJointSet::kTracker15;
  double rate = 30.0;              ///< output frames per second
  double duration = -1.0;          ///< seconds to play (< 0: the clip's duration)
  bool loop = false;               ///< loop the clip (with duration, for long streams)
  std::uint64_t seed = 1;
  double noise = 0.0;              ///< Gaussian sd per coordinate, metres
  std::vector<double> joint_noise; ///< per-joint sd (overrides `noise` when not empty)
  double jitter = 0.0;             ///< timestamp jitter sd, seconds (clamped to 0.45/rate)
  double dropout_rate = 0.0;       ///< random dropout spans started per joint per second
  double dropout_duration = 0.2;   ///< mean random dropout length, seconds
  std::vector<Dropout> dropouts;   ///< explicit spans
  std::vector<float> confidence;   ///< per-joint confidence when tracked (empty: 1)
  double scale = 1.0;              ///< performer size about the floor point under the root
  double floor_y = 0.0;            ///< the clip's floor height
  bool in_place = false;           ///< remove the root's horizontal travel
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();        ///< world translation (before sensor)
  Eigen::Isometry3d sensor = Eigen::Isometry3d::Identity();  ///< world -> sensor coordinates
  // Splice: body part `splice_part` (BodyPart; -1: none) from `splice_clip`, sampled at
  // t + splice_offset (looped when splice_loop).
  const Clip* splice_clip = nullptr;
  int splice_part = -1;
  double splice_offset = 0.0;
  bool splice_loop = true;
};

/// World -> sensor transform of a sensor `height` metres above the floor at the origin, looking
/// along -Z and pitched down by `tilt_deg` degrees, giving coordinates in puppetry's convention
/// as a tilted Kinect would (what the dataset readers return before tilt correction).
inline Eigen::Isometry3d sensor_pose(double height, double tilt_deg) {
  const double th = tilt_deg * 3.14159265358979323846 / 180.0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-th, Eigen::Vector3d::UnitX()).toRotationMatrix();  // sensor axes in world
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R.transpose();
  T.translation() = -(R.transpose() * Eigen::Vector3d(0, height, 0));
  return T;
}

namespace detail {
/// xoshiro256** seeded by splitmix64: small, fast, the same on every platform.
struct Rng {
  std::uint64_t s[4];
  explicit Rng(std::uint64_t seed = 1) { reseed(seed); }
  void reseed(std::uint64_t seed) {
    for (auto& v : s) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      v = z ^ (z >> 31);
    }
    has_spare = false;
  }
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t next() {
    const std::uint64_t r = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return r;
  }
  /// Uniform in (0, 1).
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
  /// Standard normal (Box-Muller).
  double normal() {
    if (has_spare) {
      has_spare = false;
      return spare;
    }
    const double u = uniform(), v = uniform();
    const double r = std::sqrt(-2.0 * std::log(u)), a = 6.283185307179586 * v;
    spare = r * std::sin(a);
    has_spare = true;
    return r * std::cos(a);
  }
  double spare = 0.0;
  bool has_spare = false;
};
}  // namespace detail

/// Plays a Clip as a tracker would see it; a skeleton source (skeleton_source.hpp).
class PerformerSimulator {
 public:
  /// `clip` (and options.splice_clip) must outlive the simulator. With `map` null the clip's
  /// skeleton must be a CMU ASF skeleton (bone names as cmu_bone_names()); otherwise `map` maps
  /// the clip's skeleton onto the output joint set (and options.joint_set is ignored). Throws
  /// puppetry::Error on invalid options.
  explicit PerformerSimulator(const Clip& clip, SimulatorOptions options = {}, const JointMap* map = nullptr)
      : clip_(&clip), opt_(std::move(options)) {
    if (clip.frame_count() == 0) throw Error("PerformerSimulator: clip '" + clip.name + "' has no frames");
    if (!(opt_.rate > 0) || !std::isfinite(opt_.rate)) throw Error("PerformerSimulator: rate must be positive");
    map_ = map ? *map : cmu_to_joint_set_map(clip.skeleton, opt_.joint_set);
    map_.validate();
    if (map_.source.size() != clip.skeleton.size())
      throw Error("PerformerSimulator: map '" + map_.source.name + "' does not fit clip '" + clip.name + "'");
    n_out_ = map_.target.size();
    if (n_out_ > TrackerFrame::kMaxJoints) throw Error("PerformerSimulator: output joint set over 32 joints");
    const double dur = opt_.duration >= 0 ? opt_.duration : clip.duration();
    frames_ = static_cast<long>(std::floor(dur * opt_.rate + 1e-9)) + 1;
    if (!opt_.joint_noise.empty() && static_cast<int>(opt_.joint_noise.size()) != n_out_)
      throw Error("PerformerSimulator: joint_noise needs " + std::to_string(n_out_) + " values");
    if (!opt_.confidence.empty() && static_cast<int>(opt_.confidence.size()) != n_out_)
      throw Error("PerformerSimulator: confidence needs " + std::to_string(n_out_) + " values");
    for (const auto& d : opt_.dropouts)
      if (d.joint < 0 || d.joint >= n_out_) throw Error("PerformerSimulator: dropout names joint " + std::to_string(d.joint));
    if (!(opt_.scale > 0)) throw Error("PerformerSimulator: scale must be positive");
    pose_ = Pose(clip.skeleton.size());
    pa_.resize(clip.skeleton.size());
    qa_.resize(clip.skeleton.size());
    if (opt_.splice_clip) {
      const Clip& b = *opt_.splice_clip;
      if (b.frame_count() == 0) throw Error("PerformerSimulator: splice clip '" + b.name + "' has no frames");
      map_b_ = map ? *map : cmu_to_joint_set_map(b.skeleton, opt_.joint_set);
      if (map_b_.source.size() != b.skeleton.size() || map_b_.target.size() != n_out_)
        throw Error("PerformerSimulator: map does not fit splice clip '" + b.name + "'");
      if (!splice_joints(map_.target, opt_.splice_part, anchor_, moved_))
        throw Error("PerformerSimulator: cannot splice body part '" + std::string(body_part_name(opt_.splice_part)) +
                    "' on joint set '" + map_.target.name + "'");
      pose_b_ = Pose(b.skeleton.size());
      pb_.resize(b.skeleton.size());
      qb_.resize(b.skeleton.size());
    }
    rewind();
  }

  bool next(TrackerFrame& f) {
    if (k_ >= frames_) return false;
    double t = static_cast<double>(k_) / opt_.rate;
    if (opt_.jitter > 0) {
      const double lim = 0.45 / opt_.rate;
      t += std::clamp(opt_.jitter * rng_jitter_.normal(), -lim, lim);
      t = std::max(t, 0.0);
    }
    pose_frame(t, clean_);
    f.time = t;
    f.joint_count = n_out_;
    const double dt = 1.0 / opt_.rate;
    for (int j = 0; j < n_out_; ++j) {
      // dropouts
      bool out = false;
      if (opt_.dropout_rate > 0) {
        if (t >= drop_until_[j] && rng_drop_.uniform() < opt_.dropout_rate * dt)
          drop_until_[j] = t - opt_.dropout_duration * std::log(rng_drop_.uniform());
        out = t < drop_until_[j];
      }
      for (const auto& d : opt_.dropouts)
        if (d.joint == j && t >= d.begin && t < d.end) out = true;
      Eigen::Vector3d p = clean_.position[j];
      const double sd = opt_.joint_noise.empty() ? opt_.noise : opt_.joint_noise[j];
      if (sd > 0) {
        const double nx = rng_noise_.normal(), ny = rng_noise_.normal(), nz = rng_noise_.normal();
        p += sd * Eigen::Vector3d(nx, ny, nz);
      }
      if (out) {
        f.position[j] = held_[j];
        f.confidence[j] = 0.0f;
      } else {
        f.position[j] = p;
        held_[j] = p;
        f.confidence[j] = opt_.confidence.empty() ? 1.0f : opt_.confidence[j];
      }
    }
    for (int j = n_out_; j < TrackerFrame::kMaxJoints; ++j) {
      f.position[j].setZero();
      f.confidence[j] = 0.0f;
    }
    ++k_;
    return true;
  }

  const JointSet& joints() const { return map_.target; }
  double nominal_rate() const { return opt_.rate; }
  /// Restarts the stream; with the same seed it repeats exactly.
  void rewind() {
    k_ = 0;
    rng_noise_.reseed(opt_.seed * 4 + 1);
    rng_jitter_.reseed(opt_.seed * 4 + 2);
    rng_drop_.reseed(opt_.seed * 4 + 3);
    drop_until_.fill(-std::numeric_limits<double>::infinity());
    clip_->sample(0.0, pose_, opt_.loop);
    root0_ = pose_.root;
    for (auto& h : held_) h.setZero();
  }
  /// Frames the stream holds.
  long frame_count() const { return frames_; }
  /// The last frame before noise and dropouts (positions after splice, scale, sensor).
  const TrackerFrame& clean() const { return clean_; }
  const JointMap& map() const { return map_; }
  const SimulatorOptions& options() const { return opt_; }

  /// The floor plane y = floor_y as [a,b,c,d] in sensor coordinates (for a recording header).
  Eigen::Vector4d floor_plane() const {
    const Eigen::Vector3d n = opt_.sensor.linear() * Eigen::Vector3d::UnitY();
    const Eigen::Vector3d p = opt_.sensor * Eigen::Vector3d(0, opt_.floor_y, 0);
    return Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(p));
  }

  /// Clean joint positions at time t (no defects) into `out`.
  void pose_frame(double t, TrackerFrame& out) {
    clip_->sample(t, pose_, opt_.loop);
    forward_kinematics(clip_->skeleton, pose_, pa_.data(), qa_.data());
    out.time = t;
    out.joint_count = n_out_;
    map_.apply(pa_.data(), nullptr, out.position.data(), out.confidence.data(), qa_.data(), &clip_->skeleton);
    const Eigen::Vector3d root = pose_.root;
    if (opt_.splice_clip) {
      const Clip& b = *opt_.splice_clip;
      b.sample(t + opt_.splice_offset, pose_b_, opt_.splice_loop);
      forward_kinematics(b.skeleton, pose_b_, pb_.data(), qb_.data());
      map_b_.apply(pb_.data(), nullptr, bpos_.data(), bconf_.data(), qb_.data(), &b.skeleton);
      const Eigen::Matrix3d R = (qa_[0].normalized() * qb_[0].normalized().conjugate()).toRotationMatrix();
      for (int j = 0; j < n_out_; ++j)
        if (moved_ & (JointMask(1) << j)) out.position[j] = out.position[anchor_] + R * (bpos_[j] - bpos_[anchor_]);
    }
    Eigen::Vector3d shift = opt_.offset;
    if (opt_.in_place) {
      shift -= Eigen::Vector3d(root.x() - root0_.x(), 0, root.z() - root0_.z());
    }
    const Eigen::Vector3d f(root.x(), opt_.floor_y, root.z());
    for (int j = 0; j < n_out_; ++j) {
      Eigen::Vector3d p = out.position[j];
      if (opt_.scale != 1.0) p = f + opt_.scale * (p - f);
      out.position[j] = opt_.sensor * (p + shift);
      out.confidence[j] = 1.0f;
    }
  }

 private:
  const Clip* clip_;
  SimulatorOptions opt_;
  JointMap map_, map_b_;
  int n_out_ = 0;
  long frames_ = 0, k_ = 0;
  Pose pose_, pose_b_;
  std::vector<Eigen::Vector3d> pa_, pb_;
  std::vector<Eigen::Quaterniond> qa_, qb_;
  std::array<Eigen::Vector3d, TrackerFrame::kMaxJoints> bpos_{}, held_{};
  std::array<float, TrackerFrame::kMaxJoints> bconf_{};
  std::array<double, TrackerFrame::kMaxJoints> drop_until_{};
  int anchor_ = -1;
  JointMask moved_ = 0;
  Eigen::Vector3d root0_ = Eigen::Vector3d::Zero();
  TrackerFrame clean_;
  detail::Rng rng_noise_, rng_jitter_, rng_drop_;
};

}  // namespace puppetry
