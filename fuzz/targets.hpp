// puppetry fuzzing — one entry point per parser (issue 7, reliability). Each run_<target>()
// feeds one input to a parser and checks what the parser promises about its result. It returns
// normally on success or on a puppetry::Error (the documented way to reject bad input); any other
// exception escapes and any broken promise calls std::abort(), so libFuzzer (fuzz/fuzz_*.cpp) and
// the regression test (tests/reliability/test_fuzz_regressions.cpp) both see it as a finding.
//
// Parsers that take only a path (the dataset readers, the clip index) get the input through a
// per-process scratch file; the clip index also gets a scratch folder holding the files its rows
// may name (a/01_01.amc, a/01.asf, b/x.amc, b/b.asf) so rows can pass the existence checks.
#pragma once

#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>
#include <adapters/bvh/bvh.hpp>
#include <adapters/datasets/datasets.hpp>
#if __has_include(<nlohmann/json.hpp>)
#include <adapters/k4abt/k4abt.hpp>
#include <adapters/mediapipe/mediapipe.hpp>
#include <adapters/recording/recording.hpp>
#include <adapters/stream/stream.hpp>
#include <puppetry/io/labels_json.hpp>
#define PUPPETRY_FUZZ_HAVE_JSON 1
#endif

#include <puppetry/core/clip.hpp>
#include <puppetry/core/skeleton.hpp>

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

namespace puppetry_fuzz {

/// A broken promise: print it and abort (libFuzzer saves the input as a crash).
[[noreturn]] inline void violated(const char* target, const std::string& what) {
  std::fprintf(stderr, "puppetry_fuzz %s: %s\n", target, what.c_str());
  std::abort();
}

inline std::string_view view(const std::uint8_t* data, std::size_t size) {
  return std::string_view(reinterpret_cast<const char*>(data), size);
}

/// A per-process scratch folder (removed at exit by the OS's tmp cleaning; small).
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path base = fs::exists("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path d = base / ("puppetry-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d / "a", ec);
    fs::create_directories(d / "b", ec);
    for (const char* f : {"a/01_01.amc", "a/01.asf", "b/x.amc", "b/b.asf"}) std::ofstream(d / f) << "";
    return d;
  }();
  return dir;
}

inline std::string write_scratch(const char* name, std::string_view bytes) {
  const std::string p = (scratch_dir() / name).string();
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) violated("scratch", "cannot write " + p);
  return p;
}

/// Checks a parsed clip: valid skeleton, unit finite rotations, finite roots.
inline void check_clip(const char* target, const puppetry::Clip& c) {
  try {
    c.validate();
  } catch (const puppetry::Error& e) {
    violated(target, std::string("parser returned an invalid clip: ") + e.what());
  }
}

/// The fixed small ASF the AMC target parses against (root with 6 dofs, a chain with 1 and 2
/// rotation dofs, a bone without dofs, one with a length dof and translations).
inline const char* kFuzzAsf = R"(:version 1.10
:name fuzz
:units
  mass 1.0
  length 0.45
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name a
     direction 0 1 0
     length 10
     axis 0 0 90  XYZ
    dof rx
    limits (-180.0 180.0)
  end
  begin
     id 2
     name b
     direction 1 0 0
     length 5
     axis 10 20 30 ZYX
    dof rz rx
    limits (-10.0 10.0)
           (-20.0 20.0)
  end
  begin
     id 3
     name c
     direction 0 0 1
     length 2
     axis 0 0 0 XYZ
  end
  begin
     id 4
     name d
     direction 0 -1 0
     length 3
     axis 0 0 0 XYZ
    dof tx ty tz l ry
    limits (-inf inf)
           (-inf inf)
           (-inf inf)
           (-inf inf)
           (-180 180)
  end
:hierarchy
  begin
    root a c
    a b
    c d
  end
)";

inline const puppetry::asf::Asf& fuzz_asf() {
  static const puppetry::asf::Asf asf = puppetry::asf::parse_asf_text(kFuzzAsf, "fuzz.asf");
  return asf;
}

inline void run_asf(const std::uint8_t* data, std::size_t size) {
  try {
    const puppetry::asf::Asf a = puppetry::asf::parse_asf_text(view(data, size), "fuzz.asf");
    try {
      a.skeleton.validate();
    } catch (const puppetry::Error& e) {
      violated("asf", std::string("parser returned an invalid skeleton: ") + e.what());
    }
    if (a.bones.size() != static_cast<std::size_t>(a.skeleton.size()) ||
        a.axis_rotation.size() != a.bones.size())
      violated("asf", "bones / axis_rotation / skeleton sizes differ");
    if (!(a.metres_per_unit > 0) || !std::isfinite(a.metres_per_unit)) violated("asf", "metres_per_unit not finite");
    // An ASF that parses must give a clip from a frame of zeros.
    puppetry::Pose p(a.skeleton.size());
    std::vector<double> v(static_cast<std::size_t>(a.channel_count), 0.0);
    puppetry::asf::pose_from_values(a, v.data(), a.units.degrees, p);
    if (!p.valid()) violated("asf", "zero AMC frame gives an invalid pose");
  } catch (const puppetry::Error&) {
  }
}

inline void run_amc(const std::uint8_t* data, std::size_t size) {
  const puppetry::asf::Asf& asf = fuzz_asf();
  try {
    const puppetry::asf::AmcMotion m = puppetry::asf::parse_amc_values(asf, view(data, size), "fuzz.amc");
    const puppetry::Clip c = puppetry::asf::to_clip(asf, m, 120.0, "fuzz");
    check_clip("amc", c);
  } catch (const puppetry::Error&) {
  }
}

inline void run_bvh(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the unit option (fixed cm, metres, or guessed) so all paths run.
  puppetry::bvh::ReadOptions opt;
  if (size > 0) {
    const int k = data[0] % 3;
    opt.scale = k == 0 ? 0.01 : (k == 1 ? 1.0 : 0.0);
  }
  try {
    const puppetry::bvh::BvhFile f = puppetry::bvh::parse_bvh_text(view(data, size), "fuzz.bvh", opt);
    check_clip("bvh", f.clip);
    if (f.channels.size() != static_cast<std::size_t>(f.clip.skeleton.size()))
      violated("bvh", "channels per joint do not match the skeleton");
  } catch (const puppetry::Error&) {
  }
}

#ifdef PUPPETRY_FUZZ_HAVE_JSON
inline void run_labels_json(const std::uint8_t* data, std::size_t size) {
  // Both entry points: the file reader (JSON syntax errors) and labels_from_json.
  const std::string p = write_scratch("labels.json", view(data, size));
  try {
    const puppetry::MotionLabels l = puppetry::read_labels_json(p);
    // What parses must round-trip.
    const puppetry::MotionLabels back = puppetry::labels_from_json(puppetry::labels_to_json(l), "roundtrip");
    if (back.motions.size() != l.motions.size()) violated("labels_json", "round trip changed the motion count");
  } catch (const puppetry::Error&) {
  }
}

inline void run_recording(const std::uint8_t* data, std::size_t size) {
  // First byte: backwards policy (error / drop), so both paths run.
  puppetry::recording::PlaybackOptions opt;
  if (size > 0 && (data[0] & 1)) opt.backwards = puppetry::recording::Backwards::kDrop;
  std::istringstream in{std::string(view(data, size))};
  try {
    puppetry::recording::RecordingSource src(in, "fuzz.jsonl", opt);
    puppetry::TrackerFrame f;
    double last = -INFINITY;
    int frames = 0;
    while (src.next(f) && frames < 100000) {
      ++frames;
      if (f.joint_count != src.joints().size()) violated("recording", "joint_count differs from the header");
      if (!std::isfinite(f.time) || f.time < last) violated("recording", "time not finite or decreasing");
      last = f.time;
      for (int j = 0; j < f.joint_count; ++j)
        if (!(f.confidence[j] >= 0.0f && f.confidence[j] <= 1.0f)) violated("recording", "confidence outside [0,1]");
    }
  } catch (const puppetry::Error&) {
  }
}

/// 15-joint tracker frames: the joint count, finite times never decreasing, finite positions,
/// confidences in [0, 1] (what the readers of tracker files promise).
inline void check_tracker_frames(const char* target, const std::vector<puppetry::TrackerFrame>& frames) {
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    if (f.joint_count != puppetry::kTrackerJointCount) violated(target, "joint_count is not 15");
    if (!std::isfinite(f.time)) violated(target, "non-finite time");
    if (k > 0 && f.time < frames[k - 1].time) violated(target, "time decreases");
    for (int j = 0; j < f.joint_count; ++j) {
      if (!f.position[j].allFinite()) violated(target, "non-finite position");
      if (!(f.confidence[j] >= 0.0f && f.confidence[j] <= 1.0f)) violated(target, "confidence outside [0,1]");
    }
  }
}

inline void run_mediapipe(const std::uint8_t* data, std::size_t size) {
  // First byte: the anchor option and an explicit rate, so all paths run.
  puppetry::mediapipe::MediaPipeOptions opt;
  if (size > 0) {
    opt.anchor = static_cast<puppetry::mediapipe::Anchor>(data[0] % 3);
    if (data[0] & 4) opt.rate = 5.0;
  }
  try {
    const puppetry::mediapipe::Take t = puppetry::mediapipe::parse_mediapipe_text(std::string(view(data, size)), "fuzz.json", opt);
    if (t.landmarks.size() != t.frames.size() || t.bodies.size() != t.frames.size() || t.confidence.size() != t.frames.size())
      violated("mediapipe", "landmarks, confidence, bodies and frames differ in size");
    if (!(t.rate > 0) || !std::isfinite(t.rate)) violated("mediapipe", "rate not positive");
    check_tracker_frames("mediapipe", t.frames);
    for (const auto& lm : t.landmarks)
      for (const auto& p : lm)
        if (!p.allFinite()) violated("mediapipe", "non-finite landmark");
  } catch (const puppetry::Error&) {
  }
}

inline void run_k4abt(const std::uint8_t* data, std::size_t size) {
  try {
    const puppetry::k4abt::Take t = puppetry::k4abt::parse_k4abt_text(std::string(view(data, size)), "fuzz.json");
    if (t.raw.size() != t.frames.size() || t.bodies.size() != t.frames.size() || t.orientations.size() != t.frames.size())
      violated("k4abt", "raw, orientations, bodies and frames differ in size");
    if (!(t.rate > 0) || !std::isfinite(t.rate)) violated("k4abt", "rate not positive");
    check_tracker_frames("k4abt", t.frames);
    for (std::size_t k = 0; k < t.raw.size(); ++k) {
      if (t.raw[k].joint_count != puppetry::kK4abtJointCount) violated("k4abt", "raw joint_count is not 32");
      for (const auto& q : t.orientations[k])
        if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-6) violated("k4abt", "orientation not a unit quaternion");
    }
  } catch (const puppetry::Error&) {
  }
}

inline void run_stream(const std::uint8_t* data, std::size_t size) {
  // First byte: chunk size (1..64 bytes, or whole) and line cap (64 B or 64 KiB), datagram mode.
  const unsigned mode = size > 0 ? data[0] : 0;
  if (size > 0) ++data, --size;
  puppetry::stream::StreamOptions opt;
  opt.max_line = (mode & 0x40) ? 64 : (1u << 16);
  opt.restart_after = 3;
  opt.message = [](const std::string&) {};
  const bool datagrams = (mode & 0x80) != 0;
  const std::size_t chunk = (mode & 0x3f) ? (mode & 0x3f) : size + 1;
  puppetry::stream::RecordingLineDecoder dec;
  double last = -INFINITY;
  long frames = 0;
  auto sink = [&](const puppetry::stream::StreamFrame& s) {
    const puppetry::TrackerFrame& f = s.frame;
    ++frames;
    if (f.joint_count != dec.joints().size()) violated("stream", "joint_count differs from the joint set");
    if (!std::isfinite(f.time) || f.time < last) violated("stream", "time not finite or decreasing");
    if (f.time - last > opt.max_jump + 1.0 + 1e-9 && frames > 1) violated("stream", "time jumps beyond max_jump");
    last = f.time;
    for (int j = 0; j < f.joint_count; ++j) {
      if (!f.position[j].allFinite()) violated("stream", "non-finite position");
      if (!(f.confidence[j] >= 0.0f && f.confidence[j] <= 1.0f)) violated("stream", "confidence outside [0,1]");
    }
    if (s.extras.has_q)
      for (int j = 0; j < f.joint_count; ++j)
        if (!(std::fabs(s.extras.q[j].norm() - 1.0) < 1e-6)) violated("stream", "orientation not a unit quaternion");
  };
  puppetry::stream::StreamParser<puppetry::stream::RecordingLineDecoder> p(dec, opt, sink, "fuzz");
  for (std::size_t at = 0; at < size; at += chunk) {
    const std::size_t n = std::min(chunk, size - at);
    p.feed(reinterpret_cast<const char*>(data) + at, n);
    if (datagrams) p.end_of_datagram();
  }
  p.finish();
  const auto& st = p.stats();
  if (st.frames != frames) violated("stream", "frame count differs from the frames delivered");
  if (st.frames + st.rejected() + st.headers > st.lines) violated("stream", "more outcomes than lines");
}
#endif

inline void check_dataset(const char* target, const puppetry::datasets::DatasetFrames& d) {
  if (d.frames.size() != d.frame_ids.size()) violated(target, "frames and frame_ids differ in size");
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    const auto& f = d.frames[k];
    if (f.joint_count != d.joints.size()) violated(target, "joint_count differs from the joint set");
    if (!std::isfinite(f.time)) violated(target, "non-finite time");
    if (k > 0 && f.time < d.frames[k - 1].time) violated(target, "time decreases");
    for (int j = 0; j < f.joint_count; ++j)
      if (!f.position[j].allFinite()) violated(target, "non-finite position");
  }
}

inline void run_utkinect(const std::uint8_t* data, std::size_t size) {
  const std::string p = write_scratch("joints_s01_e01.txt", view(data, size));
  puppetry::datasets::UtkinectOptions opt;
  if (size > 0) opt.duplicates = static_cast<puppetry::datasets::UtkinectOptions::Duplicates>(data[0] % 3);
  try {
    check_dataset("utkinect", puppetry::datasets::read_utkinect(p, opt));
  } catch (const puppetry::Error&) {
  }
}

inline void run_msr_action3d(const std::uint8_t* data, std::size_t size) {
  const std::string p = write_scratch("a01_s01_e01_skeleton3D.txt", view(data, size));
  try {
    check_dataset("msr_action3d", puppetry::datasets::read_msr_action3d(p));
  } catch (const puppetry::Error&) {
  }
}

inline void run_mimicry(const std::uint8_t* data, std::size_t size) {
  const std::string p = write_scratch("MIMICRY.tsv", view(data, size));
  try {
    const auto rows = puppetry::datasets::read_mimicry(p);
    for (const auto& r : rows) {
      if (r.first > r.last) violated("mimicry", "row with first > last accepted");
      if (r.format != "utkinect" && r.format != "msr-action3d") violated("mimicry", "unknown format accepted");
    }
  } catch (const puppetry::Error&) {
  }
}

inline void run_clip_index(const std::uint8_t* data, std::size_t size) {
  const std::string p = write_scratch("INDEX.tsv", view(data, size));
  try {
    const auto rows = puppetry::asf::read_clip_index(p);
    for (const auto& r : rows) {
      if (r.frames < 1 || !(r.fps > 0)) violated("clip_index", "row with bad frames or fps accepted");
      for (const auto& s : r.segments)
        if (s.first < 1 || s.last < s.first || s.last > r.frames) violated("clip_index", "segment out of range accepted");
    }
  } catch (const puppetry::Error&) {
  }
}

}  // namespace puppetry_fuzz
