// puppetry — object behaviours B of the action controller (paper Sect. 5, Eq. 6, and 5.2 / Figs.
// 5-6): B in {true, false} says whether an object follows the character's hand; a threshold
// (grab distance) between hands and object enables the interaction. Released when the hands move
// apart (two-handed carry) or at a goal region. State changes are reported as events in a
// fixed-capacity buffer (no allocation).
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace puppetry {

enum class ObjectState : std::uint8_t { Free, Held, Placed };
enum class ObjectEventType : std::uint8_t { Grabbed, Released, Placed };
enum Hand : int { kLeftHandSide = 0, kRightHandSide = 1, kBothHands = 2 };

inline const char* object_event_name(ObjectEventType t) {
  switch (t) {
    case ObjectEventType::Grabbed: return "grabbed";
    case ObjectEventType::Released: return "released";
    case ObjectEventType::Placed: return "placed";
  }
  return "?";
}

struct ObjectEvent {
  ObjectEventType type = ObjectEventType::Grabbed;
  int object = -1;
  int hand = kRightHandSide;  ///< Hand that grabbed / held it
  int goal = -1;              ///< for Placed: the goal region
  double time = 0.0;
};

/// Fixed-capacity event buffer: push() drops events past the capacity and sets `overflow`.
template <int N = 32>
struct EventBufferN {
  std::array<ObjectEvent, N> events{};
  int count = 0;
  bool overflow = false;
  void clear() { count = 0; overflow = false; }
  void push(const ObjectEvent& e) {
    if (count < N) events[count++] = e;
    else overflow = true;
  }
  const ObjectEvent* begin() const { return events.data(); }
  const ObjectEvent* end() const { return events.data() + count; }
  int size() const { return count; }
  const ObjectEvent& operator[](int i) const { return events[i]; }
};
using EventBuffer = EventBufferN<32>;

/// A goal region: an axis-aligned box (world). An object held into it is released there.
struct GoalRegion {
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.cwiseMin(max).array()).all() && (p.array() <= min.cwiseMax(max).array()).all();
  }
};

/// An interactive object with its behaviour flag B and grab distance.
struct SceneObject {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double grab_distance = 0.15;   ///< m between a hand and the object that starts following
  double release_spread = 0.12;  ///< m: a two-handed hold ends when the hands move this much further apart
  bool behaviour = true;         ///< B: whether the object follows a hand at all
  int goal = -1;                 ///< goal region index it is released at; -1: any goal
  // state (runtime)
  ObjectState state = ObjectState::Free;
  int hand = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< object - hand (or hand midpoint) at grab
  double spread = 0.0;                                ///< hand distance at a two-handed grab
  bool armed = true;                                  ///< false after a release until the hands move away
};

/// B: the objects and goal regions; update() moves held objects with the hands and reports state
/// changes. Allocation-free per frame.
struct ObjectBehaviours {
  std::vector<SceneObject> objects;
  std::vector<GoalRegion> goals;

  /// Hands in world space; `time` is stamped on the events.
  void update(const Eigen::Vector3d& left_hand, const Eigen::Vector3d& right_hand, double time, EventBuffer& events) {
    const Eigen::Vector3d hands[2] = {left_hand, right_hand};
    const Eigen::Vector3d mid = 0.5 * (left_hand + right_hand);
    const double spread_now = (left_hand - right_hand).norm();
    for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
      SceneObject& o = objects[i];
      const double dl = (hands[0] - o.position).norm(), dr = (hands[1] - o.position).norm();
      switch (o.state) {
        case ObjectState::Free: {
          if (!o.armed) {
            if (dl > 1.5 * o.grab_distance && dr > 1.5 * o.grab_distance) o.armed = true;
            break;
          }
          if (!o.behaviour) break;
          const bool l = dl <= o.grab_distance, r = dr <= o.grab_distance;
          if (!l && !r) break;
          o.hand = (l && r) ? kBothHands : (l ? kLeftHandSide : kRightHandSide);
          const Eigen::Vector3d anchor = o.hand == kBothHands ? mid : hands[o.hand];
          o.offset = o.position - anchor;
          o.spread = spread_now;
          o.state = ObjectState::Held;
          events.push({ObjectEventType::Grabbed, i, o.hand, -1, time});
          break;
        }
        case ObjectState::Held: {
          // A second hand arriving makes it a two-handed hold.
          if (o.hand != kBothHands && (o.hand == kLeftHandSide ? dr : dl) <= o.grab_distance) {
            o.hand = kBothHands;
            o.offset = o.position - mid;
            o.spread = spread_now;
          }
          const Eigen::Vector3d anchor = o.hand == kBothHands ? mid : hands[o.hand];
          o.position = anchor + o.offset;
          int goal = -1;
          for (int g = 0; g < static_cast<int>(goals.size()); ++g)
            if ((o.goal < 0 || o.goal == g) && goals[g].contains(o.position)) { goal = g; break; }
          const bool apart = o.hand == kBothHands && spread_now > o.spread + o.release_spread;
          if (goal >= 0 || apart || !o.behaviour) {
            events.push({ObjectEventType::Released, i, o.hand, goal, time});
            if (goal >= 0) {
              o.state = ObjectState::Placed;
              events.push({ObjectEventType::Placed, i, o.hand, goal, time});
            } else {
              o.state = ObjectState::Free;
              o.armed = false;
            }
          }
          break;
        }
        case ObjectState::Placed: break;
      }
    }
  }
};

}  // namespace puppetry
