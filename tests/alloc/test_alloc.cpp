// Zero-allocation test (ARCHITECTURE.md "runtime: no heap allocation after construction";
// issue 6). Not a timing test: every runtime call below runs many times after construction and
// one warm-up call, under a counting global allocator (alloc_hook.hpp), and must allocate nothing.
#include <alloc_hook.hpp>

#include <catch2/catch.hpp>

#include <puppetry/core/tracker_frame.hpp>
#include <synthetic_frames.hpp>  // tests/support

#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace {

/// A performer swinging arms and legs in place (tests/support/synthetic_frames.hpp, shared with
/// puppetry-bench): frame k at rate_hz with `joints` joints.
puppetry::TrackerFrame frame_at(int k, int joints = puppetry::kTrackerJointCount, double rate_hz = 30.0) {
  return puppetry_support::synthetic_frame(k, joints, rate_hz);
}

}  // namespace

TEST_CASE("alloc hook: counts operator new, std::vector growth and malloc", "[alloc]") {
  CHECK(allocations_during([] {
          int* p = new int(3);
          delete p;
        }) == 1);
  CHECK(allocations_during([] {
          std::vector<double> v;
          v.push_back(1.0);
        }) >= 1);
  CHECK(allocations_during([] { auto p = std::make_unique<double[]>(64); }) == 1);
#if ALLOC_HOOK_MALLOC
  CHECK(allocations_during([] { Eigen::VectorXd v = Eigen::VectorXd::Zero(64); (void)v; }) == 1);
  CHECK(allocations_during([] { std::free(std::malloc(32)); }) == 1);
#else
  WARN("malloc interposition off (sanitizer build): Eigen's std::malloc allocations are not counted");
#endif
  CHECK(allocations_during([] { volatile int x = 1; (void)x; }) == 0);
}

#include <puppetry/recognition/feature_window.hpp>

TEST_CASE("alloc: FeatureWindow::push allocates nothing", "[alloc]") {
  puppetry::FeatureWindow w(8);
  int k = 0;
  const long long n = allocations_during([&] {
    for (; k < 1000; ++k) w.push(frame_at(k));
  });
  CHECK(n == 0);
}

#include <puppetry/recognition/paper/features.hpp>

TEST_CASE("alloc: PaperFeatures::compute allocates nothing (15 and 31 joints)", "[alloc]") {
  for (int joints : {15, 31}) {
    const auto fs = joints == 15 ? puppetry::PaperFeatures<float>() : puppetry::PaperFeatures<float>::all_joints(joints, 0);
    puppetry::FeatureWindow w(joints == 15 ? 8 : 31);
    std::vector<float> out(static_cast<std::size_t>(fs.dimension()));
    for (int k = 0; k < w.capacity(); ++k) w.push(frame_at(k, joints));
    fs.compute(w, out.data());  // warm-up
    puppetry::JointMask valid = 0;
    const long long n = allocations_during([&] {
      for (int k = 0; k < 500; ++k) {
        w.push(frame_at(w.capacity() + k, joints));
        valid |= fs.compute(w, out.data());
      }
    });
    INFO("joints " << joints);
    CHECK(n == 0);
    CHECK(valid != 0);
  }
}

#include <puppetry/recognition/heading_features.hpp>

TEST_CASE("alloc: HeadingFeatures::compute allocates nothing", "[alloc]") {
  for (int parts : {1, 2, 3}) {
    const puppetry::HeadingFeatures fs(parts);
    puppetry::FeatureWindow w(8);
    std::vector<double> out(static_cast<std::size_t>(fs.dims()));
    for (int k = 0; k < w.capacity(); ++k) w.push(frame_at(k));
    fs.compute(w, 30.0, out.data());
    const long long n = allocations_during([&] {
      for (int k = 0; k < 500; ++k) {
        w.push(frame_at(8 + k));
        fs.compute(w, 30.0, out.data());
      }
    });
    INFO("parts " << parts);
    CHECK(n == 0);
  }
}

#include <puppetry/recognition/paper/exhaustive_search.hpp>
#include <puppetry/recognition/paper/mask_search.hpp>

namespace {

/// A random paper model: the paper's 9-motion labels on 15 joints, or one motion with 12 active
/// joints on 31 (a 4096-entry table).
std::shared_ptr<const puppetry::PaperModel<float>> random_model(bool paper, std::mt19937& rng) {
  using puppetry::JointMask;
  std::vector<JointMask> active, constrained;
  int J = 15;
  if (paper) {
    const JointMask upper = 0x1u | 0x10u | 0x20u | 0x40u | 0x80u, knees = (1u << 11) | (1u << 12), feet = (1u << 13) | (1u << 14);
    for (int i = 0; i < 7; ++i) {
      active.push_back(upper);
      constrained.push_back(feet);
    }
    for (int i = 0; i < 2; ++i) {
      active.push_back(upper | knees);
      constrained.push_back(0);
    }
  } else {
    J = 31;
    active.push_back(0xFFFu << 3);
    constrained.push_back(1u << 30);
  }
  puppetry::PaperThresholds<float> t;
  t.motions = static_cast<int>(active.size());
  t.joints = J;
  std::uniform_real_distribution<float> u(0.1f, 1.0f), ut(0.05f, 0.2f);
  for (int x = 0; x < t.motions * J; ++x) {
    t.mean_p.push_back(u(rng));
    t.mean_v.push_back(2.0f * u(rng));
    t.max_dev_p.push_back(ut(rng));
    t.max_dev_v.push_back(2.0f * ut(rng));
  }
  t.tau_p = t.max_dev_p;
  t.tau_v = t.max_dev_v;
  return std::make_shared<const puppetry::PaperModel<float>>(active, constrained, t);
}

}  // namespace

TEST_CASE("alloc: ExhaustiveSearch::run and MaskSearch::run allocate nothing", "[alloc]") {
  std::mt19937 rng(3);
  for (bool paper : {true, false}) {
    const auto model = random_model(paper, rng);
    puppetry::ExhaustiveSearch<float> ex(model);
    puppetry::MaskSearch<float> mask(model);
    std::vector<std::vector<float>> queries(64, std::vector<float>(static_cast<std::size_t>(model->dimension())));
    // Near a random motion's means (about 60 % of the joints within thresholds): MC, HC and DM.
    std::uniform_real_distribution<float> u(-1.6f, 1.6f);
    const auto& th = model->thresholds();
    for (auto& q : queries) {
      const int i = static_cast<int>(rng() % static_cast<unsigned>(th.motions));
      for (int k = 0; k < th.joints; ++k) {
        q[static_cast<std::size_t>(k)] = th.mean_p[th.at(i, k)] + u(rng) * th.tau_p[th.at(i, k)];
        q[static_cast<std::size_t>(th.joints + k)] = th.mean_v[th.at(i, k)] + u(rng) * th.tau_v[th.at(i, k)];
      }
    }
    puppetry::Intention intention;
    ex.run(queries[0].data(), puppetry::kAllJoints, intention);  // warm-up
    mask.run(queries[0].data(), puppetry::kAllJoints, intention);
    int agree = 0, found = 0;
    const long long n = allocations_during([&] {
      for (int k = 0; k < 640; ++k) {
        const auto& q = queries[static_cast<std::size_t>(k % 64)];
        const puppetry::JointMask still = (k & 1) ? puppetry::kAllJoints : 0u;
        const int a = ex.run(q.data(), still, intention).index;
        const int b = mask.run(q.data(), still, intention).index;
        agree += a == b;
        found += a != 0;
      }
    });
    INFO((paper ? "paper 472-entry table" : "4096-entry table"));
    CHECK(n == 0);
    CHECK(agree == 640);
    CHECK(found > 0);
  }
}

#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/recogniser.hpp>

namespace {

/// Synthetic motion i (the 15 TrackerJoints swinging at a motion-specific rate), frame k.
puppetry::TrackerFrame motion_frame(int motion, int k, double rate = 30.0) { return puppetry_support::synthetic_motion_frame(motion, k, rate); }

}  // namespace

TEST_CASE("alloc: default Recogniser::push allocates nothing after construction (both part rules, both hypothesis paths)", "[alloc]") {
  using namespace puppetry;
  for (int variant = 0; variant < 3; ++variant) {
    const bool whole_window = variant == 1;
    INFO((whole_window ? "whole-window part rule" : "default sub-window part rule") << (variant == 2 ? ", hypotheses on MC windows too" : ""));
    RecogniserConfig cfg;
    if (whole_window) cfg.whole_window_parts();
    if (variant == 2) cfg.mc_skip_cost = 0.0;  // the full hypothesis vote wherever it can matter
    cfg.window_ms = 256.0;
    const std::vector<std::string> motions = {"idle", "walk_forward", "run_forward"};
    MotionDatabase<HeadingFeatures> db(motions, HeadingFeatures(cfg.parts), 30.0);
    for (int i = 0; i < 3; ++i)
      for (int s = 0; s < 2; ++s) {
        std::vector<TrackerFrame> frames;
        for (int k = 0; k < 120; ++k) frames.push_back(motion_frame(i, k + 17 * s));
        db.add_frames("m" + std::to_string(i) + "_" + std::to_string(s), "s" + std::to_string(s), i, frames);
      }
    db.build_windows(FeatureWindow::frames_for(cfg.window_ms, 30.0));
    std::vector<int> train(db.windows.size());
    for (std::size_t w = 0; w < train.size(); ++w) train[w] = static_cast<int>(w);
    auto model = std::make_shared<const RecogniserModel>(train_recogniser(db, train, cfg));
    Recogniser<BruteForceSearch> rec(model);
    int k = 0;
    for (; k < rec.window_frames() + 2; ++k) rec.push(motion_frame(1, k));  // fill + warm-up
    int not_dm = 0;
    const long long n = allocations_during([&] {
      for (int e = 0; e < 300; ++e, ++k) {
        TrackerFrame f = motion_frame((k / 100) % 3, k);
        if (e % 50 == 7) f.confidence[kLeftHand] = 0.0f;  // an untracked joint holds its last position
        not_dm += rec.push(f).mode != Mode::DM;
      }
    });
    CHECK(n == 0);
    CHECK(not_dm > 0);
  }
}

#include <puppetry/recognition/paper/paper_recogniser.hpp>

TEST_CASE("alloc: PaperRecogniser::recognise (features + gate + search) allocates nothing", "[alloc]") {
  using namespace puppetry;
  const MotionLabels labels = MotionLabels::paper();
  std::vector<std::vector<FeatureWindow>> windows(static_cast<std::size_t>(labels.size()));
  for (int i = 0; i < labels.size(); ++i)
    for (int s = 0; s < 20; ++s) {
      FeatureWindow w(8);
      for (int k = 0; k < 8; ++k) w.push(frame_at(k + 3 * s + i, kTrackerJointCount, 30.0 * (1.0 + 0.1 * i)));
      windows[static_cast<std::size_t>(i)].push_back(w);
    }
  for (bool mask : {true, false}) {
    FeatureWindow live(8);
    for (int k = 0; k < 8; ++k) live.push(frame_at(k));
    Intention out;
    long long n = 0;
    if (mask) {
      auto rec = PaperRecogniser<float, MaskSearch<float>>::from_windows(labels, PaperFeatures<float>(), windows);
      rec.recognise(live, out);
      n = allocations_during([&] {
        for (int k = 8; k < 300; ++k) {
          live.push(frame_at(k));
          rec.recognise(live, out);
        }
      });
    } else {
      auto rec = PaperRecogniser<float, ExhaustiveSearch<float>>::from_windows(labels, PaperFeatures<float>(), windows);
      rec.recognise(live, out);
      n = allocations_during([&] {
        for (int k = 8; k < 300; ++k) {
          live.push(frame_at(k));
          rec.recognise(live, out);
        }
      });
    }
    INFO((mask ? "MaskSearch" : "ExhaustiveSearch"));
    CHECK(n == 0);
  }
}

#include <puppetry/recognition/knn_search.hpp>

namespace {
std::vector<float> clustered_rows(int n, int dim, std::mt19937& rng) {
  std::normal_distribution<float> unit(0.0f, 1.0f), spread(0.0f, 0.15f);
  std::vector<float> centres(8 * static_cast<std::size_t>(dim)), rows(static_cast<std::size_t>(n) * dim);
  for (float& c : centres) c = unit(rng);
  for (int i = 0; i < n; ++i) {
    const std::size_t c = rng() % 8;
    for (int j = 0; j < dim; ++j) rows[static_cast<std::size_t>(i) * dim + j] = centres[c * dim + j] + spread(rng);
  }
  return rows;
}
}  // namespace

TEST_CASE("alloc: BruteForceKnn::knn allocates nothing", "[alloc]") {
  std::mt19937 rng(5);
  const int n = 2000, dim = 16;
  const std::vector<float> rows = clustered_rows(n, dim, rng), queries = clustered_rows(64, dim, rng);
  puppetry::BruteForceKnn<float> brute(rows.data(), n, dim);
  int idx[9];
  float dist[9];
  brute.knn(queries.data(), 9, idx, dist);
  int found = 0;
  const long long a = allocations_during([&] {
    for (int q = 0; q < 640; ++q) {
      found += brute.knn(queries.data() + (q % 64) * dim, 9, idx, dist);
      found += brute.knn(queries.data() + (q % 64) * dim, 5, 100, 900, idx, dist);  // a row range (one motion)
    }
  });
  CHECK(a == 0);
  CHECK(found == 640 * 14);
}

#if defined(PUPPETRY_TEST_HAVE_FLANN)
#include <puppetry/recognition/flann_search.hpp>

TEST_CASE("alloc: FlannSearch kNN queries allocate nothing (exact kd-tree, linear)", "[alloc]") {
  std::mt19937 rng(6);
  const int n = 2000, dim = 16;
  const std::vector<float> rows = clustered_rows(n, dim, rng), queries = clustered_rows(64, dim, rng);
  puppetry::FlannOptions exact_tree;
  exact_tree.kind = puppetry::FlannIndexKind::kKdTree;  // 1 tree, checks -1: FLANN's exact, allocation-free path
  for (const auto& [name, options] : {std::pair<const char*, puppetry::FlannOptions>{"kd-tree exact (1 tree, checks -1)", exact_tree},
                                      std::pair<const char*, puppetry::FlannOptions>{"linear", puppetry::FlannOptions::exact_linear()}}) {
    puppetry::FlannSearch<float> flann(rows.data(), n, dim, {}, options, {0, 1000, n});
    int idx[9];
    float dist[9];
    flann.knn(queries.data(), 9, idx, dist);
    int found = 0;
    const long long a = allocations_during([&] {
      for (int q = 0; q < 640; ++q) {
        found += flann.knn(queries.data() + (q % 64) * dim, 9, idx, dist);
        found += flann.knn(queries.data() + (q % 64) * dim, 5, 1000, n, idx, dist);  // one partition
      }
    });
    INFO(name);
    CHECK(a == 0);
    CHECK(found == 640 * 14);
  }
}

TEST_CASE("alloc: FlannSearch single kd-tree allocates only FLANN's own per-query vector", "[alloc]") {
  // FLANN 1.9.2's KDTreeSingleIndex::findNeighbors builds a std::vector<float>(dim) per query
  // (documented in flann_search.hpp); this pins that count so any further allocation is caught.
  std::mt19937 rng(7);
  const int n = 2000, dim = 16;
  const std::vector<float> rows = clustered_rows(n, dim, rng), queries = clustered_rows(64, dim, rng);
  puppetry::FlannSearch<float> flann(rows.data(), n, dim, {}, puppetry::FlannOptions::exact());
  int idx[9];
  float dist[9];
  flann.knn(queries.data(), 9, idx, dist);
  const long long a = allocations_during([&] {
    for (int q = 0; q < 640; ++q) flann.knn(queries.data() + (q % 64) * dim, 9, idx, dist);
  });
  WARN("FlannSearch kKdTreeSingle: " << a << " allocations in 640 queries (FLANN's own; use kKdTree exact or kLinear for zero)");
  CHECK(a <= 640);
}
#endif

#include "../controller/scenario.hpp"  // the controller tests' synthetic CMU-like library and performer
#include <puppetry/control/controller.hpp>

namespace {

/// A performer stream: stance, walking in place, waving, reaching (precomputed: building a
/// frame through cmu_map allocates, the controller must not).
std::vector<puppetry::TrackerFrame> performer_stream(const puppetry::Skeleton& performer, int n) {
  using namespace synth;
  std::vector<puppetry::TrackerFrame> out;
  const puppetry::Clip w = walk(performer, 0.0, 0.0, 1.0, 4, 30.0, "walk_in_place");
  puppetry::Pose p(performer.size());
  for (int k = 0; k < n; ++k) {
    const double t = k / 30.0;
    const int phase = (k / 90) % 4;
    if (phase == 0) p = standing(performer);
    else if (phase == 1) w.sample(t, p, true);
    else if (phase == 2) p = waving(performer, t);
    else p = reaching(performer);
    out.push_back(sensor_frame(performer, p, t));
  }
  return out;
}

template <class R>
long long controller_allocations(puppetry::Controller<R>& ctl, const std::vector<puppetry::TrackerFrame>& frames, int warmup,
                                 int* modes) {
  const double dt = 1.0 / 30.0;
  int k = 0;
  for (; k < warmup; ++k) ctl.update(frames[static_cast<std::size_t>(k)], dt);
  return allocations_during([&] {
    for (; k < static_cast<int>(frames.size()); ++k) ++modes[static_cast<int>(ctl.update(frames[static_cast<std::size_t>(k)], dt).mode)];
  });
}

}  // namespace

TEST_CASE("alloc: Controller::update allocates nothing after warm-up (scripted MC/HC/DM/jump)", "[alloc]") {
  using namespace puppetry;
  const Skeleton character = synth::cmu_like(1.0), performer = synth::cmu_like(0.9);
  const auto frames = performer_stream(performer, 900);
  std::vector<ScriptedRecogniser::Step> steps;
  for (int s = 0; s < 60; ++s) {
    const double until = 0.5 * (s + 1);
    switch (s % 5) {
      case 0: steps.push_back({until, ScriptedRecogniser::mc(synth::kWalk)}); break;
      case 1: steps.push_back({until, ScriptedRecogniser::hc(synth::kWalk, BodyPartMask(1u << kBodyRightArm))}); break;
      case 2: steps.push_back({until, ScriptedRecogniser::dm()}); break;
      case 3: steps.push_back({until, ScriptedRecogniser::mc(synth::kJump)}); break;
      default: steps.push_back({until, ScriptedRecogniser::mc(synth::kWalkLeft)}); break;
    }
  }
  Controller<ScriptedRecogniser> ctl(character, synth::library(character), ScriptedRecogniser(steps));
  int modes[3] = {0, 0, 0};
  const long long n = controller_allocations(ctl, frames, 90, modes);
  CHECK(n == 0);
  CHECK(modes[0] > 0);
  CHECK(modes[1] > 0);
  CHECK(modes[2] > 0);
}

TEST_CASE("alloc: Controller<Recogniser>::update (default recogniser) allocates nothing after warm-up", "[alloc]") {
  using namespace puppetry;
  const Skeleton character = synth::cmu_like(1.0), performer = synth::cmu_like(0.9);
  const auto frames = performer_stream(performer, 600);
  RecogniserConfig cfg;
  cfg.window_ms = 256.0;
  MotionDatabase<HeadingFeatures> db({"idle", "walk_forward", "walk_left", "walk_right", "jump_low"}, HeadingFeatures(cfg.parts), 30.0);
  for (int i = 0; i < 5; ++i) {
    std::vector<TrackerFrame> fs;
    for (int k = 0; k < 60; ++k) fs.push_back(frames[static_cast<std::size_t>((i * 90 + k) % frames.size())]);
    db.add_frames("m" + std::to_string(i), "s0", i, fs);
  }
  db.build_windows(FeatureWindow::frames_for(cfg.window_ms, 30.0));
  std::vector<int> train(db.windows.size());
  for (std::size_t w = 0; w < train.size(); ++w) train[w] = static_cast<int>(w);
  auto model = std::make_shared<const RecogniserModel>(train_recogniser(db, train, cfg));
  Controller<Recogniser<BruteForceSearch>> ctl(character, synth::library(character), Recogniser<BruteForceSearch>(model));
  int modes[3] = {0, 0, 0};
  CHECK(controller_allocations(ctl, frames, 90, modes) == 0);
}

namespace {
/// The paper's recogniser behind the Controller's push() concept (as puppetry-bench does).
struct PaperPush {
  std::shared_ptr<puppetry::PaperRecogniser<float>> rec;
  puppetry::FeatureWindow window{8};
  puppetry::Intention out;
  const puppetry::Intention& push(const puppetry::TrackerFrame& f) {
    window.push(f);
    if (window.full()) rec->recognise(window, out);
    return out;
  }
};
}  // namespace

TEST_CASE("alloc: Controller::update with the paper's recogniser (MaskSearch) allocates nothing after warm-up", "[alloc]") {
  using namespace puppetry;
  const Skeleton character = synth::cmu_like(1.0), performer = synth::cmu_like(0.9);
  const auto frames = performer_stream(performer, 600);
  const MotionLabels labels = MotionLabels::paper();
  std::vector<std::vector<FeatureWindow>> windows(static_cast<std::size_t>(labels.size()));
  for (int i = 0; i < labels.size(); ++i)
    for (int s = 0; s < 12; ++s) {
      FeatureWindow w(8);
      for (int k = 0; k < 8; ++k) w.push(frames[static_cast<std::size_t>((i * 37 + s * 5 + k) % frames.size())]);
      windows[static_cast<std::size_t>(i)].push_back(w);
    }
  PaperPush push;
  push.rec = std::make_shared<PaperRecogniser<float>>(PaperRecogniser<float>::from_windows(labels, PaperFeatures<float>(), windows));
  Controller<PaperPush> ctl(character, synth::library(character), push);
  int modes[3] = {0, 0, 0};
  CHECK(controller_allocations(ctl, frames, 90, modes) == 0);
}
