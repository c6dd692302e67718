// BVH writer and reader: channel orders and subsets, End Sites, 6-channel joints, files in the
// styles of other tools, units, and exact round trips of puppetry clips.
#include <adapters/bvh/bvh.hpp>

#include "io_samples.hpp"

#include <catch2/catch.hpp>

#include "test_text.hpp"

#include <filesystem>
#include <random>
#include <sstream>

using namespace puppetry;
using namespace puppetry_test;

namespace {

Eigen::Quaterniond rot(int axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::Unit(axis)));
}

bvh::BvhFile bvh_from(const std::string& s, bvh::ReadOptions opt = {}) { return bvh::parse_bvh_text(s, "test.bvh", opt); }

Clip random_clip(int joints, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Clip c;
  c.name = "random";
  c.fps = 30;
  c.skeleton.add("root", -1, Eigen::Vector3d(0, 1, 0));
  for (int j = 1; j < joints; ++j) {
    std::uniform_int_distribution<int> par(0, j - 1);
    const Eigen::Vector3d off(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
    c.skeleton.add("j" + std::to_string(j), par(rng), off, Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)));
  }
  // Inner joints' tips follow the BVH convention (first child's offset), leaves keep theirs.
  for (int j = 0; j < joints; ++j) {
    const auto k = c.skeleton.children(j);
    if (!k.empty()) c.skeleton.tips[j] = c.skeleton.offsets[k.front()];
  }
  for (int f = 0; f < frames; ++f) {
    Pose p(joints);
    p.root = Eigen::Vector3d(u(rng), 1 + 0.1 * u(rng), u(rng));
    for (int j = 0; j < joints; ++j) p.local[j] = Eigen::Quaterniond::UnitRandom();
    // include exact gimbal-lock poses (Ry = +-90 deg)
    if (f == 1) p.local[0] = rot(1, 90) * rot(0, 20);
    if (f == 2) p.local[0] = rot(2, 30) * rot(1, -90);
    c.frames.push_back(p);
  }
  return c;
}

}  // namespace

TEST_CASE("BVH read: hierarchy, channel order Z X Y, subsets, End Sites, units", "[io][bvh]") {
  const bvh::BvhFile b = bvh_from(io_samples::kBvh);
  const Clip& c = b.clip;
  REQUIRE(c.skeleton.size() == 4);
  CHECK(c.skeleton.names == std::vector<std::string>{"Hips", "Spine", "Head", "LeftUpLeg"});
  CHECK(c.skeleton.parents == std::vector<int>{-1, 0, 1, 0});
  CHECK(c.fps == 30.0);  // 1/0.0333333 snapped
  CHECK(b.frame_time == Approx(0.0333333));
  CHECK(c.name == "test");
  // Centimetres by default.
  CHECK((c.skeleton.offsets[0] - Eigen::Vector3d(0, 0.9, 0)).norm() < 1e-12);
  CHECK((c.skeleton.offsets[2] - Eigen::Vector3d(0, 0.5, 0)).norm() < 1e-12);
  // End Sites become tips; the inner joint Spine's tip is its first child's offset.
  CHECK((c.skeleton.tips[2] - Eigen::Vector3d(0, 0.2, 0)).norm() < 1e-12);
  CHECK((c.skeleton.tips[3] - Eigen::Vector3d(0, -0.45, 0)).norm() < 1e-12);
  CHECK((c.skeleton.tips[1] - Eigen::Vector3d(0, 0.5, 0)).norm() < 1e-12);
  CHECK((c.skeleton.tips[0] - Eigen::Vector3d(0, 0.1, 0)).norm() < 1e-12);
  REQUIRE(c.frame_count() == 2);
  // Root position channels are Pose::root.
  CHECK((c.frames[0].root - Eigen::Vector3d(0.1, 0.9, 0)).norm() < 1e-12);
  CHECK((c.frames[1].root - Eigen::Vector3d(0.2, 0.91, 0.05)).norm() < 1e-12);
  // Rotations in listed order, first leftmost: Zrotation Xrotation Yrotation = Rz*Rx*Ry.
  CHECK(same_rotation(c.frames[1].local[0], rot(2, 90)));
  CHECK(same_rotation(c.frames[0].local[1], rot(2, 30) * rot(0, 20) * rot(1, 10)));
  CHECK(same_rotation(c.frames[0].local[2], rot(0, 5)));
  CHECK(same_rotation(c.frames[1].local[2], rot(0, -5)));
  CHECK(same_rotation(c.frames[0].local[3], Eigen::Quaterniond::Identity()));  // 0 channels
  CHECK(b.channels[2] == std::vector<bvh::Channel>{bvh::Channel::Xrotation});

  // Scale: explicit metres, and the human-size guess.
  const Clip m = bvh_from(io_samples::kBvh, {1.0}).clip;
  CHECK(m.skeleton.offsets[0].y() == Approx(90.0));
  const bvh::BvhFile g = bvh_from(io_samples::kBvh, {0.0});
  CHECK(g.scale == 0.01);  // 125 units tall: 1.25 m in centimetres
  CHECK(bvh::guess_scale(1.7) == 1.0);
  CHECK(bvh::guess_scale(1700) == 0.001);
  CHECK(bvh::guess_scale(67) == 0.0254);
  CHECK(bvh::guess_scale(31) == Approx(0.0254 / 0.45));
}

TEST_CASE("BVH read: 6-channel joints, MotionBuilder/Blender/CMU styles, CRLF", "[io][bvh]") {
  // MotionBuilder style: Hips root, every joint with 6 channels, braces on the name line, CRLF.
  const std::string mb =
      "HIERARCHY\r\nROOT Hips {\r\n  OFFSET 0.00 0.00 0.00\r\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\r\n"
      "  JOINT LeftUpLeg {\r\n    OFFSET 9.0 0.0 0.0\r\n"
      "    CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\r\n"
      "    End Site {\r\n      OFFSET 0 -40 0\r\n    }\r\n  }\r\n}\r\n"
      "MOTION\r\nFrames: 3\r\nFrame Time: 0.033333\r\n"
      "0 95 0 0 0 0 10 0 0 0 0 45\r\n"
      "1 95 0 0 0 0 10 0 0 0 0 40\r\n"
      "2 95 0 0 0 0 10.5 0 0 0 0 35\r\n";
  const bvh::BvhFile b = bvh_from(mb);
  REQUIRE(b.clip.skeleton.size() == 2);
  CHECK(b.clip.fps == 30.0);
  // Position channels on a non-root joint replace OFFSET (frame 0's value becomes the offset).
  CHECK((b.clip.skeleton.offsets[1] - Eigen::Vector3d(0.1, 0, 0)).norm() < 1e-12);
  CHECK(b.max_translation_change == Approx(0.005));
  CHECK(same_rotation(b.clip.frames[2].local[1], rot(0, 35)));

  // CMU-style conversion: ASF-unit offsets, a frame time with a leading dot, zero-length joints,
  // "Frames:" and "Frame Time:" with odd spacing and tabs.
  const std::string cmu =
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
      "\tJOINT LHipJoint\n\t{\n\t\tOFFSET 0 0 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n"
      "\t\tJOINT LeftUpLeg\n\t\t{\n\t\t\tOFFSET 1.36306 -1.79463 0.83929\n\t\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n"
      "\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 2.44 -6.7 0\n\t\t\t}\n\t\t}\n\t}\n}\n"
      "MOTION\nFrames:\t1\nFrame Time:\t.0083333\n9.37 17.8 -17.4 -3.3 5.2 -5.7 0 0 0 5.3 8.7 -25.6\n";
  const bvh::BvhFile c = bvh_from(cmu, {0.0254 / 0.45});
  CHECK(c.clip.fps == 120.0);
  CHECK(c.clip.skeleton.names[2] == "LeftUpLeg");
  CHECK(c.clip.frames[0].root.y() == Approx(17.8 * 0.0254 / 0.45));

  // Blender style: root X Y Z rotation order, metres, lots of decimals, names with dots.
  const std::string blender =
      "HIERARCHY\nROOT pelvis\n{\n  OFFSET 0.000000 0.950000 0.000000\n"
      "  CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n"
      "  JOINT thigh.L\n  {\n    OFFSET 0.090000 0.000000 0.000000\n    CHANNELS 3 Xrotation Yrotation Zrotation\n"
      "    End Site\n    {\n      OFFSET 0.000000 -0.450000 0.000000\n    }\n  }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.041667\n0.000000 0.950000 0.000000 10.000000 20.000000 30.000000 0.0 0.0 0.0\n";
  const bvh::BvhFile d = bvh_from(blender, {1.0});
  CHECK(d.clip.fps == 24.0);
  CHECK(d.clip.skeleton.names[1] == "thigh.L");
  CHECK(same_rotation(d.clip.frames[0].local[0], rot(0, 10) * rot(1, 20) * rot(2, 30)));
  CHECK(bvh_from(blender, {0.0}).scale == 1.0);
}

TEST_CASE("BVH write then read reproduces a clip (random skeletons, gimbal lock)", "[io][bvh]") {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Clip c = random_clip(12, 20, seed);
    std::ostringstream o;
    bvh::write_bvh(o, c);
    const bvh::BvhFile b = bvh_from(o.str());
    const Clip& r = b.clip;
    REQUIRE(r.skeleton.size() == c.skeleton.size());
    CHECK(r.fps == c.fps);
    REQUIRE(r.frame_count() == c.frame_count());
    for (int j = 0; j < c.skeleton.size(); ++j) {
      const int k = r.skeleton.at(c.skeleton.names[j]);
      const int cp = c.skeleton.parents[j];
      CHECK(r.skeleton.parents[k] == (cp < 0 ? -1 : r.skeleton.at(c.skeleton.names[cp])));
      CHECK((r.skeleton.offsets[k] - c.skeleton.offsets[j]).norm() < 1e-7);
      CHECK((r.skeleton.tips[k] - c.skeleton.tips[j]).norm() < 1e-7);
    }
    double worst_rot = 0, worst_pos = 0;
    for (int f = 0; f < c.frame_count(); ++f) {
      worst_pos = std::max(worst_pos, (r.frames[f].root - c.frames[f].root).norm());
      for (int j = 0; j < c.skeleton.size(); ++j) {
        const int k = r.skeleton.at(c.skeleton.names[j]);
        worst_rot = std::max(worst_rot, c.frames[f].local[j].angularDistance(r.frames[f].local[k]));
      }
    }
    CHECK(worst_pos < 1e-7);
    CHECK(worst_rot < 1e-6);
  }
}

TEST_CASE("BVH writer: angles stay continuous across frames", "[io][bvh]") {
  Clip c;
  c.name = "spin";
  c.fps = 30;
  c.skeleton.add("root", -1, Eigen::Vector3d::Zero());
  c.skeleton.add("arm", 0, Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 1, 0));
  for (int f = 0; f < 40; ++f) {
    Pose p(2);
    p.local[0] = rot(1, 20.0 * f);  // yaw through several turns
    p.local[1] = rot(2, 170.0 + 2.0 * f);
    c.frames.push_back(p);
  }
  std::ostringstream o;
  bvh::write_bvh(o, c);
  std::istringstream in(o.str());
  std::string line;
  while (std::getline(in, line) && line.rfind("Frame Time", 0) != 0) {
  }
  std::vector<std::vector<double>> v;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> row;
    double x;
    while (ls >> x) row.push_back(x);
    v.push_back(row);
  }
  REQUIRE(v.size() == 40);
  double max_step = 0;
  for (std::size_t f = 1; f < v.size(); ++f)
    for (std::size_t k = 3; k < v[f].size(); ++k) max_step = std::max(max_step, std::abs(v[f][k] - v[f - 1][k]));
  CHECK(max_step < 25.0);  // no 360-degree jumps
  const Clip r = bvh_from(o.str()).clip;
  for (int f = 0; f < 40; ++f) CHECK(same_rotation(r.frames[f].local[1], c.frames[f].local[1], 1e-9));
}

TEST_CASE("BVH write to a file and read back, names are made BVH-safe", "[io][bvh]") {
  Clip c = random_clip(3, 2, 7);
  c.skeleton.names[1] = "left arm";
  const auto dir = std::filesystem::temp_directory_path() / "puppetry_test_bvh";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "named.bvh").string();
  bvh::write_bvh(path, c);
  const Clip r = bvh::read_bvh(path);
  CHECK(r.name == "named");
  CHECK(r.skeleton.find("left_arm") >= 0);
  CHECK_THROWS_WITH(bvh::write_bvh("/nonexistent/dir/x.bvh", c), Catch::Contains("cannot open"));
  Clip bad = c;
  bad.frames[0].root.x() = std::nan("");
  std::ostringstream o;
  CHECK_THROWS_AS(bvh::write_bvh(o, bad), Error);
  std::filesystem::remove_all(dir);
}
