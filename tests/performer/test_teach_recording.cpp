// The teach step's recording: written in the recording format, read back as examples.
#include <adapters/performer/teach_recording.hpp>
#include <adapters/performer/kinect_eval.hpp>

#include <catch2/catch.hpp>

#include <filesystem>

using namespace puppetry;

TEST_CASE("teach recording: write, read back, add as examples of its motion", "[performer]") {
  std::vector<TrackerFrame> frames;
  for (int k = 0; k < 60; ++k) {
    TrackerFrame f;
    f.time = k / 30.0;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      f.position[j] = Eigen::Vector3d(0.1 * (j % 3) - 0.1, 0.1 * j, 2.0 + 0.01 * std::sin(k * 0.3 + j));
      f.confidence[j] = 1.0f;
    }
    f.position[kLeftHip].x() = 0.1;
    f.position[kRightHip].x() = -0.1;
    f.position[kLeftShoulder].x() = 0.2;
    f.position[kRightShoulder].x() = -0.2;
    frames.push_back(f);
  }
  const auto path = (std::filesystem::temp_directory_path() / "puppetry_teach_run.jsonl").string();
  performer::write_teach_recording(path, "run_forward", frames);
  const auto rec = recording::read_recording(path);
  CHECK(performer::teach_motion(rec.header) == "run_forward");
  CHECK(rec.frames.size() == frames.size());
  MotionDatabase<HeadingFeatures> db(puppet_motions(), HeadingFeatures(1));
  PerformerInput input;
  const auto added = performer::add_teach_recording(db, path, input);
  REQUIRE(added.size() == 1);
  CHECK(db.clips[static_cast<std::size_t>(added[0])].motion == db.motion_index("run_forward"));
  std::filesystem::remove(path);
}
