// puppetry-bench — the whole per-frame Controller::update(frame, dt) (paper Fig. 2 runtime:
// retarget -> features -> search -> stability filter -> clip player -> compose -> IK -> E/B
// constraints -> FK), on the full 31-bone CMU character skeleton, driven by real CMU clips seen as
// a 15-joint tracker (cmu_map) at 30 Hz, with the clips' labelled segments as the motion library.
// Recognisers:
//   BM_Update/paper_mask        the paper's configuration: PaperFeatures (Eq. 1-2) over a 256 ms
//                               window (8 frames), 9 motions, 472 combinations, MaskSearch
//   BM_Update/paper_exhaustive  the same with ExhaustiveSearch (the paper's own walk, Alg. 1)
//   BM_Update/default_knn       the default recogniser (heading features, 512 ms, PCA 16, 9-NN)
//   BM_Update/scripted          a scripted MC / HC / DM sequence: the controller alone
// Clips: ../shared/data/cmu (PUPPETRY_DATA) when present, else the project's own data/demo
// material (the label says which); skipped with a message when neither is there.
#include <benchmark/benchmark.h>

#if __has_include(<puppetry/control/controller.hpp>) && __has_include(<puppetry/recognition/paper/paper_recogniser.hpp>) && \
    __has_include(<puppetry/recognition/recogniser.hpp>)
#include "cmu_fixture.hpp"
#include "recogniser_fixture.hpp"

#include <puppetry/control/controller.hpp>
#include <puppetry/recognition/paper/paper_recogniser.hpp>

#if PUPPETRY_BENCH_HAVE_ASF
namespace {

namespace pb = puppetry_bench;
using namespace puppetry;

/// PaperRecogniser as a Controller recogniser: keeps the 256 ms window, recognises once it is full.
template <class Search>
class PaperPush {
 public:
  PaperPush(std::shared_ptr<PaperRecogniser<float, Search>> rec, int frames) : rec_(std::move(rec)), window_(frames) {}
  const Intention& push(const TrackerFrame& f) {
    window_.push(f);
    if (window_.full()) rec_->recognise(window_, out_);
    else out_ = Intention{};
    return out_;
  }

 private:
  std::shared_ptr<PaperRecogniser<float, Search>> rec_;
  FeatureWindow window_;
  Intention out_;
};

struct UpdateData {
  Skeleton character;
  MotionLibrary library;
  std::vector<TrackerFrame> replay;  ///< every database clip as tracker frames, one continuous 30 Hz stream
  std::vector<std::vector<FeatureWindow>> paper_windows;  ///< 256 ms training windows per motion
};

const UpdateData* update_data() {
  static const std::unique_ptr<UpdateData> d = []() -> std::unique_ptr<UpdateData> {
    const pb::CmuData* cmu = pb::cmu_data();
    if (!cmu) return nullptr;
    auto u = std::make_unique<UpdateData>();
    const std::vector<std::string> motions = pb::paper_motion_names();
    u->character = cmu->clips.front().skeleton;
    // Library: the labelled segments of every clip (a `jump` segment is the row's jump class).
    std::vector<std::vector<Clip>> per_motion(motions.size());
    for (std::size_t k = 0; k < cmu->rows.size(); ++k) {
      const auto& row = cmu->rows[k];
      const Clip& clip = cmu->clips[k];
      std::vector<asf::Segment> segs = row.segments;
      if (segs.empty()) segs.push_back({row.cls, 1, clip.frame_count()});
      for (const auto& s : segs) {
        const std::string cls = s.cls == "jump" ? row.cls : s.cls;
        const auto it = std::find(motions.begin(), motions.end(), cls);
        if (it == motions.end() || s.last - s.first < 30) continue;
        Clip sub;
        sub.name = clip.name + ":" + cls;
        sub.skeleton = clip.skeleton;
        sub.fps = clip.fps;
        sub.frames.assign(clip.frames.begin() + (s.first - 1), clip.frames.begin() + s.last);
        per_motion[static_cast<std::size_t>(it - motions.begin())].push_back(std::move(sub));
      }
    }
    for (std::size_t i = 0; i < motions.size(); ++i) u->library.add_motion(motions[i], std::move(per_motion[i]));
    // Performer: the recogniser database's tracker frames (cmu_map at 30 Hz), re-stamped.
    const pb::TrainedRecogniser& t = pb::trained_recogniser();
    for (const auto& c : t.db->clips)
      for (const auto& f : c.frames) {
        u->replay.push_back(f);
        u->replay.back().time = (u->replay.size() - 1) / t.db->rate;
      }
    // Paper training windows: 8 frames, every 2nd end frame, all frames with one label.
    u->paper_windows.resize(motions.size());
    for (const auto& c : t.db->clips)
      for (int e = 7; e < static_cast<int>(c.frames.size()); e += 2) {
        const int l = c.source_label[static_cast<std::size_t>(t.db->source_frame(c, e - 7))];
        if (l < 0 || l != c.source_label[static_cast<std::size_t>(t.db->source_frame(c, e))]) continue;
        FeatureWindow w(8);
        for (int k = e - 7; k <= e; ++k) w.push(c.frames[static_cast<std::size_t>(k)]);
        u->paper_windows[static_cast<std::size_t>(l)].push_back(w);
      }
    return u;
  }();
  return d.get();
}

template <class R>
void run_update(benchmark::State& state, const UpdateData& u, R recogniser) {
  Controller<R> ctl(u.character, u.library, std::move(recogniser));
  ctl.calibrate(u.replay.data(), 15);
  const double dt = 1.0 / 30.0;
  std::size_t k = 0;
  for (int w = 0; w < 60; ++w, ++k) ctl.update(u.replay[k], dt);  // fill windows, warm up
  double t0 = u.replay[k].time;
  long long modes[3] = {0, 0, 0};
  const std::size_t n = u.replay.size();
  for (auto _ : state) {
    TrackerFrame f = u.replay[k % n];
    f.time = t0 + k * dt;  // continuous time across the loop
    ++k;
    const CharacterState& s = ctl.update(f, dt);
    ++modes[static_cast<int>(s.mode)];
    benchmark::DoNotOptimize(s.pose.root);
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["DM"] = modes[0] / it;
  state.counters["MC"] = modes[1] / it;
  state.counters["HC"] = modes[2] / it;
  state.counters["character_joints"] = u.character.size();
  state.counters["clips"] = static_cast<double>(u.library.clips.size());
  state.SetLabel(pb::cmu_data()->source);
  state.SetItemsProcessed(state.iterations());
}

bool skip_without_data(benchmark::State& state, const UpdateData* u) {
  if (u) return false;
  state.SkipWithError(pb::no_data_message("CMU data (and no data/demo material)").c_str());
  return true;
}

template <class Search>
void BM_UpdatePaper(benchmark::State& state) {
  const UpdateData* u = update_data();
  if (skip_without_data(state, u)) return;
  static std::shared_ptr<PaperRecogniser<float, Search>> rec;
  if (!rec)
    rec = std::make_shared<PaperRecogniser<float, Search>>(PaperRecogniser<float, Search>::from_windows(
        MotionLabels::paper(), PaperFeatures<float>(), u->paper_windows));
  state.counters["combinations"] = rec->model().table().size();
  run_update(state, *u, PaperPush<Search>(rec, 8));
}

void BM_UpdateDefault(benchmark::State& state) {
  const UpdateData* u = update_data();
  if (skip_without_data(state, u)) return;
  run_update(state, *u, Recogniser<BruteForceSearch>(pb::trained_recogniser().model));
}

void BM_UpdateScripted(benchmark::State& state) {
  const UpdateData* u = update_data();
  if (skip_without_data(state, u)) return;
  std::vector<ScriptedRecogniser::Step> steps;
  for (int s = 0; s < 3000; ++s) {  // 2 s each: MC walk, HC walk with the right arm, DM, MC run
    const double until = 2.0 * (s + 1);
    switch (s % 4) {
      case 0: steps.push_back({until, ScriptedRecogniser::mc(1)}); break;
      case 1: steps.push_back({until, ScriptedRecogniser::hc(1, BodyPartMask(1u << kBodyRightArm))}); break;
      case 2: steps.push_back({until, ScriptedRecogniser::dm()}); break;
      default: steps.push_back({until, ScriptedRecogniser::mc(4)}); break;
    }
  }
  run_update(state, *u, ScriptedRecogniser(steps));
}

const bool update_benchmarks_registered = [] {
  benchmark::RegisterBenchmark("BM_Update/paper_mask", BM_UpdatePaper<MaskSearch<float>>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Update/paper_exhaustive", BM_UpdatePaper<ExhaustiveSearch<float>>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Update/default_knn", BM_UpdateDefault)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Update/scripted", BM_UpdateScripted)->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
#endif
#endif
