// puppetry-author — procedural, key-framed generators for the paper's 9 motions (Sect. 6:
// idle; walk forward, right, left; run forward, right, left; jump low, high) on the demo body,
// and the same generators in place for the performer (walking / jogging on the spot).
// Everything here is deterministic: a seeded SplitMix64 stands in for randomness.
#pragma once

#include "demo_spec.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace puppetry {
namespace author {

/// SplitMix64: portable, seeded, identical on every platform.
struct Rng {
  std::uint64_t state;
  explicit Rng(std::uint64_t seed) : state(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (next() >> 11) * (1.0 / 9007199254740992.0); }  ///< [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Standard normal (Box-Muller on the uniforms above).
  double normal() {
    double u = uniform();
    if (u < 1e-300) u = 1e-300;
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2 * kPi * uniform());
  }
};

inline double frac(double x) { return x - std::floor(x); }

/// Parameters of a gait cycle (walk, run, or the same in place).
struct GaitParams {
  double speed = 1.2;         ///< root travel, m/s (0 = in place)
  double cycle_hz = 0.9;      ///< stride frequency (one left + one right step)
  double stance = 0.62;       ///< stance fraction of the cycle per foot
  double turn_deg_s = 0;      ///< heading rate, +yaw = turning left
  double heading0 = 0;        ///< initial heading, degrees
  double clearance = 0.09;    ///< peak ball lift in swing, metres
  double toe_off = 35;        ///< foot pitch at toe-off, degrees
  double pelvis_drop = 0.04;  ///< mean root height below standing
  double bob = 0.012;         ///< vertical root oscillation amplitude (2 per cycle)
  bool bob_low_at_stance = false;  ///< running: lowest at mid-stance
  double sway = 0.015;        ///< lateral pelvis sway toward the stance foot
  double lean = 3;            ///< forward lean of the trunk, degrees
  double pelvis_yaw = 5, pelvis_roll = 2.5, thorax_counter = 5;
  double arm_swing = 16, arm_bias = 2, elbow = 18, elbow_swing = 8, arm_abduct = 8;
  double step_width = 0.1;    ///< lateral ball offset from the path
  double ball_forward = 0.06; ///< ball ahead of the hip at mid-stance
  double toe_out = 5;
  double heel_strike = 0;     ///< toes-up foot pitch at contact (degrees), rolled flat about the ankle
  double phase0 = 0;          ///< cycle phase at t = 0
  double start_x = 0, start_z = 0;  ///< path origin
};

/// Root path of a gait: position (y = 0) and heading (degrees) at time t.
inline Eigen::Vector3d gait_path(const GaitParams& p, double t, double* heading_deg = nullptr) {
  const double w = p.turn_deg_s * kDeg, h0 = p.heading0 * kDeg, h = h0 + w * t;
  if (heading_deg) *heading_deg = h / kDeg;
  double x, z;
  if (std::abs(w) < 1e-9) {
    x = p.speed * t * std::sin(h0);
    z = p.speed * t * std::cos(h0);
  } else {
    x = p.speed / w * (std::cos(h0) - std::cos(h));
    z = p.speed / w * (std::sin(h) - std::sin(h0));
  }
  return Eigen::Vector3d(p.start_x + x, 0, p.start_z + z);
}

/// The ball of a foot planted for the stance that is in the middle at time tm.
inline Eigen::Vector3d planted_ball(const GaitParams& p, const BodyGeometry& g, int side, double tm) {
  double h;
  const Eigen::Vector3d c = gait_path(p, tm, &h);
  const double sx = side == 0 ? 1.0 : -1.0;
  Eigen::Vector3d b = c + rot_y(h * kDeg) * Eigen::Vector3d(sx * p.step_width, 0, p.ball_forward);
  b.y() = g.ball_rest;
  return b;
}

/// A gait frame at time t (walk, run; in place when speed is 0).
inline BodySpec gait_spec(const BodyGeometry& g, const GaitParams& p, double t) {
  BodySpec s;
  const double T = 1.0 / p.cycle_hz;
  double h;
  const Eigen::Vector3d c = gait_path(p, t, &h);
  const double ph = t / T + p.phase0;  // left-leg phase (0 = left heel strike)
  const double turn_rad_s = p.turn_deg_s * kDeg;
  // Pelvis.
  const double mid = p.stance / 2;
  const double bob = p.bob_low_at_stance ? -p.bob * std::cos(4 * kPi * (ph - mid)) : p.bob * std::cos(4 * kPi * (ph - mid));
  const double sway = p.sway * std::cos(2 * kPi * (ph - mid));
  const Eigen::Matrix3d H = rot_y(h * kDeg);
  s.root = c + H * Eigen::Vector3d(sway, 0, 0);
  s.root.y() = g.pelvis_height - p.pelvis_drop + bob;
  const double pyaw = -p.pelvis_yaw * std::cos(2 * kPi * ph);
  s.yaw = h + pyaw;
  s.pitch = p.lean * 0.5;
  const double bank = -std::atan(p.speed * turn_rad_s / 9.81) / kDeg * 0.7;  // lean into turns
  s.roll = bank + p.pelvis_roll * std::cos(2 * kPi * (ph - mid));
  s.lowerback = Eigen::Vector3d(p.lean * 0.3, -pyaw * 0.3, -s.roll * 0.3);
  s.upperback = Eigen::Vector3d(p.lean * 0.2, -pyaw * 0.4 + 0.5 * p.thorax_counter * std::cos(2 * kPi * ph), -s.roll * 0.3);
  s.thorax = Eigen::Vector3d(0.5, 0.5 * p.thorax_counter * std::cos(2 * kPi * ph), -s.roll * 0.2);
  s.lowerneck = Eigen::Vector3d(-p.lean * 0.5, -0.5 * p.thorax_counter * std::cos(2 * kPi * ph), 0);
  s.upperneck = Eigen::Vector3d(-p.lean * 0.3, -0.3 * p.thorax_counter * std::cos(2 * kPi * ph), 0);
  s.head = Eigen::Vector3d(-p.lean * 0.2 - 2.0, 0, s.roll * 0.3);
  // Feet: planted at the mid-stance footstep, swung between footsteps.
  for (int side = 0; side < 2; ++side) {
    const double off = side == 0 ? 0.0 : 0.5;
    const double psi_abs = ph + off;
    const double k = std::floor(psi_abs);
    const double psi = psi_abs - k;
    const double tk = (k - p.phase0 - off) * T;  // this cycle's heel strike
    LegSpec& leg = s.leg[side];
    const double sx = side == 0 ? 1.0 : -1.0;
    if (psi < p.stance) {
      const double tm = tk + p.stance * T / 2;
      leg.ball = planted_ball(p, g, side, tm);
      double hm;
      gait_path(p, tm, &hm);
      leg.yaw = hm + sx * p.toe_out;
      leg.pitch = p.toe_off * smoothstep((psi / p.stance - 0.55) / 0.45);
      const double roll = psi / p.stance / 0.15;  // heel strike: roll the foot flat about the ankle
      if (p.heel_strike > 0 && roll < 1) {
        const Eigen::Matrix3d Y = rot_y(leg.yaw * kDeg);
        leg.pitch = -p.heel_strike * (1 - smoothstep(roll));
        leg.ball = (leg.ball - Y * g.foot_vec) + Y * rot_x(leg.pitch * kDeg) * g.foot_vec;
      }
    } else {
      const double u = (psi - p.stance) / (1 - p.stance);
      const double tm0 = tk + p.stance * T / 2, tm1 = tm0 + T;
      const Eigen::Vector3d b0 = planted_ball(p, g, side, tm0);
      Eigen::Vector3d b1 = planted_ball(p, g, side, tm1);
      double h0m, h1m;
      gait_path(p, tm0, &h0m);
      gait_path(p, tm1, &h1m);
      if (p.heel_strike > 0) {  // land on the heel, toes up
        const Eigen::Matrix3d Y = rot_y((h1m + sx * p.toe_out) * kDeg);
        b1 = (b1 - Y * g.foot_vec) + Y * rot_x(-p.heel_strike * kDeg) * g.foot_vec;
      }
      const double w = smoothstep(u);
      leg.ball = b0 + (b1 - b0) * w;
      const double lift = p.bob_low_at_stance ? std::pow(std::sin(kPi * std::pow(u, 0.8)), 1.0)
                                              : std::sin(kPi * u);
      leg.ball.y() += p.clearance * lift;
      leg.yaw = lerp(h0m, h1m, w) + sx * p.toe_out;
      leg.pitch = u < 0.7 ? lerp(p.toe_off, -8.0, smoothstep(u / 0.7)) : lerp(-8.0, -p.heel_strike, (u - 0.7) / 0.3);
    }
  }
  // Arms swing against the legs: the left arm is forward when the right leg is.
  for (int side = 0; side < 2; ++side) {
    const double sgn = side == 0 ? -1.0 : 1.0;
    const double cph = std::cos(2 * kPi * ph);
    ArmSpec& a = s.arm[side];
    a.swing = p.arm_bias + sgn * p.arm_swing * cph;
    a.abduct = p.arm_abduct + 2 * std::abs(cph);
    a.elbow = p.elbow + p.elbow_swing * (0.5 + 0.5 * sgn * cph);
    a.protract = 2 + 3 * sgn * cph;
    a.shrug = 0;
  }
  return s;
}

/// Standing still with small sway (the idle motion).
struct IdleParams {
  double sway = 0.012, sway_hz = 0.22, breathe_hz = 0.25, look = 5, look_hz = 0.11, phase = 0;
  double arm_swing = 2, elbow = 12, abduct = 8, stance_width = 0.11, lean = 1;
  double x = 0, z = 0, heading = 0;
};

inline BodySpec idle_spec(const BodyGeometry& g, const IdleParams& p, double t) {
  BodySpec s;
  const double w = 2 * kPi * p.sway_hz * t + p.phase;
  const Eigen::Matrix3d H = rot_y(p.heading * kDeg);
  s.root = Eigen::Vector3d(p.x, 0, p.z) + H * Eigen::Vector3d(p.sway * std::sin(w), 0, 0.004 * std::sin(0.7 * w + 1));
  s.root.y() = g.pelvis_height - 0.012 + 0.003 * std::sin(2 * kPi * p.breathe_hz * t);
  s.yaw = p.heading + 1.5 * std::sin(0.5 * w + 0.3);
  s.roll = -2.0 * std::sin(w);  // hips drop away from the loaded leg
  s.pitch = p.lean * 0.5;
  const double br = std::sin(2 * kPi * p.breathe_hz * t);
  s.lowerback = Eigen::Vector3d(p.lean * 0.4, 0, 1.0 * std::sin(w));
  s.upperback = Eigen::Vector3d(0.3 - 0.6 * br, 0, 0.6 * std::sin(w));
  s.thorax = Eigen::Vector3d(-0.8 * br, 0, 0.4 * std::sin(w));
  const double look = p.look * std::sin(2 * kPi * p.look_hz * t + 2 * p.phase);
  s.lowerneck = Eigen::Vector3d(-p.lean * 0.5, 0.3 * look, 0);
  s.upperneck = Eigen::Vector3d(0, 0.3 * look, 0);
  s.head = Eigen::Vector3d(-1.5 + 1.0 * std::sin(0.37 * w), 0.4 * look, 0.5 * std::sin(w));
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;
    s.leg[side].ball = Eigen::Vector3d(p.x, g.ball_rest, p.z) + H * Eigen::Vector3d(sx * p.stance_width, 0, 0.10);
    s.leg[side].ball.y() = g.ball_rest;
    s.leg[side].yaw = p.heading + sx * 7;
    ArmSpec& a = s.arm[side];
    a.swing = p.arm_swing * std::sin(w + side * 0.8) + 1;
    a.abduct = p.abduct + 1.5 * sx * std::sin(w);
    a.elbow = p.elbow + 2 * std::sin(0.6 * w + side);
  }
  return s;
}

/// A standing jump: crouch, push off, flight (ballistic), land, recover.
struct JumpParams {
  double rise = 0.25;        ///< peak root height above standing, metres
  double forward = 0.1;      ///< horizontal travel, metres
  double crouch = 0.15, land_crouch = 0.12;
  double t_stand = 0.4, t_crouch = 0.45, t_push = 0.18, t_land = 0.25, t_recover = 0.5, t_end = 0.3;
  double arm_back = 40, arm_up = 70, tuck = 0.06, lean = 22;
  double heading = 0;
  double duration() const;
};

inline double jump_flight_time(const JumpParams& p) {
  const double hf = std::max(0.02, p.rise - 0.04);
  return 2 * std::sqrt(2 * hf / 9.81);
}
inline double JumpParams::duration() const {
  return t_stand + t_crouch + t_push + jump_flight_time(*this) + t_land + t_recover + t_end;
}

/// Hermite segment value at u in [0,1] (positions p0,p1, derivatives m0,m1 already scaled).
inline double hermite(double p0, double m0, double p1, double m1, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
}

inline BodySpec jump_spec(const BodyGeometry& g, const JumpParams& p, double t) {
  const double tf = jump_flight_time(p);
  const double h0 = g.pelvis_height - 0.012, h_to = g.pelvis_height + 0.04;
  const double v0 = 9.81 * tf / 2;
  const double t1 = p.t_stand, t2 = t1 + p.t_crouch, t3 = t2 + p.t_push, t4 = t3 + tf, t5 = t4 + p.t_land,
               t6 = t5 + p.t_recover;
  // Phase weights: crouch amount c (0..1), arm phase, foot pitch.
  double y, pitch_foot = 0, crouch = 0, arms = 0, airborne = 0, flight_u = 0;
  if (t < t1) {
    y = h0;
  } else if (t < t2) {
    const double u = (t - t1) / p.t_crouch;
    y = h0 - p.crouch * smoothstep(u);
    crouch = smoothstep(u);
    arms = -smoothstep(u);
  } else if (t < t3) {
    const double u = (t - t2) / p.t_push;
    y = hermite(h0 - p.crouch, 0, h_to, v0 * p.t_push, u);
    crouch = 1 - smoothstep(u);
    arms = -1 + 2 * smoothstep(u);
    pitch_foot = 45 * smoothstep(u);
  } else if (t < t4) {
    const double tt = t - t3;
    y = h_to + v0 * tt - 0.5 * 9.81 * tt * tt;
    flight_u = tt / tf;
    airborne = 1;
    arms = 1 - 0.6 * flight_u;
    pitch_foot = lerp(45, 8, smoothstep(flight_u));
  } else if (t < t5) {
    const double u = (t - t4) / p.t_land;
    y = hermite(h_to, -v0 * p.t_land, h0 - p.land_crouch, 0, u);
    crouch = 0.8 * smoothstep(u);
    arms = 0.4 - 0.6 * smoothstep(u);
    pitch_foot = 8 * (1 - smoothstep(u * 2.5));
  } else if (t < t6) {
    const double u = (t - t5) / p.t_recover;
    y = lerp(h0 - p.land_crouch, h0, smoothstep(u));
    crouch = 0.8 * (1 - smoothstep(u));
    arms = -0.2 * (1 - smoothstep(u));
  } else {
    y = h0;
  }
  // Horizontal travel: accelerate during the push, coast in flight, stop on landing.
  const double span = tf + 0.5 * p.t_push + 0.5 * p.t_land;
  const double u_v = p.forward / span;
  double z;
  if (t < t2) z = 0;
  else if (t < t3) { const double tt = t - t2; z = 0.5 * u_v * tt * tt / p.t_push; }
  else if (t < t4) z = 0.5 * u_v * p.t_push + u_v * (t - t3);
  else if (t < t5) { const double tt = t - t4; z = 0.5 * u_v * p.t_push + u_v * tf + u_v * (tt - 0.5 * tt * tt / p.t_land); }
  else z = p.forward;
  const Eigen::Matrix3d H = rot_y(p.heading * kDeg);
  BodySpec s;
  s.root = H * Eigen::Vector3d(0, 0, z);
  s.root.y() = y;
  s.yaw = p.heading;
  s.pitch = p.lean * 0.5 * crouch;
  s.lowerback = Eigen::Vector3d(p.lean * 0.5 * crouch, 0, 0);
  s.upperback = Eigen::Vector3d(p.lean * 0.3 * crouch - 3 * airborne, 0, 0);
  s.thorax = Eigen::Vector3d(0, 0, 0);
  s.lowerneck = Eigen::Vector3d(-p.lean * 0.6 * crouch, 0, 0);
  s.upperneck = Eigen::Vector3d(-p.lean * 0.3 * crouch, 0, 0);
  s.head = Eigen::Vector3d(-2 + 4 * airborne, 0, 0);
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;
    LegSpec& leg = s.leg[side];
    const Eigen::Vector3d b0 = H * Eigen::Vector3d(sx * 0.11, 0, 0.10), b1 = H * Eigen::Vector3d(sx * 0.11, 0, 0.10 + p.forward);
    if (t < t3) leg.ball = b0;
    else if (t < t4) {
      leg.ball = b0 + (b1 - b0) * smoothstep(flight_u);
      leg.ball.y() = (y - h_to) + p.tuck * std::sin(kPi * flight_u);
    } else leg.ball = b1;
    leg.ball.y() += g.ball_rest;
    leg.pitch = pitch_foot;
    leg.yaw = p.heading + sx * 6;
    ArmSpec& a = s.arm[side];
    a.swing = arms >= 0 ? arms * p.arm_up : arms * p.arm_back;
    a.abduct = 10 + 10 * std::max(0.0, arms);
    a.elbow = 15 + 20 * std::abs(arms);
  }
  return s;
}

/// One authored clip: class, generator, duration, frame rate.
struct ClipPlan {
  std::string motion;       ///< one of the 9 class names
  std::string description;  ///< for INDEX.tsv's cmu_description column
  double duration = 2.0;
  std::function<BodySpec(double)> spec;
};

/// The 9 motions in the paper's order.
inline const std::vector<std::string>& demo_motion_names() {
  static const std::vector<std::string> n = {"idle",     "walk_forward", "walk_right", "walk_left", "run_forward",
                                             "run_right", "run_left",    "jump_low",   "jump_high"};
  return n;
}

/// Clips per motion (variations for leave-one-out).
constexpr int kClipsPerMotion = 3;

inline GaitParams walk_params(Rng& r) {
  GaitParams p;
  p.speed = r.uniform(1.12, 1.3);
  p.cycle_hz = r.uniform(0.86, 0.95);
  p.arm_swing = r.uniform(13, 19);
  p.lean = r.uniform(2, 4.5);
  p.step_width = r.uniform(0.085, 0.11);
  p.elbow = r.uniform(14, 22);
  p.heel_strike = r.uniform(10, 14);
  p.phase0 = r.uniform(0, 1);
  return p;
}

inline GaitParams run_params(Rng& r) {
  GaitParams p;
  p.speed = r.uniform(2.8, 3.2);
  p.cycle_hz = r.uniform(1.42, 1.58);
  p.stance = 0.36;
  p.clearance = r.uniform(0.2, 0.26);
  p.toe_off = 30;
  p.pelvis_drop = 0.05;
  p.bob = 0.03;
  p.bob_low_at_stance = true;
  p.sway = 0.006;
  p.lean = r.uniform(7, 10);
  p.pelvis_yaw = 8;
  p.pelvis_roll = 2;
  p.thorax_counter = 9;
  p.arm_swing = r.uniform(26, 32);
  p.arm_bias = 8;
  p.elbow = r.uniform(75, 85);
  p.elbow_swing = 12;
  p.arm_abduct = 12;
  p.step_width = 0.06;
  p.ball_forward = 0.10;
  p.phase0 = r.uniform(0, 1);
  return p;
}

/// The authored database: kClipsPerMotion clips per motion, in demo_motion_names() order.
inline std::vector<ClipPlan> demo_clip_plans(const BodyGeometry& g) {
  std::vector<ClipPlan> plans;
  for (const std::string& m : demo_motion_names()) {
    for (int v = 0; v < kClipsPerMotion; ++v) {
      Rng r(0x5eed0000ull + 97ull * plans.size() + 13ull * v);
      ClipPlan c;
      c.motion = m;
      if (m == "idle") {
        IdleParams p;
        p.sway = r.uniform(0.008, 0.016);
        p.sway_hz = r.uniform(0.18, 0.28);
        p.phase = r.uniform(0, 2 * kPi);
        p.look = r.uniform(3, 8);
        p.arm_swing = r.uniform(1, 3);
        p.stance_width = r.uniform(0.1, 0.13);
        c.duration = r.uniform(1.6, 1.8);
        c.description = "stand still (authored)";
        c.spec = [g, p](double t) { return idle_spec(g, p, t); };
      } else if (m.rfind("walk", 0) == 0 || m.rfind("run", 0) == 0) {
        const bool walk = m[0] == 'w';
        GaitParams p = walk ? walk_params(r) : run_params(r);
        const double dir = m.find("left") != std::string::npos ? 1.0 : m.find("right") != std::string::npos ? -1.0 : 0.0;
        p.turn_deg_s = dir * (walk ? r.uniform(24, 30) : r.uniform(36, 44));
        if (dir == 0) p.turn_deg_s = r.uniform(-1.5, 1.5);
        const double cycles = 2.0;  // whole cycles: the clips loop seamlessly
        c.duration = cycles / p.cycle_hz;
        c.description = std::string(walk ? "walk" : "run") +
                        (dir > 0 ? ", veer left (authored)" : dir < 0 ? ", veer right (authored)" : " (authored)");
        c.spec = [g, p](double t) { return gait_spec(g, p, t); };
      } else {
        JumpParams p;
        const bool high = m == "jump_high";
        p.rise = high ? r.uniform(0.46, 0.54) : r.uniform(0.22, 0.29);
        p.forward = r.uniform(0.0, high ? 0.3 : 0.4);
        p.crouch = high ? r.uniform(0.2, 0.25) : r.uniform(0.12, 0.16);
        p.land_crouch = high ? 0.16 : 0.11;
        p.arm_up = high ? r.uniform(110, 140) : r.uniform(50, 80);
        p.arm_back = r.uniform(30, 45);
        p.tuck = high ? r.uniform(0.12, 0.18) : r.uniform(0.04, 0.07);
        p.t_stand = r.uniform(0.15, 0.25);
        p.t_recover = 0.35;
        p.t_end = 0.15;
        p.t_crouch = r.uniform(0.35, 0.45);
        c.duration = p.duration();
        c.description = high ? "high jump (authored)" : "jump (authored)";
        c.spec = [g, p](double t) { return jump_spec(g, p, t); };
      }
      plans.push_back(std::move(c));
    }
  }
  return plans;
}

}  // namespace author
}  // namespace puppetry
