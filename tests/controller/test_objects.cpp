// Object behaviours B (paper Sect. 5.2, Figs. 5-6): a scripted task — walk to a box, reach,
// carry it to a goal, release — completes with its events in order; two-handed holds release
// when the hands move apart; B = false never grabs.
#include <puppetry/control/controller.hpp>

#include "scenario.hpp"

#include <catch2/catch.hpp>

using namespace puppetry;
using synth::V;

namespace {

const BodyPartMask kArms = BodyPartMask((1u << kBodyLeftArm) | (1u << kBodyRightArm));

ScriptedRecogniser task() {
  return ScriptedRecogniser({{2.0, ScriptedRecogniser::mc(synth::kWalk)},          // walk to the box
                             {3.0, ScriptedRecogniser::hc(synth::kIdle, kArms)},    // reach for it
                             {6.0, ScriptedRecogniser::hc(synth::kWalk, kArms)},    // carry it
                             {1e300, ScriptedRecogniser::mc(synth::kIdle)}});       // stand
}

Pose performer_at(const Skeleton& p, double t) { return t < 2.0 ? synth::standing(p) : synth::reaching(p); }

}  // namespace

TEST_CASE("grab: walk to a box, reach, carry to a goal, release — events in order", "[controller][objects]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.8);
  const auto calib = synth::stance(performer, 10);
  const double dt = 1.0 / 30;
  const int rh = character.at("rhand");
  // Dry run (objects do not change the motion): where the right hand is at the end of the reach,
  // and where it passes during the carry.
  V reach, carry;
  {
    Controller<ScriptedRecogniser> ctl(character, synth::library(character), task());
    ctl.calibrate(calib.data(), static_cast<int>(calib.size()));
    for (int k = 0; k < 180; ++k) {
      const CharacterState& st = ctl.update(synth::sensor_frame(performer, performer_at(performer, k * dt), k * dt), dt);
      if (k == 89) reach = st.positions[rh];
      if (k == 150) carry = st.positions[rh];
    }
  }
  Controller<ScriptedRecogniser> ctl(character, synth::library(character), task());
  ctl.calibrate(calib.data(), static_cast<int>(calib.size()));
  SceneObject box;
  box.name = "box";
  box.position = reach + V(0, 0, 0.05);
  box.grab_distance = 0.15;
  ctl.objects().objects.push_back(box);
  GoalRegion goal;
  goal.min = carry - V(0.5, 0.5, 0.3);
  goal.max = carry + V(0.5, 0.5, 0.3);
  ctl.objects().goals.push_back(goal);
  std::vector<ObjectEvent> log;
  double held_far = 0;
  for (int k = 0; k < 240; ++k) {
    const CharacterState& st = ctl.update(synth::sensor_frame(performer, performer_at(performer, k * dt), k * dt), dt);
    for (const ObjectEvent& e : st.events) log.push_back(e);
    const SceneObject& o = ctl.objects().objects[0];
    if (o.state == ObjectState::Held)
      held_far = std::max(held_far, (o.position - (st.positions[rh] + o.offset)).norm() *
                                        (o.hand == kRightHandSide ? 1.0 : 0.0));
  }
  REQUIRE(log.size() == 3);
  CHECK(log[0].type == ObjectEventType::Grabbed);
  CHECK(log[1].type == ObjectEventType::Released);
  CHECK(log[2].type == ObjectEventType::Placed);
  CHECK(log[2].goal == 0);
  CHECK(log[0].time > 2.0);
  CHECK(log[0].time < 3.0);
  CHECK(log[1].time > 3.0);
  CHECK(held_far < 1e-9);  // it followed the hand
  const SceneObject& o = ctl.objects().objects[0];
  CHECK(o.state == ObjectState::Placed);
  CHECK(goal.contains(o.position));
  CHECK((o.position - box.position).norm() > 1.0);  // it was carried
}

TEST_CASE("object behaviours: two-handed hold releases when the hands move apart, B = false never grabs",
          "[controller][objects]") {
  ObjectBehaviours b;
  SceneObject o;
  o.position = V(0, 1, 0.5);
  o.grab_distance = 0.2;
  b.objects.push_back(o);
  o.behaviour = false;
  o.position = V(3, 1, 0.5);
  b.objects.push_back(o);
  EventBuffer ev;
  b.update(V(0.1, 1, 0.5), V(-0.1, 1, 0.5), 0.0, ev);  // both hands at the box
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].type == ObjectEventType::Grabbed);
  CHECK(ev[0].hand == kBothHands);
  ev.clear();
  b.update(V(0.1, 1.2, 0.8), V(-0.1, 1.2, 0.8), 0.1, ev);  // carried
  CHECK(b.objects[0].position.isApprox(V(0, 1.2, 0.8)));
  CHECK(ev.size() == 0);
  b.update(V(0.3, 1.2, 0.8), V(-0.3, 1.2, 0.8), 0.2, ev);  // hands apart
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].type == ObjectEventType::Released);
  CHECK(b.objects[0].state == ObjectState::Free);
  ev.clear();
  b.update(V(3.05, 1, 0.5), V(2.95, 1, 0.5), 0.3, ev);  // B = false: the second box stays
  CHECK(ev.size() == 0);
  CHECK(b.objects[1].state == ObjectState::Free);
  // The buffer is fixed: overflow is flagged, not allocated.
  EventBufferN<2> small;
  for (int i = 0; i < 5; ++i) small.push({});
  CHECK(small.size() == 2);
  CHECK(small.overflow);
}
