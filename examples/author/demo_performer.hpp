// puppetry-author — the scripted performer: a person in place in front of a tracker visiting the
// three modes of paper Sect. 3 (MC: standing, walking / jogging on the spot, turning on the spot,
// jumping; HC: walking on the spot while waving the right arm; DM: free movement unlike any
// motion), sampled at 30 Hz onto the 15 TrackerJoints with a little seeded noise.
#pragma once

#include "demo_motions.hpp"

#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <adapters/recording/recording.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace puppetry {
namespace author {

/// The performer's body: a little smaller than the character, with wider hips and longer arms.
inline const Body& demo_performer_body() {
  static const Body b = [] {
    BodyShape s = BodyShape{}.scaled(0.95);
    s.hip_lateral *= 1.25;
    s.humerus *= 1.04;
    s.radius *= 1.04;
    s.spine *= 1.03;
    return make_body(s);
  }();
  return b;
}

/// One ground-truth segment of the performer script.
struct PerformerSegment {
  double t0 = 0, t1 = 0;
  std::string mode;        ///< "MC", "HC", "DM"
  std::string motion;      ///< one of demo_motion_names(), "-" in DM
  std::string user_parts;  ///< body parts the performer drives: "-" (MC), "right_arm", ... or all
  std::string note;
  std::function<BodySpec(double)> spec;  ///< pose at local time t - t0
};

inline std::string all_body_parts() {
  std::string s;
  for (int p = 0; p < kBodyPartCount; ++p) s += std::string(p ? "," : "") + body_part_name(p);
  return s;
}

/// Walking on the spot: the walk cycle with no travel, feet mostly planted (heel raises, small
/// lifts), knees bending forward, arms swinging.
inline GaitParams in_place_walk() {
  GaitParams p;
  p.speed = 0;
  p.cycle_hz = 0.9;
  p.stance = 0.55;
  p.clearance = 0.035;
  p.toe_off = 32;
  p.pelvis_drop = 0.018;
  p.bob = 0.008;
  p.sway = 0.012;
  p.lean = 1.5;
  p.pelvis_yaw = 3;
  p.arm_swing = 17;
  p.elbow = 18;
  p.step_width = 0.11;
  p.ball_forward = 0.10;
  return p;
}

inline GaitParams in_place_jog() {
  GaitParams p = in_place_walk();
  p.cycle_hz = 1.5;
  p.stance = 0.45;
  p.clearance = 0.11;
  p.toe_off = 40;
  p.pelvis_drop = 0.03;
  p.bob = 0.02;
  p.bob_low_at_stance = true;
  p.lean = 4;
  p.pelvis_yaw = 4;
  p.arm_swing = 30;
  p.arm_bias = 6;
  p.elbow = 85;
  p.elbow_swing = 10;
  p.arm_abduct = 12;
  return p;
}

/// Waving the right arm (hand up beside the head, forearm swinging in the frontal plane).
inline void wave_right_arm(BodySpec& s, double t) {
  ArmSpec& a = s.arm[1];
  a.swing = 18;
  a.abduct = 100;
  a.twist = -90;
  a.elbow = 60 + 32 * std::sin(2 * kPi * 1.6 * t);
  a.shrug = 8;
  a.protract = 4;
}

/// Free movement unlike any database motion: arm circles and reaches, torso twists and side
/// bends, a knee raised and held, a squat.
inline BodySpec free_spec(const BodyGeometry& g, double t) {
  IdleParams ip;
  BodySpec s = idle_spec(g, ip, t);
  const double w = 2 * kPi * t;
  auto window = [](double t, double a, double b, double ramp) {
    return smoothstep((t - a) / ramp) * (1 - smoothstep((t - b) / ramp));
  };
  // Arms: big, unsynchronised circles and reaches.
  s.arm[0].abduct = 70 + 55 * std::sin(0.31 * w);
  s.arm[0].swing = 45 * std::sin(0.23 * w + 1.0);
  s.arm[0].elbow = 35 + 30 * std::sin(0.41 * w + 0.5);
  s.arm[0].shrug = 6 * std::max(0.0, std::sin(0.31 * w));
  s.arm[1].abduct = 80 + 60 * std::sin(0.27 * w + 2.0);
  s.arm[1].swing = 50 * std::sin(0.19 * w + 2.5);
  s.arm[1].elbow = 40 + 35 * std::sin(0.37 * w + 1.7);
  s.arm[1].shrug = 6 * std::max(0.0, std::sin(0.27 * w + 2.0));
  // Torso twist and side bend.
  s.lowerback += Eigen::Vector3d(0, 14 * std::sin(0.2 * w), 12 * std::sin(0.15 * w + 0.4));
  s.upperback += Eigen::Vector3d(0, 10 * std::sin(0.2 * w), 8 * std::sin(0.15 * w + 0.4));
  // 1.5-3.5 s: left knee raised and held (weight on the right foot).
  const double knee = window(t, 1.5, 3.5, 0.4);
  s.root.x() -= 0.08 * knee;
  s.roll += 4 * knee;
  s.leg[0].ball += Eigen::Vector3d(0, 0.34, 0.18) * knee;
  s.leg[0].pitch += 20 * knee;
  // 4.5-6.5 s: squat and reach forward.
  const double squat = window(t, 4.5, 6.5, 0.5);
  s.root.y() -= 0.26 * squat;
  s.root.z() -= 0.08 * squat;
  s.pitch += 25 * squat;
  s.lowerback.x() += 15 * squat;
  s.lowerneck.x() -= 20 * squat;
  s.arm[0].swing = lerp(s.arm[0].swing, 75, squat);
  s.arm[1].swing = lerp(s.arm[1].swing, 75, squat);
  s.arm[0].abduct = lerp(s.arm[0].abduct, 15, squat);
  s.arm[1].abduct = lerp(s.arm[1].abduct, 15, squat);
  return s;
}

/// The performer script, about 55 s. Each segment's spec is in its own local time.
inline std::vector<PerformerSegment> performer_script(const BodyGeometry& g) {
  std::vector<PerformerSegment> v;
  auto add = [&](double dur, const char* mode, const char* motion, std::string parts, const char* note,
                 std::function<BodySpec(double)> f) {
    const double t0 = v.empty() ? 0.0 : v.back().t1;
    v.push_back({t0, t0 + dur, mode, motion, std::move(parts), note, std::move(f)});
  };
  auto idle = [g](double phase) {
    IdleParams p;
    p.phase = phase;
    return [g, p](double t) { return idle_spec(g, p, t); };
  };
  const std::string all = all_body_parts();
  add(4, "MC", "idle", "-", "standing", idle(0.0));
  add(7, "MC", "walk_forward", "-", "walking on the spot", [g](double t) { return gait_spec(g, in_place_walk(), t); });
  add(7, "HC", "walk_forward", "right_arm", "walking on the spot, waving the right arm", [g](double t) {
    BodySpec s = gait_spec(g, in_place_walk(), t);
    wave_right_arm(s, t);
    return s;
  });
  add(3, "MC", "walk_left", "-", "walking on the spot, turning left", [g](double t) {
    GaitParams p = in_place_walk();
    p.turn_deg_s = 22;
    return gait_spec(g, p, t);
  });
  add(3, "MC", "walk_right", "-", "walking on the spot, turning right (back to the front)", [g](double t) {
    GaitParams p = in_place_walk();
    p.heading0 = 66;
    p.turn_deg_s = -22;
    return gait_spec(g, p, t);
  });
  add(3, "MC", "idle", "-", "standing", idle(1.0));
  add(6, "MC", "run_forward", "-", "jogging on the spot", [g](double t) { return gait_spec(g, in_place_jog(), t); });
  add(3, "MC", "idle", "-", "standing", idle(2.0));
  add(3, "MC", "jump_low", "-", "a standing jump", [g](double t) {
    JumpParams p;
    p.rise = 0.22;
    p.forward = 0;
    p.t_stand = 0.3;
    p.arm_up = 60;
    return jump_spec(g, p, t);
  });
  add(2, "MC", "idle", "-", "standing", idle(3.0));
  add(7, "DM", "-", all, "free movement: arm circles, twists, a raised knee, a squat",
      [g](double t) { return free_spec(g, t); });
  add(3, "MC", "idle", "-", "standing", idle(4.0));
  return v;
}

constexpr double kPerformerRate = 30.0;
constexpr double kPerformerNoise = 0.004;  ///< metres, per coordinate (seeded Gaussian)
constexpr double kPerformerBlend = 0.5;    ///< seconds of crossfade around each segment boundary

/// The performer's BodySpec at time t (crossfading between segments).
inline BodySpec performer_spec(const std::vector<PerformerSegment>& script, double t) {
  std::size_t i = 0;
  while (i + 1 < script.size() && t >= script[i].t1) ++i;
  BodySpec s = script[i].spec(t - script[i].t0);
  const double h = kPerformerBlend / 2;
  if (i + 1 < script.size() && t > script[i].t1 - h) {
    const double w = smoothstep((t - (script[i].t1 - h)) / kPerformerBlend);
    s = blend(s, script[i + 1].spec(t - script[i + 1].t0), w);
  } else if (i > 0 && t < script[i].t0 + h) {
    const double w = smoothstep((t - (script[i].t0 - h)) / kPerformerBlend);
    s = blend(script[i - 1].spec(t - script[i - 1].t0), s, w);
  }
  return s;
}

/// Performer-space training examples (DESIGN.md "Real trackers": in-place mimicry recorded with
/// the tracker must enter the recogniser's training set; paper Sect. 6.2.2 "personalization"):
/// a separate teach take of the same performer mimicking each of the nine motions on the spot,
/// standing first (for calibration), with other phases, cadences, turn rates and jump heights
/// than the scripted performance. Every segment is MC of its motion.
inline std::vector<PerformerSegment> mimicry_script(const BodyGeometry& g) {
  std::vector<PerformerSegment> v;
  auto add = [&](double dur, const char* motion, const char* note, std::function<BodySpec(double)> f) {
    const double t0 = v.empty() ? 0.0 : v.back().t1;
    v.push_back({t0, t0 + dur, "MC", motion, "-", note, std::move(f)});
  };
  auto idle = [g](double phase) {
    IdleParams p;
    p.phase = phase;
    p.look = 7;
    return [g, p](double t) { return idle_spec(g, p, t); };
  };
  auto gait = [g](GaitParams p, double cycle_hz, double turn, double heading0) {
    p.cycle_hz = cycle_hz;
    p.turn_deg_s = turn;
    p.heading0 = heading0;
    p.phase0 = 0.3;
    return [g, p](double t) { return gait_spec(g, p, t); };
  };
  auto jump = [g](double rise) {
    JumpParams p;
    p.rise = rise;
    p.forward = 0;
    p.t_stand = 0.3;
    p.arm_up = 65;
    return [g, p](double t) { return jump_spec(g, p, t); };
  };
  add(5, "idle", "standing (teach take)", idle(0.6));
  add(8, "walk_forward", "walking on the spot", gait(in_place_walk(), 0.85, 0, 0));
  add(4, "walk_left", "walking on the spot, turning left", gait(in_place_walk(), 0.95, 25, 0));
  add(4, "walk_right", "walking on the spot, turning right", gait(in_place_walk(), 0.95, -25, 100));
  add(3, "idle", "standing", idle(2.4));
  add(6, "run_forward", "jogging on the spot", gait(in_place_jog(), 1.45, 0, 0));
  add(4, "run_left", "jogging on the spot, turning left", gait(in_place_jog(), 1.5, 35, 0));
  add(4, "run_right", "jogging on the spot, turning right", gait(in_place_jog(), 1.5, -35, 140));
  add(3, "idle", "standing", idle(3.7));
  add(3, "jump_low", "a standing jump", jump(0.18));
  add(2, "idle", "standing", idle(4.4));
  add(3, "jump_high", "a high standing jump", jump(0.4));
  add(3, "idle", "standing", idle(5.1));
  return v;
}

/// A script as tracker frames (15 TrackerJoints, confidence 1, seeded noise).
inline std::vector<TrackerFrame> script_frames(const std::vector<PerformerSegment>& script, std::uint64_t seed) {
  const Body& body = demo_performer_body();
  const JointMap map = cmu_map(body.skeleton);
  const int n = static_cast<int>(std::floor(script.back().t1 * kPerformerRate + 1e-9));
  Rng rng(seed);
  std::vector<TrackerFrame> frames;
  frames.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double t = k / kPerformerRate;
    DofFrame f = solve(body, performer_spec(script, t));
    round_frame(body, f);
    TrackerFrame tf;
    pose_to_tracker(body.skeleton, pose_of(body, f), map, t, tf);
    for (int j = 0; j < kTrackerJointCount; ++j) {
      for (int c = 0; c < 3; ++c) tf.position[j][c] += kPerformerNoise * rng.normal();
      tf.confidence[j] = 1.0f;
    }
    frames.push_back(tf);
  }
  return frames;
}

/// The performer as tracker frames.
inline std::vector<TrackerFrame> performer_frames() {
  return script_frames(performer_script(geometry_of(demo_performer_body())), 0x70e7f0e3ull);
}

/// The teach take (mimicry_script) as tracker frames.
inline std::vector<TrackerFrame> mimicry_frames() {
  return script_frames(mimicry_script(geometry_of(demo_performer_body())), 0x3a1c5e77ull);
}

/// The recording as JSON lines in the project's recording format (adapters/recording/,
/// "puppetry-recording" version 1): the adapter's header and frame lines, with times rounded to
/// 0.1 ms and positions to 1 mm first so the shortest round-trip numbers stay short.
inline std::string recording_text(const std::vector<TrackerFrame>& frames, double rate, const std::string& source) {
  recording::Header h;
  h.rate = rate;
  h.source = source;
  std::string s = recording::header_line(h) + "\n";
  TrackerFrame r;
  for (const TrackerFrame& f : frames) {
    r = f;
    r.time = rounded(f.time, 4);
    for (int j = 0; j < f.joint_count; ++j)
      for (int c = 0; c < 3; ++c) r.position[j][c] = rounded(f.position[j][c], 3);
    recording::frame_line(s, r);
    s += "\n";
  }
  return s;
}

/// The part of a jump segment the body actually jumps, as [a, b) in the segment's local seconds:
/// from the first frame the root moves 1 cm from its standing height (the crouch) to the end of the
/// recovery, at the performer's rate -- the rule segments_of (demo_material.hpp) labels the jump
/// clips of the database with; the standing frames before and after are idle there, and here.
inline std::pair<double, double> jump_extent(const PerformerSegment& seg) {
  const Body& body = demo_performer_body();
  const int n = static_cast<int>(std::floor((seg.t1 - seg.t0) * kPerformerRate + 1e-9));
  std::vector<double> y(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) y[static_cast<std::size_t>(k)] = solve(body, seg.spec(k / kPerformerRate)).root_pos.y();
  int a = 0, b = n - 1;
  while (a < n - 1 && std::abs(y[static_cast<std::size_t>(a)] - y[0]) < 0.01) ++a;
  while (b > a && std::abs(y[static_cast<std::size_t>(b)] - y[0]) < 0.01) --b;
  return {a / kPerformerRate, (b + 1) / kPerformerRate};
}

/// Ground truth of the performer script as TSV: t0, t1, mode, motion, user_parts, note. A jump
/// segment is written as three rows, MC idle while the performer still stands, the jump, MC idle
/// once recovered (jump_extent), as the database's jump clips are labelled.
inline std::string performer_truth_text(const std::vector<PerformerSegment>& script) {
  std::string s = "t0\tt1\tmode\tmotion\tuser_parts\tnote\n";
  auto row = [&s](double t0, double t1, const std::string& mode, const std::string& motion, const std::string& parts,
                  const std::string& note) {
    s += fmt(t0, 3) + "\t" + fmt(t1, 3) + "\t" + mode + "\t" + motion + "\t" + parts + "\t" + note + "\n";
  };
  for (const auto& seg : script) {
    if (seg.motion.rfind("jump", 0) != 0) {
      row(seg.t0, seg.t1, seg.mode, seg.motion, seg.user_parts, seg.note);
      continue;
    }
    const auto [a, b] = jump_extent(seg);
    row(seg.t0, seg.t0 + a, "MC", "idle", "-", "standing, before the jump");
    row(seg.t0 + a, seg.t0 + b, seg.mode, seg.motion, seg.user_parts, seg.note + " (crouch to recovery)");
    row(seg.t0 + b, seg.t1, "MC", "idle", "-", "standing, after the jump");
  }
  return s;
}

}  // namespace author
}  // namespace puppetry
