// puppetry-openni-check: is a live OpenNI2 (+ NiTE2) set-up ready for puppetry? Opens a sensor
// (or an .oni recording), starts NiTE2's user tracker and prints what a performer's skeleton
// looks like in puppetry's world convention; optionally records it (puppetry recording format).
//
//   puppetry-openni-check [--oni FILE] [--frames N] [--record OUT.jsonl] [--flip-x]
//
// Exit status: 0 skeleton frames were received; 1 bad arguments; 2 OpenNI2 failed to start;
// 3 no device / the recording cannot be opened; 4 built without NiTE2 (no skeletons); 5 NiTE2
// failed or no tracked user was seen. Every failure prints one line "puppetry-openni-check: ...".
#include <adapters/openni/openni_source.hpp>
#ifdef PUPPETRY_HAVE_RECORDING
#include <adapters/recording/recording.hpp>
#endif

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

namespace {
int fail(int code, const std::string& what) {
  std::fprintf(stderr, "puppetry-openni-check: %s\n", what.c_str());
  return code;
}
}  // namespace

int main(int argc, char** argv) {
  std::string oni, record;
  long frames = 90;
  bool flip_x = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--oni" && i + 1 < argc) oni = argv[++i];
    else if (a == "--frames" && i + 1 < argc) frames = std::strtol(argv[++i], nullptr, 10);
    else if (a == "--record" && i + 1 < argc) record = argv[++i];
    else if (a == "--flip-x") flip_x = true;
    else if (a == "--help" || a == "-h") {
      std::printf("usage: puppetry-openni-check [--oni FILE] [--frames N] [--record OUT.jsonl] [--flip-x]\n");
      return 0;
    } else {
      return fail(1, "unknown argument '" + a + "' (try --help)");
    }
  }
#ifdef PUPPETRY_HAVE_NITE2
  std::printf("NiTE2: built in\n");
#else
  std::printf("NiTE2: not built in (configure with -DNITE2_ROOT=<NiTE2 folder> or env NITE2_ROOT to get skeletons)\n");
#endif
  std::unique_ptr<puppetry::openni::Session> session;
  try {
    session = std::make_unique<puppetry::openni::Session>(oni);
  } catch (const puppetry::Error& e) {
    const std::string m = e.what();
    return fail(m.rfind("OpenNI2 initialisation", 0) == 0 ? 2 : 3, m);
  }
  std::printf("device: %s%s\n", session->name().c_str(), session->is_file() ? " (recording)" : "");
#ifndef PUPPETRY_HAVE_NITE2
  (void)frames;
  (void)flip_x;
  return fail(4, "built without NiTE2: the device opens, but no skeletons can be tracked");
#else
  try {
    puppetry::openni::NiteSource::Options o;
    o.flip_x = flip_x;
    o.max_empty_reads = 30 * 30;  // about 30 s without a tracked user
    puppetry::openni::NiteSource src(*session, o);
#ifdef PUPPETRY_HAVE_RECORDING
    std::unique_ptr<puppetry::recording::Recorder> rec;
    if (!record.empty()) {
      puppetry::recording::Header h;
      h.rate = src.nominal_rate();
      h.source = "OpenNI2/NiTE2 " + session->name();
      rec = std::make_unique<puppetry::recording::Recorder>(record, h);
    }
#else
    if (!record.empty()) return fail(1, "--record needs nlohmann-json at build time");
#endif
    puppetry::TrackerFrame f;
    long n = 0;
    while (n < frames && src.next(f)) {
      ++n;
#ifdef PUPPETRY_HAVE_RECORDING
      if (rec) rec->write(f, src.orientations(), src.body());
#endif
      if (n == 1 || n % 30 == 0) {
        const auto& h = f.position[puppetry::kHead];
        std::printf("t=%.3f user %d head (%.2f, %.2f, %.2f) m, left shoulder %s of right\n", f.time, src.body(), h.x(),
                    h.y(), h.z(),
                    f.position[puppetry::kLeftShoulder].x() > f.position[puppetry::kRightShoulder].x() ? "+X" : "-X (use --flip-x?)");
      }
    }
    Eigen::Vector4d floor;
    if (src.floor(floor)) std::printf("floor plane: %.3f %.3f %.3f %.3f\n", floor[0], floor[1], floor[2], floor[3]);
    if (n == 0) return fail(5, "no tracked user (stand 2-3 m in front of the sensor, whole body in view)");
    std::printf("%ld skeleton frames\n", n);
    return 0;
  } catch (const puppetry::Error& e) {
    return fail(5, e.what());
  }
#endif
}
