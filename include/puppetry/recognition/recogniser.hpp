// puppetry — Recogniser: the data-driven default intention recogniser (paper Sect. 4.4 / Eq. 5
// re-read per DESIGN.md item 6): k nearest windows of the whole database in a compact
// standardised feature space, class-balanced voting for the motion under a table of
// part hypotheses (the paper's powerset idea, Sect. 4.3), and DM / HC / MC decided per body part
// against thresholds calibrated on the training windows themselves (docs/recognition.md).
#pragma once

#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/intention.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/detail/header_only.hpp>
#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/step_evidence.hpp>
#include <puppetry/recognition/arm_swing.hpp>
#include <puppetry/recognition/motion_database.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

namespace puppetry {

/// Parameters of the default recogniser. Defaults are the measured best on the CMU clips
/// (docs/reproducing-the-paper.md says how each was measured).
struct RecogniserConfig {
  /// Window length (the lever that mattered most). The one source of it: train_recogniser
  /// requires the database's windows to be FeatureWindow::frames_for(window_ms, db.rate) frames.
  double window_ms = 512.0;
  int parts = 1;               ///< HeadingFeatures sub-windows
  double root_weight = 10.0;   ///< weight of the yaw-rate and vertical-velocity blocks
  double vspeed_weight = 10.0; ///< weight of the vertical-speed block (mean |v_y| of the root)
  double speed_weight = 2.0;   ///< weight of the per-joint speed block (paper Eq. 2 magnitudes)
  /// Weight of the root travel-speed block (HeadingFeatures kBlockTravel: the horizontal root
  /// displacement over the window / its duration). 0 = off, the default: the CMU path and a
  /// performer who only mimics locomotion in place do not use it (CMU walks travel at ~1.3 m/s,
  /// mimicry on the spot does not travel). performer_recogniser_config() (performer_examples.hpp)
  /// turns it on for training sets that hold tracker examples recorded the way the performer
  /// moves (real walks travel, jogging on the spot does not): docs/performer-space.md.
  double travel_weight = 0.0;
  bool per_block_scale = true; ///< one standard deviation per feature block (else per dimension)
  int pca_dims = 16;           ///< PCA dimensions of the search space (<= 0: none)
  int k = 9;                   ///< neighbours voting
  double balance = 0.5;        ///< vote weight (n_max / n_class)^balance; 0 = plain majority
  int part_candidates = 8;     ///< nearest windows of the recognised motion the body parts are compared with
  double percentile = 0.75;    ///< HC threshold = this quantile of calibration per-part distances (0.90 with the whole-window rule)
  double dm_percentile = 0.99; ///< DM threshold (a part counts towards DM beyond it), a looser quantile
  double slack = 1.0;          ///< thresholds multiplied by this
  /// Body parts HC may hand to the performer. Head and torso (the torso part holds the root's
  /// yaw-rate and vertical terms) differ most between subjects, so by default they only count
  /// towards DM: measured on CMU subject-LOO they were "out" in ~10 % of genuine windows.
  BodyPartMask hc_parts = BodyPartMask((1u << kBodyLeftArm) | (1u << kBodyRightArm) | (1u << kBodyLeftLeg) | (1u << kBodyRightLeg));
  int dm_out_parts = 4;        ///< DM when at least this many of the 6 body parts are out of threshold
  /// Calibration neighbours come from another subject (when the motion has two in training),
  /// else another clip, else a non-overlapping window of the same clip.
  enum Calibrate { kAcrossSubject = 0, kAcrossClip = 1, kAcrossWindow = 2 } calibrate = kAcrossSubject;
  int max_calibration_windows = 3000;  ///< calibration subsample (evenly strided)
  /// Per-part thresholds relative to each matched window's own spread (its distance to the
  /// nearest windows of its motion from another subject), rather than one per motion and part.
  bool local_scale = false;
  int search_every = 1;        ///< search every n-th frame (1 = every frame); in between the last result holds
  /// Per-part candidates chosen by the rest of the body (0 = off: every part is compared with the
  /// motion's `part_candidates` nearest whole windows). When > 0, among the recognised motion's
  /// `part_pool` nearest windows each body part is compared with the `part_candidates` nearest
  /// over the *other* parts' dimensions: a performer-driven limb cannot choose its own
  /// candidates, and the phase of the rest of the body decides which windows it has to match.
  /// Calibration (train_recogniser, calibrate_performer_thresholds) uses the same rule.
  int part_pool = 32;
  /// Sub-windows of the features the body parts are compared over (1 = the search features).
  /// With n > 1 each part is compared over HeadingFeatures(n) (its joints' mean positions,
  /// velocities and speeds in n consecutive sub-windows, standardised like the search features,
  /// no PCA), so a limb's phase within the window counts; the motion search keeps `parts`.
  int part_subwindows = 5;
  /// Part-hypothesis vote (issue 12, after the paper's powerset of body parts, Sect. 4.3; the
  /// rule and its measurements: docs/recognition.md). Each entry is a hypothesis "these body parts
  /// are the performer's"; entry 0 must be the empty set: its motion is the whole-body k-NN vote.
  /// For every other hypothesis H the motion is voted (class-balanced, k nearest) over the
  /// dimensions of the parts *not* in H, among each motion's `vote_pool` nearest windows. Two
  /// motions are then explained part by part (the part rule above): the whole-body vote's and the
  /// other motion proposed by the most hypotheses. Cost of an explanation = sum over the six parts
  /// of d_p / HC threshold_p, a part beyond its threshold costing `part_penalty` (it is the
  /// performer's); the hypotheses' motion pays `switch_margin` on top (`limb_cost`: another
  /// cost). Lowest cost wins; DM when both have `dm_out_parts` parts beyond their DM thresholds.
  /// {0} alone = the whole-body vote.
  std::vector<BodyPartMask> hypotheses = default_hypotheses();
  /// Per motion, the nearest windows (whole-body search features) the hypotheses vote among.
  int vote_pool = 16;
  /// Cost of a performer part when the proposed motions are compared (a clip-driven part costs
  /// its distance in units of its HC threshold, <= 1). >= kBodyPartCount: fewest parts out first.
  double part_penalty = 1.0;
  /// A motion proposed by a hypothesis replaces the whole-body vote's only when its cost is lower
  /// by more than this.
  double switch_margin = 0.5;
  /// Speed (issue 12 item 4): the other hypotheses are not voted when the whole-body vote's
  /// motion explains the window with no part out at a cost <= this (they are always skipped at a
  /// cost <= switch_margin, where they cannot change the decision). 0 = the full vote wherever
  /// it can matter; 6 (an MC cost is at most 6 parts x 1) = skip on every MC window. 1, the
  /// default: the same figures as 0 on CMU segment-LOO, subject-LOO, --hybrid 60 and the Kinect
  /// LOSO with examples (6 costs the Kinect jogging 0.6 points; docs/recognition.md).
  double mc_skip_cost = 1.0;
  /// The explanation cost over the limbs in a unit shared by the motions (issue 12, opt-in, off
  /// by default): the sum over `hc_parts` only (head and torso count towards DM alone) of
  /// d_p / sqrt(threshold_{m,p} x the median over motions of threshold_{.,p}), a part beyond its
  /// HC threshold still costing `part_penalty`. With per-motion units a motion with loose
  /// thresholds (the Kinect jogging examples) explains a standing performer's legs more cheaply
  /// than idle does. Measured (docs/recognition.md): Kinect LOSO with examples, standing waves ->
  /// legs idle 44.7 -> 60.1 %, CMU --hybrid 60 82.3 -> 83.3 %; but the clip database in tracker
  /// space (--tracker-space) walks -> MC walk 75.8 -> 64.4 %, hence not the default.
  bool limb_cost = false;
  /// Step evidence (issue 12, opt-in, 0 = off; step_evidence.hpp): waving arms look like running
  /// arms, so a motion that hands an arm to the performer must be confirmed by the legs. Per
  /// motion, its floor is this quantile of step_speed() (how fast the knees and the feet move
  /// against each other) over its training windows; the stillest motion (the lowest median step
  /// speed) and every motion whose median is at most the stillest's 90th percentile (idle beside
  /// a jump) have none. Motions with performer-space examples get their floor from those instead
  /// (performer_step_floors(): 0.8 x their median, performer_examples.hpp). The rule applies where
  /// the hypotheses are voted (the whole body is not explained at a cost <= mc_skip_cost), the
  /// whole-body vote's explanation hands an arm to the performer (or fails) and the window's root
  /// does not travel (HeadingFeatures' travel block 0). There, a motion whose floor the window's
  /// step speed is under (a) is not accepted as an explanation that hands an arm to the performer
  /// and (b) gets no vote from the other hypotheses; when the whole-body motion is so ruled out,
  /// every motion a hypothesis proposes is explained and the cheapest kept. A standing sway or a
  /// tracker's whole-body jitter moves both legs together and is no step. Measured
  /// (docs/performer-space.md; 0.35, 0.8 and the gate chosen on those evaluations): Kinect LOSO
  /// with examples, standing waves -> legs idle 44.7 -> 91.0 %, waves 79.7 -> 81.3 %, jogging,
  /// walks, standing unchanged; demo agreement 87.8 -> 88.0 % / 86.8 -> 87.8 % (shipped / CMU
  /// database). The default since 2026-12-18 #5 (0 switches it off); its costs: the demo's
  /// walk-and-wave row with exactly the right arm 95.7 -> 93.3 % (shipped database), its median
  /// lag 0.40 -> 0.43 s, --tracker-space standing idle 88.5 -> 88.0 %.
  double step_quantile = 0.35;
  /// HC thresholds set against spliced parts (issue 12, opt-in, off by default): per motion and
  /// part, the calibration windows (the `percentile` quantile's samples) are also scored with that
  /// part's features taken from two windows of another motion family (the name before '_': idle,
  /// walk, run, jump); threshold = the `contrast_miss` quantile of those spliced distances (a
  /// share contrast_miss of spliced parts stays inside), kept within the genuine distances'
  /// quantiles [contrast_low, contrast_high]. The `percentile` quantile when off. Measured
  /// (docs/recognition.md; values chosen on that evaluation): CMU --hybrid 60 82.3 -> 88.2 % HC
  /// with the part, but HC on genuine subject-LOO windows 21.5 -> 44.3 % and the demo's
  /// walk-and-wave 95.7 -> 71.0 %, hence not the default.
  bool contrast_thresholds = false;
  double contrast_miss = 0.02; ///< share of spliced parts the threshold may leave inside
  double contrast_low = 0.3;   ///< lowest quantile of the genuine distances the threshold may take
  double contrast_high = 0.75; ///< highest (the default `percentile`: never looser than it)
  /// Floor (m/s) of the root travel block's standard deviation when travel_weight > 0 (0 = none,
  /// the default): its scale is travel_weight / max(sd, travel_sd_floor). On a training set where
  /// almost nothing travels (database mocap in place, performers on the spot) the pooled sd is
  /// ~1.4-2 mm/s, so 3 cm/s of torso travel beyond the dead zone (a performer leaning into a
  /// jump's crouch) is ~650 sd and outweighs every other feature: the nearest windows are then the
  /// few training windows that travel at all (docs/latency.md "The jump row with the CMU
  /// clips"). Real walks in training (Kinect examples) give 0.08-0.09 m/s, tracker copies
  /// 0.9 m/s. puppet_recogniser_config() with performer examples sets 0.1.
  double travel_sd_floor = 0.0;
  /// Arm swing in step with the legs (issue 12, opt-in, 0 = off; arm_swing.hpp): a walking or
  /// running arm swings forward with the other side's foot; an arm the performer holds still or
  /// waves does not, yet its distance to the motion's windows can stay inside the arm's HC
  /// threshold (a hanging arm is near CMU walks with little arm swing). Calibrated in
  /// train_recogniser: per motion and arm, the median of arm_swing() over its training windows
  /// (from the part features: part_subwindows >= 2, else no floors); a motion whose arms both
  /// swing in step (both medians >= `swing_min_median`: walks, runs; not idle, jumps) gets the
  /// floor swing_fraction x that median per arm (RecogniserModel::swing_floor). When the window is
  /// decided (motion and explanation as without this test), every arm whose swing is under the
  /// decided motion's floor and whose part distance is at least `swing_gate` x its HC threshold is
  /// handed to the performer too. Measured (docs/recognition.md "Arm swing"; 0.1 and the gate
  /// 0.35 chosen on these evaluations): the spliced hanging arm (tests/puppet, both donors) HC
  /// 1.53 / 1.20 -> 0.40 / 0.40 s after the walk is recognised; CMU --hybrid 60 82.3 -> 85.8 % HC
  /// with the part (base right 92.4 -> 92.3 %), segment-LOO / subject-LOO unchanged; but HC on
  /// genuine subject-LOO windows 21.5 -> 23.2 %, hence not the default. Performer configurations
  /// (performer_recogniser_config: part_subwindows 1) get no floors.
  double swing_fraction = 0.0;
  double swing_min_median = 0.1;  ///< m/s: a motion with an arm whose median swing is under this has no floors
  double swing_gate = 0.35;       ///< share of the arm's HC threshold its distance must reach for the swing test to apply

  /// The stored hypothesis table: none; each arm; each leg; both arms; each arm with the head;
  /// both arms with the head.
  static std::vector<BodyPartMask> default_hypotheses() {
    auto b = [](int p) { return BodyPartMask(1u << p); };
    return {0u,
            b(kBodyLeftArm),
            b(kBodyRightArm),
            b(kBodyLeftLeg),
            b(kBodyRightLeg),
            BodyPartMask(b(kBodyLeftArm) | b(kBodyRightArm)),
            BodyPartMask(b(kBodyLeftArm) | b(kBodyHead)),
            BodyPartMask(b(kBodyRightArm) | b(kBodyHead)),
            BodyPartMask(b(kBodyLeftArm) | b(kBodyRightArm) | b(kBodyHead))};
  }

  /// The part rule of the first release (parts compared over the search features with the
  /// motion's nearest whole windows, HC at the 90th percentile): the measured best where the
  /// training set holds tracker examples (performer_recogniser_config(), puppetry-puppet with
  /// examples). On CMU the default part rule above is better in every measured figure.
  RecogniserConfig& whole_window_parts() {
    part_subwindows = 1;
    part_pool = 0;
    percentile = 0.90;
    return *this;
  }

  void validate() const {
    if (!(window_ms > 0) || !std::isfinite(window_ms)) throw Error("RecogniserConfig: window_ms must be > 0");
    if (parts < 1 || parts > 8) throw Error("RecogniserConfig: parts must be in 1..8");
    if (k < 1 || k > 64) throw Error("RecogniserConfig: k must be in 1..64");
    if (part_candidates < 1 || part_candidates > 64) throw Error("RecogniserConfig: part_candidates must be in 1..64");
    if (!(percentile > 0 && percentile <= 1)) throw Error("RecogniserConfig: percentile must be in (0, 1]");
    if (!(dm_percentile > 0 && dm_percentile <= 1)) throw Error("RecogniserConfig: dm_percentile must be in (0, 1]");
    if (!(slack > 0)) throw Error("RecogniserConfig: slack must be > 0");
    if (dm_out_parts < 1 || dm_out_parts > kBodyPartCount + 1) throw Error("RecogniserConfig: dm_out_parts must be in 1..7");
    if (search_every < 1) throw Error("RecogniserConfig: search_every must be >= 1");
    if (!(root_weight >= 0) || !std::isfinite(root_weight)) throw Error("RecogniserConfig: root_weight must be >= 0");
    if (!(travel_weight >= 0) || !std::isfinite(travel_weight)) throw Error("RecogniserConfig: travel_weight must be >= 0");
    if (!(travel_sd_floor >= 0) || !std::isfinite(travel_sd_floor)) throw Error("RecogniserConfig: travel_sd_floor must be >= 0");
    if (!(step_quantile >= 0 && step_quantile <= 0.5)) throw Error("RecogniserConfig: step_quantile must be in [0, 0.5]");
    if (!(swing_fraction >= 0 && swing_fraction <= 1)) throw Error("RecogniserConfig: swing_fraction must be in [0, 1]");
    if (!(swing_min_median >= 0) || !std::isfinite(swing_min_median)) throw Error("RecogniserConfig: swing_min_median must be >= 0");
    if (!(swing_gate >= 0) || !std::isfinite(swing_gate)) throw Error("RecogniserConfig: swing_gate must be >= 0");
    if (part_pool < 0 || part_pool > 256) throw Error("RecogniserConfig: part_pool must be in 0..256");
    if (part_subwindows < 1 || part_subwindows > 8) throw Error("RecogniserConfig: part_subwindows must be in 1..8");
    if (hypotheses.empty() || hypotheses.front() != 0u) throw Error("RecogniserConfig: hypotheses must start with the empty set (the whole-body vote)");
    if (hypotheses.size() > 64) throw Error("RecogniserConfig: at most 64 hypotheses");
    for (BodyPartMask h : hypotheses)
      if ((h & ~kAllBodyParts) != 0u || h == kAllBodyParts) throw Error("RecogniserConfig: a hypothesis must leave at least one body part to the motion");
    if (vote_pool < 1 || vote_pool > 256) throw Error("RecogniserConfig: vote_pool must be in 1..256");
    if (!(part_penalty >= 0) || !std::isfinite(part_penalty)) throw Error("RecogniserConfig: part_penalty must be >= 0");
    if (!(switch_margin >= 0) || !std::isfinite(switch_margin)) throw Error("RecogniserConfig: switch_margin must be >= 0");
    if (!(mc_skip_cost >= 0)) throw Error("RecogniserConfig: mc_skip_cost must be >= 0");
    if (!(contrast_miss >= 0 && contrast_miss <= 1)) throw Error("RecogniserConfig: contrast_miss must be in [0, 1]");
    if (!(contrast_low > 0 && contrast_low <= contrast_high && contrast_high <= 1))
      throw Error("RecogniserConfig: contrast_low / contrast_high must satisfy 0 < low <= high <= 1");
  }
};

/// What training produced: the search space, the training windows sorted by motion, and the
/// per-motion, per-body-part thresholds. Built offline by train_recogniser().
struct RecogniserModel {
  RecogniserConfig config;
  std::vector<std::string> motions;
  HeadingFeatures features{2};
  double rate = 30.0;
  int window_frames = 0;
  FeatureSpace space;
  Eigen::MatrixXf Y;      ///< projected training windows, out_dims x n (sorted by motion)
  Eigen::MatrixXf Z;      ///< standardised training windows, in_dims x n (for per-part distances)
  Eigen::VectorXf ynorm;  ///< squared norms of Y's columns
  std::vector<int> label, clip, db_window;
  std::vector<float> time;
  std::vector<int> class_begin, class_end;  ///< column range of each motion in Y / Z
  std::vector<double> vote_weight;          ///< per motion
  /// Per motion, the step speed (m/s) below which it cannot explain a window (config.step_quantile;
  /// empty when that is 0).
  std::vector<double> step_floor;
  /// Per motion, the arm swing (arm_swing(), m/s) below which its explanation hands the arm to the
  /// performer: [2 * motion + 0] left arm, [+ 1] right arm; -inf = none (config.swing_fraction;
  /// empty when that is 0 or the parts have no sub-windows).
  std::vector<double> swing_floor;
  Eigen::MatrixXd threshold;                ///< motions x kBodyPartCount (squared distance, or ratio with local_scale): HC
  Eigen::MatrixXd dm_threshold;             ///< the same at dm_percentile: parts beyond it count towards DM
  Eigen::MatrixXd local;                    ///< kBodyPartCount x n: each window's local part scale (local_scale)
  std::vector<std::vector<int>> part_dims;  ///< per body part, its dims in Z (in Zp's rows with separate part features)
  std::vector<std::string> clip_names;
  /// The hypothesis vote's per-part distances are taken over the search features: Zv holds Z's
  /// rows permuted so that each body part's dims are contiguous (part p: rows
  /// [zv_begin[p], zv_begin[p + 1])), and zv_perm[r] is the dim of Z in row r.
  Eigen::MatrixXf Zv;
  std::vector<int> zv_perm;
  std::array<int, kBodyPartCount + 1> zv_begin{};
  /// part_subwindows > 1: the features the body parts are compared over, their standardisation
  /// and the standardised training windows (dims x n). Else empty: parts use Z.
  /// Zp's rows are the standardised part features permuted so that each body part's dims are
  /// contiguous: row r holds dim part_perm[r]; part p is rows [part_begin[p], part_begin[p + 1]).
  HeadingFeatures part_features{1};
  FeatureSpace part_space;
  Eigen::MatrixXf Zp;
  std::vector<int> part_perm;
  std::array<int, kBodyPartCount + 1> part_begin{};

  /// Standardised, permuted part features of raw part features (part_features layout) into
  /// out[part_space.in_dims]; `tmp` holds as many floats. No allocation.
  void standardise_parts(const double* raw, float* tmp, float* out) const {
    (void)tmp;  // one pass: each dim standardised as FeatureSpace::standardise does, into its row
    for (int r = 0; r < part_space.in_dims; ++r) {
      const int d = part_perm[static_cast<std::size_t>(r)];
      out[r] = static_cast<float>((raw[d] - part_space.mean[d]) * part_space.scale[d]);
    }
  }

  int size() const { return static_cast<int>(label.size()); }
  /// True when the body parts are compared over their own features (part_subwindows > 1).
  bool separate_part_features() const { return Zp.size() > 0; }
  /// Standardised part features of training column i.
  const float* part_z(int i) const { return separate_part_features() ? Zp.col(i).data() : Z.col(i).data(); }
  /// Candidates the per-part distances are taken over: the motion's `pool_size()` nearest windows.
  int pool_size() const { return std::max(config.part_candidates, config.part_pool); }
  /// Per motion, the nearest windows the runtime keeps for the votes: the hypotheses' vote pool
  /// and at least k (so that the whole-body k-NN is the merge of the motions' pools). The part
  /// rule's pool_size() nearest are searched for the (at most two) motions explained.
  int motion_pool() const { return std::max(config.vote_pool, config.k); }

  /// Per-part distances of standardised z to the candidate columns cand[0..n) (ascending
  /// whole-window distance) by the configured rule into out[kBodyPartCount]: with part_pool = 0
  /// the minimum over the first part_candidates; else, per part, the minimum over the
  /// part_candidates candidates nearest over the other parts. `scratch` holds n * (kBodyPartCount
  /// + 2) doubles. `scaled`: divide by each candidate's local scale (local_scale). No allocation.
  void part_distances_to(const float* z, const int* cand, int n, double* scratch, bool scaled, double* out) const {
    const int K = std::min(n, config.part_candidates);
    if (config.part_pool <= 0 || n <= K) {
      for (int p = 0; p < kBodyPartCount; ++p) {
        double best = std::numeric_limits<double>::infinity();
        for (int a = 0; a < K; ++a) {
          const double d = part_distance(p, z, cand[a]);
          best = std::min(best, scaled ? d / local(p, cand[a]) : d);
        }
        out[p] = best;
      }
      return;
    }
    double* pd = scratch;                              // n x kBodyPartCount
    double* total = scratch + n * kBodyPartCount;      // n
    double* sel = total + n;                           // K rest distances (selection)
    if (separate_part_features()) {
      for (int a = 0; a < n; a += kPartGroup) {
        int c[kPartGroup];
        double g[kPartGroup];
        for (int j = 0; j < kPartGroup; ++j) c[j] = cand[std::min(a + j, n - 1)];
        for (int p = 0; p < kBodyPartCount; ++p) {
          part_distance_group(p, z, c, g);
          for (int j = 0; j < kPartGroup && a + j < n; ++j) pd[(a + j) * kBodyPartCount + p] = g[j];
        }
      }
    } else {
      for (int a = 0; a < n; ++a)
        for (int p = 0; p < kBodyPartCount; ++p) pd[a * kBodyPartCount + p] = part_distance(p, z, cand[a]);
    }
    for (int a = 0; a < n; ++a) {
      double t = 0;
      for (int p = 0; p < kBodyPartCount; ++p) t += pd[a * kBodyPartCount + p];
      total[a] = t;
    }
    for (int p = 0; p < kBodyPartCount; ++p) {
      // the K candidates nearest over the other parts; keep their part-p distances alongside
      int found = 0;
      double selv[64];
      for (int a = 0; a < n; ++a) {
        const double rest = total[a] - pd[a * kBodyPartCount + p];
        const double v = scaled ? pd[a * kBodyPartCount + p] / local(p, cand[a]) : pd[a * kBodyPartCount + p];
        if (found < K) {
          int q = found++;
          while (q > 0 && sel[q - 1] > rest) { sel[q] = sel[q - 1]; selv[q] = selv[q - 1]; --q; }
          sel[q] = rest; selv[q] = v;
        } else if (rest < sel[K - 1]) {
          int q = K - 1;
          while (q > 0 && sel[q - 1] > rest) { sel[q] = sel[q - 1]; selv[q] = selv[q - 1]; --q; }
          sel[q] = rest; selv[q] = v;
        }
      }
      double best = std::numeric_limits<double>::infinity();
      for (int q = 0; q < found; ++q) best = std::min(best, selv[q]);
      out[p] = best;
    }
  }
  static constexpr int kPartGroup = 4;  ///< candidates whose part distances are reduced together
  /// part_distance(p, z, c[j]) for the kPartGroup columns c of Zp (separate part features) into
  /// out: per column the float arithmetic of Eigen's squaredNorm() of the difference (its linear
  /// vectorised reduction: two packet accumulators, the odd packet, predux, the scalar tail; Redux.h,
  /// Eigen 3.4), the columns' independent reductions interleaved. Same bits as part_distance.
  void part_distance_group(int p, const float* z, const int* c, double* out) const {
    namespace ei = Eigen::internal;
    using Packet = ei::packet_traits<float>::type;
    constexpr int PS = ei::packet_traits<float>::size;
    constexpr int G = kPartGroup;
    const int b = part_begin[static_cast<std::size_t>(p)], len = part_begin[static_cast<std::size_t>(p) + 1] - b;
    const float* zb = z + b;
    const float* col[G];
    for (int j = 0; j < G; ++j) col[j] = Zp.col(c[j]).data() + b;
    float res[G];
    const int size2 = (len / (2 * PS)) * (2 * PS), size1 = (len / PS) * PS;
    auto sq = [&](int j, int i) {
      const Packet e = ei::psub(ei::ploadu<Packet>(zb + i), ei::ploadu<Packet>(col[j] + i));
      return ei::pmul(e, e);
    };
    if (len == 0) {
      for (int j = 0; j < G; ++j) res[j] = 0.0f;
    } else if (size1 == 0) {
      for (int j = 0; j < G; ++j) {
        float e = zb[0] - col[j][0];
        res[j] = e * e;
        for (int i = 1; i < len; ++i) {
          e = zb[i] - col[j][i];
          res[j] = res[j] + e * e;
        }
      }
    } else {
      Packet r0[G], r1[G];
      for (int j = 0; j < G; ++j) r0[j] = sq(j, 0);
      if (size1 > PS) {
        for (int j = 0; j < G; ++j) r1[j] = sq(j, PS);
        for (int i = 2 * PS; i < size2; i += 2 * PS)
          for (int j = 0; j < G; ++j) {
            r0[j] = ei::padd(r0[j], sq(j, i));
            r1[j] = ei::padd(r1[j], sq(j, i + PS));
          }
        for (int j = 0; j < G; ++j) r0[j] = ei::padd(r0[j], r1[j]);
        if (size1 > size2)
          for (int j = 0; j < G; ++j) r0[j] = ei::padd(r0[j], sq(j, size2));
      }
      for (int j = 0; j < G; ++j) res[j] = ei::predux(r0[j]);
      for (int i = size1; i < len; ++i)
        for (int j = 0; j < G; ++j) {
          const float e = zb[i] - col[j][i];
          res[j] = res[j] + e * e;
        }
    }
    for (int j = 0; j < G; ++j) out[j] = static_cast<double>(res[j]);
  }
  /// Squared distance over body part p between standardised part features z and column i
  /// (of Zp with separate part features, else of Z).
  double part_distance(int p, const float* z, int i) const {
    const float* col = part_z(i);
    if (separate_part_features()) {
      const int b = part_begin[static_cast<std::size_t>(p)], len = part_begin[static_cast<std::size_t>(p) + 1] - b;
      return static_cast<double>((Eigen::Map<const Eigen::VectorXf>(z + b, len) - Eigen::Map<const Eigen::VectorXf>(col + b, len)).squaredNorm());
    }
    double s = 0;
    for (int d : part_dims[static_cast<std::size_t>(p)]) {
      const double t = double(z[d]) - col[d];
      s += t * t;
    }
    return s;
  }
  int motion_count() const { return static_cast<int>(motions.size()); }
};

/// Exact brute-force k-nearest search over the model's columns, cache-friendly: for each new query
/// one GEMV over a contiguous float matrix and the squared distances of every column; each knn()
/// call is then a pruned selection over its range. No allocation after construction.
struct BruteForceSearch {
  static constexpr int kBlock = 8;   ///< columns per block of the pruning minima
  static constexpr int kMemo = 32;   ///< (range, k) of the calls whose last result is kept
  const RecogniserModel* m = nullptr;
  Eigen::VectorXf last_q;  ///< the query whose scores `score` holds (every column)
  Eigen::VectorXf score;   ///< squared distances of every column to last_q, clamped at 0
  Eigen::VectorXf qb;      ///< last_q, each value over a packet's lanes (score_all)
  Eigen::MatrixXf Yt;      ///< the model's Y transposed (n x dims, column-major)
  std::vector<float> bmin, bsel;    ///< per block of kBlock scores: its minimum; the k smallest of them
  std::vector<std::uint64_t> keys;  ///< (score bits, column) of the columns a call selects among
  /// The last result of each (begin, end, k) asked: its columns, to bound the next query's k-th
  /// distance (any k columns of the range do; the last query's nearest, scored again, are close).
  struct Memo {
    int begin = -1, end = -1, k = 0;
    std::vector<int> idx;
  };
  std::vector<Memo> memo;
  bool scored = false, blocked = false;

  BruteForceSearch() = default;
  explicit BruteForceSearch(const RecogniserModel& model)
      : m(&model), last_q(Eigen::VectorXf::Zero(model.Y.rows())), score(model.size()), qb(model.Y.rows() * Eigen::internal::packet_traits<float>::size), Yt(model.Y.transpose()),
        bmin(static_cast<std::size_t>(model.size() / kBlock + 1)), bsel(bmin.size()), keys(static_cast<std::size_t>(model.size())),
        memo(kMemo) {
    for (Memo& e : memo) e.idx.reserve(256);
  }

  static const char* name() { return "brute"; }

  /// The `k` nearest columns in [begin, end) to q (squared distances, ascending; ties: the lower
  /// column first); returns how many. A query equal to the last one reuses its scores (the
  /// recogniser asks one window several times).
  int knn(const float* q, int k, int begin, int end, int* idx, float* d) {
    const int n = end - begin;
    if (n <= 0 || k <= 0) return 0;
    const int d_in = static_cast<int>(m->Y.rows());
    if (!scored || !std::equal(q, q + d_in, last_q.data())) {
      Eigen::Map<const Eigen::VectorXf> Q(q, d_in);
      last_q = Q;
      scored = true;
      blocked = false;
      score_all(q, Q.squaredNorm());
    }
    const float* v2 = score.data();
    // Pruning (exact): the largest score of any k columns of the range bounds its k-th smallest
    // score from above, so only the range's scores within it can be among the k nearest. The k
    // columns: the last result of the same call (its nearest then, near now too), else the blocks'
    // minima (the k smallest of the minima of the blocks inside the range). The scores within the
    // bound are gathered as keys (score bits, column): a non-negative float's bits order as the
    // float, so the k smallest keys are the k nearest, ties in column order, as a full scan gives.
    Memo* mem = nullptr;
    for (Memo& e : memo)
      if (e.begin == begin && e.end == end && e.k == k) { mem = &e; break; }
    if (!mem)
      for (Memo& e : memo)
        if (e.begin < 0 && k <= static_cast<int>(e.idx.capacity())) {
          mem = &e;
          mem->begin = begin;
          mem->end = end;
          mem->k = k;
          break;
        }
    float bound = std::numeric_limits<float>::infinity();
    if (mem && static_cast<int>(mem->idx.size()) == k) {
      bound = 0.0f;
      for (int i : mem->idx) bound = v2[i] > bound ? v2[i] : bound;
    } else {
      const int fb = (begin + kBlock - 1) / kBlock, lb = end / kBlock;  // whole blocks [fb, lb)
      if (lb - fb >= k) {
        block_minima();
        std::copy(bmin.data() + fb, bmin.data() + lb, bsel.data());
        std::nth_element(bsel.data(), bsel.data() + (k - 1), bsel.data() + (lb - fb));
        bound = bsel[static_cast<std::size_t>(k - 1)];
      }
    }
    std::uint64_t* key = keys.data();
    int nk = 0;
    auto gather = [&](int a, int e) {
      for (int i = a; i < e; ++i)
        if (!(v2[i] > bound)) key[nk++] = (std::uint64_t(float_bits(v2[i])) << 32) | std::uint32_t(i);
    };
    {
      // the bound rejects most: whole blocks by their minimum
      const int fb = (begin + kBlock - 1) / kBlock, lb = end / kBlock;
      if (lb <= fb) {
        gather(begin, end);
      } else {
        block_minima();
        gather(begin, fb * kBlock);
        const float* bm = bmin.data();
        for (int b = fb; b < lb; ++b)
          if (!(bm[b] > bound)) gather(b * kBlock, (b + 1) * kBlock);
        gather(lb * kBlock, end);
      }
    }
    int found = 0;
    // the k smallest keys, ascending (keys are distinct: the k nearest, ties in column order)
    if (nk > k) {
      found = k;
      std::nth_element(key, key + (k - 1), key + nk);
    } else {
      found = nk;
    }
    std::sort(key, key + found);
    if (mem) mem->idx.clear();
    for (int a = 0; a < found; ++a) {
      idx[a] = static_cast<int>(key[a] & 0xffffffffu);
      d[a] = v2[idx[a]];
      if (mem) mem->idx.push_back(idx[a]);
    }
    return found;
  }

 private:
  /// score[i] = max(0, ynorm[i] - 2 dot_i + qn) for every column i, in one pass: dot_i = row i of
  /// Yt times q summed as Eigen 3.4's column-major GEMV sums `Yt * q` (per row from 0, column by
  /// column with pmadd, packets of rows; GeneralMatrixVector.h), so the same bits as that product
  /// followed by the clamped distances, without storing the products.
  void score_all(const float* q, float qn) {
    namespace ei = Eigen::internal;
    using Packet = ei::packet_traits<float>::type;
    constexpr int PS = ei::packet_traits<float>::size;
    const int N = static_cast<int>(Yt.rows()), J = static_cast<int>(Yt.cols());
    const float* A = Yt.data();
    const float* yn = m->ynorm.data();
    float* v2 = score.data();
    const Packet zero = ei::pset1<Packet>(0.0f), two = ei::pset1<Packet>(2.0f), pqn = ei::pset1<Packet>(qn);
    auto clamped = [&](int i, const Packet& dot) {  // v < 0 ? 0 : v, v = yn - 2 dot + qn
      const Packet v = ei::padd(ei::psub(ei::ploadu<Packet>(yn + i), ei::pmul(two, dot)), pqn);
      ei::pstoreu(v2 + i, ei::pselect(ei::pcmp_lt(v, zero), zero, v));
    };
    float* qbp = qb.data();  // q[j] over a packet's lanes (aligned: an Eigen vector, j * PS floats in)
    for (int j = 0; j < J; ++j) ei::pstore(qbp + j * PS, ei::pset1<Packet>(q[j]));
    int i = 0;
    for (; i + 4 * PS <= N; i += 4 * PS) {
      Packet c0 = zero, c1 = zero, c2 = zero, c3 = zero;
      for (int j = 0; j < J; ++j) {
        const Packet b = ei::pload<Packet>(qbp + j * PS);
        const float* a = A + static_cast<std::ptrdiff_t>(j) * N + i;
        c0 = ei::pmadd(ei::ploadu<Packet>(a), b, c0);
        c1 = ei::pmadd(ei::ploadu<Packet>(a + PS), b, c1);
        c2 = ei::pmadd(ei::ploadu<Packet>(a + 2 * PS), b, c2);
        c3 = ei::pmadd(ei::ploadu<Packet>(a + 3 * PS), b, c3);
      }
      clamped(i, c0);
      clamped(i + PS, c1);
      clamped(i + 2 * PS, c2);
      clamped(i + 3 * PS, c3);
    }
    for (; i + PS <= N; i += PS) {
      Packet c0 = zero;
      for (int j = 0; j < J; ++j) c0 = ei::pmadd(ei::ploadu<Packet>(A + static_cast<std::ptrdiff_t>(j) * N + i), ei::pload<Packet>(qbp + j * PS), c0);
      clamped(i, c0);
    }
    for (; i < N; ++i) {
      float c0 = 0.0f;
      for (int j = 0; j < J; ++j) c0 += A[static_cast<std::ptrdiff_t>(j) * N + i] * q[j];
      const float v = yn[i] - 2.0f * c0 + qn;
      v2[i] = v < 0 ? 0.0f : v;
    }
  }
  /// bmin of the current scores (once per query).
  void block_minima() {
    if (blocked) return;
    const float* v2 = score.data();
    for (int b = 0; b < static_cast<int>(Yt.rows()) / kBlock; ++b) {
      const float* s = v2 + b * kBlock;
      float mn = s[0];
      for (int i = 1; i < kBlock; ++i) mn = s[i] < mn ? s[i] : mn;
      bmin[static_cast<std::size_t>(b)] = mn;
    }
    blocked = true;
  }
  /// Bits of a score (>= 0; -0 as +0): ordered as the scores.
  static std::uint32_t float_bits(float v) {
    std::uint32_t u;
    const float w = v + 0.0f;
    std::memcpy(&u, &w, sizeof u);
    return u;
  }
};

namespace detail {
inline double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t a = static_cast<std::size_t>(std::floor(pos));
  const std::size_t b = std::min(v.size() - 1, a + 1);
  return v[a] + (pos - a) * (v[b] - v[a]);
}
/// RecogniserConfig::contrast_thresholds: the `miss` quantile of the spliced parts' distances
/// (so that a share `miss` of them stays inside), kept within the genuine distances' quantiles
/// [low, high]. Sorts both. Offline.
inline double contrast_threshold(std::vector<double>& genuine, std::vector<double>& spliced, double miss, double low, double high) {
  const double lo = quantile(genuine, low), hi = quantile(genuine, high);
  return std::max(lo, std::min(hi, quantile(spliced, miss)));
}
}  // namespace detail

/// Trains the default recogniser on the windows `train` of `db` (labels >= 0 only; others are
/// ignored): fits the FeatureSpace, stores the windows sorted by motion, and calibrates the
/// per-part thresholds (for each calibration window, the per-part distance to the nearest of its
/// motion's `part_candidates` nearest windows from another subject / clip / window; threshold =
/// `percentile` quantile x slack). Offline: allocates.
RecogniserModel train_recogniser(const MotionDatabase<HeadingFeatures>& db, const std::vector<int>& train,
                                 const RecogniserConfig& cfg);

// Its definition (offline; compiled once in src/train_recogniser.cpp when puppetry::compiled is linked).
#if PUPPETRY_DEFINE(TRAIN_RECOGNISER)
namespace detail {
/// RecogniserConfig::contrast_thresholds: for calibration window i of M (its candidates
/// cand[0..n), ascending whole-window distance) and each body part p, two windows of another
/// motion family (drawn with the LCG `lcg`) lend it their part p: the distance of that spliced
/// part to the part rule's candidates (those nearest over the other parts, unchanged by the
/// splice), appended to spliced[p]. Offline; defined with train_recogniser, its one user.
inline void contrast_samples(const RecogniserModel& M, int i, const int* cand, int n, const std::vector<std::string>& family,
                             std::uint32_t& lcg, std::vector<double>& pd, std::vector<std::vector<double>>& spliced) {
  const int K = std::min(n, M.config.part_candidates);
  const bool by_rest = M.config.part_pool > 0 && n > K;
  const float* z = M.part_z(i);
  pd.assign(static_cast<std::size_t>(n * kBodyPartCount), 0.0);
  for (int a = 0; a < n; ++a)
    for (int p = 0; p < kBodyPartCount; ++p) pd[static_cast<std::size_t>(a * kBodyPartCount + p)] = M.part_distance(p, z, cand[a]);
  const std::string& own = family[static_cast<std::size_t>(M.label[static_cast<std::size_t>(i)])];
  std::vector<std::pair<double, int>> rest(static_cast<std::size_t>(n));
  for (int p = 0; p < kBodyPartCount; ++p) {
    // the part rule's candidates for part p: the K nearest over the other parts (else the first K)
    for (int a = 0; a < n; ++a) {
      double t = 0;
      for (int q = 0; q < kBodyPartCount; ++q)
        if (q != p) t += pd[static_cast<std::size_t>(a * kBodyPartCount + q)];
      rest[static_cast<std::size_t>(a)] = {by_rest ? t : double(a), a};
    }
    std::partial_sort(rest.begin(), rest.begin() + K, rest.end());
    for (int draw = 0; draw < 2; ++draw) {
      int j = -1;
      for (int tries = 0; tries < 64 && j < 0; ++tries) {
        lcg = lcg * 1664525u + 1013904223u;
        const int x = static_cast<int>((lcg >> 8) % static_cast<std::uint32_t>(M.size()));
        if (family[static_cast<std::size_t>(M.label[static_cast<std::size_t>(x)])] != own) j = x;
      }
      if (j < 0) break;
      // the spliced window's part p is window j's (the part features are root-relative in the
      // heading frame: a part spliced that way carries its features along)
      const float* zj = M.part_z(j);
      double best = std::numeric_limits<double>::infinity();
      for (int q = 0; q < K; ++q) best = std::min(best, M.part_distance(p, zj, cand[rest[static_cast<std::size_t>(q)].second]));
      spliced[static_cast<std::size_t>(p)].push_back(best);
    }
  }
}
}  // namespace detail
PUPPETRY_FUNC RecogniserModel train_recogniser(const MotionDatabase<HeadingFeatures>& db, const std::vector<int>& train,
                                               const RecogniserConfig& cfg) {
  cfg.validate();
  if (db.features.parts != cfg.parts)
    throw Error("train_recogniser: database features have " + std::to_string(db.features.parts) +
                " parts, config " + std::to_string(cfg.parts));
  // config.window_ms is the one source of the window length: the database's windows must be it
  const int W = FeatureWindow::frames_for(cfg.window_ms, db.rate);
  if (db.window_frames != W)
    throw Error("train_recogniser: the database's windows have " + std::to_string(db.window_frames) + " frames, RecogniserConfig::window_ms " +
                std::to_string(cfg.window_ms) + " at " + std::to_string(db.rate) + " Hz gives " + std::to_string(W) +
                " (db.build_windows(FeatureWindow::frames_for(cfg.window_ms, db.rate)))");
  RecogniserModel M;
  M.config = cfg;
  M.motions = db.motions;
  M.features = db.features;
  M.rate = db.rate;
  M.window_frames = db.window_frames;
  for (const auto& c : db.clips) M.clip_names.push_back(c.name);
  const int I = static_cast<int>(db.motions.size());
  std::vector<int> cols;
  for (int w : train)
    if (db.windows[static_cast<std::size_t>(w)].label >= 0) cols.push_back(w);
  if (cols.empty()) throw Error("train_recogniser: no labelled training windows");
  std::stable_sort(cols.begin(), cols.end(), [&](int a, int b) {
    return db.windows[static_cast<std::size_t>(a)].label < db.windows[static_cast<std::size_t>(b)].label;
  });
  const int D = db.features.dims();
  std::vector<int> block_of(static_cast<std::size_t>(D));
  for (int d = 0; d < D; ++d) block_of[d] = db.features.block_of(d);
  std::vector<double> w = {1.0, 1.0, cfg.root_weight, cfg.root_weight, cfg.vspeed_weight, cfg.speed_weight, cfg.travel_weight};
  if (cfg.travel_weight > 0 && cfg.travel_sd_floor > 0) {
    // the travel block's pooled sd (as FeatureSpace::fit pools it) counts as at least the floor:
    // fit's scale weight / sd becomes travel_weight / max(sd, travel_sd_floor)
    double var = 0;
    int dims = 0;
    for (int d = 0; d < D; ++d) {
      if (block_of[static_cast<std::size_t>(d)] != kBlockTravel) continue;
      double m = 0, v = 0;
      for (int c : cols) m += db.raw(d, c);
      m /= static_cast<double>(cols.size());
      for (int c : cols) v += (db.raw(d, c) - m) * (db.raw(d, c) - m);
      var += v / static_cast<double>(cols.size());
      ++dims;
    }
    const double sd = dims > 0 ? std::sqrt(var / dims) : 0.0;
    if (sd > 1e-9 && sd < cfg.travel_sd_floor) w[kBlockTravel] = cfg.travel_weight * sd / cfg.travel_sd_floor;
  }
  M.space.fit(db.raw, cols, block_of, w, cfg.per_block_scale, cfg.pca_dims);
  const int n = static_cast<int>(cols.size());
  M.Z.resize(D, n);
  M.Y.resize(M.space.out_dims, n);
  M.class_begin.assign(static_cast<std::size_t>(I), 0);
  M.class_end.assign(static_cast<std::size_t>(I), 0);
  std::vector<int> subj(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const WindowInfo& wi = db.windows[static_cast<std::size_t>(cols[i])];
    M.space.standardise(db.raw.col(cols[i]).data(), M.Z.col(i).data());
    M.space.project(M.Z.col(i).data(), M.Y.col(i).data());
    M.label.push_back(wi.label);
    M.clip.push_back(wi.clip);
    M.db_window.push_back(cols[i]);
    M.time.push_back(static_cast<float>(wi.time));
    subj[i] = wi.subject;
  }
  for (int c = 0; c < I; ++c) {
    M.class_begin[c] = static_cast<int>(std::lower_bound(M.label.begin(), M.label.end(), c) - M.label.begin());
    M.class_end[c] = static_cast<int>(std::upper_bound(M.label.begin(), M.label.end(), c) - M.label.begin());
  }
  M.ynorm = M.Y.colwise().squaredNorm().transpose();
  int nmax = 1;
  for (int c = 0; c < I; ++c) nmax = std::max(nmax, M.class_end[c] - M.class_begin[c]);
  M.vote_weight.assign(static_cast<std::size_t>(I), 0.0);
  for (int c = 0; c < I; ++c) {
    const int nc = M.class_end[c] - M.class_begin[c];
    M.vote_weight[c] = nc > 0 ? std::pow(double(nmax) / nc, cfg.balance) : 0.0;
  }
  M.part_dims.assign(kBodyPartCount, {});
  if (cfg.part_subwindows > 1) {
    // the part features of every training window, from the clips' frames
    M.part_features = HeadingFeatures(cfg.part_subwindows, db.rate);
    const int Dp = M.part_features.dims();
    Eigen::MatrixXd rawp(Dp, n);
    for (int i = 0; i < n; ++i) {
      const WindowInfo& wi = db.windows[static_cast<std::size_t>(cols[i])];
      const DatabaseClip& clip = db.clips[static_cast<std::size_t>(wi.clip)];
      M.part_features.compute_range([&](int t) -> const TrackerFrame& { return clip.frames[static_cast<std::size_t>(wi.first + t)]; },
                                    wi.last - wi.first + 1, db.rate, rawp.col(i).data());
      if (clip.in_place) M.part_features.in_place_features(rawp.col(i).data());
    }
    std::vector<int> all(static_cast<std::size_t>(n)), pblock(static_cast<std::size_t>(Dp));
    std::iota(all.begin(), all.end(), 0);
    for (int d = 0; d < Dp; ++d) pblock[d] = M.part_features.block_of(d);
    M.part_space.fit(rawp, all, pblock, w, cfg.per_block_scale, 0);
    M.part_perm.resize(static_cast<std::size_t>(Dp));
    std::iota(M.part_perm.begin(), M.part_perm.end(), 0);
    std::stable_sort(M.part_perm.begin(), M.part_perm.end(),
                     [&](int a, int b) { return M.part_features.part_of(a) < M.part_features.part_of(b); });
    for (int r = 0; r < Dp; ++r) M.part_dims[static_cast<std::size_t>(M.part_features.part_of(M.part_perm[static_cast<std::size_t>(r)]))].push_back(r);
    M.part_begin[0] = 0;
    for (int p = 0; p < kBodyPartCount; ++p)
      M.part_begin[static_cast<std::size_t>(p) + 1] = M.part_begin[static_cast<std::size_t>(p)] + static_cast<int>(M.part_dims[static_cast<std::size_t>(p)].size());
    M.Zp.resize(Dp, n);
    std::vector<float> tmp(static_cast<std::size_t>(Dp));
    for (int i = 0; i < n; ++i) M.standardise_parts(rawp.col(i).data(), tmp.data(), M.Zp.col(i).data());
    // arm swing (swing_fraction): per motion, the fraction of its training windows' median swing
    // per arm, where both arms' medians reach swing_min_median
    if (cfg.swing_fraction > 0) {
      M.swing_floor.assign(static_cast<std::size_t>(2 * I), -std::numeric_limits<double>::infinity());
      std::vector<double> v[2];
      for (int c = 0; c < I; ++c) {
        v[0].clear(), v[1].clear();
        for (int i = M.class_begin[c]; i < M.class_end[c]; ++i) {
          double sw[2];
          arm_swing(rawp.col(i).data(), cfg.part_subwindows, sw);
          for (int arm = 0; arm < 2; ++arm)
            if (std::isfinite(sw[arm])) v[arm].push_back(sw[arm]);
        }
        if (v[0].empty() || v[1].empty()) continue;
        const double median[2] = {detail::quantile(v[0], 0.5), detail::quantile(v[1], 0.5)};
        if (!(std::min(median[0], median[1]) >= cfg.swing_min_median)) continue;
        for (int arm = 0; arm < 2; ++arm) M.swing_floor[static_cast<std::size_t>(2 * c + arm)] = cfg.swing_fraction * median[arm];
      }
    }
  } else {
    for (int d = 0; d < D; ++d) M.part_dims[static_cast<std::size_t>(db.features.part_of(d))].push_back(d);
  }

  // --- calibration of the per-part thresholds
  M.threshold = Eigen::MatrixXd::Constant(I, kBodyPartCount, std::numeric_limits<double>::infinity());
  M.dm_threshold = M.threshold;
  M.local = Eigen::MatrixXd::Ones(kBodyPartCount, n);
  const int stride = std::max(1, (n + cfg.max_calibration_windows - 1) / cfg.max_calibration_windows);
  Eigen::VectorXf dist;
  const int pool = M.pool_size();
  std::vector<int> cand_i(static_cast<std::size_t>(pool));
  std::vector<float> cand_d(static_cast<std::size_t>(pool));
  std::vector<double> scratch(static_cast<std::size_t>(pool * (kBodyPartCount + 2)));
  double pdist[kBodyPartCount];
  // contrast_thresholds: each motion's family (the name before '_') and a fixed-seed LCG for the
  // spliced parts' donor windows
  const bool contrast = cfg.contrast_thresholds && !cfg.local_scale;
  std::vector<std::string> family(static_cast<std::size_t>(I));
  for (int c = 0; c < I; ++c) family[c] = db.motions[c].substr(0, db.motions[c].find('_'));
  std::uint32_t lcg = 12345u;
  std::vector<double> contrast_pd;
  for (int c = 0; c < I; ++c) {
    const int b = M.class_begin[c], e = M.class_end[c];
    if (e <= b) continue;
    std::vector<std::vector<double>> spliced(kBodyPartCount);  // contrast: distances of spliced parts
    std::vector<int> subjects_c, clips_c;
    for (int i = b; i < e; ++i) {
      if (std::find(subjects_c.begin(), subjects_c.end(), subj[i]) == subjects_c.end()) subjects_c.push_back(subj[i]);
      if (std::find(clips_c.begin(), clips_c.end(), M.clip[i]) == clips_c.end()) clips_c.push_back(M.clip[i]);
    }
    int level = cfg.calibrate;
    if (level == RecogniserConfig::kAcrossSubject && subjects_c.size() < 2) level = RecogniserConfig::kAcrossClip;
    if (level == RecogniserConfig::kAcrossClip && clips_c.size() < 2) level = RecogniserConfig::kAcrossWindow;
    std::vector<std::vector<double>> samples(kBodyPartCount);
    const int step = cfg.local_scale ? 1 : stride;
    std::vector<std::vector<int>> cands(static_cast<std::size_t>(e - b));
    std::vector<std::array<double, kBodyPartCount>> part_d;  // per candidate
    dist.resize(e - b);
    for (int i = b; i < e; i += step) {
      const auto yi = M.Y.col(i);
      dist = (M.Y.middleCols(b, e - b).colwise() - yi).colwise().squaredNorm().transpose();
      for (int j = b; j < e; ++j) {
        bool excluded;
        if (level == RecogniserConfig::kAcrossSubject) excluded = subj[j] == subj[i];
        else if (level == RecogniserConfig::kAcrossClip) excluded = M.clip[j] == M.clip[i];
        else excluded = db.overlap(M.db_window[i], M.db_window[j]);
        if (excluded) dist[j - b] = std::numeric_limits<float>::infinity();
      }
      int found = 0;
      for (int j = 0; j < e - b; ++j) {
        const float v = dist[j];
        if (!std::isfinite(v)) continue;
        if (found < pool) {
          int p = found++;
          while (p > 0 && cand_d[p - 1] > v) { cand_d[p] = cand_d[p - 1]; cand_i[p] = cand_i[p - 1]; --p; }
          cand_d[p] = v; cand_i[p] = b + j;
        } else if (v < cand_d[found - 1]) {
          int p = found - 1;
          while (p > 0 && cand_d[p - 1] > v) { cand_d[p] = cand_d[p - 1]; cand_i[p] = cand_i[p - 1]; --p; }
          cand_d[p] = v; cand_i[p] = b + j;
        }
      }
      if (found == 0) continue;
      cands[static_cast<std::size_t>(i - b)].assign(cand_i.begin(), cand_i.begin() + found);
      M.part_distances_to(M.part_z(i), cand_i.data(), found, scratch.data(), false, pdist);
      for (int p = 0; p < kBodyPartCount; ++p) {
        M.local(p, i) = pdist[p];
        if (!cfg.local_scale && (i - b) % stride == 0) samples[p].push_back(pdist[p]);
      }
      if (contrast && (i - b) % stride == 0) detail::contrast_samples(M, i, cand_i.data(), found, family, lcg, contrast_pd, spliced);
    }
    if (cfg.local_scale) {
      // local scale of every window: its own cross-subject part distance, floored at the
      // motion's 20th percentile; the threshold is a quantile of distance / local scale.
      for (int p = 0; p < kBodyPartCount; ++p) {
        std::vector<double> v;
        for (int i = b; i < e; ++i)
          if (!cands[static_cast<std::size_t>(i - b)].empty()) v.push_back(M.local(p, i));
        const double floor_p = std::max(1e-9, detail::quantile(v, 0.2));
        for (int i = b; i < e; ++i) M.local(p, i) = std::max(floor_p, cands[static_cast<std::size_t>(i - b)].empty() ? floor_p : M.local(p, i));
      }
      for (int i = b; i < e; i += stride) {
        const auto& ci = cands[static_cast<std::size_t>(i - b)];
        if (ci.empty()) continue;
        M.part_distances_to(M.part_z(i), ci.data(), static_cast<int>(ci.size()), scratch.data(), true, pdist);
        for (int p = 0; p < kBodyPartCount; ++p) samples[p].push_back(pdist[p]);
      }
    }
    for (int p = 0; p < kBodyPartCount; ++p)
      if (!samples[p].empty()) {
        M.threshold(c, p) = cfg.slack * (contrast && !spliced[p].empty()
                                             ? detail::contrast_threshold(samples[p], spliced[p], cfg.contrast_miss, cfg.contrast_low, cfg.contrast_high)
                                             : detail::quantile(samples[p], cfg.percentile));
        M.dm_threshold(c, p) = cfg.slack * detail::quantile(samples[p], cfg.dm_percentile);
      }
  }
  // step evidence: per motion, the step_quantile quantile of its training windows' step speed;
  // the stillest motion (the lowest median step speed: idle) gets 0 (never excluded)
  if (cfg.step_quantile > 0) {
    M.step_floor.assign(static_cast<std::size_t>(I), 0.0);
    int still = -1;
    double still_median = 0;
    std::vector<std::vector<double>> speeds(static_cast<std::size_t>(I));
    for (int c = 0; c < I; ++c) {
      std::vector<double>& v = speeds[static_cast<std::size_t>(c)];
      for (int i = M.class_begin[c]; i < M.class_end[c]; ++i) {
        const WindowInfo& wi = db.windows[static_cast<std::size_t>(M.db_window[i])];
        const DatabaseClip& clip = db.clips[static_cast<std::size_t>(wi.clip)];
        v.push_back(step_speed([&](int t) -> const TrackerFrame& { return clip.frames[static_cast<std::size_t>(wi.first + t)]; },
                               wi.last - wi.first + 1, db.rate));
      }
      if (v.empty()) continue;
      M.step_floor[static_cast<std::size_t>(c)] = detail::quantile(v, cfg.step_quantile);
      const double med = detail::quantile(v, 0.5);
      if (still < 0 || med < still_median) { still = c; still_median = med; }
    }
    if (still >= 0) M.step_floor[static_cast<std::size_t>(still)] = 0.0;
    // nor any motion whose legs step no more than the stillest's: its median at most the
    // stillest's 90th percentile (idle beside a jump)
    if (still >= 0) {
      const double still_hi = detail::quantile(speeds[static_cast<std::size_t>(still)], 0.9);
      for (int c = 0; c < I; ++c)
        if (!speeds[static_cast<std::size_t>(c)].empty() && detail::quantile(speeds[static_cast<std::size_t>(c)], 0.5) <= still_hi)
          M.step_floor[static_cast<std::size_t>(c)] = 0.0;
    }
  }
  // the search features with each body part's dims contiguous (the hypothesis vote)
  M.zv_perm.resize(static_cast<std::size_t>(D));
  std::iota(M.zv_perm.begin(), M.zv_perm.end(), 0);
  std::stable_sort(M.zv_perm.begin(), M.zv_perm.end(), [&](int a, int b) { return db.features.part_of(a) < db.features.part_of(b); });
  M.zv_begin.fill(0);
  for (int d = 0; d < D; ++d) ++M.zv_begin[static_cast<std::size_t>(db.features.part_of(d)) + 1];
  for (int p = 0; p < kBodyPartCount; ++p) M.zv_begin[static_cast<std::size_t>(p) + 1] += M.zv_begin[static_cast<std::size_t>(p)];
  M.Zv.resize(D, n);
  for (int r = 0; r < D; ++r) M.Zv.row(r) = M.Z.row(M.zv_perm[static_cast<std::size_t>(r)]);
  // Motions without calibration samples borrow the loosest threshold of the others.
  for (int p = 0; p < kBodyPartCount; ++p) {
    double loosest = 0;
    for (int c = 0; c < I; ++c)
      if (std::isfinite(M.threshold(c, p))) loosest = std::max(loosest, M.threshold(c, p));
    for (int c = 0; c < I; ++c)
      if (!std::isfinite(M.threshold(c, p))) M.threshold(c, p) = loosest > 0 ? loosest : 1e30;
    double loosest_dm = 0;
    for (int c = 0; c < I; ++c)
      if (std::isfinite(M.dm_threshold(c, p))) loosest_dm = std::max(loosest_dm, M.dm_threshold(c, p));
    for (int c = 0; c < I; ++c)
      if (!std::isfinite(M.dm_threshold(c, p))) M.dm_threshold(c, p) = loosest_dm > 0 ? loosest_dm : 1e30;
  }
  return M;
}
#endif  // PUPPETRY_DEFINE(TRAIN_RECOGNISER)

/// The default recogniser (runtime). Push TrackerFrames (the 15 TrackerJoints, already
/// retargeted / normalised), get an Intention. Allocation-free per frame after construction.
/// `Search` provides knn(q, k, begin, end, idx, dist) over the model's columns (BruteForceSearch;
/// see flann_recogniser_search.hpp for FLANN).
template <class Search = BruteForceSearch>
class Recogniser {
 public:
  explicit Recogniser(std::shared_ptr<const RecogniserModel> model)
      : model_(checked(std::move(model))), window_(model_->window_frames), terms_(model_->window_frames), search_(*model_) {
    const int D = model_->features.dims();
    raw_.resize(D);
    z_.resize(D);
    y_.resize(model_->space.out_dims);
    const int cap = std::max(64, model_->pool_size());
    idx_.resize(static_cast<std::size_t>(cap));
    dst_.resize(static_cast<std::size_t>(cap));
    scratch_.resize(static_cast<std::size_t>(cap * (kBodyPartCount + 2)));
    rawp_.resize(static_cast<std::size_t>(model_->separate_part_features() ? model_->part_space.in_dims : 0));
    zp_.resize(rawp_.size());
    zp_tmp_.resize(rawp_.size());
    const int I = model_->motion_count(), P = model_->motion_pool();
    pool_i_.resize(static_cast<std::size_t>(I * P));
    pool_d_.resize(static_cast<std::size_t>(I * P));
    pool_n_.resize(static_cast<std::size_t>(I));
    slot_first_.resize(static_cast<std::size_t>(I));
    slot_all_.resize(static_cast<std::size_t>(I * model_->config.vote_pool));
    std::iota(slot_all_.begin(), slot_all_.end(), 0);
    slot_live_.resize(slot_all_.size());
    slot_i_.resize(static_cast<std::size_t>(I * model_->config.vote_pool));
    slot_pd_.resize(static_cast<std::size_t>(I * model_->config.vote_pool * kBodyPartCount));
    zv_.resize(static_cast<std::size_t>(D));
    zvb_.resize(static_cast<std::size_t>(D * Eigen::internal::packet_traits<float>::size));
    sq_.resize(static_cast<std::size_t>(std::max(D, I * model_->config.vote_pool)));
    hyp_motion_.resize(model_->config.hypotheses.size());
    expl_i_.resize(static_cast<std::size_t>(2 * model_->pool_size()));
    expl_d_.resize(static_cast<std::size_t>(2 * model_->pool_size()));
    votes_.resize(static_cast<std::size_t>(model_->motion_count()));
    last_good_.fill(Eigen::Vector3d::Zero());
    ever_good_.fill(false);
    cost_unit_ = explanation_units(*model_);
  }

  const RecogniserModel& model() const { return *model_; }
  const Intention& intention() const { return intention_; }
  int window_frames() const { return window_.capacity(); }

  /// Forgets the window (after a tracking gap or a change of performer).
  void reset() {
    window_.clear();
    terms_.clear();
    frame_counter_ = 0;
    intention_ = Intention{};
  }

  /// Adds one frame and returns the intention for the window ending at it. Untracked or
  /// non-finite joints hold their last tracked position; until the window is full, or while a
  /// joint has never been tracked, the intention is DM.
  const Intention& push(const TrackerFrame& in) {
    frame_ = in;
    frame_.joint_count = kTrackerJointCount;
    bool complete = true;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      if (in.tracked(j)) {
        last_good_[j] = in.position[j];
        ever_good_[j] = true;
      } else if (ever_good_[j]) {
        frame_.position[j] = last_good_[j];
      } else {
        frame_.position[j] = Eigen::Vector3d::Zero();
        complete = false;
      }
    }
    if (!std::isfinite(frame_.time)) frame_.time = window_.empty() ? 0.0 : window_.newest().time + 1.0 / model_->rate;
    const double dt = window_.empty() ? 0.0 : frame_.time - window_.newest().time;
    window_.push(frame_);
    if (model_->separate_part_features()) terms_.push(frame_, model_->rate);
    if (!complete || !window_.full()) {
      intention_ = Intention{};
      frame_counter_ = 0;
      return intention_;
    }
    if (frame_counter_++ % model_->config.search_every != 0) {
      if (intention_.db_clip >= 0 && dt > 0) intention_.db_clip_time += dt;
      return intention_;
    }
    // the part features first; the one-run search features are their run-weighted means (no
    // second pass over the frames) when the runs partition the window
    bool have_search = false;
    if (model_->separate_part_features()) {
      // from the frames' and steps' terms kept with the window (the same bits), else the frames
      if (!model_->part_features.compute_terms(terms_, [&](int i) -> const TrackerFrame& { return window_[i]; }, window_.size(), rawp_.data()))
        model_->part_features.compute(window_, model_->rate, rawp_.data());
      have_search = model_->features.merge_runs(model_->part_features, rawp_.data(),
                                                [&](int i) -> const TrackerFrame& { return window_[i]; }, window_.size(), model_->rate, raw_.data());
    }
    if (!have_search) model_->features.compute(window_, model_->rate, raw_.data());
    if (!model_->step_floor.empty())
      step_ = step_speed([&](int i) -> const TrackerFrame& { return window_[i]; }, window_.size(), model_->rate);
    recognise(raw_.data(), rawp_.data(), intention_);
    return intention_;
  }

  /// Recognises one window from its raw search features (model().features layout) and its part
  /// features (model().part_features layout; may be null only when the model compares parts over
  /// the search features, i.e. !model().separate_part_features(): else puppetry::Error). No
  /// allocation. push() computes both from the window.
  void recognise(const double* raw, const double* part_raw, Intention& out) {
    const RecogniserModel& M = *model_;
    window_step_ = step_;  // step evidence of push()'s window; unknown (no check) when called directly
    step_ = std::numeric_limits<double>::quiet_NaN();
    // a window whose root travels (beyond HeadingFeatures' dead zone) steps whatever its legs do
    window_travels_ = false;
    if (!M.step_floor.empty())
      for (int c = 0; c < M.features.parts; ++c) window_travels_ = window_travels_ || raw[M.features.dims() - 1 - c] > 0;
    out = Intention{};
    if (M.separate_part_features() && !part_raw)
      throw Error("Recogniser::recognise: the model compares body parts over their own features (part_subwindows " +
                  std::to_string(M.config.part_subwindows) + "): pass the window's part features");
    for (int d = 0; d < M.space.in_dims; ++d)
      if (!std::isfinite(raw[d])) return;  // DM: nothing can be matched
    if (M.separate_part_features()) {
      for (int d = 0; d < M.part_space.in_dims; ++d)
        if (!std::isfinite(part_raw[d])) return;
      M.standardise_parts(part_raw, zp_tmp_.data(), zp_.data());
      if (!M.swing_floor.empty()) arm_swing(part_raw, M.part_features.parts, swing_);
    }
    M.space.standardise(raw, z_.data());
    M.space.project(z_.data(), y_.data());
    const int I = M.motion_count();
    const int k = std::min(M.config.k, 64);
    const int H = static_cast<int>(M.config.hypotheses.size());
    const int P = M.motion_pool();
    // hypothesis 0: the whole-body k-NN vote over the whole database (= the merge of the
    // motions' pools the other hypotheses vote among: the same windows, the same order)
    int found = search_.knn(y_.data(), k, 0, M.size(), idx_.data(), dst_.data());
    if (found == 0) return;
    hyp_motion_[0] = vote(found);
    // explain the whole-body vote's motion part by part (cost: see explain())
    int best = -1;
    double best_cost = std::numeric_limits<double>::infinity();
    BodyPartMask best_parts = 0;
    int best_nearest = -1;
    float best_d = 0;
    {
      double cost;
      BodyPartMask parts;
      if (explain(hyp_motion_[0], 0, cost, parts)) {
        best = hyp_motion_[0];
        best_cost = cost;
        best_parts = parts;
        best_nearest = expl_i_[0];
        best_d = expl_d_[0];
        std::copy(part_distance_, part_distance_ + kBodyPartCount, best_distance_);
      }
    }
    // The other hypotheses can only change the decision when another motion's cost, at least
    // switch_margin (its margin) plus a non-negative sum, can fall below the whole-body motion's:
    // when that one is explained (not DM) at a cost <= switch_margin, the full vote decides it
    // too, and the hypotheses are skipped (exact, not an approximation).
    // skipped (mc_skip_cost) when that motion leaves no part out at a cost <= mc_skip_cost
    const bool skip = best >= 0 && (best_cost <= M.config.switch_margin || (best_parts == 0 && best_cost <= M.config.mc_skip_cost));
    // step evidence (step_quantile): where the whole body is not explained that well and the
    // explanation hands an arm to the performer, the legs must step as the motion's windows do
    step_gate_ = best < 0 || hands_an_arm(best_parts);
    bool stepped_out = false;  // the whole-body vote's motion ruled out by the step evidence
    if (!skip && best >= 0 && hands_an_arm(best_parts) && !steps_enough(best)) {
      stepped_out = true;
      best = -1;
      best_cost = std::numeric_limits<double>::infinity();
    }
    if (H > 1 && !skip) {
      // each motion's P nearest windows (the same query: BruteForceSearch reuses its scores)
      for (int c = 0; c < I; ++c)
        pool_n_[static_cast<std::size_t>(c)] =
            M.class_end[c] > M.class_begin[c]
                ? search_.knn(y_.data(), P, M.class_begin[c], M.class_end[c], pool_i_.data() + c * P, pool_d_.data() + c * P)
                : 0;
      // per-part distances over the search features to each motion's vote_pool nearest windows
      const int V = M.config.vote_pool;
      int slots = 0;
      const int D = M.space.in_dims;
      for (int r = 0; r < D; ++r) zv_[static_cast<std::size_t>(r)] = z_[static_cast<std::size_t>(M.zv_perm[static_cast<std::size_t>(r)])];
      {
        constexpr int PS = Eigen::internal::packet_traits<float>::size;
        for (int r = 0; r < D; ++r)
          for (int j = 0; j < PS; ++j) zvb_[static_cast<std::size_t>(r * PS + j)] = zv_[static_cast<std::size_t>(r)];
      }
      // a motion's slots: its first vote_pool pool windows; none when the legs' step evidence rules
      // the motion out (step_quantile)
      const auto slot_n = [&](int c) { return steps_enough(c) ? std::min(V, pool_n_[static_cast<std::size_t>(c)]) : 0; };
      for (int c = 0; c < I; ++c) {
        slot_first_[static_cast<std::size_t>(c)] = slots;
        for (int a = 0; a < slot_n(c); ++a, ++slots)
          slot_i_[static_cast<std::size_t>(slots)] = pool_i_[static_cast<std::size_t>(c * P + a)];
      }
      // Exact bound of each hypothesis' k-th distance: any k slots' largest distance bounds it
      // from above, and the whole-body k nearest (idx_, before the hypotheses overwrite it) are k
      // slots: each is among its motion's pool, ranked as in the whole-body order. Slots beyond the
      // bound cannot be among the k nearest, so they are not inserted (same result, same ties).
      int bslot[64];
      int nb = 0;
      if (found == k && slots >= k)
        for (; nb < k; ++nb) {
          const int w = idx_[static_cast<std::size_t>(nb)], c = M.label[static_cast<std::size_t>(w)];
          const int n_c = slot_n(c);
          int q = 0;
          while (q < n_c && pool_i_[static_cast<std::size_t>(c * P + q)] != w) ++q;
          if (q == n_c) break;  // not a slot (vote_pool < k, or an inexact search): no bound
          bslot[nb] = slot_first_[static_cast<std::size_t>(c)] + q;
        }
      // Slots no hypothesis can take (exact): a slot's distance under hypothesis h sums, in part
      // order, the parts h leaves to the motion, non-negative floats, so it is at least the sum
      // over the parts every hypothesis leaves (the torso, by default) in the same order (float
      // addition is monotone). A slot whose sum over those parts exceeds every hypothesis' bound
      // is never among their k nearest; the others (the live slots, in slot order) are summed
      // part by part into slot_pd_ (part-major: part p of live slot q at p * S + q).
      const int S = static_cast<int>(slot_i_.size());
      float hb[64];  // per hypothesis, its bound (+inf: none)
      int live = slots;
      const int* live_slot = slot_all_.data();
      for (int h = 0; h < H; ++h) hb[h] = std::numeric_limits<float>::infinity();
      BodyPartMask common = kAllBodyParts;
      for (int h = 1; h < H; ++h) common &= BodyPartMask(~M.config.hypotheses[static_cast<std::size_t>(h)]);
      if (nb == k) {
        float bpd[kBodyPartCount * 64];
        slot_part_sums(bslot, k, kAllBodyParts, bpd, k);
        float lim = 0.0f;
        for (int h = 1; h < H; ++h) {
          const BodyPartMask hm = M.config.hypotheses[static_cast<std::size_t>(h)];
          for (int a = 0; a < k; ++a) {
            float t = 0.0f;
            for (int p = 0; p < kBodyPartCount; ++p)
              if (!(hm & (1u << p))) t += bpd[p * k + a];
            hb[h] = a == 0 || t > hb[h] ? t : hb[h];
          }
          lim = hb[h] > lim ? hb[h] : lim;
        }
        if (common) {
          slot_part_sums(slot_all_.data(), slots, common, slot_pd_.data(), S);
          live = 0;
          for (int q = 0; q < slots; ++q) {
            float lb = 0.0f;
            for (int p = 0; p < kBodyPartCount; ++p)
              if (common & (1u << p)) lb += slot_pd_[static_cast<std::size_t>(p * S + q)];
            if (!(lb > lim)) slot_live_[static_cast<std::size_t>(live++)] = q;
          }
          live_slot = slot_live_.data();
        }
      }
      slot_part_sums(live_slot, live, kAllBodyParts, slot_pd_.data(), S);
      for (int h = 1; h < H; ++h) {
        const BodyPartMask hm = M.config.hypotheses[static_cast<std::size_t>(h)];
        // the remaining parts' sums, in part order per slot (vectorised over the slots)
        float* t = sq_.data();
        for (int q = 0; q < live; ++q) t[q] = 0.0f;
        for (int p = 0; p < kBodyPartCount; ++p)
          if (!(hm & (1u << p)))
            for (int q = 0; q < live; ++q) t[q] += slot_pd_[static_cast<std::size_t>(p * S + q)];
        const float bound = hb[h];
        int f = 0;
        for (int q = 0; q < live; ++q)
          if (!(t[q] > bound) && (f < k || t[q] < dst_[static_cast<std::size_t>(k - 1)]))
            insert_nearest(t[q], slot_i_[static_cast<std::size_t>(live_slot[q])], k, f);
        hyp_motion_[static_cast<std::size_t>(h)] = f > 0 ? vote(f) : hyp_motion_[0];
      }
      // the other motion proposed by the most hypotheses (ties: the first in the table)
      int other = -1, other_votes = 0;
      for (int h = 1; h < H; ++h) {
        const int m = hyp_motion_[static_cast<std::size_t>(h)];
        if (m == hyp_motion_[0] || m == other) continue;
        int c = 0;
        for (int g = h; g < H; ++g) c += hyp_motion_[static_cast<std::size_t>(g)] == m;
        if (c > other_votes) { other = m; other_votes = c; }
      }
      double cost;
      BodyPartMask parts;
      // the explanation just computed (explain()'s outputs) becomes the best one
      const auto take = [&](int m) {
        const int pc = M.pool_size();
        best = m;
        best_cost = cost;
        best_parts = parts;
        best_nearest = expl_i_[static_cast<std::size_t>(pc)];
        best_d = expl_d_[static_cast<std::size_t>(pc)];
        std::copy(part_distance_, part_distance_ + kBodyPartCount, best_distance_);
      };
      if (other >= 0 && pool_n_[static_cast<std::size_t>(other)] > 0 && explain(other, 1, cost, parts) &&
          (!hands_an_arm(parts) || steps_enough(other))) {
        if (best >= 0) cost += M.config.switch_margin;  // the whole-body vote's motion is the prior
        if (cost < best_cost) take(other);
      }
      // step evidence: the whole-body motion ruled out, every other motion a hypothesis proposes
      // is explained too (no prior: the cheapest explanation decides)
      for (int h = 1; stepped_out && h < H; ++h) {
        const int m = hyp_motion_[static_cast<std::size_t>(h)];
        bool seen = m == other || m == hyp_motion_[0];
        for (int g = 1; g < h && !seen; ++g) seen = hyp_motion_[static_cast<std::size_t>(g)] == m;
        if (seen || m < 0 || pool_n_[static_cast<std::size_t>(m)] <= 0 || !explain(m, 1, cost, parts) ||
            (hands_an_arm(parts) && !steps_enough(m)) || !(cost < best_cost))
          continue;
        take(m);
      }
    }
    if (best < 0) {
      out.mode = Mode::DM;
      out.motion = -1;
      out.user_parts = kAllBodyParts;
      out.g_u = (JointMask(1) << kTrackerJointCount) - 1;
      out.g_mc = 0;
      out.combination = -1;
      return;
    }
    std::copy(best_distance_, best_distance_ + kBodyPartCount, part_distance_);
    const int motion = best;
    const int nearest = best_nearest;  // the motion's nearest window
    out.motion = motion;
    out.db_clip = M.clip[nearest];  // database space (a library clip: PuppetRecogniser maps it)
    out.db_clip_time = M.time[nearest];
    out.clip = -1;
    out.clip_time = 0.0;
    out.distance = std::sqrt(static_cast<double>(best_d));
    // arm swing (swing_fraction): after the vote, so the motion is the one decided without it
    BodyPartMask out_parts = (best_parts | unswung_arms(motion, part_distance_)) & M.config.hc_parts;
    JointMask gu = 0;
    for (int p = 0; p < kBodyPartCount; ++p)
      if (out_parts & (1u << p)) gu |= body_part_joints(p);
    out.g_u = gu;
    out.g_mc = ((JointMask(1) << kTrackerJointCount) - 1) & ~gu;
    out.user_parts = out_parts;
    out.mode = out_parts ? Mode::HC : Mode::MC;
    out.combination = -1;  // the default recogniser has no CombinationTable (intention.hpp)
  }

  /// Step speed of the window push() recognised last (NaN unless the model has step floors).
  double step_speed_of_window() const { return window_step_; }

  /// Arm swing of the last recognised window (arm_swing(): [0] left, [1] right; 0 unless the
  /// model has swing floors).
  const double* arm_swing_of_window() const { return swing_; }

  /// Per-part squared distances of the last recognised window (diagnostics).
  const double* part_distances() const { return part_distance_; }

 private:
  /// Slots whose part distances are summed together: two packets of floats (8 with SSE).
  static constexpr int kSlotGroup = 2 * Eigen::internal::packet_traits<float>::size;
  /// Per-part squared distances out[p * stride + q] (the parts in `parts`) of the permuted window
  /// zv_ to the Zv columns of the slots pos[0..n): per slot and part the float sum of
  /// (zv[r] - col[r])^2 in row order from 0 (the bits of a one-slot-at-a-time loop), the slots in
  /// the lanes of packets: a packet's rows of one packet of slots loaded and transposed at a time
  /// (Eigen's ptranspose), the group's two packets of slots interleaved. No allocation.
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"  // PacketBlock<__m128, 4>, as inside Eigen
#endif
  void slot_part_sums(const int* pos, int n, BodyPartMask parts, float* out, int stride) const {
    namespace ei = Eigen::internal;
    using Packet = ei::packet_traits<float>::type;
    constexpr int PS = ei::packet_traits<float>::size;
    constexpr int B = kSlotGroup / PS;
    const RecogniserModel& M = *model_;
    const float* zvb = zvb_.data();
    for (int g = 0; g < n; g += kSlotGroup) {
      const float* col[kSlotGroup];
      for (int j = 0; j < kSlotGroup; ++j) col[j] = M.Zv.col(slot_i_[static_cast<std::size_t>(pos[std::min(g + j, n - 1)])]).data();
      for (int p = 0; p < kBodyPartCount; ++p) {
        if (!(parts & (1u << p))) continue;
        const int rb = M.zv_begin[static_cast<std::size_t>(p)], re = M.zv_begin[static_cast<std::size_t>(p) + 1];
        Packet acc[B];
        for (int b = 0; b < B; ++b) acc[b] = ei::pset1<Packet>(0.0f);
        int r = rb;
        for (; r + PS <= re; r += PS)
          for (int b = 0; b < B; ++b) {
            ei::PacketBlock<Packet, PS> rows;
            for (int j = 0; j < PS; ++j) rows.packet[j] = ei::ploadu<Packet>(col[b * PS + j] + r);
            ei::ptranspose(rows);  // rows.packet[i]: row r + i of the packet's slots
            for (int i = 0; i < PS; ++i) {
              const Packet e = ei::psub(rows.packet[i], ei::ploadu<Packet>(zvb + (r + i) * PS));  // -(z - col): same square
              acc[b] = ei::padd(acc[b], ei::pmul(e, e));
            }
          }
        for (; r < re; ++r)
          for (int b = 0; b < B; ++b) {
            EIGEN_ALIGN_MAX float v[PS];
            for (int j = 0; j < PS; ++j) v[j] = col[b * PS + j][r];
            const Packet e = ei::psub(ei::pload<Packet>(v), ei::ploadu<Packet>(zvb + r * PS));
            acc[b] = ei::padd(acc[b], ei::pmul(e, e));
          }
        EIGEN_ALIGN_MAX float t[kSlotGroup];
        for (int b = 0; b < B; ++b) ei::pstore(t + b * PS, acc[b]);
        for (int j = 0; j < kSlotGroup && g + j < n; ++j) out[p * stride + g + j] = t[j];
      }
    }
  }
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
  static std::shared_ptr<const RecogniserModel> checked(std::shared_ptr<const RecogniserModel> m) {
    if (!m) throw Error("Recogniser: no model");
    if (m->size() == 0) throw Error("Recogniser: model has no windows");
    if (m->window_frames < 2) throw Error("Recogniser: model window of " + std::to_string(m->window_frames) + " frames");
    return m;
  }
  static int parts_in(BodyPartMask m) {
    int c = 0;
    for (int p = 0; p < kBodyPartCount; ++p) c += (m >> p) & 1u;
    return c;
  }
  /// Keeps the k nearest (d, i) seen so far in idx_ / dst_ (ascending; ties: the first met).
  void insert_nearest(float v, int i, int k, int& found) {
    int* idx = idx_.data();
    float* d = dst_.data();
    if (found < k) {
      int p = found++;
      while (p > 0 && d[p - 1] > v) { d[p] = d[p - 1]; idx[p] = idx[p - 1]; --p; }
      d[p] = v; idx[p] = i;
    } else if (v < d[k - 1]) {
      int p = k - 1;
      while (p > 0 && d[p - 1] > v) { d[p] = d[p - 1]; idx[p] = idx[p - 1]; --p; }
      d[p] = v; idx[p] = i;
    }
  }
  /// Class-balanced vote over the `found` neighbours in idx_ (ties: the motion met first).
  int vote(int found) {
    const RecogniserModel& M = *model_;
    std::fill(votes_.begin(), votes_.end(), 0.0);
    for (int a = 0; a < found; ++a) votes_[static_cast<std::size_t>(M.label[idx_[a]])] += M.vote_weight[M.label[idx_[a]]];
    int motion = 0;
    for (int c = 1; c < M.motion_count(); ++c)
      if (votes_[c] > votes_[motion] || (votes_[c] == votes_[motion] && first_of(c, found) < first_of(motion, found)))
        motion = c;
    return motion;
  }
  /// Explains `motion` part by part (the window's part distances to its pool_size() nearest
  /// windows, candidates in slot `slot` of expl_i_ / expl_d_): false when it has no windows or
  /// dm_out_parts parts beyond their DM thresholds; else `parts` beyond their HC thresholds and
  /// cost = sum over the six parts of d_p / threshold_p, a part beyond its threshold costing
  /// part_penalty instead (it is the performer's).
  bool explain(int motion, int slot, double& cost, BodyPartMask& parts) {
    const RecogniserModel& M = *model_;
    const int pc = M.pool_size();
    int* cand = expl_i_.data() + slot * pc;
    float* cd = expl_d_.data() + slot * pc;
    if (M.class_end[motion] <= M.class_begin[motion]) return false;
    const int kc = search_.knn(y_.data(), pc, M.class_begin[motion], M.class_end[motion], cand, cd);
    if (kc == 0) return false;
    int dm_count = 0;
    classify_parts(motion, cand, kc, parts, dm_count);
    if (dm_count >= M.config.dm_out_parts) return false;
    cost = 0;
    if (M.config.limb_cost) {
      const double* unit = cost_unit_.data() + static_cast<std::size_t>(motion) * kBodyPartCount;
      for (int p = 0; p < kBodyPartCount; ++p)
        if (M.config.hc_parts & (1u << p)) cost += (parts & (1u << p)) ? M.config.part_penalty : part_distance_[p] / unit[p];
      return true;
    }
    for (int p = 0; p < kBodyPartCount; ++p)
      cost += (parts & (1u << p)) ? M.config.part_penalty : part_distance_[p] / std::max(1e-30, M.threshold(motion, p));
    return true;
  }
  /// Step evidence (RecogniserConfig::step_quantile): false when the window's legs step less than
  /// the motion's floor (unknown step speed or no floors: true).
  /// True when an explanation hands an arm to the performer (the step evidence applies there).
  static bool hands_an_arm(BodyPartMask parts) { return (parts & ((1u << kBodyLeftArm) | (1u << kBodyRightArm))) != 0; }
  bool steps_enough(int motion) const {
    const auto& f = model_->step_floor;
    return f.empty() || !step_gate_ || window_travels_ || !(window_step_ >= 0) || window_step_ >= f[static_cast<std::size_t>(motion)];
  }
  /// Per motion and body part, the unit of explain()'s cost with limb_cost: sqrt(HC threshold x
  /// the median over motions of that part's HC threshold) (motions x kBodyPartCount). Offline.
  static std::vector<double> explanation_units(const RecogniserModel& M) {
    const int I = M.motion_count();
    std::vector<double> unit(static_cast<std::size_t>(I * kBodyPartCount)), t(static_cast<std::size_t>(I));
    for (int p = 0; p < kBodyPartCount; ++p) {
      for (int c = 0; c < I; ++c) t[static_cast<std::size_t>(c)] = M.threshold(c, p);
      std::sort(t.begin(), t.end());
      const double median = t[static_cast<std::size_t>(I / 2)];  // the upper median
      for (int c = 0; c < I; ++c)
        unit[static_cast<std::size_t>(c * kBodyPartCount + p)] = std::max(1e-30, std::sqrt(M.threshold(c, p) * median));
    }
    return unit;
  }
  /// Per-part distances of the window to the candidates cand[0..kc) of `motion` (ascending
  /// whole-window distance) into part_distance_, and the parts beyond its HC / DM thresholds.
  void classify_parts(int motion, const int* cand, int kc, BodyPartMask& out_parts, int& out_count) {
    const RecogniserModel& M = *model_;
    M.part_distances_to(M.separate_part_features() ? zp_.data() : z_.data(), cand, kc, scratch_.data(), M.config.local_scale,
                        part_distance_);
    out_parts = 0;
    out_count = 0;
    for (int p = 0; p < kBodyPartCount; ++p) {
      if (part_distance_[p] > M.threshold(motion, p)) out_parts |= BodyPartMask(1u << p);
      if (part_distance_[p] > M.dm_threshold(motion, p)) ++out_count;
    }
  }
  /// Arm swing (RecogniserConfig::swing_fraction): the arms of the decided explanation by
  /// `motion` (part distances d) that do not swing in step with the legs as the motion's windows
  /// do: swing under the motion's floor, distance at least swing_gate x the HC threshold.
  BodyPartMask unswung_arms(int motion, const double* d) const {
    const RecogniserModel& M = *model_;
    if (M.swing_floor.empty()) return 0;
    const double* f = M.swing_floor.data() + 2 * static_cast<std::size_t>(motion);
    const double g = M.config.swing_gate;
    BodyPartMask out = 0;
    if (swing_[0] < f[0] && d[kBodyLeftArm] >= g * M.threshold(motion, kBodyLeftArm)) out |= BodyPartMask(1u << kBodyLeftArm);
    if (swing_[1] < f[1] && d[kBodyRightArm] >= g * M.threshold(motion, kBodyRightArm)) out |= BodyPartMask(1u << kBodyRightArm);
    return out;
  }
  int first_of(int c, int found) const {
    for (int a = 0; a < found; ++a)
      if (model_->label[idx_[a]] == c) return a;
    return found;
  }

  std::shared_ptr<const RecogniserModel> model_;
  FeatureWindow window_;
  HeadingTerms terms_;  // the window's per-frame and per-step feature terms (part features)
  Search search_;
  TrackerFrame frame_;
  std::array<Eigen::Vector3d, kTrackerJointCount> last_good_;
  std::array<bool, kTrackerJointCount> ever_good_;
  std::vector<double> raw_;
  std::vector<float> z_, y_;
  std::vector<int> idx_;
  std::vector<float> dst_;
  std::vector<double> scratch_;   // part_distances_to
  std::vector<int> pool_i_, pool_n_, slot_i_, hyp_motion_;  // per motion pools, vote slots, proposed motions
  std::vector<int> slot_first_;   // per motion, its first slot
  std::vector<int> slot_all_, slot_live_;  // 0, 1, ... (every slot); the slots a hypothesis can take
  std::vector<float> pool_d_, slot_pd_, zv_, sq_;
  std::vector<float> zvb_;        // zv_, each value repeated over a packet's lanes
  std::vector<int> expl_i_;       // the explained motions' part-rule candidates
  std::vector<float> expl_d_;
  std::vector<double> rawp_;      // part features (part_subwindows > 1)
  std::vector<float> zp_, zp_tmp_;
  std::vector<double> votes_;
  std::vector<double> cost_unit_;  // explain()'s per motion and part unit (explanation_units)
  double step_ = std::numeric_limits<double>::quiet_NaN();         // push()'s window step speed, for recognise()
  double window_step_ = std::numeric_limits<double>::quiet_NaN();  // the one recognise() uses (steps_enough)
  bool window_travels_ = false;  // the window's root travels (HeadingFeatures' travel block > 0)
  bool step_gate_ = true;  // the whole-body vote's explanation hands an arm to the performer (or fails)
  double part_distance_[kBodyPartCount] = {};
  double swing_[2] = {0.0, 0.0};  // the window's arm swing (left, right; swing_fraction)
  double best_distance_[kBodyPartCount] = {};
  Intention intention_;
  long frame_counter_ = 0;
};

}  // namespace puppetry

// --- compiled unit (packaging): extern templates when puppetry::compiled is linked ---
#define PUPPETRY_EXTERN_RECOGNISER
#include <puppetry/detail/compiled.hpp>
