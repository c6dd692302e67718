// puppetry — the extension points, stated once: feature set, kNN engine, recogniser, skeleton
// source, paper search. Each is a compile-time trait (C++17 detection, no virtual dispatch; the
// interfaces are documented where the shipped implementation lives: paper/features.hpp "The
// FeatureSet concept", knn_search.hpp "The kNN engine concept", controller.hpp, skeleton_source.hpp,
// paper/paper_model.hpp), and the shipped types are checked against them below.
//   is_feature_set_v<F>        PaperFeatures, HeadingFeatures' compute layout (paper Sect. 4.1)
//   is_knn_engine_v<E, S>      BruteForceKnn, FlannSearch (flann_search.hpp checks itself)
//   is_recogniser_v<R>         Recogniser<>, ScriptedRecogniser (controller.hpp)
//   is_skeleton_source_v<S>    FrameSequence and the adapters' sources (skeleton_source.hpp)
//   is_paper_search_v<P, S>    ExhaustiveSearch, MaskSearch (Algorithm 1)
#pragma once

#include <puppetry/control/controller.hpp>  // is_recogniser_v (defined there), ScriptedRecogniser
#include <puppetry/core/intention.hpp>
#include <puppetry/input/skeleton_source.hpp>  // is_skeleton_source_v (defined there)
#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/knn_search.hpp>
#include <puppetry/recognition/paper/exhaustive_search.hpp>
#include <puppetry/recognition/paper/features.hpp>
#include <puppetry/recognition/paper/mask_search.hpp>
#include <puppetry/recognition/paper/paper_model.hpp>
#include <puppetry/recognition/paper/paper_recogniser.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <string>
#include <type_traits>
#include <utility>

namespace puppetry {

namespace concepts_detail {
template <class... T>
using void_t = std::void_t<T...>;

template <class F, class = void>
struct feature_set : std::false_type {};
template <class F>
struct feature_set<
    F, void_t<typename F::Scalar, decltype(std::declval<const F&>().dimension()), decltype(std::declval<const F&>().joint_count()),
              decltype(std::declval<const F&>().frame_joint(0)), decltype(std::declval<const F&>().joint_name(0)),
              decltype(std::declval<const F&>().joint_of(0)), decltype(std::declval<const F&>().group_of(0)),
              decltype(std::declval<const F&>().compute(std::declval<const FeatureWindow&>(),
                                                        std::declval<typename F::Scalar*>()))>>
    : std::bool_constant<std::is_convertible_v<decltype(std::declval<const F&>().dimension()), int> &&
                         std::is_convertible_v<decltype(std::declval<const F&>().joint_count()), int> &&
                         std::is_convertible_v<decltype(std::declval<const F&>().joint_name(0)), std::string> &&
                         std::is_convertible_v<decltype(std::declval<const F&>().compute(
                                                   std::declval<const FeatureWindow&>(), std::declval<typename F::Scalar*>())),
                                               JointMask>> {};

template <class E, class S, class = void>
struct knn_engine : std::false_type {};
template <class E, class S>
struct knn_engine<E, S,
                  void_t<decltype(std::declval<const E&>().dimension()), decltype(std::declval<const E&>().size()),
                         decltype(std::declval<E&>().knn(std::declval<const S*>(), 1, 0, 1, std::declval<int*>(),
                                                         std::declval<S*>()))>>
    : std::bool_constant<std::is_convertible_v<decltype(std::declval<E&>().knn(std::declval<const S*>(), 1, 0, 1,
                                                                                 std::declval<int*>(), std::declval<S*>())),
                                               int>> {};

template <class P, class S, class = void>
struct paper_search : std::false_type {};
template <class P, class S>
struct paper_search<P, S,
                    void_t<decltype(std::declval<P&>().run(std::declval<const S*>(), JointMask{})),
                           decltype(std::declval<P&>().run(std::declval<const S*>(), JointMask{}, std::declval<Intention&>())),
                           decltype(std::declval<const P&>().model())>>
    : std::is_convertible<decltype(std::declval<P&>().run(std::declval<const S*>(), JointMask{})), SearchResult> {};
}  // namespace concepts_detail

/// F turns a FeatureWindow into a feature vector (paper/features.hpp "The FeatureSet concept").
template <class F>
inline constexpr bool is_feature_set_v = concepts_detail::feature_set<F>::value;

/// E answers k-nearest-neighbour queries over rows of scalar S (knn_search.hpp "The kNN engine
/// concept": knn(q, k, begin, end, indices, dist_sq) -> found).
template <class E, class S = float>
inline constexpr bool is_knn_engine_v = concepts_detail::knn_engine<E, S>::value;

/// P runs the paper's search (Algorithm 1) on a query of scalar S: run(q, still[, out]) ->
/// SearchResult, over model() (paper/paper_model.hpp).
template <class P, class S = float>
inline constexpr bool is_paper_search_v = concepts_detail::paper_search<P, S>::value;

// is_recogniser_v<R> (push(const TrackerFrame&) -> const Intention&) is defined in
// control/controller.hpp and is_skeleton_source_v<S> (next, joints, nominal_rate) in
// input/skeleton_source.hpp, next to their users; both are re-exported by this header.

// ---- the shipped types satisfy their concepts --------------------------------------------------
static_assert(is_feature_set_v<PaperFeatures<float>>, "PaperFeatures<float> is a FeatureSet");
static_assert(is_feature_set_v<PaperFeatures<double>>, "PaperFeatures<double> is a FeatureSet");
static_assert(!is_feature_set_v<int>, "int is not a FeatureSet");

static_assert(is_knn_engine_v<BruteForceKnn<float>, float>, "BruteForceKnn<float> is a kNN engine");
static_assert(is_knn_engine_v<BruteForceKnn<double>, double>, "BruteForceKnn<double> is a kNN engine");
static_assert(!is_knn_engine_v<int>, "int is not a kNN engine");

static_assert(is_recogniser_v<Recogniser<>>, "Recogniser<> is a recogniser");
static_assert(is_recogniser_v<ScriptedRecogniser>, "ScriptedRecogniser is a recogniser");
static_assert(!is_recogniser_v<int>, "int is not a recogniser");

static_assert(is_skeleton_source_v<FrameSequence>, "FrameSequence is a skeleton source");
static_assert(!is_skeleton_source_v<int>, "int is not a skeleton source");

static_assert(is_paper_search_v<ExhaustiveSearch<float>, float>, "ExhaustiveSearch<float> is a paper search");
static_assert(is_paper_search_v<MaskSearch<float>, float>, "MaskSearch<float> is a paper search");
static_assert(!is_paper_search_v<int>, "int is not a paper search");

}  // namespace puppetry
