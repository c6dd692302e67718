#include "synthetic_cmu.hpp"

#include <puppetry/input/performer_simulator.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include <test_data.hpp>

#include <catch2/catch.hpp>

#include <cstring>

#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>

using namespace puppetry;

namespace {
std::vector<TrackerFrame> run(PerformerSimulator& s) { return read_all(s); }

bool identical(const std::vector<TrackerFrame>& a, const std::vector<TrackerFrame>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::memcmp(&a[k].time, &b[k].time, sizeof(double)) || a[k].joint_count != b[k].joint_count) return false;
    for (int j = 0; j < a[k].joint_count; ++j)
      if (std::memcmp(a[k].position[j].data(), b[k].position[j].data(), 3 * sizeof(double)) ||
          a[k].confidence[j] != b[k].confidence[j])
        return false;
  }
  return true;
}
}  // namespace

TEST_CASE("simulator is a skeleton source at the tracker rate on 15, 20 or 25 joints", "[inputs][simulator]") {
  STATIC_REQUIRE(is_skeleton_source_v<PerformerSimulator>);
  const Clip walk = synthetic::walk_clip();
  for (auto [set, n] : {std::pair{SimulatedJointSet::kTracker15, 15}, std::pair{SimulatedJointSet::kKinectV1, 20},
                        std::pair{SimulatedJointSet::kKinectV2, 25}}) {
    SimulatorOptions o;
    o.joint_set = set;
    PerformerSimulator sim(walk, o);
    CHECK(sim.joints().size() == n);
    CHECK(sim.nominal_rate() == 30.0);
    const auto frames = run(sim);
    CHECK(frames.size() == 61);  // 2 s at 30 Hz, both ends
    CHECK(frames.back().time == Approx(2.0));
    for (const auto& f : frames) CHECK(f.all_tracked());
  }
}

TEST_CASE("simulated Kinect v1 and v2 map onto the same tracker joints as cmu_map", "[inputs][simulator]") {
  const Clip walk = synthetic::walk_clip();
  PerformerSimulator direct(walk);
  SimulatorOptions o1, o2;
  o1.joint_set = SimulatedJointSet::kKinectV1;
  o2.joint_set = SimulatedJointSet::kKinectV2;
  PerformerSimulator v1sim(walk, o1), v2sim(walk, o2);
  MappedSource<PerformerSimulator> v1(v1sim), v2(v2sim);
  TrackerFrame a, b, c;
  while (direct.next(a)) {
    REQUIRE(v1.next(b));
    REQUIRE(v2.next(c));
    for (int j = 0; j < kTrackerJointCount; ++j) {
      INFO(tracker_joint_name(j));
      CHECK((a.position[j] - b.position[j]).norm() < 1e-12);
      if (j != kNeck && j != kTorso) CHECK((a.position[j] - c.position[j]).norm() < 1e-12);
    }
  }
  // Kinect v1's Spine sits 6 cm above HipCenter on this skeleton (middle of lowerback)
  v1sim.rewind();
  v1sim.next(b);
  CHECK((b.position[1] - b.position[0]).norm() == Approx(0.06));
}

TEST_CASE("simulator is deterministic for a seed", "[inputs][simulator]") {
  const Clip walk = synthetic::walk_clip();
  SimulatorOptions o;
  o.noise = 0.01;
  o.jitter = 0.005;
  o.dropout_rate = 0.5;
  o.seed = 42;
  PerformerSimulator a(walk, o), b(walk, o);
  const auto fa = run(a), fb = run(b);
  CHECK(identical(fa, fb));
  a.rewind();
  CHECK(identical(run(a), fa));
  o.seed = 43;
  PerformerSimulator c(walk, o);
  CHECK(!identical(run(c), fa));
  // switching jitter off leaves the noise stream unchanged (independent streams)
  o.seed = 42;
  o.jitter = 0.0;
  o.dropout_rate = 0.0;
  PerformerSimulator d(walk, o);
  SimulatorOptions clean;
  PerformerSimulator e(walk, clean);
  TrackerFrame fd, fe;
  REQUIRE(d.next(fd));
  REQUIRE(e.next(fe));
  REQUIRE(a.frame_count() == d.frame_count());
  a.rewind();
  TrackerFrame f0;
  a.next(f0);
  CHECK(fd.position[0] - fe.position[0] == f0.position[0] - a.clean().position[0]);
}

TEST_CASE("simulator noise, jitter and dropouts have the documented statistics", "[inputs][simulator]") {
  const Clip walk = synthetic::walk_clip(1.0, 0.0, 20.0);
  SimulatorOptions o;
  o.noise = 0.02;
  o.jitter = 0.004;
  o.dropout_rate = 0.5;
  o.dropout_duration = 0.2;
  o.dropouts = {{kLeftHand, 1.0, 2.0}};
  o.confidence = std::vector<float>(15, 0.9f);
  PerformerSimulator sim(walk, o);
  TrackerFrame f;
  double s2 = 0, n = 0, jit2 = 0, prev_t = -1;
  long k = 0, out = 0, slots = 0;
  while (sim.next(f)) {
    const double dt = f.time - k / 30.0;
    jit2 += dt * dt;
    CHECK(std::abs(dt) <= 0.45 / 30 + 1e-12);
    CHECK(f.time > prev_t);
    prev_t = f.time;
    for (int j = 0; j < 15; ++j) {
      if (j == kLeftHand && f.time >= 1.0 && f.time < 2.0) {
        CHECK(f.confidence[j] == 0.0f);
        continue;
      }
      ++slots;
      if (f.confidence[j] == 0.0f) {
        ++out;
        continue;
      }
      CHECK(f.confidence[j] == 0.9f);
      s2 += (f.position[j] - sim.clean().position[j]).squaredNorm();
      n += 3;
    }
    ++k;
  }
  const double sd = std::sqrt(s2 / n), jsd = std::sqrt(jit2 / k), frac = double(out) / slots;
  WARN("noise sd " << sd << " (0.02), jitter sd " << jsd << " (0.004), dropped fraction " << frac
                   << " (expected about 0.5*0.2/(1+0.5*0.2) = 0.091)");
  CHECK(sd == Approx(0.02).epsilon(0.05));
  CHECK(jsd == Approx(0.004).epsilon(0.1));
  CHECK(frac == Approx(0.091).epsilon(0.25));
}

TEST_CASE("simulator scales the performer about the floor point under the root", "[inputs][simulator]") {
  const Clip walk = synthetic::walk_clip();
  PerformerSimulator ref(walk);
  const auto base = run(ref);
  for (double s : {0.6, 1.2}) {
    SimulatorOptions o;
    o.scale = s;
    PerformerSimulator sim(walk, o);
    const auto scaled = run(sim);
    REQUIRE(scaled.size() == base.size());
    for (std::size_t k = 0; k < base.size(); ++k) {
      const Pose p = walk.at(base[k].time);
      const Eigen::Vector3d f(p.root.x(), 0.0, p.root.z());
      for (int j = 0; j < 15; ++j) CHECK((scaled[k].position[j] - f).isApprox(s * (base[k].position[j] - f), 1e-12));
    }
    const double h0 = base[0].position[kHead].y(), h = scaled[0].position[kHead].y();
    CHECK(h == Approx(s * h0));
    const double arm0 = (base[0].position[kRightHand] - base[0].position[kRightShoulder]).norm();
    CHECK((scaled[0].position[kRightHand] - scaled[0].position[kRightShoulder]).norm() == Approx(s * arm0));
  }
}

TEST_CASE("splice puts clip B's right arm on clip A's body", "[inputs][simulator]") {
  const Clip walk = synthetic::walk_clip(1.0, 0.3);
  const Clip wave = synthetic::wave_clip(0.9, M_PI / 2);
  for (auto set : {SimulatedJointSet::kTracker15, SimulatedJointSet::kKinectV1, SimulatedJointSet::kKinectV2}) {
    SimulatorOptions o;
    o.joint_set = set;
    PerformerSimulator a(walk, o), b(wave, o);
    o.splice_clip = &wave;
    o.splice_part = kBodyRightArm;
    PerformerSimulator h(walk, o);
    const JointSet& js = h.joints();
    const bool tracker = set == SimulatedJointSet::kTracker15;
    const int sh = js.find(tracker ? "right_shoulder" : "ShoulderRight");
    const int hand = js.find(tracker ? "right_hand" : "HandRight");
    const int elbow = js.find(tracker ? "right_elbow" : "ElbowRight");
    const int lhand = js.find(tracker ? "left_hand" : "HandLeft");
    TrackerFrame fa, fb, fh;
    const Eigen::Matrix3d RA = synthetic::rot(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d RB = (synthetic::rot(M_PI / 2, Eigen::Vector3d::UnitY()) * synthetic::rot(0.1, Eigen::Vector3d::UnitX())).toRotationMatrix();
    int n = 0;
    while (h.next(fh)) {
      REQUIRE(a.next(fa));
      REQUIRE(b.next(fb));
      // B's arm reach, from A's shoulder
      CHECK((fh.position[hand] - fa.position[sh]).norm() == Approx((fb.position[hand] - fb.position[sh]).norm()).epsilon(1e-12));
      CHECK((fh.position[elbow] - fa.position[sh]).norm() == Approx((fb.position[elbow] - fb.position[sh]).norm()).epsilon(1e-12));
      // ... with B's arm direction relative to its root, in A's root frame
      CHECK((RA.transpose() * (fh.position[hand] - fa.position[sh])).isApprox(RB.transpose() * (fb.position[hand] - fb.position[sh]), 1e-9));
      // the rest of the body is A's
      CHECK(fh.position[sh] == fa.position[sh]);
      CHECK(fh.position[lhand] == fa.position[lhand]);
      ++n;
    }
    CHECK(n == 61);
  }
  SimulatorOptions bad;
  bad.splice_clip = &wave;
  bad.splice_part = kBodyTorso;
  CHECK_THROWS_WITH(PerformerSimulator(walk, bad), Catch::Contains("torso"));
}

TEST_CASE("simulated tilted sensor: floor plane and standing calibration undo the tilt", "[inputs][simulator][normaliser]") {
  Clip stand = synthetic::walk_clip(1.0, 0.0, 2.0);
  for (auto& p : stand.frames) {  // stand still
    const Eigen::Vector3d r = stand.frames[0].root;
    p = Pose(stand.skeleton.size());
    p.root = r;
    p.local[stand.skeleton.at("lhumerus")] = synthetic::rot(-1.35, Eigen::Vector3d::UnitZ());
    p.local[stand.skeleton.at("rhumerus")] = synthetic::rot(1.35, Eigen::Vector3d::UnitZ());
  }
  SimulatorOptions o;
  o.sensor = sensor_pose(0.8, 9.0);
  o.offset = Eigen::Vector3d(0, 0, -1.5);
  PerformerSimulator tilted(stand, o);
  const auto frames = read_all(tilted);
  SimulatorOptions level_opt;
  level_opt.offset = o.offset;
  PerformerSimulator level(stand, level_opt);
  const auto truth = read_all(level);
  const auto from_floor = TiltCorrection::from_floor(tilted.floor_plane());
  CHECK(from_floor.tilt() * 180 / M_PI == Approx(9.0));
  StandingCalibration cal;
  for (const auto& f : frames) cal.add(f);
  const auto from_standing = cal.correction(truth[0].position[kLeftFoot].y());
  // the synthetic performer stands straight, so the standing estimate matches the floor's
  CHECK(from_standing.tilt() * 180 / M_PI == Approx(9.0).epsilon(0.02));
  TrackerFrame g = frames[0];
  from_floor.apply(g);
  for (int j = 0; j < 15; ++j) CHECK((g.position[j] - truth[0].position[j]).norm() < 1e-9);
  g = frames[0];
  from_standing.apply(g);
  for (int j = 0; j < 15; ++j) CHECK(std::abs(g.position[j].y() - truth[0].position[j].y()) < 0.01);
}

TEST_CASE("simulator on real CMU clips: Kinect v1 frames, splice of a real arm", "[inputs][simulator][data]") {
  const auto dir = puppetry_test::cmu_dir();
  PUPPETRY_REQUIRE_DATA(dir, "CMU clips");
  const auto asf16 = asf::read_asf((dir / "16" / "16.asf").string());
  const Clip walk = asf::read_amc(asf16, (dir / "16" / "16_15.amc").string(), 120.0);
  const auto asf13 = asf::read_asf((dir / "13" / "13.asf").string());
  const Clip jump = asf::read_amc(asf13, (dir / "13" / "13_39.amc").string(), 120.0);
  SimulatorOptions o;
  o.joint_set = SimulatedJointSet::kKinectV1;
  PerformerSimulator sim(walk, o);
  const auto frames = read_all(sim);
  CHECK(static_cast<long>(frames.size()) == static_cast<long>(std::floor(walk.duration() * 30 + 1e-9)) + 1);
  double spine = 0, forearm = 0;
  for (const auto& f : frames) {
    REQUIRE(f.all_tracked());
    spine += (f.position[1] - f.position[0]).norm();
    forearm += (f.position[7] - f.position[5]).norm();
  }
  spine /= frames.size();
  forearm /= frames.size();
  WARN("CMU 16 as Kinect v1: Spine-HipCenter " << spine << " m, Hand-Elbow " << forearm << " m");
  CHECK(spine > 0.03);
  CHECK(spine < 0.10);
  CHECK(forearm > 0.2);
  CHECK(forearm < 0.35);
  // subject 13's right arm on subject 16's walk
  SimulatorOptions ob = o;
  ob.duration = walk.duration();  // b holds its last pose past its end, as the splice does
  PerformerSimulator a(walk, o), b(jump, ob);
  o.splice_clip = &jump;
  o.splice_part = kBodyRightArm;
  o.splice_loop = false;  // as `b` plays it (clamped at its end)
  PerformerSimulator h(walk, o);
  TrackerFrame fa, fb, fh;
  double worst = 0;
  while (h.next(fh)) {
    a.next(fa);
    b.next(fb);
    const double reach_b = (fb.position[11] - fb.position[8]).norm();
    worst = std::max(worst, std::abs((fh.position[11] - fa.position[8]).norm() - reach_b));
    CHECK(fh.position[3] == fa.position[3]);
  }
  CHECK(worst < 1e-9);
}

TEST_CASE("a jittered, gappy simulated stream resampled to 30 Hz is close to the clean one", "[inputs][simulator][normaliser]") {
  const Clip walk = synthetic::walk_clip(1.0, 0.0, 6.0);
  SimulatorOptions o;
  o.jitter = 0.008;
  o.rate = 12.0;  // a slow tracker, like UTKinect's 5-10 skeletons a second
  PerformerSimulator sim(walk, o);
  NormalisedSource<PerformerSimulator> norm(sim);
  PerformerSimulator truth(walk);  // clean at 30 Hz
  TrackerFrame f, g;
  double worst = 0;
  int n = 0, resets = 0;
  while (norm.next(f)) {
    resets += norm.window_reset();
    truth.pose_frame(f.time, g);
    for (int j = 0; j < 15; ++j) worst = std::max(worst, (f.position[j] - g.position[j]).norm());
    ++n;
  }
  WARN("12 Hz with 8 ms jitter, resampled to 30 Hz: worst joint error " << worst * 1000 << " mm over " << n << " frames");
  CHECK(resets == 1);
  CHECK(n >= 175);
  CHECK(worst < 0.03);  // linear interpolation of a 12 Hz stream of a walk
}
