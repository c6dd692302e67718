// tests/controller: RigBinding drives Mixamo-, VRM- and Unreal-style rigs (authored by
// examples/author/engine_rigs.hpp in each convention's names, rest pose and bone axes, written
// as .glb by the call `puppetry-author --rigs` makes and read back by adapters/gltf/rig.hpp) from
// the CMU-named demo character: hands, feet and head land where the CMU character's do, every
// frame of every shipped demo clip and of the demo performer driving the character (DM); the
// character's foot contacts, take-offs and landings on the scripted demo land on each rig's feet.
#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>
#include <adapters/recording/performer_labels.hpp>
#include <adapters/recording/recording.hpp>
#include <author/engine_rigs.hpp>
#if PUPPETRY_HAVE_TINYGLTF
#include <adapters/gltf/rig.hpp>
#include <author/engine_rig_files.hpp>
#endif
#include <puppetry/control/controller.hpp>
#include <puppetry/control/rig_binding.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include <test_data.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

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

/// The three rigs as an engine gets them: written by author::write_engine_rig_files (what
/// `puppetry-author --rigs DIR` runs) into a fresh temporary folder and read back with
/// gltf::read_rig_glb; the bone tables (names only) from the authored rigs. Without TinyGLTF,
/// the rigs as authored in code (a WARN says so).
std::vector<author::AuthoredRig> rigs(const Skeleton& cmu) {
#if PUPPETRY_HAVE_TINYGLTF
  static const std::vector<author::AuthoredRig> from_files = [] {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("puppetry_test_rig_files_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    const auto files = author::write_engine_rig_files(dir);
    std::vector<author::AuthoredRig> out = author::engine_rigs();
    REQUIRE(files.size() == out.size());
    for (std::size_t k = 0; k < files.size(); ++k) {
      REQUIRE(files[k].filename().string() == out[k].convention + "_rig.glb");
      const EngineRig authored = out[k].rig;
      out[k].rig = gltf::read_rig_glb(files[k].string());
      // the file holds the authored rig: same joints, parents, rest transforms
      REQUIRE(out[k].rig.names == authored.names);
      REQUIRE(out[k].rig.parents == authored.parents);
      for (int j = 0; j < authored.size(); ++j) {
        REQUIRE((out[k].rig.rest_translation[static_cast<std::size_t>(j)] - authored.rest_translation[static_cast<std::size_t>(j)]).norm() < 1e-9);
        REQUIRE(out[k].rig.rest_rotation[static_cast<std::size_t>(j)].angularDistance(authored.rest_rotation[static_cast<std::size_t>(j)]) < 1e-9);
      }
    }
    std::filesystem::remove_all(dir);
    return out;
  }();
  // the files are the demo character's rigs: the skeleton the tests read from demo.asf (to the
  // ASF file's printed digits: measured 2.8e-8 m)
  const Skeleton& demo = author::demo_character().skeleton;
  REQUIRE(demo.names == cmu.names);
  for (int j = 0; j < cmu.size(); ++j)
    REQUIRE((demo.offsets[static_cast<std::size_t>(j)] - cmu.offsets[static_cast<std::size_t>(j)]).norm() < 1e-6);
  return from_files;
#else
  WARN("built without TinyGLTF: the rigs are bound as authored in code, not read back from .glb files");
  return {author::mixamo_style_rig(cmu), author::vrm_style_rig(cmu), author::unreal_style_rig(cmu)};
#endif
}

/// What the controller gave on each calibrated frame of a run over the demo performer.
struct PerformerRun {
  std::vector<Pose> poses;
  std::vector<std::array<bool, 2>> contact;
  std::vector<char> airborne;
  std::vector<std::pair<std::size_t, CharacterEvent>> events;  ///< (frame, event): foot, take-off, landing
};

template <class Recogniser>
PerformerRun run_demo_performer(const Skeleton& cmu, const MotionLibrary& lib, Recogniser rec) {
  const recording::Recording recorded = recording::read_recording((kDemo / "performer.jsonl").string());
  FrameSequence seq = recorded.sequence();
  MappedSource<FrameSequence> mapped(seq);
  NormalisedSource<MappedSource<FrameSequence>> in(mapped);
  Controller<Recogniser> ctl(cmu, lib, std::move(rec));
  PerformerRun run;
  TrackerFrame f;
  double last = 0;
  bool first = true;
  while (in.next(f)) {
    const CharacterState& s = ctl.update(f, first ? 1.0 / 30 : f.time - last);
    first = false;
    last = f.time;
    if (!s.calibrated) continue;
    for (const CharacterEvent& e : s.character_events)
      if (e.type == CharacterEventType::FootContactBegin || e.type == CharacterEventType::FootContactEnd ||
          e.type == CharacterEventType::TakeOff || e.type == CharacterEventType::Landing)
        run.events.push_back({run.poses.size(), e});
    run.poses.push_back(s.pose);
    run.contact.push_back({s.contact[0], s.contact[1]});
    run.airborne.push_back(s.airborne);
  }
  return run;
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
  MotionLibrary lib;
  Clip idle = asf::read_amc(a, (kDemo / "demo_01.amc").string());
  lib.add_motion("idle", {idle});
  const std::vector<Pose> poses = run_demo_performer(a.skeleton, lib, ScriptedRecogniser()).poses;  // DM throughout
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

TEST_CASE("rig binding: the character's foot contacts, take-offs and landings land on each rig's feet", "[rig][contacts]") {
  // The demo performer with the character following the script's truth (data/demo/performer.tsv:
  // MC walks and runs with the clips' contacts, a jump_low with its take-off and landing, HC with
  // the performer's arm, DM with the performer's feet), every demo clip in the library.
  const asf::Asf a = asf::read_asf((kDemo / "demo.asf").string());
  std::map<std::string, std::vector<Clip>> by_motion;
  for (const auto& c : asf::read_labelled_clips((kDemo / "INDEX.tsv").string())) by_motion[c.row_class].push_back(c.clip);
  MotionLibrary lib;
  std::map<std::string, int> motion;
  for (auto& [name, clips] : by_motion) motion[name] = lib.add_motion(name, clips);
  std::vector<ScriptedRecogniser::Step> steps;
  for (const auto& l : recording::read_performer_labels((kDemo / "performer.tsv").string())) {
    ScriptedRecogniser::Step st;
    st.until = l.t1;
    if (l.mode == "MC") st.intention = ScriptedRecogniser::mc(motion.at(l.motion));
    if (l.mode == "HC") {
      BodyPartMask parts = 0;
      std::stringstream ss(l.user_parts);
      for (std::string p; std::getline(ss, p, ',');) parts |= BodyPartMask(1u << body_part_from_name(p));
      st.intention = ScriptedRecogniser::hc(motion.at(l.motion), parts);
    }
    steps.push_back(st);
  }
  const PerformerRun run = run_demo_performer(a.skeleton, lib, ScriptedRecogniser(steps));
  REQUIRE(run.poses.size() > 1000);
  int begins = 0, ends = 0, take_offs = 0, landings = 0;
  for (const auto& [k, e] : run.events) {
    begins += e.type == CharacterEventType::FootContactBegin;
    ends += e.type == CharacterEventType::FootContactEnd;
    take_offs += e.type == CharacterEventType::TakeOff;
    landings += e.type == CharacterEventType::Landing;
  }
  WARN("character: " << begins << " contact begins, " << ends << " ends, " << take_offs << " take-offs, " << landings
                     << " landings over " << run.poses.size() << " frames");
  CHECK(begins >= 60);  // walks and runs: many steps (measured 76 and 76)
  CHECK(ends >= 60);
  CHECK(take_offs >= 1);  // the scripted jump_low
  CHECK(landings == take_offs);
  const std::map<std::string, std::array<std::string, 2>> feet = {
      {"mixamo", {"mixamorig:LeftFoot", "mixamorig:RightFoot"}}, {"vrm", {"leftFoot", "rightFoot"}}, {"unreal", {"foot_l", "foot_r"}}};
  for (const auto& r : rigs(a.skeleton)) {
    INFO(r.convention);
    RigBinding b(a.skeleton, r.rig, r.bones);
    // each event's foot is the rig's foot bone of that side, named as the convention names it
    for (int side = 0; side < 2; ++side) {
      REQUIRE(b.foot(side) >= 0);
      CHECK(r.rig.names[static_cast<std::size_t>(b.foot(side))] == feet.at(r.convention)[static_cast<std::size_t>(side)]);
      CHECK(b.foot(side) == b.rig_joint(a.skeleton.at(side == 0 ? "lfoot" : "rfoot")));
    }
    for (const auto& [k, e] : run.events)
      if (e.foot >= 0) CHECK(b.foot(e.foot) >= 0);
    for (int side = 0; side < 2; ++side) CHECK(b.toes(side) == b.rig_joint(a.skeleton.at(side == 0 ? "ltoes" : "rtoes")));
    RigPose out = b.pose();
    std::vector<double> contact_lifts;
    double contact_worst = 0, air_lowest = 1e9, air_peak = 0, free_highest = 0;
    int contact_frames = 0, air_frames = 0, agree = 0;
    std::size_t next = 0;
    for (std::size_t k = 0; k < run.poses.size(); ++k) {
      b.apply(run.poses[k], out);
      for (int side = 0; side < 2; ++side) {
        const double lift = b.foot_lift(side);
        const bool in_contact = run.contact[k][static_cast<std::size_t>(side)];
        if (in_contact) {
          contact_worst = std::max(contact_worst, lift);
          contact_lifts.push_back(lift);
          ++contact_frames;
        } else {
          free_highest = std::max(free_highest, lift);
        }
        agree += (lift < 0.05) == in_contact;  // a rig-side contact test: the foot bone within 5 cm of its standing height
      }
      if (run.airborne[k]) {
        air_lowest = std::min(air_lowest, std::min(b.foot_lift(0), b.foot_lift(1)));
        air_peak = std::max(air_peak, std::min(b.foot_lift(0), b.foot_lift(1)));
        ++air_frames;
      }
      for (; next < run.events.size() && run.events[next].first == k; ++next) {
        const CharacterEvent& e = run.events[next].second;
        // at a landing, a foot is down on the rig
        if (e.type == CharacterEventType::Landing) CHECK(std::min(b.foot_lift(0), b.foot_lift(1)) < 0.06);  // measured 5.1 cm
      }
    }
    const double agreement = 0.5 * agree / static_cast<double>(run.poses.size());
    std::sort(contact_lifts.begin(), contact_lifts.end());
    const double p95 = contact_lifts.empty() ? 0.0 : contact_lifts[contact_lifts.size() * 95 / 100];
    WARN(r.convention << ": foot bone in contact at most " << contact_worst * 100 << " cm above its standing height over "
                      << contact_frames << " foot-frames (95 % within " << p95 * 100 << " cm); out of contact up to " << free_highest * 100 << " cm; airborne ("
                      << air_frames << " frames) both feet at least " << air_lowest * 100 << " cm up, at the top " << air_peak * 100 << " cm; rig-side 5 cm test agrees on "
                      << agreement * 100 << " % of foot-frames");
    // floors under what was measured (2026-12-18, all three rigs alike: 2188 contact foot-frames,
    // 95 % within 1.18 cm, worst 7.7 cm; out of contact up to 39 cm; airborne 15 frames, both
    // feet >= 1.1 cm up, 26.4 cm at the top; rig-side 5 cm test agrees on 93.0 %)
    CHECK(contact_frames > 2000);
    CHECK(p95 < 0.015);
    CHECK(contact_worst < 0.09);
    CHECK(free_highest > 0.30);
    CHECK(air_frames >= 10);
    CHECK(air_lowest > 0.005);
    CHECK(air_peak > 0.20);  // measured 26.4 cm at the top of the jump
    CHECK(agreement > 0.90);
  }
}

TEST_CASE("rig binding: a rig of another body size scales the root (hip heights above each one's lowest joint)", "[rig]") {
  const asf::Asf a = asf::read_asf((kDemo / "demo.asf").string());
  for (const auto& r : rigs(a.skeleton)) {
    INFO(r.convention);
    const RigBinding same(a.skeleton, r.rig);
    // the authored rigs are the demo character's size (the demo ASF's root is at the origin,
    // its feet below: the scale must not fall back to 1 because the root height is 0)
    CHECK(std::abs(same.scale() - 1.0) < 0.02);
    EngineRig big = r.rig;
    for (auto& t : big.rest_translation) t *= 1.25;
    const RigBinding scaled(a.skeleton, big);
    CHECK(std::abs(scaled.scale() / same.scale() - 1.25) < 1e-9);
  }
}
