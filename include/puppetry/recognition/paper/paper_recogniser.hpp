// puppetry — PaperRecogniser: the paper's method end to end, window in, Intention out (Sect. 4:
// Eq. 1-2 features, Sect. 4.2 labels and gate, Sect. 4.3 table, Sect. 4.4 thresholds and search).
#pragma once

#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/paper/constraint_gate.hpp>
#include <puppetry/recognition/paper/exhaustive_search.hpp>
#include <puppetry/recognition/paper/features.hpp>
#include <puppetry/recognition/paper/joint_labels.hpp>
#include <puppetry/recognition/paper/mask_search.hpp>
#include <puppetry/recognition/paper/paper_model.hpp>
#include <puppetry/recognition/paper/thresholds.hpp>

#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace puppetry {

/// Options of the faithful reference mode.
struct PaperRecogniserOptions {
  double slack = 1.0;                   ///< global threshold slack (1 = the paper's maximum deviations)
  bool gate = true;                     ///< constrained-joint gate on (switch off for mocap input)
  double still_max_displacement = 0.10; ///< StillnessGate threshold, metres
  bool pool_sigma_over_active = true;   ///< σ pooled over each motion's active joints (else all joints)
};

/// Built offline from per-motion training data; recognise() is the per-frame runtime step
/// (no allocation). Search = MaskSearch<S> (default) or ExhaustiveSearch<S>: same answer.
/// FeatureSet = PaperFeatures<S> (the paper) or any FeatureSet with Scalar S (its group-0 /
/// group-1 dimensions of a joint are that joint's position / velocity, see thresholds.hpp).
template <class S = float, class Search = MaskSearch<S>, class FeatureSet = PaperFeatures<S>>
class PaperRecogniser {
 public:
  using Scalar = S;
  static_assert(std::is_same<typename FeatureSet::Scalar, S>::value, "PaperRecogniser: FeatureSet::Scalar must be S");

  /// From per-motion lists of per-window feature vectors (`training[i][w]`, features.dimension() values).
  /// The labels' joint names must be the feature set's joint names, in order.
  PaperRecogniser(const MotionLabels& labels, FeatureSet features, const std::vector<std::vector<std::vector<S>>>& training,
                  PaperRecogniserOptions options = {})
      : features_(std::move(features)), options_(options) {
    labels.validate();
    if (labels.joint_count() != features_.joint_count())
      throw Error(labels.source + ": labels have " + std::to_string(labels.joint_count()) + " joints, the feature set " +
                  std::to_string(features_.joint_count()));
    for (int k = 0; k < features_.joint_count(); ++k)
      if (labels.joints[static_cast<std::size_t>(k)] != features_.joint_name(k))
        throw Error(labels.source + ": label joint " + std::to_string(k) + " is '" + labels.joints[static_cast<std::size_t>(k)] +
                    "' but the feature set's joint " + std::to_string(k) + " is '" + features_.joint_name(k) + "'");
    if (static_cast<int>(training.size()) != labels.size())
      throw Error(labels.source + ": " + std::to_string(labels.size()) + " motions labelled, training data for " + std::to_string(training.size()));
    const std::vector<JointMask> pool = options.pool_sigma_over_active ? labels.active_masks() : std::vector<JointMask>{};
    PaperThresholds<S> th;
    if constexpr (std::is_same<FeatureSet, PaperFeatures<S>>::value)
      th = paper_thresholds<S>(training, features_.joint_count(), options.slack, pool);
    else
      th = paper_thresholds<S>(layout_of(features_), training, options.slack, pool);
    model_ = std::make_shared<const PaperModel<S>>(labels, std::move(th));
    search_ = std::make_unique<Search>(model_);
    gate_ = StillnessGate(features_, labels.all_constrained(), options.still_max_displacement, options.gate);
    query_.resize(static_cast<std::size_t>(features_.dimension()));
    names_ = labels;
  }

  /// From per-motion lists of windows (`windows[i]` = the training windows of motion i's clips).
  /// Throws puppetry::Error naming motion and window when a window has an untracked joint.
  static PaperRecogniser from_windows(const MotionLabels& labels, FeatureSet features,
                                      const std::vector<std::vector<FeatureWindow>>& windows, PaperRecogniserOptions options = {}) {
    return PaperRecogniser(labels, features, features_of(features, windows, labels.motions), options);
  }

  /// Features of every window (offline helper; also what the eval tool feeds the constructor).
  static std::vector<std::vector<std::vector<S>>> features_of(const FeatureSet& features, const std::vector<std::vector<FeatureWindow>>& windows,
                                                              const std::vector<MotionLabel>& motions = {}) {
    std::vector<std::vector<std::vector<S>>> out(windows.size());
    const JointMask all = layout_of(features).joints();  // the joints that have features
    for (std::size_t i = 0; i < windows.size(); ++i)
      for (std::size_t w = 0; w < windows[i].size(); ++w) {
        std::vector<S> f(static_cast<std::size_t>(features.dimension()));
        const JointMask valid = features.compute(windows[i][w], f.data());
        if ((valid & all) != all)
          throw Error("PaperRecogniser: motion " + (i < motions.size() ? "'" + motions[i].name + "'" : std::to_string(i)) + " window " +
                      std::to_string(w) + ": joints untracked or window shorter than 2 frames (valid mask " + std::to_string(valid) + ")");
        out[i].push_back(std::move(f));
      }
    return out;
  }

  /// Window in, Intention out (the per-frame step; no allocation). Returns the search result.
  SearchResult recognise(const FeatureWindow& w, Intention& out) {
    features_.compute(w, query_.data());
    still_ = gate_.still(w);
    return search_->run(query_.data(), still_, out);
  }

  /// The same from a precomputed feature vector (dimension() values) and still mask.
  SearchResult recognise_features(const S* f, int size, JointMask still, Intention& out) {
    model_->check_dimension(size);
    return search_->run(f, still, out);
  }

  const FeatureSet& features() const { return features_; }
  const PaperModel<S>& model() const { return *model_; }
  std::shared_ptr<const PaperModel<S>> shared_model() const { return model_; }
  const MotionLabels& labels() const { return names_; }
  const StillnessGate& gate() const { return gate_; }
  const PaperRecogniserOptions& options() const { return options_; }
  int dimension() const { return features_.dimension(); }
  /// The last query's features and still mask (for diagnostics).
  const std::vector<S>& last_features() const { return query_; }
  JointMask last_still() const { return still_; }

 private:
  FeatureSet features_;
  PaperRecogniserOptions options_;
  std::shared_ptr<const PaperModel<S>> model_;
  std::unique_ptr<Search> search_;
  StillnessGate gate_;
  std::vector<S> query_;
  JointMask still_ = kAllJoints;
  MotionLabels names_;
};

}  // namespace puppetry

// --- compiled unit (packaging): extern templates when puppetry::compiled is linked ---
#define PUPPETRY_EXTERN_PAPER_RECOGNISER
#include <puppetry/detail/compiled.hpp>
