#include <adapters/datasets/datasets.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include <test_data.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace puppetry;

namespace {
TrackerFrame linear_frame(double t, int joints = 15) {
  TrackerFrame f;
  f.time = t;
  f.joint_count = joints;
  for (int j = 0; j < joints; ++j) {
    f.position[j] = Eigen::Vector3d(j + 0.5 * t, 1.0 - 0.25 * t, 2.0 * t);
    f.confidence[j] = 1.0f;
  }
  return f;
}
}  // namespace

TEST_CASE("resampler interpolates irregular frames onto the fixed grid", "[inputs][normaliser]") {
  TrackerResampler r(30.0, 0.5);
  const double times[] = {0.013, 0.05, 0.21, 0.22, 0.5, 0.77, 0.91, 1.0};
  std::vector<TrackerFrame> out;
  std::vector<bool> resets;
  TrackerFrame f;
  bool reset = false;
  for (double t : times) {
    r.push(linear_frame(t));
    while (r.pop(f, reset)) {
      out.push_back(f);
      resets.push_back(reset);
    }
  }
  REQUIRE(out.size() == 30);  // grid 1/30 .. 30/30
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double g = (k + 1) / 30.0;
    CHECK(out[k].time == Approx(g).margin(1e-12));
    CHECK(out[k].position[3].isApprox(linear_frame(g).position[3], 1e-12));
    CHECK(resets[k] == (k == 0));
  }
}

TEST_CASE("resampler resets the window after a gap and never interpolates across it", "[inputs][normaliser]") {
  TrackerResampler r(30.0, 0.5);
  std::vector<double> out_t;
  std::vector<double> reset_t;
  TrackerFrame f;
  bool reset = false;
  auto feed = [&](double t) {
    r.push(linear_frame(t));
    while (r.pop(f, reset)) {
      out_t.push_back(f.time);
      if (reset) reset_t.push_back(f.time);
    }
  };
  for (double t = 0.0; t <= 1.0 + 1e-9; t += 0.2) feed(t);
  feed(1.4);   // 0.4 s: still interpolated
  feed(2.0);   // 0.6 s: a gap
  feed(2.1);
  REQUIRE(reset_t.size() == 2);
  CHECK(reset_t[0] == Approx(0.0).margin(1e-12));
  CHECK(reset_t[1] == Approx(2.0));
  for (double t : out_t) CHECK_FALSE((t > 1.4 + 1e-9 && t < 2.0 - 1e-9));
  CHECK(out_t.back() == Approx(2.1));
  CHECK(r.gaps() == 1);
  // equal time replaces, earlier time is dropped
  r.push(linear_frame(2.1));
  r.push(linear_frame(1.9));
  CHECK(r.dropped() == 1);
  r.clear();
  r.push(linear_frame(5.0));
  REQUIRE(r.pop(f, reset));
  CHECK(reset);
}

TEST_CASE("resampler keeps untracked joints untracked and takes the nearer frame", "[inputs][normaliser]") {
  TrackerFrame a = linear_frame(0.0), b = linear_frame(0.1);
  b.confidence[4] = 0.0f;
  TrackerFrame o;
  TrackerResampler::interpolate(a, b, 0.3, o);
  CHECK(o.tracked(4));
  CHECK(o.position[4] == a.position[4]);
  TrackerResampler::interpolate(a, b, 0.7, o);
  CHECK(!o.tracked(4));
  CHECK(o.tracked(5));
}

TEST_CASE("UTKinect resampled to 30 Hz: one reset per gap over 0.5 s", "[inputs][normaliser][data]") {
  const auto dir = puppetry_test::kinect_dir();
  PUPPETRY_REQUIRE_DATA(dir, "Kinect recordings");
  for (const char* name : {"joints_s01_e01.txt", "joints_s03_e01.txt", "joints_s04_e01.txt"}) {
    INFO(name);
    const auto d = datasets::read_utkinect((dir / "utkinect_action3d" / name).string());
    int gaps = 0;
    double covered = 0;
    for (std::size_t k = 1; k < d.size(); ++k) {
      const double dt = d.frames[k].time - d.frames[k - 1].time;
      if (dt > 0.5) ++gaps;
      else covered += dt;
    }
    FrameSequence seq = d.sequence();
    NormalisedSource<FrameSequence> src(seq);
    TrackerFrame f;
    int n = 0, resets = 0;
    double last = -1;
    while (src.next(f)) {
      if (src.window_reset()) ++resets;
      else CHECK(f.time - last == Approx(1.0 / 30));
      last = f.time;
      ++n;
    }
    CHECK(resets == gaps + 1);
    CHECK(std::abs(n - (covered * 30 + resets)) <= resets);
  }
}

TEST_CASE("body follower stays with the nearest body", "[inputs][normaliser]") {
  // body 7 walks slowly from x=0.2; body 3 stands at x=-1.0; their order within an instant varies;
  // at instants 50..55 (not multiples of 3) only body 3 is seen; after instant 70 body 7 leaves.
  std::vector<TrackerFrame> frames;
  std::vector<int> ids;
  for (int k = 0; k < 120; ++k) {
    const double t = k / 30.0;
    TrackerFrame a = linear_frame(t), b = linear_frame(t);
    for (int j = 0; j < 15; ++j) {
      a.position[j] = Eigen::Vector3d(0.2 + 0.01 * k, 1.0, -2.5);
      b.position[j] = Eigen::Vector3d(-1.0, 1.0, -2.0);
    }
    const bool a_seen = k <= 70 && (k % 3 == 0 || k < 50 || k > 55);
    if (k % 2) {
      if (a_seen) frames.push_back(a), ids.push_back(7);
      frames.push_back(b), ids.push_back(3);
    } else {
      frames.push_back(b), ids.push_back(3);
      if (a_seen) frames.push_back(a), ids.push_back(7);
    }
  }
  FrameSequence seq(tracker_joint_set(), 30.0, frames, ids);
  BodyFollower::Config cfg;
  cfg.lost_after = 1.0;
  FollowedBody<FrameSequence> fb(seq, cfg);
  TrackerFrame f;
  int seven = 0, three = 0;
  double first_three = -1;
  while (fb.next(f)) {
    if (fb.body() == 7) {
      CHECK(three == 0);  // never back to 7 once switched
      ++seven;
    } else {
      if (three == 0) first_three = f.time;
      ++three;
    }
  }
  CHECK(seven == 71 - 4);                  // instants 51, 52, 53, 55 skipped (only body 3)
  // body 3 is 1.96 m from where 7 was last seen: taken once 0.3 m + 4 m/s * dt covers it
  CHECK(first_three == Approx(83 / 30.0));
  CHECK(three == 120 - 83);
  BodyFollower bf;
  TrackerFrame c[2] = {linear_frame(0), linear_frame(0)};
  for (int j = 0; j < 15; ++j) c[0].confidence[j] = j < 10 ? 1.0f : 0.0f;
  CHECK(bf.choose(c, 2) == 1);  // the most completely tracked first
}

TEST_CASE("BodyFollower::accept follows one body in a stream that interleaves two without ids", "[inputs][normaliser]") {
  // What a Controller sees (ControllerOptions::follow_body): the performer and a second person
  // 1.8 m away alternate frame by frame at one instant; then the performer is lost (no frames of
  // them), and after lost_after the other body is taken.
  BodyFollower::Config cfg;
  cfg.lost_after = 0.25;
  cfg.origin_untracked = true;
  BodyFollower bf(cfg);
  auto body = [](double x) {
    TrackerFrame f = linear_frame(0.0);
    for (int j = 0; j < 15; ++j) f.position[j] = Eigen::Vector3d(x, 1.0 + 0.05 * j, -2.5);
    return f;
  };
  int performer = 0, other = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = k / 30.0;
    performer += bf.accept(body(0.01 * k), t);
    other += bf.accept(body(1.8), t);
  }
  CHECK(performer == 60);
  CHECK(other == 0);
  // Joints exactly at the origin do not count (Kinect's "not tracked"): 4 of them do not move
  // the centroid by 0.5 m, so the performer is still the performer.
  TrackerFrame holes = body(0.6);
  for (int j : {5, 7, 11, 13}) holes.position[j].setZero();
  CHECK(bf.accept(holes, 2.0));
  BodyFollower plain;  // without origin_untracked the holes pull the centroid away
  CHECK(plain.accept(body(0.6), 0.0));
  CHECK_FALSE(plain.accept(holes, 0.0));
  // A frame with nothing tracked carries no body: accepted, and it changes nothing.
  TrackerFrame none = body(0.6);
  for (int j = 0; j < 15; ++j) none.confidence[j] = 0.0f;
  CHECK(bf.accept(none, 2.05));
  // Only the other body from now on: refused until lost_after has passed since the performer.
  CHECK_FALSE(bf.accept(body(1.8), 2.1));
  CHECK_FALSE(bf.accept(body(1.8), 2.2));
  CHECK(bf.accept(body(1.8), 2.3));
  CHECK_FALSE(bf.accept(body(0.6), 2.3));  // and now the performer is the other one
}

TEST_CASE("tilt correction from a floor plane levels a tilted sensor", "[inputs][normaliser]") {
  const double tilt = 10.0 * M_PI / 180.0;
  const Eigen::Matrix3d sensor = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d offset(0, -0.8, 0);  // sensor 0.8 m above the floor
  TrackerFrame world = linear_frame(0.0), seen = world;
  world.position[13] = Eigen::Vector3d(0.1, 0.0, -2.5);  // a foot on the floor
  for (int j = 0; j < 15; ++j) seen.position[j] = sensor * (world.position[j] + offset);
  const Eigen::Vector3d n = sensor * Eigen::Vector3d::UnitY();
  const double d = -n.dot(sensor * offset);  // plane n.p + d = 0 through the floor point
  const auto c = TiltCorrection::from_floor(Eigen::Vector4d(n.x(), n.y(), n.z(), d));
  CHECK(c.tilt() == Approx(tilt));
  TrackerFrame fixed = seen;
  c.apply(fixed);
  for (int j = 0; j < 15; ++j) CHECK(fixed.position[j].isApprox(world.position[j], 1e-9));
  CHECK(fixed.position[13].y() == Approx(0.0).margin(1e-12));
  CHECK_THROWS_AS(TiltCorrection::from_floor(Eigen::Vector4d(0, 0, 0, 1)), Error);
}

TEST_CASE("standing calibration finds the real sensor's tilt on UTKinect", "[inputs][normaliser][data]") {
  // Standing still after the last action (clapHands), near the sensor's axis, in all 7 UTKinect
  // recordings (one sensor set-up): the verticals agree within a few degrees and show a 6-13
  // degree downward tilt. Standing ~1 m off the axis (s01 before its walk) the Kinect v1
  // skeleton reads an extra sideways lean of up to ~10 degrees: calibrate in front of the sensor.
  const auto dir = puppetry_test::kinect_dir();
  PUPPETRY_REQUIRE_DATA(dir, "Kinect recordings");
  const int clap_end[7] = {2228, 3324, 4184, 3146, 4734, 3444, 4128};
  const JointMap m = kinect_v1_map();
  std::vector<Eigen::Vector3d> ups;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  TrackerFrame t;
  for (int s = 0; s < 7; ++s) {
    const auto d = datasets::read_utkinect(
        (dir / "utkinect_action3d" / ("joints_s0" + std::to_string(s + 1) + "_e01.txt")).string());
    StandingCalibration cal;
    for (std::size_t k = 0; k < d.size(); ++k)
      if (d.frame_ids[k] > clap_end[s] + 2) {
        m.apply(d.frames[k], t);
        cal.add(t);
      }
    REQUIRE(cal.frames() >= 4);
    const auto corr = cal.correction();
    const double deg = corr.tilt() * 180.0 / M_PI;
    WARN("UTKinect s0" << s + 1 << " standing-calibration tilt " << deg << " deg over " << cal.frames() << " frames");
    CHECK(deg > 6.0);
    CHECK(deg < 13.0);
    CHECK(cal.up().z() > 0.0);  // head leans towards the sensor (+Z): the sensor looks down
    ups.push_back(cal.up());
    mean += cal.up();
    if (s == 0) {  // levelling puts head and neck over the feet and the feet at 0.08 m
      Eigen::Vector3d top = Eigen::Vector3d::Zero(), feet = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < d.size(); ++k)
        if (d.frame_ids[k] > clap_end[s] + 2) {
          m.apply(d.frames[k], t);
          corr.apply(t);
          top += 0.5 * (t.position[kHead] + t.position[kNeck]);
          feet += 0.5 * (t.position[kLeftFoot] + t.position[kRightFoot]);
        }
      const Eigen::Vector3d axis = top - feet;
      CHECK(std::hypot(axis.x(), axis.z()) < 1e-9 * axis.norm() + 1e-9);
      CHECK(feet.y() / cal.frames() == Approx(0.08));
    }
  }
  mean.normalize();
  for (const auto& u : ups) CHECK(std::acos(std::clamp(u.dot(mean), -1.0, 1.0)) * 180.0 / M_PI < 5.0);
}

TEST_CASE("levelled by standing calibration, the hips keep their height along real walks", "[inputs][normaliser][data]") {
  // s05 and s06 walk the furthest in depth (1.4 m and 0.9 m). Raw, the hip centre's height
  // changes with distance like a sensor pitched down by 8-9 degrees; levelled by the standing
  // calibration (after the last action) it stays level.
  const auto dir = puppetry_test::kinect_dir();
  PUPPETRY_REQUIRE_DATA(dir, "Kinect recordings");
  struct Case {
    const char* file;
    int walk_first, walk_last, clap_end;
  };
  const Case cases[] = {{"joints_s05_e01.txt", 708, 888, 4734}, {"joints_s06_e01.txt", 1230, 1366, 3444}};
  const JointMap m = kinect_v1_map();
  for (const auto& c : cases) {
    INFO(c.file);
    const auto d = datasets::read_utkinect((dir / "utkinect_action3d" / c.file).string());
    StandingCalibration cal;
    TrackerFrame t;
    for (std::size_t k = 0; k < d.size(); ++k)
      if (d.frame_ids[k] > c.clap_end + 2) {
        m.apply(d.frames[k], t);
        cal.add(t);
      }
    const auto corr = cal.correction();
    // least-squares slope of hip-centre height over depth (z), with x as a second regressor
    auto pitch_slope = [&](bool level) {
      double sx = 0, sz = 0, sy = 0, n = 0;
      std::vector<Eigen::Vector3d> p;
      for (std::size_t k = 0; k < d.size(); ++k)
        if (d.frame_ids[k] >= c.walk_first && d.frame_ids[k] <= c.walk_last) {
          Eigen::Vector3d h = d.frames[k].position[0];
          if (level) h = corr.apply(h);
          p.push_back(h);
          sx += h.x(), sy += h.y(), sz += h.z(), ++n;
        }
      const Eigen::Vector3d mean(sx / n, sy / n, sz / n);
      Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
      Eigen::Vector2d b = Eigen::Vector2d::Zero();
      for (const auto& h : p) {
        const Eigen::Vector2d r(h.x() - mean.x(), h.z() - mean.z());
        A += r * r.transpose();
        b += r * (h.y() - mean.y());
      }
      return A.ldlt().solve(b)[1];
    };
    const double raw = pitch_slope(false), levelled = pitch_slope(true);
    WARN(c.file << ": hip height per metre of depth along the walk: raw " << raw << ", levelled " << levelled
                << " (standing tilt " << corr.tilt() * 180 / M_PI << " deg)");
    CHECK(std::abs(raw) > 0.1);
    CHECK(std::abs(levelled) < 0.05);
  }
}
