// Azure Kinect body tracking (offline_processor JSON) reader and writer (issue 14 item 2): the
// 32-joint map against the CMU map, round trip of the project's own conversion, confidence
// levels, malformed inputs as file:line / frame / body / joint errors, two bodies follow one.
#include <adapters/k4abt/k4abt.hpp>
#include <adapters/trackers.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include "synthetic_cmu.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

using namespace puppetry;
namespace fs = std::filesystem;

namespace {

fs::path k4a_scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "puppetry_test_k4abt";
  fs::create_directories(dir);
  return dir / name;
}

std::string joints_text(int bad = -1, const std::string& replacement = "") {
  std::string s = "[";
  for (int j = 0; j < kK4abtJointCount; ++j) {
    s += j ? "," : "";
    s += j == bad ? replacement : "[" + std::to_string(10 * j) + ",-500,2500]";
  }
  return s + "]";
}

std::string body_text(const std::string& extra = "", const std::string& positions = joints_text()) {
  return "{\"body_id\":1,\"joint_positions\":" + positions + extra + "}";
}

std::string file_text(const std::string& frames, const std::string& top = "") {
  return "{" + top + "\"frames\":[" + frames + "]}";
}

std::string k4a_frame_text(long long usec, const std::string& bodies) {
  return "{\"frame_id\":0,\"timestamp_usec\":" + std::to_string(usec) + ",\"bodies\":[" + bodies + "]}";
}

std::string k4a_error_of(const std::string& text) {
  try {
    k4abt::parse_k4abt_text(text, "take.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("k4abt: the 32-joint set and its map", "[inputs][k4abt]") {
  const JointSet s = k4abt_joint_set();
  REQUIRE(s.size() == 32);
  CHECK(s.joints[kK4Pelvis] == "PELVIS");
  CHECK(s.joints[kK4HandTipLeft] == "HANDTIP_LEFT");
  CHECK(s.joints[kK4EarRight] == "EAR_RIGHT");
  for (int j = 1; j < s.size(); ++j) CHECK(s.parents[j] >= 0);
  CHECK(s.parents[0] == -1);
  const JointMap m = k4abt_map();
  CHECK_NOTHROW(m.validate());
  CHECK(m.target.size() == kTrackerJointCount);
}

TEST_CASE("k4abt: the map's 15 joints are the CMU map's (same pose, through FK)", "[inputs][k4abt]") {
  const Clip walk = synthetic::walk_clip();
  const JointMap cmu = cmu_map(walk.skeleton), k4 = k4abt_map();
  for (int k = 0; k < walk.frame_count(); k += 10) {
    TrackerFrame a, raw, b;
    pose_to_tracker(walk.skeleton, walk.frames[k], cmu, 0.0, a);
    const k4abt::Joints j = k4abt::joints_from_pose(walk.skeleton, walk.frames[k]);
    raw.joint_count = 32;
    for (int i = 0; i < 32; ++i) raw.position[i] = j[i], raw.confidence[i] = 1.0f;
    k4.apply(raw, b);
    for (int t = 0; t < kTrackerJointCount; ++t) {
      INFO(tracker_joint_name(t));
      CHECK((a.position[t] - b.position[t]).norm() < 1e-9);
    }
  }
}

TEST_CASE("k4abt: a CMU walk written as offline_processor JSON reads back in metres, world axes, confidences", "[inputs][k4abt]") {
  const Clip walk = synthetic::walk_clip();
  std::vector<double> times;
  auto frames = k4abt::bodies_from_clip(walk, 30.0, times, 4);
  REQUIRE(frames.size() == 61);
  frames[5][0].level[kK4WristLeft] = 0;  // NONE
  frames[5][0].level[kK4HandLeft] = 1;   // LOW
  frames[5][0].level[kK4ElbowLeft] = 3;  // HIGH
  const Eigen::Vector3d camera(0.2, 0.9, 3.5);
  const fs::path p = k4a_scratch("walk.json");
  k4abt::write_k4abt(p.string(), frames, times, camera);
  const k4abt::Take t = k4abt::read_k4abt(p.string());
  REQUIRE(t.size() == 61);
  CHECK(t.file_frames == 61);
  CHECK(t.body_count == 1);
  CHECK(t.rate == Approx(30.0).epsilon(1e-3));
  CHECK(t.sdk_version == "puppetry");
  const JointMap cmu = cmu_map(walk.skeleton);
  Pose pose(walk.skeleton.size());
  double worst = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    CHECK(t.bodies[k] == 4);
    CHECK(t.frames[k].time == Approx(times[k]).margin(1e-6));
    for (int j = 0; j < 32; ++j) worst = std::max(worst, (t.raw[k].position[j] - (frames[k][0].world[j] - camera)).norm());
    walk.sample(times[k], pose);
    TrackerFrame a;
    pose_to_tracker(walk.skeleton, pose, cmu, times[k], a);
    for (int j = 0; j < kTrackerJointCount; ++j) CHECK((t.frames[k].position[j] - (a.position[j] - camera)).norm() < 1e-5);
  }
  CHECK(worst < 1e-5);
  CHECK(t.raw[5].confidence[kK4WristLeft] == 0.0f);
  CHECK(t.raw[5].confidence[kK4HandLeft] == 0.5f);
  CHECK(t.raw[5].confidence[kK4ElbowLeft] == 1.0f);
  CHECK(t.raw[5].confidence[kK4Pelvis] == 1.0f);  // MEDIUM
  CHECK(t.frames[5].confidence[kLeftHand] == 0.5f);
  // Camera axes: y down, z away. A point 1 m above and 2 m in front of the camera.
  const std::string one = file_text(k4a_frame_text(1000000, body_text("", joints_text(kK4Head, "[100,-1000,2000]"))));
  const k4abt::Take u = k4abt::parse_k4abt_text(one, "one.json");
  CHECK((u.raw[0].position[kK4Head] - Eigen::Vector3d(0.1, 1.0, -2.0)).norm() < 1e-12);
  CHECK(u.frames[0].time == 1.0);
  // Strings for the levels, and the dispatcher.
  std::string levels = "[";
  for (int j = 0; j < 32; ++j) levels += std::string(j ? "," : "") + (j == 3 ? "\"K4ABT_JOINT_CONFIDENCE_LOW\"" : "\"MEDIUM\"");
  const k4abt::Take v = k4abt::parse_k4abt_text(file_text(k4a_frame_text(0, body_text(",\"joint_confidences\":" + levels + "]"))), "s.json");
  CHECK(v.raw[0].confidence[3] == 0.5f);
  CHECK(v.raw[0].confidence[4] == 1.0f);
  const trackers::TrackerTake tt = trackers::read_tracker_file("k4abt", p.string());
  CHECK(tt.size() == 61);
  CHECK(tt.source_set == "k4abt");
}

TEST_CASE("k4abt: malformed input is a puppetry::Error naming the file and line, frame, body or joint", "[inputs][k4abt][errors]") {
  CHECK(k4a_error_of(file_text(k4a_frame_text(0, body_text()))).empty());
  struct Case {
    std::string text, expect;
  };
  const Case cases[] = {
      {"{\n\"frames\": [\n{,}]}", "take.json:3: bad JSON"},
      {"[]", "take.json: not an offline_processor file"},
      {"{}", "take.json: no 'frames' array"},
      {file_text(""), "take.json: no body in any frame"},
      {file_text("3"), "take.json: frame 0: a frame is an object"},
      {file_text(k4a_frame_text(0, "7")), "take.json: frame 0, body 0: a body is an object"},
      {file_text(k4a_frame_text(0, "{\"body_id\":1}")), "frame 0, body 0: no 'joint_positions'"},
      {file_text(k4a_frame_text(0, "{\"body_id\":\"a\",\"joint_positions\":" + joints_text() + "}")), "body_id is not an integer"},
      {file_text(k4a_frame_text(0, body_text("", "[[0,0,0]]"))), "joint_positions has 1 joints, k4abt has 32"},
      {file_text(k4a_frame_text(0, body_text("", joints_text(6, "[0,\"y\",0]")))), "frame 0, body 0, joint 'ELBOW_LEFT' (6): y is not a number"},
      {file_text(k4a_frame_text(0, body_text("", joints_text(7, "[0,0]")))), "joint 'WRIST_LEFT' (7): a position is [x, y, z]"},
      {file_text(k4a_frame_text(0, body_text("", joints_text(8, "[0,0,1e9]")))), "joint 'HAND_LEFT' (8): position beyond 100 m"},
      {file_text(k4a_frame_text(0, body_text()) + "," + k4a_frame_text(0, body_text()) + "," + k4a_frame_text(-5, body_text())),
       "frame 2: timestamp_usec out of range"},
      {file_text(k4a_frame_text(100, body_text()) + "," + k4a_frame_text(50, body_text())), "take.json: frame 1: time 0.000050 s is below"},
      {file_text(k4a_frame_text(0, body_text(",\"joint_confidences\":[1]"))), "joint_confidences is not an array of 32 levels"},
      {file_text(k4a_frame_text(0, body_text(",\"joint_confidences\":" + joints_text()))), "joint 'PELVIS' (0): confidence is not a k4abt level"},
      {file_text(k4a_frame_text(0, body_text(",\"joint_orientations\":" + joints_text()))), "joint 'PELVIS' (0): an orientation is [w, x, y, z]"},
      {file_text(k4a_frame_text(0, body_text(",\"joint_orientations\":[" + std::string(31 * 10, ' ') + "]"))), "joint_orientations is not an array of 32"},
      {file_text(k4a_frame_text(0, body_text()), "\"joint_names\":[\"PELVIS\"],"), "lists 1 joints; the k4abt SDK v1.0+ has 32"},
      {file_text(k4a_frame_text(0, "{\"body_id\":1,\"joint_positions\":" + joints_text() + "}"), "\"joint_names\":3,"), "'joint_names' is not an array"},
  };
  for (const Case& c : cases) {
    INFO(c.text.substr(0, 160));
    const std::string e = k4a_error_of(c.text);
    INFO("error: " << e);
    CHECK(e.find(c.expect) != std::string::npos);
  }
  // A zero quaternion.
  std::string q = "[";
  for (int j = 0; j < 32; ++j) q += std::string(j ? "," : "") + (j == 2 ? "[0,0,0,0]" : "[1,0,0,0]");
  CHECK(k4a_error_of(file_text(k4a_frame_text(0, body_text(",\"joint_orientations\":" + q + "]")))).find("joint 'SPINE_CHEST' (2): orientation is not a unit quaternion") !=
        std::string::npos);
  CHECK_THROWS_WITH(k4abt::read_k4abt("/nonexistent/k.json"), Catch::Contains("/nonexistent/k.json: cannot open"));
}

TEST_CASE("k4abt: two bodies in one file, the follower keeps one (another walking in near the axis does not take over)", "[inputs][k4abt]") {
  const Clip walk = synthetic::walk_clip(1.0, 0.0, 3.0);  // root x 0.3, walks +Z from z = -1
  const Clip wave = synthetic::wave_clip();              // stands at (1.5, -3)
  std::vector<double> times, t2;
  auto frames = k4abt::bodies_from_clip(walk, 30.0, times, 7);
  const auto other = k4abt::bodies_from_clip(wave, 30.0, t2, 3);
  for (std::size_t k = 0; k < frames.size() && k < other.size(); ++k) {
    k4abt::BodySample s = other[k][0];
    if (k >= 30)  // from 1 s on it stands on the sensor's axis, 2 m behind the walker's path
      for (auto& p : s.world) p.x() -= 1.5;
    frames[k].insert(frames[k].begin(), s);  // listed first
  }
  const fs::path p = k4a_scratch("two.json");
  k4abt::write_k4abt(p.string(), frames, times, Eigen::Vector3d(0, 1.0, 3.0));
  const k4abt::Take t = k4abt::read_k4abt(p.string());
  CHECK(t.body_count == 2);
  CHECK(t.size() == frames.size() + std::min(frames.size(), other.size()));
  FrameSequence seq = t.sequence();
  FollowedBody<FrameSequence> one(seq);
  TrackerFrame f;
  std::size_t n = 0;
  while (one.next(f)) {
    INFO("frame " << n);
    CHECK(one.body() == 7);
    ++n;
  }
  CHECK(n == frames.size());
}
