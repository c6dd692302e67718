// puppetry-puppet: the performance-driven hybrid character of the paper, end to end. A clip index
// becomes the motion database (offline), a performer streams through the recogniser and the
// Controller (per frame: DM, MC or HC), and the run is written to --out as timeline.json,
// character.bvh and index.html (performer and character side by side, the decided timeline, the
// ground truth when the recording has a performer.tsv beside it).
//
//   puppetry-puppet SOURCE [--database INDEX.tsv | --clips DIR] [--labels JSON] [--mode default|paper]
//                   [--mimicry REC.jsonl | --no-mimicry] [--out DIR] [--quiet]
//   SOURCE: --recording FILE | --kinect-dataset FORMAT FILE |
//           --performer-asf ASF --performer-amc AMC [--splice PART=AMC] [--scale S] [--noise SIGMA] [--seed N] |
//           --openni [URI]
#include "puppet.hpp"

#ifdef PUPPETRY_HAVE_NITE2
#include <adapters/openni/openni_source.hpp>
#include <csignal>
#endif

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace puppetry;
namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage: puppetry-puppet SOURCE [--database INDEX.tsv | --clips DIR] [--labels JSON] [--mode default|paper]\n"
    "                       [--out DIR] [--quiet]\n"
    "  SOURCE: --recording FILE | --kinect-dataset utkinect|msr-action3d FILE |\n"
    "          --performer-asf ASF --performer-amc AMC [--splice PART=AMC] [--scale S] [--noise SIGMA] [--seed N] |\n"
    "          --openni [URI]   (live OpenNI2/NiTE2 sensor or .oni file; Ctrl-C ends the take)\n"
    "  --database  clip index (default: data/demo/INDEX.tsv of the source tree); --clips DIR = DIR/INDEX.tsv\n"
    "  --labels    paper mode: active / constrained joints (default: data/labels/paper.json)\n"
    "  --mimicry   performer-space training examples: a recording + its .tsv labels (default: mimicry.jsonl\n"
    "              beside the index, when present; --no-mimicry: none)\n"
    "  --out       output folder (default: build/puppet): timeline.json, character.bvh, index.html, summary.json\n";

struct Args {
  std::string source, recording, format, file, asf, amc, splice, uri, labels, mimicry;
  bool no_mimicry = false;
  std::string database = PUPPETRY_SOURCE_DIR "/data/demo/INDEX.tsv", out = "build/puppet", mode = "default";
  double scale = 1.0, noise = 0.0;
  unsigned long long seed = 1;
  bool quiet = false;
};

double number(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !std::isfinite(x)) throw Error(flag + ": '" + v + "' is not a number");
  return x;
}

Args parse(int argc, char** argv) {
  Args a;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw Error(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  auto set_source = [&](const std::string& s) {
    if (!a.source.empty() && a.source != s) throw Error("give one source (--" + a.source + " and --" + s + ")");
    a.source = s;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (f == "--recording") { set_source("recording"); a.recording = value(i); }
    else if (f == "--kinect-dataset") { set_source("kinect-dataset"); a.format = value(i); a.file = value(i); }
    else if (f == "--performer-asf") { set_source("performer"); a.asf = value(i); }
    else if (f == "--performer-amc") { set_source("performer"); a.amc = value(i); }
    else if (f == "--splice") a.splice = value(i);
    else if (f == "--scale") a.scale = number(f, value(i));
    else if (f == "--noise") a.noise = number(f, value(i));
    else if (f == "--seed") a.seed = static_cast<unsigned long long>(number(f, value(i)));
    else if (f == "--openni") { set_source("openni"); if (i + 1 < argc && argv[i + 1][0] != '-') a.uri = argv[++i]; }
    else if (f == "--database") a.database = value(i);
    else if (f == "--clips") a.database = (fs::path(value(i)) / "INDEX.tsv").string();
    else if (f == "--labels") a.labels = value(i);
    else if (f == "--mimicry") a.mimicry = value(i);
    else if (f == "--no-mimicry") a.no_mimicry = true;
    else if (f == "--mode") a.mode = value(i);
    else if (f == "--out") a.out = value(i);
    else if (f == "--quiet") a.quiet = true;
    else throw Error("unknown argument '" + f + "'");
  }
  if (a.source.empty()) throw Error("no performer given (--recording, --kinect-dataset, --performer-asf/--performer-amc or --openni)");
  if (a.source == "performer" && (a.asf.empty() || a.amc.empty())) throw Error("--performer-asf and --performer-amc go together");
  if (a.source != "performer" && (!a.splice.empty() || a.scale != 1.0 || a.noise != 0.0))
    throw Error("--splice, --scale and --noise apply to the simulated performer (--performer-asf/--performer-amc)");
  if (!a.splice.empty() && a.splice.find('=') == std::string::npos) throw Error("--splice wants PART=AMC, e.g. right_arm=13_39.amc");
  if (a.mode != "default" && a.mode != "paper") throw Error("--mode is 'default' or 'paper', not '" + a.mode + "'");
  if (a.format != "" && a.format != "utkinect" && a.format != "msr-action3d")
    throw Error("--kinect-dataset: format is 'utkinect' or 'msr-action3d', not '" + a.format + "'");
  return a;
}

/// Streams the performance through the puppet and writes the outputs.
template <class R>
int play(const Args& a, const puppet::Database& db, R recogniser, puppet::Performance* perf) {
  puppet::Puppet<R> p(db, std::move(recogniser), a.quiet);
  std::string truth;
  if (perf) {
    truth = perf->truth_path;
    for (std::size_t k = 0; k < perf->frames.size(); ++k) {
      p.step(perf->frames[k], perf->reset[k] != 0);
      if (!a.quiet && k % 30 == 0) std::fprintf(stderr, "\r%5.1f / %.1f s  ", perf->frames[k].time, perf->frames.back().time);
    }
    if (!a.quiet) std::fprintf(stderr, "\r%-30s\r", "");
  } else {
#ifdef PUPPETRY_HAVE_NITE2
    static volatile std::sig_atomic_t stop = 0;
    std::signal(SIGINT, [](int) { stop = 1; });
    puppetry::openni::Session session(a.uri);
    puppetry::openni::NiteSource nite(session);
    FollowedBody<puppetry::openni::NiteSource> one(nite);
    NormalisedSource<FollowedBody<puppetry::openni::NiteSource>> in(one);
    std::printf("puppetry-puppet: stand still facing the sensor for a second (calibration), then perform; Ctrl-C ends\n");
    TrackerFrame f;
    while (!stop && in.next(f)) p.step(f, in.window_reset());
#else
    throw Error("--openni: built without OpenNI2/NiTE2 (configure with -DNITE2_ROOT=..., see docs/readme/15-puppet.md)");
#endif
  }
  fs::create_directories(a.out);
  const fs::path out = fs::absolute(a.out);
  puppet::write_timeline((out / "timeline.json").string(), p.run());
  puppet::write_character_bvh((out / "character.bvh").string(), db.character, p.run(), 30.0);
  const std::string name = perf ? perf->name : "OpenNI2/NiTE2 live";
  puppet::write_page((out / "index.html").string(), db, p.run(), name + " -> " + fs::path(db.index_path).parent_path().filename().string() +
                     " database (" + a.mode + " recogniser)", truth);
  const puppet::Summary s = puppet::summarise(p.run(), truth);
  std::ofstream((out / "summary.json").string()) << puppet::summary_json(s, name, p.run().finite).dump(1) << "\n";
  if (!a.quiet) puppet::print_summary(s);
  if (!p.run().finite) throw Error("the character's pose went non-finite (a bug: please report it with the input)");
  std::printf("puppetry-puppet: %zu frames -> %s\n", p.run().times.size(), (out / "index.html").string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") return std::printf("%s", kUsage), 0;
  try {
    const Args a = parse(argc, argv);
    // 1. The performer (offline sources are read whole; the live sensor streams in play()).
    std::unique_ptr<puppet::Performance> perf;
    if (a.source == "recording") perf = std::make_unique<puppet::Performance>(puppet::load_recording(a.recording));
    else if (a.source == "kinect-dataset") perf = std::make_unique<puppet::Performance>(puppet::load_kinect(a.format, a.file));
    else if (a.source == "performer") {
      puppet::SimulatedPerformer s{a.asf, a.amc, "", "", a.scale, a.noise, a.seed};
      if (!a.splice.empty()) {
        s.splice_part = a.splice.substr(0, a.splice.find('='));
        s.splice_amc = a.splice.substr(a.splice.find('=') + 1);
      }
      perf = std::make_unique<puppet::Performance>(puppet::simulate(s));
    }
    if (perf && perf->frames.empty()) throw Error(perf->name + ": no usable frames");
    // 2. Offline: the database, the recogniser, the character's motion library.
    std::string mimicry = a.mimicry;
    if (mimicry.empty() && !a.no_mimicry && fs::exists(fs::path(a.database).parent_path() / "mimicry.jsonl"))
      mimicry = (fs::path(a.database).parent_path() / "mimicry.jsonl").string();
    if (a.no_mimicry) mimicry.clear();
    const RecogniserConfig cfg = puppet::puppet_config(!mimicry.empty());
    const auto db = puppet::load_database(a.database, cfg, !a.quiet);
    // Performer-space examples (in-place mimicry) enter the training set: --mimicry, or the
    // mimicry.jsonl beside the index (data/demo ships one); the character still plays the clips.
    if (!mimicry.empty()) {
      const int n = puppet::add_mimicry_examples(*db, mimicry, fs::path(mimicry).replace_extension(".tsv").string());
      if (!a.quiet) std::printf("puppetry-puppet: %d performer-space example clips from %s\n", n, mimicry.c_str());
    }
    puppet::build_windows(*db, cfg);
    if (!a.quiet)
      std::printf("puppetry-puppet: %zu clips, %zu windows, %zu library clips from %s; character %s\n", db->clips.size(),
                  db->db.windows.size(), db->library.clips.size(), a.database.c_str(), db->character_name.c_str());
    if (a.mode == "paper") {
      const MotionLabels labels = a.labels.empty() ? MotionLabels::paper() : read_labels_json(a.labels);
      return play(a, *db, puppet::train_paper(*db, labels, true), perf.get());
    }
    return play(a, *db, puppet::DefaultRecogniser{Recogniser<>(puppet::train_default(*db, cfg)), &db->pieces, {}}, perf.get());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry-puppet: error: %s\n", e.what());
    if (argc == 1) std::fprintf(stderr, "%s", kUsage);
    return 1;
  }
}
