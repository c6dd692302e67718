// puppetry — MediaPipe Pose (BlazePose, 33 world landmarks) reader and writer: a webcam tracker as
// a skeleton source (paper Sect. 6.1: the tracker's skeleton in; MediaPipe Pose Landmarker
// "world landmarks"; DESIGN.md "Real trackers"). Header-only, needs nlohmann-json.
//
// Accepted files (UTF-8 JSON; the layout is told apart by the first non-blank character and the
// first element):
//
//  (1) "frames array", the tfjs-models pose-detection test data (../shared/data/mediapipe/):
//        [ [[x,y,z], ... 33], [[x,y,z], ... 33], ... ]
//      one frame = 33 landmarks in MediaPipe order; no time: frame k is at k / rate, rate 5 fps
//      by default (those files are the video read at 5 fps; MediaPipeOptions::rate overrides).
//  (2) frame objects, one JSON object per line (JSON lines) or all in one JSON array:
//        {"timestamp_ms": 1234.5, "world_landmarks": [[x,y,z,visibility,presence], ...33]}
//      timestamp_ms (MediaPipe's detect_for_video clock, milliseconds) or "time" (seconds),
//        optional: without either, frame k is at k / rate (rate default 30 fps); times never
//        decrease (an error otherwise);
//      world_landmarks (or "worldLandmarks", "pose_world_landmarks", "keypoints3D"): 33
//        landmarks, each [x,y,z], [x,y,z,visibility], [x,y,z,visibility,presence] or an object
//        {"x","y","z", "visibility", "presence", "score"} (score: tfjs' name for visibility);
//        or a list of such poses (several people: the bodies of one instant, see FollowedBody);
//        an empty list = nobody seen (no frame);
//      any other key is ignored. "landmarks" alone (normalised image coordinates) is refused.
//  Units and axes: MediaPipe's world landmarks, metres, origin at the hips centre, x to the
//  image's right, y down, z away from the camera. Read as puppetry's world: (x, -y, -z) (+Y up;
//  a person facing the camera faces +Z, their left, on the image's right, at +X: a rotation by
//  180 degrees about X, no mirror). A coordinate beyond 10 m is refused (not world landmarks:
//  pixels or normalised image coordinates).
//  Confidence of a landmark = min(visibility, presence), clamped to [0, 1]; 1 when absent.
//
// Hip-centred coordinates carry no root travel. By default (Anchor::kAuto) a take whose hips
// centre stays at the origin is re-anchored per frame so that its lowest foot landmark (ankles,
// heels, foot indices) is at y = 0: the floor comes from the feet and the body rises and sinks
// (squats, steps) over it, but it never travels across the floor. The Controller then takes the
// character's root travel from the clips only (MC: the played clip moves the root; DM/HC: the
// character stays where it is, its feet on the floor); a jump is seen from the legs only.
//
// Errors: puppetry::Error "<file>:<line>: ..." (JSON lines, JSON syntax) or "<file>: frame N,
// landmark 'name' (i): ..." (arrays).
#pragma once

#include <puppetry/core/clip.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/mediapipe_pose.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/input/skeleton_source.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace puppetry {
namespace mediapipe {

using Landmarks = std::array<Eigen::Vector3d, kMediaPipeLandmarkCount>;
using LandmarkConfidence = std::array<float, kMediaPipeLandmarkCount>;

/// How the hip-centred frames are placed (see the file comment).
enum class Anchor {
  kAuto,           ///< floor from the feet when every frame's hips centre is at the origin
  kFloorFromFeet,  ///< always: each frame shifted so its lowest foot landmark is at y = 0
  kAsIs            ///< the file's coordinates (converted to +Y up) unchanged
};

struct MediaPipeOptions {
  double rate = 0.0;  ///< frames per second of untimed frames (0: 5 for the frames array, else 30)
  Anchor anchor = Anchor::kAuto;
};

/// A MediaPipe take: the landmarks as read (world axes, anchored) and the 15 tracker joints.
struct Take {
  std::string path;
  std::string layout;                       ///< "frames-array", "objects-array" or "json-lines"
  double rate = 30.0;                       ///< nominal frames per second
  bool timed = false;                       ///< the file gave timestamps
  bool hip_centred = false;                 ///< every frame's hips centre within 2 cm of the origin
  bool floor_from_feet = false;             ///< re-anchored on the lowest foot landmark
  std::vector<Landmarks> landmarks;         ///< world metres, +Y up (after anchoring)
  std::vector<LandmarkConfidence> confidence;
  std::vector<int> bodies;                  ///< pose index within its instant (0 for one person)
  std::vector<TrackerFrame> frames;         ///< the 15 TrackerJoints (mediapipe_pose_map())

  std::size_t size() const { return frames.size(); }
  /// The tracker frames as a skeleton source (joint set tracker15; bodies as ids).
  FrameSequence sequence() const { return FrameSequence(tracker_joint_set(), rate, frames, bodies); }
};

namespace detail {

[[noreturn]] inline void fail(const std::string& where, const std::string& what) { throw Error(where + ": " + what); }

inline int line_of(const std::string& text, std::size_t byte) {
  int line = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

inline double number(const nlohmann::json& v, const std::string& where, const char* what) {
  if (!v.is_number()) fail(where, std::string(what) + " is not a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(where, std::string(what) + " is not finite");
  return x;
}

inline float unit_confidence(const nlohmann::json& v, const std::string& where, const char* what) {
  const double c = number(v, where, what);
  return static_cast<float>(std::min(1.0, std::max(0.0, c)));
}

inline std::string landmark_where(const std::string& where, int i) {
  return where + ", landmark '" + mediapipe_pose_joint_set().joints[static_cast<std::size_t>(i)] + "' (" + std::to_string(i) + ")";
}

/// One landmark ([x,y,z(,v(,p))] or {x,y,z,...}) in world axes; its confidence.
inline void read_landmark(const nlohmann::json& l, const std::string& where, int i, Eigen::Vector3d& p, float& c) {
  const std::string w = landmark_where(where, i);
  double x, y, z;
  c = 1.0f;
  if (l.is_array()) {
    if (l.size() < 3 || l.size() > 5) fail(w, "expected [x,y,z] with optional visibility and presence, found " + std::to_string(l.size()) + " values");
    x = number(l[0], w, "x");
    y = number(l[1], w, "y");
    z = number(l[2], w, "z");
    if (l.size() > 3) c = std::min(c, unit_confidence(l[3], w, "visibility"));
    if (l.size() > 4) c = std::min(c, unit_confidence(l[4], w, "presence"));
  } else if (l.is_object()) {
    for (const char* k : {"x", "y", "z"})
      if (!l.contains(k)) fail(w, std::string("no '") + k + "'");
    x = number(l["x"], w, "x");
    y = number(l["y"], w, "y");
    z = number(l["z"], w, "z");
    for (const char* k : {"visibility", "presence", "score"})
      if (l.contains(k) && !l[k].is_null()) c = std::min(c, unit_confidence(l[k], w, k));
  } else {
    fail(w, "a landmark is an array [x,y,z,...] or an object {\"x\",\"y\",\"z\",...}");
  }
  if (std::abs(x) > 10 || std::abs(y) > 10 || std::abs(z) > 10)
    fail(w, "coordinate beyond 10 m: not world landmarks in metres (image coordinates?)");
  p = Eigen::Vector3d(x, -y, -z);  // image axes (x right, y down, z away) -> +Y up, facing +Z
}

inline bool is_pose(const nlohmann::json& v) { return v.is_array() && v.size() == kMediaPipeLandmarkCount; }

/// True when v is a list of poses (each a 33-element array of landmarks) rather than one pose.
inline bool is_pose_list(const nlohmann::json& v) {
  if (!v.is_array() || v.empty()) return false;
  return is_pose(v[0]) && (v[0][0].is_array() || v[0][0].is_object());
}

struct Reader {
  const MediaPipeOptions& opt;
  Take& take;
  std::vector<double> times;  // per frame, NaN when untimed

  void pose(const nlohmann::json& v, const std::string& where, double time, int body) {
    if (!is_pose(v)) fail(where, "a pose has 33 landmarks, found " + (v.is_array() ? std::to_string(v.size()) : std::string("no array")));
    Landmarks lm;
    LandmarkConfidence c;
    for (int i = 0; i < kMediaPipeLandmarkCount; ++i)
      read_landmark(v[static_cast<std::size_t>(i)], where, i, lm[static_cast<std::size_t>(i)], c[static_cast<std::size_t>(i)]);
    take.landmarks.push_back(lm);
    take.confidence.push_back(c);
    take.bodies.push_back(body);
    times.push_back(time);
  }

  void object(const nlohmann::json& o, const std::string& where) {
    double time = std::numeric_limits<double>::quiet_NaN();
    if (o.contains("timestamp_ms")) time = number(o["timestamp_ms"], where, "timestamp_ms") / 1000.0;
    else if (o.contains("time")) time = number(o["time"], where, "time");
    if (!std::isnan(time)) {
      take.timed = true;
      for (std::size_t k = times.size(); k-- > 0;)
        if (!std::isnan(times[k])) {
          if (time < times[k]) fail(where, "time " + std::to_string(time) + " s is below the previous frame's " + std::to_string(times[k]) + " s");
          break;
        }
    }
    const nlohmann::json* lm = nullptr;
    for (const char* k : {"world_landmarks", "worldLandmarks", "pose_world_landmarks", "keypoints3D"})
      if (o.contains(k)) {
        lm = &o[k];
        break;
      }
    if (!lm) {
      if (o.contains("landmarks")) fail(where, "'landmarks' are normalised image coordinates: give the world landmarks as 'world_landmarks'");
      fail(where, "no 'world_landmarks'");
    }
    if (lm->is_null() || (lm->is_array() && lm->empty())) return;  // nobody seen
    if (is_pose_list(*lm)) {
      for (std::size_t b = 0; b < lm->size(); ++b) pose((*lm)[b], where + ", pose " + std::to_string(b), time, static_cast<int>(b));
    } else {
      pose(*lm, where, time, 0);
    }
  }

  void value(const nlohmann::json& v, const std::string& where) {
    if (v.is_object()) object(v, where);
    else if (v.is_array()) pose(v, where, std::numeric_limits<double>::quiet_NaN(), 0);
    else fail(where, "a frame is an array of 33 landmarks or an object with 'world_landmarks'");
  }
};

inline nlohmann::json parse_json(const std::string& text, std::size_t begin, std::size_t end, const std::string& name, int line0) {
  try {
    return nlohmann::json::parse(text.begin() + static_cast<std::ptrdiff_t>(begin), text.begin() + static_cast<std::ptrdiff_t>(end));
  } catch (const nlohmann::json::exception& e) {
    std::size_t at = 0;
    if (const auto* pe = dynamic_cast<const nlohmann::json::parse_error*>(&e)) at = pe->byte > 0 ? pe->byte - 1 : 0;
    const int line = line0 + line_of(text.substr(begin, end - begin), at) - 1;
    fail(name + ":" + std::to_string(line), std::string("bad JSON (") + e.what() + ")");
  }
}

inline bool is_foot(int i) { return i >= kMpLeftAnkle; }

}  // namespace detail

/// Parses MediaPipe pose JSON text (see the file comment); `name` names it in errors.
inline Take parse_mediapipe_text(const std::string& text, const std::string& name, MediaPipeOptions opt = {}) {
  if (!(opt.rate >= 0) || !std::isfinite(opt.rate) || opt.rate > 1000) throw Error(name + ": MediaPipeOptions::rate must be in [0, 1000]");
  Take take;
  take.path = name;
  detail::Reader r{opt, take, {}};
  std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text.compare(first, 3, "\xEF\xBB\xBF") == 0) first = text.find_first_not_of(" \t\r\n", first + 3);
  if (first == std::string::npos) throw Error(name + ": empty file (no MediaPipe frames)");
  if (text[first] == '[') {
    const nlohmann::json all = detail::parse_json(text, 0, text.size(), name, 1);
    if (all.empty()) throw Error(name + ": the array holds no frames");
    const bool frames_array = all[0].is_array();
    take.layout = frames_array ? "frames-array" : "objects-array";
    for (std::size_t k = 0; k < all.size(); ++k) {
      if (all[k].is_array() != frames_array)
        detail::fail(name + ": frame " + std::to_string(k), "frames mix arrays of landmarks and objects");
      r.value(all[k], name + ": frame " + std::to_string(k));
    }
  } else if (text[first] == '{') {
    take.layout = "json-lines";
    std::size_t b = 0;
    int line = 0;
    while (b < text.size()) {
      std::size_t e = text.find('\n', b);
      if (e == std::string::npos) e = text.size();
      ++line;
      if (text.find_first_not_of(" \t\r", b) < e) {
        const nlohmann::json v = detail::parse_json(text, b, e, name, line);
        if (!v.is_object()) detail::fail(name + ":" + std::to_string(line), "a JSON-lines frame is an object with 'world_landmarks'");
        r.object(v, name + ":" + std::to_string(line));
      }
      b = e + 1;
    }
  } else {
    throw Error(name + ":" + std::to_string(detail::line_of(text, first)) + ": not MediaPipe JSON (expected '[' or '{')");
  }
  if (take.landmarks.empty()) throw Error(name + ": no frame with landmarks");
  // Times: given (all frames) or k / rate.
  const bool all_timed = std::none_of(r.times.begin(), r.times.end(), [](double t) { return std::isnan(t); });
  if (take.timed && !all_timed) throw Error(name + ": some frames have a timestamp and others not");
  take.rate = opt.rate > 0 ? opt.rate : (take.layout == "frames-array" ? 5.0 : 30.0);
  if (!take.timed) {
    // untimed: instants are the frames; several poses of one frame share its time
    int instant = -1;
    for (std::size_t k = 0; k < r.times.size(); ++k) {
      if (take.bodies[k] == 0) ++instant;
      r.times[k] = instant / take.rate;
    }
  } else {
    std::vector<double> dt;
    for (std::size_t k = 1; k < r.times.size(); ++k)
      if (r.times[k] > r.times[k - 1]) dt.push_back(r.times[k] - r.times[k - 1]);
    if (!dt.empty()) {
      std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
      take.rate = std::min(1000.0, 1.0 / dt[dt.size() / 2]);
    }
  }
  // Anchoring.
  take.hip_centred = true;
  for (const Landmarks& lm : take.landmarks)
    if ((0.5 * (lm[kMpLeftHip] + lm[kMpRightHip])).norm() > 0.02) take.hip_centred = false;
  take.floor_from_feet = opt.anchor == Anchor::kFloorFromFeet || (opt.anchor == Anchor::kAuto && take.hip_centred);
  if (take.floor_from_feet) {
    std::vector<double> last_floor(take.landmarks.size(), 0.0);  // per body id slot (ids < frames)
    std::vector<char> have(take.landmarks.size(), 0);
    for (std::size_t k = 0; k < take.landmarks.size(); ++k) {
      Landmarks& lm = take.landmarks[k];
      const auto b = static_cast<std::size_t>(take.bodies[k]);
      double floor = std::numeric_limits<double>::infinity();
      for (int i = kMpLeftAnkle; i < kMediaPipeLandmarkCount; ++i)
        if (take.confidence[k][static_cast<std::size_t>(i)] > 0.0f) floor = std::min(floor, lm[static_cast<std::size_t>(i)].y());
      if (!std::isfinite(floor)) floor = have[b] ? last_floor[b] : std::min({lm[kMpLeftAnkle].y(), lm[kMpRightAnkle].y()});
      last_floor[b] = floor;
      have[b] = 1;
      for (auto& p : lm) p.y() -= floor;
    }
  }
  const MediaPipePoseMap map = mediapipe_pose_map();
  take.frames.resize(take.landmarks.size());
  for (std::size_t k = 0; k < take.landmarks.size(); ++k)
    map.apply(take.landmarks[k].data(), take.confidence[k].data(), r.times[k], take.frames[k]);
  return take;
}

/// Reads a MediaPipe pose JSON file (see the file comment).
inline Take read_mediapipe(const std::string& path, MediaPipeOptions opt = {}) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open MediaPipe file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_mediapipe_text(ss.str(), path, opt);
}

// ------------------------------------------------------------------------------------------------
// Writing: the project's own conversion of a mocap clip into a MediaPipe take (tests, tools).
// ------------------------------------------------------------------------------------------------

/// The 33 landmarks of a CMU-named skeleton's pose (world metres, +Y up), through forward
/// kinematics: shoulders, elbows, wrists, hips, knees, ankles at the starts of humerus, radius,
/// wrist, femur, tibia, foot; index = end of the fingers, pinky = start of the fingers, thumb =
/// end of the thumb; foot index = end of the toes, heel 5 cm behind and 6 cm below the ankle;
/// face points around the middle of the head bone (ears 7.5 cm to the sides, eyes and nose in
/// front). Throws puppetry::Error naming a missing bone.
inline Landmarks landmarks_from_pose(const Skeleton& s, const Pose& pose) {
  if (s.size() > 64) throw Error("landmarks_from_pose: skeleton over 64 joints");
  Eigen::Vector3d p[64];
  Eigen::Quaterniond q[64];
  forward_kinematics(s, pose, p, q);
  auto start = [&](const char* n) { return p[s.at(n)]; };
  auto tip = [&](const char* n) { return tip_position(s, s.at(n), p, q); };
  Landmarks l;
  const int head = s.at("head");
  const Eigen::Vector3d hc = 0.5 * (p[head] + tip_position(s, head, p, q));
  const Eigen::Quaterniond hq = q[head];
  const Eigen::Vector3d X = hq * Eigen::Vector3d::UnitX(), Y = hq * Eigen::Vector3d::UnitY(), Z = hq * Eigen::Vector3d::UnitZ();
  l[kMpNose] = hc + 0.10 * Z;
  l[kMpLeftEyeInner] = hc + 0.08 * Z + 0.03 * Y + 0.015 * X;
  l[kMpLeftEye] = hc + 0.08 * Z + 0.03 * Y + 0.03 * X;
  l[kMpLeftEyeOuter] = hc + 0.075 * Z + 0.03 * Y + 0.045 * X;
  l[kMpRightEyeInner] = hc + 0.08 * Z + 0.03 * Y - 0.015 * X;
  l[kMpRightEye] = hc + 0.08 * Z + 0.03 * Y - 0.03 * X;
  l[kMpRightEyeOuter] = hc + 0.075 * Z + 0.03 * Y - 0.045 * X;
  l[kMpLeftEar] = hc + 0.075 * X;
  l[kMpRightEar] = hc - 0.075 * X;
  l[kMpMouthLeft] = hc + 0.08 * Z - 0.05 * Y + 0.025 * X;
  l[kMpMouthRight] = hc + 0.08 * Z - 0.05 * Y - 0.025 * X;
  l[kMpLeftShoulder] = start("lhumerus");
  l[kMpRightShoulder] = start("rhumerus");
  l[kMpLeftElbow] = start("lradius");
  l[kMpRightElbow] = start("rradius");
  l[kMpLeftWrist] = start("lwrist");
  l[kMpRightWrist] = start("rwrist");
  l[kMpLeftPinky] = start("lfingers");
  l[kMpRightPinky] = start("rfingers");
  l[kMpLeftIndex] = tip("lfingers");
  l[kMpRightIndex] = tip("rfingers");
  l[kMpLeftThumb] = tip("lthumb");
  l[kMpRightThumb] = tip("rthumb");
  l[kMpLeftHip] = start("lfemur");
  l[kMpRightHip] = start("rfemur");
  l[kMpLeftKnee] = start("ltibia");
  l[kMpRightKnee] = start("rtibia");
  l[kMpLeftAnkle] = start("lfoot");
  l[kMpRightAnkle] = start("rfoot");
  for (int side = 0; side < 2; ++side) {
    const char* foot = side == 0 ? "lfoot" : "rfoot";
    const char* toes = side == 0 ? "ltoes" : "rtoes";
    const Eigen::Vector3d ankle = start(foot);
    Eigen::Vector3d fwd = tip(toes) - ankle;
    fwd.y() = 0;
    fwd = fwd.norm() > 1e-6 ? fwd.normalized() : Eigen::Vector3d(0, 0, 1);
    l[side == 0 ? kMpLeftHeel : kMpRightHeel] = ankle - 0.05 * fwd - Eigen::Vector3d(0, 0.06, 0);
    l[side == 0 ? kMpLeftFootIndex : kMpRightFootIndex] = tip(toes);
  }
  return l;
}

/// How write_mediapipe lays a take out.
enum class Layout {
  kFramesArray,  ///< like the real tfjs test file: [[[x,y,z]*33]*frames], untimed, no visibility
  kJsonLines     ///< {"timestamp_ms":..,"world_landmarks":[[x,y,z,visibility,presence]*33]} per line
};

/// Writes world landmarks (+Y up, metres) as MediaPipe world landmarks: hips centre at the
/// origin, image axes (x right, y down, z away from the camera). `times` (seconds) are written
/// in the JSON-lines layout only (the frames array is untimed: read it back with `rate`).
inline void write_mediapipe(const std::string& path, const std::vector<Landmarks>& world, const std::vector<double>& times,
                            Layout layout) {
  if (layout == Layout::kJsonLines && times.size() != world.size()) throw Error(path + ": write_mediapipe needs one time per frame");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot write MediaPipe file");
  out.precision(9);
  if (layout == Layout::kFramesArray) out << "[";
  for (std::size_t k = 0; k < world.size(); ++k) {
    const Eigen::Vector3d hips = 0.5 * (world[k][kMpLeftHip] + world[k][kMpRightHip]);
    if (layout == Layout::kFramesArray) out << (k ? ",\n[" : "\n[");
    else out << "{\"timestamp_ms\":" << times[k] * 1000.0 << ",\"world_landmarks\":[";
    for (int i = 0; i < kMediaPipeLandmarkCount; ++i) {
      const Eigen::Vector3d p = world[k][static_cast<std::size_t>(i)] - hips;
      out << (i ? "," : "") << "[" << p.x() << "," << -p.y() << "," << -p.z();
      if (layout == Layout::kJsonLines) out << ",0.99,0.99";
      out << "]";
    }
    out << (layout == Layout::kFramesArray ? "]" : "]}\n");
  }
  if (layout == Layout::kFramesArray) out << "\n]\n";
  if (!out) throw Error(path + ": write failed");
}

/// A CMU clip as world landmarks sampled at `rate` (frame k at k / rate), with their times.
inline std::vector<Landmarks> landmarks_from_clip(const Clip& clip, double rate, std::vector<double>* times = nullptr) {
  if (!(rate > 0)) throw Error("landmarks_from_clip: rate must be positive");
  std::vector<Landmarks> out;
  const double duration = clip.duration();
  Pose pose(clip.skeleton.size());
  for (int k = 0; k / rate <= duration + 1e-9; ++k) {
    clip.sample(k / rate, pose);
    out.push_back(landmarks_from_pose(clip.skeleton, pose));
    if (times) times->push_back(k / rate);
  }
  return out;
}

}  // namespace mediapipe
}  // namespace puppetry
