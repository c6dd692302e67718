// puppetry-puppet: the performance-driven hybrid character of the paper, end to end. A clip index
// becomes the motion database (offline), a performer streams through the recogniser and the
// Controller (per frame: DM, MC or HC), and the run is written to --out as timeline.json,
// character.bvh and index.html (performer and character side by side, the decided timeline, the
// ground truth when the recording has a performer.tsv beside it).
//
//   puppetry-puppet SOURCE [--database INDEX.tsv | --clips DIR] [--labels JSON] [--mode default|paper]
//                   [--mimicry MIMICRY.tsv | REC.jsonl]... [--no-mimicry] [--examples TEACH.jsonl]...
//                   [--calibrate [SECONDS]] [--calibrate-pose] [--out DIR] [--quiet]
//   puppetry-puppet SOURCE --teach CLASS [--teach-seconds S] [--teach-from T] --out TEACH.jsonl
//   SOURCE: --recording FILE | --tracker FORMAT FILE (--kinect-dataset: an alias) |
//           --performer-asf ASF --performer-amc AMC [--splice PART=AMC] [--scale S] [--noise SIGMA] [--seed N] |
//           --openni [URI] | --stream -|udp:PORT [--stream-timeout S] [--stream-overflow drop|block]
#include "puppet.hpp"

#include <adapters/trackers.hpp>
#ifdef PUPPETRY_HAVE_TINYGLTF
#include <adapters/gltf/gltf.hpp>
#endif
#include <adapters/stream/stream.hpp>
#include <csignal>

#ifdef PUPPETRY_HAVE_NITE2
#include <adapters/openni/openni_source.hpp>
#endif

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace puppetry;
namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage: puppetry-puppet SOURCE [--database INDEX.tsv | --clips DIR] [--labels JSON] [--mode default|paper]\n"
    "                       [--mimicry FILE]... [--no-mimicry] [--examples TEACH.jsonl]... [--calibrate [SECONDS]]\n"
    "                       [--out DIR] [--quiet]\n"
    "       puppetry-puppet SOURCE --teach CLASS [--teach-seconds S] [--teach-from T] --out TEACH.jsonl\n"
    "  SOURCE: --recording FILE | --tracker utkinect|msr-action3d|mediapipe|k4abt FILE |\n"
    "          --performer-asf ASF --performer-amc AMC [--splice PART=AMC] [--scale S] [--noise SIGMA] [--seed N] |\n"
    "          --openni [URI]   (live OpenNI2/NiTE2 sensor or .oni file; Ctrl-C ends the take) |\n"
    "          --stream -|udp:PORT   (live JSON-lines frames in the recording format on stdin or UDP 127.0.0.1:PORT,\n"
    "          docs/stream.md; ends at EOF, Ctrl-C or --stream-timeout S (default 10) without frames;\n"
    "          --stream-overflow drop (default: the oldest frame goes when the puppet falls behind) | block)\n"
    "  --tracker   a tracker file: UTKinect, MSR Action3D, MediaPipe Pose JSON, Azure Kinect offline_processor JSON\n"
    "              (docs/trackers.md; --kinect-dataset FORMAT FILE is an alias)\n"
    "  --database  clip index (default: data/demo/INDEX.tsv of the source tree); --clips DIR = DIR/INDEX.tsv\n"
    "  --labels    paper mode: active / constrained joints (default: data/labels/paper.json)\n"
    "  --mimicry   performer-space training examples (repeatable): a MIMICRY.tsv-format index of tracker\n"
    "              recordings (../shared/data/kinect/MIMICRY.tsv), or a recording REC.jsonl with its REC.tsv labels\n"
    "              (default: mimicry.jsonl beside the index, when present; --no-mimicry: none)\n"
    "  --examples  a teach recording (written by --teach) as examples of its class (repeatable)\n"
    "  --calibrate [SECONDS]  standing calibration on the first SECONDS (default 2) of the stream: sensor tilt\n"
    "              removed, floor and size measured (the performer must stand still); --calibrate-pose also maps\n"
    "              the standing pose onto the database's idle pose\n"
    "  --teach CLASS  record a teach take instead of playing: --teach-seconds S (default 4) of the source from\n"
    "              --teach-from T seconds (default 0) written as a recording to --out FILE\n"
    "  --step-quantile Q  default mode: RecogniserConfig::step_quantile (step evidence, docs/performer-space.md; 0 = off) [0.35]\n"
    "  --swing-fraction F  default mode: RecogniserConfig::swing_fraction (arm swing, docs/recognition.md)\n"
    "  --out       output folder (default: build/puppet): timeline.json, character.bvh (.glb, .vrma), index.html, summary.json\n";

struct Args {
  std::string source, recording, format, file, asf, amc, splice, uri, labels;
  std::string stream, stream_overflow = "drop";
  double stream_timeout = 10.0;
  std::vector<std::string> mimicry, examples;
  bool no_mimicry = false;
  std::string teach;
  double teach_seconds = 4.0, teach_from = 0.0;
  bool calibrate = false, calibrate_pose = false, out_given = false;
  double calibrate_seconds = 2.0;
  std::string database = PUPPETRY_SOURCE_DIR "/data/demo/INDEX.tsv", out = "build/puppet", mode = "default";
  double scale = 1.0, noise = 0.0;
  unsigned long long seed = 1;
  bool quiet = false;
  double step_quantile = -1.0;  // < 0: the default recogniser's
  double swing_fraction = -1.0;  // < 0: the default recogniser's
};

/// character.glb and character.vrma beside character.bvh (docs/gltf.md), when built with TinyGLTF.
void write_character_gltf(const fs::path& out, const Skeleton& s, const std::vector<Pose>& poses, double rate) {
#ifdef PUPPETRY_HAVE_TINYGLTF
  const Clip c = gltf::poses_clip(s, poses, rate, "puppetry-puppet character");
  gltf::write_glb((out / "character.glb").string(), c);
  try {
    gltf::write_vrma((out / "character.vrma").string(), c);
  } catch (const Error& e) {  // a character that is no humanoid still gets its .glb
    std::fprintf(stderr, "puppetry-puppet: no character.vrma: %s\n", e.what());
  }
#else
  (void)out, (void)s, (void)poses, (void)rate;
#endif
}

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
    else if (f == "--kinect-dataset" || f == "--tracker") { set_source("tracker"); a.format = value(i); a.file = value(i); }
    else if (f == "--performer-asf") { set_source("performer"); a.asf = value(i); }
    else if (f == "--performer-amc") { set_source("performer"); a.amc = value(i); }
    else if (f == "--splice") a.splice = value(i);
    else if (f == "--scale") a.scale = number(f, value(i));
    else if (f == "--noise") a.noise = number(f, value(i));
    else if (f == "--seed") a.seed = static_cast<unsigned long long>(number(f, value(i)));
    else if (f == "--openni") { set_source("openni"); if (i + 1 < argc && argv[i + 1][0] != '-') a.uri = argv[++i]; }
    else if (f == "--stream") { set_source("stream"); a.stream = value(i); }
    else if (f == "--stream-timeout") a.stream_timeout = number(f, value(i));
    else if (f == "--stream-overflow") a.stream_overflow = value(i);
    else if (f == "--database") a.database = value(i);
    else if (f == "--clips") a.database = (fs::path(value(i)) / "INDEX.tsv").string();
    else if (f == "--labels") a.labels = value(i);
    else if (f == "--mimicry") a.mimicry.push_back(value(i));
    else if (f == "--examples") a.examples.push_back(value(i));
    else if (f == "--teach") a.teach = value(i);
    else if (f == "--teach-seconds") a.teach_seconds = number(f, value(i));
    else if (f == "--teach-from") a.teach_from = number(f, value(i));
    else if (f == "--calibrate") {
      a.calibrate = true;
      if (i + 1 < argc && argv[i + 1][0] != '-') a.calibrate_seconds = number(f, argv[++i]);
    } else if (f == "--calibrate-pose") { a.calibrate = true; a.calibrate_pose = true; }
    else if (f == "--no-mimicry") a.no_mimicry = true;
    else if (f == "--mode") a.mode = value(i);
    else if (f == "--out") { a.out = value(i); a.out_given = true; }
    else if (f == "--quiet") a.quiet = true;
    else if (f == "--swing-fraction") {
      a.swing_fraction = number(f, value(i));
      if (!(a.swing_fraction >= 0.0 && a.swing_fraction <= 1.0)) throw Error("--swing-fraction must be in [0, 1]");
    }
    else if (f == "--step-quantile") {
      a.step_quantile = number(f, value(i));
      if (!(a.step_quantile >= 0.0 && a.step_quantile <= 0.5)) throw Error("--step-quantile must be in [0, 0.5]");
    }
    else throw Error("unknown argument '" + f + "'");
  }
  if (a.source.empty()) throw Error("no performer given (--recording, --tracker, --performer-asf/--performer-amc, --openni or --stream)");
  if (a.source == "performer" && (a.asf.empty() || a.amc.empty())) throw Error("--performer-asf and --performer-amc go together");
  if (a.source != "performer" && (!a.splice.empty() || a.scale != 1.0 || a.noise != 0.0))
    throw Error("--splice, --scale and --noise apply to the simulated performer (--performer-asf/--performer-amc)");
  if (!a.splice.empty() && a.splice.find('=') == std::string::npos) throw Error("--splice wants PART=AMC, e.g. right_arm=13_39.amc");
  if (a.mode != "default" && a.mode != "paper") throw Error("--mode is 'default' or 'paper', not '" + a.mode + "'");
  const auto& formats = trackers::tracker_formats();
  if (a.format != "" && std::find(formats.begin(), formats.end(), a.format) == formats.end())
    throw Error("--tracker: format is 'utkinect', 'msr-action3d', 'mediapipe' or 'k4abt', not '" + a.format + "'");
  if (a.stream_overflow != "drop" && a.stream_overflow != "block")
    throw Error("--stream-overflow is 'drop' or 'block', not '" + a.stream_overflow + "'");
  if (!(a.calibrate_seconds >= 1.0 && a.calibrate_seconds <= 30.0)) throw Error("--calibrate: SECONDS must be in [1, 30]");
  if (!a.teach.empty()) {
    const auto m = puppet_motions();
    if (std::find(m.begin(), m.end(), a.teach) == m.end()) {
      std::string names;
      for (const auto& n : m) names += (names.empty() ? "" : ", ") + n;
      throw Error("--teach: '" + a.teach + "' is not a motion of the database (" + names + ")");
    }
    if (!(a.teach_seconds >= 1.0 && a.teach_seconds <= 120.0)) throw Error("--teach-seconds must be in [1, 120]");
    if (!(a.teach_from >= 0.0)) throw Error("--teach-from must be >= 0");
    if (!a.out_given) throw Error("--teach: give the recording to write with --out FILE (e.g. --out jog.jsonl)");
    if (a.calibrate) throw Error("--teach records the source as it is; --calibrate applies when playing (the teach take calibrates itself)");
  }
  return a;
}

/// --tracker FORMAT FILE: the file's 15-joint frames, one body followed, resampled to 30 Hz.
puppet::Performance load_tracker(const std::string& format, const std::string& path, bool quiet) {
  if (!fs::exists(path)) throw Error(path + ": tracker file not found");
  const trackers::TrackerTake t = trackers::read_tracker_file(format, path);
  if (!quiet) std::printf("puppetry-puppet: --tracker %s %s: %s\n", format.c_str(), path.c_str(), t.note.c_str());
  puppet::Performance p;
  p.name = fs::path(path).filename().string();
  FrameSequence seq = t.sequence();
  puppet::drain(seq, p);
  return p;
}

/// A whole offline performance as a stream (the frame loop reads live sensors the same way).
struct PerformanceStream {
  const puppet::Performance* p = nullptr;
  std::size_t k = 0;
  bool reset = false;
  bool next(TrackerFrame& f) {
    if (k >= p->frames.size()) return false;
    f = p->frames[k];
    reset = p->reset[k] != 0;
    ++k;
    return true;
  }
  bool window_reset() const { return reset; }
};

/// --teach: `seconds` of the stream from `from` s written as a teach recording. Returns 0.
template <class Stream, class Stop>
int teach(const Args& a, Stream& in, const std::string& name, Stop&& stop) {
  std::vector<TrackerFrame> frames;
  TrackerFrame f;
  while (!stop() && in.next(f)) {
    frames.push_back(f);
    if (f.time - frames.front().time >= a.teach_from + a.teach_seconds) break;
  }
  const std::vector<TrackerFrame> take = puppet::teach_take(frames, name, a.teach_from, a.teach_seconds);
  if (fs::path(a.out).has_parent_path()) fs::create_directories(fs::path(a.out).parent_path());
  performer::write_teach_recording(a.out, a.teach, take);
  const double got = take.back().time - take.front().time + 1.0 / 30.0;
  std::printf("puppetry-puppet: taught %s: %zu frames, %.2f s from %.2f s of %s -> %s%s\n", a.teach.c_str(), take.size(), got,
              take.front().time - frames.front().time, name.c_str(), a.out.c_str(),
              got < a.teach_seconds - 0.05 ? " (the performance ended before --teach-seconds)" : "");
  std::printf("puppetry-puppet: use it with --examples %s\n", a.out.c_str());
  return 0;
}

/// Streams the performer through the puppet and writes the outputs. With --calibrate the first
/// seconds are the standing calibration: measured, then applied to every frame, and the
/// Controller's retargeter is calibrated on them (instead of its first 15 fully tracked frames).
template <class R, class Stream, class Stop>
int play(const Args& a, const puppet::Database& db, R recogniser, Stream& in, const std::string& name, const std::string& truth,
         double end_time, Stop&& stop) {
  puppet::Puppet<R> p(db, std::move(recogniser), a.quiet);
  PerformerCalibration cal;
  nlohmann::json calibration;  // summary.json "calibration" (with --calibrate)
  TrackerFrame f;
  if (a.calibrate) {
    std::vector<TrackerFrame> buf, stance;
    std::vector<std::uint8_t> resets;
    while (!stop() && in.next(f)) {
      buf.push_back(f);
      resets.push_back(in.window_reset() ? 1 : 0);
      if (f.time - buf.front().time >= a.calibrate_seconds - 1e-9) break;
    }
    for (const auto& g : buf)
      if (g.time - buf.front().time < a.calibrate_seconds - 1e-9) stance.push_back(g);
    resets.resize(stance.size());
    const puppet::StandingResult r = puppet::standing_calibration(db, stance, resets, a.calibrate_seconds, a.calibrate_pose);
    puppet::print_standing(r, a.calibrate_seconds, a.calibrate_pose);
    cal = r.calibration;
    calibration = {{"seconds", a.calibrate_seconds}, {"frames", r.frames}, {"still_frames", r.still}, {"tilt_deg", r.measured.tilt_degrees()},
                   {"floor_y", r.floor_y}, {"performer_height", r.performer_height}, {"size_ratio", r.measured.size_ratio()},
                   {"pose_map", a.calibrate_pose}};
    for (auto& g : stance) cal.apply(g);
    p.controller().calibrate(stance.data(), static_cast<int>(stance.size()));
    for (std::size_t k = 0; k < buf.size(); ++k) {
      cal.apply(buf[k]);
      p.step(buf[k], k < resets.size() && resets[k] != 0);
    }
  }
  long n = 0;
  while (!stop() && in.next(f)) {
    cal.apply(f);
    p.step(f, in.window_reset());
    if (!a.quiet && end_time > 0 && ++n % 30 == 0) std::fprintf(stderr, "\r%5.1f / %.1f s  ", f.time, end_time);
  }
  if (!a.quiet && end_time > 0) std::fprintf(stderr, "\r%-30s\r", "");
  fs::create_directories(a.out);
  const fs::path out = fs::absolute(a.out);
  puppet::write_timeline((out / "timeline.json").string(), p.run());
  puppet::write_character_bvh((out / "character.bvh").string(), db.character(), p.run(), 30.0);
  write_character_gltf(out, db.character(), p.run().poses, 30.0);
  puppet::write_page((out / "index.html").string(), db, p.run(), name + " -> " + fs::path(db.index_path).parent_path().filename().string() +
                     " database (" + a.mode + " recogniser)", truth);
  const puppet::Summary s = puppet::summarise(p.run(), truth);
  nlohmann::json summary = puppet::summary_json(s, name, p.run().finite);
  if (!calibration.is_null()) summary["calibration"] = calibration;
  std::ofstream((out / "summary.json").string()) << summary.dump(1) << "\n";
  if (!a.quiet) puppet::print_summary(s);
  if (!p.run().finite) throw Error("the character's pose went non-finite (a bug: please report it with the input)");
  std::printf("puppetry-puppet: %zu frames -> %s\n", p.run().times.size(), (out / "index.html").string().c_str());
  return 0;
}

/// Runs f(stream, stop) on the live OpenNI2/NiTE2 sensor (Ctrl-C sets stop).
template <class F>
int live(const Args& a, F&& f) {
#ifdef PUPPETRY_HAVE_NITE2
  static volatile std::sig_atomic_t stop = 0;
  std::signal(SIGINT, [](int) { stop = 1; });
  puppetry::openni::Session session(a.uri);
  puppetry::openni::NiteSource nite(session);
  FollowedBody<puppetry::openni::NiteSource> one(nite);
  NormalisedSource<FollowedBody<puppetry::openni::NiteSource>> in(one);
  std::printf("puppetry-puppet: stand still facing the sensor for %s (calibration), then perform; Ctrl-C ends\n",
              a.calibrate ? "the first seconds" : "a second");
  return f(in, [] { return stop != 0; });
#else
  (void)a;
  (void)f;
  throw Error("--openni: built without OpenNI2/NiTE2 (configure with -DNITE2_ROOT=..., see docs/puppet.md)");
#endif
}

/// Runs f(stream, stop) on the live JSON-lines stream (--stream): the same MappedSource ->
/// FollowedBody -> NormalisedSource path as files (puppet::drain). Ctrl-C sets stop.
template <class F>
int streamed(const Args& a, F&& f) {
  static volatile std::sig_atomic_t stop = 0;
  std::signal(SIGINT, [](int) { stop = 1; });
  stream::StreamOptions o;
  o.timeout = a.stream_timeout;
  o.start_timeout = std::max(120.0, a.stream_timeout);
  o.overflow = a.stream_overflow == "block" ? stream::Overflow::kBlock : stream::Overflow::kDropOldest;
  o.interrupted = [] { return stop != 0; };
  stream::StreamSource<> src(a.stream, o);
  std::fprintf(stderr, "puppetry-puppet: listening on %s\n", src.name().c_str());
  MappedSource<stream::StreamSource<>> mapped(src);
  FollowedBody<MappedSource<stream::StreamSource<>>> one(mapped);
  NormalisedSource<FollowedBody<MappedSource<stream::StreamSource<>>>> in(one);
  const int rc = f(in, [] { return stop != 0; });
  std::fprintf(stderr, "puppetry-puppet: stream %s\n", src.summary().c_str());
  return rc;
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
    else if (a.source == "tracker") perf = std::make_unique<puppet::Performance>(load_tracker(a.format, a.file, a.quiet));
    else if (a.source == "performer") {
      puppet::SimulatedPerformer s{a.asf, a.amc, "", "", a.scale, a.noise, a.seed};
      if (!a.splice.empty()) {
        s.splice_part = a.splice.substr(0, a.splice.find('='));
        s.splice_amc = a.splice.substr(a.splice.find('=') + 1);
      }
      perf = std::make_unique<puppet::Performance>(puppet::simulate(s));
    }
    if (perf && perf->frames.empty()) throw Error(perf->name + ": no usable frames");
    auto never = [] { return false; };
    // 2. --teach: write a teach take and stop (no database needed).
    if (!a.teach.empty()) {
      if (perf) {
        PerformanceStream st{perf.get()};
        return teach(a, st, perf->name, never);
      }
      if (a.source == "stream") return streamed(a, [&](auto& in, auto stop) { return teach(a, in, "stream " + a.stream, stop); });
      return live(a, [&](auto& in, auto stop) { return teach(a, in, "OpenNI2/NiTE2 live", stop); });
    }
    // 3. Offline: the database, the recogniser, the character's motion library.
    std::vector<std::string> mimicry = a.mimicry;
    if (mimicry.empty() && !a.no_mimicry && fs::exists(fs::path(a.database).parent_path() / "mimicry.jsonl"))
      mimicry.push_back((fs::path(a.database).parent_path() / "mimicry.jsonl").string());
    if (a.no_mimicry) mimicry.clear();
    puppet::ModelFiles files{a.database, mimicry, a.examples, a.mode == "paper" ? PuppetMethod::Paper : PuppetMethod::Default, a.labels};
    files.tracker_input = a.source != "performer";  // --performer-asf: mocap, no tracker-space training
    files.step_quantile = a.step_quantile;
    files.swing_fraction = a.swing_fraction;
    const puppet::Database built = puppet::load_model(files, a.quiet);
    const puppet::Database* db = &built;
    if (!a.quiet)
      std::printf("puppetry-puppet: %zu clips, %d windows, %d library clips from %s; character %s\n", db->clips,
                  db->model->report.windows, db->model->report.library_clips, a.database.c_str(), db->model->character_name.c_str());
    if (!a.quiet && db->model->recogniser_model && !db->model->recogniser_model->step_floor.empty()) {
      std::printf("puppetry-puppet: step evidence (step_quantile %g), floors (m/s):", db->model->recogniser_model->config.step_quantile);
      for (std::size_t m = 0; m < db->model->motions.size(); ++m)
        std::printf(" %s %.3f", db->model->motions[m].c_str(), db->model->recogniser_model->step_floor[m]);
      std::printf("\n");
    }
    if (!a.quiet && db->model->recogniser_model && !db->model->recogniser_model->swing_floor.empty()) {
      std::printf("puppetry-puppet: arm swing (swing_fraction %g), floors left/right (m/s):", db->model->recogniser_model->config.swing_fraction);
      for (std::size_t m = 0; m < db->model->motions.size(); ++m)
        std::printf(" %s %.3f/%.3f", db->model->motions[m].c_str(), db->model->recogniser_model->swing_floor[2 * m], db->model->recogniser_model->swing_floor[2 * m + 1]);
      std::printf("\n");
    }
    auto run = [&](auto recogniser) {
      if (perf) {
        PerformanceStream st{perf.get()};
        return play(a, *db, std::move(recogniser), st, perf->name, perf->truth_path, perf->frames.back().time, never);
      }
      if (a.source == "stream")
        return streamed(a, [&](auto& in, auto stop) { return play(a, *db, std::move(recogniser), in, "stream " + a.stream, "", 0.0, stop); });
      return live(a, [&](auto& in, auto stop) { return play(a, *db, std::move(recogniser), in, "OpenNI2/NiTE2 live", "", 0.0, stop); });
    };
    if (a.mode == "paper") return run(db->model->paper_recogniser());
    return run(db->model->recogniser());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry-puppet: error: %s\n", e.what());
    if (argc == 1) std::fprintf(stderr, "%s", kUsage);
    return 1;
  }
}
