// Humanoid bone map (include/puppetry/core/humanoid.hpp): the four name tables, convention
// detection and the required-bone error, on the shipped CMU-named demo skeleton and on small
// Mixamo-, VRM- and Unreal-named skeletons authored here.
#include <puppetry/core/humanoid.hpp>

#include <adapters/asf/asf.hpp>

#include <catch2/catch.hpp>

#include "test_data.hpp"

#include <set>
#include <string>

using namespace puppetry;

namespace {

// A humanoid skeleton named by convention c: every bone of the table, parented as in VRM, plus one
// extra joint the convention has and the map must ignore. Arms out along +-X (T-pose), legs down.
Skeleton authored(HumanoidConvention c, bool with_optional = true) {
  Skeleton s;
  auto name = [&](HumanoidBone b) { return humanoid_joint_name(c, b); };
  auto add = [&](HumanoidBone b, HumanoidBone parent, Eigen::Vector3d off) {
    if (!with_optional && !humanoid_bone_required(b)) return;
    int p = s.find(name(parent));
    if (p < 0) p = s.find(name(HumanoidBone::spine));  // optional parent left out
    s.add(name(b), p, off);
  };
  using B = HumanoidBone;
  s.add(name(B::hips), -1, Eigen::Vector3d(0, 1.0, 0));
  add(B::spine, B::hips, {0, 0.1, 0});
  add(B::chest, B::spine, {0, 0.12, 0});
  add(B::upperChest, B::chest, {0, 0.12, 0});
  add(B::neck, B::upperChest, {0, 0.15, 0});
  add(B::head, B::neck, {0, 0.1, 0});
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1 : -1;
    const auto L = [&](B l, B r) { return side == 0 ? l : r; };
    add(L(B::leftUpperLeg, B::rightUpperLeg), B::hips, {0.1 * x, -0.05, 0});
    add(L(B::leftLowerLeg, B::rightLowerLeg), L(B::leftUpperLeg, B::rightUpperLeg), {0, -0.42, 0});
    add(L(B::leftFoot, B::rightFoot), L(B::leftLowerLeg, B::rightLowerLeg), {0, -0.42, 0});
    add(L(B::leftToes, B::rightToes), L(B::leftFoot, B::rightFoot), {0, -0.06, 0.12});
    add(L(B::leftShoulder, B::rightShoulder), B::upperChest, {0.03 * x, 0.12, 0});
    add(L(B::leftUpperArm, B::rightUpperArm), L(B::leftShoulder, B::rightShoulder), {0.15 * x, 0, 0});
    add(L(B::leftLowerArm, B::rightLowerArm), L(B::leftUpperArm, B::rightUpperArm), {0.28 * x, 0, 0});
    add(L(B::leftHand, B::rightHand), L(B::leftLowerArm, B::rightLowerArm), {0.25 * x, 0, 0});
  }
  s.add(c == HumanoidConvention::unreal ? "ik_foot_root" : "extra_joint", 0, Eigen::Vector3d::Zero());
  s.validate();
  return s;
}

}  // namespace

TEST_CASE("humanoid bone names follow VRM 1.0 with 15 required bones", "[core][humanoid]") {
  std::set<std::string> names;
  int required = 0;
  for (int i = 0; i < kHumanoidBoneCount; ++i) {
    const auto b = static_cast<HumanoidBone>(i);
    names.insert(humanoid_bone_name(b));
    if (humanoid_bone_required(b)) ++required;
  }
  CHECK(names.size() == static_cast<std::size_t>(kHumanoidBoneCount));
  CHECK(required == 15);
  CHECK(std::string(humanoid_bone_name(HumanoidBone::leftUpperArm)) == "leftUpperArm");
  CHECK_FALSE(humanoid_bone_required(HumanoidBone::chest));  // required in VRM 0.x, optional in 1.0
  CHECK(humanoid_joint_name(HumanoidConvention::mixamo, HumanoidBone::hips) == "mixamorig:Hips");
  CHECK(humanoid_joint_name(HumanoidConvention::unreal, HumanoidBone::leftUpperArm) == "upperarm_l");
  CHECK(humanoid_joint_name(HumanoidConvention::cmu, HumanoidBone::leftHand) == "lwrist");
  // Each convention's table names every bone once.
  for (int c = 0; c < kHumanoidConventionCount; ++c) {
    std::set<std::string> joints;
    for (int i = 0; i < kHumanoidBoneCount; ++i)
      joints.insert(humanoid_joint_name(static_cast<HumanoidConvention>(c), static_cast<HumanoidBone>(i)));
    CHECK(joints.size() == static_cast<std::size_t>(kHumanoidBoneCount));
  }
}

TEST_CASE("each authored convention is detected and mapped bone for bone", "[core][humanoid]") {
  for (int c = 0; c < kHumanoidConventionCount; ++c) {
    const auto conv = static_cast<HumanoidConvention>(c);
    INFO(humanoid_convention_name(conv));
    const Skeleton s = authored(conv);
    CHECK(detect_humanoid_convention(s) == conv);
    const HumanoidMap m = humanoid_bones(s);
    for (int i = 0; i < kHumanoidBoneCount; ++i) {
      const auto b = static_cast<HumanoidBone>(i);
      REQUIRE(m[static_cast<std::size_t>(i)] >= 0);
      CHECK(s.names[static_cast<std::size_t>(m[static_cast<std::size_t>(i)])] == humanoid_joint_name(conv, b));
    }
    // Only the required bones: the optional ones are -1, no error.
    const Skeleton r = authored(conv, false);
    const HumanoidMap mr = humanoid_bones(r, conv);
    for (int i = 0; i < kHumanoidBoneCount; ++i)
      CHECK((mr[static_cast<std::size_t>(i)] >= 0) == humanoid_bone_required(static_cast<HumanoidBone>(i)));
  }
}

TEST_CASE("Mixamo names are found under any mixamorig namespace or bare", "[core][humanoid]") {
  Skeleton s = authored(HumanoidConvention::mixamo);
  for (auto& n : s.names)
    if (n.rfind("mixamorig:", 0) == 0) n = "mixamorig1:" + n.substr(10);
  CHECK(detect_humanoid_convention(s) == HumanoidConvention::mixamo);
  const HumanoidMap m = humanoid_bones(s, HumanoidConvention::mixamo);
  CHECK(s.names[static_cast<std::size_t>(m[static_cast<int>(HumanoidBone::leftLowerArm)])] == "mixamorig1:LeftForeArm");
  for (auto& n : s.names)
    if (n.rfind("mixamorig1:", 0) == 0) n = n.substr(11);
  CHECK(humanoid_bones(s, HumanoidConvention::mixamo)[static_cast<int>(HumanoidBone::hips)] == 0);
  // Another namespace is not Mixamo's.
  Skeleton o = authored(HumanoidConvention::mixamo);
  o.names[0] = "rig:Hips";
  CHECK_THROWS_WITH(humanoid_bones(o, HumanoidConvention::mixamo),
                    Catch::Contains("'mixamorig:Hips'") && Catch::Contains("'hips'") && Catch::Contains("mixamo convention"));
}

TEST_CASE("a missing required bone is an error naming bone, joint and convention", "[core][humanoid]") {
  for (int c = 0; c < kHumanoidConventionCount; ++c) {
    const auto conv = static_cast<HumanoidConvention>(c);
    Skeleton s = authored(conv);
    const int j = s.find(humanoid_joint_name(conv, HumanoidBone::rightLowerArm));
    REQUIRE(j > 0);
    s.names[static_cast<std::size_t>(j)] = "renamed_elbow";
    CHECK(detect_humanoid_convention(s) == conv);  // 14 of 15 still beats every other table
    CHECK_THROWS_WITH(humanoid_bones(s),
                      Catch::Contains("'rightLowerArm'") && Catch::Contains("'" + humanoid_joint_name(conv, HumanoidBone::rightLowerArm) + "'") &&
                          Catch::Contains(std::string(humanoid_convention_name(conv)) + " convention"));
    // An optional bone missing is not an error.
    Skeleton t = authored(conv);
    t.names[static_cast<std::size_t>(t.find(humanoid_joint_name(conv, HumanoidBone::leftToes)))] = "renamed_toes";
    CHECK(humanoid_bones(t)[static_cast<int>(HumanoidBone::leftToes)] == -1);
  }
  Skeleton none;
  none.add("a", -1, Eigen::Vector3d::Zero());
  none.add("b", 0, Eigen::Vector3d(0, 1, 0));
  CHECK_THROWS_WITH(detect_humanoid_convention(none), Catch::Contains("none of the humanoid conventions"));
}

TEST_CASE("the CMU-named demo character (ASF) is a CMU humanoid", "[core][humanoid]") {
  const asf::Asf a = asf::read_asf(std::string(PUPPETRY_SOURCE_DIR) + "/data/demo/demo.asf");
  const Skeleton& s = a.skeleton;
  REQUIRE(detect_humanoid_convention(s) == HumanoidConvention::cmu);
  const HumanoidMap m = humanoid_bones(s);
  for (int i = 0; i < kHumanoidBoneCount; ++i) CHECK(m[static_cast<std::size_t>(i)] >= 0);  // CMU has all 22
  // The map is a tree like VRM's: every bone's nearest mapped ancestor is its VRM parent
  // (spot checks), and the upper arm sits at the shoulder, out to the character's left (+X).
  const auto pos = global_positions(s, Pose::rest(s));
  const auto at = [&](HumanoidBone b) { return pos[static_cast<std::size_t>(m[static_cast<int>(b)])]; };
  CHECK(at(HumanoidBone::leftUpperArm).x() > at(HumanoidBone::spine).x() + 0.1);
  CHECK(at(HumanoidBone::rightUpperArm).x() < at(HumanoidBone::spine).x() - 0.1);
  CHECK(at(HumanoidBone::head).y() > at(HumanoidBone::neck).y());
  CHECK(at(HumanoidBone::leftFoot).y() < at(HumanoidBone::leftLowerLeg).y() - 0.3);
  CHECK(s.parents[static_cast<std::size_t>(m[static_cast<int>(HumanoidBone::leftLowerArm)])] == m[static_cast<int>(HumanoidBone::leftUpperArm)]);
  // A real CMU subject's ASF too, when the data is there.
  const auto cmu = puppetry_test::cmu_dir();
  if (cmu.empty()) {
    WARN("SKIPPED: CMU data not found; only the demo ASF checked");
    return;
  }
  const asf::Asf r = asf::read_asf((cmu / "16" / "16.asf").string());
  CHECK(detect_humanoid_convention(r.skeleton) == HumanoidConvention::cmu);
  CHECK(humanoid_bones(r.skeleton)[static_cast<int>(HumanoidBone::rightToes)] == r.skeleton.find("rtoes"));
}
