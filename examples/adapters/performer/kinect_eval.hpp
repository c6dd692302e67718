// puppetry — performer-space evaluation on the real Kinect recordings (issue 8): leave one subject
// of ../shared/data/kinect out, train the default recogniser on every CMU clip plus the other
// subjects' mimicry examples (jogging on the spot = run_forward, real walks = walk_forward,
// UTKinect standing = idle), stream the held-out subject's recordings through calibration,
// stabiliser, Recogniser::push and PartHysteresis, and score jogging, walks, standing and arm
// waves. Shared by puppetry-kinect-eval and tests/performer.
#pragma once

#include <adapters/asf/clip_index.hpp>
#include <adapters/performer/mimicry_examples.hpp>

#include <puppetry/build/puppet_motions.hpp>
#include <puppetry/input/performer_space.hpp>
#include <puppetry/input/tracker_model.hpp>
#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/performer_examples.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace puppetry {
namespace performer {

/// Levers of the evaluation (each normalisation step can be switched off for the ablation).
struct KinectEvalOptions {
  RecogniserConfig config = performer_recogniser_config();  ///< travel block on (RecogniserConfig::travel_weight)
  bool tilt = true;               ///< standing-calibration tilt correction
  bool proportions = false;       ///< standing pose -> database idle pose (measured: hurts once tracker examples are in training)
  bool stabilise_heading = true;  ///< heading filter
  bool stabilise_height = true;   ///< root height filter
  bool examples = true;           ///< other subjects' mimicry examples in training
  bool standing_examples = true;  ///< UTKinect standing frames as idle examples
  bool performer_thresholds = true;  ///< per-part thresholds from the tracker windows
  bool tracker_model = false;     ///< simulated tracker copies of the CMU clips in training (tracker_model.hpp)
  TrackerModel tracker;
  TrackerCopyOptions tracker_copies;
  bool tracker_joints = true;     ///< with tracker_model: the copies' joints mapped onto the training persons' mean standing pose
  /// With tracker_model and tracker_joints: this standing pose instead of the training persons'
  /// mean (e.g. kinect_v1_standing(), which includes the held-out subject); not valid() = the mean.
  BodyProportions tracker_standing;
  double threshold_percentile = 0.99;
  double threshold_slack = 1.0;
  PartHysteresisOptions hysteresis;  // on 0.3 s, off 0.6 s
  StabiliserOptions stabiliser;
  std::vector<std::string> only_subjects;  ///< hold out only these (tests); empty = all
  bool progress = true;

  /// What build_puppet does for tracker input without examples (PuppetConfig::tracker_space):
  /// no examples, clips through the tracker model, thresholds at its percentile and slack.
  void use_tracker_space(const TrackerSpaceOptions& ts = {}) {
    examples = false;
    tracker_model = true;
    tracker = ts.model;
    tracker_copies = ts.copies;
    threshold_percentile = ts.percentile;
    threshold_slack = ts.slack;
  }
};

/// Counts of one category of windows.
struct Count {
  long n = 0, hit = 0;
  double share() const { return n ? double(hit) / n : 0.0; }
  void add(bool h) { ++n; hit += h ? 1 : 0; }
  Count& operator+=(const Count& o) { n += o.n; hit += o.hit; return *this; }
};

/// Scores of one held-out subject (raw = Recogniser output, filtered = after PartHysteresis).
struct KinectScores {
  Count jog_run[2], walk_walk[2], stand_idle[2], wave_arm[2];
  Count jog_dmhc[2], walk_dmhc[2], stand_dmhc[2];
  Count other_dmhc[2];  ///< other:... rows that are not waves (bend, kick, clap, sit, ...): DM or HC
  Count jog_all_run[2];  ///< every jogging window, active or not
  /// Standing arm waves (UTKinect waveHands, MSR high / horizontal arm wave), every window ending
  /// 1.2 s or more after the row's first frame: the legs idle (DM, or the motion idle) (issue 12).
  Count wave_legs_idle[2];
  /// other_dmhc per action of the MIMICRY row (bend, forward_kick, sitDown, ...), and the waves'
  /// DM-or-HC share (any part, for comparison with the other actions) per wave action.
  std::map<std::string, std::array<Count, 2>> other_by_action;
  /// wave_legs_idle per wave action (waveHands, high_arm_wave, horizontal_arm_wave).
  std::map<std::string, std::array<Count, 2>> legs_idle_by_action;
  /// Diagnostics (raw): recognised motion per category (jog, walk, standing, wave, other), last = DM;
  /// and how often each body part is performer-driven in HC.
  long motion_hist[5][10] = {};
  long part_hist[5][kBodyPartCount] = {};
  void note(int cat, const Intention& it) {
    motion_hist[cat][it.mode == Mode::DM || it.motion < 0 || it.motion > 8 ? 9 : it.motion]++;
    if (it.mode == Mode::HC)
      for (int p = 0; p < kBodyPartCount; ++p) part_hist[cat][p] += (it.user_parts >> p) & 1u;
  }
  KinectScores& operator+=(const KinectScores& o) {
    for (int c = 0; c < 5; ++c) {
      for (int m = 0; m < 10; ++m) motion_hist[c][m] += o.motion_hist[c][m];
      for (int p = 0; p < kBodyPartCount; ++p) part_hist[c][p] += o.part_hist[c][p];
    }
    for (int f = 0; f < 2; ++f) {
      jog_run[f] += o.jog_run[f]; walk_walk[f] += o.walk_walk[f]; stand_idle[f] += o.stand_idle[f]; wave_arm[f] += o.wave_arm[f];
      jog_dmhc[f] += o.jog_dmhc[f]; walk_dmhc[f] += o.walk_dmhc[f]; stand_dmhc[f] += o.stand_dmhc[f];
      other_dmhc[f] += o.other_dmhc[f]; jog_all_run[f] += o.jog_all_run[f]; wave_legs_idle[f] += o.wave_legs_idle[f];
    }
    for (const auto& [a, c] : o.other_by_action)
      for (int f = 0; f < 2; ++f) other_by_action[a][static_cast<std::size_t>(f)] += c[static_cast<std::size_t>(f)];
    for (const auto& [a, c] : o.legs_idle_by_action)
      for (int f = 0; f < 2; ++f) legs_idle_by_action[a][static_cast<std::size_t>(f)] += c[static_cast<std::size_t>(f)];
    return *this;
  }
};

struct KinectResult {
  std::vector<std::string> subjects;
  std::vector<KinectScores> per_subject;
  KinectScores total;
  std::map<std::string, PersonCalibration> calibrations;
  double seconds = 0;
};

/// A loaded CMU database (clips only; windows are built per fold).
inline MotionDatabase<HeadingFeatures> load_cmu(const std::string& index_path, const RecogniserConfig& cfg, bool progress = false) {
  MotionDatabase<HeadingFeatures> db(puppet_motions(), HeadingFeatures(cfg.parts));
  asf::add_indexed_clips(db, index_path, progress);
  return db;
}

inline bool is_wave(const std::string& c) {
  return c == "other:waveHands" || c == "other:high_arm_wave" || c == "other:horizontal_arm_wave" || c == "other:two_hand_wave";
}

/// Mean speed of joint j relative to the torso over frames [a, b] (m/s).
inline double relative_speed(const PreparedFrames& p, int j, int a, int b) {
  double s = 0;
  int n = 0;
  for (int k = a + 1; k <= b; ++k) {
    const auto& f0 = p.frames[static_cast<std::size_t>(k - 1)];
    const auto& f1 = p.frames[static_cast<std::size_t>(k)];
    const double dt = f1.time - f0.time;
    if (!(dt > 0)) continue;
    s += ((f1.position[j] - f1.position[kTorso]) - (f0.position[j] - f0.position[kTorso])).norm() / dt;
    ++n;
  }
  return n ? s / n : 0.0;
}

/// Runs the leave-one-subject-out evaluation. `cmu` holds the CMU clips (load_cmu).
inline KinectResult evaluate_kinect(const MotionDatabase<HeadingFeatures>& cmu, const MimicrySet& set, const KinectEvalOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  KinectResult res;
  const int W = FeatureWindow::frames_for(opt.config.window_ms, set.rate);
  CalibrationOptions co;
  co.tilt = opt.tilt;
  co.proportions = opt.proportions;
  BodyProportions idle = database_idle_proportions(cmu);
  res.calibrations = calibrate_persons(set, &idle, co);
  StabiliserOptions so = opt.stabiliser;
  so.heading = opt.stabilise_heading;
  so.root_height = opt.stabilise_height;
  const bool stabilise = so.heading || so.root_height;
  const int run_lo = cmu.motion_index("run_forward"), run_hi = cmu.motion_index("run_left");
  const int walk_lo = cmu.motion_index("walk_forward"), walk_hi = cmu.motion_index("walk_left");
  const int idle_m = cmu.motion_index("idle");
  std::map<std::string, PersonCalibration> standing_pose;  // persons' standing proportions (tracker model joints)
  if (opt.tracker_model && opt.tracker_joints) {
    CalibrationOptions cp = co;
    cp.proportions = true;
    standing_pose = calibrate_persons(set, &idle, cp);
  }
  for (const auto& subject : set.subjects()) {
    if (!opt.only_subjects.empty() &&
        std::find(opt.only_subjects.begin(), opt.only_subjects.end(), subject) == opt.only_subjects.end())
      continue;
    if (opt.progress) std::fprintf(stderr, "\rfold %s   ", subject.c_str());
    MotionDatabase<HeadingFeatures> db = cmu;
    std::vector<int> tracker_clips;
    if (opt.tracker_model) {
      TrackerModel tm = opt.tracker;
      if (opt.tracker_joints) {
        std::vector<BodyProportions> others;  // the training persons only
        for (const auto& r : set.recordings)
          if (r.subject != subject && standing_pose.count(r.person) && standing_pose[r.person].calibration.has_proportions)
            others.push_back(standing_pose[r.person].calibration.performer);
        tm.joint_definitions = tracker_joint_definitions(idle, opt.tracker_standing.valid() ? opt.tracker_standing : mean_proportions(others));
      }
      tracker_clips = add_tracker_copies(db, tm, opt.tracker_copies);
    }
    std::vector<std::uint8_t> perf(db.clips.size(), 0), examples;
    for (int c : tracker_clips) perf[static_cast<std::size_t>(c)] = 1;
    if (opt.examples) {
      ExampleOptions eo;
      eo.standing_as_idle = opt.standing_examples;
      auto added = add_mimicry_examples(db, set, res.calibrations, [&](const std::string& s) { return s != subject; }, eo, so, stabilise);
      perf.resize(db.clips.size(), 0);
      for (int c : added) perf[static_cast<std::size_t>(c)] = 1;
      examples.assign(db.clips.size(), 0);
      for (int c : added) examples[static_cast<std::size_t>(c)] = 1;
    }
    db.build_windows(W);
    std::vector<int> train;
    for (int w = 0; w < static_cast<int>(db.windows.size()); ++w)
      if (db.windows[static_cast<std::size_t>(w)].label >= 0) train.push_back(w);
    auto model = std::make_shared<RecogniserModel>(train_recogniser(db, train, opt.config));
    performer_step_floors(*model, db, examples);
    if ((opt.examples || opt.tracker_model) && opt.performer_thresholds)
      calibrate_performer_thresholds(*model, db, perf, opt.threshold_percentile, opt.threshold_slack);
    Recogniser<> rec(model);
    KinectScores sc;
    for (const auto& r : set.recordings) {
      if (r.subject != subject) continue;
      auto it = res.calibrations.find(r.person);
      PerformerInput input(it != res.calibrations.end() ? it->second.calibration : PerformerCalibration{}, so);
      input.set_stabilise(stabilise);
      PreparedFrames p = r.frames;
      PartHysteresisOptions ho = opt.hysteresis;
      ho.dm_parts = opt.config.dm_out_parts;
      PartHysteresis hyst(ho);
      // waving arms and activity per row
      std::map<int, BodyPartMask> wave_arms;
      std::map<int, double> row_activity;
      std::map<int, int> row_first;
      for (std::size_t i = 0; i < set.rows.size(); ++i) {
        if (set.rows[i].file != r.file) continue;
        int a = -1, b = -1;
        for (int k = 0; k < static_cast<int>(p.size()); ++k)
          if (r.row[static_cast<std::size_t>(k)] == static_cast<int>(i)) { if (a < 0) a = k; b = k; }
        if (a < 0) continue;
        const double l = relative_speed(p, kLeftHand, a, b), rr = relative_speed(p, kRightHand, a, b);
        BodyPartMask m = 0;
        if (l >= 0.5 * std::max(l, rr)) m |= 1u << kBodyLeftArm;
        if (rr >= 0.5 * std::max(l, rr)) m |= 1u << kBodyRightArm;
        wave_arms[static_cast<int>(i)] = m;
        row_first[static_cast<int>(i)] = a;
        const bool jog = set.rows[i].cls.rfind("run", 0) == 0;
        row_activity[static_cast<int>(i)] = jog ? 0.5 * (relative_speed(p, kLeftKnee, a, b) + relative_speed(p, kRightKnee, a, b))
                                                : std::max(l, rr);
      }
      int stretch_len = 0;
      for (int k = 0; k < static_cast<int>(p.size()); ++k) {
        const bool reset = p.reset[static_cast<std::size_t>(k)] != 0;
        input.process(p.frames[static_cast<std::size_t>(k)], reset);
        if (reset) {
          rec.reset();
          hyst.reset();
          stretch_len = 0;
        }
        ++stretch_len;
        const Intention raw = rec.push(p.frames[static_cast<std::size_t>(k)]);
        if (stretch_len < W) continue;  // the window is not full yet: the recogniser says DM
        const Intention filt = hyst.update(raw, 1.0 / set.rate);
        // the window's category
        const int row0 = r.row[static_cast<std::size_t>(k - W + 1)];
        bool same_row = true, standing = true;
        for (int t = k - W + 1; t <= k; ++t) {
          if (r.row[static_cast<std::size_t>(t)] != row0) same_row = false;
          if (!r.standing[static_cast<std::size_t>(t)]) standing = false;
        }
        const Intention* out[2] = {&raw, &filt};
        for (int f = 0; f < 2; ++f) {
          const Intention& it = *out[f];
          const bool dmhc = it.mode != Mode::MC;
          if (standing) {
            if (f == 0) sc.note(2, it);
            sc.stand_idle[f].add(it.mode == Mode::MC && it.motion == idle_m);
            sc.stand_dmhc[f].add(dmhc);
            continue;
          }
          if (!same_row || row0 < 0) continue;
          const std::string& c = set.rows[static_cast<std::size_t>(row0)].cls;
          const bool run = it.motion >= run_lo && it.motion <= run_hi;
          const bool walk = it.motion >= walk_lo && it.motion <= walk_hi;
          // activity of this window vs the row's mean
          const bool jog = c.rfind("run", 0) == 0;
          double act;
          if (jog) act = 0.5 * (relative_speed(p, kLeftKnee, k - W + 1, k) + relative_speed(p, kRightKnee, k - W + 1, k));
          else act = std::max(relative_speed(p, kLeftHand, k - W + 1, k), relative_speed(p, kRightHand, k - W + 1, k));
          const bool active = act >= 0.5 * row_activity[row0];
          if (f == 0) sc.note(jog ? 0 : c.rfind("walk", 0) == 0 ? 1 : is_wave(c) ? 3 : 4, it);
          if (jog) {
            sc.jog_all_run[f].add(it.mode == Mode::MC && run);
            sc.jog_dmhc[f].add(dmhc);
            if (active) sc.jog_run[f].add(it.mode == Mode::MC && run);
          } else if (c.rfind("walk", 0) == 0) {
            sc.walk_walk[f].add(it.mode == Mode::MC && walk);
            sc.walk_dmhc[f].add(dmhc);
          } else if (is_wave(c)) {
            if (c != "other:two_hand_wave" && (k - row_first[row0]) >= 1.2 * set.rate - 1e-9)
            {
              sc.wave_legs_idle[f].add(it.mode == Mode::DM || it.motion == idle_m);
              sc.legs_idle_by_action[c.substr(6)][static_cast<std::size_t>(f)].add(it.mode == Mode::DM || it.motion == idle_m);
            }
            if (!active) continue;
            const BodyPartMask arms = wave_arms[row0];
            sc.wave_arm[f].add(it.mode == Mode::DM || (it.mode == Mode::HC && (it.user_parts & arms) == arms));
            sc.other_by_action[c.substr(6)][static_cast<std::size_t>(f)].add(dmhc);
          } else {
            sc.other_dmhc[f].add(dmhc);
            if (c.rfind("other:", 0) == 0) sc.other_by_action[c.substr(6)][static_cast<std::size_t>(f)].add(dmhc);
          }
        }
      }
    }
    res.subjects.push_back(subject);
    res.per_subject.push_back(sc);
    res.total += sc;
  }
  if (opt.progress) std::fprintf(stderr, "\r%-40s\r", "");
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace performer
}  // namespace puppetry
