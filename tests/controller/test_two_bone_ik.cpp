// Two-bone IK (paper Sect. 5.1 / 6.1, Kallmann's analytic solver): reachable targets within 1 mm,
// unreachable ones give a straight limb pointing at the target, degenerate input gives no NaN.
#include <puppetry/control/two_bone_ik.hpp>

#include "synthetic.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace puppetry;
using synth::V;

TEST_CASE("two-bone IK reaches random reachable targets within 1 mm", "[controller][ik]") {
  const Skeleton s = synth::cmu_like();
  const int hip = s.at("lfemur"), knee = s.at("ltibia"), ankle = s.at("lfoot");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<V> p(s.size());
  std::vector<Eigen::Quaterniond> q(s.size());
  int tested = 0;
  double worst = 0;
  for (int it = 0; it < 2000; ++it) {
    Pose pose = Pose::rest(s);
    pose.local[0] = Eigen::Quaterniond(Eigen::AngleAxisd(u(rng) * M_PI, V(u(rng), u(rng), u(rng)).normalized()));
    pose.local[hip] = Eigen::Quaterniond(Eigen::AngleAxisd(u(rng), V(u(rng), u(rng), u(rng)).normalized()));
    pose.local[knee] = synth::rx(0.5 * (u(rng) + 1));
    forward_kinematics(s, pose, p.data(), q.data());
    const double l1 = (p[knee] - p[hip]).norm(), l2 = (p[ankle] - p[knee]).norm();
    V dir(u(rng), u(rng), u(rng));
    if (dir.norm() < 1e-3) continue;
    const double d = std::abs(l1 - l2) + 0.02 + (l1 + l2 - std::abs(l1 - l2) - 0.03) * 0.5 * (u(rng) + 1);
    const V target = p[hip] + d * dir.normalized();
    const bool reached = two_bone_ik(s, pose, hip, knee, ankle, target, V(u(rng), u(rng), u(rng)), p.data(), q.data());
    CHECK(reached);
    std::vector<V> p2 = global_positions(s, pose);
    const double err = (p2[ankle] - target).norm();
    worst = std::max(worst, err);
    CHECK((p[ankle] - p2[ankle]).norm() < 1e-9);  // the FK buffers were kept consistent
    CHECK((p2[knee] - p2[hip]).norm() == Approx(l1).margin(1e-9));  // bone lengths unchanged
    ++tested;
  }
  INFO("worst error " << worst << " m over " << tested << " targets");
  CHECK(worst < 1e-3);
  CHECK(tested > 1900);
}

TEST_CASE("two-bone IK bends towards the pole", "[controller][ik]") {
  const Skeleton s = synth::cmu_like();
  const int hip = s.at("lfemur"), knee = s.at("ltibia"), ankle = s.at("lfoot");
  Pose pose = Pose::rest(s);  // straight leg: no bend plane of its own
  std::vector<V> p(s.size());
  std::vector<Eigen::Quaterniond> q(s.size());
  forward_kinematics(s, pose, p.data(), q.data());
  const V target = p[hip] + V(0, -0.7, 0);
  two_bone_ik(s, pose, hip, knee, ankle, target, V(0, 0, 1), p.data(), q.data());
  const auto g = global_positions(s, pose);
  CHECK((g[ankle] - target).norm() < 1e-6);
  CHECK(g[knee].z() > p[hip].z() + 0.1);  // the knee went forward, to the pole
}

TEST_CASE("two-bone IK: unreachable targets give a straight limb pointing at them", "[controller][ik]") {
  const Skeleton s = synth::cmu_like();
  const int sh = s.at("rhumerus"), el = s.at("rradius"), wr = s.at("rwrist");
  Pose pose = Pose::rest(s);
  pose.local[el] = synth::ry(1.0);
  std::vector<V> p(s.size());
  std::vector<Eigen::Quaterniond> q(s.size());
  forward_kinematics(s, pose, p.data(), q.data());
  const double l = s.offsets[el].norm() + s.offsets[wr].norm();
  for (const V& target : {V(p[sh] + V(0, 0, 3)), V(p[sh] + V(0.5, 2, -1)), V(p[sh] + V(0, -l * 1.001, 0))}) {
    const bool reached = two_bone_ik(s, pose, sh, el, wr, target, V(0, 0, -1), p.data(), q.data());
    CHECK_FALSE(reached);
    const auto g = global_positions(s, pose);
    const V dir = (target - g[sh]).normalized();
    CHECK((g[el] - g[sh]).normalized().dot(dir) > 1 - 1e-9);
    CHECK((g[wr] - g[el]).normalized().dot(dir) > 1 - 1e-9);
    CHECK((g[wr] - g[sh]).norm() == Approx(l).epsilon(1e-9));
  }
}

TEST_CASE("two-bone IK: degenerate input gives no NaN", "[controller][ik]") {
  const V a(0, 1, 0), b(0, 0.5, 0), c(0, 0, 0);
  const V nan(std::nan(""), 0, 0);
  struct Case { V a, b, c, t, pole; };
  const Case cases[] = {
      {a, b, c, a, V(0, 0, 1)},                    // target at the root
      {a, b, c, V(0, 0.2, 0), V(0, 1, 0)},         // pole parallel to the limb
      {a, b, c, V(0, 0.2, 0), V::Zero()},          // no pole
      {a, a, c, V(0, 0.2, 0.3), V(0, 0, 1)},       // zero-length upper bone
      {a, b, b, V(0, 0.2, 0.3), V(0, 0, 1)},       // zero-length lower bone
      {a, a, a, V(1, 2, 3), V(0, 0, 1)},           // both zero
      {a, b, c, nan, V(0, 0, 1)},                  // non-finite target
      {a, b, c, V(0, 0.2, 0.3), nan},              // non-finite pole
      {a, b, V(0, 1, 0), V(0, 1, 0), V(0, 1, 0)},  // folded limb, target at root, pole along it
  };
  for (const Case& k : cases) {
    const TwoBoneSolution s = solve_two_bone(k.a, k.b, k.c, k.t, k.pole);
    CHECK(s.mid.allFinite());
    CHECK(s.end.allFinite());
  }
  // And through the pose path, with a zero-length bone in the skeleton.
  Skeleton s;
  s.add("root", -1, V(0, 1, 0));
  s.add("upper", 0, V::Zero());
  s.add("mid", 1, V::Zero());
  s.add("end", 2, V(0, -0.5, 0));
  Pose pose = Pose::rest(s);
  std::vector<V> p(4);
  std::vector<Eigen::Quaterniond> q(4);
  forward_kinematics(s, pose, p.data(), q.data());
  two_bone_ik(s, pose, 1, 2, 3, V(0, 1, 0), V(0, 1, 0), p.data(), q.data());
  CHECK(pose.valid());
}
