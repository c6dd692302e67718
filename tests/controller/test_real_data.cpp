// The controller on real CMU clips (../shared/data/cmu, skipped when absent): MC root speed
// against INDEX.tsv's measured speed, turning, HC walk + wave with another subject as the
// performer, stooping, walls, and DM retargeting between two real skeletons.
#include <puppetry/control/controller.hpp>

#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>

#include "scenario.hpp"
#include "test_data.hpp"

#include <catch2/catch.hpp>

using namespace puppetry;
using synth::V;

namespace {

struct Cmu {
  Skeleton character;  // subject 16
  Skeleton performer;  // subject 02, another person
  MotionLibrary lib;
  std::vector<asf::IndexRow> rows;
  double walk_speed = 0;  // INDEX.tsv mean_speed_mps of the walk clip
};

const asf::IndexRow& row(const std::vector<asf::IndexRow>& rows, const std::string& file) {
  for (const auto& r : rows)
    if (r.file == file) return r;
  throw Error("INDEX.tsv has no " + file);
}

// idle (a standing segment of 16_01), walk_forward 16_15, walk_right 16_30, jump_low (16_01 jump).
const Cmu& cmu() {
  static Cmu c = [] {
    Cmu c;
    const auto dir = puppetry_test::cmu_dir();
    c.rows = asf::read_clip_index((dir / "INDEX.tsv").string());
    c.character = asf::read_asf((dir / "16" / "16.asf").string()).skeleton;
    c.performer = asf::read_asf((dir / "02" / "02.asf").string()).skeleton;
    asf::ClipLoader loader;
    const Clip walk = loader.load(row(c.rows, "16/16_15.amc"));
    const Clip right = loader.load(row(c.rows, "16/16_30.amc"));
    const Clip jumps = loader.load(row(c.rows, "16/16_01.amc"));
    auto cut = [](const Clip& src, int first, int last, const char* name) {  // 1-based inclusive
      Clip out;
      out.name = name;
      out.skeleton = src.skeleton;
      out.fps = src.fps;
      out.frames.assign(src.frames.begin() + (first - 1), src.frames.begin() + last);
      return out;
    };
    c.lib.add_motion("idle", {cut(jumps, 1, 71, "16_01 idle")});
    c.lib.add_motion("walk_forward", {walk});
    c.lib.add_motion("walk_left", {walk});  // no subject-16 walk_left here; unused
    c.lib.add_motion("walk_right", {cut(right, 57, 167, "16_30 turn")});
    c.lib.add_motion("jump_low", {cut(jumps, 72, 272, "16_01 jump")});
    c.walk_speed = 1.10;  // INDEX.tsv mean_speed_mps for 16_15
    return c;
  }();
  return c;
}

const CharacterState& step(Controller<ScriptedRecogniser>& ctl, const Skeleton& performer, const Pose& q, double t,
                           double dt) {
  return ctl.update(synth::sensor_frame(performer, q, t), dt);
}

Controller<ScriptedRecogniser> make(const Cmu& c, ScriptedRecogniser r) {
  Controller<ScriptedRecogniser> ctl(c.character, c.lib, std::move(r));
  const auto calib = synth::stance(c.performer, 10);
  ctl.calibrate(calib.data(), static_cast<int>(calib.size()));
  return ctl;
}

}  // namespace

TEST_CASE("real CMU: MC walk travels at the clip's measured speed within 10 %, walk right turns right",
          "[controller][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const Cmu& c = cmu();
  {
    auto ctl = make(c, ScriptedRecogniser({{1e300, ScriptedRecogniser::mc(synth::kWalk)}}));
    const Pose q = synth::standing(c.performer);
    V start = V::Zero();
    for (int k = 0; k < 330; ++k) {  // 11 s at 30 Hz; the first second is not measured
      const CharacterState& st = step(ctl, c.performer, q, k / 30.0, 1.0 / 30);
      if (k == 30) start = st.root_position;
    }
    const double speed = (ctl.state().root_position - start).norm() / 10.0;
    INFO("MC speed " << speed << " m/s; INDEX.tsv says " << c.walk_speed << "; loop speed "
                     << ctl.player().track(c.lib.motions[synth::kWalk].clips[0]).speed);
    CHECK(speed == Approx(c.walk_speed).epsilon(0.10));
  }
  {
    auto ctl = make(c, ScriptedRecogniser({{1e300, ScriptedRecogniser::mc(synth::kWalkRight)}}));
    const Pose q = synth::standing(c.performer);
    double turned = 0, last = 0;
    for (int k = 0; k < 60; ++k) {
      const double y = step(ctl, c.performer, q, k / 30.0, 1.0 / 30).root_yaw;
      if (k > 0) turned += std::atan2(std::sin(y - last), std::cos(y - last));
      last = y;
    }
    INFO("turned " << turned << " rad in 2 s of walk_right");
    CHECK(turned < -1.0);  // to the right (negative yaw about +Y)
  }
}

TEST_CASE("real CMU: HC walk + wave, performer of another subject", "[controller][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const Cmu& c = cmu();
  const Skeleton& s = c.character;
  auto ctl = make(c, ScriptedRecogniser({{1e300, ScriptedRecogniser::hc(synth::kWalk, BodyPartMask(1u << kBodyRightArm))}}));
  const int thorax = s.at("thorax"), feet[2] = {s.at("lfoot"), s.at("rfoot")};
  std::vector<V> p(s.size()), clip_p(s.size());
  std::vector<Eigen::Quaterniond> q(s.size());
  double worst_hand = 0, worst_foot = 0;
  for (int k = 0; k < 150; ++k) {
    const double t = k / 30.0;
    const CharacterState& st = step(ctl, c.performer, synth::waving(c.performer, t), t, 1.0 / 30);
    if (t < 0.5) continue;
    forward_kinematics(s, st.pose, p.data(), q.data());
    forward_kinematics(s, ctl.player().pose(), clip_p.data(), nullptr);
    for (int f : feet) worst_foot = std::max(worst_foot, (p[f] - clip_p[f]).norm());
    const Retargeter& rt = ctl.retargeter();
    const Eigen::Quaterniond body = q[thorax] * rt.rest_body_frame(Anchor::Chest) * rt.body_frame(Anchor::Chest).conjugate();
    const TrackerFrame cp = synth::points(s, st.pose);
    const V want = cp.position[kNeck] + body * (rt.point(kRightHand) - rt.point(kNeck));
    worst_hand = std::max(worst_hand, (cp.position[kRightHand] - want).norm());
  }
  INFO("hand " << worst_hand << " m from the performer's (character body frame), feet " << worst_foot << " m from the clip");
  CHECK(worst_hand < 0.05);
  CHECK(worst_foot < 1e-6);
}

TEST_CASE("real CMU: stooping under a ceiling 15 cm below the head, walls on a 60 s walk", "[controller][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const Cmu& c = cmu();
  const Skeleton& s = c.character;
  const Pose stand = synth::standing(c.performer);
  {
    auto ctl = make(c, ScriptedRecogniser({{1e300, ScriptedRecogniser::mc(synth::kWalk)}}));
    // Head top over the walk (as the player plays it).
    double head = -1e9;
    std::vector<V> p(s.size()), clip_p(s.size());
    std::vector<Eigen::Quaterniond> q(s.size());
    {
      auto probe = make(c, ScriptedRecogniser({{1e300, ScriptedRecogniser::mc(synth::kWalk)}}));
      for (int k = 0; k < 300; ++k) {
        const CharacterState& st = step(probe, c.performer, stand, k / 30.0, 1.0 / 30);
        forward_kinematics(s, st.pose, p.data(), q.data());
        head = std::max(head, tip_position(s, s.at("head"), p.data(), q.data()).y());
      }
    }
    Ceiling ceil;
    ceil.min = Eigen::Vector2d(-3, 2);
    ceil.max = Eigen::Vector2d(3, 6);
    ceil.height = head - 0.15;
    ctl.environment().ceilings.push_back(ceil);
    double worst_head = -1e9, worst_foot = 0;
    int under = 0, planted = 0;
    for (int k = 0; k < 270; ++k) {
      const CharacterState& st = step(ctl, c.performer, stand, k / 30.0, 1.0 / 30);
      forward_kinematics(s, st.pose, p.data(), q.data());
      forward_kinematics(s, ctl.player().pose(), clip_p.data(), nullptr);
      const V top = tip_position(s, s.at("head"), p.data(), q.data());
      const Eigen::Vector2d h(top.x(), top.z());
      if (((ceil.min - h).cwiseMax(h - ceil.max).cwiseMax(0.0)).norm() <= ctl.environment().options.head_radius) {
        ++under;
        worst_head = std::max(worst_head, top.y() - ceil.height);
      }
      for (int f = 0; f < 2; ++f)
        if (ctl.player().contact(f)) {
          ++planted;
          const int j = f == 0 ? s.at("lfoot") : s.at("rfoot");
          worst_foot = std::max(worst_foot, (p[j] - clip_p[j]).norm());
        }
    }
    INFO("under " << under << " frames, head top - ceiling " << worst_head << ", planted " << planted
                  << " foot frames, worst " << worst_foot << " m");
    CHECK(under > 60);
    CHECK(worst_head <= 1e-6);
    CHECK(planted > 60);
    CHECK(worst_foot < 0.02);
  }
  {
    auto ctl = make(c, ScriptedRecogniser({{1e300, ScriptedRecogniser::mc(synth::kWalk)}}));
    ctl.environment().walls.push_back({Eigen::Vector2d(-100, 6), Eigen::Vector2d(100, 6)});
    double max_z = -1e9;
    for (int k = 0; k < 1800; ++k) {
      const CharacterState& st = step(ctl, c.performer, stand, k / 30.0, 1.0 / 30);
      max_z = std::max(max_z, st.pose.root.z());
    }
    INFO("closest root z " << max_z);
    CHECK(max_z < 6.0 - ctl.environment().options.body_radius + 1e-6);
    CHECK(max_z > 5.0);
  }
}

TEST_CASE("real CMU: DM retargeting of subject 02's walk onto subject 16 within 5 cm", "[controller][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const Cmu& c = cmu();
  asf::ClipLoader loader;
  const Clip walk02 = loader.load(row(c.rows, "02/02_01.amc"));
  Retargeter rt(c.character, cmu_retarget_rig(c.character));
  const auto calib = synth::stance(c.performer, 10);
  rt.calibrate(calib.data(), static_cast<int>(calib.size()));
  double worst = 0;
  int worst_joint = 0;
  Pose out = Pose::rest(c.character);
  for (int k = 0; k < walk02.frame_count(); k += 4) {
    Pose q = walk02.frames[k];
    q.root -= V(walk02.frames[0].root.x(), 0, walk02.frames[0].root.z());
    rt.update(synth::sensor_frame(c.performer, q, k / 120.0, 4.0));
    rt.solve(Pose::rest(c.character), nullptr, out);
    const TrackerFrame cp = synth::points(c.character, out);
    for (int j = 0; j < kTrackerJointCount; ++j) {
      const double d = (cp.position[j] - rt.point(j)).norm();
      if (d > worst) { worst = d; worst_joint = j; }
    }
  }
  INFO("worst joint distance " << worst << " m (" << tracker_joint_name(worst_joint) << "), scale "
                               << rt.calibration().scale);
  CHECK(worst < 0.05);
}
