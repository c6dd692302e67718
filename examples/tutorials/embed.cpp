// puppetry tutorial — embedding a character in an engine (docs/embedding.md; the README's snippet):
// build the model once from the shipped demo material (clips + a mimicry take), then drive the
// character frame by frame from the demo performer and score its decisions against the script.
// Usage: puppetry-embed [data/demo]
#include <adapters/asf/clip_index.hpp>             // clip index -> labelled clips
#include <adapters/recording/performer_labels.hpp> // performer.tsv labels
#include <adapters/recording/recording.hpp>        // tracker recordings
#include <puppetry/build/build_puppet.hpp>         // offline: clips + takes -> model
#include <puppetry/character.hpp>                  // runtime: the Character facade
#include <cstdio>

int main(int argc, char** argv) try {
  using namespace puppetry;
  const std::string demo = argc > 1 ? argv[1] : "data/demo";
  // Offline, once: motion library, recogniser and index maps in one call (save it: docs/embedding.md).
  PuppetSources sources;
  sources.clips = asf::read_labelled_clips(demo + "/INDEX.tsv");
  FrameSequence take = recording::read_recording(demo + "/mimicry.jsonl").sequence();
  sources.takes.push_back(labelled_take(take, "mimicry", recording::read_performer_labels(demo + "/mimicry.tsv"), puppet_motions()));
  const std::shared_ptr<const PuppetModel> model = build_puppet(sources, PuppetConfig{});
  // Runtime: one Character per character; update() per tracker frame allocates nothing.
  Character character(model);
  FrameSequence live = recording::read_recording(demo + "/performer.jsonl").sequence();
  std::vector<TrackerFrame> frames;  std::vector<std::uint8_t> gap;  // the engine's tracker stand-in; gap[k]: after a gap
  read_tracker_frames(live, frames, gap);
  const auto script = recording::read_performer_labels(demo + "/performer.tsv");
  int agree = 0, scored = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (gap[k] && k > 0) character.reset_tracking();
    const CharacterState& s = character.update(frames[k], k ? frames[k].time - frames[k - 1].time : 1.0 / 30);  // s.pose: the rig's pose
    const Mode mode = s.calibrated ? s.intention.mode : Mode::DM;
    const std::string& motion = character.motion_name(mode == Mode::DM ? -1 : s.intention.motion);
    for (const auto& l : script)
      if (frames[k].time >= l.t0 && frames[k].time < l.t1) {
        ++scored;
        agree += l.mode == mode_name(mode) && (l.mode == "DM" || l.motion == motion);
        break;
      }
  }
  std::printf("agreement with %s/performer.tsv: %.1f %% of %d frames\n", demo.c_str(), 100.0 * agree / scored, scored);
} catch (const std::exception& e) {
  std::fprintf(stderr, "puppetry-embed: %s\n", e.what());
  return 1;
}
