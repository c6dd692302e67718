// puppetry — Intention: what the search decided for this frame (paper Sect. 4.4, Eq. 5):
// the controller mode (DM / MC / HC), the motion, and the joint groups g_MC and g_U.
#pragma once

#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <cstdint>

namespace puppetry {

/// Controller mode (paper Sect. 3): direct manipulation, motion controller, hybrid.
enum class Mode : std::uint8_t { DM = 0, MC = 1, HC = 2 };

inline const char* mode_name(Mode m) {
  switch (m) {
    case Mode::DM: return "DM";
    case Mode::MC: return "MC";
    case Mode::HC: return "HC";
  }
  return "?";
}

/// The recognised intention. `combination` indexes the CombinationTable (0 = the empty set, DM);
/// `g_mc` / `g_u` are masks over the recogniser's joints (TrackerJoints by default); `user_parts`
/// are the body parts the performer drives (g_U expanded to parts; all parts in DM).
struct Intention {
  Mode mode = Mode::DM;
  int motion = -1;          ///< motion index in the database, -1 in DM
  int combination = 0;      ///< CombinationTable index
  JointMask g_mc = 0;       ///< joints the clip explains
  JointMask g_u = 0;        ///< joints the performer drives
  BodyPartMask user_parts = kAllBodyParts;
  int clip = -1;            ///< database clip of the best match, when the search knows it
  double clip_time = 0.0;   ///< time in that clip of the matched window's last frame (motion matching)
  double distance = 0.0;    ///< distance of the chosen entry (search-specific units)
};

}  // namespace puppetry
