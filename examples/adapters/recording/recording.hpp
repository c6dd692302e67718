// puppetry — the performer recording format (version 1): line-oriented JSON of tracker frames, so
// a performance can be captured once (from any tracker) and replayed as a skeleton source (paper
// Sect. 6.1: the Kinect input; DESIGN.md "Real trackers": performer-space examples).
//
// Format (UTF-8 text, one JSON object per line, '\n' or "\r\n" line ends):
//
//   line 1, the header:
//     {"format":"puppetry-recording","version":1,"joint_set":"tracker15",
//      "joints":["head","neck",...],"parents":[1,8,...],"rate":30.0,"source":"...",
//      "floor":[a,b,c,d]}
//       format     must be "puppetry-recording"; version must be 1 (other versions are refused);
//       joint_set  name of the joint set ("tracker15", "kinect_v1", "kinect_v2", "msr_action3d",
//                  or your own: then give a JointMap when mapping onto the tracker joints);
//       joints     joint names (1..32), parents: one int per joint (-1 for a root, else an
//                  index into joints); rate: nominal frames per second (> 0);
//       source     free text (device, dataset, program); optional, default "";
//       floor      optional plane a*x + b*y + c*z + d = 0 in the frames' coordinates (metres),
//                  (a,b,c) pointing up, for tilt correction (tracker_normaliser.hpp).
//     Unknown header keys are ignored (forward compatible within version 1).
//   every further line, one frame:
//     {"t":0.0333,"p":[[x,y,z],...],"c":[1.0,...],"q":[[w,x,y,z],...],"body":1}
//       t     seconds (number, required); never decreasing: equal times are allowed (several
//             bodies at one instant, duplicated samples); a t below the previous one is an
//             error by default (RecordingSource::Options::backwards = kDrop skips such lines);
//       p     one [x,y,z] per joint in metres (required); null for a coordinate that is not a
//             finite number (read back as NaN; its joint must have confidence 0);
//       c     one confidence in [0,1] per joint (optional, default all 1); 0 = not tracked;
//       q     one unit quaternion [w,x,y,z] per joint, world orientation (optional);
//       body  integer id of the tracked body (optional, default 0).
//     Empty lines are skipped.
//   Coordinates: puppetry's world convention (+Y up, right-handed; a performer facing the
//   sensor faces +Z and their left is +X), or the sensor's frame with +Y roughly up and a
//   "floor" plane given so the reader can level it.
//
// Numbers are written with std::to_chars' shortest round-trip form (doubles as doubles,
// confidences as floats), so write -> read gives bit-identical frames. Errors throw
// puppetry::Error "<file>:<line>: <what>".
#pragma once

#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/input/skeleton_source.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace puppetry {
namespace recording {

inline constexpr const char* kFormatName = "puppetry-recording";
inline constexpr int kVersion = 1;

/// The header line.
struct Header {
  JointSet joints = tracker_joint_set();  ///< joints.name is written as "joint_set"
  double rate = 30.0;
  std::string source;
  bool has_floor = false;
  Eigen::Vector4d floor = Eigen::Vector4d(0, 1, 0, 0);  ///< a, b, c, d
};

namespace detail {
// Shortest round-trip text; integral values get ".0" so every number reads as a real ("30.0").
inline void append_number(std::string& s, const char* b, const char* e) {
  s.append(b, e);
  for (const char* p = b; p < e; ++p)
    if (*p == '.' || *p == 'e' || *p == 'E') return;
  s += ".0";
}
inline void put(std::string& s, double v) {
  if (!std::isfinite(v)) {
    s += "null";
    return;
  }
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  append_number(s, buf, r.ptr);
}
inline void put(std::string& s, float v) {
  if (!std::isfinite(v)) {
    s += "null";
    return;
  }
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  append_number(s, buf, r.ptr);
}
inline void put_string(std::string& s, const std::string& v) { s += nlohmann::json(v).dump(); }
}  // namespace detail

/// The header as its JSON line (no newline).
inline std::string header_line(const Header& h) {
  nlohmann::json j;
  j["joints"] = h.joints.joints;
  j["parents"] = h.joints.parents;
  // Keep the documented key order (nlohmann sorts keys; write by hand instead).
  std::string s = "{\"format\":\"puppetry-recording\",\"version\":1,\"joint_set\":";
  detail::put_string(s, h.joints.name);
  s += ",\"joints\":" + j["joints"].dump() + ",\"parents\":" + j["parents"].dump() + ",\"rate\":";
  detail::put(s, h.rate);
  s += ",\"source\":";
  detail::put_string(s, h.source);
  if (h.has_floor) {
    s += ",\"floor\":[";
    for (int k = 0; k < 4; ++k) {
      if (k) s += ',';
      detail::put(s, h.floor[k]);
    }
    s += ']';
  }
  s += '}';
  return s;
}

/// Appends one frame line (no newline) to `s`. `q` (joint_count orientations) and `body` (< 0:
/// omitted) are optional.
inline void frame_line(std::string& s, const TrackerFrame& f, const Eigen::Quaterniond* q = nullptr, int body = -1) {
  s += "{\"t\":";
  detail::put(s, f.time);
  s += ",\"p\":[";
  for (int j = 0; j < f.joint_count; ++j) {
    if (j) s += ',';
    s += '[';
    detail::put(s, f.position[j].x());
    s += ',';
    detail::put(s, f.position[j].y());
    s += ',';
    detail::put(s, f.position[j].z());
    s += ']';
  }
  s += "],\"c\":[";
  for (int j = 0; j < f.joint_count; ++j) {
    if (j) s += ',';
    detail::put(s, f.confidence[j]);
  }
  s += ']';
  if (q) {
    s += ",\"q\":[";
    for (int j = 0; j < f.joint_count; ++j) {
      if (j) s += ',';
      s += '[';
      detail::put(s, q[j].w());
      s += ',';
      detail::put(s, q[j].x());
      s += ',';
      detail::put(s, q[j].y());
      s += ',';
      detail::put(s, q[j].z());
      s += ']';
    }
    s += ']';
  }
  if (body >= 0) s += ",\"body\":" + std::to_string(body);
  s += '}';
}

/// Writes a recording: the header at construction, then one line per write(). Not for the
/// per-frame hot loop of a game (it formats text), but it reuses one line buffer.
class Recorder {
 public:
  /// Writes to a file (truncated). Throws puppetry::Error naming the file when it cannot open.
  Recorder(const std::string& path, Header header)
      : file_(std::make_unique<std::ofstream>(path, std::ios::binary)), out_(file_.get()), path_(path),
        header_(std::move(header)) {
    if (!*file_) throw Error(path + ": cannot open for writing");
    start();
  }
  /// Writes to a stream the caller keeps alive.
  Recorder(std::ostream& out, Header header, std::string name = "<stream>")
      : out_(&out), path_(std::move(name)), header_(std::move(header)) {
    start();
  }

  /// One frame; f.joint_count must equal the header's joint count.
  void write(const TrackerFrame& f, const Eigen::Quaterniond* orientations = nullptr, int body = -1) {
    if (f.joint_count != header_.joints.size())
      throw Error(path_ + ": frame " + std::to_string(frames_ + 1) + " has " + std::to_string(f.joint_count) +
                  " joints, the header " + std::to_string(header_.joints.size()));
    line_.clear();
    frame_line(line_, f, orientations, body);
    line_ += '\n';
    out_->write(line_.data(), static_cast<std::streamsize>(line_.size()));
    if (!*out_) throw Error(path_ + ": write failed");
    ++frames_;
  }

  /// Drains a skeleton source (orientations and body ids when it has them); returns frames written.
  template <class Source>
  std::size_t record(Source& source, std::size_t max_frames = std::numeric_limits<std::size_t>::max()) {
    TrackerFrame f;
    std::size_t n = 0;
    while (n < max_frames && source.next(f)) {
      write(f, source_orientations(source), puppetry::detail::has_body<Source>::value ? source_body(source) : -1);
      ++n;
    }
    return n;
  }

  void flush() { out_->flush(); }
  std::size_t frames() const { return frames_; }
  const Header& header() const { return header_; }

 private:
  void start() {
    const JointSet& js = header_.joints;
    if (js.size() < 1 || js.size() > TrackerFrame::kMaxJoints)
      throw Error(path_ + ": a recording holds 1..32 joints, not " + std::to_string(js.size()));
    if (static_cast<int>(js.parents.size()) != js.size())
      throw Error(path_ + ": joint set '" + js.name + "' has " + std::to_string(js.parents.size()) +
                  " parents for " + std::to_string(js.size()) + " joints");
    if (!(header_.rate > 0) || !std::isfinite(header_.rate)) throw Error(path_ + ": rate must be a positive number");
    line_ = header_line(header_);
    line_ += '\n';
    out_->write(line_.data(), static_cast<std::streamsize>(line_.size()));
    if (!*out_) throw Error(path_ + ": write failed");
  }

  std::unique_ptr<std::ofstream> file_;
  std::ostream* out_;
  std::string path_;
  Header header_;
  std::string line_;
  std::size_t frames_ = 0;
};

/// A line the per-line parsers below reject. The message says what is wrong, not where:
/// RecordingSource prefixes "<file>:<line>: ", the live stream (adapters/stream) "line N: ".
struct LineError : Error {
  using Error::Error;
};

/// What a frame line carries besides its TrackerFrame.
struct FrameExtras {
  std::array<Eigen::Quaterniond, TrackerFrame::kMaxJoints> q;  ///< valid when has_q
  bool has_q = false;
  int body = 0;
};

// Per-line parsers, shared by RecordingSource and the live stream (adapters/stream/stream.hpp).
// Each throws LineError; they keep no state between lines.
namespace line {

/// One line as a JSON object.
inline nlohmann::json parse_object(const std::string& s) {
  try {
    nlohmann::json j = nlohmann::json::parse(s);
    if (!j.is_object()) throw LineError("not a JSON object");
    return j;
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for number overflow
    throw LineError(std::string("bad JSON: ") + e.what());
  }
}

inline bool number_or_null(const nlohmann::json& v) { return v.is_number() || v.is_null(); }
inline double as_double(const nlohmann::json& v) {
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

/// True when the object is a header line (it has a "format" key).
inline bool is_header(const nlohmann::json& j) { return j.contains("format"); }

/// The header (the first line of a recording).
inline Header header(const nlohmann::json& h) {
  Header out;
  if (!h.contains("format") || h["format"] != kFormatName)
    throw LineError("not a puppetry recording (header \"format\" must be \"puppetry-recording\")");
  if (!h.contains("version") || !h["version"].is_number_integer()) throw LineError("header has no integer \"version\"");
  if (h["version"].get<long long>() != kVersion)
    throw LineError("unsupported version " + h["version"].dump() + " (this reader knows version 1)");
  if (!h.contains("joints") || !h["joints"].is_array()) throw LineError("header has no \"joints\" array");
  const auto& jn = h["joints"];
  if (jn.empty() || jn.size() > static_cast<std::size_t>(TrackerFrame::kMaxJoints))
    throw LineError("header has " + std::to_string(jn.size()) + " joints (1..32 allowed)");
  out.joints = JointSet{};
  out.joints.name = h.contains("joint_set") && h["joint_set"].is_string() ? h["joint_set"].get<std::string>() : "";
  if (out.joints.name.empty()) throw LineError("header has no \"joint_set\" name");
  for (const auto& n : jn) {
    if (!n.is_string()) throw LineError("header \"joints\" must hold strings");
    out.joints.joints.push_back(n.get<std::string>());
  }
  const int n = out.joints.size();
  if (h.contains("parents")) {
    const auto& p = h["parents"];
    if (!p.is_array() || static_cast<int>(p.size()) != n)
      throw LineError("header \"parents\" must hold one integer per joint (" + std::to_string(n) + ")");
    for (const auto& v : p) {
      if (!v.is_number_integer()) throw LineError("header \"parents\" must hold integers");
      const long long pj = v.is_number_unsigned() && v.get<unsigned long long>() > 1000000ull ? 1000000ll : v.get<long long>();
      if (pj < -1 || pj >= n) throw LineError("header parent index " + v.dump() + " is out of range");
      out.joints.parents.push_back(static_cast<int>(pj));
    }
  } else {
    out.joints.parents.assign(static_cast<std::size_t>(n), -1);
  }
  if (!h.contains("rate") || !h["rate"].is_number() || !(h["rate"].get<double>() > 0) ||
      !std::isfinite(h["rate"].get<double>()))
    throw LineError("header \"rate\" must be a positive number");
  out.rate = h["rate"].get<double>();
  out.source = h.contains("source") && h["source"].is_string() ? h["source"].get<std::string>() : "";
  out.has_floor = false;
  if (h.contains("floor")) {
    const auto& fl = h["floor"];
    if (!fl.is_array() || fl.size() != 4) throw LineError("header \"floor\" must be [a,b,c,d]");
    for (int k = 0; k < 4; ++k) {
      if (!fl[k].is_number()) throw LineError("header \"floor\" must hold numbers");
      out.floor[k] = fl[k].get<double>();
    }
    out.has_floor = true;
  }
  return out;
}

/// A frame line's "t" (finite seconds).
inline double frame_time(const nlohmann::json& j) {
  if (!j.contains("t")) throw LineError("frame has no \"t\"");
  if (!j["t"].is_number()) throw LineError("frame \"t\" is not a number");
  const double t = j["t"].get<double>();
  if (!std::isfinite(t)) throw LineError("frame \"t\" is not finite");
  return t;
}

/// The rest of a frame line ("p", "c", "q", "body") over `joints`; f.time = t. On a throw, f and
/// x may be partly written.
inline void frame(const nlohmann::json& j, double t, const JointSet& joints, TrackerFrame& f, FrameExtras& x) {
  const int n = joints.size();
  if (!j.contains("p") || !j["p"].is_array()) throw LineError("frame has no \"p\" array");
  const auto& p = j["p"];
  if (static_cast<int>(p.size()) != n)
    throw LineError("wrong joint count: " + std::to_string(p.size()) + " positions for " + std::to_string(n) + " joints");
  f.time = t;
  f.joint_count = n;
  for (int k = 0; k < n; ++k) {
    const auto& v = p[k];
    if (!v.is_array() || v.size() != 3 || !number_or_null(v[0]) || !number_or_null(v[1]) || !number_or_null(v[2]))
      throw LineError("position of joint " + std::to_string(k) + " ('" + joints.joints[k] + "') is not [x,y,z] of numbers");
    f.position[k] = Eigen::Vector3d(as_double(v[0]), as_double(v[1]), as_double(v[2]));
  }
  if (j.contains("c")) {
    const auto& c = j["c"];
    if (!c.is_array() || static_cast<int>(c.size()) != n)
      throw LineError("wrong joint count: " + std::to_string(c.is_array() ? c.size() : 0) + " confidences for " +
                      std::to_string(n) + " joints");
    for (int k = 0; k < n; ++k) {
      if (!c[k].is_number()) throw LineError("confidence of joint " + std::to_string(k) + " is not a number");
      const double cv = c[k].get<double>();
      if (!(cv >= 0.0 && cv <= 1.0)) throw LineError("confidence of joint " + std::to_string(k) + " is outside [0,1]");
      f.confidence[k] = static_cast<float>(cv);
    }
  } else {
    for (int k = 0; k < n; ++k) f.confidence[k] = 1.0f;
  }
  for (int k = n; k < TrackerFrame::kMaxJoints; ++k) {
    f.position[k] = Eigen::Vector3d::Zero();
    f.confidence[k] = 0.0f;
  }
  x.has_q = false;
  if (j.contains("q")) {
    const auto& q = j["q"];
    if (!q.is_array() || static_cast<int>(q.size()) != n)
      throw LineError("wrong joint count: \"q\" must hold one [w,x,y,z] per joint (" + std::to_string(n) + ")");
    for (int k = 0; k < n; ++k) {
      const auto& v = q[k];
      if (!v.is_array() || v.size() != 4 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number() ||
          !v[3].is_number())
        throw LineError("orientation of joint " + std::to_string(k) + " is not [w,x,y,z] of numbers");
      x.q[k] = Eigen::Quaterniond(v[0].get<double>(), v[1].get<double>(), v[2].get<double>(), v[3].get<double>());
    }
    x.has_q = true;
  }
  x.body = 0;
  if (j.contains("body")) {
    const auto& b = j["body"];
    if (!b.is_number_integer() || (b.is_number_unsigned() && b.get<unsigned long long>() > 2147483647ull) ||
        (!b.is_number_unsigned() && (b.get<long long>() < -2147483647ll || b.get<long long>() > 2147483647ll)))
      throw LineError("frame \"body\" is not a 32-bit integer");
    x.body = static_cast<int>(b.get<long long>());
  }
}

}  // namespace line

/// What RecordingSource does with a frame whose t is below the previous frame's.
enum class Backwards { kError, kDrop };
struct PlaybackOptions {
  Backwards backwards = Backwards::kError;
};

/// Plays a recording back as a skeleton source, reading one line per next() (it parses JSON,
/// so it allocates; put a TrackerResampler behind it for the runtime loop).
class RecordingSource {
 public:
  using Backwards = recording::Backwards;
  using Options = PlaybackOptions;

  explicit RecordingSource(const std::string& path, Options options = {})
      : file_(std::make_unique<std::ifstream>(path, std::ios::binary)), in_(file_.get()), path_(path), opt_(options) {
    if (!*file_) throw Error(path + ": cannot open recording");
    read_header();
  }
  RecordingSource(std::istream& in, std::string name, Options options = {})
      : in_(&in), path_(std::move(name)), opt_(options) {
    read_header();
  }

  const Header& header() const { return header_; }
  const JointSet& joints() const { return header_.joints; }
  double nominal_rate() const { return header_.rate; }
  /// Orientations of the last frame, or nullptr when its line had no "q".
  const Eigen::Quaterniond* orientations() const { return x_.has_q ? x_.q.data() : nullptr; }
  int body() const { return x_.body; }
  /// 1-based line number of the last frame read.
  int line() const { return line_no_; }
  /// Frames skipped because their time went backwards (Backwards::kDrop).
  int dropped() const { return dropped_; }

  bool next(TrackerFrame& f) {
    std::string s;
    while (std::getline(*in_, s)) {
      ++line_no_;
      if (!s.empty() && s.back() == '\r') s.pop_back();
      if (s.find_first_not_of(" \t") == std::string::npos) continue;
      if (parse_frame(s, f)) return true;
    }
    return false;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path_ + ":" + std::to_string(line_no_) + ": " + what);
  }

  void read_header() {
    std::string s;
    if (!std::getline(*in_, s)) {
      line_no_ = 1;
      fail("empty file, expected the puppetry-recording header");
    }
    line_no_ = 1;
    if (!s.empty() && s.back() == '\r') s.pop_back();
    try {
      header_ = line::header(line::parse_object(s));
    } catch (const LineError& e) {
      fail(e.what());
    }
  }

  bool parse_frame(const std::string& s, TrackerFrame& f) {
    try {
      const nlohmann::json j = line::parse_object(s);
      const double t = line::frame_time(j);
      if (have_time_ && t < last_time_) {
        if (opt_.backwards == Backwards::kDrop) {
          ++dropped_;
          return false;
        }
        fail("time goes backwards (t=" + j["t"].dump() + " after " + nlohmann::json(last_time_).dump() + ")");
      }
      line::frame(j, t, header_.joints, f, x_);
      last_time_ = t;
      have_time_ = true;
      return true;
    } catch (const LineError& e) {
      fail(e.what());
    }
  }

  std::unique_ptr<std::ifstream> file_;
  std::istream* in_;
  std::string path_;
  Options opt_;
  Header header_;
  int line_no_ = 0;
  int dropped_ = 0;
  bool have_time_ = false;
  double last_time_ = 0.0;
  FrameExtras x_;
};

/// A whole recording in memory (offline use).
struct Recording {
  Header header;
  std::vector<TrackerFrame> frames;
  std::vector<int> bodies;  ///< one per frame
  /// As a skeleton source.
  FrameSequence sequence() const { return FrameSequence(header.joints, header.rate, frames, bodies); }
};

/// Reads a whole recording (errors as RecordingSource).
inline Recording read_recording(const std::string& path, RecordingSource::Options options = {}) {
  RecordingSource src(path, options);
  Recording r;
  r.header = src.header();
  TrackerFrame f;
  while (src.next(f)) {
    r.frames.push_back(f);
    r.bodies.push_back(src.body());
  }
  return r;
}

/// Writes frames as a recording file.
inline void write_recording(const std::string& path, const Header& header, const std::vector<TrackerFrame>& frames) {
  Recorder rec(path, header);
  for (const auto& f : frames) rec.write(f);
  rec.flush();
}

}  // namespace recording
}  // namespace puppetry
