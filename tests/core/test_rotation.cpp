// rotation_between (core/rotation.hpp): unit length, takes a onto b's direction, by the smallest
// angle, and handles parallel and antiparallel directions.
#include <puppetry/core/rotation.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using puppetry::rotation_between;

TEST_CASE("rotation_between: the shortest rotation taking a onto b", "[rotation]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d a(g(rng), g(rng), g(rng)), b(g(rng), g(rng), g(rng));
    const Eigen::Quaterniond q = rotation_between(a * 3.0, b * 0.2);  // lengths do not matter
    REQUIRE(std::abs(q.norm() - 1.0) < 1e-12);
    REQUIRE(((q * a.normalized()) - b.normalized()).norm() < 1e-9);
    // the smallest angle: the rotation angle equals the angle between the directions
    const double angle = 2.0 * std::acos(std::min(1.0, std::abs(q.w())));
    REQUIRE(std::abs(angle - std::acos(a.normalized().dot(b.normalized()))) < 1e-6);
  }
}

TEST_CASE("rotation_between: parallel gives identity, antiparallel a half turn", "[rotation]") {
  const Eigen::Vector3d a(0.3, -1.2, 0.5);
  const Eigen::Quaterniond same = rotation_between(a, 2.0 * a);
  REQUIRE(same.angularDistance(Eigen::Quaterniond::Identity()) < 1e-9);
  for (const Eigen::Vector3d& d : {a, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, -1)}) {
    const Eigen::Quaterniond q = rotation_between(d, -d);
    REQUIRE(std::abs(q.norm() - 1.0) < 1e-12);
    REQUIRE(((q * d.normalized()) + d.normalized()).norm() < 1e-9);
    REQUIRE(std::isfinite(q.w()));
  }
}
