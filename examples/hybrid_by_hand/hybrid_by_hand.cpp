// puppetry-hybrid-by-hand [cmu-folder, default $PUPPETRY_DATA/cmu or ../shared/data/cmu]: the hybrid character controller wired by hand, one
// component at a time, as an engine with its own frame loop would do it. (puppetry::Controller in
// controller.hpp does exactly this in one call.)
//
// Character: CMU subject 16. Motions: its walk (16_15) and a standing segment (16_01).
// Performer: CMU subject 02's walk (02_01), seen as 15 tracker joints from 2.5 m, standing first.
// The "recogniser" is scripted: DM, then MC walk, then HC walk with the right arm the performer's.
// A ceiling on the way makes the character stoop; a box is picked up and carried to a goal.
#include <puppetry/control/action_controller.hpp>
#include <puppetry/control/clip_player.hpp>
#include <puppetry/control/composer.hpp>
#include <puppetry/control/controller.hpp>  // ScriptedRecogniser
#include <puppetry/control/retarget.hpp>
#include <puppetry/recognition/intention_filter.hpp>

#include <adapters/asf/asf.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

using namespace puppetry;

int main(int argc, char** argv) {
  const char* data = std::getenv("PUPPETRY_DATA");
  const std::filesystem::path cmu = argc > 1 ? argv[1] : std::filesystem::path(data && *data ? data : "../shared/data") / "cmu";
  if (!std::filesystem::exists(cmu / "16" / "16.asf")) {
    std::printf("CMU clips not found in %s (pass the folder holding 16/ and 02/)\n", cmu.string().c_str());
    return 0;
  }
  // --- offline: character, motions, performer --------------------------------------------------
  const asf::Asf a16 = asf::read_asf((cmu / "16" / "16.asf").string());
  const Skeleton& character = a16.skeleton;
  Clip stand = asf::read_amc(a16, (cmu / "16" / "16_01.amc").string());
  stand.frames.resize(71);  // frames 1-71: standing still
  MotionLibrary lib;
  const int idle = lib.add_motion("idle", {stand});
  const int walk = lib.add_motion("walk_forward", {asf::read_amc(a16, (cmu / "16" / "16_15.amc").string())});

  const asf::Asf a02 = asf::read_asf((cmu / "02" / "02.asf").string());
  const Clip perf = asf::read_amc(a02, (cmu / "02" / "02_01.amc").string());
  const JointMap to15 = cmu_map(a02.skeleton);
  auto tracker = [&](double t) {  // the performer: first standing (rest), then walking in place
    Pose p = t < 1.0 ? Pose::rest(a02.skeleton) : perf.at(std::fmod(t, perf.duration()));
    p.root.x() = p.root.z() = 0;
    TrackerFrame f;
    pose_to_tracker(a02.skeleton, p, to15, t, f);
    for (int j = 0; j < f.joint_count; ++j) f.position[j].z() += 2.5;
    return f;
  };

  // --- the components (construction allocates; nothing below does per frame) ------------------
  Retargeter retarget(character, cmu_retarget_rig(character));
  std::vector<TrackerFrame> stance;
  for (int k = 0; k < 15; ++k) stance.push_back(tracker(k / 30.0));
  retarget.calibrate(stance.data(), static_cast<int>(stance.size()));

  ScriptedRecogniser recogniser({{2.0, ScriptedRecogniser::dm()},
                                 {6.0, ScriptedRecogniser::mc(walk)},
                                 {1e300, ScriptedRecogniser::hc(walk, BodyPartMask(1u << kBodyRightArm))}});
  IntentionFilter filter;                  // hysteresis: 0.1 s confirm, 0.2 s dwell (intention_filter.hpp)
  ClipPlayer player(character, lib);       // crossfade 0.2 s
  Composer composer(character, cmu_character_rig(character));  // ramp 0.25 s
  Environment env;
  env.ceilings.push_back({{-2, 5}, {2, 7}, 1.55});
  env.walls.push_back({{-50, 14}, {50, 14}});
  ObjectBehaviours objects;
  SceneObject box;
  box.name = "box";
  box.position = {0.0, 1.0, 9.0};
  box.grab_distance = 0.6;
  objects.objects.push_back(box);
  objects.goals.push_back({{-3, 0, 11.5}, {3, 2.5, 12.5}});  // released when carried in here
  ActionController action(character, cmu_character_rig(character));
  action.E = &env;
  action.B = &objects;
  EventBuffer events;

  // --- the frame loop ---------------------------------------------------------------------------
  const double dt = 1.0 / 30;
  Eigen::Vector3d prev_root = Eigen::Vector3d::Zero();
  std::printf("  time mode motion   root x     root z  stoop  right hand weight\n");
  for (int k = 0; k < 420; ++k) {
    const double t = k * dt;
    const TrackerFrame f = tracker(t);
    retarget.update(f);                                       // performer -> character space
    const Intention& in = filter.update(recogniser.push(f), dt);  // C: DM / MC / HC
    player.request(in.mode == Mode::DM ? idle : in.motion);   // MC: the recognised clip
    const Eigen::Vector3d before = player.root_position();
    player.update(dt, 1.0 - composer.weights()[0]);           // root motion (none while DM drives)
    const Eigen::Vector2d w = env.constrain_move({before.x(), before.z()},
                                                 {player.root_position().x(), player.root_position().z()});
    player.set_root({w.x(), 0, w.y()}, player.root_yaw());    // E: walls on the navigation root
    composer.set_targets(in.mode, performer_parts(in));       // per-joint source weights
    if (k == 0) composer.snap();                              // start without a ramp
    composer.update(player.pose(), retarget, dt, Eigen::Vector3d::Zero(), 0.0, env.floor);
    events.clear();
    action.apply(composer.pose(), k ? prev_root : composer.pose().root, t, events);  // E + B
    prev_root = composer.pose().root;
    for (const ObjectEvent& e : events) std::printf("  %5.2f event: box %s\n", t, object_event_name(e.type));
    if (k % 30 == 0)
      std::printf("  %4.1f  %s  %6d  %7.2f  %9.2f  %5.2f  %5.2f\n", t, mode_name(in.mode), player.motion(),
                  composer.pose().root.x(), composer.pose().root.z(), action.stoop_amount(),
                  composer.weights()[character.at("rradius")]);
  }
  return 0;
}
