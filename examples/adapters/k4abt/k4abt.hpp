// puppetry — Azure Kinect Body Tracking (k4abt, 32 joints; Orbbec Femto through the same SDK)
// reader and writer for the JSON that the Azure Kinect Samples' offline_processor writes (paper
// Sect. 6.1: the tracker's skeleton in; body-tracking-samples/offline_processor; DESIGN.md "Real
// trackers": several bodies go through the body follower). Header-only, needs nlohmann-json.
//
// File (one JSON object):
//   {"k4abt_sdk_version": "...", "source_file": "...", "joint_names": [...32], "bone_list": [...],
//    "frames": [ {"frame_id": 0, "num_bodies": 1, "timestamp_usec": 33333,
//                 "bodies": [ {"body_id": 1,
//                              "joint_positions": [[x,y,z], ...32],        millimetres
//                              "joint_orientations": [[w,x,y,z], ...32],   optional
//                              "joint_confidences": [2, ...32]} ] } ] }   optional
//   frames        required, in time order; a frame with no bodies is an instant nobody was seen;
//   timestamp_usec the device clock in microseconds (time = timestamp_usec / 1e6 s); without it
//                 frame k is at k / 30 s; times never decrease (an error otherwise);
//   body_id       integer (the SDK's id, stable while a person stays tracked); bodies of one
//                 frame are the candidates of one instant for FollowedBody (one is followed);
//   joint_positions 32 joints in k4abt_joint_id_t order (k4abt_joint_set()), depth-camera space
//                 in mm: x right, y down, z away from the camera. Read as puppetry's world in
//                 metres: (x, -y, -z) / 1000 (+Y up; a person facing the camera faces +Z, their
//                 left at +X: a rotation by 180 degrees about X, no mirror). The camera's tilt is
//                 not removed here (TrackerNormaliser / --calibrate do that).
//   joint_orientations unit quaternions w,x,y,z (camera space; read rotated into the world);
//   joint_confidences k4abt_joint_confidence_level_t per joint, 0..3 or "NONE", "LOW",
//                 "MEDIUM", "HIGH" (with or without the K4ABT_JOINT_CONFIDENCE_ prefix) ->
//                 tracker confidence 0, 0.5, 1, 1 (NONE: out of range, not tracked; LOW:
//                 predicted, occluded; MEDIUM is the best the SDK gives today). Absent: all 1.
//   joint_names   optional; when present it must name the 32 joints of SDK v1.0+ (a 26-joint
//                 file from the 0.9 previews is refused). Other keys are ignored.
// Errors: puppetry::Error "<file>:<line>: bad JSON ..." or "<file>: frame N, body M, joint
// 'NAME' (j): ...".
#pragma once

#include <puppetry/core/azure_kinect.hpp>
#include <puppetry/core/clip.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/input/skeleton_source.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace puppetry {
namespace k4abt {

using Joints = std::array<Eigen::Vector3d, kK4abtJointCount>;

/// A k4abt take: every body of every frame (32 joints, world metres) and the 15 tracker joints.
struct Take {
  std::string path;
  std::string sdk_version;
  double rate = 30.0;                     ///< nominal frames per second (the median frame step)
  std::vector<TrackerFrame> raw;          ///< 32 k4abt joints per body and instant (world, metres)
  std::vector<std::array<Eigen::Quaterniond, kK4abtJointCount>> orientations;  ///< world, per raw frame
  std::vector<int> bodies;                ///< body_id per raw frame
  std::vector<int> frame_index;           ///< index into the file's frames[] per raw frame
  std::vector<TrackerFrame> frames;       ///< the 15 TrackerJoints (k4abt_map()), one per raw frame
  int file_frames = 0;                    ///< entries of frames[] (with or without bodies)
  int body_count = 0;                     ///< distinct body ids

  std::size_t size() const { return frames.size(); }
  /// The tracker frames as a skeleton source (joint set tracker15, body ids kept): drain it
  /// through FollowedBody to follow one person.
  FrameSequence sequence() const { return FrameSequence(tracker_joint_set(), rate, frames, bodies); }
  /// The raw 32-joint frames (joint set k4abt; map with MappedSource(seq, k4abt_map())).
  FrameSequence raw_sequence() const { return FrameSequence(k4abt_joint_set(), rate, raw, bodies); }
};

namespace detail {

[[noreturn]] inline void fail(const std::string& where, const std::string& what) { throw Error(where + ": " + what); }

inline double number(const nlohmann::json& v, const std::string& where, const char* what) {
  if (!v.is_number()) fail(where, std::string(what) + " is not a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(where, std::string(what) + " is not finite");
  return x;
}

inline std::string joint_where(const std::string& where, int j) {
  return where + ", joint '" + k4abt_joint_set().joints[static_cast<std::size_t>(j)] + "' (" + std::to_string(j) + ")";
}

inline float confidence_of(const nlohmann::json& v, const std::string& where) {
  int level = -1;
  if (v.is_number_integer() || v.is_number_unsigned()) {
    const auto x = v.get<long long>();
    if (x >= 0 && x <= 3) level = static_cast<int>(x);
  } else if (v.is_string()) {
    std::string s = v.get<std::string>();
    for (auto& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    const std::string prefix = "K4ABT_JOINT_CONFIDENCE_";
    if (s.compare(0, prefix.size(), prefix) == 0) s = s.substr(prefix.size());
    const char* names[4] = {"NONE", "LOW", "MEDIUM", "HIGH"};
    for (int k = 0; k < 4; ++k)
      if (s == names[k]) level = k;
  }
  if (level < 0) fail(where, "confidence is not a k4abt level (0-3 or NONE, LOW, MEDIUM, HIGH)");
  static const float conf[4] = {0.0f, 0.5f, 1.0f, 1.0f};
  return conf[level];
}

inline std::string upper_joint(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::string prefix = "K4ABT_JOINT_";
  if (s.compare(0, prefix.size(), prefix) == 0) s = s.substr(prefix.size());
  if (s == "SPINE_NAVAL") s = "SPINE_NAVEL";  // the C# wrappers' spelling
  return s;
}

}  // namespace detail

/// Parses offline_processor JSON text; `name` names it in errors.
inline Take parse_k4abt_text(const std::string& text, const std::string& name) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    std::size_t at = 0;
    if (const auto* pe = dynamic_cast<const nlohmann::json::parse_error*>(&e)) at = pe->byte > 0 ? pe->byte - 1 : 0;
    int line = 1;
    for (std::size_t i = 0; i < at && i < text.size(); ++i)
      if (text[i] == '\n') ++line;
    throw Error(name + ":" + std::to_string(line) + ": bad JSON (" + e.what() + ")");
  }
  if (!doc.is_object()) throw Error(name + ": not an offline_processor file (expected a JSON object with 'frames')");
  if (!doc.contains("frames") || !doc["frames"].is_array()) throw Error(name + ": no 'frames' array");
  const JointSet set = k4abt_joint_set();
  if (doc.contains("joint_names")) {
    const auto& jn = doc["joint_names"];
    if (!jn.is_array()) throw Error(name + ": 'joint_names' is not an array");
    if (jn.size() != static_cast<std::size_t>(kK4abtJointCount))
      throw Error(name + ": 'joint_names' lists " + std::to_string(jn.size()) + " joints; the k4abt SDK v1.0+ has 32 (older 26-joint files are not supported)");
    for (int j = 0; j < kK4abtJointCount; ++j)
      if (!jn[static_cast<std::size_t>(j)].is_string() ||
          detail::upper_joint(jn[static_cast<std::size_t>(j)].get<std::string>()) != set.joints[static_cast<std::size_t>(j)])
        throw Error(name + ": joint_names[" + std::to_string(j) + "] is not " + set.joints[static_cast<std::size_t>(j)] +
                    " (joints must be in k4abt_joint_id_t order)");
  }
  Take take;
  take.path = name;
  if (doc.contains("k4abt_sdk_version") && doc["k4abt_sdk_version"].is_string()) take.sdk_version = doc["k4abt_sdk_version"].get<std::string>();
  const auto& frames = doc["frames"];
  take.file_frames = static_cast<int>(frames.size());
  const JointMap map = k4abt_map();
  const Eigen::Quaterniond to_world(0, 1, 0, 0);  // 180 degrees about X: (x, y, z) -> (x, -y, -z)
  std::set<int> ids;
  double last_time = -1e300;
  std::vector<double> steps;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::string fw = name + ": frame " + std::to_string(k);
    const auto& f = frames[k];
    if (!f.is_object()) detail::fail(fw, "a frame is an object with 'bodies'");
    double t = static_cast<double>(k) / 30.0;
    if (f.contains("timestamp_usec")) {
      const double us = detail::number(f["timestamp_usec"], fw, "timestamp_usec");
      if (us < 0 || us > 1e15) detail::fail(fw, "timestamp_usec out of range");
      t = us * 1e-6;
    }
    if (t < last_time) detail::fail(fw, "time " + std::to_string(t) + " s is below the previous frame's " + std::to_string(last_time) + " s");
    if (k > 0 && t > last_time) steps.push_back(t - last_time);
    last_time = t;
    if (!f.contains("bodies") || f["bodies"].is_null()) continue;
    const auto& bodies = f["bodies"];
    if (!bodies.is_array()) detail::fail(fw, "'bodies' is not an array");
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const std::string bw = fw + ", body " + std::to_string(b);
      const auto& body = bodies[b];
      if (!body.is_object()) detail::fail(bw, "a body is an object with 'body_id' and 'joint_positions'");
      int id = 0;
      if (body.contains("body_id")) {
        const auto& v = body["body_id"];
        if (!(v.is_number_integer() || v.is_number_unsigned())) detail::fail(bw, "body_id is not an integer");
        const long long x = v.get<long long>();
        if (x < -2147483647LL || x > 2147483647LL) detail::fail(bw, "body_id out of range");
        id = static_cast<int>(x);
      }
      if (!body.contains("joint_positions") || !body["joint_positions"].is_array())
        detail::fail(bw, "no 'joint_positions' array");
      const auto& jp = body["joint_positions"];
      if (jp.size() != static_cast<std::size_t>(kK4abtJointCount))
        detail::fail(bw, "joint_positions has " + std::to_string(jp.size()) + " joints, k4abt has 32");
      const nlohmann::json* jo = body.contains("joint_orientations") && !body["joint_orientations"].is_null() ? &body["joint_orientations"] : nullptr;
      const nlohmann::json* jc = body.contains("joint_confidences") && !body["joint_confidences"].is_null() ? &body["joint_confidences"] : nullptr;
      if (jo && (!jo->is_array() || jo->size() != static_cast<std::size_t>(kK4abtJointCount)))
        detail::fail(bw, "joint_orientations is not an array of 32 quaternions");
      if (jc && (!jc->is_array() || jc->size() != static_cast<std::size_t>(kK4abtJointCount)))
        detail::fail(bw, "joint_confidences is not an array of 32 levels");
      TrackerFrame raw;
      raw.time = t;
      raw.joint_count = kK4abtJointCount;
      std::array<Eigen::Quaterniond, kK4abtJointCount> q;
      for (int j = 0; j < kK4abtJointCount; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        const std::string jw = detail::joint_where(bw, j);
        const auto& p = jp[ju];
        if (!p.is_array() || p.size() != 3) detail::fail(jw, "a position is [x, y, z] in mm");
        const Eigen::Vector3d c(detail::number(p[0], jw, "x"), detail::number(p[1], jw, "y"), detail::number(p[2], jw, "z"));
        if (c.cwiseAbs().maxCoeff() > 1e5) detail::fail(jw, "position beyond 100 m (the file is in millimetres)");
        raw.position[ju] = Eigen::Vector3d(c.x(), -c.y(), -c.z()) / 1000.0;
        raw.confidence[ju] = jc ? detail::confidence_of((*jc)[ju], jw) : 1.0f;
        q[ju] = Eigen::Quaterniond::Identity();
        if (jo) {
          const auto& o = (*jo)[ju];
          if (!o.is_array() || o.size() != 4) detail::fail(jw, "an orientation is [w, x, y, z]");
          Eigen::Quaterniond r(detail::number(o[0], jw, "w"), detail::number(o[1], jw, "x"), detail::number(o[2], jw, "y"),
                               detail::number(o[3], jw, "z"));
          const double n = r.norm();
          if (!(n > 0.5 && n < 1.5)) detail::fail(jw, "orientation is not a unit quaternion");
          r.coeffs() /= n;
          q[ju] = to_world * r;
        }
      }
      TrackerFrame mapped;
      map.apply(raw, mapped);
      take.raw.push_back(raw);
      take.orientations.push_back(q);
      take.bodies.push_back(id);
      take.frame_index.push_back(static_cast<int>(k));
      take.frames.push_back(mapped);
      ids.insert(id);
    }
  }
  if (take.frames.empty()) throw Error(name + ": no body in any frame");
  take.body_count = static_cast<int>(ids.size());
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
    take.rate = std::min(1000.0, 1.0 / steps[steps.size() / 2]);
  }
  return take;
}

/// Reads an offline_processor JSON file (see the file comment).
inline Take read_k4abt(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open k4abt JSON file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_k4abt_text(ss.str(), path);
}

// ------------------------------------------------------------------------------------------------
// Writing: the project's own conversion of a mocap clip into an offline_processor file.
// ------------------------------------------------------------------------------------------------

/// The 32 k4abt joints of a CMU-named skeleton's pose (world metres, +Y up), through forward
/// kinematics: PELVIS = root, SPINE_NAVEL / SPINE_CHEST / NECK = starts of upperback / thorax /
/// lowerneck, CLAVICLE = start of the clavicle, SHOULDER / ELBOW / WRIST / HAND = starts of
/// humerus / radius / wrist / hand, HANDTIP = end of the fingers, THUMB = end of the thumb,
/// HIP / KNEE / ANKLE / FOOT = starts of femur / tibia / foot / toes, HEAD = middle of the head
/// bone, face points around it. Throws puppetry::Error naming a missing bone.
inline Joints joints_from_pose(const Skeleton& s, const Pose& pose) {
  if (s.size() > 64) throw Error("joints_from_pose: skeleton over 64 joints");
  Eigen::Vector3d p[64];
  Eigen::Quaterniond q[64];
  forward_kinematics(s, pose, p, q);
  auto start = [&](const char* n) { return p[s.at(n)]; };
  auto tip = [&](const char* n) { return tip_position(s, s.at(n), p, q); };
  Joints j;
  j[kK4Pelvis] = p[0];
  j[kK4SpineNavel] = start("upperback");
  j[kK4SpineChest] = start("thorax");
  j[kK4Neck] = start("lowerneck");
  j[kK4ClavicleLeft] = start("lclavicle");
  j[kK4ShoulderLeft] = start("lhumerus");
  j[kK4ElbowLeft] = start("lradius");
  j[kK4WristLeft] = start("lwrist");
  j[kK4HandLeft] = start("lhand");
  j[kK4HandTipLeft] = tip("lfingers");
  j[kK4ThumbLeft] = tip("lthumb");
  j[kK4ClavicleRight] = start("rclavicle");
  j[kK4ShoulderRight] = start("rhumerus");
  j[kK4ElbowRight] = start("rradius");
  j[kK4WristRight] = start("rwrist");
  j[kK4HandRight] = start("rhand");
  j[kK4HandTipRight] = tip("rfingers");
  j[kK4ThumbRight] = tip("rthumb");
  j[kK4HipLeft] = start("lfemur");
  j[kK4KneeLeft] = start("ltibia");
  j[kK4AnkleLeft] = start("lfoot");
  j[kK4FootLeft] = start("ltoes");
  j[kK4HipRight] = start("rfemur");
  j[kK4KneeRight] = start("rtibia");
  j[kK4AnkleRight] = start("rfoot");
  j[kK4FootRight] = start("rtoes");
  const int head = s.at("head");
  const Eigen::Vector3d hc = 0.5 * (p[head] + tip_position(s, head, p, q));
  const Eigen::Vector3d X = q[head] * Eigen::Vector3d::UnitX(), Y = q[head] * Eigen::Vector3d::UnitY(), Z = q[head] * Eigen::Vector3d::UnitZ();
  j[kK4Head] = hc;
  j[kK4Nose] = hc + 0.10 * Z;
  j[kK4EyeLeft] = hc + 0.08 * Z + 0.03 * Y + 0.03 * X;
  j[kK4EarLeft] = hc + 0.075 * X;
  j[kK4EyeRight] = hc + 0.08 * Z + 0.03 * Y - 0.03 * X;
  j[kK4EarRight] = hc - 0.075 * X;
  return j;
}

/// One body of one frame to write: world metres (+Y up) and a k4abt confidence level per joint.
struct BodySample {
  int body_id = 1;
  Joints world;
  std::array<int, kK4abtJointCount> level;
  BodySample() { level.fill(2); }  // MEDIUM, what the SDK gives for tracked joints
};

/// Writes frames (each a list of bodies, at `times` seconds) as an offline_processor file seen
/// by a camera at world position `camera` (metres, level, looking along -Z): positions in mm in
/// depth-camera axes, identity orientations, joint_confidences as levels.
inline void write_k4abt(const std::string& path, const std::vector<std::vector<BodySample>>& frames, const std::vector<double>& times,
                        const Eigen::Vector3d& camera = Eigen::Vector3d(0, 1.0, 3.0)) {
  if (times.size() != frames.size()) throw Error(path + ": write_k4abt needs one time per frame");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot write k4abt JSON file");
  out.precision(9);
  const JointSet set = k4abt_joint_set();
  out << "{\"k4abt_sdk_version\":\"puppetry\",\"source_file\":\"puppetry write_k4abt\",\"frames\":[";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    out << (k ? ",\n" : "\n") << "{\"frame_id\":" << k << ",\"num_bodies\":" << frames[k].size()
        << ",\"timestamp_usec\":" << static_cast<long long>(std::llround(times[k] * 1e6)) << ",\"bodies\":[";
    for (std::size_t b = 0; b < frames[k].size(); ++b) {
      const BodySample& s = frames[k][b];
      out << (b ? "," : "") << "{\"body_id\":" << s.body_id << ",\"joint_positions\":[";
      for (int j = 0; j < kK4abtJointCount; ++j) {
        const Eigen::Vector3d c = s.world[static_cast<std::size_t>(j)] - camera;
        out << (j ? "," : "") << "[" << 1000.0 * c.x() << "," << -1000.0 * c.y() << "," << -1000.0 * c.z() << "]";
      }
      out << "],\"joint_orientations\":[";
      for (int j = 0; j < kK4abtJointCount; ++j) out << (j ? "," : "") << "[1,0,0,0]";
      out << "],\"joint_confidences\":[";
      for (int j = 0; j < kK4abtJointCount; ++j) out << (j ? "," : "") << s.level[static_cast<std::size_t>(j)];
      out << "]}";
    }
    out << "]}";
  }
  out << "\n],\"joint_names\":[";
  for (int j = 0; j < kK4abtJointCount; ++j) out << (j ? "," : "") << "\"" << set.joints[static_cast<std::size_t>(j)] << "\"";
  out << "]}\n";
  if (!out) throw Error(path + ": write failed");
}

/// A CMU clip as one body (id `body_id`) sampled at `rate`: the frames for write_k4abt and times.
inline std::vector<std::vector<BodySample>> bodies_from_clip(const Clip& clip, double rate, std::vector<double>& times, int body_id = 1) {
  if (!(rate > 0)) throw Error("bodies_from_clip: rate must be positive");
  std::vector<std::vector<BodySample>> out;
  Pose pose(clip.skeleton.size());
  times.clear();
  for (int k = 0; k / rate <= clip.duration() + 1e-9; ++k) {
    clip.sample(k / rate, pose);
    BodySample s;
    s.body_id = body_id;
    s.world = joints_from_pose(clip.skeleton, pose);
    out.push_back({s});
    times.push_back(k / rate);
  }
  return out;
}

}  // namespace k4abt
}  // namespace puppetry
