// puppetry — LibraryClipMap: from the recogniser's database clips to the motion library's clips
// (motion matching, paper Sect. 4.4: the matched window names a database clip and a time in it;
// the character plays library clips, cut from the labelled segments of those database clips).
// Built offline by build_puppet; map() is per frame and allocation-free.
#pragma once

#include <puppetry/core/intention.hpp>

#include <vector>

namespace puppetry {

/// One library clip cut from a labelled segment of a database clip.
struct LibraryPiece {
  int db_clip = 0;          ///< MotionDatabase::clips index
  double t0 = 0, t1 = 0;    ///< the segment, seconds in the database clip
  int motion = 0;           ///< motion index (model = library)
  int library_clip = 0;     ///< MotionLibrary::clips index
};

/// The pieces of a library, in library clip order.
struct LibraryClipMap {
  std::vector<LibraryPiece> pieces;

  /// Sets in.clip / in.clip_time from in.db_clip / in.db_clip_time: the library piece of
  /// in.motion holding that database time, else -1 (the player chooses the motion's clip).
  void map(Intention& in) const {
    in.clip = -1;
    in.clip_time = 0.0;
    if (in.db_clip < 0 || in.motion < 0) return;
    for (const LibraryPiece& p : pieces)
      if (p.db_clip == in.db_clip && p.motion == in.motion && in.db_clip_time >= p.t0 && in.db_clip_time <= p.t1) {
        in.clip = p.library_clip;
        in.clip_time = in.db_clip_time - p.t0;
        return;
      }
  }
};

}  // namespace puppetry
