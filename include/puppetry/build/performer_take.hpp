// puppetry — a PerformerTake from any skeleton source and its timed labels (offline; DESIGN.md
// "Real trackers", paper Sect. 6.2.2 personalization): the source's frames as the runtime sees
// them (15 tracker joints, one body, 30 Hz, resets after gaps), the person calibrated on the
// first fully tracked frames (a neutral stance), every MC stretch of a model motion an example.
#pragma once

#include <puppetry/build/puppet_sources.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace puppetry {

/// A labelled stretch of a performance (a row of performer.tsv: t0, t1, mode, motion, user_parts).
struct TimedLabel {
  double t0 = 0, t1 = 0;  ///< seconds
  std::string mode;       ///< "DM" / "MC" / "HC"
  std::string motion;     ///< "-" in DM
  std::string user_parts; ///< comma-separated body parts the performer drives ("-": none)
  std::string note;
};

/// Every frame of any skeleton source as the runtime sees it: mapped onto the 15 tracker joints,
/// one body followed, resampled to 30 Hz (reset[k] = 1: frame k starts a stretch after a
/// tracking gap); non-finite joints zeroed and untracked.
template <class Source>
void read_tracker_frames(Source& src, std::vector<TrackerFrame>& frames, std::vector<std::uint8_t>& reset) {
  MappedSource<Source> mapped(src);
  FollowedBody<MappedSource<Source>> one(mapped);
  NormalisedSource<FollowedBody<MappedSource<Source>>> in(one);
  TrackerFrame f;
  while (in.next(f)) {
    for (int j = 0; j < f.joint_count; ++j)
      if (!f.position[j].allFinite()) {
        f.position[j].setZero();
        f.confidence[j] = 0.0f;
      }
    frames.push_back(f);
    reset.push_back(in.window_reset() ? 1 : 0);
  }
}

/// A performer mimicking model motions in place (a teach / mimicry take) with its labels: the
/// take is calibrated on its first 15 fully tracked frames (which must be a neutral stance); every
/// MC stretch of a motion in `motions`, `margin` seconds trimmed at both ends, is an example of
/// at least 20 frames, subject `person`. Throws puppetry::Error naming `name`.
template <class Source>
PerformerTake labelled_take(Source& src, const std::string& name, const std::vector<TimedLabel>& labels,
                            const std::vector<std::string>& motions, double margin = 0.4,
                            const std::string& person = "performer-examples") {
  PerformerTake t;
  t.name = name;
  t.person = person;
  read_tracker_frames(src, t.frames, t.reset);
  for (const auto& f : t.frames)
    if (f.all_tracked() && t.stance.size() < 15) t.stance.push_back(f);
  if (t.stance.size() < 15) throw Error(name + ": fewer than 15 fully tracked frames to calibrate on");
  t.segment.assign(t.frames.size(), -1);
  t.min_frames = 20;
  std::string stem = name.substr(0, name.rfind('.'));
  for (const auto& l : labels) {
    if (l.mode != "MC" || std::find(motions.begin(), motions.end(), l.motion) == motions.end()) continue;
    const int s = static_cast<int>(t.segments.size());
    t.segments.push_back({l.motion, stem + "@" + std::to_string(l.t0)});
    for (std::size_t k = 0; k < t.frames.size(); ++k)
      if (t.frames[k].time >= l.t0 + margin && t.frames[k].time <= l.t1 - margin) t.segment[k] = s;
  }
  if (t.segments.empty()) throw Error(name + ": no MC stretch of a motion of the model to learn from");
  return t;
}

}  // namespace puppetry
