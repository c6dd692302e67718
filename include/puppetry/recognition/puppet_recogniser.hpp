// puppetry — PuppetRecogniser: the default recogniser (recogniser.hpp) as the Controller's
// recogniser over a built model (build/build_puppet.hpp): the database match mapped onto the
// motion library (LibraryClipMap), so Intention::clip is always a library clip of
// Intention::motion, and Intention::combination = -1 (the default recogniser has no
// CombinationTable). Per frame: allocation-free (DESIGN.md item 6; paper Sect. 4.4).
#pragma once

#include <puppetry/recognition/library_clip_map.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <memory>
#include <utility>

namespace puppetry {

class PuppetRecogniser {
 public:
  PuppetRecogniser(std::shared_ptr<const RecogniserModel> model, std::shared_ptr<const LibraryClipMap> clips)
      : rec_(std::move(model)), clips_(std::move(clips)) {
    if (!clips_) throw Error("PuppetRecogniser: no library clip map");
  }

  /// One frame (the performer in calibrated character space, as the Controller pushes it).
  const Intention& push(const TrackerFrame& f) {
    out_ = rec_.push(f);
    // The recogniser's database match: db_clip, or (recogniser.hpp still writing the database
    // index into `clip`) clip. Either way it is database space here and mapped below.
    if (out_.db_clip < 0 && out_.clip >= 0) {
      out_.db_clip = out_.clip;
      out_.db_clip_time = out_.clip_time;
    }
    if (out_.mode == Mode::DM) out_.db_clip = -1;
    clips_->map(out_);
    out_.combination = -1;
    return out_;
  }

  /// Forgets the window (after a tracking gap or a change of performer).
  void reset() { rec_.reset(); }

  const Recogniser<>& recogniser() const { return rec_; }
  int window_frames() const { return rec_.window_frames(); }

 private:
  Recogniser<> rec_;
  std::shared_ptr<const LibraryClipMap> clips_;
  Intention out_;
};

}  // namespace puppetry
