// HeadingFeatures (the default feature set) and MotionDatabase labelling: synthetic checks.
#include <synthetic_frames.hpp>
#include <catch2/catch.hpp>

#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/paper/features.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

using namespace puppetry;

namespace {

TrackerFrame walker(int k, double rate = 30.0, double yaw = 0.0, Eigen::Vector3d offset = Eigen::Vector3d::Zero(),
                    double yaw_rate = 0.0, double swing = 0.1) {
  const auto& rest = puppetry_support::kStandingRest15;
  TrackerFrame f;
  f.time = k / rate;
  const double psi = yaw + yaw_rate * f.time;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int j = 0; j < kTrackerJointCount; ++j) {
    const double s = std::sin(6.0 * f.time + j);
    Eigen::Vector3d p(rest[j][0], rest[j][1] + 0.02 * s, rest[j][2] + swing * s * (j % 2 ? 1 : -1));
    p.z() += 1.2 * f.time;  // walking forward: root translation (only the travel block sees its speed)
    f.position[j] = R * p + offset;
    f.confidence[j] = 1.0f;
  }
  return f;
}

void features_of(const HeadingFeatures& hf, const std::vector<TrackerFrame>& frames, std::vector<double>& out) {
  FeatureWindow w(static_cast<int>(frames.size()));
  for (const auto& f : frames) w.push(f);
  out.assign(static_cast<std::size_t>(hf.dims()), 0.0);
  hf.compute(w, out.data());
}

}  // namespace

TEST_CASE("HeadingFeatures: layout follows the FeatureSet concept", "[eval][features]") {
  for (int parts = 1; parts <= 3; ++parts) {
    HeadingFeatures hf(parts);
    CHECK(hf.dimension() == parts * (2 * 14 * 3 + 3 + 14 + 1));
    CHECK(hf.joint_count() == kTrackerJointCount);
    const FeatureLayout l = layout_of(hf);
    CHECK(l.dimension == hf.dims());
    int globals = 0;
    for (int d = 0; d < hf.dims(); ++d) {
      if (hf.joint_of(d) < 0) {
        ++globals;
        CHECK(hf.part_of(d) == kBodyTorso);
      } else {
        CHECK(hf.joint_of(d) != kTorso);
        CHECK(hf.part_of(d) == body_part_of(hf.joint_of(d)));
      }
    }
    CHECK(globals == 4 * parts);  // yaw rate, vertical velocity, vertical speed, travel
    CHECK(hf.block_of(hf.dims() - 1) == kBlockTravel);
    CHECK(hf.block_of(hf.dims() - parts - 1) == kBlockSpeed);
  }
  CHECK_THROWS_AS(HeadingFeatures(0), Error);
}

TEST_CASE("HeadingFeatures: invariant to heading and to root translation", "[eval][features]") {
  HeadingFeatures hf(2);
  std::vector<TrackerFrame> a, b;
  for (int k = 0; k < 15; ++k) {
    a.push_back(walker(k));
    b.push_back(walker(k, 30.0, 1.3, Eigen::Vector3d(4.0, 0.0, -7.0)));
  }
  std::vector<double> fa, fb;
  features_of(hf, a, fa);
  features_of(hf, b, fb);
  for (int d = 0; d < hf.dims(); ++d) CHECK(fa[static_cast<std::size_t>(d)] == Approx(fb[static_cast<std::size_t>(d)]).margin(1e-9));
}

TEST_CASE("HeadingFeatures: yaw rate sign (+ = turning left) and vertical velocity", "[eval][features]") {
  HeadingFeatures hf(1);
  std::vector<TrackerFrame> left, right, up;
  for (int k = 0; k < 15; ++k) {
    left.push_back(walker(k, 30.0, 0.0, Eigen::Vector3d::Zero(), 0.8, 0.0));
    right.push_back(walker(k, 30.0, 0.0, Eigen::Vector3d::Zero(), -0.8, 0.0));
    up.push_back(walker(k, 30.0, 0.0, Eigen::Vector3d(0, 0.5 * k / 30.0, 0)));
  }
  std::vector<double> fl, fr, fu;
  features_of(hf, left, fl);
  features_of(hf, right, fr);
  features_of(hf, up, fu);
  int yaw = -1, vert = -1;
  for (int d = 0; d < hf.dims(); ++d) {
    if (hf.block_of(d) == kBlockYawRate) yaw = d;
    if (hf.block_of(d) == kBlockVertical) vert = d;
  }
  CHECK(fl[static_cast<std::size_t>(yaw)] == Approx(0.8).epsilon(0.05));
  CHECK(fr[static_cast<std::size_t>(yaw)] == Approx(-0.8).epsilon(0.05));
  CHECK(fu[static_cast<std::size_t>(vert)] == Approx(0.5).margin(0.15));  // + the torso's own bob
  CHECK(std::abs(fl[static_cast<std::size_t>(vert)]) < 0.15);
}

TEST_CASE("HeadingFeatures: the travel block is the root's horizontal speed less the dead zone", "[eval][features]") {
  HeadingFeatures hf(2);
  std::vector<TrackerFrame> walk, still, drift, bob;
  for (int k = 0; k < 15; ++k) {
    walk.push_back(walker(k, 30.0, 0.7, Eigen::Vector3d::Zero(), 0.0, 0.0));  // 1.2 m/s forward, any heading
    TrackerFrame s = walker(0, 30.0, 0.7);
    s.time = k / 30.0;
    still.push_back(s);
    TrackerFrame d = s;  // drifting sideways at 0.1 m/s: below the 0.15 m/s dead zone
    for (int j = 0; j < kTrackerJointCount; ++j) d.position[j].x() += 0.1 * d.time;
    drift.push_back(d);
    TrackerFrame b = s;  // vertical bob only: no travel
    for (int j = 0; j < kTrackerJointCount; ++j) b.position[j].y() += 0.1 * std::sin(12.0 * b.time);
    bob.push_back(b);
  }
  std::vector<double> fw, fs, fd, fb;
  features_of(hf, walk, fw);
  features_of(hf, still, fs);
  features_of(hf, drift, fd);
  features_of(hf, bob, fb);
  int n = 0;
  for (int d = 0; d < hf.dims(); ++d) {
    if (hf.block_of(d) != kBlockTravel) continue;
    ++n;
    CHECK(hf.joint_of(d) == -1);
    CHECK(hf.part_of(d) == kBodyTorso);
    CHECK(fw[static_cast<std::size_t>(d)] == Approx(1.2 - 0.15).margin(1e-6));
    CHECK(fs[static_cast<std::size_t>(d)] == 0.0);
    CHECK(fd[static_cast<std::size_t>(d)] == 0.0);
    CHECK(fb[static_cast<std::size_t>(d)] == 0.0);
  }
  CHECK(n == 2);
  HeadingFeatures raw(1);
  raw.travel_dead_zone = 0.0;
  std::vector<double> fr;
  features_of(raw, drift, fr);
  CHECK(fr[static_cast<std::size_t>(raw.dims() - 1)] == Approx(0.1).margin(1e-6));
}

TEST_CASE("HeadingFeatures: an untracked joint gives NaN dims and leaves the mask", "[eval][features]") {
  HeadingFeatures hf(1);
  FeatureWindow w(8);
  for (int k = 0; k < 8; ++k) {
    TrackerFrame f = walker(k);
    if (k == 3) f.position[kLeftHand] = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    w.push(f);
  }
  std::vector<double> out(static_cast<std::size_t>(hf.dims()));
  const JointMask valid = hf.compute(w, out.data());
  CHECK_FALSE(valid & (JointMask(1) << kLeftHand));
  for (int d = 0; d < hf.dims(); ++d) {
    if (hf.joint_of(d) == kLeftHand) CHECK(std::isnan(out[static_cast<std::size_t>(d)]));
    else CHECK(std::isfinite(out[static_cast<std::size_t>(d)]));
  }
  FeatureWindow one(4);
  one.push(walker(0));
  CHECK(hf.compute(one, out.data()) == 0);
}

TEST_CASE("label_source_frames: the INDEX.tsv class / segment semantics", "[eval][labels]") {
  const std::vector<std::string> motions = {"idle", "walk_forward", "jump_low", "jump_high"};
  std::vector<int> label;
  std::vector<std::uint8_t> outside;
  // segments: idle, the row's own jump class for `jump`, other = outside
  label_source_frames(motions, "jump_high", {{"idle", 1, 10}, {"jump", 11, 20}, {"other", 21, 25}}, 30, label, outside);
  CHECK(label[0] == 0);
  CHECK(label[15] == 3);
  CHECK(label[22] == kLabelNone);
  CHECK(outside[22] == 1);
  CHECK(label[27] == kLabelNone);  // in no segment
  CHECK(outside[27] == 0);
  // a row without segments is wholly its class
  label_source_frames(motions, "walk_forward", {}, 5, label, outside);
  for (int l : label) CHECK(l == 1);
  // an other:... row is never scored; its `other` segments are outside the database
  label_source_frames(motions, "other:soccer kick", {{"idle", 1, 10}, {"other", 11, 20}}, 20, label, outside);
  CHECK(label[3] == kLabelNone);
  CHECK(outside[3] == 0);
  CHECK(outside[15] == 1);
  // a jump segment in a non-jump row is not scored
  label_source_frames(motions, "walk_forward", {{"jump", 1, 4}}, 4, label, outside);
  CHECK(label[0] == kLabelNone);
}

TEST_CASE("MotionDatabase: windows straddling two segments are not labelled, NaN frames are errors", "[eval][labels]") {
  const std::vector<std::string> motions = {"idle", "walk_forward"};
  MotionDatabase<HeadingFeatures> db(motions, HeadingFeatures(1), 30.0);
  std::vector<TrackerFrame> frames;
  for (int k = 0; k < 40; ++k) frames.push_back(walker(k));
  db.add_frames("a", "s1", 1, frames);
  // relabel: frames 0-19 idle, 20-39 walk
  for (int k = 0; k < 20; ++k) db.clips[0].source_label[static_cast<std::size_t>(k)] = 0;
  db.build_windows(8);
  REQUIRE(db.windows.size() == 33);
  CHECK(db.windows[0].label == 0);      // frames 0..7
  CHECK(db.windows[15].label == kLabelStraddle);  // frames 15..22
  CHECK(db.windows[32].label == 1);     // frames 32..39
  CHECK_THROWS_WITH(db.build_windows(41), Catch::Contains("longer than every clip"));
  frames[5].position[kHead] = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  MotionDatabase<HeadingFeatures> bad(motions, HeadingFeatures(1), 30.0);
  bad.add_frames("bad_clip", "s1", 1, frames);
  CHECK_THROWS_WITH(bad.build_windows(8), Catch::Contains("bad_clip"));
}

TEST_CASE("MotionDatabase: mocap clips are mimicked in place (travel block zero), tracker examples keep their travel", "[eval][features]") {
  const std::vector<std::string> motions = {"idle", "walk_forward"};
  MotionDatabase<HeadingFeatures> db(motions, HeadingFeatures(2), 30.0);
  std::vector<TrackerFrame> frames;
  for (int k = 0; k < 30; ++k) frames.push_back(walker(k, 30.0, 0.7, Eigen::Vector3d::Zero(), 0.0, 0.0));  // 1.2 m/s forward
  db.add_frames("tracker_walk", "s1", 1, frames);
  db.add_frames("mocap_walk", "s2", 1, frames);
  CHECK_FALSE(db.clips[0].in_place);  // add_frames: a tracker recording
  db.clips[1].in_place = true;        // as add_clip marks every mocap clip
  db.build_windows(15);
  const int travel0 = db.features.dims() - db.features.parts;
  for (std::size_t w = 0; w < db.windows.size(); ++w) {
    const bool mocap = db.windows[w].clip == 1;
    for (int d = 0; d < db.features.dims(); ++d) {
      const double v = db.raw(d, static_cast<Eigen::Index>(w));
      if (d >= travel0) {
        CHECK(db.features.block_of(d) == kBlockTravel);
        if (mocap) CHECK(v == 0.0);
        else CHECK(v == Approx(1.2 - db.features.travel_dead_zone).margin(1e-6));
      } else {
        // every other feature is the same for both clips (same frames)
        const int other = static_cast<int>(w) + (mocap ? -1 : 1) * static_cast<int>(db.windows.size() / 2);
        CHECK(v == db.raw(d, other));
      }
    }
  }
}
