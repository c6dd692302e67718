// puppetry-record: writes puppetry recordings (adapters/recording/recording.hpp) from the real
// Kinect datasets or from the performer simulator, and summarises recordings.
//
//   puppetry-record utkinect FILE OUT.jsonl [--tracker15] [--rate HZ]
//   puppetry-record msr FILE OUT.jsonl [--tracker15] [--rate HZ]
//   puppetry-record simulate ASF AMC OUT.jsonl [--set tracker15|kinect_v1|kinect_v2] [--rate HZ]
//        [--noise M] [--jitter S] [--dropouts PER_S] [--seed N] [--scale S] [--in-place]
//        [--tilt DEG] [--height M] [--splice ASF AMC PART]
//   puppetry-record info REC.jsonl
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

#include <cstdio>
#include <cstdlib>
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
               "       puppetry-record info REC.jsonl\n");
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
