#include <adapters/recording/recording.hpp>

#include <catch2/catch.hpp>

#include "test_text.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

using namespace puppetry;
using namespace puppetry_test;
using namespace puppetry::recording;

namespace {
std::vector<TrackerFrame> random_frames(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::uniform_real_distribution<float> c(0.0f, 1.0f);
  std::vector<TrackerFrame> v;
  double t = 0.0;
  for (int k = 0; k < n; ++k) {
    TrackerFrame f;
    t += 1.0 / 30.0 + u(rng) * 1e-3;
    f.time = t;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      f.position[j] = Eigen::Vector3d(u(rng), u(rng) * 1e-7, std::ldexp(u(rng), -40));
      f.confidence[j] = (j == 3) ? 0.0f : c(rng);
    }
    v.push_back(f);
  }
  return v;
}

const std::string kHeader15 = header_line(Header{});

std::string frame_text(double t) {
  TrackerFrame f;
  f.time = t;
  for (int j = 0; j < kTrackerJointCount; ++j) f.confidence[j] = 1.0f;
  std::string s;
  frame_line(s, f);
  return s;
}
}  // namespace

TEST_CASE("recording: header has the documented shape", "[inputs][recording]") {
  Header h;
  h.source = "test \"quoted\"";
  h.has_floor = true;
  h.floor = Eigen::Vector4d(0.0, 0.99, 0.1, 1.2);
  const std::string s = header_line(h);
  CHECK(s.rfind("{\"format\":\"puppetry-recording\",\"version\":1,\"joint_set\":\"tracker15\",\"joints\":[\"head\",", 0) == 0);
  const auto j = nlohmann::json::parse(s);
  CHECK(j["parents"].size() == 15);
  CHECK(j["rate"] == 30.0);
  CHECK(s.find("\"rate\":30.0,") != std::string::npos);
  CHECK(j["floor"].size() == 4);
  CHECK(j["source"] == "test \"quoted\"");
}

TEST_CASE("recording: record then play back is bit-identical", "[inputs][recording]") {
  const auto frames = random_frames(200, 7);
  std::vector<Eigen::Quaterniond> q(kTrackerJointCount);
  for (int j = 0; j < kTrackerJointCount; ++j) q[j] = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * j + 1e-9, Eigen::Vector3d(1, 2, 3).normalized()));
  const auto path = temp_file("roundtrip.jsonl").string();
  {
    Header h;
    h.source = "unit test";
    h.has_floor = true;
    h.floor = Eigen::Vector4d(0.01, 0.999, -0.1 / 3.0, 1.0 / 7.0);
    Recorder rec(path, h);
    for (std::size_t k = 0; k < frames.size(); ++k) rec.write(frames[k], k % 2 ? q.data() : nullptr, static_cast<int>(k % 3));
  }
  RecordingSource src(path);
  STATIC_REQUIRE(is_skeleton_source_v<RecordingSource>);
  CHECK(src.header().has_floor);
  CHECK(src.header().floor[3] == 1.0 / 7.0);
  CHECK(src.header().floor[2] == -0.1 / 3.0);
  CHECK(src.joints().joints == tracker_joint_set().joints);
  CHECK(src.joints().parents == tracker_joint_set().parents);
  TrackerFrame f;
  std::size_t k = 0;
  while (src.next(f)) {
    REQUIRE(k < frames.size());
    CHECK(std::memcmp(&f.time, &frames[k].time, sizeof(double)) == 0);
    CHECK(f.joint_count == frames[k].joint_count);
    bool same = true;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      same &= std::memcmp(f.position[j].data(), frames[k].position[j].data(), 3 * sizeof(double)) == 0;
      same &= std::memcmp(&f.confidence[j], &frames[k].confidence[j], sizeof(float)) == 0;
    }
    CHECK(same);
    CHECK(src.body() == static_cast<int>(k % 3));
    if (k % 2) {
      REQUIRE(src.orientations() != nullptr);
      CHECK(src.orientations()[5].coeffs() == q[5].coeffs());
    } else {
      CHECK(src.orientations() == nullptr);
    }
    ++k;
  }
  CHECK(k == frames.size());
}

TEST_CASE("recording: a recorded source replays through MappedSource", "[inputs][recording]") {
  const auto path = temp_file("v1.jsonl").string();
  Header h;
  h.joints = kinect_v1_map().source;
  h.rate = 30;
  std::vector<TrackerFrame> frames(5);
  for (int k = 0; k < 5; ++k) {
    frames[k].time = k / 30.0;
    frames[k].joint_count = 20;
    for (int j = 0; j < 20; ++j) {
      frames[k].position[j] = Eigen::Vector3d(j, k, 0);
      frames[k].confidence[j] = 1.0f;
    }
  }
  write_recording(path, h, frames);
  RecordingSource src(path);
  MappedSource<RecordingSource> mapped(src);
  TrackerFrame f;
  REQUIRE(mapped.next(f));
  CHECK(f.joint_count == 15);
  CHECK(f.position[kHead].x() == 3);
  const auto r = read_recording(path);
  CHECK(r.frames.size() == 5);
}

TEST_CASE("recording: non-finite coordinates are written as null and read as NaN", "[inputs][recording]") {
  TrackerFrame f;
  f.time = 0.5;
  f.position[2] = Eigen::Vector3d(std::nan(""), 1, 2);
  std::string s;
  frame_line(s, f);
  CHECK(s.find("[null,1.0,2.0]") != std::string::npos);
  const auto path = write_text("nan.jsonl", kHeader15 + "\n" + s + "\n");
  RecordingSource src(path);
  TrackerFrame g;
  REQUIRE(src.next(g));
  CHECK(std::isnan(g.position[2].x()));
  CHECK(!g.tracked(2));
}

TEST_CASE("recording: malformed files give errors naming file and line", "[inputs][recording]") {
  auto expect = [](const std::string& name, const std::string& text, const std::string& where, const std::string& what) {
    const auto path = write_text(name, text);
    INFO(name);
    auto run = [&] {
      RecordingSource src(path);
      TrackerFrame f;
      while (src.next(f)) {
      }
    };
    CHECK_THROWS_WITH(run(), Catch::Contains(path + ":" + where + ":") && Catch::Contains(what));
  };
  const std::string f0 = frame_text(0.0), f1 = frame_text(1.0 / 30);
  expect("empty.jsonl", "", "1", "empty");
  expect("badjson.jsonl", kHeader15 + "\n" + f0 + "\n{\"t\":0.1,\"p\":[\n", "3", "bad JSON");
  expect("notformat.jsonl", "{\"format\":\"bvh\",\"version\":1}\n", "1", "not a puppetry recording");
  std::string v2 = kHeader15;
  v2.replace(v2.find("\"version\":1"), 11, "\"version\":2");
  expect("version.jsonl", v2 + "\n" + f0 + "\n", "1", "unsupported version 2");
  std::string short_frame = f0;
  short_frame.replace(short_frame.find("[0.0,0.0,0.0],"), 14, "");
  expect("count.jsonl", kHeader15 + "\n" + f0 + "\n" + short_frame + "\n", "3", "wrong joint count: 14 positions for 15 joints");
  std::string nonnum = f1;
  nonnum.replace(nonnum.find("[0.0,0.0,0.0]"), 13, "[0,\"a\",0]");
  expect("nonnumeric.jsonl", kHeader15 + "\n" + f0 + "\n\n" + nonnum + "\n", "4", "not [x,y,z] of numbers");
  std::string not_t = f0;
  not_t.replace(not_t.find("\"t\""), 3, "\"time\"");
  expect("missing_t.jsonl", kHeader15 + "\n" + not_t + "\n", "2", "no \"t\"");
  expect("backwards.jsonl", kHeader15 + "\n" + f1 + "\n" + f0 + "\n", "3", "time goes backwards");
  std::string badc = f0;
  badc.replace(badc.find("\"c\":[1.0"), 8, "\"c\":[2.0");
  expect("conf.jsonl", kHeader15 + "\n" + badc + "\n", "2", "outside [0,1]");
  std::string no_joints = kHeader15;
  no_joints.replace(no_joints.find("\"joints\""), 8, "\"names\"");
  expect("nojoints.jsonl", no_joints + "\n", "1", "no \"joints\"");
  std::string bad_parent = kHeader15;
  bad_parent.replace(bad_parent.find("\"parents\":[1"), 12, "\"parents\":[4294967296");
  expect("parent.jsonl", bad_parent + "\n", "1", "parent index 4294967296 is out of range");
  std::string big_body = f0;
  big_body.insert(big_body.size() - 1, ",\"body\":18446744073709551615");
  expect("body.jsonl", kHeader15 + "\n" + big_body + "\n", "2", "not a 32-bit integer");
  std::string bad_rate = kHeader15;
  bad_rate.replace(bad_rate.find("\"rate\":30.0"), 11, "\"rate\":-1.0");
  expect("rate.jsonl", bad_rate + "\n", "1", "rate");
}

TEST_CASE("recording: equal times are allowed, backwards frames can be dropped", "[inputs][recording]") {
  const std::string f0 = frame_text(0.0), f1 = frame_text(1.0 / 30);
  const auto path = write_text("drop.jsonl", kHeader15 + "\r\n" + f0 + "\r\n" + f0 + "\r\n" + f1 + "\r\n" + f0 + "\r\n" + f1 + "\r\n");
  RecordingSource::Options o;
  o.backwards = RecordingSource::Backwards::kDrop;
  RecordingSource src(path, o);
  TrackerFrame f;
  int n = 0;
  while (src.next(f)) ++n;
  CHECK(n == 4);
  CHECK(src.dropped() == 1);
}

#include <adapters/datasets/datasets.hpp>
#include <test_data.hpp>

TEST_CASE("recording: real UTKinect and MSR frames round-trip bit-identically", "[inputs][recording][data]") {
  const auto dir = puppetry_test::kinect_dir();
  PUPPETRY_REQUIRE_DATA(dir, "Kinect recordings");
  for (const auto& d : {datasets::read_utkinect((dir / "utkinect_action3d" / "joints_s02_e01.txt").string()),
                        datasets::read_msr_action3d((dir / "msr_action3d" / "a16_s03_e02_skeleton3D.txt").string())}) {
    INFO(d.path);
    Header h;
    h.joints = d.joints;
    h.rate = d.rate;
    h.source = d.path;
    const auto path = temp_file("real.jsonl").string();
    write_recording(path, h, d.frames);
    const auto r = read_recording(path);
    REQUIRE(r.frames.size() == d.frames.size());
    CHECK(r.header.joints.joints == d.joints.joints);
    bool same = true;
    for (std::size_t k = 0; k < d.size(); ++k) {
      same &= std::memcmp(&r.frames[k].time, &d.frames[k].time, sizeof(double)) == 0;
      for (int j = 0; j < d.frames[k].joint_count; ++j) {
        same &= std::memcmp(r.frames[k].position[j].data(), d.frames[k].position[j].data(), 3 * sizeof(double)) == 0;
        same &= r.frames[k].confidence[j] == d.frames[k].confidence[j];
      }
    }
    CHECK(same);
  }
}

#include <puppetry/input/tracker_normaliser.hpp>

TEST_CASE("recording: several bodies per instant replay through FollowedBody", "[inputs][recording]") {
  const auto path = temp_file("bodies.jsonl").string();
  {
    Recorder rec(path, Header{});
    for (int k = 0; k < 30; ++k) {
      TrackerFrame a, b;
      a.time = b.time = k / 30.0;
      for (int j = 0; j < 15; ++j) {
        a.confidence[j] = b.confidence[j] = 1.0f;
        a.position[j] = Eigen::Vector3d(0.0, 1.0, -2.5);
        b.position[j] = Eigen::Vector3d(1.2, 1.0, -3.0 + 0.01 * k);
      }
      rec.write(k % 2 ? a : b, nullptr, k % 2 ? 4 : 9);
      rec.write(k % 2 ? b : a, nullptr, k % 2 ? 9 : 4);
    }
  }
  RecordingSource src(path);
  FollowedBody<RecordingSource> one(src);
  TrackerFrame f;
  int n = 0;
  while (one.next(f)) {
    CHECK(one.body() == 4);  // the one on the sensor's axis, then the nearest to it
    ++n;
  }
  CHECK(n == 30);
}
