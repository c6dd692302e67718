#include <puppetry/core/clip.hpp>

#include <catch2/catch.hpp>

using namespace puppetry;

static Clip spin_clip(double fps, int frames) {
  Clip c;
  c.name = "spin";
  c.skeleton.add("root", -1, Eigen::Vector3d::Zero());
  c.skeleton.add("arm", 0, Eigen::Vector3d(1, 0, 0));
  c.fps = fps;
  for (int k = 0; k < frames; ++k) {
    Pose p(2);
    p.root = Eigen::Vector3d(0.1 * k, 0, 0);
    p.local[1] = Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitY());
    c.frames.push_back(p);
  }
  return c;
}

TEST_CASE("clip sampling interpolates with slerp and clamps or loops", "[core]") {
  Clip c = spin_clip(10, 11);
  CHECK(c.duration() == Approx(1.0));
  Pose p = c.at(0.25);
  CHECK(p.root.x() == Approx(0.25));
  CHECK(Eigen::AngleAxisd(p.local[1]).angle() == Approx(0.25));
  CHECK(c.at(5.0).root.x() == Approx(1.0));   // clamped
  CHECK(c.at(-1.0).root.x() == Approx(0.0));  // clamped
  // Looping: 11 frames at 10 Hz loop with period 1.1 s, root continues past the end.
  CHECK(c.at(1.1, true).root.x() == Approx(0.0));
  CHECK(c.at(1.05, true).root.x() == Approx(1.05));
  CHECK(c.at(std::nan(""), false).root.x() == Approx(0.0));
}

TEST_CASE("clip resampling keeps the duration and the motion", "[core]") {
  Clip c = spin_clip(120, 121);
  Clip r = c.resampled(30);
  CHECK(r.fps == 30);
  CHECK(r.frame_count() == 31);
  CHECK(r.duration() == Approx(1.0));
  for (int k = 0; k < r.frame_count(); ++k) {
    CHECK(r.frames[k].root.x() == Approx(c.frames[4 * k].root.x()));
    CHECK(r.frames[k].local[1].angularDistance(c.frames[4 * k].local[1]) < 1e-9);
  }
  CHECK_THROWS_AS(c.resampled(0), Error);
  REQUIRE_NOTHROW(c.validate());
  c.frames[3].local.pop_back();
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("frame 4"));
}
