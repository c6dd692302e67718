// puppetry-record: writes puppetry recordings (adapters/recording/recording.hpp) from the real
// Kinect datasets or from the performer simulator, and summarises recordings.
//
//   puppetry-record utkinect FILE OUT.jsonl [--tracker15] [--rate HZ]
//   puppetry-record msr FILE OUT.jsonl [--tracker15] [--rate HZ]
//   puppetry-record simulate ASF AMC OUT.jsonl [--set tracker15|kinect_v1|kinect_v2] [--rate HZ]
//        [--noise M] [--jitter S] [--dropouts PER_S] [--seed N] [--scale S] [--in-place]
//        [--tilt DEG] [--height M] [--splice ASF AMC PART]
//   puppetry-record info REC.jsonl
//   puppetry-record --replay REC.jsonl [--rate R] [--to -|udp:PORT]
//
// --replay plays a recording into a live stream (adapters/stream, `puppetry-puppet --stream`):
// the header line, then each frame line as it is in the file, at the time its "t" says (from
// the first frame) divided by --rate (default 1 = real time; 0 = as fast as possible), to stdout
// (--to -, the default) or as one UDP datagram per line to 127.0.0.1:PORT (--to udp:PORT).
// When a write blocks (the reader is busy, e.g. loading its database) the schedule resumes from
// there instead of bursting the backlog. A reader closing the pipe ends the replay (exit 3).
//
// --tracker15 maps the file's joints onto the 15 tracker joints; --rate resamples by timestamp
// (TrackerResampler: gaps over 0.5 s stay gaps). --tilt/--height place a tilted sensor (the
// header then carries the floor plane). Exit status 0, 1 for bad arguments, 2 for a read/write
// error (the message names file and line).
#include <adapters/asf/asf.hpp>
#include <adapters/datasets/datasets.hpp>
#include <adapters/recording/recording.hpp>
#include <puppetry/input/performer_simulator.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>
#include <string>
#include <vector>

using namespace puppetry;

namespace {
int usage(const std::string& why) {
  std::fprintf(stderr, "puppetry-record: %s\n", why.c_str());
  std::fprintf(stderr,
               "usage: puppetry-record utkinect|msr FILE OUT.jsonl [--tracker15] [--rate HZ]\n"
               "       puppetry-record simulate ASF AMC OUT.jsonl [--set tracker15|kinect_v1|kinect_v2] [--rate HZ]\n"
               "            [--noise M] [--jitter S] [--dropouts PER_S] [--seed N] [--scale S] [--in-place]\n"
               "            [--tilt DEG] [--height M] [--splice ASF AMC PART]\n"
               "       puppetry-record info REC.jsonl\n"
               "       puppetry-record --replay REC.jsonl [--rate R] [--to -|udp:PORT]\n");
  return 1;
}

double number(const char* s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (!end || *end || end == s) throw std::invalid_argument(std::string(what) + " needs a number, got '" + s + "'");
  return v;
}

template <class Source>
std::size_t write(Source& src, const std::string& out, const recording::Header& h, double rate) {
  recording::Recorder rec(out, h);
  if (rate > 0) {
    TrackerNormaliser::Config c;
    c.rate = rate;
    NormalisedSource<Source> norm(src, c);
    return rec.record(norm);
  }
  return rec.record(src);
}

/// --replay: the recording's lines, paced by their "t", to stdout or UDP. Returns the exit status.
int replay(const std::string& path, double rate, const std::string& to) {
  if (!(rate >= 0) || !std::isfinite(rate)) throw std::invalid_argument("--rate must be >= 0 (0: as fast as possible)");
  int sock = -1;
  if (to.rfind("udp:", 0) == 0) {
    const double port = number(to.c_str() + 4, "--to udp:PORT");
    if (!(port >= 1 && port <= 65535) || port != std::floor(port)) throw std::invalid_argument("--to udp:PORT: PORT must be 1..65535");
    sock = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (sock < 0 || ::connect(sock, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw Error(to + ": cannot open a UDP socket to 127.0.0.1 (" + std::strerror(errno) + ")");
  } else if (to != "-") {
    throw std::invalid_argument("--to is - (stdout) or udp:PORT, not '" + to + "'");
  }
  std::signal(SIGPIPE, SIG_IGN);  // a closed pipe is an error return, handled below
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open recording");
  recording::RecordingSource check(path);  // the header (errors name file and line)
  std::string s;
  long line_no = 0, frames = 0, refused = 0;
  bool have_t0 = false;
  double t0 = 0;
  const auto start = std::chrono::steady_clock::now();
  auto clock0 = start, due = start;  // the schedule; shifted when a write blocks (no burst after it)
  double paused = 0;
  while (std::getline(in, s)) {
    ++line_no;
    if (!s.empty() && s.back() == '\r') s.pop_back();
    if (s.find_first_not_of(" \t") == std::string::npos) continue;
    if (line_no > 1) {
      double t;
      try {
        t = recording::line::frame_time(recording::line::parse_object(s));
      } catch (const recording::LineError& e) {
        throw Error(path + ":" + std::to_string(line_no) + ": " + e.what());
      }
      if (!have_t0) t0 = t, have_t0 = true;
      if (rate > 0) {
        due = clock0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>((t - t0) / rate));
        std::this_thread::sleep_until(due);
      }
      ++frames;
    }
    if (sock >= 0) {
      if (::send(sock, s.data(), s.size(), 0) < 0) {
        if (errno == ECONNREFUSED) ++refused;  // nobody listening (yet): UDP goes on
        else throw Error(to + ": send failed (" + std::strerror(errno) + ")");
      }
    } else {
      s += '\n';
      if (std::fwrite(s.data(), 1, s.size(), stdout) != s.size() || (rate > 0 && std::fflush(stdout) != 0)) {
        std::fprintf(stderr, "puppetry-record: the reader closed the stream after %ld frames\n", frames);
        return 3;
      }
    }
    const auto late = std::chrono::steady_clock::now() - due;
    if (rate > 0 && late > std::chrono::milliseconds(100)) {  // the reader was not reading: resume, do not burst
      clock0 += late;
      paused += std::chrono::duration<double>(late).count();
    }
  }
  if (sock < 0 && std::fflush(stdout) != 0) {
    std::fprintf(stderr, "puppetry-record: the reader closed the stream after %ld frames\n", frames);
    return 3;
  }
  if (sock >= 0) ::close(sock);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "puppetry-record: replayed %ld frames of %s in %.2f s (%.2f s waiting for the reader) to %s%s\n", frames,
               path.c_str(), secs, paused, to == "-" ? "stdout" : ("udp 127.0.0.1:" + to.substr(4)).c_str(),
               refused ? (" (" + std::to_string(refused) + " datagrams refused: nobody listening)").c_str() : "");
  return 0;
}

std::size_t write_frames(const datasets::DatasetFrames& d, const std::string& out, bool tracker15, double rate,
                         const std::string& what) {
  FrameSequence seq = d.sequence();
  recording::Header h;
  h.source = what + " " + d.path;
  h.rate = rate > 0 ? rate : d.rate;
  if (tracker15) {
    MappedSource<FrameSequence> m(seq);
    h.joints = m.joints();
    h.joints.name = "tracker15";
    return write(m, out, h, rate);
  }
  h.joints = d.joints;
  return write(seq, out, h, rate);
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> a(argv + 1, argv + argc);
  if (a.empty()) return usage("no command");
  try {
    const std::string cmd = a[0];
    if (cmd == "--replay" || cmd == "replay") {
      if (a.size() < 2) return usage("--replay needs a recording");
      double rate = 1.0;
      std::string to = "-";
      for (std::size_t i = 2; i < a.size(); ++i) {
        if (a[i] == "--rate" && i + 1 < a.size()) rate = number(a[++i].c_str(), "--rate");
        else if (a[i] == "--to" && i + 1 < a.size()) to = a[++i];
        else return usage("unknown option '" + a[i] + "'");
      }
      return replay(a[1], rate, to);
    }
    if (cmd == "info") {
      if (a.size() != 2) return usage("info takes one recording");
      recording::RecordingSource src(a[1]);
      TrackerFrame f;
      long n = 0;
      double t0 = 0, t1 = 0, max_dt = 0;
      while (src.next(f)) {
        if (n == 0) t0 = f.time;
        else max_dt = std::max(max_dt, f.time - t1);
        t1 = f.time;
        ++n;
      }
      const auto& h = src.header();
      std::printf("joint_set: %s (%d joints)\nrate: %g\nsource: %s\nframes: %ld\nduration: %.3f s\nlargest step: %.3f s\n",
                  h.joints.name.c_str(), h.joints.size(), h.rate, h.source.c_str(), n, n ? t1 - t0 : 0.0, max_dt);
      if (h.has_floor) std::printf("floor: %g %g %g %g\n", h.floor[0], h.floor[1], h.floor[2], h.floor[3]);
      return 0;
    }
    if (cmd == "utkinect" || cmd == "msr") {
      if (a.size() < 3) return usage(cmd + " needs FILE and OUT");
      bool tracker15 = false;
      double rate = 0;
      for (std::size_t i = 3; i < a.size(); ++i) {
        if (a[i] == "--tracker15") tracker15 = true;
        else if (a[i] == "--rate" && i + 1 < a.size()) rate = number(a[++i].c_str(), "--rate");
        else return usage("unknown option '" + a[i] + "'");
      }
      const auto d = cmd == "utkinect" ? datasets::read_utkinect(a[1]) : datasets::read_msr_action3d(a[1]);
      const std::size_t n = write_frames(d, a[2], tracker15, rate, cmd == "utkinect" ? "UTKinect-Action3D" : "MSR Action3D");
      std::printf("%s: %zu frames\n", a[2].c_str(), n);
      return 0;
    }
    if (cmd == "simulate") {
      if (a.size() < 4) return usage("simulate needs ASF, AMC and OUT");
      SimulatorOptions o;
      double tilt = 0, height = 0.8;
      std::string splice_asf, splice_amc, splice_part;
      for (std::size_t i = 4; i < a.size(); ++i) {
        const std::string& k = a[i];
        auto val = [&](const char* what) {
          if (i + 1 >= a.size()) throw std::invalid_argument(std::string(what) + " needs a value");
          return number(a[++i].c_str(), what);
        };
        if (k == "--set" && i + 1 < a.size()) {
          const std::string s = a[++i];
          if (s == "tracker15") o.joint_set = SimulatedJointSet::kTracker15;
          else if (s == "kinect_v1") o.joint_set = SimulatedJointSet::kKinectV1;
          else if (s == "kinect_v2") o.joint_set = SimulatedJointSet::kKinectV2;
          else return usage("unknown joint set '" + s + "'");
        } else if (k == "--rate") o.rate = val("--rate");
        else if (k == "--noise") o.noise = val("--noise");
        else if (k == "--jitter") o.jitter = val("--jitter");
        else if (k == "--dropouts") o.dropout_rate = val("--dropouts");
        else if (k == "--seed") o.seed = static_cast<std::uint64_t>(val("--seed"));
        else if (k == "--scale") o.scale = val("--scale");
        else if (k == "--in-place") o.in_place = true;
        else if (k == "--tilt") tilt = val("--tilt");
        else if (k == "--height") height = val("--height");
        else if (k == "--splice" && i + 3 < a.size()) {
          splice_asf = a[i + 1], splice_amc = a[i + 2], splice_part = a[i + 3];
          i += 3;
        } else return usage("unknown option '" + k + "'");
      }
      const auto asf_a = asf::read_asf(a[1]);
      const Clip clip = asf::read_amc(asf_a, a[2]);
      Clip clip_b;
      if (!splice_asf.empty()) {
        const auto asf_b = asf::read_asf(splice_asf);
        clip_b = asf::read_amc(asf_b, splice_amc);
        o.splice_clip = &clip_b;
        o.splice_part = body_part_from_name(splice_part);
        if (o.splice_part < 0) return usage("unknown body part '" + splice_part + "' (head, left_arm, right_arm, left_leg, right_leg)");
        o.duration = clip.duration();
      }
      if (tilt != 0) o.sensor = sensor_pose(height, tilt);
      PerformerSimulator sim(clip, o);
      recording::Header h;
      h.joints = sim.joints();
      h.rate = o.rate;
      h.source = "puppetry PerformerSimulator " + a[2] + (splice_asf.empty() ? "" : " + " + splice_part + " of " + splice_amc);
      if (tilt != 0) {
        h.has_floor = true;
        h.floor = sim.floor_plane();
      }
      recording::Recorder rec(a[3], h);
      const std::size_t n = rec.record(sim);
      std::printf("%s: %zu frames\n", a[3].c_str(), n);
      return 0;
    }
    return usage("unknown command '" + cmd + "'");
  } catch (const puppetry::Error& e) {
    std::fprintf(stderr, "puppetry-record: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    return usage(e.what());
  }
}
