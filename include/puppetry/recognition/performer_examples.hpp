// puppetry — performer-space examples (offline) and the per-body-part decision hysteresis
// (runtime): tracker recordings of people mimicking the database's motions on the spot enter the
// recogniser's training set beside the database clips (the character still plays the database
// clip of that motion), and the per-part DM / HC thresholds are set on those tracker windows
// (DESIGN.md "Real trackers"; paper Sect. 6.2.2 "personalization", Sect. 4.4 DM / HC).
//
//   prepare_frames()               raw frames of any tracker -> 15 TrackerJoints at a fixed rate,
//                                  with the resampler's reset flags (gaps)
//   still_frames()                 which frames are still (standing): every joint within
//                                  max_deviation of its mean over the window around the frame,
//                                  the root not travelling
//   database_idle_proportions()    the database's mean idle pose, for calibrate()
//   add_performer_frames()         a labelled stretch of prepared, calibrated frames as database
//                                  clips (split at resets and unselected frames)
//   teach()                        the same for "a few seconds of one motion from any source"
//   calibrate_performer_thresholds() per-part thresholds of a trained model recomputed from the
//                                  tracker windows only (across subjects)
//   performer_step_floors()        the step evidence's per-motion floors from the examples
//   PartHysteresis                 ~0.5 s hysteresis per body part on the DM / HC decision
#pragma once

#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/intention.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/input/performer_space.hpp>
#include <puppetry/input/tracker_normaliser.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace puppetry {

/// Frames on a fixed grid, the 15 TrackerJoints, with a reset flag per frame.
struct PreparedFrames {
  std::vector<TrackerFrame> frames;
  std::vector<std::uint8_t> reset;  ///< 1: the frame starts a new stretch (first frame, after a gap)
  std::vector<double> source_time;  ///< the grid time (= frames[k].time), kept for label look-ups
  std::size_t size() const { return frames.size(); }
};

/// Maps raw frames (any joint set; `map` null = already the 15 TrackerJoints) and resamples them
/// to `rate` with no interpolation across gaps longer than `max_gap` (TrackerResampler). Offline.
inline PreparedFrames prepare_frames(const std::vector<TrackerFrame>& raw, const JointMap* map, double rate = 30.0,
                                     double max_gap = 0.5) {
  PreparedFrames out;
  TrackerResampler rs(rate, max_gap);
  TrackerFrame m, o;
  bool reset = false;
  for (const auto& f : raw) {
    if (map) map->apply(f, m);
    else m = f;
    rs.push(m);
    while (rs.pop(o, reset)) {
      out.frames.push_back(o);
      out.reset.push_back(reset ? 1 : 0);
      out.source_time.push_back(o.time);
    }
  }
  return out;
}

/// Runs prepared frames through a PerformerInput (calibration + stabiliser) in place, honouring
/// the reset flags, exactly as the frame loop does.
inline void apply_input(PreparedFrames& p, PerformerInput& input) {
  input.reset();
  for (std::size_t k = 0; k < p.size(); ++k) input.process(p.frames[k], p.reset[k] != 0);
}

/// Still frames: frame k is still when, over the `window` frames centred on it (within one
/// stretch), every one of the 15 joints is tracked and stays within `max_deviation` metres of its
/// mean over those frames, and the root (torso) does not travel: its horizontal displacement
/// from the first to the last of those frames, over their duration, is at most `max_travel`
/// m/s. The deviation test alone passes a slow walk (0.3 m/s moves a joint only +-7 cm about
/// its mean over 0.5 s); real walks travel at 0.2-0.5 m/s and more, a person standing drifts
/// far less (measured on UTKinect: docs/performer-space.md). The definition of
/// "standing" used for UTKinect. `max_travel` <= 0 or infinite: no travel test.
inline std::vector<std::uint8_t> still_frames(const PreparedFrames& p, int window = 15, double max_deviation = 0.10,
                                             double max_travel = 0.15) {
  const int n = static_cast<int>(p.size());
  std::vector<std::uint8_t> still(static_cast<std::size_t>(n), 0);
  std::vector<int> stretch(static_cast<std::size_t>(n), 0);
  for (int k = 0, s = 0; k < n; ++k) {
    if (p.reset[static_cast<std::size_t>(k)] && k > 0) ++s;
    stretch[static_cast<std::size_t>(k)] = s;
  }
  const int h = window / 2;
  for (int k = 0; k < n; ++k) {
    const int a = k - h, b = k - h + window - 1;
    if (a < 0 || b >= n || stretch[static_cast<std::size_t>(a)] != stretch[static_cast<std::size_t>(b)]) continue;
    bool ok = true;
    for (int j = 0; j < kTrackerJointCount && ok; ++j) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int t = a; t <= b; ++t) {
        if (!p.frames[static_cast<std::size_t>(t)].tracked(j)) { ok = false; break; }
        mean += p.frames[static_cast<std::size_t>(t)].position[j];
      }
      if (!ok) break;
      mean /= window;
      for (int t = a; t <= b && ok; ++t)
        if ((p.frames[static_cast<std::size_t>(t)].position[j] - mean).norm() > max_deviation) ok = false;
    }
    if (ok && max_travel > 0 && std::isfinite(max_travel)) {
      const TrackerFrame& fa = p.frames[static_cast<std::size_t>(a)];
      const TrackerFrame& fb = p.frames[static_cast<std::size_t>(b)];
      const Eigen::Vector3d d = fb.position[kTorso] - fa.position[kTorso];
      const double dt = fb.time - fa.time;
      if (dt > 0 && std::sqrt(d.x() * d.x() + d.z() * d.z()) > max_travel * dt) ok = false;
    }
    still[static_cast<std::size_t>(k)] = ok ? 1 : 0;
  }
  return still;
}

/// The database's mean idle pose: every frame of `motion` ("idle") in the database clips (not the
/// tracker examples: pass `skip_clip` to leave clips out). Throws when there is none.
template <class Features>
BodyProportions database_idle_proportions(const MotionDatabase<Features>& db, const std::string& motion = "idle",
                                          const std::vector<std::uint8_t>* skip_clip = nullptr) {
  const int m = db.motion_index(motion);
  if (m < 0) throw Error("database_idle_proportions: no motion '" + motion + "'");
  BodyProportions b;
  for (std::size_t c = 0; c < db.clips.size(); ++c) {
    if (skip_clip && c < skip_clip->size() && (*skip_clip)[c]) continue;
    const DatabaseClip& clip = db.clips[c];
    for (int k = 0; k < static_cast<int>(clip.frames.size()); ++k)
      if (clip.source_label[static_cast<std::size_t>(db.source_frame(clip, k))] == m) b.add(clip.frames[static_cast<std::size_t>(k)]);
  }
  return b.finish("database_idle_proportions('" + motion + "')");
}

/// Adds the selected frames of a prepared, calibrated stretch as database clips of `motion`
/// (motion index, or kLabelNone with outside = true for a motion outside the database): one
/// clip per run of consecutive selected frames without a reset, runs shorter than `min_frames`
/// dropped. `select` null = every frame. Returns the indices of the clips added. Offline.
template <class Features>
std::vector<int> add_performer_frames(MotionDatabase<Features>& db, const std::string& name, const std::string& subject,
                                      int motion, const PreparedFrames& p, const std::vector<std::uint8_t>* select = nullptr,
                                      bool outside = false, int min_frames = 2) {
  std::vector<int> added;
  std::vector<TrackerFrame> run;
  int part = 0;
  auto flush = [&]() {
    if (static_cast<int>(run.size()) >= min_frames) {
      db.add_frames(name + "#" + std::to_string(part++), subject, motion, run, outside);
      added.push_back(static_cast<int>(db.clips.size()) - 1);
    }
    run.clear();
  };
  for (std::size_t k = 0; k < p.size(); ++k) {
    const bool sel = !select || (k < select->size() && (*select)[k]);
    if (!sel || p.reset[k]) flush();
    if (sel) run.push_back(p.frames[k]);
  }
  flush();
  return added;
}

/// The teach step (offline): a few seconds of frames of one motion from any source (`map` onto
/// the 15 TrackerJoints, null when they already are), prepared at the database rate, run through
/// the performer's input (calibration + stabiliser) and added as examples of `motion_name`.
/// Rebuild the windows and retrain afterwards. Returns the clips added. Throws on an unknown motion.
template <class Features>
std::vector<int> teach(MotionDatabase<Features>& db, const std::string& motion_name, const std::vector<TrackerFrame>& frames,
                       const JointMap* map, PerformerInput& input, const std::string& subject = "performer") {
  const int m = db.motion_index(motion_name);
  if (m < 0) throw Error("teach: '" + motion_name + "' is not a motion of the database");
  PreparedFrames p = prepare_frames(frames, map, db.rate);
  apply_input(p, input);
  return add_performer_frames(db, "teach:" + motion_name, subject, m, p);
}

/// The default recogniser's configuration for a training set that holds performer-space
/// examples (tracker recordings of database motions, add_performer_frames / teach /
/// add_mimicry_examples): RecogniserConfig{} with the root travel block on (travel_weight 32,
/// HeadingFeatures::travel_dead_zone 0.15 m/s). Real walks travel at 0.2-0.5 m/s on the Kinect
/// recordings, which their relative leg motion alone does not separate from standing or from
/// jogging on the spot. Database mocap counts as mimicked in place (its travel block is zero,
/// DatabaseClip::in_place), so a performer walking on the spot still matches the CMU walks and a
/// performer really walking matches the tracker examples of real walks. Measured with
/// puppetry-kinect-eval (docs/performer-space.md): UTKinect walks -> MC walk
/// 51.4 -> 87.3 % together with the travel limit of still_frames(); weight 32 chosen over
/// 16-150 by that sweep. Parts are compared with whole windows (whole_window_parts()). The CMU
/// path keeps RecogniserConfig{} (travel off, the sub-window part rule).
inline RecogniserConfig performer_recogniser_config() {
  RecogniserConfig c;
  c.whole_window_parts();  // the CMU part rule calls 48 % of the Kinect arm waves (82 % this way)
  c.travel_weight = 32.0;
  return c;
}

/// Per-part thresholds from tracker windows (offline, after train_recogniser on a database that
/// holds performer examples): for every motion with training windows from clips marked in
/// `performer_clip` from at least two subjects, the threshold of each body part becomes the
/// `percentile` quantile (x slack) of the part distance of those windows to the nearest of
/// the motion's `part_candidates` nearest training windows of another subject (the runtime
/// rule); the DM threshold (RecogniserModel::dm_threshold) likewise at `dm_percentile` (default:
/// the larger of `percentile` and the model's config.dm_percentile). `clip_group` (optional, per
/// database clip): a motion whose performer windows come from one subject is calibrated across
/// groups instead (a window against the other groups' windows), when it has two or more — for
/// tracker copies of a one-actor database, group = the clip copied (its mocap and its copies
/// alike). Other motions keep their thresholds. Returns the number of motions recalibrated.
template <class Features>
int calibrate_performer_thresholds(RecogniserModel& M, const MotionDatabase<Features>& db,
                                   const std::vector<std::uint8_t>& performer_clip, double percentile = 0.99,
                                   double slack = 1.0, int max_samples = 2000, double dm_percentile = -1.0,
                                   const std::vector<int>* clip_group = nullptr) {
  if (dm_percentile < 0) dm_percentile = std::max(percentile, M.config.dm_percentile);
  const int n = M.size();
  std::vector<int> subj(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) subj[static_cast<std::size_t>(i)] = db.windows[static_cast<std::size_t>(M.db_window[static_cast<std::size_t>(i)])].subject;
  auto is_perf = [&](int i) {
    const int c = M.clip[static_cast<std::size_t>(i)];
    return c >= 0 && c < static_cast<int>(performer_clip.size()) && performer_clip[static_cast<std::size_t>(c)];
  };
  auto group_of = [&](int i) {
    const int c = M.clip[static_cast<std::size_t>(i)];
    return clip_group && c >= 0 && c < static_cast<int>(clip_group->size()) ? (*clip_group)[static_cast<std::size_t>(c)] : c;
  };
  const int K = M.pool_size();  // the runtime rule's candidates (RecogniserModel::part_distances_to)
  int done = 0;
  std::vector<float> cd(static_cast<std::size_t>(K));
  std::vector<int> ci(static_cast<std::size_t>(K));
  std::vector<double> scratch(static_cast<std::size_t>(K * (kBodyPartCount + 2)));
  double pdist[kBodyPartCount];
  for (int c = 0; c < M.motion_count(); ++c) {
    const int b = M.class_begin[static_cast<std::size_t>(c)], e = M.class_end[static_cast<std::size_t>(c)];
    std::vector<int> perf;
    std::vector<int> subjects;
    for (int i = b; i < e; ++i)
      if (is_perf(i)) {
        perf.push_back(i);
        if (std::find(subjects.begin(), subjects.end(), subj[static_cast<std::size_t>(i)]) == subjects.end())
          subjects.push_back(subj[static_cast<std::size_t>(i)]);
      }
    // across subjects; with one subject, across clip groups (when given and two or more)
    bool by_group = false;
    if (subjects.size() < 2) {
      if (!clip_group) continue;
      std::vector<int> groups;
      for (int i : perf) {
        const int g = group_of(i);
        if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
      }
      if (groups.size() < 2) continue;
      by_group = true;
    }
    const int stride = std::max<int>(1, static_cast<int>((perf.size() + max_samples - 1) / max_samples));
    std::vector<std::vector<double>> samples(kBodyPartCount);
    for (std::size_t a = 0; a < perf.size(); a += static_cast<std::size_t>(stride)) {
      const int i = perf[a];
      const auto yi = M.Y.col(i);
      int found = 0;
      for (int j = b; j < e; ++j) {
        if (by_group ? group_of(j) == group_of(i) : subj[static_cast<std::size_t>(j)] == subj[static_cast<std::size_t>(i)]) continue;
        const float v = (M.Y.col(j) - yi).squaredNorm();
        if (found < K) {
          int p = found++;
          while (p > 0 && cd[static_cast<std::size_t>(p - 1)] > v) { cd[static_cast<std::size_t>(p)] = cd[static_cast<std::size_t>(p - 1)]; ci[static_cast<std::size_t>(p)] = ci[static_cast<std::size_t>(p - 1)]; --p; }
          cd[static_cast<std::size_t>(p)] = v; ci[static_cast<std::size_t>(p)] = j;
        } else if (v < cd[static_cast<std::size_t>(K - 1)]) {
          int p = K - 1;
          while (p > 0 && cd[static_cast<std::size_t>(p - 1)] > v) { cd[static_cast<std::size_t>(p)] = cd[static_cast<std::size_t>(p - 1)]; ci[static_cast<std::size_t>(p)] = ci[static_cast<std::size_t>(p - 1)]; --p; }
          cd[static_cast<std::size_t>(p)] = v; ci[static_cast<std::size_t>(p)] = j;
        }
      }
      if (found == 0) continue;
      M.part_distances_to(M.part_z(i), ci.data(), found, scratch.data(), M.config.local_scale, pdist);
      for (int p = 0; p < kBodyPartCount; ++p) samples[static_cast<std::size_t>(p)].push_back(pdist[p]);
    }
    for (int p = 0; p < kBodyPartCount; ++p)
      if (!samples[static_cast<std::size_t>(p)].empty()) {
        M.threshold(c, p) = slack * detail::quantile(samples[static_cast<std::size_t>(p)], percentile);
        M.dm_threshold(c, p) = slack * detail::quantile(samples[static_cast<std::size_t>(p)], dm_percentile);
      }
    ++done;
  }
  return done;
}

/// Step floors from performer-space examples (issue 12, RecogniserConfig::step_quantile; offline,
/// after train_recogniser): the motions with at least `min_windows` training windows from clips
/// marked in `example_clip` (MIMICRY / teach / mimicry.jsonl takes: people mimicking the motion in
/// front of a sensor, e.g. walking on the spot; not the simulated tracker copies of database
/// clips) get their floor from those windows instead of the database clips': `ratio` x s_c, s_c
/// the median step speed of motion c's examples (the legs step at least 80 % as fast as the
/// performer's own examples of the motion typically do), and 0 for the stillest such motion and
/// for every motion with s_c at most the 90th percentile of the stillest's windows (its legs do
/// not step: idle beside a jump). Example windows whose root travels are not samples (the runtime
/// exempts them: a real walk toward the sensor, the UTKinect walks). Clip-quantile floors
/// (train_recogniser) stay for the motions without examples. Measured (docs/performer-space.md;
/// ratio 0.8 chosen there, on the evaluations): the demo's on-the-spot walk (median 0.27 m/s)
/// against walk_forward's 0.22 m/s instead of 0.29 / 0.56 m/s (shipped / CMU clips). Nothing
/// when the model has no floors or no motion has examples. Returns the motions whose floor was set.
template <class Features>
int performer_step_floors(RecogniserModel& M, const MotionDatabase<Features>& db, const std::vector<std::uint8_t>& example_clip,
                          double ratio = 0.8, int min_windows = 10) {
  if (M.step_floor.empty()) return 0;
  if (!(ratio > 0 && ratio <= 1)) throw Error("performer_step_floors: ratio must be in (0, 1]");
  const int I = M.motion_count();
  std::vector<std::vector<double>> v(static_cast<std::size_t>(I));
  for (int c = 0; c < I; ++c) {
    for (int i = M.class_begin[static_cast<std::size_t>(c)]; i < M.class_end[static_cast<std::size_t>(c)]; ++i) {
      const int k = M.clip[static_cast<std::size_t>(i)];
      if (k < 0 || k >= static_cast<int>(example_clip.size()) || !example_clip[static_cast<std::size_t>(k)]) continue;
      const int w = M.db_window[static_cast<std::size_t>(i)];
      // a window whose root travels is exempt at runtime (Recogniser::steps_enough): not a sample
      bool travels = false;
      for (int q = 0; q < M.features.parts && w < db.raw.cols(); ++q) travels = travels || db.raw(M.features.dims() - 1 - q, w) > 0;
      if (travels) continue;
      const WindowInfo& wi = db.windows[static_cast<std::size_t>(w)];
      const DatabaseClip& clip = db.clips[static_cast<std::size_t>(wi.clip)];
      v[static_cast<std::size_t>(c)].push_back(step_speed([&](int t) -> const TrackerFrame& { return clip.frames[static_cast<std::size_t>(wi.first + t)]; },
                                                          wi.last - wi.first + 1, db.rate));
    }
    if (static_cast<int>(v[static_cast<std::size_t>(c)].size()) < min_windows) v[static_cast<std::size_t>(c)].clear();
  }
  // the stillest motion with examples (lowest median): the legs of a performer not stepping
  int ref = -1;
  std::vector<double> med(static_cast<std::size_t>(I), 0.0);
  for (int c = 0; c < I; ++c) {
    if (v[static_cast<std::size_t>(c)].empty()) continue;
    med[static_cast<std::size_t>(c)] = detail::quantile(v[static_cast<std::size_t>(c)], 0.5);
    if (ref < 0 || med[static_cast<std::size_t>(c)] < med[static_cast<std::size_t>(ref)]) ref = c;
  }
  if (ref < 0) return 0;
  const double ref_hi = detail::quantile(v[static_cast<std::size_t>(ref)], 0.9);
  int done = 0;
  for (int c = 0; c < I; ++c) {
    if (v[static_cast<std::size_t>(c)].empty()) continue;
    // no floor for a motion whose legs step no more than the stillest's (idle beside a jump)
    const double m = med[static_cast<std::size_t>(c)];
    M.step_floor[static_cast<std::size_t>(c)] = c == ref || m <= ref_hi ? 0.0 : ratio * m;
    ++done;
  }
  return done;
}

/// Options of PartHysteresis.
struct PartHysteresisOptions {
  bool enabled = true;
  double on = 0.3;    ///< s a part must be out of threshold before it becomes performer-driven
  double off = 0.6;   ///< s it must be back within threshold before the clip drives it again (0.5 -> 0.6: arm waves 79.3 -> 82.1 %, puppetry-kinect-eval --off)
  int dm_parts = 4;   ///< DM when at least this many parts are performer-driven (set it to RecogniserConfig::dm_out_parts)
};

/// Per-body-part hysteresis on the DM / HC decision (runtime, allocation-free): each part's
/// "performer-driven" flag follows the raw intention (a DM frame counts as every part out) only
/// after it has persisted for `on` (becoming performer-driven) or `off` (returning to the clip)
/// seconds. The mode is rebuilt from the filtered parts (none: MC, at least dm_parts: DM, else
/// HC); the motion is the raw one, or, in a raw DM frame, the last motion recognised.
class PartHysteresis {
 public:
  explicit PartHysteresis(const PartHysteresisOptions& o = {}) : opt_(o) {}
  void reset() {
    state_ = 0;
    started_ = false;
    for (auto& t : timer_) t = 0;
    last_ = Intention{};
  }
  const PartHysteresisOptions& options() const { return opt_; }

  const Intention& update(const Intention& raw, double dt) {
    if (!opt_.enabled) {
      out_ = raw;
      return out_;
    }
    const BodyPartMask want = raw.mode == Mode::DM ? kAllBodyParts : static_cast<BodyPartMask>(raw.user_parts & kAllBodyParts);
    if (raw.mode == Mode::MC) {
      // MC: no part is out
    }
    const BodyPartMask want_mc = raw.mode == Mode::MC ? BodyPartMask(0) : want;
    if (!started_) {
      started_ = true;
      state_ = want_mc;
    } else {
      for (int p = 0; p < kBodyPartCount; ++p) {
        const bool w = (want_mc >> p) & 1u, s = (state_ >> p) & 1u;
        if (w == s) {
          timer_[p] = 0;
          continue;
        }
        timer_[p] += dt;
        if (timer_[p] + 1e-9 >= (w ? opt_.on : opt_.off)) {
          state_ = static_cast<BodyPartMask>(w ? (state_ | (1u << p)) : (state_ & ~(1u << p)));
          timer_[p] = 0;
        }
      }
    }
    if (raw.mode != Mode::DM && raw.motion >= 0) last_ = raw;
    out_ = raw.mode == Mode::DM && last_.motion >= 0 ? last_ : raw;
    int count = 0;
    for (int p = 0; p < kBodyPartCount; ++p) count += (state_ >> p) & 1u;
    if (count >= opt_.dm_parts || out_.motion < 0) {
      out_.mode = Mode::DM;
      out_.motion = -1;
      out_.user_parts = kAllBodyParts;
      out_.g_u = (JointMask(1) << kTrackerJointCount) - 1;
      out_.g_mc = 0;
      out_.combination = -1;
      return out_;
    }
    JointMask gu = 0;
    for (int p = 0; p < kBodyPartCount; ++p)
      if ((state_ >> p) & 1u) gu |= body_part_joints(p);
    out_.user_parts = state_;
    out_.g_u = gu;
    out_.g_mc = ((JointMask(1) << kTrackerJointCount) - 1) & ~gu;
    out_.mode = state_ ? Mode::HC : Mode::MC;
    out_.combination = -1;  // no CombinationTable behind the default recogniser (intention.hpp)
    return out_;
  }
  const Intention& current() const { return out_; }

 private:
  PartHysteresisOptions opt_;
  BodyPartMask state_ = 0;
  bool started_ = false;
  double timer_[kBodyPartCount] = {};
  Intention last_, out_;
};

}  // namespace puppetry
