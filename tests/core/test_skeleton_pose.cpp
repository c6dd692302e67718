#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>

#include <catch2/catch.hpp>

using namespace puppetry;

static Skeleton chain3() {
  Skeleton s;
  s.add("root", -1, Eigen::Vector3d(0, 1, 0));
  s.add("a", 0, Eigen::Vector3d(0, 0.5, 0));
  s.add("b", 1, Eigen::Vector3d(0, 0.5, 0), Eigen::Vector3d(0, 0.2, 0));
  return s;
}

TEST_CASE("skeleton validates topology and names", "[core]") {
  Skeleton s = chain3();
  REQUIRE_NOTHROW(s.validate());
  CHECK(s.find("b") == 2);
  CHECK(s.find("zz") == -1);
  CHECK_THROWS_AS(s.at("zz"), Error);
  CHECK(s.bone_length(2) == Approx(0.5));
  CHECK(s.children(0) == std::vector<int>{1});
  s.names[2] = "a";
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("repeated"));
  CHECK_THROWS_AS(Skeleton().validate(), Error);
  Skeleton bad;
  CHECK_THROWS_AS(bad.add("x", 3, Eigen::Vector3d::Zero()), Error);
}

TEST_CASE("forward kinematics composes rotations down the chain", "[core]") {
  Skeleton s = chain3();
  Pose p = Pose::rest(s);
  auto rest = global_positions(s, p);
  CHECK(rest[2].isApprox(Eigen::Vector3d(0, 2, 0)));
  // Rotate joint a by 90 degrees about +Z: b moves to -X.
  p.local[1] = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  Eigen::Vector3d pos[3];
  Eigen::Quaterniond q[3];
  forward_kinematics(s, p, pos, q);
  CHECK((pos[2] - Eigen::Vector3d(-0.5, 1.5, 0)).norm() < 1e-12);
  CHECK((tip_position(s, 2, pos, q) - Eigen::Vector3d(-0.7, 1.5, 0)).norm() < 1e-12);
  CHECK(p.valid());
  p.local[2].coeffs()(0) = NAN;
  CHECK_FALSE(p.valid());
}
