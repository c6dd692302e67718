// The NiTE2 path of the OpenNI adapter, against a scripted stand-in for NiTE2 (fake_nite/NiTE.h).
#include <adapters/openni/openni_source.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include <catch2/catch.hpp>

using namespace puppetry;

namespace {
nite::UserData user(nite::UserId id, float x_mm, bool tracked, bool is_new = false) {
  nite::UserData u;
  u.id = id;
  u.is_new = is_new;
  u.skeleton.state = tracked ? nite::SKELETON_TRACKED : nite::SKELETON_CALIBRATING;
  for (int j = 0; j < 15; ++j) {
    u.skeleton.joints[j].position = {x_mm + 10.0f * j, 1000.0f - 50.0f * j, 2500.0f};
    u.skeleton.joints[j].confidence = j == 6 ? 0.5f : 1.0f;
  }
  u.skeleton.joints[nite::JOINT_LEFT_SHOULDER].position.x = x_mm - 200;   // sensor's view, mirrored stream
  u.skeleton.joints[nite::JOINT_RIGHT_SHOULDER].position.x = x_mm + 200;
  return u;
}
}  // namespace

TEST_CASE("NiteSource converts NiTE users into tracker frames in the world convention", "[inputs][openni]") {
  STATIC_REQUIRE(is_skeleton_source_v<puppetry::openni::NiteSource>);
  auto& script = nite::fake_script();
  script.clear();
  nite::fake_started().clear();
  nite::FakeFrame f0;
  f0.timestamp_us = 1000000;
  f0.users = {user(1, 0, false, true)};
  nite::FakeFrame f1;
  f1.timestamp_us = 1033333;
  f1.users = {user(1, 0, true), user(2, 1500, true, true)};
  f1.floor.point = {0, -800, 2500};
  f1.floor.normal = {0, 0.98f, 0.2f};
  f1.floor_confidence = 1;
  nite::FakeFrame f2 = f1;
  f2.timestamp_us = 1066666;
  f2.users = {user(2, 1500, true), user(1, 20, true)};
  script = {f0, f1, f2};

  puppetry::openni::NiteSource src(nullptr, puppetry::openni::NiteSource::Options{});
  TrackerFrame f;
  REQUIRE(src.next(f));  // f0 has no tracked user: the first frame is user 1 of f1
  CHECK(nite::fake_started() == std::vector<nite::UserId>{1});
  CHECK(f.time == Approx(1.033333));
  CHECK(src.body() == 1);
  CHECK(f.joint_count == 15);
  CHECK(f.position[kHead].isApprox(Eigen::Vector3d(0.0, 1.0, -2.5)));
  CHECK(f.position[kLeftShoulder].x() > f.position[kRightShoulder].x());  // left at +X
  CHECK(f.confidence[kLeftHand] == 0.5f);
  REQUIRE(src.orientations() != nullptr);
  Eigen::Vector4d floor;
  REQUIRE(src.floor(floor));
  CHECK(floor[1] > 0.9);
  CHECK(floor[2] < 0.0);  // the normal's z flips with the axes
  CHECK(std::abs(floor.head<3>().dot(Eigen::Vector3d(0, -0.8, -2.5)) + floor[3]) < 1e-6);  // the floor point lies on it
  REQUIRE(src.next(f));
  CHECK(src.body() == 2);
  CHECK(f.time == Approx(1.033333));
  REQUIRE(src.next(f));
  CHECK(src.body() == 2);
  REQUIRE(src.next(f));
  CHECK(src.body() == 1);
  CHECK(!src.next(f));  // the script ends: NiTE's readFrame fails

  // through FollowedBody the performer nearest to the one followed so far is kept
  nite::fake_started().clear();
  puppetry::openni::NiteSource src2(nullptr, puppetry::openni::NiteSource::Options{});
  FollowedBody<puppetry::openni::NiteSource> one(src2);
  int n = 0;
  while (one.next(f)) {
    CHECK(one.body() == 1);
    ++n;
  }
  CHECK(n == 2);

  puppetry::openni::NiteSource::Options flip;
  flip.flip_x = true;
  puppetry::openni::NiteSource src3(nullptr, flip);
  REQUIRE(src3.next(f));
  CHECK(f.position[kLeftShoulder].x() < f.position[kRightShoulder].x());
  CHECK(src3.orientations() == nullptr);  // a mirror is not a rotation
}
