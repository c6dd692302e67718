// puppetry-eval — reproduces the paper's Sect. 6.2.2 activity-recognition evaluation on real
// clips (leave-one-out over segments, Fig. 9's confusion matrix) and goes further: clip- and
// subject-held-out protocols, train/test on two indexes, window sweeps, paper mode vs default.
#include "evaluation.hpp"
#include <puppetry/recognition/paper/mask_search.hpp>

#include <puppetry/io/labels_json.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <iostream>
#include <string>
#include <vector>

using namespace puppetry;
namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage: puppetry-eval [--train INDEX.tsv]... [--test INDEX.tsv]... [options]\n"
    "  --train FILE         clip index to train on (repeatable; default ../shared/data/cmu/INDEX.tsv)\n"
    "  --test FILE          clip index to test on (repeatable); with --train: train on one set, test on the other\n"
    "  --mimicry FILE       MIMICRY.tsv-format index of tracker recordings (repeatable): performer-space training\n"
    "                       examples (database motions; UTKinect standing = idle), training-only in every fold\n"
    "  --test-mimicry FILE  a MIMICRY.tsv-format index scored instead (train-test; other:... rows = negatives)\n"
    "  --no-performer-thresholds  with --mimicry: keep the thresholds trained on all windows\n"
    "  --protocol P         segment-loo (the paper's) | window-loo | clip-loo | subject-loo  [segment-loo]\n"
    "  --mode M             default | paper (PaperFeatures + max-deviation thresholds + table + Algorithm 1)\n"
    "  --features F         heading | paper  (paper implies --mode paper)\n"
    "  --search S           brute | flann (default mode) ; exhaustive | mask (paper mode)\n"
    "  --labels FILE        joint labels JSON for paper mode [data/labels/paper.json]\n"
    "  --window-ms MS       window length [default mode 512, paper mode 256]\n"
    "  --sweep-window LIST  e.g. 16,32,64,128,256,512: accuracy per window length\n"
    "  --json               print the results as JSON on stdout\n"
    "  --confusion-svg FILE write the confusion matrix as SVG\n"
    "  --max-folds N        evaluate an even spread of N folds only\n"
    "  default recogniser levers: --k N --pca N --root-weight W --parts P --balance B --percentile Q\n"
    "    --slack S --dm-parts N --part-candidates N --per-dim-scale --calibrate subject|clip|window\n"
    "    part rule: --part-subwindows N [5] --part-pool N [32] (--percentile [0.75]);\n"
    "    vote: --hypotheses default|none [default: the part-hypothesis table] --vote-pool N [16] --part-penalty B [1] --switch-margin X [0.5] --mc-skip-cost X [1]\n"
    "          --limb-cost (explanation cost over the limbs in a unit shared by the motions: RecogniserConfig::limb_cost)\n"
    "          --step-quantile Q (step evidence: a motion cannot explain legs that step less than its windows' Q quantile; 0 = off)\n"
    "          --swing-fraction F [--swing-min-median M --swing-gate G] (arm swing: an arm swinging with the legs less than F x the motion's median is the performer's; 0 = off; RecogniserConfig::swing_fraction)\n"
    "          --contrast-thresholds [--contrast-miss S --contrast-low Q --contrast-high Q] (HC thresholds against spliced parts: RecogniserConfig::contrast_thresholds)\n"
    "      --hypothesis-table M,M,... (part masks, bit 0 head .. 5 right leg; first 0)\n"
    "    --whole-window-parts: the first release's rule (1, 0, 0.90), as on the performer path\n"
    "  --stream             stream every clip through Recogniser::push + IntentionFilter (subject held out)\n"
    "  --no-filter          with --stream: IntentionFilter off\n"
    "  --no-one-shot-mc     with --stream: a one-shot keeps the held performer parts (IntentionFilterOptions::one_shot_mc off)\n"
    "  --hybrid N           hybrid-window experiment: N windows per body part with that part replaced\n"
    "  --quiet              no progress on stderr\n";

[[noreturn]] void usage_error(const std::string& msg) {
  std::fprintf(stderr, "puppetry-eval: %s\n%s", msg.c_str(), kUsage);
  std::exit(2);
}

double parse_double(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(d)) usage_error(opt + ": '" + v + "' is not a number");
  return d;
}
int parse_int(const std::string& opt, const std::string& v) {
  const double d = parse_double(opt, v);
  if (d != std::floor(d)) usage_error(opt + ": '" + v + "' is not an integer");
  return static_cast<int>(d);
}

std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * v);
  return b;
}

void write_svg(const std::string& path, const eval::Scores& s, const std::string& title) {
  std::ofstream o(path);
  if (!o) throw Error("cannot write " + path);
  const int I = static_cast<int>(s.motions.size());
  const int cell = 46, left = 120, top = 90;
  const int w = left + cell * (I + 1) + 20, h = top + cell * I + 40;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "' font-family='sans-serif' font-size='11'>\n";
  o << "<text x='10' y='18' font-size='13'>" << title << "</text>\n";
  for (int c = 0; c <= I; ++c) {
    const std::string n = c < I ? s.motions[static_cast<std::size_t>(c)] : "DM";
    o << "<text transform='translate(" << left + c * cell + cell / 2 << "," << top - 6 << ") rotate(-45)'>" << n << "</text>\n";
  }
  for (int r = 0; r < I; ++r) {
    const long n = s.class_windows(r);
    o << "<text x='" << left - 6 << "' y='" << top + r * cell + cell / 2 + 4 << "' text-anchor='end'>" << s.motions[static_cast<std::size_t>(r)]
      << "</text>\n";
    for (int c = 0; c <= I; ++c) {
      const double v = n ? double(s.confusion[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]) / n : 0.0;
      const int shade = static_cast<int>(255 - 200 * v);
      o << "<rect x='" << left + c * cell << "' y='" << top + r * cell << "' width='" << cell << "' height='" << cell
        << "' fill='rgb(" << shade << "," << shade << ",255)' stroke='#ccc'/>\n";
      if (n)
        o << "<text x='" << left + c * cell + cell / 2 << "' y='" << top + r * cell + cell / 2 + 4 << "' text-anchor='middle'>"
          << pct(v) << "</text>\n";
    }
  }
  o << "<text x='10' y='" << h - 12 << "'>rows: true motion (windows), columns: recognised; % of row. accuracy "
    << pct(s.accuracy()) << " %, mean per class " << pct(s.mean_class_accuracy()) << " %</text>\n</svg>\n";
}

nlohmann::json to_json(const eval::Scores& s, const eval::Options& opt, int combinations) {
  nlohmann::json j;
  j["protocol"] = eval::protocol_name(opt.protocol);
  j["mode"] = opt.method == eval::Method::Paper ? "paper" : "default";
  j["window_ms"] = opt.config.window_ms;
  j["accuracy"] = s.accuracy();
  j["mean_class_accuracy"] = s.mean_class_accuracy();
  j["trained_class_accuracy"] = s.trained_accuracy();
  j["classes"] = s.motions;
  j["confusion"] = s.confusion;
  j["windows"] = s.windows;
  j["dm_share"] = s.dm_share();
  j["hc_share"] = s.windows ? double(s.hc) / s.windows : 0.0;
  j["combinations"] = combinations;
  j["folds"] = s.folds;
  j["training_windows_per_fold"] = s.folds ? double(s.training_windows) / s.folds : 0.0;
  nlohmann::json pc;
  for (std::size_t c = 0; c < s.motions.size(); ++c)
    pc[s.motions[c]] = s.class_windows(static_cast<int>(c)) ? nlohmann::json(s.class_accuracy(static_cast<int>(c))) : nlohmann::json(nullptr);
  j["class_accuracy"] = pc;
  j["untrained_classes"] = s.untrained_classes;
  j["negatives"] = {{"windows", s.negatives},
                    {"dm_share", s.negatives ? double(s.negatives_dm) / s.negatives : 0.0},
                    {"hc_share", s.negatives ? double(s.negatives_hc) / s.negatives : 0.0}};
  j["other_rows"] = {{"windows", s.other_rows},
                     {"dm_share", s.other_rows ? double(s.other_rows_dm) / s.other_rows : 0.0},
                     {"hc_share", s.other_rows ? double(s.other_rows_hc) / s.other_rows : 0.0}};
  if (opt.method == eval::Method::Paper) j["constrained_gate"] = "off (mocap input is translated locomotion)";
  j["seconds"] = s.seconds;
  return j;
}

void print_text(const eval::Scores& s, const eval::Options& opt, int combinations) {
  const int I = static_cast<int>(s.motions.size());
  std::printf("%s, %s, window %.0f ms (%d frames at 30 Hz), %d folds, %ld scored windows, %.1f s\n",
              opt.method == eval::Method::Paper ? "paper mode" : "default recogniser", eval::protocol_name(opt.protocol),
              opt.config.window_ms, FeatureWindow::frames_for(opt.config.window_ms, 30.0), s.folds, s.windows, s.seconds);
  if (opt.method == eval::Method::Paper)
    std::printf("paper mode: PaperFeatures, max-deviation thresholds, %d-entry table, %s; constrained gate OFF "
                "(mocap input is translated locomotion)\n",
                combinations, opt.paper_mask_search ? "MaskSearch" : "Algorithm 1 (exhaustive)");
  if (s.folds) std::printf("training windows per fold %.0f (mean)\n", double(s.training_windows) / s.folds);
  std::printf("overall accuracy        %6s %%\n", pct(s.accuracy()).c_str());
  std::printf("mean per-class accuracy %6s %%\n", pct(s.mean_class_accuracy()).c_str());
  std::printf("trained-class accuracy  %6s %%  (windows whose class had training data in their fold)\n", pct(s.trained_accuracy()).c_str());
  std::printf("DM share                %6s %%   HC share %s %%\n", pct(s.dm_share()).c_str(),
              pct(s.windows ? double(s.hc) / s.windows : 0.0).c_str());
  if (s.negatives)
    std::printf("outside the database (`other` segments, %ld windows): DM %s %%, HC %s %%, DM or HC %s %%\n", s.negatives,
                pct(double(s.negatives_dm) / s.negatives).c_str(), pct(double(s.negatives_hc) / s.negatives).c_str(),
                pct(double(s.negatives_dm + s.negatives_hc) / s.negatives).c_str());
  if (s.other_rows)
    std::printf("other:... rows (all %ld windows): DM %s %%, HC %s %%\n", s.other_rows, pct(double(s.other_rows_dm) / s.other_rows).c_str(),
                pct(double(s.other_rows_hc) / s.other_rows).c_str());
  if (!s.untrained_classes.empty()) {
    std::printf("classes without training data in their fold (cannot be scored):");
    for (const auto& c : s.untrained_classes) std::printf(" %s", c.c_str());
    std::printf("\n");
  }
  std::printf("\nper class (rows true, columns recognised, %% of row; last column DM)\n%-13s %6s", "", "n");
  for (int c = 0; c < I; ++c) std::printf(" %6.6s", s.motions[static_cast<std::size_t>(c)].c_str() + (s.motions[static_cast<std::size_t>(c)].size() > 6 ? s.motions[static_cast<std::size_t>(c)].size() - 6 : 0));
  std::printf("     DM   acc\n");
  for (int r = 0; r < I; ++r) {
    const long n = s.class_windows(r);
    std::printf("%-13s %6ld", s.motions[static_cast<std::size_t>(r)].c_str(), n);
    for (int c = 0; c <= I; ++c)
      std::printf(" %6s", n ? pct(double(s.confusion[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]) / n).c_str() : "-");
    std::printf(" %5s\n", n ? pct(s.class_accuracy(r)).c_str() : "-");
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> train, test, mimicry, test_mimicry;
    bool part_rule_set = false;  // --part-subwindows / --part-pool / --percentile / --whole-window-parts given
    eval::Options opt;
    bool json = false, window_set = false;
    std::string svg, labels_path, search = "", features = "heading", mode = "default";
    std::vector<double> sweep;
    int hybrid = 0;
    bool stream = false, filter_on = true, one_shot_mc = true;
    for (int a = 1; a < argc; ++a) {
      const std::string o = argv[a];
      auto val = [&]() -> std::string {
        if (a + 1 >= argc) usage_error(o + " needs a value");
        return argv[++a];
      };
      if (o == "--train") train.push_back(val());
      else if (o == "--test") test.push_back(val());
      else if (o == "--mimicry") mimicry.push_back(val());
      else if (o == "--test-mimicry") test_mimicry.push_back(val());
      else if (o == "--no-performer-thresholds") opt.performer_thresholds = false;
      else if (o == "--protocol") opt.protocol = eval::parse_protocol(val());
      else if (o == "--mode") mode = val();
      else if (o == "--features") features = val();
      else if (o == "--search") search = val();
      else if (o == "--labels") labels_path = val();
      else if (o == "--window-ms") { opt.config.window_ms = parse_double(o, val()); window_set = true; }
      else if (o == "--sweep-window") {
        std::stringstream ss(val());
        std::string t;
        while (std::getline(ss, t, ',')) sweep.push_back(parse_double(o, t));
      } else if (o == "--json") json = true;
      else if (o == "--confusion-svg") svg = val();
      else if (o == "--max-folds") opt.max_folds = parse_int(o, val());
      else if (o == "--k") opt.config.k = parse_int(o, val());
      else if (o == "--pca") opt.config.pca_dims = parse_int(o, val());
      else if (o == "--root-weight") opt.config.root_weight = parse_double(o, val());
      else if (o == "--vspeed-weight") opt.config.vspeed_weight = parse_double(o, val());
      else if (o == "--speed-weight") opt.config.speed_weight = parse_double(o, val());
      else if (o == "--no-local-scale") opt.config.local_scale = false;
      else if (o == "--hc-all-parts") opt.config.hc_parts = kAllBodyParts;
      else if (o == "--dm-percentile") opt.config.dm_percentile = parse_double(o, val());
      else if (o == "--parts") opt.config.parts = parse_int(o, val());
      else if (o == "--balance") opt.config.balance = parse_double(o, val());
      else if (o == "--percentile") { opt.config.percentile = parse_double(o, val()); part_rule_set = true; }
      else if (o == "--slack") { opt.config.slack = parse_double(o, val()); opt.paper_slack = opt.config.slack; }
      else if (o == "--dm-parts") opt.config.dm_out_parts = parse_int(o, val());
      else if (o == "--part-candidates") opt.config.part_candidates = parse_int(o, val());
      else if (o == "--part-pool") { opt.config.part_pool = parse_int(o, val()); part_rule_set = true; }
      else if (o == "--part-subwindows") { opt.config.part_subwindows = parse_int(o, val()); part_rule_set = true; }
      else if (o == "--hypotheses") {
        const std::string h = val();
        if (h == "none") opt.config.hypotheses = {0u};
        else if (h == "default") opt.config.hypotheses = RecogniserConfig::default_hypotheses();
        else usage_error("--hypotheses: default or none");
      } else if (o == "--vote-pool") opt.config.vote_pool = parse_int(o, val());
      else if (o == "--part-penalty") opt.config.part_penalty = parse_double(o, val());
      else if (o == "--switch-margin") opt.config.switch_margin = parse_double(o, val());
      else if (o == "--mc-skip-cost") opt.config.mc_skip_cost = parse_double(o, val());
      else if (o == "--limb-cost") opt.config.limb_cost = true;
      else if (o == "--step-quantile") opt.config.step_quantile = parse_double(o, val());
      else if (o == "--swing-fraction") opt.config.swing_fraction = parse_double(o, val());
      else if (o == "--swing-min-median") opt.config.swing_min_median = parse_double(o, val());
      else if (o == "--swing-gate") opt.config.swing_gate = parse_double(o, val());
      else if (o == "--contrast-thresholds") opt.config.contrast_thresholds = true;
      else if (o == "--contrast-miss") { opt.config.contrast_miss = parse_double(o, val()); opt.config.contrast_thresholds = true; }
      else if (o == "--contrast-low") { opt.config.contrast_low = parse_double(o, val()); opt.config.contrast_thresholds = true; }
      else if (o == "--contrast-high") { opt.config.contrast_high = parse_double(o, val()); opt.config.contrast_thresholds = true; }
      else if (o == "--hypothesis-table") {  // comma-separated part masks (bits: head torso larm rarm lleg rleg)
        opt.config.hypotheses.clear();
        std::stringstream ss(val());
        std::string t;
        while (std::getline(ss, t, ',')) opt.config.hypotheses.push_back(static_cast<BodyPartMask>(parse_int(o, t)));
      }
      else if (o == "--whole-window-parts") { opt.config.whole_window_parts(); part_rule_set = true; }
      else if (o == "--per-dim-scale") opt.config.per_block_scale = false;
      else if (o == "--calibrate") {
        const std::string c = val();
        if (c == "subject") opt.config.calibrate = RecogniserConfig::kAcrossSubject;
        else if (c == "clip") opt.config.calibrate = RecogniserConfig::kAcrossClip;
        else if (c == "window") opt.config.calibrate = RecogniserConfig::kAcrossWindow;
        else usage_error("--calibrate: subject, clip or window");
      } else if (o == "--stream") stream = true;
      else if (o == "--no-filter") filter_on = false;
      else if (o == "--no-one-shot-mc") one_shot_mc = false;
      else if (o == "--hybrid") hybrid = parse_int(o, val());
      else if (o == "--quiet") opt.progress = false;
      else if (o == "--help" || o == "-h") { std::printf("%s", kUsage); return 0; }
      else usage_error("unknown option " + o);
    }
    if (features == "paper") mode = "paper";
    else if (features != "heading") usage_error("--features: heading or paper");
    if (mode == "paper") opt.method = eval::Method::Paper;
    else if (mode != "default") usage_error("--mode: default or paper");
    if (opt.method == eval::Method::Paper) {
      if (search.empty() || search == "exhaustive") opt.paper_mask_search = false;
      else if (search == "mask") opt.paper_mask_search = true;
      else usage_error("--search in paper mode: exhaustive or mask");
      if (!window_set) opt.config.window_ms = 256.0;
      const std::string lp = labels_path.empty() ? std::string(PUPPETRY_EVAL_SOURCE_DIR "/data/labels/paper.json") : labels_path;
      opt.labels = read_labels_json(lp);
    } else {
      if (!(search.empty() || search == "brute" || search == "flann"))
        usage_error("--search in default mode: brute or flann");
      if (!labels_path.empty()) opt.labels = read_labels_json(labels_path);
      opt.flann = search == "flann";
    }
    opt.config.validate();
    if (train.empty()) train.push_back(PUPPETRY_EVAL_DEFAULT_DATA "/cmu/INDEX.tsv");
    eval::LoadedData data;
    data.db = MotionDatabase<HeadingFeatures>(puppet_motions(), HeadingFeatures(opt.config.parts));
    // --train clips are scored too (leave-one-out) unless a test set is given.
    for (const auto& t : train) eval::add_index(data, t, true, test.empty() && test_mimicry.empty(), opt.progress);
    for (const auto& t : test) eval::add_index(data, t, false, true, opt.progress);
    // Performer-space examples: training-only (--mimicry) or test-only (--test-mimicry).
    std::vector<eval::MimicryAdded> added;
    for (const auto& m : mimicry)
      for (const auto& t : test_mimicry)
        if (fs::exists(m) && fs::exists(t) && fs::equivalent(m, t))
          usage_error("--mimicry and --test-mimicry name the same index (" + m + "): its examples would be trained and scored");
    for (const auto& m : mimicry) added.push_back(eval::add_mimicry(data, m, true));
    for (const auto& m : test_mimicry) added.push_back(eval::add_mimicry(data, m, false));
    {
      std::set<std::string> train_persons;
      for (std::size_t c = 0; c < data.db.clips.size(); ++c)
        if (c < data.performer_clip.size() && data.performer_clip[c]) train_persons.insert(data.db.clips[c].subject);
      for (std::size_t c = 0; c < data.db.clips.size(); ++c)
        if (data.clip_test[c] && train_persons.count(data.db.clips[c].subject))
          throw Error("person " + data.db.clips[c].subject + " is in a --mimicry index and in a --test-mimicry index: "
                      "train and test on different persons (puppetry-kinect-eval holds each subject out)");
    }
    if (!test.empty() || !test_mimicry.empty()) opt.protocol = eval::Protocol::TrainTest;
    for (const auto& a : added) {
      FILE* o = json ? stderr : stdout;
      std::fprintf(o, "%s %s: %d persons, %d example clips (%ld frames at 30 Hz:", a.train ? "--mimicry" : "--test-mimicry",
                   a.path.c_str(), a.persons, a.clips, a.frames);
      for (const auto& [cls, n] : a.frames_per_class) std::fprintf(o, " %s %ld", cls.c_str(), n);
      if (a.train)
        std::fprintf(o, "); %d other:... rows not used (outside the database: scored as negatives with --test-mimicry)\n", a.other_rows);
      else
        std::fprintf(o, "), %d other:... clips (%ld frames) as negatives\n", a.other_clips, a.other_frames);
      for (const auto& e : a.calibration_errors) std::fprintf(o, "  uncalibrated (standing calibration failed): %s\n", e.c_str());
    }
    // Tracker examples in training: the whole-window part rule, as performer_recogniser_config()
    // and puppetry-puppet use (the sub-window rule is the CMU default), unless the rule was given.
    if (!mimicry.empty() && !part_rule_set && opt.method != eval::Method::Paper) {
      opt.config.whole_window_parts();
      std::fprintf(json ? stderr : stdout, "with --mimicry: whole-window part rule (RecogniserConfig::whole_window_parts; "
                                           "--part-subwindows/--part-pool/--percentile override)\n");
    }
    if (!mimicry.empty())
      std::fprintf(json ? stderr : stdout, "performer-space examples are training-only in every fold; per-part/DM thresholds %s\n",
                   opt.method == eval::Method::Paper ? "as trained (paper mode)"
                   : opt.performer_thresholds ? "recomputed on their windows (calibrate_performer_thresholds)"
                                              : "as trained (--no-performer-thresholds)");
    const int combinations = opt.method == eval::Method::Paper ? CombinationTable(opt.labels.active_masks()).size() : 0;

    if (opt.protocol == eval::Protocol::SubjectLoo || opt.protocol == eval::Protocol::ClipLoo) {
      const auto single = eval::single_source_classes(data, opt.protocol == eval::Protocol::SubjectLoo);
      if (!single.empty() && !json) {
        std::printf("%s: classes with one %s only (no training data when it is held out):", eval::protocol_name(opt.protocol),
                    opt.protocol == eval::Protocol::SubjectLoo ? "subject" : "clip");
        for (const auto& c : single) std::printf(" %s", c.c_str());
        std::printf("\n");
      }
    }

    if (stream) {
      IntentionFilterOptions fo;
      fo.enabled = filter_on;
      fo.one_shot_mc = one_shot_mc;
      const auto st = eval::evaluate_stream(data, opt.config, fo);
      const double n = st.windows ? double(st.windows) : 1.0;
      if (json) {
        nlohmann::json j = {{"seconds", st.seconds}, {"raw_changes_per_s", st.raw_changes / st.seconds},
                            {"filtered_changes_per_s", st.filtered_changes / st.seconds}, {"windows", st.windows},
                            {"raw_accuracy", st.raw_correct / n}, {"filtered_accuracy", st.filtered_correct / n},
                            {"raw_dm_share", st.raw_dm / n}, {"filtered_dm_share", st.filtered_dm / n}, {"us_per_frame", st.us_per_frame}};
        std::cout << j.dump(2) << "\n";
      } else {
        std::printf("streaming (Recogniser::push + IntentionFilter %s), subject held out, window %.0f ms, %.0f s of clips\n",
                    filter_on ? "on" : "off", opt.config.window_ms, st.seconds);
        std::printf("decision changes per second: raw %.2f, filtered %.2f\n", st.raw_changes / st.seconds, st.filtered_changes / st.seconds);
        std::printf("accuracy over %ld labelled windows: raw %s %%, filtered %s %%; DM raw %s %%, filtered %s %%\n", st.windows,
                    pct(st.raw_correct / n).c_str(), pct(st.filtered_correct / n).c_str(), pct(st.raw_dm / n).c_str(), pct(st.filtered_dm / n).c_str());
        std::printf("Recogniser::push: %.1f us per frame (features + search + per-part test)\n", st.us_per_frame);
      }
      return 0;
    }
    if (hybrid > 0) {
      nlohmann::json arr = nlohmann::json::object();
      if (!json) std::printf("hybrid windows (one body part replaced by another motion family's, trained without both clips), window %.0f ms\n%-10s %6s %10s %10s %6s %6s %10s %14s %9s %17s\n",
                             opt.config.window_ms, "part", "n", "HC+part", "only part", "DM", "MC", "host motion", "HC+part|host", "distinct", "HC+part|distinct");
      long limb_n = 0, limb_hc = 0, limb_hc_host = 0;
      for (int p = 0; p < kBodyPartCount; ++p) {
        const auto h = eval::evaluate_hybrid(data, opt.config, p, hybrid);
        if (opt.config.hc_parts & (1u << p)) {
          limb_n += h.windows;
          limb_hc += h.hc_with_part;
          limb_hc_host += h.host_hc_with_part;
        }
        const double n = h.windows ? double(h.windows) : 1.0;
        if (json) arr[body_part_name(p)] = {{"windows", h.windows}, {"hc_with_part", h.hc_with_part / n}, {"only_part", h.exactly_part / n},
                                            {"dm", h.dm / n}, {"mc", h.mc / n}, {"host_motion", h.host_motion / n},
                                            {"distinct", h.distinct}, {"distinct_hc_with_part", h.distinct_hc_share()}};
        else std::printf("%-10s %6ld %10s %10s %6s %6s %10s %14s %9ld %17s\n", body_part_name(p), h.windows, pct(h.hc_with_part / n).c_str(),
                         pct(h.exactly_part / n).c_str(), pct(h.dm / n).c_str(), pct(h.mc / n).c_str(), pct(h.host_motion / n).c_str(),
                         pct(double(h.host_hc_with_part) / std::max(1L, h.host_motion)).c_str(), h.distinct, pct(h.distinct_hc_share()).c_str());
      }
      // the issue-12 figures: over the parts HC may hand to the performer
      const double ln = limb_n ? double(limb_n) : 1.0;
      if (json) arr["hc_parts"] = {{"windows", limb_n}, {"hc_with_part", limb_hc / ln}, {"host_given_hc_with_part", double(limb_hc_host) / std::max(1L, limb_hc)}};
      else std::printf("hc parts %8ld %10s   host motion among HC+part: %s\n", limb_n, pct(limb_hc / ln).c_str(),
                       pct(double(limb_hc_host) / std::max(1L, limb_hc)).c_str());
      if (json) std::cout << arr.dump(2) << "\n";
      return 0;
    }
    if (!sweep.empty()) {
      nlohmann::json arr = nlohmann::json::array();
      if (!json) std::printf("%-9s %7s %9s %9s %9s %7s %8s\n", "window_ms", "frames", "accuracy", "mean_cls", "trained", "DM", "windows");
      for (double ms : sweep) {
        opt.config.window_ms = ms;
        const eval::Scores s = eval::evaluate(data, opt);
        if (json) arr.push_back(to_json(s, opt, combinations));
        else
          std::printf("%-9.0f %7d %9s %9s %9s %7s %8ld\n", ms, FeatureWindow::frames_for(ms, 30.0), pct(s.accuracy()).c_str(),
                      pct(s.mean_class_accuracy()).c_str(), pct(s.trained_accuracy()).c_str(), pct(s.dm_share()).c_str(), s.windows);
        std::fflush(stdout);
      }
      if (json) std::cout << arr.dump(2) << "\n";
      return 0;
    }
    const eval::Scores s = eval::evaluate(data, opt);
    if (json) {
      nlohmann::json j = to_json(s, opt, combinations);
      for (const auto& a : added)
        j["mimicry"].push_back({{"index", a.path}, {"use", a.train ? "train" : "test"}, {"persons", a.persons}, {"clips", a.clips},
                                {"frames", a.frames}, {"frames_per_class", a.frames_per_class}, {"other_rows", a.other_rows},
                                {"other_clips", a.other_clips}});
      std::cout << j.dump(2) << "\n";
    }
    else print_text(s, opt, combinations);
    if (!svg.empty())
      write_svg(svg, s, std::string(opt.method == eval::Method::Paper ? "paper mode" : "default recogniser") + ", " +
                            eval::protocol_name(opt.protocol) + ", " + std::to_string(static_cast<int>(opt.config.window_ms)) + " ms");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry-eval: error: %s\n", e.what());
    return 1;
  }
}
