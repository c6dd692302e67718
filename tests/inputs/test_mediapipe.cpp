// MediaPipe Pose reader and writer (issue 14 item 1): round trip of the project's own conversion,
// the 33-landmark map's geometry against the CMU map, malformed inputs as file:line / frame /
// landmark errors, and the real BlazePose squat file (skipped without ../shared/data).
#include <adapters/mediapipe/mediapipe.hpp>
#include <adapters/trackers.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include "synthetic_cmu.hpp"
#include <test_data.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace puppetry;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "puppetry_test_mediapipe";
  fs::create_directories(dir);
  return dir / name;
}

/// A landmark list text of 33 [x,y,z] (y down, hip-centred standing figure) with landmark
/// `bad` replaced by `replacement` (when >= 0).
std::string pose_text(int bad = -1, const std::string& replacement = "") {
  std::string s = "[";
  for (int i = 0; i < kMediaPipeLandmarkCount; ++i) {
    s += i ? "," : "";
    if (i == bad) {
      s += replacement;
      continue;
    }
    const double y = i < 11 ? -0.6 : (i < 23 ? -0.4 : (i < 25 ? 0.0 : (i < 27 ? 0.4 : 0.8)));
    const double x = (i % 2 ? 0.1 : -0.1) * (i > 10);
    s += "[" + std::to_string(x) + "," + std::to_string(y) + ",0.01]";
  }
  return s + "]";
}

std::string error_of(const std::string& text, const std::string& name = "take.json") {
  try {
    mediapipe::parse_mediapipe_text(text, name);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("mediapipe: the 33-landmark set and map", "[inputs][mediapipe]") {
  const JointSet s = mediapipe_pose_joint_set();
  REQUIRE(s.size() == 33);
  CHECK(s.joints[0] == "nose");
  CHECK(s.joints[kMpLeftShoulder] == "left_shoulder");
  CHECK(s.joints[kMpRightFootIndex] == "right_foot_index");
  for (int j = 0; j < s.size(); ++j) CHECK(s.parents[j] < s.size());
  const MediaPipePoseMap m = mediapipe_pose_map();
  for (int k = 0; k < kTrackerJointCount; ++k) {
    CHECK(m.entries[k].count >= 1);
    for (int i = 0; i < m.entries[k].count; ++i) CHECK(m.entries[k].from[i] < 33);
  }
  // Means: torso = mean of hips and shoulders, hand = wrist-index middle; confidence = smallest.
  mediapipe::Landmarks lm;
  for (int i = 0; i < 33; ++i) lm[i] = Eigen::Vector3d(i, 2 * i, -i);
  mediapipe::LandmarkConfidence c;
  c.fill(1.0f);
  c[kMpLeftIndex] = 0.25f;
  TrackerFrame f;
  m.apply(lm.data(), c.data(), 1.5, f);
  CHECK(f.time == 1.5);
  CHECK((f.position[kTorso] - 0.25 * (lm[23] + lm[24] + lm[11] + lm[12])).norm() < 1e-12);
  CHECK((f.position[kLeftHand] - 0.5 * (lm[15] + lm[19])).norm() < 1e-12);
  CHECK(f.confidence[kLeftHand] == 0.25f);
  CHECK(f.confidence[kRightHand] == 1.0f);
}

TEST_CASE("mediapipe: a CMU walk written as a take reads back (both layouts), hip-centred, floor from the feet", "[inputs][mediapipe]") {
  const Clip walk = synthetic::walk_clip();
  std::vector<double> times;
  const std::vector<mediapipe::Landmarks> world = mediapipe::landmarks_from_clip(walk, 30.0, &times);
  REQUIRE(world.size() == 61);
  for (auto layout : {mediapipe::Layout::kJsonLines, mediapipe::Layout::kFramesArray}) {
    const bool lines = layout == mediapipe::Layout::kJsonLines;
    const fs::path p = scratch(lines ? "walk.jsonl" : "walk.json");
    mediapipe::write_mediapipe(p.string(), world, times, layout);
    mediapipe::MediaPipeOptions o;
    if (!lines) o.rate = 30.0;  // the frames array is untimed
    const mediapipe::Take t = mediapipe::read_mediapipe(p.string(), o);
    CHECK(t.layout == (lines ? "json-lines" : "frames-array"));
    CHECK(t.timed == lines);
    CHECK(t.hip_centred);
    CHECK(t.floor_from_feet);
    REQUIRE(t.size() == world.size());
    CHECK(t.rate == Approx(30.0).epsilon(1e-6));
    double worst = 0, lowest = 1e9;
    for (std::size_t k = 0; k < world.size(); ++k) {
      CHECK(t.frames[k].time == Approx(times[k]).margin(1e-6));
      const Eigen::Vector3d hips = 0.5 * (world[k][kMpLeftHip] + world[k][kMpRightHip]);
      const Eigen::Vector3d hips_read = 0.5 * (t.landmarks[k][kMpLeftHip] + t.landmarks[k][kMpRightHip]);
      CHECK(std::abs(hips_read.x()) < 1e-6);
      CHECK(std::abs(hips_read.z()) < 1e-6);
      double low = 1e9;
      for (int i = 0; i < 33; ++i) {
        worst = std::max(worst, ((t.landmarks[k][i] - hips_read) - (world[k][i] - hips)).norm());
        if (i >= kMpLeftAnkle) low = std::min(low, t.landmarks[k][i].y());
      }
      lowest = std::min(lowest, std::abs(low));
      CHECK(std::abs(low) < 1e-9);  // the lowest foot landmark is on y = 0
      if (lines) CHECK(t.confidence[k][0] == Approx(0.99f));
    }
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("mediapipe: the map's 15 joints sit where the CMU map puts them (same pose, through FK)", "[inputs][mediapipe]") {
  const Clip walk = synthetic::walk_clip();
  const JointMap cmu = cmu_map(walk.skeleton);
  const MediaPipePoseMap mp = mediapipe_pose_map();
  double worst[kTrackerJointCount] = {};
  for (int k = 0; k < walk.frame_count(); k += 10) {
    TrackerFrame a, b;
    pose_to_tracker(walk.skeleton, walk.frames[k], cmu, 0.0, a);
    const mediapipe::Landmarks lm = mediapipe::landmarks_from_pose(walk.skeleton, walk.frames[k]);
    mp.apply(lm.data(), nullptr, 0.0, b);
    for (int j = 0; j < kTrackerJointCount; ++j) worst[j] = std::max(worst[j], (a.position[j] - b.position[j]).norm());
  }
  std::string text;
  for (int j = 0; j < kTrackerJointCount; ++j) text += std::string(" ") + tracker_joint_name(j) + " " + std::to_string(worst[j]);
  WARN("mediapipe map vs cmu map, worst distance per joint (m):" << text);
  for (int j = 0; j < kTrackerJointCount; ++j) {
    INFO(tracker_joint_name(j) << ": " << worst[j] << " m");
    // shoulders, elbows, hips, knees, feet, head are the same points; neck, torso, hands are
    // means of neighbouring landmarks (measured on the synthetic skeleton: neck 0.030 m, torso
    // 0.020 m, hands 0.015 m)
    CHECK(worst[j] < 0.05);
    if (j == kHead || j == kLeftShoulder || j == kLeftElbow || j == kLeftHip || j == kLeftKnee || j == kLeftFoot)
      CHECK(worst[j] < 1e-9);
  }
}

TEST_CASE("mediapipe: malformed input is a puppetry::Error naming the file and line, frame or landmark", "[inputs][mediapipe][errors]") {
  const std::string good = "{\"time\":0,\"world_landmarks\":" + pose_text() + "}\n";
  CHECK(error_of(good).empty());
  struct Case {
    std::string text, expect;
  };
  const Case cases[] = {
      {"", "take.json: empty file"},
      {"42", "take.json:1: not MediaPipe JSON"},
      {good + good + "{\"time\":0.1,\"world_landmarks\":[1,2}\n", "take.json:3: bad JSON"},
      {good + "{\"time\":0.2,\"world_landmarks\":" + pose_text(32, "") + "}\n", "take.json:2: bad JSON"},
      {"{\"time\":0,\"world_landmarks\":[[0,0,0]]}\n", "take.json:1: a pose has 33 landmarks, found 1"},
      {"{\"time\":0,\"world_landmarks\":" + pose_text(25, "[0,\"a\",0]") + "}\n", "take.json:1, landmark 'left_knee' (25): y is not a number"},
      {"{\"time\":0,\"world_landmarks\":" + pose_text(13, "[0,1]") + "}\n", "landmark 'left_elbow' (13): expected [x,y,z]"},
      {"{\"time\":0,\"world_landmarks\":" + pose_text(0, "[320,240,0.1]") + "}\n", "landmark 'nose' (0): coordinate beyond 10 m"},
      {"{\"time\":0,\"world_landmarks\":" + pose_text(3, "{\"x\":0,\"y\":0}") + "}\n", "landmark 'left_eye_outer' (3): no 'z'"},
      {"{\"time\":0,\"world_landmarks\":" + pose_text(4, "[0,0,0,\"v\"]") + "}\n", "visibility is not a number"},
      {"{\"time\":0,\"world_landmarks\":" + pose_text(5, "[0,0,1e400]") + "}\n", "take.json:1"},
      {good + "{\"time\":-1,\"world_landmarks\":" + pose_text() + "}\n", "take.json:2: time -1.000000 s is below"},
      {"{\"time\":0,\"landmarks\":" + pose_text() + "}\n", "take.json:1: 'landmarks' are normalised image coordinates"},
      {"{\"time\":0}\n", "take.json:1: no 'world_landmarks'"},
      {"[1]", "take.json: frame 0: a frame is an array of 33 landmarks or an object"},
      {"[" + pose_text() + ",{\"world_landmarks\":" + pose_text() + "}]", "take.json: frame 1: frames mix"},
      {"[" + pose_text() + "," + pose_text(30, "null") + "]", "take.json: frame 1, landmark 'right_heel' (30)"},
      {"[{\"time\":0,\"world_landmarks\":" + pose_text() + "},{\"world_landmarks\":" + pose_text() + "}]", "some frames have a timestamp and others not"},
      {"{\"time\":0,\"world_landmarks\":[]}\n", "take.json: no frame with landmarks"},
      {"[]", "take.json: the array holds no frames"},
      {"{\"time\":0,\"world_landmarks\":" + pose_text() + "}\n[1]\n", "take.json:2: a JSON-lines frame is an object"},
  };
  for (const Case& c : cases) {
    INFO(c.text.substr(0, 120));
    const std::string e = error_of(c.text);
    INFO("error: " << e);
    CHECK(e.find(c.expect) != std::string::npos);
  }
  CHECK_THROWS_WITH(mediapipe::read_mediapipe("/nonexistent/take.json"), Catch::Contains("/nonexistent/take.json: cannot open"));
}

TEST_CASE("mediapipe: several poses per frame are bodies of one instant, visibility and presence become confidence", "[inputs][mediapipe]") {
  const std::string two = "[" + pose_text() + "," + pose_text() + "]";
  const std::string text = "{\"timestamp_ms\":0,\"world_landmarks\":" + two + "}\n{\"timestamp_ms\":40,\"world_landmarks\":" +
                           pose_text(27, "{\"x\":0,\"y\":0.8,\"z\":0,\"visibility\":0.3,\"presence\":0.6}") + "}\n";
  const mediapipe::Take t = mediapipe::parse_mediapipe_text(text, "two.jsonl");
  REQUIRE(t.size() == 3);
  CHECK(t.bodies == std::vector<int>{0, 1, 0});
  CHECK(t.frames[0].time == t.frames[1].time);
  CHECK(t.frames[2].time == Approx(0.04));
  CHECK(t.confidence[2][kMpLeftAnkle] == Approx(0.3f));
  CHECK(t.frames[2].confidence[kLeftFoot] == Approx(0.3f));
  CHECK(t.frames[2].confidence[kRightFoot] == 1.0f);
}

TEST_CASE("mediapipe: the real BlazePose squat file (65 frames at 5 fps, y down, hip-centred)", "[inputs][mediapipe][data]") {
  const fs::path file = puppetry_test::data_dir() / "mediapipe" / "pose_squats_3d.full.json";
  const fs::path path = fs::exists(file) ? file : fs::path();
  PUPPETRY_REQUIRE_DATA(path, "../shared/data/mediapipe/pose_squats_3d.full.json");
  const mediapipe::Take t = mediapipe::read_mediapipe(path.string());
  CHECK(t.layout == "frames-array");
  REQUIRE(t.size() == 65);
  CHECK(t.rate == 5.0);
  CHECK(t.hip_centred);
  CHECK(t.floor_from_feet);
  CHECK(t.frames.back().time == Approx(64 / 5.0));
  double hip_max = 0, hip_min = 1e9, head_max = 0;
  for (const auto& f : t.frames) {
    for (int j = 0; j < kTrackerJointCount; ++j) REQUIRE(f.position[j].allFinite());
    const double hip = 0.5 * (f.position[kLeftHip].y() + f.position[kRightHip].y());
    hip_max = std::max(hip_max, hip);
    hip_min = std::min(hip_min, hip);
    head_max = std::max(head_max, f.position[kHead].y());
    CHECK(f.position[kHead].y() > f.position[kTorso].y());  // +Y up
    CHECK(f.position[kTorso].y() > f.position[kLeftKnee].y());
  }
  WARN("real squats: hips height " << hip_min << " .. " << hip_max << " m over the floor, head up to " << head_max << " m");
  // README: hips-to-ankles 0.75 m standing, 0.45 m down (ankles ~0.07 m over the lowest foot point)
  CHECK(hip_max > 0.7);
  CHECK(hip_max < 1.1);
  CHECK(hip_min < hip_max - 0.2);  // the squats go down
  CHECK(hip_min > 0.3);
  CHECK(head_max > 1.2);
  CHECK(head_max < 2.0);
  // A person facing the camera: their left (the image's right) is +X, the nose in front (+Z).
  const auto& lm = t.landmarks.front();
  CHECK(lm[kMpLeftShoulder].x() > lm[kMpRightShoulder].x());
  CHECK(lm[kMpNose].z() > 0.5 * (lm[kMpLeftEar].z() + lm[kMpRightEar].z()));
  // Through the dispatcher, the follower and the resampler: 30 Hz, about 12.8 s, all finite.
  const trackers::TrackerTake tt = trackers::read_tracker_file("mediapipe", path.string());
  FrameSequence seq = tt.sequence();
  FollowedBody<FrameSequence> one(seq);
  NormalisedSource<FollowedBody<FrameSequence>> in(one);
  const std::vector<TrackerFrame> out = read_all(in);
  CHECK(out.size() >= 380);
  CHECK(out.size() <= 390);
  for (const auto& f : out)
    for (int j = 0; j < kTrackerJointCount; ++j) REQUIRE(f.position[j].allFinite());
  // The pixel file beside it is refused with a clear message.
  const fs::path pixels = puppetry_test::data_dir() / "mediapipe" / "pose_squats.full.json";
  if (fs::exists(pixels))
    CHECK_THROWS_WITH(mediapipe::read_mediapipe(pixels.string()), Catch::Contains("coordinate beyond 10 m"));
}
