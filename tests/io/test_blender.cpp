// Optional: Debian's Blender imports a BVH written by puppetry (headless, `blender -b --python`);
// checks bone and frame counts and joint positions on three frames. Skipped without blender.
#include <adapters/asf/asf.hpp>
#include <adapters/bvh/bvh.hpp>

#include <catch2/catch.hpp>

#include "test_data.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace puppetry;
namespace fs = std::filesystem;

namespace {

bool have_blender() { return std::system("command -v blender >/dev/null 2>&1") == 0; }

using puppetry_test::run_capture;  // tests/support/test_text.hpp

}  // namespace

TEST_CASE("Blender imports puppetry's BVH with all bones and frames", "[io][bvh][blender]") {
  if (!have_blender()) {
    WARN("SKIPPED: blender not installed (Debian: apt-get install blender)");
    return;
  }
  const fs::path dir = fs::temp_directory_path() / "puppetry_test_blender";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Clip clip;
  const fs::path cmu = puppetry_test::cmu_dir();
  if (!cmu.empty()) {
    const asf::Asf a = asf::read_asf((cmu / "16" / "16.asf").string());
    clip = asf::read_amc(a, (cmu / "16" / "16_35.amc").string());
  } else {  // a small authored clip
    clip.name = "authored";
    clip.fps = 30;
    clip.skeleton.add("hips", -1, Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0.3, 0));
    clip.skeleton.add("spine", 0, Eigen::Vector3d(0, 0.3, 0), Eigen::Vector3d(0, 0.4, 0));
    clip.skeleton.add("leg", 0, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, -0.9, 0));
    for (int f = 0; f < 20; ++f) {
      Pose p(3);
      p.root = Eigen::Vector3d(0.01 * f, 1, 0);
      p.local[1] = Eigen::AngleAxisd(0.05 * f, Eigen::Vector3d::UnitX());
      clip.frames.push_back(p);
    }
  }
  const std::string bvh_path = (dir / "clip.bvh").string();
  bvh::write_bvh(bvh_path, clip);
  // Expected joint positions (centimetres, BVH axes) on the first, middle and last frames.
  const std::string expect_path = (dir / "expect.txt").string();
  {
    std::ofstream e(expect_path);
    const int n = clip.frame_count();
    for (int f : {0, n / 2, n - 1}) {
      const auto p = global_positions(clip.skeleton, clip.frames[f]);
      for (int j = 0; j < clip.skeleton.size(); ++j)
        e << f << " " << clip.skeleton.names[j] << " " << 100 * p[j].x() << " " << 100 * p[j].y() << " " << 100 * p[j].z() << "\n";
    }
  }
  const std::string export_path = (dir / "exported_by_blender.bvh").string();
  const std::string script = std::string(PUPPETRY_SOURCE_DIR) + "/tests/io/blender_import.py";
  const std::string cmd = "blender -b --factory-startup --python-exit-code 3 --python '" + script + "' -- '" + bvh_path +
                          "' " + std::to_string(clip.skeleton.size()) + " " + std::to_string(clip.frame_count()) + " '" + expect_path + "' '" + export_path + "' 2>&1";
  int rc = 0;
  const std::string out = run_capture(cmd, rc);
  INFO(out);
  CHECK(rc == 0);
  CHECK(out.find("PUPPETRY_BLENDER_OK") != std::string::npos);
  const auto at = out.find("PUPPETRY_BLENDER joints checked");
  if (at != std::string::npos) WARN(out.substr(at, out.find('\n', at) - at));

  // The BVH Blender wrote back (another tool's file: 6 channels on every joint, Blender's Z-up
  // axes, Blender units = the centimetres imported) reads into the same motion: every joint
  // within 1 mm on every frame once Blender's axes (x, -z, y) are mapped back.
  REQUIRE(fs::exists(export_path));
  const bvh::BvhFile back = bvh::read_bvh_file(export_path);
  const Clip& b = back.clip;
  REQUIRE(b.skeleton.size() == clip.skeleton.size());
  REQUIRE(b.frame_count() >= clip.frame_count());
  CHECK(b.fps == Approx(clip.fps));
  double worst = 0;
  for (int f = 0; f < clip.frame_count(); ++f) {
    const auto pa = global_positions(clip.skeleton, clip.frames[f]);
    const auto pb = global_positions(b.skeleton, b.frames[f]);
    for (int j = 0; j < clip.skeleton.size(); ++j) {
      const Eigen::Vector3d& q = pb[b.skeleton.at(clip.skeleton.names[j])];
      worst = std::max(worst, (pa[j] - Eigen::Vector3d(q.x(), q.z(), -q.y())).norm());
    }
  }
  CHECK(worst < 1e-3);
  std::string head;
  {
    std::ifstream in(export_path);
    std::string l;
    for (int k = 0; k < 6 && std::getline(in, l); ++k) head += l + "\n";
  }
  WARN("Blender's own BVH export read back: worst joint difference " << worst
       << " m, non-root translation channels vary by " << back.max_translation_change << " m; it starts:\n" << head);
  fs::remove_all(dir);
}
