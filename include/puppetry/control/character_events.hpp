// puppetry — the controller's event stream (issue 13 item 3; paper Sect. 5: the action
// controller's state changes an engine reacts to — sounds, particles, gameplay). Each
// Controller::update() / advance() call clears CharacterState::character_events and appends what
// happened during that call, in order; a fixed-capacity buffer, no allocation.
//
// The events (CharacterEvent::type; `from` / `to` / `foot` / `object` as noted):
//   ModeChanged        the stabilised mode changed (DM / MC / HC): from, to = int(Mode). Raised on
//                      the tracker frame (update) that decided it.
//   MotionChanged      the motion the clip player plays changed (its newest layer: a crossfade
//                      started): from, to = MotionLibrary motion indices (-1 = none yet).
//   Calibrated         the retargeter was calibrated (auto-calibration finished, or calibrate()
//                      was called before this call); the character leaves its neutral pose.
//   FootContactBegin   a foot touched the floor: foot = 0 left, 1 right. From the clip's contacts
//   FootContactEnd     (ClipPlayer::contact) where the clip drives that leg, from the performer's
//                      foot height above the calibrated floor where the performer drives it.
//   TakeOff            the character left the floor in a jump: a one-shot (jump) clip drives the
//                      legs and neither foot is in contact, or the performer drives the legs and
//                      both feet are higher than ComposerOptions::jump_lift. A running stride's
//                      flight phase is not a take-off.
//   Landing            the first foot contact after a TakeOff.
//   Object             an object event (object_behaviour.hpp: grabbed, released, placed), also
//                      in CharacterState::events: object = the ObjectEvent.
#pragma once

#include <puppetry/control/object_behaviour.hpp>

#include <array>
#include <cstdint>

namespace puppetry {

enum class CharacterEventType : std::uint8_t {
  ModeChanged,
  MotionChanged,
  Calibrated,
  FootContactBegin,
  FootContactEnd,
  TakeOff,
  Landing,
  Object
};

inline const char* character_event_name(CharacterEventType t) {
  switch (t) {
    case CharacterEventType::ModeChanged: return "mode_changed";
    case CharacterEventType::MotionChanged: return "motion_changed";
    case CharacterEventType::Calibrated: return "calibrated";
    case CharacterEventType::FootContactBegin: return "foot_contact_begin";
    case CharacterEventType::FootContactEnd: return "foot_contact_end";
    case CharacterEventType::TakeOff: return "take_off";
    case CharacterEventType::Landing: return "landing";
    case CharacterEventType::Object: return "object";
  }
  return "?";
}

/// One event (see the list above for which fields a type uses; the others keep their defaults).
struct CharacterEvent {
  CharacterEventType type = CharacterEventType::ModeChanged;
  double time = 0.0;  ///< the controller's clock (CharacterState::time) when it happened
  int from = -1, to = -1;
  int foot = -1;
  ObjectEvent object;
};

/// Fixed-capacity event buffer: push() drops events past the capacity and sets `overflow`.
template <int N = 32>
struct CharacterEventBufferN {
  std::array<CharacterEvent, N> events{};
  int count = 0;
  bool overflow = false;
  void clear() { count = 0; overflow = false; }
  void push(const CharacterEvent& e) {
    if (count < N) events[count++] = e;
    else overflow = true;
  }
  const CharacterEvent* begin() const { return events.data(); }
  const CharacterEvent* end() const { return events.data() + count; }
  int size() const { return count; }
  const CharacterEvent& operator[](int i) const { return events[i]; }
  /// How many events of type t this buffer holds.
  int count_of(CharacterEventType t) const {
    int k = 0;
    for (int i = 0; i < count; ++i) k += events[i].type == t;
    return k;
  }
};
using CharacterEventBuffer = CharacterEventBufferN<32>;

}  // namespace puppetry
