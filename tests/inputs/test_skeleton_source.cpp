#include <puppetry/input/skeleton_source.hpp>

#include <catch2/catch.hpp>

using namespace puppetry;

namespace {
struct Minimal {
  JointSet set = kinect_v1_map().source;
  int n = 0;
  bool next(TrackerFrame& f) {
    if (n == 3) return false;
    f.time = n++ / 30.0;
    f.joint_count = 20;
    for (int j = 0; j < 20; ++j) {
      f.position[j] = Eigen::Vector3d(j, n, 0);
      f.confidence[j] = 1.0f;
    }
    return true;
  }
  const JointSet& joints() const { return set; }
  double nominal_rate() const { return 30.0; }
};
struct NotASource {
  bool next(int&) { return false; }
};
}  // namespace

TEST_CASE("skeleton source concept is detected at compile time", "[inputs]") {
  STATIC_REQUIRE(is_skeleton_source_v<Minimal>);
  STATIC_REQUIRE(is_skeleton_source_v<FrameSequence>);
  STATIC_REQUIRE(!is_skeleton_source_v<NotASource>);
  STATIC_REQUIRE(is_skeleton_source_v<MappedSource<Minimal>>);
  Minimal m;
  CHECK(source_orientations(m) == nullptr);
  CHECK(source_body(m) == 0);
}

TEST_CASE("tracker_map_for picks the ready map by name or by joint names", "[inputs]") {
  CHECK(tracker_map_for(kinect_v1_map().source).source.name == "kinect_v1");
  CHECK(tracker_map_for(msr_action3d_map().source).source.name == "msr_action3d");
  CHECK(tracker_map_for(tracker_joint_set()).source.name == "nite2");
  JointSet renamed = kinect_v2_map().source;
  renamed.name = "azure-ish";
  CHECK(tracker_map_for(renamed).source.name == "kinect_v2");
  JointSet odd;
  odd.name = "mediapipe";
  odd.joints = {"nose"};
  odd.parents = {-1};
  CHECK_THROWS_WITH(tracker_map_for(odd), Catch::Contains("mediapipe") && Catch::Contains("JointMap"));
}

TEST_CASE("MappedSource maps any source onto the 15 tracker joints", "[inputs]") {
  Minimal m;
  MappedSource<Minimal> src(m);
  CHECK(src.joints().size() == kTrackerJointCount);
  TrackerFrame f;
  int n = 0;
  while (src.next(f)) {
    CHECK(f.joint_count == kTrackerJointCount);
    CHECK(f.position[kHead].x() == 3);  // Kinect v1 Head is joint 3
    CHECK(f.time == Approx(n / 30.0));
    ++n;
  }
  CHECK(n == 3);
  Minimal m2;
  CHECK_THROWS_WITH(MappedSource<Minimal>(m2, kinect_v2_map()), Catch::Contains("kinect_v2") && Catch::Contains("25"));
}
