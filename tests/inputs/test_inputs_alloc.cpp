// The runtime input path allocates nothing per frame (ARCHITECTURE.md): mapping, resampling,
// body following, tilt correction, filtering and the performer simulator.
#include <alloc_hook.hpp>
#include "synthetic_cmu.hpp"

#include <puppetry/input/performer_simulator.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_filter.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include <catch2/catch.hpp>

using namespace puppetry;

TEST_CASE("input runtime calls do not allocate", "[inputs][alloc]") {
  const Clip walk = synthetic::walk_clip(1.0, 0.2, 4.0);
  const Clip wave = synthetic::wave_clip();
  SimulatorOptions o;
  o.joint_set = SimulatedJointSet::kKinectV1;
  o.noise = 0.01;
  o.jitter = 0.003;
  o.dropout_rate = 0.5;
  o.dropouts = {{3, 0.5, 1.0}};
  o.scale = 0.8;
  o.in_place = true;
  o.sensor = sensor_pose(0.8, 8.0);
  o.splice_clip = &wave;
  o.splice_part = kBodyRightArm;
  PerformerSimulator sim(walk, o);
  MappedSource<PerformerSimulator> mapped(sim);
  NormalisedSource<MappedSource<PerformerSimulator>> norm(mapped);
  norm.normaliser().set_tilt(TiltCorrection::from_floor(sim.floor_plane()));
  TrackerFilter filter;
  StandingCalibration cal;
  BodyFollower follower;
  TrackerFrame f, pair[2];
  // a multi-body stream for FollowedBody
  std::vector<TrackerFrame> frames;
  std::vector<int> ids;
  for (int k = 0; k < 60; ++k) {
    TrackerFrame a;
    a.time = k / 30.0;
    for (int j = 0; j < 15; ++j) a.confidence[j] = 1.0f, a.position[j] = Eigen::Vector3d(0.01 * k, 1, -2);
    TrackerFrame b = a;
    for (int j = 0; j < 15; ++j) b.position[j].x() = -1.0;
    frames.push_back(a), ids.push_back(1), frames.push_back(b), ids.push_back(2);
  }
  FrameSequence seq(tracker_joint_set(), 30.0, frames, ids);
  FollowedBody<FrameSequence> followed(seq);
  // warm-up: first frame of each
  REQUIRE(norm.next(f));
  REQUIRE(followed.next(f));

  const long long before = alloc_hook::allocation_count();
  int n = 0;
  while (norm.next(f)) {
    if (norm.window_reset()) filter.reset();
    filter.apply(f);
    cal.add(f);
    pair[0] = f;
    pair[1] = f;
    follower.choose(pair, 2);
    ++n;
  }
  while (followed.next(f)) ++n;
  const long long after = alloc_hook::allocation_count();
  CHECK(n > 150);
  CHECK(after - before == 0);
  std::vector<int> probe(10);  // the counter does count
  CHECK(alloc_hook::allocation_count() > after);
  CHECK(probe.size() == 10);
}
