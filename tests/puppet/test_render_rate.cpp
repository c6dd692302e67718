// The engine loop on the shipped demo (issue 13 "Done when": 90 Hz advance + 30 Hz update,
// agreement within 1 point of 30 Hz): the demo performer (data/demo/performer.jsonl, 30 Hz)
// through the puppet's database, recogniser and Controller (examples/puppet/puppet.hpp, as
// scripts/run-demo.sh with the shipped data/demo/INDEX.tsv), once with update(frame, dt) per
// tracker frame (the demo) and once rendered at 90 Hz: update(frame) per tracker frame and
// advance(1/90) on the two render frames between. Agreement with data/demo/performer.tsv.
// Also printed: the old way (update(frame, 1/90) three times per tracker frame), and with
// ControllerOptions::smooth_tracker. Second case: the character's jitter on real UTKinect
// recordings (../shared/data/kinect, skipped when absent) with and without smooth_tracker.
#include "puppet.hpp"
#include "test_data.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace puppetry;

namespace {

struct Labels {
  puppet::Run run;  // times and labels only
  double step_sum = 0;
  long steps = 0;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  bool have_last = false;
  void shown(const CharacterState& s) {  // per render frame: how far the hips moved
    if (have_last) step_sum += (s.positions[0] - last).norm(), ++steps;
    last = s.positions[0];
    have_last = true;
  }
  void label(double t, const CharacterState& s, const std::vector<std::string>& names) {
    viewer::FrameLabel l = viewer::label_of(s.intention, names);
    if (!s.calibrated) l = {"DM", "-", viewer::parts_text(kAllBodyParts)};
    run.times.push_back(t);
    run.labels.push_back(l);
  }
};

/// The puppet's model of the shipped demo (as scripts/run-demo.sh: INDEX.tsv + the mimicry take).
puppet::Database render_rate_demo_model(const std::string& demo) {
  puppet::ModelFiles files;
  files.index_path = demo + "INDEX.tsv";
  files.mimicry = {demo + "mimicry.jsonl"};
  return puppet::load_model(files, true);
}

double agreement(const Labels& l, const std::string& truth) {
  const puppet::Summary s = puppet::summarise(l.run, truth);
  return s.scored ? double(s.agree) / s.scored : 0.0;
}

}  // namespace

TEST_CASE("the demo performer rendered at 90 Hz (advance) with 30 Hz tracker frames (update) agrees as at 30 Hz",
          "[puppet][render_rate]") {
  const std::string demo = PUPPETRY_SOURCE_DIR "/data/demo/";
  const puppet::Database db = render_rate_demo_model(demo);
  const puppet::Performance perf = puppet::load_recording(demo + "performer.jsonl");
  REQUIRE(perf.frames.size() == 1530);
  REQUIRE_FALSE(perf.truth_path.empty());
  const std::vector<std::string> names = db.model->motions;
  auto controller = [&](bool smooth = false) {
    ControllerOptions o = db.model->controller_options();
    o.smooth_tracker = smooth;
    return Controller<PuppetRecogniser>(db.model->character, db.model->library, db.model->recogniser(), o);
  };
  Labels at30, at90, old90, smooth90;
  {  // 30 Hz: update(frame, dt) per tracker frame, as the demo (puppet::Puppet::step)
    auto c = controller();
    double last = 0;
    for (std::size_t k = 0; k < perf.frames.size(); ++k) {
      const TrackerFrame& f = perf.frames[k];
      if (perf.reset[k] && k > 0) c.recogniser().reset();
      const CharacterState& s = c.update(f, k > 0 ? std::max(0.0, f.time - last) : 1.0 / 30);
      last = f.time;
      at30.shown(s);
      at30.label(f.time, s, names);
    }
  }
  bool finite = true;
  for (Labels* run : {&at90, &smooth90}) {  // 90 Hz render: advance(1/90) twice between tracker frames, update(frame) on each
    auto c = controller(run == &smooth90);  // (and once with ControllerOptions::smooth_tracker)
    Labels& out = *run;
    for (std::size_t k = 0; k < perf.frames.size(); ++k) {
      const TrackerFrame& f = perf.frames[k];
      if (k > 0)
        for (int r = 0; r < 2; ++r) {
          const CharacterState& s = c.advance(1.0 / 90);
          finite = finite && s.pose.valid();
          out.shown(s);
        }
      if (perf.reset[k] && k > 0) c.recogniser().reset();
      const CharacterState& s = c.update(f);
      finite = finite && s.pose.valid();
      out.shown(s);
      out.label(f.time, s, names);
    }
  }
  {  // the old way: update(frame, 1/90) on every render frame, the tracker frame repeated
    auto c = controller();
    for (std::size_t k = 0; k < perf.frames.size(); ++k) {
      if (perf.reset[k] && k > 0) c.recogniser().reset();
      for (int r = 0; r < 3; ++r) c.update(perf.frames[k], 1.0 / 90);
      old90.label(perf.frames[k].time, c.state(), names);
    }
  }
  const double a30 = agreement(at30, perf.truth_path), a90 = agreement(at90, perf.truth_path),
               old = agreement(old90, perf.truth_path), smooth = agreement(smooth90, perf.truth_path);
  const double step30 = at30.step_sum / at30.steps, step90 = at90.step_sum / at90.steps;
  WARN("agreement with performer.tsv: 30 Hz update " << 100 * a30 << " %, 90 Hz advance + 30 Hz update " << 100 * a90
                                                     << " %, update at 90 Hz (old way) " << 100 * old
                                                     << " %, 90 Hz with smooth_tracker " << 100 * smooth << " %");
  WARN("hips movement per render frame: 30 Hz " << 1000 * step30 << " mm, 90 Hz " << 1000 * step90 << " mm");
  CHECK(finite);
  CHECK(a30 > 0.6);  // the demo's agreement (71 % measured with data/demo/INDEX.tsv)
  CHECK(std::abs(a90 - a30) <= 0.01);
  // Render frames in between move the character in smaller steps (ideally a third).
  CHECK(step90 < 0.6 * step30);
}

TEST_CASE("ControllerOptions::smooth_tracker on real Kinect recordings: the character's jitter while the performer stands",
          "[puppet][smoothing][data]") {
  const auto dir = puppetry_test::kinect_dir() / "utkinect_action3d";
  PUPPETRY_REQUIRE_DATA(dir, "UTKinect-Action3D recordings");
  const std::string demo = PUPPETRY_SOURCE_DIR "/data/demo/";
  const puppet::Database db = render_rate_demo_model(demo);
  const int n = db.character().size();
  double sum[2] = {0, 0};
  long count[2] = {0, 0};
  for (const char* file : {"joints_s01_e01.txt", "joints_s05_e01.txt", "joints_s07_e01.txt"}) {
    const puppet::Performance perf = puppet::load_kinect("utkinect", (dir / file).string());
    const std::size_t m = perf.frames.size();
    // Frames where the performer stands: the torso within 3 cm of its mean over +-0.5 s.
    std::vector<char> still(m, 0);
    for (std::size_t k = 0; k < m; ++k) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      int c = 0;
      for (std::size_t i = 0; i < m; ++i)
        if (std::abs(perf.frames[i].time - perf.frames[k].time) <= 0.5) mean += perf.frames[i].position[kTorso], ++c;
      mean /= c;
      bool ok = c >= 10;
      for (std::size_t i = 0; i < m && ok; ++i)
        if (std::abs(perf.frames[i].time - perf.frames[k].time) <= 0.5) ok = (perf.frames[i].position[kTorso] - mean).norm() < 0.03;
      still[k] = ok;
    }
    for (int smooth = 0; smooth < 2; ++smooth) {
      ControllerOptions o = db.model->controller_options();
      o.smooth_tracker = smooth != 0;
      Controller<PuppetRecogniser> c(db.model->character, db.model->library, db.model->recogniser(), o);
      std::vector<std::vector<Eigen::Vector3d>> p(m);
      std::vector<char> dm(m, 0);
      for (std::size_t k = 0; k < m; ++k) {
        if (perf.reset[k] && k > 0) c.recogniser().reset();
        const CharacterState& s = c.update(perf.frames[k]);
        p[k].assign(s.positions.begin(), s.positions.end());
        dm[k] = s.calibrated;  // any mode: the jitter the engine would show
      }
      for (std::size_t k = 1; k + 1 < m; ++k) {
        if (!still[k - 1] || !still[k] || !still[k + 1] || !dm[k - 1] || !dm[k] || !dm[k + 1]) continue;
        for (int j = 0; j < n; ++j) sum[smooth] += (p[k + 1][j] - 2.0 * p[k][j] + p[k - 1][j]).norm();
        ++count[smooth];
      }
    }
  }
  REQUIRE(count[0] > 30);
  REQUIRE(count[1] > 30);
  const double raw = sum[0] / (count[0] * n), smoothed = sum[1] / (count[1] * n);
  WARN("character joint jitter (mean |second difference| over standing frames, " << count[0] << " / " << count[1]
                                                                                    << "): raw " << 1000 * raw
                                                                                    << " mm, smooth_tracker " << 1000 * smoothed << " mm");
  CHECK(smoothed < raw);
}
