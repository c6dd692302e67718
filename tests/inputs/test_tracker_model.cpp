// Tracker model (issue 12 item 2, tracker_model.hpp): seeded and repeatable; the noise has the
// sd and lag-1 autocorrelation it is given (torso absolute, the other joints relative to it);
// size and bones change the body, tilt rotates it about the floor point; dropouts hold the joint
// at confidence 0 and never hit the torso; add_tracker_copies adds labelled performer clips under
// the copied clip's subject.
#include <puppetry/input/tracker_model.hpp>
#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/motion_database.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace puppetry;

namespace {
/// A standing body, 15 joints, for `n` frames at 30 Hz (feet at y = 0).
std::vector<TrackerFrame> standing(int n) {
  static const double p[kTrackerJointCount][3] = {{0, 1.65, 0},    {0, 1.45, 0},     {0.18, 1.42, 0}, {-0.18, 1.42, 0},
                                                  {0.22, 1.12, 0}, {-0.22, 1.12, 0}, {0.24, 0.85, 0}, {-0.24, 0.85, 0},
                                                  {0, 1.05, 0},    {0.1, 0.92, 0},   {-0.1, 0.92, 0}, {0.1, 0.5, 0},
                                                  {-0.1, 0.5, 0},  {0.1, 0.05, 0},   {-0.1, 0.05, 0}};
  std::vector<TrackerFrame> v(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    TrackerFrame& f = v[static_cast<std::size_t>(k)];
    f.time = k / 30.0;
    f.joint_count = kTrackerJointCount;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      f.position[j] = Eigen::Vector3d(p[j][0], p[j][1], p[j][2]);
      f.confidence[j] = 1.0f;
    }
  }
  return v;
}
TrackerModel noise_only() {
  TrackerModel m;
  m.height_sd = m.bone_sd = m.tilt_sd_deg = 0;
  return m;
}
}  // namespace

TEST_CASE("tracker model: repeatable per seed, different across seeds", "[inputs][tracker_model]") {
  const auto clean = standing(60);
  const TrackerModel m;
  const auto a = simulate_tracker(clean, m, 7), b = simulate_tracker(clean, m, 7), c = simulate_tracker(clean, m, 8);
  REQUIRE(a.size() == clean.size());
  CHECK(a[30].position[kLeftHand] == b[30].position[kLeftHand]);
  CHECK((a[30].position[kLeftHand] - c[30].position[kLeftHand]).norm() > 1e-6);
  for (const auto& f : a)
    for (int j = 0; j < kTrackerJointCount; ++j) CHECK(f.position[j].allFinite());
}

TEST_CASE("tracker model: the noise has the measured sd and lag-1 autocorrelation", "[inputs][tracker_model]") {
  const auto clean = standing(30 * 600);  // 10 min
  const TrackerModel m = noise_only();
  const auto out = simulate_tracker(clean, m, 3);
  for (int j : {int(kTorso), int(kRightHand), int(kLeftKnee)}) {
    for (int a = 0; a < 3; ++a) {
      double ss = 0, lag = 0;
      double prev = 0;
      for (std::size_t k = 0; k < out.size(); ++k) {
        const double v = j == kTorso ? out[k].position[j][a] - clean[k].position[j][a]
                                     : (out[k].position[j] - out[k].position[kTorso])[a] - (clean[k].position[j] - clean[k].position[kTorso])[a];
        ss += v * v;
        if (k) lag += v * prev;
        prev = v;
      }
      const double sd = std::sqrt(ss / out.size()), r = lag / ss;
      INFO("joint " << tracker_joint_name(j) << " axis " << a << ": sd " << sd << " (model " << m.joint_noise[j][a] << "), r " << r);
      CHECK(sd == Approx(m.joint_noise[j][a]).epsilon(0.25));
      CHECK(r == Approx(m.joint_ar1[j][a]).margin(0.03));
    }
  }
}

TEST_CASE("tracker model: size, bones and tilt change the body", "[inputs][tracker_model]") {
  const auto clean = standing(10);
  TrackerModel m;
  m.noise_scale = 0;
  m.tilt_sd_deg = 0;
  m.bone_sd = 0;
  m.height_sd = 0.06;
  double lo = 10, hi = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const auto out = simulate_tracker(clean, m, seed);
    const double h = out[0].position[kHead].y() - out[0].position[kLeftFoot].y() + 0.05;
    lo = std::min(lo, h);
    hi = std::max(hi, h);
    CHECK(out[0].position[kLeftFoot].y() == Approx(clean[0].position[kLeftFoot].y()));  // about the floor point
  }
  CHECK(lo < 1.6);
  CHECK(hi > 1.7);
  CHECK(hi < 1.65 * (1 + 2.5 * 0.06) + 0.01);
  // bones: the forearm's length changes, the torso stays
  m.height_sd = 0;
  m.bone_sd = 0.05;
  const auto out = simulate_tracker(clean, m, 5);
  CHECK(out[0].position[kTorso].isApprox(clean[0].position[kTorso]));
  const double fore = (out[0].position[kLeftHand] - out[0].position[kLeftElbow]).norm();
  const double fore_r = (out[0].position[kRightHand] - out[0].position[kRightElbow]).norm();
  CHECK(std::abs(fore - (clean[0].position[kLeftHand] - clean[0].position[kLeftElbow]).norm()) > 1e-4);
  CHECK(fore == Approx(fore_r));  // left and right alike
  // tilt: the head moves along z, the feet' floor point stays
  m.bone_sd = 0;
  m.tilt_sd_deg = 3;
  const auto t = simulate_tracker(clean, m, 9);
  CHECK(std::abs(t[0].position[kHead].z()) > 1e-3);
  CHECK(std::abs(t[0].position[kHead].z()) < 1.65 * std::tan(2.5 * 3 * 3.14159 / 180) + 1e-3);
}

TEST_CASE("tracker model: dropouts hold the joint at confidence 0, never the torso", "[inputs][tracker_model]") {
  auto clean = standing(300);
  for (std::size_t k = 0; k < clean.size(); ++k) clean[k].position[kRightHand].x() -= 0.001 * k;  // the hand moves
  TrackerModel m = noise_only();
  m.noise_scale = 0;
  m.dropout_rate = 1.0;
  m.dropout_duration = 0.2;
  const auto out = simulate_tracker(clean, m, 11);
  long dropped = 0;
  for (std::size_t k = 1; k < out.size(); ++k) {
    CHECK(out[k].confidence[kTorso] == 1.0f);
    if (out[k].confidence[kRightHand] == 0.0f) {
      ++dropped;
      CHECK(out[k].position[kRightHand] == out[k - 1].position[kRightHand]);
    }
  }
  CHECK(dropped > 10);
  CHECK(dropped < 150);
}

TEST_CASE("tracker model: add_tracker_copies adds labelled performer clips under the clip's subject", "[inputs][tracker_model]") {
  MotionDatabase<HeadingFeatures> db({"idle", "walk_forward"}, HeadingFeatures(1));
  db.add_frames("stand", "s1", 0, standing(40));
  db.clips.back().in_place = true;  // as add_clip marks a mocap clip
  db.add_frames("teach", "performer", 1, standing(40));  // a tracker example: not copied
  TrackerCopyOptions o;
  o.copies = 2;
  const auto added = add_tracker_copies(db, TrackerModel{}, o);
  REQUIRE(added.size() == 2);
  for (int c : added) {
    CHECK(db.clips[static_cast<std::size_t>(c)].subject == "s1");
    CHECK(db.clips[static_cast<std::size_t>(c)].motion == 0);
    CHECK(db.clips[static_cast<std::size_t>(c)].frames.size() == 40);
    CHECK_FALSE(db.clips[static_cast<std::size_t>(c)].in_place);
  }
  CHECK(db.clips[static_cast<std::size_t>(added[0])].frames[20].position[kHead] != db.clips[static_cast<std::size_t>(added[1])].frames[20].position[kHead]);
}
