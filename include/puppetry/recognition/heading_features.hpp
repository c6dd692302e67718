// puppetry — HeadingFeatures: the default recogniser's richer feature set (DESIGN.md items 1 and
// 6; replaces the scalars of paper Eq. 1-2 by vectors): per joint the mean position and mean
// velocity relative to the root, in the root's heading frame, plus the root's yaw rate and
// vertical velocity, each optionally averaged over 2-3 consecutive parts of the window.
#pragma once

#include <puppetry/core/angles.hpp>
#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/recognition/feature_window.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace puppetry {

/// Feature blocks (one standardisation scale and one weight per block, DESIGN.md item 6).
enum HeadingBlock : int { kBlockPosition = 0, kBlockVelocity, kBlockYawRate, kBlockVertical, kBlockVerticalSpeed, kBlockSpeed, kBlockTravel, kHeadingBlockCount };

inline const char* heading_block_name(int b) {
  static const char* const n[kHeadingBlockCount] = {"position", "velocity", "yaw_rate", "vertical_velocity", "vertical_speed", "speed", "travel"};
  return (b >= 0 && b < kHeadingBlockCount) ? n[b] : "?";
}

/// The per-frame and per-step terms of HeadingFeatures::compute_range for a sliding window, each
/// computed once when its frame arrives (a frame's heading-frame joint offsets; a step's joint
/// velocities in the newer frame's heading, speeds, heading change, time step, root rise):
/// HeadingFeatures::compute_terms() then only sums them over the runs, with the same float
/// operations in the same order as compute_range(). Push the frames the window gets, in step with
/// it (same capacity, clear() with it). Fixed capacity; push() does not allocate.
class HeadingTerms {
 public:
  static constexpr int kJoints = kTrackerJointCount - 1;
  struct Frame {
    double offset[kJoints][3];  ///< (d . L, d_y, d . F) of each non-root joint's offset d from the root
    bool degenerate = false;    ///< hip and shoulder lines give no heading (compute_range falls back)
  };
  struct Step {
    double velocity[kJoints][3];  ///< the joint's root-relative velocity v in the newer frame's heading
    double speed[kJoints];        ///< |v|
    double dpsi = 0, dt = 0, dy = 0;  ///< heading change, time step, root rise
  };
  HeadingTerms() = default;
  explicit HeadingTerms(int capacity) : frames_(static_cast<std::size_t>(capacity)), steps_(static_cast<std::size_t>(capacity)) {}
  int capacity() const { return static_cast<int>(frames_.size()); }
  int size() const { return size_; }
  void clear() {
    size_ = 0;
    head_ = 0;
  }
  /// Appends frame f (the window's next frame), and the step from the previous one; `rate_hz` the
  /// nominal rate compute_range() is given (its time step where timestamps do not increase).
  void push(const TrackerFrame& f, double rate_hz);
  /// Frame i of the window (0 = oldest) and step s (from frame s to s + 1).
  const Frame& frame(int i) const { return frames_[static_cast<std::size_t>(slot(i))]; }
  const Step& step(int s) const { return steps_[static_cast<std::size_t>(slot(s + 1))]; }

 private:
  int slot(int i) const {
    int k = head_ - size_ + i;
    if (k < 0) k += capacity();
    return k;
  }
  std::vector<Frame> frames_;
  std::vector<Step> steps_;  ///< at the newer frame's slot
  int head_ = 0, size_ = 0;
  TrackerFrame last_;        ///< the newest frame pushed
};

/// Heading-frame features of a window of TrackerFrames (15 TrackerJoints, root = torso).
///
/// Heading: the horizontal "left" direction L = (left_hip - right_hip) + (left_shoulder -
/// right_shoulder) projected on the floor (the two lines a Kinect gives too), forward F = L x up.
/// Every frame is expressed in its own heading frame (x = left, y = up, z = forward).
///
/// Layout for `parts` = P sub-windows (the window split into P consecutive, near-equal runs):
///   [P x 14 joints x 3]  mean position relative to the root            (block position)
///   [P x 14 joints x 3]  mean velocity relative to the root, m/s       (block velocity)
///   [P]                  mean root yaw rate, rad/s (+ = turning left)  (block yaw_rate)
///   [P]                  mean root vertical velocity, m/s              (block vertical_velocity)
///   [P]                  mean |root vertical velocity|, m/s            (block vertical_speed)
///   [P x 14 joints]      mean speed |v_j - v_root|, m/s (paper Eq. 2)  (block speed)
///   [P]                  root travel speed: horizontal root displacement over the run / its
///                        duration, less travel_dead_zone, m/s (>= 0)   (block travel)
/// The travel block is the only feature of the root's horizontal translation. The default
/// recogniser gives it weight 0 (RecogniserConfig::travel_weight): a performer mimicking
/// locomotion in place does not travel, so on the CMU path it is switched off. Database mocap
/// clips count as mimicked in place (DESIGN.md item 6: no feature of their root translation):
/// MotionDatabase::build_windows zeroes their travel block (in_place_features()); only tracker
/// examples (add_frames: recordings of how performers really move) keep it.
/// compute() does not allocate.
struct HeadingFeatures {
  using Scalar = double;
  static constexpr int kJoints = kTrackerJointCount - 1;  // every TrackerJoint but the root
  static constexpr int kRoot = kTorso;

  int parts = 2;         ///< sub-windows averaged separately (1..8)
  double rate_hz = 30.0; ///< nominal tracker rate, used where timestamps do not increase
  /// Travel below this speed (m/s) is drift, not locomotion: the travel block holds
  /// max(0, travel - travel_dead_zone). 0.15 m/s is the drift a person standing is allowed by
  /// still_frames() (performer_examples.hpp); real walks travel at 0.2 m/s and more.
  double travel_dead_zone = 0.15;

  explicit HeadingFeatures(int parts_ = 2, double rate = 30.0) : parts(parts_), rate_hz(rate) {
    if (parts < 1 || parts > 8) throw Error("HeadingFeatures: parts " + std::to_string(parts) + " not in 1..8");
    if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw Error("HeadingFeatures: invalid rate");
  }

  static const char* name() { return "heading"; }

  int dims() const { return parts * (2 * kJoints * 3 + 3 + kJoints + 1); }

  // --- FeatureSet concept (features.hpp): recogniser joint k = TrackerJoint k
  int dimension() const { return dims(); }
  int joint_count() const { return kTrackerJointCount; }
  int frame_joint(int k) const { return k; }
  std::string joint_name(int k) const { return tracker_joint_name(k); }
  /// TrackerJoint of dimension d, or -1 for the root terms (yaw rate, vertical velocity).
  int joint_of(int d) const {
    const int pj = parts * kJoints * 3;
    const int sp = 2 * pj + 3 * parts;  // first speed dim
    if (d >= sp + parts * kJoints) return -1;  // travel
    if (d >= sp) return joint_of_slot((d - sp) % kJoints);
    if (d >= 2 * pj) return -1;
    return joint_of_slot((d % pj) % (kJoints * 3) / 3);
  }
  /// Group = feature block (HeadingBlock).
  int group_of(int d) const { return block_of(d); }

  /// FeatureSet::compute: features of window w into out[0, dims()). Never throws on data: a
  /// joint untracked in any frame of the window gets NaN dimensions (and is not in the returned
  /// mask); an untracked root, or fewer than 2 frames, gives all-NaN and returns 0.
  JointMask compute(const FeatureWindow& w, Scalar* out) const {
    const int n = w.size();
    const int D = dims();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    bool root_ok = n >= 2;
    JointMask valid = (JointMask(1) << kTrackerJointCount) - 1;
    for (int t = 0; t < n && root_ok; ++t) {
      if (!w[t].tracked(kRoot)) root_ok = false;
      for (int j = 0; j < kTrackerJointCount; ++j)
        if (!w[t].tracked(j)) valid &= ~(JointMask(1) << j);
    }
    if (!root_ok) {
      for (int d = 0; d < D; ++d) out[d] = nan;
      return 0;
    }
    compute_range([&](int i) -> const TrackerFrame& { return w[i]; }, n, rate_hz, out);
    if (valid != (JointMask(1) << kTrackerJointCount) - 1)
      for (int d = 0; d < D; ++d) {
        const int j = joint_of(d);
        if (j >= 0 && !(valid & (JointMask(1) << j))) out[d] = nan;
      }
    return valid;
  }

  /// Same as compute() at an explicit nominal rate, for a window known to be fully tracked.
  void compute(const FeatureWindow& w, double rate, double* out) const {
    const int n = w.size();
    if (n < 2) throw Error("HeadingFeatures: window holds " + std::to_string(n) + " frames, needs 2");
    compute_range([&](int i) -> const TrackerFrame& { return w[i]; }, n, rate, out);
  }

  /// TrackerJoint of the k-th non-root joint slot.
  static int joint_of_slot(int k) { return k < kRoot ? k : k + 1; }

  /// Block of feature dimension d.
  int block_of(int d) const {
    const int pj = parts * kJoints * 3;
    if (d < pj) return kBlockPosition;
    if (d < 2 * pj) return kBlockVelocity;
    if (d < 2 * pj + parts) return kBlockYawRate;
    if (d < 2 * pj + 2 * parts) return kBlockVertical;
    if (d < 2 * pj + 3 * parts) return kBlockVerticalSpeed;
    if (d < 2 * pj + 3 * parts + parts * kJoints) return kBlockSpeed;
    return kBlockTravel;
  }

  /// The features of a database clip the performer mimics in place: the travel block zeroed.
  void in_place_features(double* raw) const {
    for (int d = dims() - parts; d < dims(); ++d) raw[d] = 0.0;  // the travel block is last
  }

  /// Body part of feature dimension d (the root terms belong to the torso part).
  int part_of(int d) const {
    const int j = joint_of(d);
    return j < 0 ? kBodyTorso : body_part_of(j);
  }

  /// Heading yaw (rotation about +Y taking +Z to forward) of one frame; `fallback` when the hip
  /// and shoulder lines are degenerate (vertical or untracked).
  static double heading_yaw(const TrackerFrame& f, double fallback = 0.0) {
    Eigen::Vector3d L = (f.position[kLeftHip] - f.position[kRightHip]) +
                        (f.position[kLeftShoulder] - f.position[kRightShoulder]);
    L.y() = 0.0;
    if (!(L.squaredNorm() > 1e-12) || !L.allFinite()) return fallback;
    // forward = L x up = (-Lz, 0, Lx); yaw = atan2(fx, fz)
    return std::atan2(-L.z(), L.x());
  }

  static double wrap_angle(double a) { return puppetry::wrap_angle(a); }  ///< core/angles.hpp

  /// The heading of one frame as a unit vector: (cos, sin) of heading_yaw(f) without the atan2
  /// (cos = L_x / |L|, sin = -L_z / |L| of the floor-projected left direction L); the fallback
  /// (fc, fs) when the hip and shoulder lines are degenerate.
  static void heading_dir(const TrackerFrame& f, double fc, double fs, double& c, double& s) {
    const double lx = (f.position[kLeftHip].x() - f.position[kRightHip].x()) + (f.position[kLeftShoulder].x() - f.position[kRightShoulder].x());
    const double lz = (f.position[kLeftHip].z() - f.position[kRightHip].z()) + (f.position[kLeftShoulder].z() - f.position[kRightShoulder].z());
    const double q = lx * lx + lz * lz;
    if (!(q > 1e-12) || !std::isfinite(q)) {
      c = fc;
      s = fs;
      return;
    }
    const double inv = 1.0 / std::sqrt(q);
    c = lx * inv;
    s = -lz * inv;
  }

  /// The output's blocks in `out` (the layout above), zeroed: positions, velocities, yaw rates,
  /// vertical velocities, vertical speeds, joint speeds, travel.
  struct Blocks {
    double *pos, *vel, *yaw, *vert, *vspeed, *speed, *travel;
  };
  Blocks zeroed_blocks(double* out) const {
    for (int d = 0; d < dims(); ++d) out[d] = 0.0;
    const int pj = parts * kJoints * 3;
    Blocks b;
    b.pos = out;
    b.vel = out + pj;
    b.yaw = out + 2 * pj;
    b.vert = b.yaw + parts;
    b.vspeed = b.vert + parts;
    b.speed = b.vspeed + parts;
    b.travel = b.speed + parts * kJoints;
    return b;
  }

  /// Same over frames[0..n) of any indexable sequence (offline use: a clip's frames).
  template <class FrameAt>
  void compute_range(FrameAt&& frame, int n, double rate_hz, double* out) const {
    const auto [pos, vel, yaw, vert, vspeed, speed, travel] = zeroed_blocks(out);
    const double nominal_dt = rate_hz > 0 ? 1.0 / rate_hz : 1.0 / 30.0;

    // positions: frames 0..n-1 in P runs
    // headings as unit vectors (heading_dir: the same frame as heading_yaw, no trigonometry);
    // a degenerate frame takes frame 0's heading (yaw 0 when that one is degenerate too)
    double c_first, s_first;
    heading_dir(frame(0), 1.0, 0.0, c_first, s_first);
    for (int c = 0; c < parts; ++c) {
      int a, b;
      run(n, c, a, b);
      const double inv = 1.0 / (b - a);
      for (int t = a; t < b; ++t) {
        const TrackerFrame& f = frame(t);
        double cs, sn;
        heading_dir(f, c_first, s_first, cs, sn);
        const Eigen::Vector3d& r = f.position[kRoot];
        for (int k = 0; k < kJoints; ++k) {
          const Eigen::Vector3d d = f.position[joint_of_slot(k)] - r;
          double* o = pos + (c * kJoints + k) * 3;
          // local x = d . L_hat, z = d . F_hat; L_hat = (cos, 0, -sin), F_hat = (sin, 0, cos)
          o[0] += inv * (cs * d.x() - sn * d.z());
          o[1] += inv * d.y();
          o[2] += inv * (sn * d.x() + cs * d.z());
        }
      }
    }
    // velocities: differences 1..n-1 in P runs
    const int m = n - 1;
    for (int c = 0; c < parts; ++c) {
      int a, b;
      run(m, c, a, b);
      const double inv = 1.0 / (b - a);
      double travel_dt = 0.0;
      for (int s = a; s < b; ++s) {
        const TrackerFrame& f0 = frame(s);
        const TrackerFrame& f1 = frame(s + 1);
        double dt = f1.time - f0.time;
        if (!(dt > 1e-6) || !std::isfinite(dt)) dt = nominal_dt;
        double c0, s0, cs, sn;
        heading_dir(f0, 1.0, 0.0, c0, s0);
        heading_dir(f1, c0, s0, cs, sn);
        const Eigen::Vector3d& r0 = f0.position[kRoot];
        const Eigen::Vector3d& r1 = f1.position[kRoot];
        for (int k = 0; k < kJoints; ++k) {
          const int j = joint_of_slot(k);
          const Eigen::Vector3d v = ((f1.position[j] - r1) - (f0.position[j] - r0)) / dt;
          double* o = vel + (c * kJoints + k) * 3;
          speed[c * kJoints + k] += inv * v.norm();
          o[0] += inv * (cs * v.x() - sn * v.z());
          o[1] += inv * v.y();
          o[2] += inv * (sn * v.x() + cs * v.z());
        }
        // wrap_angle(psi1 - psi0): the angle from heading 0 to heading 1, in [-pi, pi)
        double dpsi = std::atan2(c0 * sn - s0 * cs, c0 * cs + s0 * sn);
        if (dpsi >= 3.14159265358979323846) dpsi = -3.14159265358979323846;
        yaw[c] += inv * dpsi / dt;
        travel_dt += dt;
        vert[c] += inv * (r1.y() - r0.y()) / dt;
        vspeed[c] += inv * std::abs(r1.y() - r0.y()) / dt;
      }
      // travel: net horizontal root displacement over the run (robust to tracker jitter,
      // which a mean of per-frame speeds would accumulate)
      const Eigen::Vector3d dr = frame(b).position[kRoot] - frame(a).position[kRoot];
      travel[c] = travel_dt > 0 ? std::sqrt(dr.x() * dr.x() + dr.z() * dr.z()) / travel_dt : 0.0;
      travel[c] = std::max(0.0, travel[c] - travel_dead_zone);
    }
  }

  /// compute_range() over the n frames whose terms `T` holds (T.size() == n, frame(i) its frame
  /// i), from the terms: the same sums in the same order, so the same bits. False (out untouched)
  /// when T does not hold n frames or a frame has no heading of its own (compute_range gives it
  /// the window's first heading: compute it with compute_range()). No allocation.
  template <class FrameAt>
  bool compute_terms(const HeadingTerms& T, FrameAt&& frame, int n, double* out) const {
    if (T.size() != n || n < 2) return false;
    for (int t = 0; t < n; ++t)
      if (T.frame(t).degenerate) return false;
    const auto [pos, vel, yaw, vert, vspeed, speed, travel] = zeroed_blocks(out);
    for (int c = 0; c < parts; ++c) {
      int a, b;
      run(n, c, a, b);
      const double inv = 1.0 / (b - a);
      double* o = pos + c * kJoints * 3;
      for (int t = a; t < b; ++t) {
        const HeadingTerms::Frame& f = T.frame(t);
        for (int k = 0; k < kJoints; ++k) {
          o[k * 3 + 0] += inv * f.offset[k][0];
          o[k * 3 + 1] += inv * f.offset[k][1];
          o[k * 3 + 2] += inv * f.offset[k][2];
        }
      }
    }
    const int m = n - 1;
    for (int c = 0; c < parts; ++c) {
      int a, b;
      run(m, c, a, b);
      const double inv = 1.0 / (b - a);
      double travel_dt = 0.0;
      double* o = vel + c * kJoints * 3;
      double* sp = speed + c * kJoints;
      for (int s = a; s < b; ++s) {
        const HeadingTerms::Step& st = T.step(s);
        for (int k = 0; k < kJoints; ++k) {
          sp[k] += inv * st.speed[k];
          o[k * 3 + 0] += inv * st.velocity[k][0];
          o[k * 3 + 1] += inv * st.velocity[k][1];
          o[k * 3 + 2] += inv * st.velocity[k][2];
        }
        yaw[c] += inv * st.dpsi / st.dt;
        travel_dt += st.dt;
        vert[c] += inv * st.dy / st.dt;
        vspeed[c] += inv * std::abs(st.dy) / st.dt;
      }
      const Eigen::Vector3d dr = frame(b).position[kRoot] - frame(a).position[kRoot];
      travel[c] = travel_dt > 0 ? std::sqrt(dr.x() * dr.x() + dr.z() * dr.z()) / travel_dt : 0.0;
      travel[c] = std::max(0.0, travel[c] - travel_dead_zone);
    }
    return true;
  }

  /// One-run features (this->parts == 1) of a window of n frames from the features `fine_out`
  /// that `fine` (more runs, same rate and dead zone) computed over the same frames: every block
  /// but travel is a mean over the frames (differences), i.e. the run-length-weighted mean of the
  /// fine runs' means; travel is taken from the first and last root positions. Equal to
  /// compute_range() to rounding, without a second pass over the frames. False (out untouched)
  /// when the runs do not partition the window (n - 1 < fine.parts) or the layouts do not fit.
  template <class FrameAt>
  bool merge_runs(const HeadingFeatures& fine, const double* fine_out, FrameAt&& frame, int n, double rate_hz, double* out) const {
    if (parts != 1 || fine.parts < 2 || n - 1 < fine.parts || fine.travel_dead_zone != travel_dead_zone) return false;
    const int P = fine.parts, m = n - 1, J3 = kJoints * 3;
    const int fpj = P * J3;
    const double* fpos = fine_out;
    const double* fvel = fine_out + fpj;
    const double* fyaw = fine_out + 2 * fpj;
    const double* fvert = fyaw + P;
    const double* fvs = fvert + P;
    const double* fspeed = fvs + P;
    double* pos = out;
    double* vel = out + J3;
    double* yaw = out + 2 * J3;
    double* vert = yaw + 1;
    double* vspeed = vert + 1;
    double* speed = vspeed + 1;
    double* travel = speed + kJoints;
    for (int d = 0; d < J3; ++d) pos[d] = vel[d] = 0.0;
    for (int k = 0; k < kJoints; ++k) speed[k] = 0.0;
    *yaw = *vert = *vspeed = 0.0;
    for (int c = 0; c < P; ++c) {
      int a, b;
      fine.run(n, c, a, b);
      const double wp = double(b - a) / n;
      fine.run(m, c, a, b);
      const double wv = double(b - a) / m;
      for (int d = 0; d < J3; ++d) {
        pos[d] += wp * fpos[c * J3 + d];
        vel[d] += wv * fvel[c * J3 + d];
      }
      for (int k = 0; k < kJoints; ++k) speed[k] += wv * fspeed[c * kJoints + k];
      *yaw += wv * fyaw[c];
      *vert += wv * fvert[c];
      *vspeed += wv * fvs[c];
    }
    const double nominal_dt = rate_hz > 0 ? 1.0 / rate_hz : 1.0 / 30.0;
    double travel_dt = 0.0;
    for (int s = 0; s < m; ++s) {
      double dt = frame(s + 1).time - frame(s).time;
      if (!(dt > 1e-6) || !std::isfinite(dt)) dt = nominal_dt;
      travel_dt += dt;
    }
    const Eigen::Vector3d dr = frame(m).position[kRoot] - frame(0).position[kRoot];
    *travel = travel_dt > 0 ? std::sqrt(dr.x() * dr.x() + dr.z() * dr.z()) / travel_dt : 0.0;
    *travel = std::max(0.0, *travel - travel_dead_zone);
    return true;
  }

  /// Bounds [a, b) of run c of P near-equal runs over m items (never empty when m >= 1).
  void run(int m, int c, int& a, int& b) const {
    a = static_cast<int>((static_cast<long long>(c) * m) / parts);
    b = static_cast<int>((static_cast<long long>(c + 1) * m) / parts);
    if (a > m - 1) a = m - 1;
    if (b <= a) b = a + 1;
  }
};

// The terms as compute_range() computes them inside its loops (same expressions).
inline void HeadingTerms::push(const TrackerFrame& f, double rate_hz) {
  constexpr int kRoot = HeadingFeatures::kRoot;
  const int at = head_;
  Frame& fr = frames_[static_cast<std::size_t>(at)];
  {
    const double lx = (f.position[kLeftHip].x() - f.position[kRightHip].x()) + (f.position[kLeftShoulder].x() - f.position[kRightShoulder].x());
    const double lz = (f.position[kLeftHip].z() - f.position[kRightHip].z()) + (f.position[kLeftShoulder].z() - f.position[kRightShoulder].z());
    const double q = lx * lx + lz * lz;
    fr.degenerate = !(q > 1e-12) || !std::isfinite(q);
    double cs, sn;
    HeadingFeatures::heading_dir(f, 1.0, 0.0, cs, sn);
    const Eigen::Vector3d& r = f.position[kRoot];
    for (int k = 0; k < kJoints; ++k) {
      const Eigen::Vector3d d = f.position[HeadingFeatures::joint_of_slot(k)] - r;
      fr.offset[k][0] = cs * d.x() - sn * d.z();
      fr.offset[k][1] = d.y();
      fr.offset[k][2] = sn * d.x() + cs * d.z();
    }
  }
  if (size_ > 0) {
    const TrackerFrame& f0 = last_;
    const TrackerFrame& f1 = f;
    Step& st = steps_[static_cast<std::size_t>(at)];
    const double nominal_dt = rate_hz > 0 ? 1.0 / rate_hz : 1.0 / 30.0;
    double dt = f1.time - f0.time;
    if (!(dt > 1e-6) || !std::isfinite(dt)) dt = nominal_dt;
    double c0, s0, cs, sn;
    HeadingFeatures::heading_dir(f0, 1.0, 0.0, c0, s0);
    HeadingFeatures::heading_dir(f1, c0, s0, cs, sn);
    const Eigen::Vector3d& r0 = f0.position[kRoot];
    const Eigen::Vector3d& r1 = f1.position[kRoot];
    for (int k = 0; k < kJoints; ++k) {
      const int j = HeadingFeatures::joint_of_slot(k);
      const Eigen::Vector3d v = ((f1.position[j] - r1) - (f0.position[j] - r0)) / dt;
      st.speed[k] = v.norm();
      st.velocity[k][0] = cs * v.x() - sn * v.z();
      st.velocity[k][1] = v.y();
      st.velocity[k][2] = sn * v.x() + cs * v.z();
    }
    double dpsi = std::atan2(c0 * sn - s0 * cs, c0 * cs + s0 * sn);
    if (dpsi >= 3.14159265358979323846) dpsi = -3.14159265358979323846;
    st.dpsi = dpsi;
    st.dt = dt;
    st.dy = r1.y() - r0.y();
  }
  last_ = f;
  head_ = head_ + 1 == capacity() ? 0 : head_ + 1;
  if (size_ < capacity()) ++size_;
}

}  // namespace puppetry
