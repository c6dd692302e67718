// puppetry — build_puppet: the one offline builder (paper Fig. 2 pre-processing, Sects. 4.1-4.3,
// 6.2.2): labelled clips + performer takes + one PuppetConfig -> the motion database (recogniser
// training windows), the motion library the character plays (the labelled segments), the map
// between their clip lists, and the trained recogniser, checked against each other by motion name.
// Returns an immutable PuppetModel. Errors (puppetry::Error) name the clip, take or motion.
#pragma once

#include <puppetry/build/puppet_config.hpp>
#include <puppetry/build/puppet_model.hpp>
#include <puppetry/build/puppet_sources.hpp>
#include <puppetry/control/retarget.hpp>
#include <puppetry/detail/header_only.hpp>
#include <puppetry/recognition/performer_examples.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace puppetry {

/// Tracker frames in the recogniser's runtime space: the Controller pushes the performer in
/// calibrated character space (Retargeter::point), so examples go through a Retargeter of the
/// character calibrated on `stance` (frames of that person standing). Offline.
PreparedFrames performer_to_recogniser_space(const Skeleton& character, const RetargetOptions& options,
                                             const std::vector<TrackerFrame>& stance, const std::vector<TrackerFrame>& frames,
                                             const std::vector<std::uint8_t>& reset);

/// Builds the character's model in one call (offline). The first clip's skeleton is the
/// character; clips on another topology train the recogniser but are not played. Performer takes
/// enter the training set in the recogniser's runtime space. The recogniser's window is the
/// config's (RecogniserConfig::window_ms, or paper_window_ms). Motion names: the model's are
/// config.motions; the library holds the same list in the same order (checked); the paper
/// labels' motions are mapped onto the library by name.
std::shared_ptr<const PuppetModel> build_puppet(const PuppetSources& src, const PuppetConfig& config);

}  // namespace puppetry

// The definitions (offline; compiled once in src/offline/build_puppet.cpp when puppetry::offline is linked).
#if PUPPETRY_DEFINE(BUILD_PUPPET)
#include <puppetry/build/puppet_model.hpp>
#include <puppetry/build/puppet_sources.hpp>
#include <puppetry/control/retarget.hpp>
#include <puppetry/input/tracker_model.hpp>
#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/paper/paper_recogniser.hpp>
#include <puppetry/recognition/performer_examples.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <algorithm>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

namespace puppetry {

PUPPETRY_FUNC PreparedFrames performer_to_recogniser_space(const Skeleton& character, const RetargetOptions& options,
                                                   const std::vector<TrackerFrame>& stance, const std::vector<TrackerFrame>& frames,
                                                   const std::vector<std::uint8_t>& reset) {
  Retargeter rt(character, cmu_retarget_rig(character), options);
  rt.calibrate(stance.data(), static_cast<int>(stance.size()));
  PreparedFrames out;
  out.frames = frames;
  out.reset = reset;
  out.reset.resize(frames.size(), 0);
  out.source_time.resize(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    rt.update(frames[k]);
    TrackerFrame& f = out.frames[k];
    f.joint_count = kTrackerJointCount;
    out.source_time[k] = f.time;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      f.position[j] = rt.point(j);
      f.confidence[j] = rt.joint_tracked(j) ? 1.0f : 0.0f;
    }
  }
  return out;
}

namespace detail {

inline int motion_of(const std::vector<std::string>& motions, const std::string& n) {
  for (std::size_t i = 0; i < motions.size(); ++i)
    if (motions[i] == n) return static_cast<int>(i);
  return -1;
}

// The paper's training windows: every `stride`-th end frame of every database clip whose first
// and last frames carry one label, grouped by the labels' motions. Offline.
inline std::vector<std::vector<FeatureWindow>> paper_windows(const MotionDatabase<HeadingFeatures>& db, const MotionLabels& labels,
                                                             int W, int stride, const std::string& sources) {
  std::vector<std::vector<FeatureWindow>> windows(static_cast<std::size_t>(labels.size()));
  std::vector<int> lab_of_db(db.motions.size(), -1);
  for (int i = 0; i < labels.size(); ++i) {
    const int m = db.motion_index(labels.motions[static_cast<std::size_t>(i)].name);
    if (m >= 0) lab_of_db[static_cast<std::size_t>(m)] = i;
  }
  for (const auto& c : db.clips)
    for (int e = W - 1; e < static_cast<int>(c.frames.size()); e += stride) {
      const int l = c.source_label[static_cast<std::size_t>(db.source_frame(c, e - W + 1))];
      if (l < 0 || l != c.source_label[static_cast<std::size_t>(db.source_frame(c, e))]) continue;
      const int li = lab_of_db[static_cast<std::size_t>(l)];
      if (li < 0) continue;
      FeatureWindow w(W);
      for (int k = e - W + 1; k <= e; ++k) w.push(c.frames[static_cast<std::size_t>(k)]);
      windows[static_cast<std::size_t>(li)].push_back(w);
    }
  for (int i = 0; i < labels.size(); ++i)
    if (windows[static_cast<std::size_t>(i)].empty())
      throw Error(labels.source + ": motion '" + labels.motions[static_cast<std::size_t>(i)].name + "' has no training window in " +
                  sources);
  return windows;
}

}  // namespace detail

PUPPETRY_FUNC std::shared_ptr<const PuppetModel> build_puppet(const PuppetSources& src, const PuppetConfig& config) {
  const std::string what = src.name.empty() ? std::string("build_puppet") : src.name;
  if (config.motions.empty()) throw Error(what + ": PuppetConfig has no motions");
  for (std::size_t i = 0; i < config.motions.size(); ++i)
    for (std::size_t j = i + 1; j < config.motions.size(); ++j)
      if (config.motions[i] == config.motions[j]) throw Error(what + ": motion '" + config.motions[i] + "' is listed twice");
  if (src.clips.empty()) throw Error(what + ": no clips");
  const std::vector<std::string>& motions = config.motions;
  // training in tracker space (PuppetConfig::tracker_space): a clip database and a tracker, no examples
  const bool tracker_space = config.method == PuppetMethod::Default && config.tracker_space.enabled(!src.takes.empty());
  const RecogniserConfig cfg = config.recogniser                       ? *config.recogniser
                               : tracker_space && src.takes.empty() ? performer_recogniser_config()
                                                                    : config.recogniser_for(!src.takes.empty());
  cfg.validate();

  auto model = std::make_shared<PuppetModel>();
  PuppetModel& M = *model;
  M.motions = motions;
  M.method = config.method;
  M.rate = config.rate;
  M.retarget = config.retarget;
  M.character = src.clips.front().clip.skeleton;
  M.character_name = src.clips.front().skeleton_name;

  // The database (every clip) and the library (the labelled segments of the model's motions,
  // on the character's topology, at least min_piece_seconds long).
  MotionDatabase<HeadingFeatures> db(motions, HeadingFeatures(cfg.parts, config.rate), config.rate);
  std::vector<std::vector<Clip>> per_motion(motions.size());
  std::vector<std::vector<LibraryPiece>> per_motion_pieces(motions.size());
  for (std::size_t k = 0; k < src.clips.size(); ++k) {
    const LabelledClip& lc = src.clips[k];
    const Clip& c = lc.clip;
    db.add_clip(c, lc.subject, lc.row_class, lc.segments);
    std::vector<LabelSegment> cut = lc.segments;
    if (cut.empty()) cut.push_back({lc.row_class, 1, c.frame_count()});
    for (const auto& s : cut) {
      const std::string cls = s.cls == "jump" ? lc.row_class : s.cls;
      const int m = detail::motion_of(motions, cls);
      if (m < 0 || s.last - s.first < static_cast<int>(config.min_piece_seconds * c.fps)) continue;
      if (c.skeleton.size() != M.character.size()) continue;
      Clip sub;
      sub.name = c.name + ":" + cls;
      sub.skeleton = c.skeleton;
      sub.fps = c.fps;
      sub.frames.assign(c.frames.begin() + (s.first - 1), c.frames.begin() + s.last);
      per_motion[static_cast<std::size_t>(m)].push_back(std::move(sub));
      per_motion_pieces[static_cast<std::size_t>(m)].push_back(
          {static_cast<int>(k), (s.first - 1) / c.fps, (s.last - 1) / c.fps, m, 0});
    }
  }
  auto map = std::make_shared<LibraryClipMap>();
  int lib_clip = 0;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    for (auto& p : per_motion_pieces[i]) {
      p.library_clip = lib_clip++;
      map->pieces.push_back(p);
    }
    M.library.add_motion(motions[i], std::move(per_motion[i]));
  }
  if (M.library.clips.empty()) throw Error(what + ": no labelled segment of the model's motions to play");
  if (M.library.motions.size() != motions.size()) throw Error(what + ": the library's motions are not the model's");
  for (std::size_t i = 0; i < motions.size(); ++i)
    if (M.library.motions[i].name != motions[i])
      throw Error(what + ": library motion " + std::to_string(i) + " is '" + M.library.motions[i].name + "', the model's '" +
                  motions[i] + "'");
  M.clip_map = map;

  // Performer takes, in the recogniser's runtime space.
  std::vector<std::uint8_t> performer_clip;
  std::vector<std::uint8_t> example_clip;  // every take's clips (the step floors: performer_step_floors)
  for (const PerformerTake& t : src.takes) {
    TakeReport r;
    r.name = t.name;
    r.person = t.person;
    if (t.segment.size() != t.frames.size())
      throw Error(t.name + ": " + std::to_string(t.segment.size()) + " frame labels for " + std::to_string(t.frames.size()) + " frames");
    PreparedFrames space;
    try {
      if (t.stance.empty()) throw Error(t.name + ": no stance frames to calibrate on");
      space = performer_to_recogniser_space(M.character, config.retarget, t.stance, t.frames, t.reset);
    } catch (const Error& e) {
      if (t.required) throw;
      r.note = e.what();
      M.report.takes.push_back(std::move(r));
      continue;
    }
    std::vector<int> added;
    for (std::size_t i = 0; i < t.segments.size(); ++i) {
      const int m = db.motion_index(t.segments[i].motion);
      if (m < 0) throw Error(t.name + ": examples of '" + t.segments[i].motion + "', which is not a motion of the model");
      std::vector<std::uint8_t> sel(space.size());
      for (std::size_t k = 0; k < space.size(); ++k) sel[k] = t.segment[k] == static_cast<int>(i);
      auto c = add_performer_frames(db, t.segments[i].name, t.person, m, space, &sel, false, t.min_frames);
      added.insert(added.end(), c.begin(), c.end());
    }
    performer_clip.resize(db.clips.size(), 0);
    example_clip.resize(db.clips.size(), 0);
    for (int k : added) {
      example_clip[static_cast<std::size_t>(k)] = 1;
      const DatabaseClip& clip = db.clips[static_cast<std::size_t>(k)];
      if (t.calibrate_thresholds) performer_clip[static_cast<std::size_t>(k)] = 1;
      ++r.clips;
      r.frames += static_cast<long>(clip.frames.size());
      r.frames_per_motion[motions[static_cast<std::size_t>(clip.motion)]] += static_cast<long>(clip.frames.size());
    }
    if (r.clips == 0 && t.required)
      throw Error(t.name + ": no example of a motion of the model (runs of at least " + std::to_string(t.min_frames) + " frames)");
    M.report.takes.push_back(std::move(r));
  }
  performer_clip.resize(db.clips.size(), 0);
  if (db.motion_index("idle") >= 0) {
    try {
      M.idle_proportions = database_idle_proportions(db);
    } catch (const Error&) {
      M.idle_proportions = BodyProportions();  // no idle frame: standing calibration unavailable
    }
  }
  std::vector<int> clip_group;  // tracker copies: the clip copied (threshold calibration of a one-actor database)
  if (tracker_space) {
    // simulated tracker copies of every database clip, as performer clips: the thresholds below
    // are recalibrated on them (docs/tracker-model.md)
    const TrackerSpaceOptions& ts = config.tracker_space;
    TrackerModel tm = ts.model;
    if (ts.tracker_standing.valid() && M.idle_proportions.valid() && ts.tracker_standing.height > 0)
      tm.joint_definitions = tracker_joint_definitions(
          M.idle_proportions, scaled_proportions(ts.tracker_standing, M.idle_proportions.height / ts.tracker_standing.height));
    std::vector<int> source;
    const std::vector<int> copies = add_tracker_copies(db, tm, ts.copies, {}, &source);
    performer_clip.resize(db.clips.size(), 0);
    clip_group.resize(db.clips.size());
    std::iota(clip_group.begin(), clip_group.end(), 0);
    for (std::size_t k = 0; k < copies.size(); ++k) {
      performer_clip[static_cast<std::size_t>(copies[k])] = 1;
      clip_group[static_cast<std::size_t>(copies[k])] = source[k];  // a one-actor database: calibrated across the clips copied
    }
  }

  // The recogniser, its window from the config.
  if (config.method == PuppetMethod::Default) {
    db.build_windows(FeatureWindow::frames_for(cfg.window_ms, db.rate));
    std::vector<int> train;
    for (int w = 0; w < static_cast<int>(db.windows.size()); ++w)
      if (db.windows[static_cast<std::size_t>(w)].label >= 0) train.push_back(w);
    auto rm = std::make_shared<RecogniserModel>(train_recogniser(db, train, cfg));
    performer_step_floors(*rm, db, example_clip);
    if (std::find(performer_clip.begin(), performer_clip.end(), 1) != performer_clip.end()) {
      if (tracker_space)
        calibrate_performer_thresholds(*rm, db, performer_clip, config.tracker_space.percentile, config.tracker_space.slack, 2000, -1.0,
                                       &clip_group);
      else calibrate_performer_thresholds(*rm, db, performer_clip);
    }
    M.recogniser_model = rm;
  } else {
    const MotionLabels& labels = config.labels;
    labels.validate();
    M.labels = labels;
    M.paper_options.gate = config.paper_gate;
    M.paper_window_frames = FeatureWindow::frames_for(config.paper_window_ms, db.rate);
    if (config.paper_stride < 1) throw Error(what + ": PuppetConfig::paper_stride must be >= 1");
    const auto windows = detail::paper_windows(db, labels, M.paper_window_frames, config.paper_stride, what);
    M.paper_training = PaperRecogniser<float>::features_of(PaperFeatures<float>(), windows, labels.motions);
    M.paper_to_library.assign(static_cast<std::size_t>(labels.size()), -1);
    for (int i = 0; i < labels.size(); ++i)
      M.paper_to_library[static_cast<std::size_t>(i)] = M.library.motion_index(labels.motions[static_cast<std::size_t>(i)].name);
    (void)M.paper_recogniser();  // the labels / features / thresholds check, once, here
  }
  M.report.database_clips = static_cast<int>(db.clips.size());
  M.report.windows = static_cast<int>(db.windows.size());
  M.report.library_clips = static_cast<int>(M.library.clips.size());
  return model;
}

}  // namespace puppetry
#endif  // PUPPETRY_DEFINE(BUILD_PUPPET)
