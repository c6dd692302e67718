// puppetry — tracker model (offline): what a body tracker delivers of a motion, applied to the
// database's clean 15-joint frames so the recogniser's per-part and DM thresholds can be
// calibrated in tracker space (issue 12 item 2; DESIGN.md "Real trackers"; paper Sect. 6.1, the
// Kinect performer). The defaults are MEASURED on the shared Kinect recordings (UTKinect + MSR
// Action3D standing / still frames, puppetry-tracker-noise; values and command in
// docs/tracker-model.md).
//
// One simulated copy of a clip (simulate_tracker), each defect from its own seeded stream:
//   joints   (optional, `joint_definitions`) the tracker's joint definitions: the clip's
//            standing pose mapped onto the tracker's mean standing pose (trunk joint offsets in
//            the heading frame, limb segment length ratios: PerformerCalibration::apply from
//            the database's idle pose to the tracker's; tracker_joint_definitions()), so the
//            copy's neck, shoulders and hips sit where a Kinect puts them;
//   size     the whole body scaled about the floor point under the root by s ~ N(1, height_sd)
//            (clamped to +-2.5 sd): adults of different heights;
//   bones    every limb segment (upper arm, forearm, thigh, shank; left and right alike) and the
//            neck-head segment scaled by its own factor ~ N(1, bone_sd), the chain rebuilt from
//            the root (tracker_joint_parent) as PerformerCalibration::apply does;
//   tilt     the residual sensor tilt the standing calibration leaves: a rotation about the
//            sensor's x axis by N(0, tilt_sd_deg) about the floor point under the root;
//   noise    per joint and axis an AR(1) process (the measured standing spectra are red: about
//            80 % of the variance is below 1 Hz), n_k = a n_{k-1} + sqrt(1 - a^2) sd e_k, sd and
//            a per joint and axis as measured (joint_noise, joint_ar1); the torso's process
//            moves the whole body, every other joint's is added relative to it;
//   dropouts per limb joint (never the torso: the real pipeline resets on it), spans start at
//            `dropout_rate` per second and last an exponential time of mean
//            `dropout_duration`; the joint holds its last position at confidence 0.
// add_tracker_copies() adds `copies` simulated copies of every clip of a MotionDatabase as
// performer clips (add_frames: tracker examples keep their root travel, as real walks do), each
// under the subject of the clip it copies, so calibrate_performer_thresholds() compares a copy
// with the other subjects' windows only. Returns the clips added.
#pragma once

#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/input/performer_simulator.hpp>
#include <puppetry/input/performer_space.hpp>
#include <puppetry/recognition/motion_database.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace puppetry {

/// The tracker defects; defaults measured on the shared Kinect v1 recordings (see the header).
struct TrackerModel {
  /// Per TrackerJoint and axis (x, y, z after tilt correction), sd of the standing residual, m:
  /// the torso's is absolute and moves every joint (sway, the tracker's common error); every
  /// other joint's is relative to the torso.
  std::array<Eigen::Vector3d, kTrackerJointCount> joint_noise;
  /// Per TrackerJoint and axis, lag-1 autocorrelation of that residual at 30 Hz.
  std::array<Eigen::Vector3d, kTrackerJointCount> joint_ar1;
  double rate = 30.0;          ///< the frames' rate (the AR(1) coefficients are per frame at 30 Hz)
  double height_sd = 0.06;     ///< relative sd of body size
  double bone_sd = 0.05;       ///< relative sd of each limb segment's length
  double tilt_sd_deg = 2.0;    ///< residual tilt after the standing calibration, degrees
  double dropout_rate = 0.0;   ///< spans per limb joint per second
  double dropout_duration = 0.2;
  double noise_scale = 1.0;    ///< multiplies joint_noise (ablation)
  /// The tracker's joint definitions (tracker_joint_definitions()); has_proportions false: none.
  PerformerCalibration joint_definitions;

  TrackerModel() {
    // puppetry-tracker-noise (docs/tracker-model.md): UTKinect standing frames + MSR Action3D
    // still frames, 42 runs of >= 1 s, each run's mean removed; the torso absolute, every other
    // joint relative to the torso. sd in mm per axis (x, y, z), lag-1 autocorrelation at 30 Hz.
    static const double sd[kTrackerJointCount][3] = {
        {9, 3, 10},  {4, 3, 4},   {6, 4, 13},  {6, 4, 16}, {12, 10, 24}, {16, 12, 28}, {29, 18, 32}, {24, 21, 37},
        {16, 5, 16}, {5, 3, 9},   {7, 3, 7},   {12, 6, 14}, {11, 7, 12}, {18, 9, 19},  {16, 7, 16}};
    static const double r[kTrackerJointCount][3] = {
        {0.95, 0.95, 0.95}, {0.96, 0.96, 0.95}, {0.96, 0.96, 0.96}, {0.96, 0.95, 0.97}, {0.96, 0.95, 0.96},
        {0.97, 0.95, 0.96}, {0.96, 0.94, 0.96}, {0.95, 0.95, 0.96}, {0.96, 0.95, 0.96}, {0.97, 0.95, 0.96},
        {0.96, 0.95, 0.95}, {0.96, 0.94, 0.95}, {0.96, 0.95, 0.96}, {0.95, 0.94, 0.95}, {0.94, 0.94, 0.95}};
    for (int j = 0; j < kTrackerJointCount; ++j) {
      joint_noise[static_cast<std::size_t>(j)] = Eigen::Vector3d(sd[j][0], sd[j][1], sd[j][2]) * 1e-3;
      joint_ar1[static_cast<std::size_t>(j)] = Eigen::Vector3d(r[j][0], r[j][1], r[j][2]);
    }
  }
};

/// The mapping from the database's mean idle pose onto a tracker's mean standing pose (both
/// BodyProportions, after tilt correction), for TrackerModel::joint_definitions. Offline.
inline PerformerCalibration tracker_joint_definitions(const BodyProportions& database_idle, const BodyProportions& tracker_standing) {
  PerformerCalibration c;
  if (!database_idle.valid() || !tracker_standing.valid()) return c;
  c.performer = database_idle;
  c.database = tracker_standing;
  for (int j = 0; j < kTrackerJointCount; ++j) {
    if (tracker_joint_parent(j) < 0) continue;
    if (detail::trunk_joint(j)) c.delta[static_cast<std::size_t>(j)] = tracker_standing.offset[static_cast<std::size_t>(j)] - database_idle.offset[static_cast<std::size_t>(j)];
    else c.ratio[static_cast<std::size_t>(j)] = database_idle.length[static_cast<std::size_t>(j)] > 1e-6 ? tracker_standing.length[static_cast<std::size_t>(j)] / database_idle.length[static_cast<std::size_t>(j)] : 1.0;
  }
  c.has_proportions = true;
  return c;
}

/// The mean of several BodyProportions (persons' standing poses), weighting each person alike.
inline BodyProportions mean_proportions(const std::vector<BodyProportions>& v) {
  BodyProportions m;
  int n = 0;
  for (const auto& b : v) {
    if (!b.valid()) continue;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      m.offset[static_cast<std::size_t>(j)] += b.offset[static_cast<std::size_t>(j)];
      m.length[static_cast<std::size_t>(j)] += b.length[static_cast<std::size_t>(j)];
    }
    m.height += b.height;
    ++n;
  }
  if (n == 0) return BodyProportions{};
  for (int j = 0; j < kTrackerJointCount; ++j) {
    m.offset[static_cast<std::size_t>(j)] /= n;
    m.length[static_cast<std::size_t>(j)] /= n;
  }
  m.height /= n;
  m.frames = n;
  return m;
}

/// The Kinect v1 mean standing pose, for the tracker model's joint definitions when no tracker
/// frames are at hand (build_puppet's default, TrackerSpaceOptions::tracker_standing): the mean
/// over the 61 shared UTKinect / MSR Action3D recordings (14 persons) of the recording's person's
/// standing pose after the tilt correction, weighted per recording as puppetry-kinect-eval's folds
/// weight it (`puppetry-kinect-eval --print-standing`, docs/tracker-model.md).
/// Per TrackerJoint: offset from its parent in the heading frame (m) and segment length (m).
inline BodyProportions kinect_v1_standing() {
  static const double v[kTrackerJointCount][4] = {
      {-0.0083, 0.2149, -0.0221, 0.2201},
      {0.0063, 0.2088, 0.0568, 0.2203},
      {0.1766, -0.0808, -0.0880, 0.2176},
      {-0.1822, -0.0678, -0.0878, 0.2183},
      {0.0543, -0.2610, 0.0474, 0.2761},
      {-0.0622, -0.2535, 0.0399, 0.2758},
      {-0.0376, -0.3189, 0.1205, 0.3523},
      {0.0233, -0.2899, 0.1195, 0.3556},
      {0.0000, 0.0000, 0.0000, 0.0000},
      {0.1598, -0.2038, 0.0539, 0.2691},
      {-0.1715, -0.1968, 0.0537, 0.2724},
      {-0.0594, -0.5229, 0.0195, 0.5321},
      {0.0572, -0.5295, 0.0100, 0.5368},
      {-0.0060, -0.4047, -0.0181, 0.4164},
      {0.0231, -0.4088, -0.0272, 0.4162},
  };
  BodyProportions b;
  for (int j = 0; j < kTrackerJointCount; ++j) {
    b.offset[static_cast<std::size_t>(j)] = Eigen::Vector3d(v[j][0], v[j][1], v[j][2]);
    b.length[static_cast<std::size_t>(j)] = v[j][3];
  }
  b.height = 1.5570;
  b.frames = 1;
  return b;
}

/// `b` scaled by `f` (offsets, lengths, height): a standing pose at another body height.
inline BodyProportions scaled_proportions(BodyProportions b, double f) {
  for (int j = 0; j < kTrackerJointCount; ++j) {
    b.offset[static_cast<std::size_t>(j)] *= f;
    b.length[static_cast<std::size_t>(j)] *= f;
  }
  b.height *= f;
  return b;
}

namespace detail {
/// The limb segment group of joint j (its bone from the parent), -1 for trunk joints: the same
/// factor for left and right.
inline int bone_group(int j) {
  switch (j) {
    case kHead: return 0;
    case kLeftElbow: case kRightElbow: return 1;
    case kLeftHand: case kRightHand: return 2;
    case kLeftKnee: case kRightKnee: return 3;
    case kLeftFoot: case kRightFoot: return 4;
    default: return -1;
  }
}
}  // namespace detail

/// One simulated tracker copy of `clean` (15 TrackerJoints at model.rate, one stretch). Offline.
inline std::vector<TrackerFrame> simulate_tracker(const std::vector<TrackerFrame>& clean, const TrackerModel& model,
                                                  std::uint64_t seed) {
  detail::Rng body(seed * 8 + 1), noise(seed * 8 + 2), drop(seed * 8 + 3);
  auto gauss_clamped = [&](double sd) { return sd * std::clamp(body.normal(), -2.5, 2.5); };
  const double s = 1.0 + gauss_clamped(model.height_sd);
  double bone[5];
  for (double& b : bone) b = 1.0 + gauss_clamped(model.bone_sd);
  const double tilt = gauss_clamped(model.tilt_sd_deg) * 3.14159265358979323846 / 180.0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  double floor_y = 0;
  if (!clean.empty()) {
    floor_y = std::numeric_limits<double>::infinity();
    for (const auto& f : clean) floor_y = std::min({floor_y, f.position[kLeftFoot].y(), f.position[kRightFoot].y()});
  }
  std::array<Eigen::Vector3d, kTrackerJointCount> n;
  for (int j = 0; j < kTrackerJointCount; ++j)
    for (int a = 0; a < 3; ++a) n[static_cast<std::size_t>(j)][a] = model.noise_scale * model.joint_noise[static_cast<std::size_t>(j)][a] * noise.normal();
  std::array<double, kTrackerJointCount> drop_until;
  drop_until.fill(-1.0);
  std::vector<TrackerFrame> out(clean.size());
  const double dt = 1.0 / model.rate;
  for (std::size_t k = 0; k < clean.size(); ++k) {
    const TrackerFrame& in = clean[k];
    TrackerFrame& f = out[k];
    f = in;
    if (in.joint_count < kTrackerJointCount) continue;
    TrackerFrame src = in;
    if (model.joint_definitions.has_proportions) model.joint_definitions.apply(src);
    // bones: rebuild the chain from the root
    for (int j : detail::tracker_chain_order()) {
      const int p = tracker_joint_parent(j);
      if (p < 0) continue;
      const int g = detail::bone_group(j);
      const Eigen::Vector3d v = src.position[j] - src.position[p];
      f.position[j] = f.position[p] + (g >= 0 ? bone[g] : 1.0) * v;
    }
    // size and tilt about the floor point under the root
    const Eigen::Vector3d fp(in.position[kTorso].x(), floor_y, in.position[kTorso].z());
    for (int j = 0; j < kTrackerJointCount; ++j) f.position[j] = fp + R * (s * (f.position[j] - fp));
    // noise (AR(1)) and dropouts
    for (int j = 0; j < kTrackerJointCount; ++j) {
      auto& nj = n[static_cast<std::size_t>(j)];
      for (int a = 0; a < 3; ++a) {
        const double r = model.joint_ar1[static_cast<std::size_t>(j)][a];
        const double sd = model.noise_scale * model.joint_noise[static_cast<std::size_t>(j)][a];
        nj[a] = r * nj[a] + std::sqrt(std::max(0.0, 1.0 - r * r)) * sd * noise.normal();
      }
    }
    for (int j = 0; j < kTrackerJointCount; ++j) {
      f.position[j] += n[static_cast<std::size_t>(j)];
      if (j != kTorso) f.position[j] += n[kTorso];
      f.confidence[j] = 1.0f;
      if (j == kTorso || model.dropout_rate <= 0) continue;
      const double t = static_cast<double>(k) * dt;
      if (t >= drop_until[static_cast<std::size_t>(j)] && drop.uniform() < model.dropout_rate * dt)
        drop_until[static_cast<std::size_t>(j)] = t - model.dropout_duration * std::log(drop.uniform());
      if (t < drop_until[static_cast<std::size_t>(j)] && k > 0) {
        f.position[j] = out[k - 1].position[j];
        f.confidence[j] = 0.0f;
      }
    }
  }
  return out;
}

/// Options of add_tracker_copies.
struct TrackerCopyOptions {
  int copies = 1;                 ///< simulated copies per clip
  std::uint64_t seed = 1;
  bool stabilise = true;          ///< run each copy through a PerformerStabiliser, as real input is
  StabiliserOptions stabiliser;
  std::string subject_suffix;     ///< appended to the copied clip's subject ("" = the same subject)
  /// Playback tempi of the copies: each copy of each clip is made once per tempo, the whole clip
  /// resampled (linear interpolation; labels follow the source frames), tempo < 1 slower. {1} = as recorded.
  std::vector<double> tempi = {1.0};
};

/// `frames` (one stretch at `rate`) played at `tempo` (frame k = source time k * tempo, linear
/// interpolation between frames); `source_index` receives the nearest source frame of each. Offline.
inline std::vector<TrackerFrame> resample_tempo(const std::vector<TrackerFrame>& frames, double tempo, double rate,
                                                std::vector<int>& source_index) {
  source_index.clear();
  if (!(tempo > 0) || !std::isfinite(tempo)) throw Error("resample_tempo: tempo " + std::to_string(tempo) + " must be > 0");
  std::vector<TrackerFrame> out;
  if (frames.empty()) return out;
  const int n = static_cast<int>(frames.size());
  const int m = static_cast<int>(std::floor((n - 1) / tempo + 1e-9)) + 1;
  out.resize(static_cast<std::size_t>(m));
  source_index.resize(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) {
    const double u = std::min<double>(n - 1, k * tempo);
    const int a = static_cast<int>(std::floor(u));
    const int b = std::min(n - 1, a + 1);
    const double f = u - a;
    TrackerFrame& o = out[static_cast<std::size_t>(k)];
    o = frames[static_cast<std::size_t>(a)];
    for (int j = 0; j < kTrackerJointCount; ++j)
      o.position[j] = (1 - f) * frames[static_cast<std::size_t>(a)].position[j] + f * frames[static_cast<std::size_t>(b)].position[j];
    o.time = frames.front().time + k / rate;
    source_index[static_cast<std::size_t>(k)] = f < 0.5 ? a : b;
  }
  return out;
}

/// Adds simulated tracker copies of the database clips `clips` (every clip of a database motion
/// that is not itself a tracker example when empty) as performer clips; mark the returned clips
/// in the performer_clip vector of calibrate_performer_thresholds(). `source_clip` (optional)
/// receives, per clip added, the clip it copies. Offline.
template <class Features>
std::vector<int> add_tracker_copies(MotionDatabase<Features>& db, const TrackerModel& model, const TrackerCopyOptions& opt = {},
                                    std::vector<int> clips = {}, std::vector<int>* source_clip = nullptr) {
  if (source_clip) source_clip->clear();
  if (clips.empty())
    for (int c = 0; c < static_cast<int>(db.clips.size()); ++c)
      if (db.clips[static_cast<std::size_t>(c)].in_place) clips.push_back(c);
  std::vector<int> added;
  std::vector<int> src_index;
  for (int copy = 0; copy < opt.copies; ++copy)
    for (std::size_t ti = 0; ti < opt.tempi.size(); ++ti)
      for (int c : clips) {
        const DatabaseClip src = db.clips[static_cast<std::size_t>(c)];  // copy: add_frames may reallocate
        const double tempo = opt.tempi[ti];
        const std::vector<TrackerFrame> clean = tempo == 1.0 ? src.frames : resample_tempo(src.frames, tempo, db.rate, src_index);
        if (tempo == 1.0) {
          src_index.resize(src.frames.size());
          std::iota(src_index.begin(), src_index.end(), 0);
        }
        const std::uint64_t seed = opt.seed * 1000003ull + static_cast<std::uint64_t>(copy) * 7919ull + static_cast<std::uint64_t>(c) +
                                   static_cast<std::uint64_t>(ti) * 104729ull;
        std::vector<TrackerFrame> f = simulate_tracker(clean, model, seed);
        if (opt.stabilise) {
          PerformerStabiliser st(opt.stabiliser);
          for (auto& x : f) st.apply(x);
        }
        const std::string tag = "~tracker" + std::to_string(copy) + (tempo == 1.0 ? std::string() : "@" + std::to_string(tempo).substr(0, 4));
        auto label_of = [&](std::size_t k) { return src.source_label[static_cast<std::size_t>(db.source_frame(src, src_index[k]))]; };
        auto outside_of = [&](std::size_t k) { return src.source_outside[static_cast<std::size_t>(db.source_frame(src, src_index[k]))] != 0; };
        // per source label run, so segments of other motions keep their labels
        std::size_t a = 0;
        int part = 0;
        while (a < f.size()) {
          const int la = label_of(a);
          const bool oa = outside_of(a);
          std::size_t b = a + 1;
          while (b < f.size() && label_of(b) == la) ++b;
          if (b - a >= 2 && (la >= 0 || oa)) {
            db.add_frames(src.name + tag + "#" + std::to_string(part++), src.subject + opt.subject_suffix, la >= 0 ? la : kLabelNone,
                          std::vector<TrackerFrame>(f.begin() + static_cast<long>(a), f.begin() + static_cast<long>(b)), la < 0);
            added.push_back(static_cast<int>(db.clips.size()) - 1);
            if (source_clip) source_clip->push_back(c);
          }
          a = b;
        }
      }
  return added;
}

/// Training in tracker space, as build_puppet does it (PuppetConfig::tracker_space; issue 12 item
/// 2, docs/tracker-model.md): simulated tracker copies of every database clip enter the training
/// set as performer clips, and the per-part HC and DM thresholds are recalibrated on them
/// (calibrate_performer_thresholds at `percentile` x `slack`). Offline.
struct TrackerSpaceOptions {
  enum Use { kAuto = 0, kOn = 1, kOff = 2 };
  /// kAuto (the default): on for tracker input (`tracker_input`) when the sources hold no
  /// performer take — the user with clips and a tracker and no examples. Performer takes
  /// (MIMICRY examples, teach takes) keep today's path: with MIMICRY examples the copies were
  /// measured to hurt walks and waves (docs/tracker-model.md).
  Use use = kAuto;
  /// The character is driven by a body tracker (false: mocap, e.g. a simulated performer from
  /// clips; kAuto then leaves the copies out and the mocap thresholds stand).
  bool tracker_input = true;
  TrackerModel model;
  TrackerCopyOptions copies;
  double percentile = 0.99;  ///< per-part threshold quantile of the copies' cross-subject part distances
  /// Threshold factor. 2.0: chosen on the shared Kinect recordings (puppetry-kinect-eval
  /// --no-examples --tracker-model --slack 1.5 / 1.75 / 2 / 2.5; tuned on that evaluation set, no
  /// held-out set): the copies' spread is narrower than real persons' (docs/tracker-model.md).
  double slack = 2.0;
  /// The tracker's mean standing pose (after the tilt correction), for the joint definitions
  /// (tracker_joint_definitions from the database's idle pose); build_puppet scales it to the
  /// database's idle height first (the Controller scales the performer to the character's
  /// height). Default: kinect_v1_standing(); BodyProportions{} (not valid()) = none.
  BodyProportions tracker_standing = kinect_v1_standing();

  /// Whether build_puppet trains in tracker space for these sources.
  bool enabled(bool has_performer_takes) const {
    if (use == kOn) return true;
    if (use == kOff) return false;
    return tracker_input && !has_performer_takes;
  }
};

}  // namespace puppetry
