// Training in tracker space through the offline builder (issue 12 item 2, docs/tracker-model.md):
// build_puppet with clips and no performer take adds simulated tracker copies and recalibrates
// the per-part thresholds on them by default for tracker input (a one-actor database across the
// clips copied); mocap input and TrackerSpaceOptions::kOff keep the mocap thresholds. The Kinect
// figures of a clip database with no examples, under the library's defaults, on the real
// recordings (skipped without them).
#include <adapters/asf/clip_index.hpp>
#include <adapters/performer/kinect_eval.hpp>
#include <kinect_data.hpp>

#include <puppetry/build/build_puppet.hpp>
#include <puppetry/input/tracker_model.hpp>

#include <test_data.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace puppetry;

namespace {
PuppetSources tracker_space_demo_clips() {
  PuppetSources s;
  s.name = PUPPETRY_SOURCE_DIR "/data/demo/INDEX.tsv";
  s.clips = asf::read_labelled_clips(s.name);
  return s;
}
}  // namespace

TEST_CASE("build_puppet: clips and a tracker, no examples: trained in tracker space by default", "[performer][tracker_space]") {
  const PuppetSources src = tracker_space_demo_clips();
  PuppetConfig on, off, mocap;
  off.tracker_space.use = TrackerSpaceOptions::kOff;
  mocap.tracker_space.tracker_input = false;
  REQUIRE(on.tracker_space.enabled(false));
  CHECK_FALSE(on.tracker_space.enabled(true));  // performer takes: today's path
  CHECK_FALSE(mocap.tracker_space.enabled(false));
  const auto m_on = build_puppet(src, on), m_off = build_puppet(src, off), m_mocap = build_puppet(src, mocap);
  // the copies are in the training set (one per labelled run of every clip), not in the library
  CHECK(m_on->report.database_clips > m_off->report.database_clips);
  CHECK(m_on->report.windows > m_off->report.windows);
  CHECK(m_on->report.library_clips == m_off->report.library_clips);
  CHECK(m_mocap->report.database_clips == m_off->report.database_clips);
  const RecogniserModel& a = *m_on->recogniser_model;
  const RecogniserModel& b = *m_off->recogniser_model;
  const RecogniserModel& c = *m_mocap->recogniser_model;
  CHECK(a.config.travel_weight == performer_recogniser_config().travel_weight);  // the copies travel
  CHECK(b.config.travel_weight == RecogniserConfig{}.travel_weight);
  // one actor ("demo"): calibrated across the clips copied, so every motion's limb thresholds
  // move to the tracker's (wider: noise, bones, size, tilt, x slack)
  const int walk = a.motions.size() > 1 ? 1 : 0;
  REQUIRE(a.motions[static_cast<std::size_t>(walk)] == "walk_forward");
  for (int p : {kBodyLeftArm, kBodyRightArm, kBodyLeftLeg, kBodyRightLeg}) {
    INFO("part " << p << ": tracker space " << a.threshold(walk, p) << ", mocap " << b.threshold(walk, p));
    CHECK(std::isfinite(a.threshold(walk, p)));
    CHECK(a.threshold(walk, p) > b.threshold(walk, p));
    CHECK(a.dm_threshold(walk, p) >= a.threshold(walk, p));
  }
  CHECK((c.threshold - b.threshold).cwiseAbs().maxCoeff() == 0.0);  // mocap input: exactly the mocap model
  // the joint definitions (default: the Kinect v1 mean standing pose) move the copies' joints
  REQUIRE(on.tracker_space.tracker_standing.valid());
  PuppetConfig no_joints;
  no_joints.tracker_space.tracker_standing = BodyProportions{};
  const auto m_nj = build_puppet(src, no_joints);
  CHECK(m_nj->report.windows == m_on->report.windows);
  CHECK((m_nj->recogniser_model->threshold - a.threshold).cwiseAbs().maxCoeff() > 0.0);
  // the tracker-space model runs: a window of a copy of a walk clip is recognised as a walk
  Recogniser<> rec(m_on->recogniser_model);
  MotionDatabase<HeadingFeatures> db(m_on->motions, HeadingFeatures(a.config.parts));
  for (const auto& lc : src.clips)
    if (lc.row_class == "walk_forward") {
      db.add_clip(lc.clip, lc.subject, lc.row_class, lc.segments);
      break;
    }
  REQUIRE(db.clips.size() == 1);
  const auto noisy = simulate_tracker(db.clips[0].frames, TrackerModel{}, 77);
  int walks = 0, n = 0;
  for (const auto& f : noisy) {
    const Intention& it = rec.push(f);
    if (it.motion < 0) continue;
    ++n;
    walks += it.motion == walk;
  }
  INFO(walks << " of " << n << " windows walk_forward");
  REQUIRE(n > 10);
  CHECK(walks > n / 2);
}

TEST_CASE("resample_tempo: a slower copy has more frames, interpolated positions, nearest source frames", "[performer][tracker_space]") {
  std::vector<TrackerFrame> f(11);
  for (int k = 0; k < 11; ++k) {
    f[static_cast<std::size_t>(k)].time = k / 30.0;
    f[static_cast<std::size_t>(k)].joint_count = kTrackerJointCount;
    for (int j = 0; j < kTrackerJointCount; ++j) f[static_cast<std::size_t>(k)].position[j] = Eigen::Vector3d(k * 0.1, j, 0);
  }
  std::vector<int> src;
  const auto slow = resample_tempo(f, 0.5, 30.0, src);
  REQUIRE(slow.size() == 21);
  REQUIRE(src.size() == 21);
  CHECK(slow[3].position[kTorso].x() == Approx(0.15));
  CHECK(slow[3].time == Approx(3 / 30.0));
  CHECK(src[4] == 2);
  CHECK(src.back() == 10);
  CHECK(resample_tempo(f, 1.0, 30.0, src).size() == 11);
  CHECK_THROWS_WITH(resample_tempo(f, 0.0, 30.0, src), Catch::Contains("tempo"));
}

// Issue 12's no-example targets on the shared Kinect recordings, leave one subject out, the CMU
// clips and no example in training, trained as build_puppet does by default (TrackerSpaceOptions:
// one tracker copy per clip, thresholds at the 0.99 quantile x 2 on the copies; the slack tuned
// on this evaluation, docs/tracker-model.md). `puppetry-kinect-eval --tracker-space` measured
// (raw / filtered): walks -> MC walk 74.7 / 75.9 %, standing -> MC idle 89.5 / 88.5 %, standing
// DM/HC 9.1 / 10.2 %, walking DM/HC 9.3 / 8.5 %; floors a little under, all inside the targets
// (>= 70, >= 85, <= 15, <= 15 %).
TEST_CASE("Kinect, clip database only: trained in tracker space, real walks walk and standing stands", "[performer][tracker_space][data]") {
  PUPPETRY_REQUIRE_KINECT_AND_CMU();
  performer::KinectEvalOptions opt;
  opt.progress = false;
  opt.use_tracker_space();
  const auto [db, set] = puppetry_test::load_kinect_eval_data(opt.config);
  const auto r = performer::evaluate_kinect(db, set, opt);
  REQUIRE(r.subjects.size() == 7);
  const auto& s = r.total;
  for (int f = 0; f < 2; ++f) {
    INFO((f ? "filtered" : "raw") << ": walks " << s.walk_walk[f].share() << " standing idle " << s.stand_idle[f].share()
                                  << " | DM/HC standing " << s.stand_dmhc[f].share() << " walking " << s.walk_dmhc[f].share());
    CHECK(s.walk_walk[f].n == 891);
    CHECK(s.walk_walk[f].share() >= 0.72);
    CHECK(s.stand_idle[f].share() >= 0.86);
    CHECK(s.stand_dmhc[f].share() <= 0.115);
    CHECK(s.walk_dmhc[f].share() <= 0.11);
  }
}
