// Retargeting (paper Sect. 6.1, ref. [43]): performers of other sizes drive the character on its
// own bone lengths with the same joint directions; the character follows the performer's joints
// (in the character's scaled space) within 5 cm.
#include <puppetry/control/retarget.hpp>

#include "synthetic.hpp"

#include <catch2/catch.hpp>

using namespace puppetry;
using synth::V;

namespace {

// A performer pose with bent limbs, a waving arm, a lifted knee and a turned, leaning body.
Pose performer_pose(const Skeleton& s, double yaw = 0.4) {
  Pose p = Pose::rest(s);
  synth::arms_down(s, p);
  p.local[0] = synth::ry(yaw) * synth::rx(0.1);
  p.local[s.at("rhumerus")] = synth::rz(-0.3) * synth::rx(-0.5);
  p.local[s.at("rradius")] = synth::ry(1.1);
  p.local[s.at("lfemur")] = synth::rx(-0.9);
  p.local[s.at("ltibia")] = synth::rx(1.2);
  p.local[s.at("thorax")] = synth::ry(-0.2);
  p.local[s.at("lowerneck")] = synth::rx(0.3);
  return p;
}

const int kBones[][2] = {{kNeck, kHead},          {kLeftShoulder, kLeftElbow}, {kLeftElbow, kLeftHand},
                         {kRightShoulder, kRightElbow}, {kRightElbow, kRightHand}, {kLeftHip, kLeftKnee},
                         {kLeftKnee, kLeftFoot},   {kRightHip, kRightKnee}, {kRightKnee, kRightFoot},
                         {kNeck, kLeftShoulder},   {kNeck, kRightShoulder}};

}  // namespace

TEST_CASE("retargeting: performers at 0.6x and 1.2x give the character's own size, same directions",
          "[controller][retarget]") {
  const Skeleton character = synth::cmu_like(1.0);
  Pose results[2];
  int r = 0;
  for (double scale : {0.6, 1.2}) {
    INFO("performer scale " << scale);
    const Skeleton performer = synth::cmu_like(scale);
    Retargeter rt(character, cmu_retarget_rig(character));
    const auto calib = synth::stance(performer, 10, 2.5, 0.12);  // sensor tilted ~7 degrees
    rt.calibrate(calib.data(), static_cast<int>(calib.size()));
    CHECK(rt.calibration().scale == Approx(1.0 / scale).epsilon(0.01));
    const TrackerFrame f = synth::sensor_frame(performer, performer_pose(performer), 0.0, 2.5, 0.12);
    rt.update(f);
    Pose out = Pose::rest(character);
    rt.solve(Pose::rest(character), nullptr, out);
    REQUIRE(out.valid());
    const TrackerFrame c = synth::points(character, out);
    // Same directions as the performer's (performer space -> calibrated space).
    const Eigen::Matrix3d R = rt.calibration().rotation;
    for (const auto& b : kBones) {
      INFO("bone " << tracker_joint_name(b[0]) << " -> " << tracker_joint_name(b[1]));
      const V dp = (R * (f.position[b[1]] - f.position[b[0]])).normalized();
      const V dc = (c.position[b[1]] - c.position[b[0]]).normalized();
      CHECK(std::acos(std::clamp(dp.dot(dc), -1.0, 1.0)) < 0.035);  // 2 degrees
    }
    // The character's own size: bone lengths are the rest ones.
    const TrackerFrame rest = synth::points(character, Pose::rest(character));
    for (const auto& b : kBones)
      CHECK((c.position[b[1]] - c.position[b[0]]).norm() ==
            Approx((rest.position[b[1]] - rest.position[b[0]]).norm()).margin(1e-9));
    results[r++] = out;
  }
  // Both performers drive the same character pose.
  const auto a = global_positions(character, results[0]);
  const auto b = global_positions(character, results[1]);
  double worst = 0;
  for (int j = 0; j < character.size(); ++j) worst = std::max(worst, (a[j] - b[j]).norm());
  INFO("largest joint distance between the two performers' characters " << worst);
  CHECK(worst < 0.01);
}

TEST_CASE("retargeting: character joints follow the performer's within 5 cm in the scaled space",
          "[controller][retarget]") {
  const Skeleton character = synth::cmu_like(1.0);
  for (double scale : {0.6, 0.9, 1.2}) {
    INFO("performer scale " << scale);
    const Skeleton performer = synth::cmu_like(scale);
    Retargeter rt(character, cmu_retarget_rig(character));
    const auto calib = synth::stance(performer);
    rt.calibrate(calib.data(), static_cast<int>(calib.size()));
    for (double yaw : {-0.8, 0.0, 0.4, 1.5}) {
      rt.update(synth::sensor_frame(performer, performer_pose(performer, yaw), 0.0));
      Pose out = Pose::rest(character);
      rt.solve(Pose::rest(character), nullptr, out, V(1, 0, 2), synth::ry(0.7));
      const TrackerFrame c = synth::points(character, out);
      for (int j = 0; j < kTrackerJointCount; ++j) {
        INFO("yaw " << yaw << " joint " << tracker_joint_name(j));
        CHECK((c.position[j] - rt.point(j, V(1, 0, 2), synth::ry(0.7))).norm() < 0.05);
      }
    }
  }
}

TEST_CASE("retargeting: untracked joints keep the previous rotation, mirroring swaps sides",
          "[controller][retarget]") {
  const Skeleton character = synth::cmu_like(1.0);
  const Skeleton performer = synth::cmu_like(0.9);
  Retargeter rt(character, cmu_retarget_rig(character));
  const auto calib = synth::stance(performer);
  rt.calibrate(calib.data(), static_cast<int>(calib.size()));
  TrackerFrame f = synth::sensor_frame(performer, performer_pose(performer, 0.0), 0.0);
  rt.update(f);
  Pose a = Pose::rest(character);
  rt.solve(Pose::rest(character), nullptr, a);
  // Lose the right hand: the forearm keeps its direction even though the hand jumps.
  TrackerFrame g = f;
  g.confidence[kRightHand] = 0.0f;
  g.position[kRightHand] = V(100, 100, 100);
  rt.update(g);
  Pose b = Pose::rest(character);
  rt.solve(Pose::rest(character), nullptr, b);
  const int rr = character.at("rradius");
  CHECK(a.local[rr].angularDistance(b.local[rr]) < 1e-9);
  // Mirrored: the character's left arm does what the performer's right arm does.
  RetargetOptions mo;
  mo.mirror = true;
  Retargeter m(character, cmu_retarget_rig(character), mo);
  m.calibrate(calib.data(), static_cast<int>(calib.size()));
  m.update(f);
  Pose c = Pose::rest(character);
  m.solve(Pose::rest(character), nullptr, c);
  const TrackerFrame pa = synth::points(character, a), pc = synth::points(character, c);
  const V ra = pa.position[kRightHand] - pa.position[kRightShoulder];
  const V lc = pc.position[kLeftHand] - pc.position[kLeftShoulder];
  CHECK((ra - V(-lc.x(), lc.y(), lc.z())).norm() < 0.02);
}

TEST_CASE("retargeting: heading from the hip and shoulder lines, calibration finds height and floor",
          "[controller][retarget]") {
  const Skeleton character = synth::cmu_like(1.0);
  const Skeleton performer = synth::cmu_like(0.8);
  Retargeter rt(character, cmu_retarget_rig(character));
  const auto calib = synth::stance(performer, 10, 3.0, 0.1);
  rt.calibrate(calib.data(), static_cast<int>(calib.size()));
  const RetargetCalibration& c = rt.calibration();
  CHECK(c.performer_height == Approx(0.8 * rt.character_height()).epsilon(0.01));
  CHECK(c.scale == Approx(1.25).epsilon(0.01));
  CHECK(c.limb_length[kLeftKnee] == Approx(0.8 * 0.42).epsilon(0.01));
  CHECK(c.floor < c.foot_height);
  for (double yaw : {-1.0, 0.0, 0.6, 2.5}) {
    Pose q = Pose::rest(performer);
    synth::arms_down(performer, q);
    q.local[0] = synth::ry(yaw);
    rt.update(synth::sensor_frame(performer, q, 0.0, 3.0, 0.1));
    CHECK(rt.heading() == Approx(yaw).margin(0.01));
  }
}
