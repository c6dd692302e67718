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

/// The recognised intention.
///
/// Index spaces (docs/embedding.md "Index spaces"):
/// - `motion` indexes the motions of the model / MotionLibrary (the same list: build_puppet
///   checks the names); -1 in DM.
/// - `clip` / `clip_time` are a *library* clip (MotionLibrary::clips) of `motion` and a time in
///   it, or -1: what ClipPlayer::request plays (it rejects a clip that is not of the motion).
/// - `db_clip` / `db_clip_time` are the recogniser's own match in its training database
///   (MotionDatabase::clips), which is not the library's list; LibraryClipMap maps them onto
///   `clip` / `clip_time` (PuppetRecogniser does it per frame).
/// - `combination` is a CombinationTable index (recognition/paper/combination_table.hpp: 0 = the
///   empty set, DM, also the default value) for the paper recogniser; -1 when the recogniser has
///   no table (the default recogniser decides the body parts per part: PuppetRecogniser writes
///   -1 in every frame). Never anything else.
struct Intention {
  Mode mode = Mode::DM;
  int motion = -1;          ///< motion index (model / library), -1 in DM
  int combination = 0;      ///< CombinationTable index (paper recogniser), -1: no table
  JointMask g_mc = 0;       ///< joints the clip explains
  JointMask g_u = 0;        ///< joints the performer drives
  BodyPartMask user_parts = kAllBodyParts;
  int clip = -1;            ///< library clip of `motion` to play (motion matching), -1: the player chooses
  double clip_time = 0.0;   ///< time in that library clip (s)
  int db_clip = -1;         ///< the recogniser's best match: a clip of its training database, -1: none
  double db_clip_time = 0.0;///< time in that database clip of the matched window's last frame (s)
  double distance = 0.0;    ///< distance of the chosen entry (search-specific units)
};

}  // namespace puppetry
