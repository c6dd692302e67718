// puppetry — MotionDatabase (offline, paper Sect. 4.1 / Fig. 2 pre-processing): database clips
// resampled to the tracker rate, turned into TrackerFrames, labelled per frame, and every
// window's feature vector with its labels; plus FeatureSpace, the standardisation (one scale
// per feature block), block weights and optional PCA fitted on a chosen set of windows.
#pragma once

#include <puppetry/core/clip.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/recognition/feature_window.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace puppetry {

/// Frame labels: a motion index >= 0, or one of these.
enum : int { kLabelNone = -1 /* not scored, not trained: other rows, unknown segments */, kLabelStraddle = -2 };

/// One labelled frame range of a clip, 1-based inclusive in the clip's own frames (the INDEX.tsv
/// `segments` column: "idle:1-71;jump:72-272").
struct LabelSegment {
  std::string cls;
  int first = 1;
  int last = 1;
};

/// Per source frame: motion label and whether the frame lies in material outside the database.
/// Semantics (INDEX.tsv): with segments, a frame takes its segment's class; a `jump` segment
/// takes the row's own jump class; `other` segments are outside the database (negatives);
/// frames in no segment, and every frame of a row whose class is `other:...`, are unlabelled;
/// a row without segments is wholly its class. Unknown class names are unlabelled.
inline void label_source_frames(const std::vector<std::string>& motions, const std::string& row_class,
                                const std::vector<LabelSegment>& segments, int source_frames,
                                std::vector<int>& label, std::vector<std::uint8_t>& outside) {
  auto motion_index = [&](const std::string& c) {
    for (std::size_t i = 0; i < motions.size(); ++i)
      if (motions[i] == c) return static_cast<int>(i);
    return static_cast<int>(kLabelNone);
  };
  const bool row_other = row_class.rfind("other", 0) == 0;
  const bool row_jump = row_class.rfind("jump", 0) == 0;
  const int row_motion = row_other ? kLabelNone : motion_index(row_class);
  label.assign(static_cast<std::size_t>(std::max(0, source_frames)), segments.empty() ? row_motion : kLabelNone);
  outside.assign(label.size(), (segments.empty() && row_other) ? 1 : 0);
  for (const auto& s : segments) {
    const int a = std::max(1, s.first), b = std::min(source_frames, s.last);
    int l = kLabelNone;
    std::uint8_t out = 0;
    if (s.cls == "other" || s.cls.rfind("other:", 0) == 0) out = 1;
    else if (row_other) l = kLabelNone;
    else if (s.cls == "jump") l = row_jump ? row_motion : kLabelNone;
    else l = motion_index(s.cls);
    for (int f = a; f <= b; ++f) {
      label[static_cast<std::size_t>(f - 1)] = l;
      outside[static_cast<std::size_t>(f - 1)] = out;
    }
  }
}

/// A database clip as the recogniser sees it: TrackerFrames at the tracker rate plus labels.
struct DatabaseClip {
  std::string name;     ///< e.g. "16_15"
  std::string subject;  ///< e.g. "16"
  std::string row_class;
  int motion = kLabelNone;  ///< the row's motion (kLabelNone for other:... rows)
  double source_fps = 120.0;
  std::vector<TrackerFrame> frames;  ///< at MotionDatabase::rate
  std::vector<int> source_label;     ///< per source frame (see label_source_frames)
  std::vector<std::uint8_t> source_outside;
  /// Mocap the performer mimics in place (add_clip): feature sets with in_place_features()
  /// (HeadingFeatures: the root travel block) get it applied. Tracker examples (add_frames) keep
  /// the root travel they were recorded with.
  bool in_place = false;
};

namespace detail {
template <class F, class = void>
struct has_in_place_features : std::false_type {};
template <class F>
struct has_in_place_features<F, std::void_t<decltype(std::declval<const F&>().in_place_features(static_cast<double*>(nullptr)))>>
    : std::true_type {};
}  // namespace detail

/// One window: tracker frames [first, last] of a clip.
struct WindowInfo {
  int clip = 0;
  int subject = 0;  ///< index into MotionDatabase::subjects
  int first = 0;
  int last = 0;
  int label = kLabelNone;  ///< motion when every source frame it spans has that label; else kLabelNone/kLabelStraddle
  bool outside = false;    ///< every source frame it spans is outside the database (an `other` segment)
  double time = 0.0;       ///< time in the clip of the last frame, seconds
};

/// The offline database: clips as TrackerFrames, and every window's raw features (one column each).
template <class Features>
struct MotionDatabase {
  std::vector<std::string> motions;   ///< motion names, index = motion id
  std::vector<std::string> subjects;  ///< subject names
  std::vector<DatabaseClip> clips;
  double rate = 30.0;                 ///< tracker rate, Hz
  int window_frames = 0;
  Features features;
  std::vector<WindowInfo> windows;
  Eigen::MatrixXd raw;  ///< features.dims() x windows.size()

  MotionDatabase(std::vector<std::string> motion_names, Features f, double rate_hz = 30.0)
      : motions(std::move(motion_names)), rate(rate_hz), features(std::move(f)) {
    if (!(rate > 0) || !std::isfinite(rate)) throw Error("MotionDatabase: invalid tracker rate");
  }

  int motion_index(const std::string& n) const {
    for (std::size_t i = 0; i < motions.size(); ++i)
      if (motions[i] == n) return static_cast<int>(i);
    return -1;
  }

  /// Adds a clip: resampled to `rate`, posed through cmu_map / pose_to_tracker (or `map` when
  /// given), labelled from the row's class and segments. Throws puppetry::Error naming the clip
  /// and frame on non-finite data.
  void add_clip(const Clip& clip, const std::string& subject, const std::string& row_class,
                const std::vector<LabelSegment>& segments, const JointMap* map = nullptr) {
    clip.validate();
    if (clip.frame_count() < 1) throw Error("clip '" + clip.name + "' has no frames");
    DatabaseClip c;
    c.name = clip.name;
    c.subject = subject;
    c.row_class = row_class;
    c.source_fps = clip.fps;
    c.in_place = true;
    c.motion = row_class.rfind("other", 0) == 0 ? kLabelNone : motion_index(row_class);
    label_source_frames(motions, row_class, segments, clip.frame_count(), c.source_label, c.source_outside);
    const Clip r = std::abs(clip.fps - rate) < 1e-9 ? clip : clip.resampled(rate);
    const JointMap m = map ? *map : cmu_map(clip.skeleton);
    c.frames.resize(static_cast<std::size_t>(r.frame_count()));
    for (int k = 0; k < r.frame_count(); ++k) {
      pose_to_tracker(r.skeleton, r.frames[k], m, k / rate, c.frames[k]);
      for (int j = 0; j < c.frames[k].joint_count; ++j) {
        c.frames[k].confidence[j] = 1.0f;
        if (!c.frames[k].position[j].allFinite())
          throw Error("clip '" + clip.name + "' frame " + std::to_string(k + 1) + ": non-finite joint " +
                      tracker_joint_name(j));
      }
    }
    if (std::find(subjects.begin(), subjects.end(), subject) == subjects.end()) subjects.push_back(subject);
    clips.push_back(std::move(c));
  }

  /// Adds a clip already given as TrackerFrames at `rate` (one label for all frames).
  void add_frames(const std::string& name, const std::string& subject, int motion, std::vector<TrackerFrame> frames,
                  bool outside = false) {
    DatabaseClip c;
    c.name = name;
    c.subject = subject;
    c.motion = motion;
    c.row_class = motion >= 0 && motion < static_cast<int>(motions.size()) ? motions[motion] : "other";
    c.source_fps = rate;
    c.frames = std::move(frames);
    c.source_label.assign(c.frames.size(), motion);
    c.source_outside.assign(c.frames.size(), outside ? 1 : 0);
    if (std::find(subjects.begin(), subjects.end(), subject) == subjects.end()) subjects.push_back(subject);
    clips.push_back(std::move(c));
  }

  /// Source frame index (0-based) of tracker frame k of clip c.
  int source_frame(const DatabaseClip& c, int k) const {
    const int n = static_cast<int>(c.source_label.size());
    const int s = static_cast<int>(std::lround(k * c.source_fps / rate));
    return std::clamp(s, 0, n - 1);
  }

  /// Computes every window of `frames_per_window` frames of every clip (window ending at each
  /// frame from frames_per_window-1 on). Throws when no clip is long enough, naming the clip.
  void build_windows(int frames_per_window) {
    if (frames_per_window < 2) throw Error("MotionDatabase: a window needs at least 2 frames");
    window_frames = frames_per_window;
    windows.clear();
    for (std::size_t ci = 0; ci < clips.size(); ++ci) {
      const DatabaseClip& c = clips[ci];
      const int n = static_cast<int>(c.frames.size());
      const int subj = static_cast<int>(std::find(subjects.begin(), subjects.end(), c.subject) - subjects.begin());
      for (int e = frames_per_window - 1; e < n; ++e) {
        WindowInfo w;
        w.clip = static_cast<int>(ci);
        w.subject = subj;
        w.first = e - frames_per_window + 1;
        w.last = e;
        w.time = e / rate;
        const int s0 = source_frame(c, w.first), s1 = source_frame(c, w.last);
        int l = c.source_label[static_cast<std::size_t>(s0)];
        bool out = true;
        for (int s = s0; s <= s1; ++s) {
          if (c.source_label[static_cast<std::size_t>(s)] != l) l = kLabelStraddle;
          if (!c.source_outside[static_cast<std::size_t>(s)]) out = false;
        }
        w.label = l;
        w.outside = out;
        windows.push_back(w);
      }
    }
    if (windows.empty()) {
      std::string longest;
      int best = 0;
      for (const auto& c : clips)
        if (static_cast<int>(c.frames.size()) > best) { best = static_cast<int>(c.frames.size()); longest = c.name; }
      throw Error("MotionDatabase: a window of " + std::to_string(frames_per_window) +
                  " frames is longer than every clip (longest: '" + longest + "', " + std::to_string(best) + " frames)");
    }
    raw.resize(features.dims(), static_cast<Eigen::Index>(windows.size()));
    for (std::size_t wi = 0; wi < windows.size(); ++wi) {
      const WindowInfo& w = windows[wi];
      const DatabaseClip& c = clips[static_cast<std::size_t>(w.clip)];
      features.compute_range([&](int i) -> const TrackerFrame& { return c.frames[static_cast<std::size_t>(w.first + i)]; },
                             frames_per_window, rate, raw.col(static_cast<Eigen::Index>(wi)).data());
      if constexpr (detail::has_in_place_features<Features>::value)
        if (c.in_place) features.in_place_features(raw.col(static_cast<Eigen::Index>(wi)).data());
      if (!raw.col(static_cast<Eigen::Index>(wi)).allFinite())
        throw Error("clip '" + c.name + "' window ending at frame " + std::to_string(w.last + 1) + ": non-finite feature");
    }
  }

  /// True when windows a and b share a frame of the same clip.
  bool overlap(int a, int b) const {
    const WindowInfo& A = windows[static_cast<std::size_t>(a)];
    const WindowInfo& B = windows[static_cast<std::size_t>(b)];
    return A.clip == B.clip && A.first <= B.last && B.first <= A.last;
  }
};

/// Standardisation + block weights + optional PCA, fitted on a set of windows (DESIGN.md item 6:
/// one scale per feature block, root terms weighted up, PCA to ~16 dims; no whitening).
/// z = (x - mean) .* scale (scale = weight of the block / its pooled standard deviation);
/// y = basis^T z. standardise()/project() do not allocate.
struct FeatureSpace {
  Eigen::VectorXd mean;
  Eigen::VectorXd scale;
  Eigen::MatrixXf basis;  ///< dims x out_dims; empty = identity (no PCA)
  int in_dims = 0;
  int out_dims = 0;

  /// `block_of[d]` is the block of dim d, `block_weight[b]` its weight; `per_block` pools one
  /// standard deviation per block (else one per dimension); `pca_dims` <= 0 keeps all dims.
  template <class Cols>
  void fit(const Eigen::MatrixXd& raw, const Cols& cols, const std::vector<int>& block_of,
           const std::vector<double>& block_weight, bool per_block, int pca_dims) {
    in_dims = static_cast<int>(raw.rows());
    if (cols.empty()) throw Error("FeatureSpace: no training windows");
    if (static_cast<int>(block_of.size()) != in_dims) throw Error("FeatureSpace: block list size mismatch");
    const double n = static_cast<double>(cols.size());
    mean = Eigen::VectorXd::Zero(in_dims);
    for (int c : cols) mean += raw.col(c);
    mean /= n;
    Eigen::VectorXd var = Eigen::VectorXd::Zero(in_dims);
    for (int c : cols) var += (raw.col(c) - mean).cwiseAbs2();
    var /= n;
    int blocks = 0;
    for (int b : block_of) blocks = std::max(blocks, b + 1);
    std::vector<double> bsum(static_cast<std::size_t>(blocks), 0.0), bcnt(static_cast<std::size_t>(blocks), 0.0);
    for (int d = 0; d < in_dims; ++d) { bsum[block_of[d]] += var[d]; bcnt[block_of[d]] += 1; }
    scale.resize(in_dims);
    for (int d = 0; d < in_dims; ++d) {
      const int b = block_of[d];
      const double sd = std::sqrt(per_block ? bsum[b] / bcnt[b] : var[d]);
      const double w = b < static_cast<int>(block_weight.size()) ? block_weight[b] : 1.0;
      scale[d] = sd > 1e-9 ? w / sd : 0.0;
    }
    if (pca_dims <= 0 || pca_dims >= in_dims) {
      basis.resize(0, 0);
      out_dims = in_dims;
      return;
    }
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(in_dims, in_dims);
    Eigen::VectorXd z(in_dims);
    for (int c : cols) {
      z = (raw.col(c) - mean).cwiseProduct(scale);
      cov.selfadjointView<Eigen::Lower>().rankUpdate(z);
    }
    cov = cov.selfadjointView<Eigen::Lower>();
    cov /= n;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
    if (es.info() != Eigen::Success) throw Error("FeatureSpace: PCA failed");
    out_dims = pca_dims;
    basis = es.eigenvectors().rightCols(pca_dims).rowwise().reverse().cast<float>();
  }

  void standardise(const double* x, float* z) const {
    for (int d = 0; d < in_dims; ++d) z[d] = static_cast<float>((x[d] - mean[d]) * scale[d]);
  }
  void project(const float* z, float* y) const {
    if (basis.size() == 0) {
      for (int d = 0; d < in_dims; ++d) y[d] = z[d];
      return;
    }
    Eigen::Map<const Eigen::VectorXf> Z(z, in_dims);
    Eigen::Map<Eigen::VectorXf> Y(y, out_dims);
    Y.noalias() = basis.transpose() * Z;
  }
};

}  // namespace puppetry
