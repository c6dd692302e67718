// tests/controller: RigBinding drives Mixamo-, VRM- and Unreal-style rigs (authored by
// examples/author/engine_rigs.hpp in each convention's names, rest pose and bone axes) from the
// CMU-named demo character: hands, feet and head land where the CMU character's do, every frame
// of every shipped demo clip and of the demo performer driving the character (DM).
#include <adapters/asf/asf.hpp>
#include <adapters/recording/recording.hpp>
#include <author/engine_rigs.hpp>
#include <puppetry/control/controller.hpp>
#include <puppetry/control/rig_binding.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include <test_data.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace {

using namespace puppetry;

const std::filesystem::path kDemo = puppetry_test::source_dir() / "data" / "demo";

/// FK of a rig pose (local rotations and translations) into world positions.
std::vector<Eigen::Vector3d> rig_fk(const EngineRig& rig, const RigPose& p) {
  std::vector<Eigen::Vector3d> wp(static_cast<std::size_t>(rig.size()));
  std::vector<Eigen::Quaterniond> wq(static_cast<std::size_t>(rig.size()));
  for (int j = 0; j < rig.size(); ++j) {
    const int pa = rig.parents[static_cast<std::size_t>(j)];
    const auto k = static_cast<std::size_t>(j);
    if (pa < 0) {
      wq[k] = p.rotation[k];
      wp[k] = p.translation[k];
    } else {
      wq[k] = wq[static_cast<std::size_t>(pa)] * p.rotation[k];
      wp[k] = wp[static_cast<std::size_t>(pa)] + wq[static_cast<std::size_t>(pa)] * p.translation[k];
    }
  }
  return wp;
}

/// The rig joints bound to the CMU wrists, feet and head: the end points an engine shows.
struct EndPoints {
  std::vector<int> rig, cmu;
};
EndPoints end_points(const author::AuthoredRig& r, const Skeleton& cmu) {
  EndPoints e;
  for (const auto& [c, name] : r.bones)
    if (c == "lwrist" || c == "rwrist" || c == "lfoot" || c == "rfoot" || c == "head") {
      e.rig.push_back(r.rig.find(name));
      e.cmu.push_back(cmu.at(c));
    }
  return e;
}

/// Worst distance between the rig's end points and the character's over `poses`.
double worst_error(RigBinding& b, const author::AuthoredRig& r, const std::vector<Pose>& poses) {
  const Skeleton& cmu = b.character();
  const EndPoints e = end_points(r, cmu);
  REQUIRE(e.rig.size() == 5);
  RigPose out = b.pose();
  std::vector<Eigen::Vector3d> cp(static_cast<std::size_t>(cmu.size()));
  double worst = 0;
  for (const Pose& p : poses) {
    b.apply(p, out);
    const auto wp = rig_fk(r.rig, out);
    forward_kinematics(cmu, p, cp.data(), nullptr);
    for (std::size_t k = 0; k < e.rig.size(); ++k) {
      const double d = (wp[static_cast<std::size_t>(e.rig[k])] - b.scale() * cp[static_cast<std::size_t>(e.cmu[k])]).norm();
      worst = std::max(worst, d);
      // apply()'s own world positions agree with FK of the local transforms it wrote
      REQUIRE((wp[static_cast<std::size_t>(e.rig[k])] - b.world_positions()[static_cast<std::size_t>(e.rig[k])]).norm() < 1e-9);
    }
    for (const auto& q : out.rotation) REQUIRE(q.coeffs().allFinite());
  }
  return worst;
}

std::vector<author::AuthoredRig> rigs(const Skeleton& cmu) {
  return {author::mixamo_style_rig(cmu), author::vrm_style_rig(cmu), author::unreal_style_rig(cmu)};
}

/// Every frame of every shipped demo clip.
std::vector<Pose> demo_clip_poses(const asf::Asf& a) {
  std::vector<Pose> poses;
  for (const auto& f : std::filesystem::directory_iterator(kDemo))
    if (f.path().extension() == ".amc") {
      const Clip c = asf::read_amc(a, f.path().string());
      poses.insert(poses.end(), c.frames.begin(), c.frames.end());
    }
  return poses;
}

}  // namespace

TEST_CASE("rig binding: authored rigs keep their conventions (names, rest pose, bone axes)", "[rig]") {
  const asf::Asf a = asf::read_asf((kDemo / "demo.asf").string());
  const auto all = rigs(a.skeleton);
  const author::AuthoredRig& mixamo = all[0];
  const author::AuthoredRig& vrm = all[1];
  const author::AuthoredRig& ue = all[2];
  CHECK(mixamo.rig.find("mixamorig:LeftForeArm") >= 0);
  CHECK(vrm.rig.find("leftLowerArm") >= 0);
  CHECK(ue.rig.find("lowerarm_l") >= 0);
  // VRM: no rest rotation anywhere; Mixamo: +Y along the forearm; Unreal: +X along it, A-pose.
  for (const auto& q : vrm.rig.rest_rotation) CHECK(q.angularDistance(Eigen::Quaterniond::Identity()) < 1e-12);
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Quaterniond> q;
  mixamo.rig.rest_world(p, q);
  const int fa = mixamo.rig.find("mixamorig:LeftForeArm"), hand = mixamo.rig.find("mixamorig:LeftHand");
  CHECK((q[fa] * Eigen::Vector3d::UnitY()).dot((p[hand] - p[fa]).normalized()) > 0.9999);
  ue.rig.rest_world(p, q);
  const int ua = ue.rig.find("upperarm_l"), la = ue.rig.find("lowerarm_l");
  const Eigen::Vector3d arm = (p[la] - p[ua]).normalized();
  CHECK((q[ua] * Eigen::Vector3d::UnitX()).dot(arm) > 0.9999);
  CHECK(arm.y() == Approx(-std::sqrt(0.5)).margin(0.02));  // A-pose: 45 degrees down
  CHECK(q[0].angularDistance(Eigen::Quaterniond::Identity()) > 1.5);  // the Z-up root
}

TEST_CASE("rig binding: hands, feet and head within 3 cm of the CMU character on every demo clip frame", "[rig]") {
  const asf::Asf a = asf::read_asf((kDemo / "demo.asf").string());
  const std::vector<Pose> poses = demo_clip_poses(a);
  REQUIRE(poses.size() > 1000);
  for (const auto& r : rigs(a.skeleton)) {
    RigBinding b(a.skeleton, r.rig, r.bones);
    CHECK(b.scale() == Approx(1.0).margin(1e-9));
    const double worst = worst_error(b, r, poses);
    INFO(r.convention << ": worst end-point error " << worst * 100 << " cm over " << poses.size() << " frames");
    CHECK(worst < 0.03);
    WARN(r.convention << ": worst hands/feet/head error " << worst * 1000 << " mm over " << poses.size() << " demo clip frames");
  }
}

TEST_CASE("rig binding: the convention is detected from the rig's names and binds the humanoid bones", "[rig]") {
  const asf::Asf a = asf::read_asf((kDemo / "demo.asf").string());
  std::vector<Pose> poses = demo_clip_poses(a);
  poses.resize(std::min<std::size_t>(poses.size(), 1500));
  for (const auto& r : rigs(a.skeleton)) {
    INFO(r.convention);
    CHECK(humanoid_convention_name(detect_humanoid_convention(names_of(r.rig))) == r.convention);
    RigBinding b(a.skeleton, r.rig);  // the humanoid table's bones only: no fingers bound
    CHECK(worst_error(b, r, poses) < 0.03);
  }
  // a rig without a required bone: named in the error
  author::AuthoredRig r = author::mixamo_style_rig(a.skeleton);
  r.rig.names[static_cast<std::size_t>(r.rig.find("mixamorig:LeftForeArm"))] = "mixamorig:LeftElbowThing";
  CHECK_THROWS_WITH(RigBinding(a.skeleton, r.rig), Catch::Contains("LeftForeArm"));
}

TEST_CASE("rig binding: a VRM rig (T-pose, no rest rotations) takes the character's bone rotations, twist included", "[rig]") {
  const asf::Asf a = asf::read_asf((kDemo / "demo.asf").string());
  const std::vector<Pose> poses = demo_clip_poses(a);
  const author::AuthoredRig r = author::vrm_style_rig(a.skeleton);
  RigBinding b(a.skeleton, r.rig, r.bones);
  RigPose out = b.pose();
  std::vector<Eigen::Vector3d> cp(static_cast<std::size_t>(a.skeleton.size()));
  std::vector<Eigen::Quaterniond> cq(static_cast<std::size_t>(a.skeleton.size()));
  double worst = 0;
  for (const Pose& p : poses) {
    b.apply(p, out);
    forward_kinematics(a.skeleton, p, cp.data(), cq.data());
    std::vector<Eigen::Quaterniond> wq(static_cast<std::size_t>(r.rig.size()));
    for (int j = 0; j < r.rig.size(); ++j) {
      const int pa = r.rig.parents[static_cast<std::size_t>(j)];
      wq[static_cast<std::size_t>(j)] = pa < 0 ? out.rotation[static_cast<std::size_t>(j)]
                                               : wq[static_cast<std::size_t>(pa)] * out.rotation[static_cast<std::size_t>(j)];
    }
    for (const auto& [c, name] : r.bones) {
      // chords through a joint the rig does not have: lowerneck -> head passes upperneck, the
      // wrist -> fingers chord passes the hand; those bones take the chord's swing (measured < 2°)
      if (c == "lowerneck" || c == "lwrist" || c == "rwrist") continue;
      const double d = wq[static_cast<std::size_t>(r.rig.find(name))].angularDistance(cq[static_cast<std::size_t>(a.skeleton.at(c))]);
      worst = std::max(worst, d);
    }
  }
  WARN("vrm: worst bound-bone rotation difference " << worst * 180 / M_PI << " degrees over " << poses.size() << " frames");
  CHECK(worst < 0.1 * M_PI / 180);
}

TEST_CASE("rig binding: the demo performer driving the character (DM) reaches the rigs", "[rig]") {
  const asf::Asf a = asf::read_asf((kDemo / "demo.asf").string());
  const recording::Recording rec = recording::read_recording((kDemo / "performer.jsonl").string());
  FrameSequence seq = rec.sequence();
  MappedSource<FrameSequence> mapped(seq);
  NormalisedSource<MappedSource<FrameSequence>> in(mapped);
  MotionLibrary lib;
  Clip idle = asf::read_amc(a, (kDemo / "demo_01.amc").string());
  lib.add_motion("idle", {idle});
  Controller<ScriptedRecogniser> ctl(a.skeleton, lib, ScriptedRecogniser());  // DM throughout
  std::vector<Pose> poses;
  TrackerFrame f;
  double last = 0;
  bool first = true;
  while (in.next(f)) {
    const CharacterState& s = ctl.update(f, first ? 1.0 / 30 : f.time - last);
    first = false;
    last = f.time;
    if (s.calibrated) poses.push_back(s.pose);
  }
  REQUIRE(poses.size() > 1000);
  for (const auto& r : rigs(a.skeleton)) {
    RigBinding b(a.skeleton, r.rig, r.bones);
    const double worst = worst_error(b, r, poses);
    INFO(r.convention);
    CHECK(worst < 0.03);
    WARN(r.convention << ": worst hands/feet/head error " << worst * 1000 << " mm over " << poses.size() << " performer frames");
  }
}

TEST_CASE("rig binding: at the character's rest a T-pose rig is at its rest, an A-pose rig lifts its arms", "[rig]") {
  const asf::Asf a = asf::read_asf((kDemo / "demo.asf").string());
  const Pose rest = Pose::rest(a.skeleton);
  for (const auto& r : rigs(a.skeleton)) {
    RigBinding b(a.skeleton, r.rig, r.bones);
    RigPose out = b.pose();
    b.apply(rest, out);
    INFO(r.convention);
    if (r.convention != "unreal") {
      for (int j = 0; j < r.rig.size(); ++j)
        CHECK(out.rotation[static_cast<std::size_t>(j)].angularDistance(r.rig.rest_rotation[static_cast<std::size_t>(j)]) < 1e-6);
    } else {
      const auto wp = rig_fk(r.rig, out);
      const int ua = r.rig.find("upperarm_l"), hand = r.rig.find("hand_l");
      CHECK(wp[static_cast<std::size_t>(hand)].y() == Approx(wp[static_cast<std::size_t>(ua)].y()).margin(0.01));
    }
  }
}

TEST_CASE("rig binding: a missing or unbound bone is a clear error", "[rig]") {
  const asf::Asf a = asf::read_asf((kDemo / "demo.asf").string());
  author::AuthoredRig r = author::vrm_style_rig(a.skeleton);
  std::vector<BoneBinding> bad = r.bones;
  bad.push_back({"lhumerus", "leftUpperArmTypo"});
  CHECK_THROWS_WITH(RigBinding(a.skeleton, r.rig, bad), Catch::Contains("leftUpperArmTypo"));
  bad = r.bones;
  bad.push_back({"nosuchjoint", "leftUpperArm"});
  CHECK_THROWS_WITH(RigBinding(a.skeleton, r.rig, bad), Catch::Contains("nosuchjoint"));
  bad = r.bones;
  bad.erase(bad.begin());  // hips <- root
  CHECK_THROWS_WITH(RigBinding(a.skeleton, r.rig, bad), Catch::Contains("root"));
  bad = r.bones;
  bad.push_back({"rhumerus", "leftUpperArm"});
  CHECK_THROWS_WITH(RigBinding(a.skeleton, r.rig, bad), Catch::Contains("bound twice"));
}
