// Tests: FeatureWindow ring buffer and PaperFeatures (paper Sect. 4.1, Eq. 1-2).
#include <puppetry/core/body_parts.hpp>
#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/paper/features.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace puppetry;

namespace {
TrackerFrame frame_at(double t) {
  TrackerFrame f;
  f.time = t;
  for (int j = 0; j < kTrackerJointCount; ++j) {
    f.position[j] = Eigen::Vector3d(0.1 * j, 1.0, 0.0);
    f.confidence[j] = 1.0f;
  }
  return f;
}
}  // namespace

TEST_CASE("FeatureWindow: capacity from milliseconds and rate", "[recognition][window]") {
  CHECK(FeatureWindow::frames_for(256, 30) == 8);
  CHECK(FeatureWindow::frames_for(512, 30) == 15);
  CHECK(FeatureWindow::frames_for(16, 30) == 2);
  CHECK(FeatureWindow::frames_for(256, 120) == 31);
  CHECK_THROWS_AS(FeatureWindow::frames_for(0, 30), Error);
  CHECK_THROWS_AS(FeatureWindow::frames_for(256, std::nan("")), Error);
  FeatureWindow w(256, 30);
  CHECK(w.capacity() == 8);
  CHECK(w.empty());
  CHECK_FALSE(w.full());
}

TEST_CASE("FeatureWindow: oldest to newest, overwrite, clear", "[recognition][window]") {
  FeatureWindow w(4);
  for (int i = 0; i < 3; ++i) w.push(frame_at(i));
  CHECK(w.size() == 3);
  CHECK(w[0].time == 0.0);
  CHECK(w.newest().time == 2.0);
  for (int i = 3; i < 11; ++i) {
    w.push(frame_at(i));
    REQUIRE(w.size() == std::min(i + 1, 4));
    for (int k = 0; k < w.size(); ++k) CHECK(w[k].time == double(i - w.size() + 1 + k));
  }
  CHECK(w.full());
  CHECK(w.duration() == Approx(3.0));
  CHECK_THROWS_AS(w.at(4), Error);
  w.clear();
  CHECK(w.empty());
  CHECK(w.capacity() == 4);
  w.push(frame_at(42));
  CHECK(w.oldest().time == 42.0);
  CHECK_THROWS_AS(FeatureWindow(0), Error);
}

TEST_CASE("PaperFeatures: Eq. 1-2 on a hand-computed window", "[recognition][features]") {
  // Root = midpoint of the hips, static at (0,1,0). Right hand moves along +x at 2 m/s from 0.3 m.
  FeatureWindow w(256, 30);
  const double dt = 1.0 / 30.0;
  for (int t = 0; t < 8; ++t) {
    TrackerFrame f = frame_at(t * dt);
    f.position[kLeftHip] = {0.1, 1.0, 0.0};
    f.position[kRightHip] = {-0.1, 1.0, 0.0};
    f.position[kRightHand] = {0.3 + 2.0 * t * dt, 1.0, 0.0};
    f.position[kHead] = {0.0, 1.6, 0.0};
    w.push(f);
  }
  PaperFeatures<float> pf;
  REQUIRE(pf.dimension() == 30);
  std::vector<float> out(30);
  const JointMask valid = pf.compute(w, out.data());
  CHECK(valid == (JointMask(1) << 15) - 1);
  CHECK(out[kHead] == Approx(0.6));
  CHECK(out[15 + kHead] == Approx(0.0).margin(1e-6));
  CHECK(out[kRightHand] == Approx(0.3 + 2.0 * 3.5 * dt));
  CHECK(out[15 + kRightHand] == Approx(2.0));
  CHECK(pf.joint_of(15 + kRightHand) == kRightHand);
  CHECK(pf.group_of(15 + kRightHand) == PaperFeatures<float>::kVelocityGroup);
  CHECK(pf.joint_name(kRightHand) == "right_hand");

  // Uneven timestamps: velocity uses each pair's own dt.
  FeatureWindow w2(3);
  double times[3] = {0.0, 0.1, 0.4};
  for (int t = 0; t < 3; ++t) {
    TrackerFrame f = frame_at(times[t]);
    f.position[kLeftHip] = {0.1, 1.0, 0.0};
    f.position[kRightHip] = {-0.1, 1.0, 0.0};
    f.position[kRightHand] = {0.3 + times[t] * 1.5, 1.0, 0.0};
    w2.push(f);
  }
  PaperFeatures<double> pd;
  std::vector<double> o2(30);
  pd.compute(w2, o2.data());
  CHECK(o2[15 + kRightHand] == Approx(1.5));

  // The whole body translating (real locomotion of the root) gives zero relative velocity.
  FeatureWindow w3(8);
  for (int t = 0; t < 8; ++t) {
    TrackerFrame f = frame_at(t * dt);
    for (int j = 0; j < 15; ++j) f.position[j] += Eigen::Vector3d(0, 0, 1.5 * t * dt);
    w3.push(f);
  }
  pf.compute(w3, out.data());
  for (int k = 0; k < 15; ++k) CHECK(out[15 + k] == Approx(0.0).margin(1e-5));
}

TEST_CASE("PaperFeatures: untracked joints and short windows", "[recognition][features]") {
  PaperFeatures<float> pf;
  std::vector<float> out(30);
  FeatureWindow w(8);
  w.push(frame_at(0));
  CHECK(pf.compute(w, out.data()) == 0);  // one frame: no velocity
  for (float v : out) CHECK(std::isnan(v));
  w.clear();
  for (int t = 0; t < 8; ++t) {
    TrackerFrame f = frame_at(t / 30.0);
    f.confidence[kLeftFoot] = 0.0f;                       // never tracked
    if (t % 2) f.position[kRightFoot] = Eigen::Vector3d::Constant(std::nan(""));  // every other frame: no pairs
    if (t == 3) f.confidence[kHead] = 0.0f;               // one frame lost
    w.push(f);
  }
  const JointMask valid = pf.compute(w, out.data());
  CHECK_FALSE(valid & (1u << kLeftFoot));
  CHECK_FALSE(valid & (1u << kRightFoot));
  CHECK(valid & (1u << kHead));
  CHECK(std::isnan(out[kLeftFoot]));
  CHECK(std::isnan(out[15 + kRightFoot]));
  CHECK(std::isfinite(out[kHead]));
  // Root lost everywhere: nothing valid.
  w.clear();
  for (int t = 0; t < 8; ++t) {
    TrackerFrame f = frame_at(t / 30.0);
    f.confidence[kLeftHip] = 0.0f;
    w.push(f);
  }
  CHECK(pf.compute(w, out.data()) == 0);
}

TEST_CASE("PaperFeatures: configurable joint list (31-joint frames)", "[recognition][features]") {
  auto pf = PaperFeatures<float>::all_joints(31, 0);
  CHECK(pf.joint_count() == 31);
  CHECK(pf.dimension() == 62);
  CHECK(pf.joint_name(20) == "joint20");
  FeatureWindow w(4);
  for (int t = 0; t < 4; ++t) {
    TrackerFrame f;
    f.time = t * 0.01;
    f.joint_count = 31;
    for (int j = 0; j < 31; ++j) {
      f.position[j] = Eigen::Vector3d(0.0, j * 0.05, 0.01 * t * j);
      f.confidence[j] = 1.0f;
    }
    w.push(f);
  }
  std::vector<float> out(62);
  CHECK(pf.compute(w, out.data()) == 0x7fffffffu);
  CHECK(out[0] == 0.0f);
  CHECK(out[31 + 30] == Approx(0.3 / 0.01).epsilon(1e-4));  // 0.3 m per 10 ms
  const FeatureLayout l = layout_of(pf);
  CHECK(l.joint[40] == 9);
  CHECK(l.group[40] == 1);
  CHECK_THROWS_AS(PaperFeatures<float>(std::vector<int>{1, 1}, 0), Error);
  CHECK_THROWS_AS(PaperFeatures<float>(std::vector<int>{40}, 0), Error);
}

TEST_CASE("FeatureLayout: per-joint squared distances from any feature set", "[recognition][features]") {
  PaperFeatures<float> pf;
  const FeatureLayout l = layout_of(pf);
  CHECK(l.joints() == (1u << 15) - 1u);
  std::vector<float> a(30, 0.0f), b(30, 0.0f), per(15);
  a[kRightHand] = 0.3f;       // position of the right hand
  a[15 + kRightHand] = 0.4f;  // its velocity
  a[15 + kHead] = 1.0f;
  per_joint_squared_distances(l, a.data(), b.data(), per.data());
  CHECK(per[kRightHand] == Approx(0.25f));
  CHECK(per[kHead] == Approx(1.0f));
  CHECK(per[kLeftFoot] == 0.0f);
  // Per body part: sum over the part's joints.
  const auto parts = joint_body_parts(pf);
  CHECK(parts[kRightElbow] == kBodyRightArm);
  CHECK(parts[20] == -1);
  CHECK(part_joints(parts, kBodyRightArm) == body_part_joints(kBodyRightArm));
  float pp[kBodyPartCount];
  per_part_squared_distances(l, parts, a.data(), b.data(), pp);
  CHECK(pp[kBodyRightArm] == Approx(0.25f));
  CHECK(pp[kBodyHead] == Approx(1.0f));
  CHECK(pp[kBodyLeftLeg] == 0.0f);
  const std::vector<int> arm_dims = l.dims_of(body_part_joints(kBodyRightArm));
  CHECK(arm_dims == std::vector<int>{kRightShoulder, kRightElbow, kRightHand, 15 + kRightShoulder, 15 + kRightElbow, 15 + kRightHand});
  // Joints named otherwise have no TrackerJoint part; unnamed frame joints >= 15 neither.
  std::vector<std::string> names;
  for (int k = 0; k < 31; ++k) names.push_back("bone" + std::to_string(k));
  CHECK(joint_body_parts(PaperFeatures<float>::all_joints(31, 0, names))[5] == -1);
  CHECK(joint_body_parts(PaperFeatures<float>::all_joints(31, 0))[20] == -1);
}
