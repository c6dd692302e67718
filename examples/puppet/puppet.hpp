// puppetry-puppet glue — the whole runtime of the paper (Sect. 3-5, Fig. 2) over files: a clip
// index becomes the motion database (recogniser training windows) and the character's motion
// library, a performer (recording, Kinect dataset file, simulated CMU clip or a live sensor)
// streams through the recogniser and the Controller, and what the character did is written out
// as timeline.json, character.bvh and the viewer page. Reusable pieces, so puppet.cpp stays short.
#pragma once

#include "figures.hpp"
#include "viewer_html.hpp"

#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>
#include <adapters/bvh/bvh.hpp>
#include <adapters/datasets/datasets.hpp>
#include <adapters/performer/mimicry_examples.hpp>
#include <adapters/performer/teach_recording.hpp>
#include <adapters/recording/recording.hpp>

#include <puppetry/control/controller.hpp>
#include <puppetry/input/performer_simulator.hpp>
#include <puppetry/input/performer_space.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_normaliser.hpp>
#include <puppetry/io/labels_json.hpp>
#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/paper/paper_recogniser.hpp>
#include <puppetry/recognition/performer_examples.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace puppetry {
namespace puppet {

namespace fs = std::filesystem;

/// The paper's nine motions (Sect. 6.1): the order of database, library and labels.
inline std::vector<std::string> motion_names() {
  return {"idle", "walk_forward", "walk_right", "walk_left", "run_forward", "run_right", "run_left", "jump_low", "jump_high"};
}

// ------------------------------------------------------------------------------------------------
// Performers
// ------------------------------------------------------------------------------------------------

/// A whole performance as 15-joint tracker frames at a fixed rate (reset = a new stretch after a
/// tracking gap), with its name and the ground truth beside it, if any.
struct Performance {
  std::string name;
  double rate = 30.0;
  std::vector<TrackerFrame> frames;
  std::vector<std::uint8_t> reset;
  std::string truth_path;  ///< performer.tsv-style ground truth ("" when none)
};

/// Maps any skeleton source onto the 15 tracker joints, follows one body and resamples to 30 Hz.
template <class Source>
inline void drain(Source& src, Performance& p) {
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
    p.frames.push_back(f);
    p.reset.push_back(in.window_reset() ? 1 : 0);
  }
  p.rate = 30.0;
}

// ------------------------------------------------------------------------------------------------
// Offline: the database
// ------------------------------------------------------------------------------------------------

/// A library clip cut from a labelled segment of a database clip (for motion matching: the
/// recogniser names a database clip and a time in it, the player needs a library clip).
struct Piece {
  int db_clip = 0;
  double t0 = 0, t1 = 0;  ///< seconds in the database clip
  int motion = 0;
  int library_clip = 0;
};

/// Everything built offline from a clip index.
struct Database {
  std::string index_path;
  std::vector<asf::IndexRow> rows;
  std::vector<Clip> clips;  ///< one per row, as loaded
  MotionDatabase<HeadingFeatures> db{motion_names(), HeadingFeatures(1)};
  MotionLibrary library;    ///< labelled segments, per motion (the character plays these)
  std::vector<Piece> pieces;
  Skeleton character;       ///< the first row's skeleton
  std::string character_name;
  std::vector<std::uint8_t> performer_clip;  ///< per clip of db: from a MIMICRY index (thresholds recalibrated on them)
};

/// The Retargeter options of the puppet's Controller (Puppet::options()): every joint with a
/// non-zero confidence counts as tracked.
inline RetargetOptions puppet_retarget_options() {
  RetargetOptions o;
  o.min_confidence = 0.001f;
  return o;
}

/// The recogniser configuration of the puppet: the library's defaults; with performer-space
/// examples in the training set performer_recogniser_config() (whole-window part rule, root
/// travel block), and as the per-part thresholds are calibrated across "subjects" that include
/// the in-place examples (wide), DM is decided when 3 of the 6 body parts are out (instead of 4)
/// and the per-joint speed block weighs 0.5 (instead of 2): measured on the shipped demo
/// performer, agreement with performer.tsv 60 % -> 71 %, the DM segment 0 % -> 93 %.
inline RecogniserConfig puppet_config(bool with_examples) {
  RecogniserConfig c;
  if (with_examples) {
    c = performer_recogniser_config();  // whole-window part rule, root travel block on
    c.dm_out_parts = 3;
    c.speed_weight = 0.5;
  }
  return c;
}

/// Loads the index and its clips, cuts the labelled segments into the motion library and
/// builds the recogniser's windows. Throws puppetry::Error naming the index / clip. Offline.
inline std::unique_ptr<Database> load_database(const std::string& index_path, const RecogniserConfig& cfg,
                                               bool progress = false) {
  auto d = std::make_unique<Database>();
  d->index_path = index_path;
  if (!fs::exists(index_path)) throw Error(index_path + ": clip index not found");
  d->db = MotionDatabase<HeadingFeatures>(motion_names(), HeadingFeatures(cfg.parts, 30.0), 30.0);
  const std::vector<std::string> motions = motion_names();
  std::vector<std::vector<Clip>> per_motion(motions.size());
  std::vector<std::vector<Piece>> per_motion_pieces(motions.size());
  d->rows = asf::add_indexed_clips(d->db, index_path, progress, [&](const asf::IndexRow& r, Clip& c) {
    const std::size_t k = d->clips.size();
    if (k == 0) {
      d->character = c.skeleton;
      d->character_name = fs::path(r.asf_path).filename().string();
    }
    std::vector<asf::Segment> cut = r.segments;
    if (cut.empty()) cut.push_back({r.cls, 1, c.frame_count()});
    for (const auto& s : cut) {
      const std::string cls = s.cls == "jump" ? r.cls : s.cls;
      int m = -1;
      for (std::size_t i = 0; i < motions.size(); ++i)
        if (motions[i] == cls) m = static_cast<int>(i);
      if (m < 0 || s.last - s.first < static_cast<int>(0.25 * c.fps)) continue;  // other, or too short to play
      if (c.skeleton.size() != d->character.size()) continue;                     // not playable on the character
      Clip sub;
      sub.name = c.name + ":" + cls;
      sub.skeleton = c.skeleton;
      sub.fps = c.fps;
      sub.frames.assign(c.frames.begin() + (s.first - 1), c.frames.begin() + s.last);
      per_motion[static_cast<std::size_t>(m)].push_back(std::move(sub));
      per_motion_pieces[static_cast<std::size_t>(m)].push_back({static_cast<int>(k), (s.first - 1) / c.fps, (s.last - 1) / c.fps, m, 0});
    }
    d->clips.push_back(std::move(c));
  });
  if (d->rows.empty()) throw Error(index_path + ": no clips");
  int lib_clip = 0;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    for (auto& p : per_motion_pieces[i]) {
      p.library_clip = lib_clip++;
      d->pieces.push_back(p);
    }
    d->library.add_motion(motions[i], std::move(per_motion[i]));
  }
  if (d->library.clips.empty()) throw Error(index_path + ": no labelled segment of the nine motions to play");
  return d;
}

/// Performer-space training examples (DESIGN.md "Real trackers"; paper Sect. 6.2.2
/// "personalization"): a recording of a performer mimicking database motions in front of the
/// tracker, with a performer.tsv-style truth beside it (t0, t1, mode, motion, ...). The take is
/// calibrated as the Controller calibrates its performer (a Retargeter on the first 15 fully
/// tracked frames, which must be a neutral stance), so the windows are in the space the
/// recogniser sees at runtime; every MC segment of a database motion, `margin` seconds trimmed
/// at both ends, becomes a training clip of that motion (subject "performer-examples"). The
/// character still plays the database clips. Returns the number of example clips. Offline.
inline int add_mimicry_examples(Database& d, const std::string& recording_path, const std::string& truth_path,
                                double margin = 0.4) {
  if (!fs::exists(recording_path)) throw Error(recording_path + ": mimicry examples not found");
  if (!fs::exists(truth_path)) throw Error(truth_path + ": labels of the mimicry examples not found");
  const recording::Recording r = recording::read_recording(recording_path);
  Performance p;
  FrameSequence seq = r.sequence();
  drain(seq, p);
  std::vector<TrackerFrame> stance;
  for (const auto& f : p.frames)
    if (f.all_tracked() && stance.size() < 15) stance.push_back(f);
  if (stance.size() < 15) throw Error(recording_path + ": fewer than 15 fully tracked frames to calibrate on");
  Retargeter rt(d.character, cmu_retarget_rig(d.character));
  rt.calibrate(stance.data(), static_cast<int>(stance.size()));
  std::vector<TrackerFrame> space(p.frames.size());
  for (std::size_t k = 0; k < p.frames.size(); ++k) {
    rt.update(p.frames[k]);
    TrackerFrame& f = space[k];
    f.time = p.frames[k].time;
    f.joint_count = kTrackerJointCount;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      f.position[j] = rt.point(j);
      f.confidence[j] = rt.joint_tracked(j) ? 1.0f : 0.0f;
    }
  }
  int added = 0;
  for (const auto& seg : viewer::read_truth(truth_path)) {
    const int m = d.db.motion_index(seg.motion);
    if (seg.mode != "MC" || m < 0) continue;
    std::vector<TrackerFrame> cut;
    for (const auto& f : space)
      if (f.time >= seg.t0 + margin && f.time <= seg.t1 - margin) cut.push_back(f);
    if (cut.size() < 20) continue;
    d.db.add_frames(fs::path(recording_path).stem().string() + "@" + std::to_string(seg.t0), "performer-examples", m,
                    std::move(cut));
    ++added;
  }
  if (added == 0) throw Error(truth_path + ": no MC segment of a database motion to learn from");
  return added;
}

/// Whether `path` is a MIMICRY.tsv-format index (its first line starts "file<TAB>format").
inline bool is_mimicry_index(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  return f && std::getline(f, line) && line.rfind("file\tformat", 0) == 0;
}

/// Prepared 15-joint frames taken into the recogniser's runtime space: the Controller pushes the
/// performer in calibrated character space (Retargeter::point), so examples go through a
/// Retargeter of the character calibrated on `stance` (frames of that person standing). Offline.
inline PreparedFrames to_recogniser_space(const Database& d, const TrackerFrame* stance, int n, const PreparedFrames& in) {
  Retargeter rt(d.character, cmu_retarget_rig(d.character), puppet_retarget_options());
  rt.calibrate(stance, n);
  PreparedFrames out = in;
  for (std::size_t k = 0; k < in.size(); ++k) {
    rt.update(in.frames[k]);
    TrackerFrame& f = out.frames[k];
    f.joint_count = kTrackerJointCount;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      f.position[j] = rt.point(j);
      f.confidence[j] = rt.joint_tracked(j) ? 1.0f : 0.0f;
    }
  }
  return out;
}

/// What an examples option added.
struct ExamplesAdded {
  int clips = 0, persons = 0, skipped_rows = 0;
  long frames = 0;
  std::map<std::string, long> frames_per_class;
  std::vector<std::string> notes;
  std::string text() const {
    std::string t = std::to_string(clips) + " example clips, " + std::to_string(frames) + " frames (";
    bool first = true;
    for (const auto& [c, n] : frames_per_class) {
      t += (first ? "" : ", ") + c + " " + std::to_string(n);
      first = false;
    }
    return t + ")";
  }
};

/// Performer-space examples from a MIMICRY.tsv-format index (the format of
/// ../shared/data/kinect/MIMICRY.tsv: utkinect / msr-action3d recordings, a class per frame
/// range): every person is calibrated on their standing frames (performer::calibration_frames:
/// UTKinect standing between actions, else still frames), every row of a database motion and
/// every UTKinect standing stretch (as idle) enters the training set in the recogniser's runtime
/// space, subject = the person. Rows whose class is other:... are motions outside the database:
/// the puppet trains on database motions only, so they are counted and left out. The clips are
/// marked in d.performer_clip (train_default recalibrates the per-part / DM thresholds on their
/// windows across persons). Errors name the index and line (unknown class, missing file). Offline.
inline ExamplesAdded add_mimicry_index_examples(Database& d, const std::string& tsv) {
  if (!fs::exists(tsv)) throw Error(tsv + ": mimicry index not found");
  datasets::check_mimicry_classes(datasets::read_mimicry(tsv), d.db.motions, tsv);
  const performer::MimicrySet set = performer::load_mimicry(tsv, performer::MimicryOptions{d.db.rate});
  ExamplesAdded a;
  std::map<std::string, std::vector<TrackerFrame>> stance;
  for (const auto& r : set.recordings) {
    if (!stance.count(r.person)) {
      stance[r.person] = performer::calibration_frames(set, r.person);
      ++a.persons;
    }
    const auto& st = stance[r.person];
    PreparedFrames space;
    try {
      space = to_recogniser_space(d, st.data(), static_cast<int>(st.size()), r.frames);
    } catch (const Error& e) {
      a.notes.push_back(r.file + ": left out (" + e.what() + ")");
      continue;
    }
    std::vector<int> rows_here;
    for (int i : r.row)
      if (i >= 0 && std::find(rows_here.begin(), rows_here.end(), i) == rows_here.end()) rows_here.push_back(i);
    std::vector<int> added;
    for (int i : rows_here) {
      const auto& row = set.rows[static_cast<std::size_t>(i)];
      if (!row.in_database()) {
        ++a.skipped_rows;
        continue;
      }
      std::vector<std::uint8_t> sel(space.size());
      for (std::size_t k = 0; k < space.size(); ++k) sel[k] = r.row[k] == i;
      auto c = add_performer_frames(d.db, r.person + ":" + row.cls + ":" + std::to_string(row.line), r.person,
                                    d.db.motion_index(row.cls), space, &sel);
      added.insert(added.end(), c.begin(), c.end());
    }
    auto c = add_performer_frames(d.db, r.person + ":standing", r.person, d.db.motion_index("idle"), space, &r.standing);
    added.insert(added.end(), c.begin(), c.end());
    d.performer_clip.resize(d.db.clips.size(), 0);
    for (int k : added) {
      d.performer_clip[static_cast<std::size_t>(k)] = 1;
      const DatabaseClip& clip = d.db.clips[static_cast<std::size_t>(k)];
      ++a.clips;
      a.frames += static_cast<long>(clip.frames.size());
      a.frames_per_class[d.db.motions[static_cast<std::size_t>(clip.motion)]] += static_cast<long>(clip.frames.size());
    }
  }
  if (a.clips == 0) throw Error(tsv + ": no example of a database motion (rows of the nine motions, UTKinect standing)");
  return a;
}

/// A performance as PreparedFrames (for the performer_examples.hpp helpers).
inline PreparedFrames prepared(const Performance& p) {
  PreparedFrames out;
  out.frames = p.frames;
  out.reset = p.reset;
  for (const auto& f : p.frames) out.source_time.push_back(f.time);
  return out;
}

/// Performer-space examples from a teach recording (`puppetry-puppet --teach CLASS`, or
/// performer::write_teach_recording): the recording's source names the motion
/// ("puppetry-teach:<class>"), which must be one of the database; every frame becomes an
/// example of it in the recogniser's runtime space, the take calibrated on its own mean pose
/// (the mean over its fully tracked frames: for an in-place motion close to the person
/// standing), subject "teach". Offline.
inline ExamplesAdded add_teach_examples(Database& d, const std::string& path) {
  if (!fs::exists(path)) throw Error(path + ": teach recording not found");
  const recording::Recording r = recording::read_recording(path);
  const std::string motion = performer::teach_motion(r.header);
  if (motion.empty())
    throw Error(path + ": not a teach recording (its source is \"" + r.header.source + "\", not \"" +
                performer::kTeachSourcePrefix + "<class>\"; write one with puppetry-puppet --teach CLASS)");
  const int m = d.db.motion_index(motion);
  if (m < 0) throw Error(path + ": teach recording of '" + motion + "', which is not a motion of the database");
  Performance p;
  FrameSequence seq = r.sequence();
  drain(seq, p);
  std::vector<TrackerFrame> stance;
  for (const auto& f : p.frames)
    if (f.all_tracked()) stance.push_back(f);
  if (stance.size() < 15) throw Error(path + ": fewer than 15 fully tracked frames");
  const PreparedFrames space = to_recogniser_space(d, stance.data(), static_cast<int>(stance.size()), prepared(p));
  ExamplesAdded a;
  a.persons = 1;
  for (int k : add_performer_frames(d.db, "teach:" + fs::path(path).filename().string(), "teach", m, space)) {
    ++a.clips;
    a.frames += static_cast<long>(d.db.clips[static_cast<std::size_t>(k)].frames.size());
    a.frames_per_class[motion] += static_cast<long>(d.db.clips[static_cast<std::size_t>(k)].frames.size());
  }
  if (a.clips == 0) throw Error(path + ": no stretch of at least 2 frames");
  return a;
}

/// The frames of a teach take: `seconds` of `frames` (a performance named `name`) from `from`
/// seconds after the first frame. Throws when the stretch holds less than a second (the
/// recogniser's window alone is 0.5 s).
inline std::vector<TrackerFrame> teach_take(const std::vector<TrackerFrame>& frames, const std::string& name, double from,
                                            double seconds) {
  if (frames.empty()) throw Error(name + ": no frames to teach from");
  const double t0 = frames.front().time + from;
  std::vector<TrackerFrame> out;
  for (const auto& f : frames)
    if (f.time >= t0 - 1e-9 && f.time < t0 + seconds - 1e-9) out.push_back(f);
  const double got = out.empty() ? 0.0 : out.back().time - out.front().time + 1.0 / 30.0;
  if (got < 1.0) {
    char b[256];
    std::snprintf(b, sizeof b, ": only %.2f s of frames from %.2f s (the performance is %.2f s long); a teach take needs at least 1 s",
                  got, from, frames.back().time - frames.front().time);
    throw Error(name + b);
  }
  return out;
}

/// What the standing calibration (--calibrate) measured.
struct StandingResult {
  PerformerCalibration calibration;  ///< what is applied (the pose map only with `pose_map`)
  PerformerCalibration measured;     ///< tilt and the standing pose against the database's idle pose
  int frames = 0, still = 0, scored = 0;
  double floor_y = 0;                ///< floor height in the source's frame under the feet (m)
  double performer_height = 0;       ///< head above the feet, levelled (m)
};

/// The standing calibration of the performer (performer_space.hpp calibrate()) over `frames`
/// (the first seconds of the stream, the performer standing still facing the sensor): sensor
/// tilt, floor, body size and the standing pose against the database's idle pose. The frames must
/// be still (performer_examples.hpp still_frames: every joint within 10 cm of its mean over 0.5 s)
/// on at least `min_still` of the frames that have a full 0.5 s around them, and at least 1 s
/// long; otherwise puppetry::Error says what was wrong. `pose_map`: also apply the standing-pose
/// map (off by default: measured to hurt once tracker examples are in training,
/// docs/performer-space.md). Offline.
inline StandingResult standing_calibration(const Database& d, const std::vector<TrackerFrame>& frames, std::vector<std::uint8_t> reset,
                                           double seconds, bool pose_map, double min_still = 0.8) {
  StandingResult r;
  r.frames = static_cast<int>(frames.size());
  const char* hint = " (stand still facing the sensor for the first seconds of the take)";
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.1f s", seconds);
  if (r.frames < 30)
    throw Error("--calibrate: only " + std::to_string(r.frames) + " frames in the first " + secs + " (need at least 1 s at 30 Hz)" + hint);
  PreparedFrames p;
  p.frames = frames;
  p.reset = std::move(reset);
  p.reset.resize(frames.size(), 0);
  p.source_time.resize(frames.size(), 0.0);
  const int W = 15;
  const auto still = still_frames(p, W);
  for (int k = W / 2; k + W / 2 < r.frames; ++k) {
    ++r.scored;
    r.still += still[static_cast<std::size_t>(k)] ? 1 : 0;
  }
  if (r.scored == 0 || r.still < min_still * r.scored)
    throw Error(std::string("--calibrate: the performer is not standing still in the first ") + secs + " (" +
                std::to_string(r.still) + " of " + std::to_string(r.scored) +
                " frames still, every joint within 10 cm over 0.5 s; need " + std::to_string(static_cast<int>(100 * min_still)) +
                " %)" + hint);
  const BodyProportions idle = database_idle_proportions(d.db);
  CalibrationOptions o;
  o.proportions = true;
  r.measured = calibrate(frames.data(), r.frames, &idle, o);
  r.calibration = r.measured;
  if (!pose_map) r.calibration.has_proportions = false;
  Eigen::Vector3d feet = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& f : frames)
    if (f.tracked(kLeftFoot) && f.tracked(kRightFoot)) {
      feet += 0.5 * (f.position[kLeftFoot] + f.position[kRightFoot]);
      ++n;
    }
  r.floor_y = n ? feet.y() / n - o.foot_height : 0.0;
  r.performer_height = r.measured.performer.height;
  if (!(r.performer_height > 0.8 && r.performer_height < 2.5)) {
    char h[32];
    std::snprintf(h, sizeof h, "%.2f m", r.performer_height);
    throw Error(std::string("--calibrate: the performer's head is ") + h + " above the feet (not standing upright?)" + hint);
  }
  return r;
}

inline void print_standing(const StandingResult& r, double seconds, bool pose_map) {
  std::printf("puppetry-puppet: standing calibration over the first %.1f s (%d frames, %d of %d still):\n", seconds, r.frames,
              r.still, r.scored);
  std::printf("  sensor tilt %.1f deg; floor at y = %.3f m in the source's frame (feet points at %.3f m, ankles 0.08 m above the floor)\n",
              r.measured.tilt_degrees(), r.floor_y, r.floor_y + 0.08);
  std::printf("  performer %.2f m head above feet, %.2f x the database's idle pose (%.2f m); standing-pose map %s\n",
              r.performer_height, r.measured.size_ratio(), r.measured.database.height, pose_map ? "applied" : "measured, not applied (--calibrate-pose applies it)");
}

/// Computes the recogniser's windows (after the clips and any examples are in). Offline.
inline void build_windows(Database& d, const RecogniserConfig& cfg) {
  d.db.build_windows(FeatureWindow::frames_for(cfg.window_ms, d.db.rate));
}

/// The default recogniser trained on every labelled window of the database; with MIMICRY-index
/// examples in it (d.performer_clip), the per-part and DM thresholds recomputed on their windows
/// across persons (calibrate_performer_thresholds, as puppetry-kinect-eval). Offline.
inline std::shared_ptr<const RecogniserModel> train_default(const Database& d, const RecogniserConfig& cfg) {
  std::vector<int> train;
  for (int w = 0; w < static_cast<int>(d.db.windows.size()); ++w)
    if (d.db.windows[static_cast<std::size_t>(w)].label >= 0) train.push_back(w);
  auto m = std::make_shared<RecogniserModel>(train_recogniser(d.db, train, cfg));
  if (std::find(d.performer_clip.begin(), d.performer_clip.end(), 1) != d.performer_clip.end())
    calibrate_performer_thresholds(*m, d.db, d.performer_clip);
  return m;
}

/// Maps the recogniser's (database clip, time) onto the library piece holding it.
inline void map_clip(const std::vector<Piece>& pieces, Intention& in) {
  if (in.clip < 0) return;
  for (const Piece& p : pieces)
    if (p.db_clip == in.clip && p.motion == in.motion && in.clip_time >= p.t0 && in.clip_time <= p.t1) {
      in.clip = p.library_clip;
      in.clip_time -= p.t0;
      return;
    }
  in.clip = -1;
  in.clip_time = 0;
}

/// The default recogniser as the Controller's recogniser, with clips mapped onto the library.
struct DefaultRecogniser {
  Recogniser<> rec;
  const std::vector<Piece>* pieces = nullptr;
  Intention out;
  const Intention& push(const TrackerFrame& f) {
    out = rec.push(f);
    if (pieces) map_clip(*pieces, out);
    return out;
  }
  void reset() { rec.reset(); }
};

/// The paper's method (PaperRecogniser, MaskSearch, 256 ms) as the Controller's recogniser;
/// motions of the labels are mapped onto the library's by name.
struct PaperPush {
  std::shared_ptr<PaperRecogniser<float>> rec;
  FeatureWindow window{8};
  std::vector<int> to_library;  ///< labels motion -> library motion (-1: none)
  Intention out;
  const Intention& push(const TrackerFrame& f) {
    window.push(f);
    if (!window.full()) {
      out = Intention{};
      return out;
    }
    rec->recognise(window, out);
    if (out.mode != Mode::DM) {
      const int m = out.motion >= 0 && out.motion < static_cast<int>(to_library.size()) ? to_library[out.motion] : -1;
      if (m < 0) out = Intention{};
      else out.motion = m;
    }
    out.clip = -1;
    return out;
  }
  void reset() { window.clear(); }
};

/// Trains the paper's method on the database's 256 ms windows (every 2nd end frame, windows with
/// one label). `labels` names the motions and their active / constrained joints. Offline.
inline PaperPush train_paper(const Database& d, const MotionLabels& labels, bool gate) {
  const MotionDatabase<HeadingFeatures>& db = d.db;
  const int W = FeatureWindow::frames_for(256.0, db.rate);
  std::vector<std::vector<FeatureWindow>> windows(static_cast<std::size_t>(labels.size()));
  std::vector<int> lab_of_db(db.motions.size(), -1);
  PaperPush p;
  p.window = FeatureWindow(W);
  p.to_library.assign(static_cast<std::size_t>(labels.size()), -1);
  for (int i = 0; i < labels.size(); ++i) {
    const std::string& n = labels.motions[static_cast<std::size_t>(i)].name;
    const int m = db.motion_index(n);
    p.to_library[static_cast<std::size_t>(i)] = d.library.motion_index(n);
    if (m >= 0) lab_of_db[static_cast<std::size_t>(m)] = i;
  }
  for (const auto& c : db.clips)
    for (int e = W - 1; e < static_cast<int>(c.frames.size()); e += 2) {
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
      throw Error(labels.source + ": motion '" + labels.motions[static_cast<std::size_t>(i)].name +
                  "' has no training window in " + d.index_path);
  PaperRecogniserOptions o;
  o.gate = gate;
  p.rec = std::make_shared<PaperRecogniser<float>>(
      PaperRecogniser<float>::from_windows(labels, PaperFeatures<float>(), windows, o));
  return p;
}

/// A recording (recording format v1). The ground truth is `<stem>.tsv` or `performer.tsv` beside it.
inline Performance load_recording(const std::string& path) {
  if (!fs::exists(path)) throw Error(path + ": recording not found");
  const recording::Recording r = recording::read_recording(path);
  if (r.frames.empty()) throw Error(path + ": recording has no frames");
  Performance p;
  p.name = fs::path(path).filename().string();
  FrameSequence seq = r.sequence();
  drain(seq, p);
  for (const fs::path& t : {fs::path(path).replace_extension(".tsv"), fs::path(path).parent_path() / "performer.tsv"})
    if (fs::exists(t)) {
      p.truth_path = t.string();
      break;
    }
  return p;
}

/// A Kinect dataset file ("utkinect" or "msr-action3d", as in MIMICRY.tsv).
inline Performance load_kinect(const std::string& format, const std::string& path) {
  if (!fs::exists(path)) throw Error(path + ": dataset file not found");
  const datasets::DatasetFrames d = datasets::read_dataset_file(format, path);
  if (d.frames.empty()) throw Error(path + ": no frames");
  Performance p;
  p.name = fs::path(path).filename().string();
  FrameSequence seq = d.sequence();
  drain(seq, p);
  return p;
}

/// The performer simulator on a CMU clip (optional splice of one body part from another clip).
struct SimulatedPerformer {
  std::string asf, amc;
  std::string splice_part, splice_amc;
  double scale = 1.0, noise = 0.0;
  std::uint64_t seed = 1;
};

inline Performance simulate(const SimulatedPerformer& s) {
  for (const std::string& f : {s.asf, s.amc, s.splice_amc})
    if (!f.empty() && !fs::exists(f)) throw Error(f + ": not found");
  const asf::Asf a = asf::read_asf(s.asf);
  const Clip clip = asf::read_amc(a, s.amc);
  Clip donor;
  SimulatorOptions o;
  o.scale = s.scale;
  o.noise = s.noise;
  o.seed = s.seed;
  if (!(s.scale > 0.1 && s.scale < 10)) throw Error("--scale must be in (0.1, 10)");
  if (!(s.noise >= 0 && s.noise < 1)) throw Error("--noise must be in [0, 1) metres");
  if (!s.splice_amc.empty()) {
    const int part = body_part_from_name(s.splice_part);
    if (part < 0 || part == kBodyTorso)
      throw Error("--splice: unknown or unspliceable body part '" + s.splice_part + "' (head, left_arm, right_arm, left_leg, right_leg)");
    donor = asf::read_amc(a, s.splice_amc);
    o.splice_clip = &donor;
    o.splice_part = part;
  }
  PerformerSimulator sim(clip, o);
  Performance p;
  p.name = fs::path(s.amc).filename().string() + (s.splice_amc.empty() ? "" : " + " + s.splice_part + " of " + fs::path(s.splice_amc).filename().string());
  drain(sim, p);
  return p;
}

// ------------------------------------------------------------------------------------------------
// Runtime: the frame loop and what it records
// ------------------------------------------------------------------------------------------------

/// What the run produced, frame by frame.
struct Run {
  std::vector<double> times;
  std::vector<TrackerFrame> performer;
  std::vector<Pose> poses;
  std::vector<viewer::FrameLabel> labels, raw;
  std::vector<BodyPartMask> parts;
  std::vector<Eigen::Vector3d> roots;
  bool finite = true;  ///< every pose and root finite
};

/// One decision as text: "MC walk_forward" / "HC walk_forward [right_arm]" / "DM".
inline std::string decision_text(const viewer::FrameLabel& l) {
  if (l.mode == "DM") return "DM";
  return l.mode + " " + l.motion + (l.mode == "HC" ? " [" + l.user_parts + "]" : "");
}

/// Drives a Controller<R> frame by frame, records the run and prints a line at each change.
template <class R>
class Puppet {
 public:
  Puppet(const Database& d, R recogniser, bool quiet, ControllerOptions opt = options())
      : ctl_(d.character, d.library, std::move(recogniser), opt), names_(motion_names()), quiet_(quiet) {}

  /// The Controller's defaults, except that every joint the tracker reports with a non-zero
  /// confidence counts as tracked: Kinect SDKs' inferred joints have good positions (MSR
  /// Action3D's c = 0 -> 0.2, docs/inputs.md), and some MSR files give the whole
  /// upper body confidences of 0.01-0.1 throughout (a16_s03_e01).
  static ControllerOptions options() {
    ControllerOptions o;
    o.retarget = puppet_retarget_options();
    return o;
  }

  Controller<R>& controller() { return ctl_; }
  const Run& run() const { return run_; }

  /// One frame (reset: a new stretch after a gap: the recogniser's window is cleared).
  void step(const TrackerFrame& f, bool reset) {
    if (reset && have_last_) ctl_.recogniser().reset();
    const double dt = have_last_ ? std::max(0.0, f.time - last_time_) : 1.0 / 30;
    have_last_ = true;
    last_time_ = f.time;
    const CharacterState& s = ctl_.update(f, dt);
    viewer::FrameLabel l = viewer::label_of(s.intention, names_);
    if (!s.calibrated) l = {"DM", "-", viewer::parts_text(kAllBodyParts)};
    run_.times.push_back(f.time);
    run_.performer.push_back(f);
    run_.poses.push_back(s.pose);
    run_.labels.push_back(l);
    run_.raw.push_back(viewer::label_of(s.raw, names_));
    run_.parts.push_back(s.intention.mode == Mode::MC ? BodyPartMask(0) : s.performer_parts);
    run_.roots.push_back(s.pose.root);
    bool ok = s.pose.root.allFinite();
    for (const auto& q : s.pose.local) ok = ok && q.coeffs().allFinite();
    run_.finite = run_.finite && ok;
    const std::string text = decision_text(l);
    if (text != last_text_ && !quiet_)
      std::printf("%8.2f s  %-2s  %-12s  performer: %s\n", f.time, l.mode.c_str(), l.motion.c_str(),
                  l.mode == "MC" ? "-" : l.user_parts.c_str());
    last_text_ = text;
  }

 private:
  Controller<R> ctl_;
  std::vector<std::string> names_;
  bool quiet_ = false;
  Run run_;
  bool have_last_ = false;
  double last_time_ = 0;
  std::string last_text_;
};

// ------------------------------------------------------------------------------------------------
// Outputs
// ------------------------------------------------------------------------------------------------

inline std::vector<std::string> split_parts(const std::string& s) {
  std::vector<std::string> v;
  if (s == "-" || s.empty()) return v;
  std::size_t a = 0;
  while (a <= s.size()) {
    const std::size_t b = s.find(',', a);
    v.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return v;
}

/// timeline.json: an array, one object per frame {t, mode, motion, user_parts, root, raw_mode, raw_motion}.
inline void write_timeline(const std::string& path, const Run& r) {
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t k = 0; k < r.times.size(); ++k) {
    const auto& l = r.labels[k];
    nlohmann::json e;
    e["t"] = std::round(r.times[k] * 1e4) / 1e4;
    e["mode"] = l.mode;
    e["motion"] = l.motion;
    e["user_parts"] = split_parts(l.mode == "MC" ? "-" : l.user_parts);
    const Eigen::Vector3d& p = r.roots[k];
    e["root"] = {std::round(p.x() * 1e4) / 1e4, std::round(p.y() * 1e4) / 1e4, std::round(p.z() * 1e4) / 1e4};
    e["raw_mode"] = r.raw[k].mode;
    e["raw_motion"] = r.raw[k].motion;
    a.push_back(e);
  }
  std::ofstream f(path);
  if (!f) throw Error(path + ": cannot write");
  f << "[\n";
  for (std::size_t k = 0; k < a.size(); ++k) f << a[k].dump() << (k + 1 < a.size() ? ",\n" : "\n");
  f << "]\n";
}

/// character.bvh: the character's poses at the run's rate.
inline void write_character_bvh(const std::string& path, const Skeleton& s, const Run& r, double rate) {
  Clip c;
  c.name = "puppetry-puppet character";
  c.skeleton = s;
  c.fps = rate;
  c.frames = r.poses;
  if (c.frames.empty()) c.frames.push_back(Pose::rest(s));
  bvh::write_bvh(path, c);
}

/// index.html: performer and character side by side, the decided timeline, the ground truth.
inline void write_page(const std::string& path, const Database& d, const Run& r, const std::string& title,
                       const std::string& truth_path) {
  viewer::ViewerData v;
  v.title = "puppetry puppet";
  v.subtitle = title;
  v.labels_name = "recogniser + controller";
  v.body_parts = viewer::body_part_names();
  v.times = r.times;
  v.labels = r.labels;
  v.performer = viewer::tracker_figure(r.performer, "performer");
  v.character = viewer::character_figure_layout(d.character, "character (" + d.character_name + ")");
  for (const Pose& p : r.poses) viewer::add_character_frame(v.character, d.character, p);
  if (!truth_path.empty()) v.extra_rows.push_back(viewer::truth_row(viewer::read_truth(truth_path)));
  viewer::write_viewer_html(path, v);
}

/// Shares of frames per mode and per motion (MC + HC), and per-segment agreement with a truth.
struct Summary {
  long frames = 0;
  std::map<std::string, long> mode, motion;  ///< motion: "-" for DM
  struct Segment {
    viewer::TruthSegment truth;
    long frames = 0, mode_ok = 0, agree = 0, parts_ok = 0;  ///< agree: mode and motion
  };
  std::vector<Segment> segments;
  long agree = 0, scored = 0;
};

inline Summary summarise(const Run& r, const std::string& truth_path) {
  Summary s;
  for (const auto& l : r.labels) {
    ++s.frames;
    ++s.mode[l.mode];
    ++s.motion[l.mode == "DM" ? "-" : l.motion];
  }
  if (truth_path.empty()) return s;
  for (const auto& t : viewer::read_truth(truth_path)) s.segments.push_back({t, 0, 0, 0, 0});
  for (std::size_t k = 0; k < r.times.size(); ++k)
    for (auto& g : s.segments)
      if (r.times[k] >= g.truth.t0 && r.times[k] < g.truth.t1) {
        const auto& l = r.labels[k];
        ++g.frames;
        const bool mode_ok = l.mode == g.truth.mode;
        const bool motion_ok = g.truth.mode == "DM" || l.motion == g.truth.motion;
        g.mode_ok += mode_ok;
        g.agree += mode_ok && motion_ok;
        g.parts_ok += mode_ok && motion_ok && (g.truth.mode != "HC" || l.user_parts == g.truth.user_parts);
        ++s.scored;
        s.agree += mode_ok && motion_ok;
        break;
      }
  return s;
}

/// summary.json (shares and agreement), for scripts (scripts/puppet-kinect-table.sh).
inline nlohmann::json summary_json(const Summary& s, const std::string& name, bool finite) {
  nlohmann::json j;
  j["performance"] = name;
  j["frames"] = s.frames;
  j["finite"] = finite;
  for (const auto& [k, v] : s.mode) j["mode"][k] = s.frames ? double(v) / s.frames : 0.0;
  for (const auto& [k, v] : s.motion) j["motion"][k] = s.frames ? double(v) / s.frames : 0.0;
  if (s.scored) {
    j["agreement"] = double(s.agree) / s.scored;
    for (const auto& g : s.segments)
      j["segments"].push_back({{"t0", g.truth.t0}, {"t1", g.truth.t1}, {"mode", g.truth.mode}, {"motion", g.truth.motion},
                               {"user_parts", g.truth.user_parts}, {"frames", g.frames},
                               {"agree", g.frames ? double(g.agree) / g.frames : 0.0},
                               {"parts_agree", g.frames ? double(g.parts_ok) / g.frames : 0.0}});
  }
  return j;
}

inline void print_summary(const Summary& s) {
  std::printf("frames: %ld;", s.frames);
  for (const auto& [k, v] : s.mode) std::printf(" %s %.1f %%", k.c_str(), 100.0 * v / std::max(1L, s.frames));
  std::printf("\nmotions:");
  for (const auto& [k, v] : s.motion) std::printf(" %s %.1f %%", k == "-" ? "(DM)" : k.c_str(), 100.0 * v / std::max(1L, s.frames));
  std::printf("\n");
  if (!s.scored) return;
  std::printf("agreement with the ground truth (mode and motion): %.1f %% of %ld frames\n", 100.0 * s.agree / s.scored, s.scored);
  for (const auto& g : s.segments)
    std::printf("  %5.1f-%5.1f s  %s %-12s %-10s  %5.1f %%  (parts %5.1f %%)\n", g.truth.t0, g.truth.t1, g.truth.mode.c_str(),
                g.truth.motion.c_str(), g.truth.mode == "HC" ? g.truth.user_parts.c_str() : "",
                100.0 * g.agree / std::max(1L, g.frames), 100.0 * g.parts_ok / std::max(1L, g.frames));
}

}  // namespace puppet
}  // namespace puppetry
