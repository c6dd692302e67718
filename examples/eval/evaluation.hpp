// puppetry-eval core — the paper's Sect. 6.2.2 leave-one-out evaluation on real clips, and the
// stronger protocols (clip / subject held out, train on one index and test on another), for the
// paper-reference recogniser and the default Recogniser. Shared by the program and tests/eval.
#pragma once

#include <adapters/asf/clip_index.hpp>
#include <adapters/performer/mimicry_examples.hpp>

#include <puppetry/build/puppet_motions.hpp>
#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/paper/exhaustive_search.hpp>
#include <puppetry/recognition/paper/features.hpp>
#include <puppetry/recognition/paper/joint_labels.hpp>
#include <puppetry/recognition/paper/mask_search.hpp>
#include <puppetry/recognition/paper/thresholds.hpp>
#include <puppetry/recognition/recogniser.hpp>
#ifdef PUPPETRY_EVAL_FLANN
#include <puppetry/recognition/flann_recogniser_search.hpp>
#endif

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace puppetry::eval {

enum class Protocol { SegmentLoo, EveryWindow, ClipLoo, SubjectLoo, TrainTest };

inline const char* protocol_name(Protocol p) {
  switch (p) {
    case Protocol::SegmentLoo: return "segment-loo";
    case Protocol::EveryWindow: return "window-loo";
    case Protocol::ClipLoo: return "clip-loo";
    case Protocol::SubjectLoo: return "subject-loo";
    case Protocol::TrainTest: return "train-test";
  }
  return "?";
}

inline Protocol parse_protocol(const std::string& s) {
  if (s == "segment-loo") return Protocol::SegmentLoo;
  if (s == "window-loo" || s == "every-window") return Protocol::EveryWindow;
  if (s == "clip-loo") return Protocol::ClipLoo;
  if (s == "subject-loo") return Protocol::SubjectLoo;
  throw Error("unknown protocol '" + s + "' (segment-loo, window-loo, clip-loo, subject-loo)");
}

enum class Method { Default, Paper };

/// Everything one evaluation run needs.
struct Options {
  Method method = Method::Default;
  Protocol protocol = Protocol::SegmentLoo;
  RecogniserConfig config;           ///< default recogniser (window_ms is used by both methods)
  MotionLabels labels = MotionLabels::paper();  ///< paper mode: active / constrained joints
  bool paper_mask_search = false;    ///< paper mode: MaskSearch instead of ExhaustiveSearch
  bool flann = false;                ///< default mode: FlannRecogniserSearch instead of BruteForceSearch
  double paper_slack = 1.0;
  bool progress = true;
  int max_folds = 0;                 ///< 0 = all (tests bound the run)
  /// Default mode with performer-space examples in training (--mimicry): per-part and DM
  /// thresholds recomputed on the tracker windows of each fold (calibrate_performer_thresholds).
  bool performer_thresholds = true;
  double performer_percentile = 0.99;
};

/// A loaded database: clips of every index given, each tagged train and/or test.
struct LoadedData {
  MotionDatabase<HeadingFeatures> db;
  std::vector<std::uint8_t> clip_train, clip_test;
  std::vector<std::uint8_t> performer_clip;  ///< per clip: a performer-space example (--mimicry); may be shorter than clips
  LoadedData() : db(puppet_motions(), HeadingFeatures(RecogniserConfig{}.parts)) {}
  bool has_performer_clips() const {
    for (auto p : performer_clip)
      if (p) return true;
    return false;
  }
};

/// Reads index files and their clips (each subject's ASF once). Errors name the index and line,
/// or the clip and frame.
inline void add_index(LoadedData& data, const std::string& index_path, bool train, bool test, bool progress = true) {
  asf::add_indexed_clips(data.db, index_path, progress, [&](const asf::IndexRow&, Clip&) {
    data.clip_train.push_back(train ? 1 : 0);
    data.clip_test.push_back(test ? 1 : 0);
  });
}

/// What add_mimicry added (for the report).
struct MimicryAdded {
  std::string path;
  bool train = true;
  int persons = 0, clips = 0, other_clips = 0, other_rows = 0;
  long frames = 0, other_frames = 0;
  std::map<std::string, long> frames_per_class;  ///< database motions (standing frames count as idle)
  std::vector<std::string> calibration_errors;  ///< persons whose standing calibration failed (left uncalibrated)
};

/// Adds the rows of a MIMICRY.tsv index (utkinect / msr-action3d recordings, the format of
/// ../shared/data/kinect/MIMICRY.tsv) as performer-space examples (performer::add_mimicry_index:
/// each person calibrated on their standing frames, database-motion rows and UTKinect standing
/// frames (idle) as examples). `train`: the examples are training-only (never scored, in every
/// fold: they are other people than the database's subjects, so no protocol holds them out);
/// other:... rows are then counted (other_rows) but not added: the recogniser trains on database
/// motions only. Else test-only (scored, never trained), other:... rows added as clips outside
/// the database: the negatives. Errors name the index and line (unknown class, missing file).
inline MimicryAdded add_mimicry(LoadedData& data, const std::string& tsv, bool train) {
  MimicryAdded a;
  a.path = tsv;
  a.train = train;
  const auto rows = datasets::read_mimicry(tsv);
  datasets::check_mimicry_classes(rows, data.db.motions, tsv);
  for (const auto& r : rows) a.other_rows += r.in_database() ? 0 : 1;
  performer::ExampleOptions eo;
  eo.others = !train;
  const std::size_t before = data.db.clips.size();
  const performer::MimicryTraining t = performer::add_mimicry_index(data.db, tsv, "", eo);
  a.persons = static_cast<int>(t.calibrations.size());
  for (const auto& [person, c] : t.calibrations)
    if (!c.error.empty()) a.calibration_errors.push_back(person + ": " + c.error);
  data.performer_clip.resize(data.db.clips.size(), 0);
  for (std::size_t c = before; c < data.db.clips.size(); ++c) {
    const DatabaseClip& clip = data.db.clips[c];
    data.clip_train.push_back(train ? 1 : 0);
    data.clip_test.push_back(train ? 0 : 1);
    data.performer_clip[c] = train ? 1 : 0;
    if (clip.motion >= 0) {
      ++a.clips;
      a.frames += static_cast<long>(clip.frames.size());
      a.frames_per_class[data.db.motions[static_cast<std::size_t>(clip.motion)]] += static_cast<long>(clip.frames.size());
    } else {
      ++a.other_clips;
      a.other_frames += static_cast<long>(clip.frames.size());
    }
  }
  return a;
}

/// Results of one evaluation. Confusion rows = true motion, columns = recognised motion, last
/// column = DM.
struct Scores {
  std::vector<std::string> motions;
  std::vector<std::vector<long>> confusion;
  long windows = 0, correct = 0, dm = 0, hc = 0;
  long trained_windows = 0, trained_correct = 0;  ///< windows whose class had training data in their fold
  long negatives = 0, negatives_dm = 0, negatives_hc = 0;  ///< windows in `other` segments
  long other_rows = 0, other_rows_dm = 0, other_rows_hc = 0;  ///< every window of other:... rows
  int folds = 0;
  long training_windows = 0;  ///< summed over the folds
  std::vector<std::string> untrained_classes;  ///< classes that lacked training data in some fold
  double seconds = 0.0;

  void init(const std::vector<std::string>& m) {
    motions = m;
    confusion.assign(m.size(), std::vector<long>(m.size() + 1, 0));
  }
  double accuracy() const { return windows ? double(correct) / windows : 0.0; }
  double trained_accuracy() const { return trained_windows ? double(trained_correct) / trained_windows : 0.0; }
  double dm_share() const { return windows ? double(dm) / windows : 0.0; }
  double class_accuracy(int c) const {
    long n = 0;
    for (long v : confusion[c]) n += v;
    return n ? double(confusion[c][c]) / n : -1.0;
  }
  long class_windows(int c) const {
    long n = 0;
    for (long v : confusion[c]) n += v;
    return n;
  }
  double mean_class_accuracy() const {
    double s = 0;
    int n = 0;
    for (std::size_t c = 0; c < motions.size(); ++c)
      if (class_windows(static_cast<int>(c)) > 0) { s += class_accuracy(static_cast<int>(c)); ++n; }
    return n ? s / n : 0.0;
  }
};

/// Paper-mode model of one fold: PaperFeatures of every window, max-deviation thresholds, the
/// table, Algorithm 1 (exhaustive) or MaskSearch. Constrained gate off (mocap input is
/// translated locomotion).
struct PaperFeatureCache {
  PaperFeatures<float> fs;
  Eigen::MatrixXf f;  ///< 2K x windows
  int window_frames = 0;
};

inline void compute_paper_features(const MotionDatabase<HeadingFeatures>& db, PaperFeatureCache& cache) {
  cache.window_frames = db.window_frames;
  cache.f.resize(cache.fs.dimension(), static_cast<Eigen::Index>(db.windows.size()));
  FeatureWindow w(db.window_frames);
  int last_clip = -1, last_frame = -2;
  for (std::size_t wi = 0; wi < db.windows.size(); ++wi) {
    const WindowInfo& info = db.windows[wi];
    const DatabaseClip& c = db.clips[static_cast<std::size_t>(info.clip)];
    if (info.clip != last_clip || info.last != last_frame + 1) {
      w.clear();
      for (int t = info.first; t <= info.last; ++t) w.push(c.frames[static_cast<std::size_t>(t)]);
    } else {
      w.push(c.frames[static_cast<std::size_t>(info.last)]);
    }
    last_clip = info.clip;
    last_frame = info.last;
    cache.fs.compute(w, cache.f.col(static_cast<Eigen::Index>(wi)).data());
  }
}

/// One fold: the windows scored and the windows trained on.
struct Fold {
  std::string name;
  std::vector<int> test;
  std::vector<int> train;
};

/// Builds the folds of a protocol over the loaded data.
inline std::vector<Fold> make_folds(const LoadedData& data, Protocol p) {
  const auto& db = data.db;
  const int W = db.window_frames;
  std::vector<Fold> folds;
  auto trainable = [&](int w) {
    const WindowInfo& i = db.windows[static_cast<std::size_t>(w)];
    return i.label >= 0 && data.clip_train[static_cast<std::size_t>(i.clip)];
  };
  auto testable = [&](int w) {
    const WindowInfo& i = db.windows[static_cast<std::size_t>(w)];
    return data.clip_test[static_cast<std::size_t>(i.clip)] && (i.label >= 0 || i.outside ||
           db.clips[static_cast<std::size_t>(i.clip)].row_class.rfind("other", 0) == 0);
  };
  const int N = static_cast<int>(db.windows.size());
  if (p == Protocol::TrainTest) {
    Fold f;
    f.name = "train-test";
    for (int w = 0; w < N; ++w) {
      if (testable(w)) f.test.push_back(w);
      if (trainable(w)) f.train.push_back(w);
    }
    folds.push_back(std::move(f));
    return folds;
  }
  if (p == Protocol::SubjectLoo || p == Protocol::ClipLoo) {
    const int groups = p == Protocol::SubjectLoo ? static_cast<int>(db.subjects.size()) : static_cast<int>(db.clips.size());
    for (int g = 0; g < groups; ++g) {
      Fold f;
      f.name = p == Protocol::SubjectLoo ? "subject " + db.subjects[static_cast<std::size_t>(g)]
                                         : "clip " + db.clips[static_cast<std::size_t>(g)].name;
      for (int w = 0; w < N; ++w) {
        const WindowInfo& i = db.windows[static_cast<std::size_t>(w)];
        const int key = p == Protocol::SubjectLoo ? i.subject : i.clip;
        if (key == g) {
          if (testable(w)) f.test.push_back(w);
        } else if (trainable(w)) {
          f.train.push_back(w);
        }
      }
      if (!f.test.empty()) folds.push_back(std::move(f));
    }
    return folds;
  }
  // Segment-LOO (the paper's): every clip cut into consecutive non-overlapping blocks of W
  // frames; the window spanning a block is held out and every window overlapping it is
  // excluded from training. Window-LOO: every window ending in the block is scored, and every
  // window overlapping any of them is excluded.
  for (int w = 0; w < N; ++w) {
    const WindowInfo& i = db.windows[static_cast<std::size_t>(w)];
    if ((i.last + 1) % W != 0) continue;  // block end
    Fold f;
    f.name = db.clips[static_cast<std::size_t>(i.clip)].name + "@" + std::to_string(i.last);
    int lo = i.first, hi = i.last;
    if (p == Protocol::SegmentLoo) {
      if (testable(w)) f.test.push_back(w);
    } else {
      for (int v = w; v >= 0 && v > w - W; --v) {
        const WindowInfo& j = db.windows[static_cast<std::size_t>(v)];
        if (j.clip != i.clip) break;
        if (testable(v)) f.test.push_back(v);
        lo = std::min(lo, j.first);
      }
    }
    if (f.test.empty()) continue;
    for (int v = 0; v < N; ++v) {
      const WindowInfo& j = db.windows[static_cast<std::size_t>(v)];
      if (j.clip == i.clip && j.first <= hi && lo <= j.last) continue;
      if (trainable(v)) f.train.push_back(v);
    }
    folds.push_back(std::move(f));
  }
  // The last partial block of each clip (frames after the last full block) is scored in
  // window-LOO too, so every window is held out once.
  if (p == Protocol::EveryWindow) {
    for (std::size_t c = 0; c < db.clips.size(); ++c) {
      int last_w = -1;
      for (int w = 0; w < N; ++w)
        if (db.windows[static_cast<std::size_t>(w)].clip == static_cast<int>(c)) last_w = w;
      if (last_w < 0) continue;
      const WindowInfo& i = db.windows[static_cast<std::size_t>(last_w)];
      if ((i.last + 1) % W == 0) continue;
      Fold f;
      f.name = db.clips[c].name + "@tail";
      int lo = i.first;
      for (int v = last_w; v >= 0; --v) {
        const WindowInfo& j = db.windows[static_cast<std::size_t>(v)];
        if (j.clip != static_cast<int>(c) || (j.last + 1) % W == 0) break;
        if (testable(v)) f.test.push_back(v);
        lo = std::min(lo, j.first);
      }
      if (f.test.empty()) continue;
      for (int v = 0; v < N; ++v) {
        const WindowInfo& j = db.windows[static_cast<std::size_t>(v)];
        if (j.clip == static_cast<int>(c) && j.first <= i.last && lo <= j.last) continue;
        if (trainable(v)) f.train.push_back(v);
      }
      folds.push_back(std::move(f));
    }
  }
  return folds;
}

/// Classes that have training windows from one subject only (they cannot be scored in
/// subject-LOO) or one clip only (clip-LOO).
inline std::vector<std::string> single_source_classes(const LoadedData& data, bool by_subject) {
  const auto& db = data.db;
  std::vector<std::set<int>> src(db.motions.size());
  for (const auto& w : db.windows)
    if (w.label >= 0 && data.clip_train[static_cast<std::size_t>(w.clip)]) src[static_cast<std::size_t>(w.label)].insert(by_subject ? w.subject : w.clip);
  std::vector<std::string> out;
  for (std::size_t c = 0; c < src.size(); ++c)
    if (src[c].size() == 1) out.push_back(db.motions[c]);
  return out;
}

/// The model's part features (RecogniserModel::part_features, part_subwindows > 1) of frames
/// frame(0..n) into out; empty when the model compares parts over the search features.
template <class FrameAt>
void part_raw_of(const RecogniserModel& m, FrameAt&& frame, int n, double rate, std::vector<double>& out) {
  if (!m.separate_part_features()) {
    out.clear();
    return;
  }
  out.resize(static_cast<std::size_t>(m.part_features.dims()));
  m.part_features.compute_range(frame, n, rate, out.data());
}

/// Part features of database window w (see part_raw_of).
inline void part_raw_of_window(const RecogniserModel& m, const MotionDatabase<HeadingFeatures>& db, int w, std::vector<double>& out) {
  const WindowInfo& wi = db.windows[static_cast<std::size_t>(w)];
  const DatabaseClip& c = db.clips[static_cast<std::size_t>(wi.clip)];
  part_raw_of(m, [&](int t) -> const TrackerFrame& { return c.frames[static_cast<std::size_t>(wi.first + t)]; }, wi.last - wi.first + 1,
              db.rate, out);
}

/// Runs the evaluation. `prediction(fold, window)` hooks (tests) may be empty.
inline Scores evaluate(LoadedData& data, const Options& opt) {
  auto& db = data.db;
  Scores s;
  s.init(db.motions);
  const auto t0 = std::chrono::steady_clock::now();
  const int W = FeatureWindow::frames_for(opt.config.window_ms, db.rate);
  if (db.features.parts != opt.config.parts) {
    db.features = HeadingFeatures(opt.config.parts, db.rate);
    db.window_frames = 0;
  }
  if (db.window_frames != W) {
    db.build_windows(W);
    for (const auto& c : db.clips)
      if (static_cast<int>(c.frames.size()) < W && opt.progress)
        std::fprintf(stderr, "puppetry-eval: clip '%s' (%zu frames at %.0f Hz) is shorter than the %d-frame window: no windows from it\n",
                     c.name.c_str(), c.frames.size(), db.rate, W);
  }
  std::vector<Fold> folds = make_folds(data, opt.protocol);
  if (opt.max_folds > 0 && static_cast<int>(folds.size()) > opt.max_folds) {
    // keep an even spread of folds
    std::vector<Fold> kept;
    const double step = double(folds.size()) / opt.max_folds;
    for (int i = 0; i < opt.max_folds; ++i) kept.push_back(std::move(folds[static_cast<std::size_t>(i * step)]));
    folds = std::move(kept);
  }
  PaperFeatureCache paper;
  if (opt.method == Method::Paper) compute_paper_features(db, paper);
  std::set<std::string> untrained;
  const int I = static_cast<int>(db.motions.size());
  for (std::size_t fi = 0; fi < folds.size(); ++fi) {
    const Fold& f = folds[fi];
    if (opt.progress)
      std::fprintf(stderr, "\r%s %s fold %zu/%zu (%s)        ", opt.method == Method::Paper ? "paper" : "default",
                   protocol_name(opt.protocol), fi + 1, folds.size(), f.name.c_str());
    std::vector<int> per_class(static_cast<std::size_t>(I), 0);
    for (int w : f.train) per_class[static_cast<std::size_t>(db.windows[static_cast<std::size_t>(w)].label)]++;
    std::vector<int> predicted(f.test.size(), -1);
    std::vector<Mode> mode(f.test.size(), Mode::DM);
    if (f.train.empty()) continue;
    s.training_windows += static_cast<long>(f.train.size());
    if (opt.method == Method::Default) {
      auto trained = std::make_shared<RecogniserModel>(train_recogniser(db, f.train, opt.config));
      performer_step_floors(*trained, db, data.performer_clip);  // the step floors of motions with examples (--mimicry)
      if (opt.performer_thresholds && data.has_performer_clips())
        calibrate_performer_thresholds(*trained, db, data.performer_clip, opt.performer_percentile);
      std::shared_ptr<const RecogniserModel> model = trained;
      auto run_all = [&](auto& rec) {
        Intention it;
        std::vector<double> praw;
        for (std::size_t t = 0; t < f.test.size(); ++t) {
          part_raw_of_window(*model, db, f.test[t], praw);
          rec.recognise(db.raw.col(f.test[t]).data(), praw.empty() ? nullptr : praw.data(), it);
          predicted[t] = it.motion;
          mode[t] = it.mode;
        }
      };
      if (opt.flann) {
#ifdef PUPPETRY_EVAL_FLANN
        Recogniser<FlannRecogniserSearch> rec(model);
        run_all(rec);
#else
        throw Error("--search flann: this build has no FLANN (puppetry::flann)");
#endif
      } else {
        Recogniser<> rec(model);
        run_all(rec);
      }
    } else {
      // Paper reference: motions without training windows in this fold cannot be in the table;
      // they keep their labels but get a window far away (never valid).
      std::vector<std::vector<std::vector<float>>> per_motion(static_cast<std::size_t>(I));
      for (int w : f.train) {
        const int l = db.windows[static_cast<std::size_t>(w)].label;
        const float* col = paper.f.col(w).data();
        per_motion[static_cast<std::size_t>(l)].emplace_back(col, col + paper.fs.dimension());
      }
      const int K = paper.fs.joint_count();
      for (auto& pm : per_motion)
        if (pm.empty()) pm.push_back(std::vector<float>(static_cast<std::size_t>(2 * K), 1e6f));
      MotionLabels labels = opt.labels;
      auto th = paper_thresholds<float>(per_motion, K, opt.paper_slack, labels.active_masks());
      auto pm = std::make_shared<const PaperModel<float>>(labels, th);
      ExhaustiveSearch<float> ex(pm);
      MaskSearch<float> mask(pm);
      for (std::size_t t = 0; t < f.test.size(); ++t) {
        const float* q = paper.f.col(f.test[t]).data();
        const SearchResult r = opt.paper_mask_search ? mask.run(q, kAllJoints) : ex.run(q, kAllJoints);
        predicted[t] = r.motion;
        mode[t] = r.index == 0 ? Mode::DM : (r.g_u ? Mode::HC : Mode::MC);
      }
    }
    ++s.folds;
    for (std::size_t t = 0; t < f.test.size(); ++t) {
      const WindowInfo& wi = db.windows[static_cast<std::size_t>(f.test[t])];
      const bool other_row = db.clips[static_cast<std::size_t>(wi.clip)].row_class.rfind("other", 0) == 0;
      if (other_row) {
        ++s.other_rows;
        if (mode[t] == Mode::DM) ++s.other_rows_dm;
        if (mode[t] == Mode::HC) ++s.other_rows_hc;
      }
      if (wi.outside) {
        ++s.negatives;
        if (mode[t] == Mode::DM) ++s.negatives_dm;
        if (mode[t] == Mode::HC) ++s.negatives_hc;
      }
      if (wi.label < 0) continue;
      const int truth = wi.label, p = predicted[t];
      ++s.windows;
      s.confusion[static_cast<std::size_t>(truth)][static_cast<std::size_t>(p < 0 ? I : p)]++;
      if (p == truth) ++s.correct;
      if (mode[t] == Mode::DM) ++s.dm;
      if (mode[t] == Mode::HC) ++s.hc;
      if (per_class[static_cast<std::size_t>(truth)] > 0) {
        ++s.trained_windows;
        if (p == truth) ++s.trained_correct;
      } else {
        untrained.insert(db.motions[static_cast<std::size_t>(truth)]);
      }
    }
  }
  if (opt.progress) std::fprintf(stderr, "\r%-100s\r", "");
  s.untrained_classes.assign(untrained.begin(), untrained.end());
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace puppetry::eval

namespace puppetry::eval {

/// Family of a motion for choosing hybrid donors: idle, walk, run, jump.
inline int motion_family(const std::string& m) {
  if (m.rfind("walk", 0) == 0) return 1;
  if (m.rfind("run", 0) == 0) return 2;
  if (m.rfind("jump", 0) == 0) return 3;
  return 0;
}

/// Results of the hybrid-window experiment.
struct HybridScores {
  long windows = 0;
  long hc_with_part = 0;   ///< HC, and the replaced part is performer-driven
  long exactly_part = 0;   ///< ... and it is the only performer-driven part
  long dm = 0, mc = 0;
  long host_motion = 0;    ///< the recognised motion is still the host's
  long host_hc_with_part = 0;  ///< HC with the part among windows whose motion is still the host's
  /// Distinct hybrids: the replacement moved the part's features (standardised, the fold's
  /// model) further from the host's own part than the host's part is from the nearest same-motion
  /// window of another subject. The others are indistinguishable from a new performer doing the
  /// host motion (the donor's limb moves like the host's), where MC is the right answer.
  long distinct = 0, distinct_hc_with_part = 0;
  double hc_share() const { return windows ? double(hc_with_part) / windows : 0.0; }
  double distinct_hc_share() const { return distinct ? double(distinct_hc_with_part) / distinct : 0.0; }
};

/// Replaces body part `part` of frames[first..last] of clip `host` by the same part of clip
/// `donor` (frames donor_first..), in the root's heading frame, into `out`.
inline void make_hybrid(const DatabaseClip& host, int first, int last, const DatabaseClip& donor, int donor_first, int part,
                        std::vector<TrackerFrame>& out) {
  out.clear();
  const JointMask joints = body_part_joints(part);
  for (int t = first; t <= last; ++t) {
    TrackerFrame h = host.frames[static_cast<std::size_t>(t)];
    const TrackerFrame& d = donor.frames[static_cast<std::size_t>(donor_first + (t - first))];
    const double yh = HeadingFeatures::heading_yaw(h), yd = HeadingFeatures::heading_yaw(d);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yh - yd, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d hr = h.position[kTorso], dr = d.position[kTorso];
    for (int j = 0; j < kTrackerJointCount; ++j)
      if (joints & (JointMask(1) << j)) h.position[j] = hr + R * (d.position[j] - dr);
    out.push_back(h);
  }
}

/// Hybrid windows from real clips: for `samples` labelled host windows (evenly spread), body part
/// `part` is replaced by the same part of a window of another clip whose motion is of another
/// family (idle / walk / run / jump); the recogniser is trained without the host's and the
/// donor's clips. Counts HC with that part performer-driven.
inline HybridScores evaluate_hybrid(LoadedData& data, const RecogniserConfig& cfg, int part, int samples, unsigned seed = 1) {
  auto& db = data.db;
  const int W = FeatureWindow::frames_for(cfg.window_ms, db.rate);
  if (db.features.parts != cfg.parts) {
    db.features = HeadingFeatures(cfg.parts, db.rate);
    db.window_frames = 0;
  }
  if (db.window_frames != W) db.build_windows(W);
  std::vector<int> hosts;  // database clips only (not --mimicry examples)
  auto performer = [&](int clip) {
    return clip < static_cast<int>(data.performer_clip.size()) && data.performer_clip[static_cast<std::size_t>(clip)];
  };
  for (int w = 0; w < static_cast<int>(db.windows.size()); ++w)
    if (db.windows[static_cast<std::size_t>(w)].label >= 0 && !performer(db.windows[static_cast<std::size_t>(w)].clip)) hosts.push_back(w);
  HybridScores s;
  if (hosts.empty()) return s;
  unsigned rng = seed * 2654435761u + 12345u;
  auto next = [&]() { rng = rng * 1664525u + 1013904223u; return rng >> 8; };
  std::vector<TrackerFrame> frames;
  std::vector<double> raw(static_cast<std::size_t>(db.features.dims()));
  // One donor clip per host clip (another family), one model per host clip trained without both.
  const int C = static_cast<int>(db.clips.size());
  std::vector<std::vector<int>> by_clip(static_cast<std::size_t>(C));
  for (int w : hosts) by_clip[static_cast<std::size_t>(db.windows[static_cast<std::size_t>(w)].clip)].push_back(w);
  int host_clips = 0;
  for (const auto& v : by_clip) host_clips += v.empty() ? 0 : 1;
  const int per_clip = std::max(1, (samples + host_clips - 1) / host_clips);
  for (int c = 0; c < C; ++c) {
    const auto& hw = by_clip[static_cast<std::size_t>(c)];
    if (hw.empty()) continue;
    std::vector<int> donors;
    for (int tries = 0; tries < 4000 && static_cast<int>(donors.size()) < per_clip; ++tries) {
      const int x = hosts[next() % hosts.size()];
      const WindowInfo& d = db.windows[static_cast<std::size_t>(x)];
      if (d.clip == c) continue;
      if (!donors.empty() && d.clip != db.windows[static_cast<std::size_t>(donors[0])].clip) continue;
      donors.push_back(x);
    }
    // hosts of this clip whose family differs from the donor clip's windows
    std::vector<int> train;
    const int donor_clip = donors.empty() ? -1 : db.windows[static_cast<std::size_t>(donors[0])].clip;
    for (int w = 0; w < static_cast<int>(db.windows.size()); ++w) {
      const WindowInfo& x = db.windows[static_cast<std::size_t>(w)];
      if (x.label >= 0 && x.clip != c && x.clip != donor_clip) train.push_back(w);
    }
    if (train.empty()) continue;
    auto trained = std::make_shared<RecogniserModel>(train_recogniser(db, train, cfg));
    performer_step_floors(*trained, db, data.performer_clip);
    if (data.has_performer_clips()) calibrate_performer_thresholds(*trained, db, data.performer_clip);
    Recogniser<> rec{std::shared_ptr<const RecogniserModel>(trained)};
    const double step = double(hw.size()) / per_clip;
    for (int i = 0; i < per_clip && i < static_cast<int>(donors.size()); ++i) {
      const WindowInfo& h = db.windows[static_cast<std::size_t>(hw[static_cast<std::size_t>(i * step)])];
      // a donor window of another family from the donor clip
      int donor = -1;
      const int fam = motion_family(db.motions[static_cast<std::size_t>(h.label)]);
      for (int w : hosts) {
        const WindowInfo& d = db.windows[static_cast<std::size_t>(w)];
        if (d.clip == donor_clip && motion_family(db.motions[static_cast<std::size_t>(d.label)]) != fam && (next() % 4 == 0 || donor < 0)) donor = w;
      }
      if (donor < 0) continue;
      const WindowInfo& d = db.windows[static_cast<std::size_t>(donor)];
      make_hybrid(db.clips[static_cast<std::size_t>(h.clip)], h.first, h.last, db.clips[static_cast<std::size_t>(d.clip)], d.first, part, frames);
      db.features.compute_range([&](int t) -> const TrackerFrame& { return frames[static_cast<std::size_t>(t)]; }, W, db.rate, raw.data());
      Intention it;
      std::vector<double> praw;
      part_raw_of(*trained, [&](int t) -> const TrackerFrame& { return frames[static_cast<std::size_t>(t)]; }, W, db.rate, praw);
      rec.recognise(raw.data(), praw.empty() ? nullptr : praw.data(), it);
      // distinct hybrid? change of the part vs the host part's nearest same-motion window of another subject
      bool distinct;
      {
        const int hw_i = hw[static_cast<std::size_t>(i * step)];
        // always over the search features (standardised by the fold's model), whatever the part rule
        std::vector<float> zh(raw.size()), zr(raw.size());
        trained->space.standardise(db.raw.col(hw_i).data(), zh.data());
        trained->space.standardise(raw.data(), zr.data());
        std::vector<int> dims;
        for (int dd = 0; dd < trained->space.in_dims; ++dd)
          if (trained->features.part_of(dd) == part) dims.push_back(dd);
        auto dist_to = [&](const float* a, const float* b) {
          double t = 0;
          for (int dd : dims) t += double(a[dd] - b[dd]) * (a[dd] - b[dd]);
          return t;
        };
        const double change = dist_to(zh.data(), zr.data());
        double genuine = std::numeric_limits<double>::infinity();
        const int b = trained->class_begin[static_cast<std::size_t>(h.label)], e = trained->class_end[static_cast<std::size_t>(h.label)];
        for (int j = b; j < e; ++j)
          if (db.windows[static_cast<std::size_t>(trained->db_window[static_cast<std::size_t>(j)])].subject != h.subject)
            genuine = std::min(genuine, dist_to(zh.data(), trained->Z.col(j).data()));
        if (!std::isfinite(genuine))
          for (int j = b; j < e; ++j) genuine = std::min(genuine, dist_to(zh.data(), trained->Z.col(j).data()));
        distinct = change > genuine;
      }
      ++s.windows;
      if (it.mode == Mode::DM) ++s.dm;
      if (it.mode == Mode::MC) ++s.mc;
      if (it.motion == h.label) ++s.host_motion;
      if (distinct) ++s.distinct;
      if (it.mode == Mode::HC && (it.user_parts & (1u << part))) {
        ++s.hc_with_part;
        if (distinct) ++s.distinct_hc_with_part;
        if (it.motion == h.label) ++s.host_hc_with_part;
        if (it.user_parts == BodyPartMask(1u << part)) ++s.exactly_part;
      }
    }
  }
  return s;
}

}  // namespace puppetry::eval

#include <puppetry/recognition/intention_filter.hpp>

namespace puppetry::eval {

/// Streaming run (the runtime path: Recogniser::push frame by frame, then IntentionFilter) over
/// every clip with a subject-held-out model. Decision changes per second and accuracy of the
/// motion over labelled windows, raw and filtered.
struct StreamScores {
  double seconds = 0;           ///< streamed time with a full window
  long raw_changes = 0, filtered_changes = 0;
  long windows = 0, raw_correct = 0, filtered_correct = 0;
  long raw_dm = 0, filtered_dm = 0;
  double us_per_frame = 0;      ///< mean Recogniser::push time
};

inline bool same_decision(const Intention& a, const Intention& b) {
  return a.mode == b.mode && a.motion == b.motion && (a.mode != Mode::HC || a.user_parts == b.user_parts);
}

inline StreamScores evaluate_stream(LoadedData& data, const RecogniserConfig& cfg, const IntentionFilterOptions& fopt) {
  auto& db = data.db;
  const int W = FeatureWindow::frames_for(cfg.window_ms, db.rate);
  if (db.features.parts != cfg.parts) {
    db.features = HeadingFeatures(cfg.parts, db.rate);
    db.window_frames = 0;
  }
  if (db.window_frames != W) db.build_windows(W);
  StreamScores s;
  std::uint64_t one_shot = 0;
  for (std::size_t m = 0; m < db.motions.size(); ++m)
    if (db.motions[m].rfind("jump", 0) == 0) one_shot |= std::uint64_t(1) << m;
  double push_seconds = 0;
  long pushes = 0;
  for (int subj = 0; subj < static_cast<int>(db.subjects.size()); ++subj) {
    bool any_test = false;
    for (std::size_t c = 0; c < db.clips.size(); ++c)
      any_test = any_test || (data.clip_test[c] && db.clips[c].subject == db.subjects[static_cast<std::size_t>(subj)]);
    if (!any_test) continue;  // e.g. the persons of --mimicry examples (training only)
    std::vector<int> train;
    for (int w = 0; w < static_cast<int>(db.windows.size()); ++w) {
      const WindowInfo& x = db.windows[static_cast<std::size_t>(w)];
      if (x.label >= 0 && x.subject != subj && data.clip_train[static_cast<std::size_t>(x.clip)]) train.push_back(w);
    }
    if (train.empty()) continue;
    auto trained = std::make_shared<RecogniserModel>(train_recogniser(db, train, cfg));
    performer_step_floors(*trained, db, data.performer_clip);
    if (data.has_performer_clips()) calibrate_performer_thresholds(*trained, db, data.performer_clip);
    Recogniser<> rec{std::shared_ptr<const RecogniserModel>(trained)};
    for (std::size_t c = 0; c < db.clips.size(); ++c) {
      const DatabaseClip& clip = db.clips[c];
      if (clip.subject != db.subjects[static_cast<std::size_t>(subj)] || !data.clip_test[c]) continue;
      rec.reset();
      IntentionFilter filter(fopt, one_shot);
      Intention prev_raw, prev_f;
      bool have = false;
      for (int k = 0; k < static_cast<int>(clip.frames.size()); ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const Intention raw = rec.push(clip.frames[static_cast<std::size_t>(k)]);
        push_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++pushes;
        if (k < W - 1) continue;
        const Intention f = filter.update(raw, 1.0 / db.rate);
        s.seconds += 1.0 / db.rate;
        if (have) {
          if (!same_decision(raw, prev_raw)) ++s.raw_changes;
          if (!same_decision(f, prev_f)) ++s.filtered_changes;
        }
        prev_raw = raw;
        prev_f = f;
        have = true;
        // the window ending at frame k
        const int wi = [&]() {
          for (int w = 0; w < static_cast<int>(db.windows.size()); ++w)
            if (db.windows[static_cast<std::size_t>(w)].clip == static_cast<int>(c) && db.windows[static_cast<std::size_t>(w)].last == k) return w;
          return -1;
        }();
        if (wi < 0 || db.windows[static_cast<std::size_t>(wi)].label < 0) continue;
        const int truth = db.windows[static_cast<std::size_t>(wi)].label;
        ++s.windows;
        if (raw.motion == truth) ++s.raw_correct;
        if (f.motion == truth) ++s.filtered_correct;
        if (raw.mode == Mode::DM) ++s.raw_dm;
        if (f.mode == Mode::DM) ++s.filtered_dm;
      }
    }
  }
  s.us_per_frame = pushes ? 1e6 * push_seconds / pushes : 0.0;
  return s;
}

}  // namespace puppetry::eval
