#include <puppetry/core/joint_map.hpp>

#include <catch2/catch.hpp>

using namespace puppetry;

TEST_CASE("ready joint maps are valid and map onto the 15 tracker joints", "[core]") {
  for (const JointMap& m : {nite2_map(), kinect_v1_map(), kinect_v2_map(), msr_action3d_map()}) {
    INFO(m.source.name);
    CHECK(m.target.size() == kTrackerJointCount);
    CHECK_NOTHROW(m.validate());
  }
  CHECK(kinect_v1_map().source.size() == 20);
  CHECK(kinect_v2_map().source.size() == 25);
  CHECK(msr_action3d_map().source.size() == 20);
}

TEST_CASE("kinect v1 map synthesises the torso between hip and shoulder centres", "[core]") {
  JointMap m = kinect_v1_map();
  TrackerFrame in;
  in.joint_count = 20;
  for (int j = 0; j < 20; ++j) {
    in.position[j] = Eigen::Vector3d(j, 0, 0);
    in.confidence[j] = 1.0f;
  }
  in.position[0] = Eigen::Vector3d(0, 1, 0);  // HipCenter
  in.position[2] = Eigen::Vector3d(0, 1.5, 0);  // ShoulderCenter
  in.confidence[2] = 0.5f;
  TrackerFrame out;
  m.apply(in, out);
  CHECK(out.joint_count == 15);
  CHECK(out.position[kTorso].isApprox(Eigen::Vector3d(0, 1.25, 0)));
  CHECK(out.confidence[kTorso] == 0.5f);
  CHECK(out.position[kHead].x() == 3);
  CHECK(out.position[kLeftFoot].x() == 14);  // AnkleLeft
}

TEST_CASE("cmu map names every bone it needs", "[core]") {
  Skeleton s;
  const auto& names = cmu_bone_names();
  s.add(names[0], -1, Eigen::Vector3d::Zero());
  for (std::size_t j = 1; j < names.size(); ++j) s.add(names[j], 0, Eigen::Vector3d(0, 0.1 * j, 0), Eigen::Vector3d(0, 0.1, 0));
  JointMap m = cmu_map(s);
  TrackerFrame f;
  pose_to_tracker(s, Pose::rest(s), m, 0.5, f);
  CHECK(f.joint_count == 15);
  CHECK(f.time == 0.5);
  CHECK(f.position[kHead].y() == Approx(0.1 * 16 + 0.05));
  CHECK(f.position[kTorso].y() == Approx(0.5 * 0.1 * 14));
  Skeleton partial;
  partial.add("root", -1, Eigen::Vector3d::Zero());
  CHECK_THROWS_WITH(cmu_map(partial), Catch::Contains("lowerneck"));
}
