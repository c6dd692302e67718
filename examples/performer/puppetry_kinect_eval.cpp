// puppetry-kinect-eval — performer-space recognition on the real Kinect recordings (issue 8):
// leave-one-subject-out over ../shared/data/kinect, training on every CMU clip plus the other
// subjects' mimicry examples; prints the targets, raw and after PartHysteresis.
#include <adapters/performer/kinect_eval.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace puppetry;

namespace {
const char* kUsage =
    "usage: puppetry-kinect-eval [options]\n"
    "  --cmu INDEX.tsv        CMU clip index [$PUPPETRY_DATA/cmu/INDEX.tsv]\n"
    "  --mimicry MIMICRY.tsv  Kinect label index [$PUPPETRY_DATA/kinect/MIMICRY.tsv]\n"
    "  --subject S            hold out only subject S (repeatable)\n"
    "  --proportions          map each subject's standing pose onto the CMU idle pose (off by default)\n"
    "  ablation: --no-tilt --no-heading-filter --no-height-filter --no-examples\n"
    "            --no-standing-examples --no-performer-thresholds --no-hysteresis\n"
    "  --tracker-space        a clip database and a tracker, no examples, as build_puppet trains by default:\n"
    "                         --no-examples --tracker-model with TrackerSpaceOptions' percentile and slack [0.99, 2]\n"
    "  --tracker-model        simulated tracker copies of the CMU clips in training, thresholds calibrated on them\n"
    "  --tracker-copies N     copies per clip [1]; --tracker-noise F noise x F [1]; --tracker-tilt DEG [2]\n"
    "  --tracker-tempi T,T,.. a copy per playback tempo (< 1 slower) [1]\n"
    "  --shipped-standing     joint definitions from kinect_v1_standing() (all 61 recordings) instead of the training persons' mean\n"
    "  --no-tracker-joints    tracker model without the joint definitions (persons' mean standing pose)\n"
    "  --percentile Q         per-part threshold quantile on the tracker windows [0.99]\n"
    "  --slack S              per-part threshold factor [1]\n"
    "  --off S                hysteresis: seconds back within threshold before the clip drives a part [0.6]\n"
    "  --on S                 hysteresis: seconds out of threshold before the performer drives a part [0.3]\n"
    "  --window-ms MS --k N --mc-skip-cost X --dm-parts N --pca N --balance B   recogniser levers\n"
    "  --limb-cost            the hypothesis vote's explanation cost over the limbs in a shared unit (RecogniserConfig::limb_cost)\n"
    "  --step-quantile Q      step evidence: a motion cannot explain legs that step less than its windows' Q quantile (RecogniserConfig::step_quantile; 0 = off) [0.35]\n"
    "  --root-weight W --vspeed-weight W --speed-weight W      feature block weights\n"
    "  --part-subwindows N --part-pool N --part-percentile Q   the part rule (RecogniserConfig)\n"
    "  --travel-weight W      root travel block weight [32: performer_recogniser_config()]; 0 = off (RecogniserConfig{})\n"
    "  --still-travel V       standing = still and the root travelling at most V m/s [0.15]; 0: no travel test\n"
    "  --print-standing       print the mean standing pose over the recordings (tilt-corrected; kinect_v1_standing()) and exit\n"
    "  --per-subject          print every fold\n"
    "  --diag                 recognised motions and HC parts per category\n"
    "  --quiet\n";

[[noreturn]] void usage_error(const std::string& m) {
  std::fprintf(stderr, "puppetry-kinect-eval: %s\n%s", m.c_str(), kUsage);
  std::exit(2);
}
double num(const std::string& o, const std::string& v) {
  char* e = nullptr;
  const double d = std::strtod(v.c_str(), &e);
  if (v.empty() || *e) usage_error(o + ": '" + v + "' is not a number");
  return d;
}
std::string data_dir() {
  if (const char* e = std::getenv("PUPPETRY_DATA"); e && *e) return e;
  return PUPPETRY_KINECT_EVAL_DEFAULT_DATA;
}
void row(const char* name, const performer::Count* c, const char* target) {
  std::printf("%-44s %6ld  %6.1f %%  %6.1f %%   %s\n", name, c[1].n, 100 * c[0].share(), 100 * c[1].share(), target);
}
void print(const performer::KinectScores& s) {
  std::printf("%-44s %6s  %8s  %8s   %s\n", "", "windows", "raw", "filtered", "target");
  row("jogging on the spot (active) -> MC run", s.jog_run, ">= 80 %");
  row("jogging on the spot (all windows) -> MC run", s.jog_all_run, "");
  row("UTKinect walks -> MC walk", s.walk_walk, ">= 80 %");
  row("UTKinect standing -> MC idle", s.stand_idle, ">= 90 %");
  row("arm waves (active) -> waving arm(s) HC/DM", s.wave_arm, ">= 80 %");
  row("standing arm waves, after 1.2 s -> legs idle", s.wave_legs_idle, ">= 90 %");
  row("standing -> DM or HC", s.stand_dmhc, "< 10 %");
  row("walking -> DM or HC", s.walk_dmhc, "< 10 %");
  row("jogging -> DM or HC", s.jog_dmhc, "< 10 %");
  row("other motions (bend, kick, clap, ...) -> DM/HC", s.other_dmhc, "(higher is better)");
  std::printf("  standing arm waves after 1.2 s, legs idle, per action:\n");
  for (const auto& [a, c] : s.legs_idle_by_action) {
    const std::string name = "    " + a;
    row(name.c_str(), c.data(), "");
  }
  std::printf("  per action of the motions outside the database (waves: active windows), DM or HC:\n");
  for (const auto& [a, c] : s.other_by_action) {
    const std::string name = "    " + a;
    row(name.c_str(), c.data(), "");
  }
}
void print_diag(const performer::KinectScores& s) {
  const char* cats[5] = {"jogging", "walks", "standing", "waves", "other"};
  const auto m = puppet_motions();
  std::printf("\nraw recognised motion per category (%% of windows; DM last), then HC parts (%% of windows)\n%-9s", "");
  for (const auto& x : m) std::printf(" %6.6s", x.c_str() + (x.size() > 6 ? x.size() - 6 : 0));
  std::printf("     DM |  head torso  larm  rarm  lleg  rleg\n");
  for (int c = 0; c < 5; ++c) {
    long n = 0;
    for (int k = 0; k < 10; ++k) n += s.motion_hist[c][k];
    if (!n) continue;
    std::printf("%-9s", cats[c]);
    for (int k = 0; k < 10; ++k) std::printf(" %6.1f", 100.0 * s.motion_hist[c][k] / n);
    std::printf(" |");
    for (int p = 0; p < puppetry::kBodyPartCount; ++p) std::printf(" %5.1f", 100.0 * s.part_hist[c][p] / n);
    std::printf("\n");
  }
}
}  // namespace

int main(int argc, char** argv) {
  try {
    performer::KinectEvalOptions opt;
    std::string cmu = data_dir() + "/cmu/INDEX.tsv", mim = data_dir() + "/kinect/MIMICRY.tsv";
    bool per_subject = false, diag = false, print_standing = false;
    performer::MimicryOptions mo;
    for (int a = 1; a < argc; ++a) {
      const std::string o = argv[a];
      auto val = [&]() -> std::string {
        if (a + 1 >= argc) usage_error(o + " needs a value");
        return argv[++a];
      };
      if (o == "--cmu") cmu = val();
      else if (o == "--mimicry") mim = val();
      else if (o == "--subject") opt.only_subjects.push_back(val());
      else if (o == "--no-tilt") opt.tilt = false;
      else if (o == "--no-proportions") opt.proportions = false;
      else if (o == "--proportions") opt.proportions = true;
      else if (o == "--no-heading-filter") opt.stabilise_heading = false;
      else if (o == "--no-height-filter") opt.stabilise_height = false;
      else if (o == "--no-examples") opt.examples = false;
      else if (o == "--no-standing-examples") opt.standing_examples = false;
      else if (o == "--no-performer-thresholds") opt.performer_thresholds = false;
      else if (o == "--no-hysteresis") opt.hysteresis.enabled = false;
      else if (o == "--tracker-model") opt.tracker_model = true;
      else if (o == "--tracker-space") opt.use_tracker_space();
      else if (o == "--no-tracker-joints") opt.tracker_joints = false;
      else if (o == "--shipped-standing") opt.tracker_standing = kinect_v1_standing();
      else if (o == "--tracker-copies") opt.tracker_copies.copies = static_cast<int>(num(o, val()));
      else if (o == "--tracker-tempi") {
        opt.tracker_copies.tempi.clear();
        std::string v = val();
        for (std::size_t p = 0; p <= v.size();) {
          const std::size_t q = std::min(v.find(',', p), v.size());
          opt.tracker_copies.tempi.push_back(num(o, v.substr(p, q - p)));
          p = q + 1;
        }
      }
      else if (o == "--tracker-noise") opt.tracker.noise_scale = num(o, val());
      else if (o == "--tracker-tilt") opt.tracker.tilt_sd_deg = num(o, val());
      else if (o == "--percentile") opt.threshold_percentile = num(o, val());
      else if (o == "--slack") opt.threshold_slack = num(o, val());
      else if (o == "--off") opt.hysteresis.off = num(o, val());
      else if (o == "--on") opt.hysteresis.on = num(o, val());
      else if (o == "--window-ms") opt.config.window_ms = num(o, val());
      else if (o == "--k") opt.config.k = static_cast<int>(num(o, val()));
      else if (o == "--mc-skip-cost") opt.config.mc_skip_cost = num(o, val());
      else if (o == "--limb-cost") opt.config.limb_cost = true;
      else if (o == "--step-quantile") opt.config.step_quantile = num(o, val());
      else if (o == "--pca") opt.config.pca_dims = static_cast<int>(num(o, val()));
      else if (o == "--root-weight") opt.config.root_weight = num(o, val());
      else if (o == "--vspeed-weight") opt.config.vspeed_weight = num(o, val());
      else if (o == "--speed-weight") opt.config.speed_weight = num(o, val());
      else if (o == "--part-subwindows") opt.config.part_subwindows = static_cast<int>(num(o, val()));
      else if (o == "--part-pool") opt.config.part_pool = static_cast<int>(num(o, val()));
      else if (o == "--part-percentile") opt.config.percentile = num(o, val());
      else if (o == "--travel-weight") opt.config.travel_weight = num(o, val());
      else if (o == "--balance") opt.config.balance = num(o, val());
      else if (o == "--dm-parts") { opt.config.dm_out_parts = static_cast<int>(num(o, val())); opt.hysteresis.dm_parts = opt.config.dm_out_parts; }
      else if (o == "--still-travel") mo.still_travel = num(o, val());
      else if (o == "--per-subject") per_subject = true;
      else if (o == "--print-standing") print_standing = true;
      else if (o == "--diag") diag = true;
      else if (o == "--quiet") opt.progress = false;
      else if (o == "--help" || o == "-h") { std::printf("%s", kUsage); return 0; }
      else usage_error("unknown option " + o);
    }
    opt.config.validate();
    const auto db = performer::load_cmu(cmu, opt.config, opt.progress);
    const auto set = performer::load_mimicry(mim, mo);
    if (print_standing) {
      // every person once, their standing pose after the tilt correction (as the tracker model's joint definitions)
      const BodyProportions idle = database_idle_proportions(db);
      CalibrationOptions cp;
      cp.proportions = true;
      // each recording's person once per recording, as evaluate_kinect's folds weight them
      std::vector<BodyProportions> persons;
      auto cal = performer::calibrate_persons(set, &idle, cp);
      for (const auto& r : set.recordings)
        if (cal.count(r.person) && cal[r.person].calibration.has_proportions) persons.push_back(cal[r.person].calibration.performer);
      const BodyProportions m = mean_proportions(persons);
      std::printf("// %zu recordings (%zu persons), mean standing pose; per TrackerJoint: offset from the parent (heading frame, m), length (m)\n",
                  persons.size(), cal.size());
      for (int j = 0; j < kTrackerJointCount; ++j)
        std::printf("{%.4f, %.4f, %.4f, %.4f},\n", m.offset[static_cast<std::size_t>(j)].x(), m.offset[static_cast<std::size_t>(j)].y(),
                    m.offset[static_cast<std::size_t>(j)].z(), m.length[static_cast<std::size_t>(j)]);
      std::printf("height %.4f\n", m.height);
      return 0;
    }
    const auto r = performer::evaluate_kinect(db, set, opt);
    std::printf("puppetry-kinect-eval: leave-one-subject-out over %zu Kinect subjects, window %.0f ms, %.1f s\n",
                r.subjects.size(), opt.config.window_ms, r.seconds);
    std::printf("steps: tilt %s, proportions %s, heading filter %s, height filter %s, examples %s, standing examples %s, "
                "tracker model %s (%d copies, noise x %.2f), performer thresholds %s (q %.3f x %.2f), hysteresis %s (on %.2f s, off %.2f s)\n",
                opt.tilt ? "on" : "off", opt.proportions ? "on" : "off", opt.stabilise_heading ? "on" : "off",
                opt.stabilise_height ? "on" : "off", opt.examples ? "on" : "off", opt.standing_examples ? "on" : "off",
                opt.tracker_model ? "on" : "off", opt.tracker_copies.copies, opt.tracker.noise_scale, opt.performer_thresholds ? "on" : "off", opt.threshold_percentile, opt.threshold_slack,
                opt.hysteresis.enabled ? "on" : "off", opt.hysteresis.on, opt.hysteresis.off);
    for (const auto& [person, c] : r.calibrations)
      std::printf("  calibration %-20s %4d frames  tilt %5.1f deg  size ratio %.2f%s%s\n", person.c_str(), c.frames,
                  c.calibration.tilt_degrees(), c.calibration.size_ratio(), c.error.empty() ? "" : "  ", c.error.c_str());
    if (per_subject)
      for (std::size_t i = 0; i < r.subjects.size(); ++i) {
        std::printf("\nsubject %s\n", r.subjects[i].c_str());
        print(r.per_subject[i]);
      }
    std::printf("\nall subjects\n");
    print(r.total);
    if (diag) print_diag(r.total);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry-kinect-eval: %s\n", e.what());
    return 1;
  }
}
