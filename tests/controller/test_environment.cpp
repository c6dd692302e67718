// Environment constraints E (paper Sect. 5.1, Fig. 4): stooping under ceilings with the feet
// planted on the clip's contacts by two-bone IK, the head never through; walls the root never
// crosses.
#include <puppetry/control/controller.hpp>

#include "scenario.hpp"

#include <catch2/catch.hpp>

using namespace puppetry;
using synth::V;

namespace {

struct Walker {
  Skeleton character = synth::cmu_like();
  Skeleton performer = synth::cmu_like(0.9);
  Controller<ScriptedRecogniser> ctl;
  explicit Walker(int motion, ControllerOptions opt = {})
      : ctl(character, synth::library(character), ScriptedRecogniser({{1e300, ScriptedRecogniser::mc(motion)}}), opt) {
    const auto calib = synth::stance(performer, 10);
    ctl.calibrate(calib.data(), static_cast<int>(calib.size()));
  }
  const CharacterState& step(double t, double dt) {
    return ctl.update(synth::sensor_frame(performer, synth::standing(performer), t), dt);
  }
};

double max_head_top(const Skeleton& s, const Clip& c) {
  double m = -1e9;
  std::vector<V> p(s.size());
  std::vector<Eigen::Quaterniond> q(s.size());
  for (const Pose& f : c.frames) {
    forward_kinematics(s, f, p.data(), q.data());
    m = std::max(m, tip_position(s, s.at("head"), p.data(), q.data()).y());
  }
  return m;
}

}  // namespace

TEST_CASE("stooping: under a ceiling 15 cm below the head, head under it and planted feet on the clip's contacts",
          "[controller][environment][stoop]") {
  for (double lower : {0.15, 0.6}) {
    INFO("ceiling " << lower << " m below the head");
    Walker w(synth::kWalk);
    const Skeleton& s = w.character;
    const double head = max_head_top(s, synth::library(s).clips[w.ctl.library().motions[synth::kWalk].clips[0]]);
    Ceiling c;
    c.min = Eigen::Vector2d(-1, 3);
    c.max = Eigen::Vector2d(1, 6);
    c.height = head - lower;
    w.ctl.environment().ceilings.push_back(c);
    const double dt = 1.0 / 30;
    const int head_j = s.at("head");
    const int feet[2] = {s.at("lfoot"), s.at("rfoot")};
    std::vector<V> p(s.size()), clip_p(s.size());
    std::vector<Eigen::Quaterniond> q(s.size());
    int under = 0, planted = 0;
    double worst_head = -1e9, worst_foot = 0, max_stoop = 0;
    for (int k = 0; k < 240; ++k) {
      const CharacterState& st = w.step(k * dt, dt);
      forward_kinematics(s, st.pose, p.data(), q.data());
      const V top = tip_position(s, head_j, p.data(), q.data());
      max_stoop = std::max(max_stoop, st.stoop);
      const Eigen::Vector2d h(top.x(), top.z());
      const Eigen::Vector2d d = (c.min - h).cwiseMax(h - c.max).cwiseMax(0.0);
      if (d.norm() <= w.ctl.environment().options.head_radius) {
        ++under;
        worst_head = std::max(worst_head, top.y() - c.height);
      }
      forward_kinematics(s, w.ctl.player().pose(), clip_p.data(), nullptr);
      for (int f = 0; f < 2; ++f)
        if (w.ctl.player().contact(f)) {
          ++planted;
          worst_foot = std::max(worst_foot, (p[feet[f]] - clip_p[feet[f]]).norm());
        }
    }
    INFO("frames under " << under << ", head top - ceiling " << worst_head << " m, planted foot frames " << planted
                         << ", worst foot " << worst_foot << " m, max stoop " << max_stoop);
    CHECK(under > 50);
    CHECK(worst_head <= 1e-6);
    CHECK(planted > 50);
    CHECK(worst_foot < 0.02);
    CHECK(max_stoop > lower);
  }
}

TEST_CASE("walls: the root never crosses a wall in a 60 s walk towards it", "[controller][environment][walls]") {
  SECTION("segment, slide") {
    Walker w(synth::kWalk);
    w.ctl.environment().walls.push_back({Eigen::Vector2d(-5, 8), Eigen::Vector2d(5, 8)});
    double max_z = -1e9, max_player_z = -1e9;
    for (int k = 0; k < 1800; ++k) {
      const CharacterState& st = w.step(k / 30.0, 1.0 / 30);
      max_z = std::max(max_z, st.pose.root.z());
      max_player_z = std::max(max_player_z, st.root_position.z());
    }
    INFO("closest root z " << max_z);
    CHECK(max_z < 8.0 - 0.3 + 1e-6);
    CHECK(max_player_z > 7.5);  // it did walk up to the wall
  }
  SECTION("turning into a plane: slides along, never through") {
    Walker w(synth::kWalkRight);
    WallPlane pl;
    pl.point = Eigen::Vector2d(-2.0, 0);
    pl.normal = Eigen::Vector2d(1, 0);  // free side x > -2
    w.ctl.environment().planes.push_back(pl);
    w.ctl.environment().walls.push_back({Eigen::Vector2d(-3, 1.5), Eigen::Vector2d(3, 1.5)});
    double min_x = 1e9, max_z = -1e9;
    for (int k = 0; k < 1800; ++k) {
      const CharacterState& st = w.step(k / 30.0, 1.0 / 30);
      min_x = std::min(min_x, st.pose.root.x());
      max_z = std::max(max_z, st.pose.root.z());
      REQUIRE(w.ctl.environment().clear_of_walls(Eigen::Vector2d(st.root_position.x(), st.root_position.z()), 1e-6));
    }
    CHECK(min_x > -2.0 + 0.3 - 1e-6);
    CHECK(max_z < 1.5 - 0.3 + 1e-6);
  }
  SECTION("stop response") {
    ControllerOptions o;
    Walker w(synth::kWalk, o);
    w.ctl.environment().options.wall_response = WallResponse::Stop;
    w.ctl.environment().walls.push_back({Eigen::Vector2d(-5, 3), Eigen::Vector2d(5, 3)});
    double max_z = -1e9;
    for (int k = 0; k < 1800; ++k) max_z = std::max(max_z, w.step(k / 30.0, 1.0 / 30).pose.root.z());
    CHECK(max_z < 3.0 - 0.3 + 1e-6);
    CHECK(max_z > 2.5);
  }
}

TEST_CASE("environment queries: stoop ramp and wall pushes", "[controller][environment]") {
  Environment e;
  e.ceilings.push_back({Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), 1.5});
  CHECK(e.stoop_needed(V(0.5, 1.7, 0.5)) == Approx(0.2 + e.options.head_clearance));
  CHECK(e.stoop_needed(V(0.5, 1.7, -5)) == 0.0);
  CHECK(e.stoop_needed(V(0.5, 1.4, 0.5)) == 0.0);
  const double mid = e.stoop_needed(V(0.5, 1.7, -e.options.head_radius - 0.5 * e.options.stoop_approach));
  CHECK(mid == Approx(0.5 * (0.2 + e.options.head_clearance)));
  e.walls.push_back({Eigen::Vector2d(-1, 2), Eigen::Vector2d(1, 2)});
  // Tunnelling through in one big step is caught.
  const Eigen::Vector2d to = e.constrain_move(Eigen::Vector2d(0, 0), Eigen::Vector2d(0.2, 5));
  CHECK(to.y() < 2.0 - e.options.body_radius + 1e-9);
  CHECK(e.clear_of_walls(to));
}
