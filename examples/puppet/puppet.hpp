// puppetry-puppet glue — the whole runtime of the paper (Sect. 3-5, Fig. 2) over files: a clip
// index becomes the motion database (recogniser training windows) and the character's motion
// library, a performer (recording, Kinect dataset file, simulated CMU clip or a live sensor)
// streams through the recogniser and the Controller, and what the character did is written out
// as timeline.json, character.bvh and the viewer page. The model is the library's (build_puppet);
// here: the puppet's files and options, the frame loop that records a run, and the outputs.
#pragma once

#include "figures.hpp"
#include "viewer_html.hpp"

#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>
#include <adapters/bvh/bvh.hpp>
#include <adapters/datasets/datasets.hpp>
#include <adapters/performer/puppet_takes.hpp>
#include <adapters/recording/recording.hpp>

#include <puppetry/build/build_puppet.hpp>
#include <puppetry/control/controller.hpp>
#include <puppetry/input/performer_simulator.hpp>
#include <puppetry/input/performer_space.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_normaliser.hpp>
#include <puppetry/io/labels_json.hpp>
#include <puppetry/recognition/performer_examples.hpp>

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
  read_tracker_frames(src, p.frames, p.reset);
  p.rate = 30.0;
}

/// Whether `path` is a MIMICRY.tsv-format index (its first line starts "file<TAB>format").
inline bool is_mimicry_index(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  return f && std::getline(f, line) && line.rfind("file\tformat", 0) == 0;
}

// ------------------------------------------------------------------------------------------------
// Offline: the model (build_puppet over the clip index and the performer examples)
// ------------------------------------------------------------------------------------------------

/// What the puppet trains on (its command-line options).
struct ModelFiles {
  std::string index_path;              ///< clip index (INDEX.tsv)
  std::vector<std::string> mimicry;    ///< MIMICRY.tsv-format indices, or REC.jsonl with REC.tsv beside
  std::vector<std::string> examples;   ///< teach recordings
  PuppetMethod method = PuppetMethod::Default;
  std::string labels;                  ///< paper labels JSON ("" = MotionLabels::paper())
  bool tracker_input = true;           ///< a tracker drives the character (false: a mocap performer): PuppetConfig::tracker_space
  double step_quantile = -1.0;         ///< >= 0: RecogniserConfig::step_quantile of the default recogniser (< 0: its default)
  double swing_fraction = -1.0;        ///< >= 0: RecogniserConfig::swing_fraction of the default recogniser (< 0: its default)
};

/// A built model and where it came from.
struct Database {
  std::string index_path;
  std::shared_ptr<const PuppetModel> model;
  std::size_t clips = 0;  ///< clips of the index
  const Skeleton& character() const { return model->character; }
};

/// "N example clips, F frames (class n, ...)" of some takes' reports.
inline std::string examples_text(const std::vector<const TakeReport*>& takes) {
  int clips = 0;
  long frames = 0;
  std::map<std::string, long> per;
  for (const TakeReport* t : takes) {
    clips += t->clips;
    frames += t->frames;
    for (const auto& [c, n] : t->frames_per_motion) per[c] += n;
  }
  std::string s = std::to_string(clips) + " example clips, " + std::to_string(frames) + " frames (";
  bool first = true;
  for (const auto& [c, n] : per) {
    s += (first ? "" : ", ") + c + " " + std::to_string(n);
    first = false;
  }
  return s + ")";
}

/// Reads the clip index and the examples (adapters: asf, performer) and builds the model in one
/// library call (build_puppet); prints what the examples added unless `quiet`. Offline.
inline Database load_model(const ModelFiles& files, bool quiet) {
  PuppetSources src;
  src.name = files.index_path;
  src.clips = asf::read_labelled_clips(files.index_path, !quiet);
  PuppetConfig config;
  config.method = files.method;
  config.tracker_space.tracker_input = files.tracker_input;
  if (files.method == PuppetMethod::Paper && !files.labels.empty()) config.labels = read_labels_json(files.labels);
  struct Group {
    std::string what;
    std::size_t first = 0, count = 0;
    int persons = 0, skipped = 0;
    bool index = false;
  };
  std::vector<Group> groups;
  for (const auto& m : files.mimicry) {
    Group g{m, src.takes.size()};
    if (is_mimicry_index(m)) {
      performer::MimicryTakes t = performer::mimicry_index_takes(m, config.motions, config.rate);
      g.persons = t.persons;
      g.skipped = t.skipped_rows;
      g.index = true;
      for (auto& x : t.takes) src.takes.push_back(std::move(x));
    } else {
      const std::string truth = fs::path(m).replace_extension(".tsv").string();
      if (!fs::exists(truth)) throw Error(truth + ": labels of the mimicry examples not found");
      src.takes.push_back(performer::mimicry_recording_take(m, viewer::read_truth(truth), config.motions));
    }
    g.count = src.takes.size() - g.first;
    groups.push_back(g);
  }
  for (const auto& e : files.examples) {
    groups.push_back({"--examples " + e, src.takes.size(), 1});
    src.takes.push_back(performer::teach_take(e, config.motions));
  }
  Database d;
  d.index_path = files.index_path;
  d.clips = src.clips.size();
  if ((files.step_quantile >= 0 || files.swing_fraction >= 0) && config.method == PuppetMethod::Default) {  // the recogniser build_puppet would pick, changed
    const bool with_takes = !src.takes.empty();
    RecogniserConfig c = config.tracker_space.enabled(with_takes) && !with_takes ? performer_recogniser_config()
                                                                                : config.recogniser_for(with_takes);
    if (files.step_quantile >= 0) c.step_quantile = files.step_quantile;
    if (files.swing_fraction >= 0) c.swing_fraction = files.swing_fraction;
    config.recogniser = c;
  }
  d.model = build_puppet(src, config);
  for (const Group& g : groups) {
    std::vector<const TakeReport*> r;
    for (std::size_t k = g.first; k < g.first + g.count; ++k) r.push_back(&d.model->report.takes[k]);
    int clips = 0;
    for (const TakeReport* t : r) clips += t->clips;
    if (g.index && clips == 0) throw Error(g.what + ": no example of a database motion (rows of the nine motions, UTKinect standing)");
    if (quiet) continue;
    if (g.index) {
      std::printf("puppetry-puppet: --mimicry %s: %d persons, %s; %d other:... rows left out (outside the database)\n", g.what.c_str(),
                  g.persons, examples_text(r).c_str(), g.skipped);
      for (const TakeReport* t : r)
        if (!t->note.empty()) std::printf("  %s: left out (%s)\n", t->name.c_str(), t->note.c_str());
    } else if (g.what.rfind("--examples ", 0) == 0) {
      std::printf("puppetry-puppet: %s: %s\n", g.what.c_str(), examples_text(r).c_str());
    } else {
      std::printf("puppetry-puppet: %d performer-space example clips from %s\n", clips, g.what.c_str());
    }
  }
  return d;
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
  if (!d.model->idle_proportions.valid()) throw Error("--calibrate: the database has no idle frames to compare the standing pose with");
  const BodyProportions& idle = d.model->idle_proportions;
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
  Puppet(const Database& d, R recogniser, bool quiet)
      : ctl_(d.model->character, d.model->library, std::move(recogniser), d.model->controller_options()),
        names_(d.model->motions), quiet_(quiet) {}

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
  v.character = viewer::character_figure_layout(d.character(), "character (" + d.model->character_name + ")");
  for (const Pose& p : r.poses) viewer::add_character_frame(v.character, d.character(), p);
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
