// glTF 2.0 / VRM animation export (examples/adapters/gltf): a clip and the puppet's demo run
// written as .glb and .vrma, read back with TinyGLTF's loader (bones, frames, joint positions and
// root travel against the BVH of the same motion), validated by the Khronos glTF-Validator (npm
// gltf-validator, installed under the build dir; skipped without node/npm) and, when Blender is
// installed, imported by Blender's glTF importer (tests/io/blender_import_gltf.py). The engine
// rigs puppetry-author writes (Mixamo, VRM, Unreal conventions) validate and read back as the
// authored EngineRig; malformed rig files are errors naming the file and the node.
#include <adapters/asf/asf.hpp>
#include <adapters/bvh/bvh.hpp>
#include <adapters/gltf/gltf.hpp>
#include <adapters/gltf/rig.hpp>
#include <author/engine_rig_files.hpp>

#include <puppetry/core/humanoid.hpp>

#include <catch2/catch.hpp>

#include "test_data.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <sys/wait.h>

using namespace puppetry;
namespace fs = std::filesystem;

namespace {

std::string sq(const fs::path& p) { return "'" + p.string() + "'"; }

/// run_capture (tests/support/test_text.hpp) with standard error in the output.
std::string gltf_run_capture(const std::string& cmd, int& rc) { return puppetry_test::run_capture(cmd + " 2>&1", rc); }

bool have(const char* tool) { return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0; }

fs::path out_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("puppetry_test_gltf_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A clip to export: CMU 16_15 (a walk) when the data is there, else a shipped demo clip.
Clip test_clip() {
  const fs::path cmu = puppetry_test::cmu_dir();
  if (!cmu.empty()) {
    const asf::Asf a = asf::read_asf((cmu / "16" / "16.asf").string());
    return asf::read_amc(a, (cmu / "16" / "16_15.amc").string());
  }
  WARN("CMU data not found: exporting the shipped demo clip data/demo/demo_05.amc instead");
  const asf::Asf a = asf::read_asf((puppetry_test::source_dir() / "data" / "demo" / "demo.asf").string());
  return asf::read_amc(a, (puppetry_test::source_dir() / "data" / "demo" / "demo_05.amc").string());
}

tinygltf::Model load(const fs::path& p) {
  tinygltf::TinyGLTF io;
  tinygltf::Model m;
  std::string err, warn;
  const bool ok = io.LoadBinaryFromFile(&m, &err, &warn, p.string());
  INFO(p.string() << ": " << err << warn);
  REQUIRE(ok);
  return m;
}

/// An accessor's floats (tightly packed, as the exporter writes them).
std::vector<float> floats(const tinygltf::Model& m, int accessor, int per_element) {
  const auto& a = m.accessors.at(static_cast<std::size_t>(accessor));
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  const auto& v = m.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const auto& b = m.buffers.at(static_cast<std::size_t>(v.buffer));
  std::vector<float> out(a.count * static_cast<std::size_t>(per_element));
  REQUIRE(v.byteOffset + a.byteOffset + out.size() * 4 <= b.data.size());
  std::memcpy(out.data(), b.data.data() + v.byteOffset + a.byteOffset, out.size() * 4);
  return out;
}

/// The glTF file as a Clip: nodes 0..joints-1 as the skeleton (parents from node children, rest
/// offsets from node translations), frames from the first animation's channels.
Clip clip_from_gltf(const tinygltf::Model& m, int joints) {
  Clip c;
  std::vector<int> parent(static_cast<std::size_t>(joints), -1);
  for (int j = 0; j < joints; ++j)
    for (int k : m.nodes.at(static_cast<std::size_t>(j)).children) parent.at(static_cast<std::size_t>(k)) = j;
  for (int j = 0; j < joints; ++j) {
    const auto& t = m.nodes[static_cast<std::size_t>(j)].translation;
    const Eigen::Vector3d off = t.size() == 3 ? Eigen::Vector3d(t[0], t[1], t[2]) : Eigen::Vector3d::Zero();
    c.skeleton.add(m.nodes[static_cast<std::size_t>(j)].name, parent[static_cast<std::size_t>(j)], off);
  }
  REQUIRE(m.animations.size() == 1);
  const auto& anim = m.animations[0];
  const auto times = floats(m, anim.samplers.at(0).input, 1);
  c.fps = times.size() > 1 ? (times.size() - 1) / static_cast<double>(times.back()) : 30.0;
  c.frames.assign(times.size(), Pose::rest(c.skeleton));
  for (const auto& ch : anim.channels) {
    const auto& s = anim.samplers.at(static_cast<std::size_t>(ch.sampler));
    CHECK(s.input == anim.samplers[0].input);
    CHECK(s.interpolation == "LINEAR");
    REQUIRE(ch.target_node >= 0);
    REQUIRE(ch.target_node < joints);
    if (ch.target_path == "translation") {
      CHECK(ch.target_node == 0);  // root motion on the root only
      const auto v = floats(m, s.output, 3);
      REQUIRE(v.size() == 3 * times.size());
      for (std::size_t k = 0; k < times.size(); ++k) c.frames[k].root = Eigen::Vector3d(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
    } else {
      REQUIRE(ch.target_path == "rotation");
      const auto v = floats(m, s.output, 4);
      REQUIRE(v.size() == 4 * times.size());
      for (std::size_t k = 0; k < times.size(); ++k)
        c.frames[k].local[static_cast<std::size_t>(ch.target_node)] =
            Eigen::Quaterniond(v[4 * k + 3], v[4 * k], v[4 * k + 1], v[4 * k + 2]).normalized();
    }
  }
  return c;
}

/// Horizontal path length of the root.
double root_travel(const Clip& c) {
  double d = 0;
  for (int k = 1; k < c.frame_count(); ++k) {
    Eigen::Vector3d s = c.frames[static_cast<std::size_t>(k)].root - c.frames[static_cast<std::size_t>(k - 1)].root;
    s.y() = 0;
    d += s.norm();
  }
  return d;
}

/// Worst joint position difference (metres) between two clips on the same joint names, every frame.
double worst_joint_difference(const Clip& a, const Clip& b) {
  REQUIRE(a.frame_count() == b.frame_count());
  double worst = 0;
  for (int k = 0; k < a.frame_count(); ++k) {
    const auto pa = global_positions(a.skeleton, a.frames[static_cast<std::size_t>(k)]);
    const auto pb = global_positions(b.skeleton, b.frames[static_cast<std::size_t>(k)]);
    for (int j = 0; j < a.skeleton.size(); ++j) {
      const int i = b.skeleton.find(a.skeleton.names[static_cast<std::size_t>(j)]);
      REQUIRE(i >= 0);
      worst = std::max(worst, (pa[static_cast<std::size_t>(j)] - pb[static_cast<std::size_t>(i)]).norm());
    }
  }
  return worst;
}

/// Checks a .glb export against the BVH of the same motion: bones, frames, joints, root travel.
void check_glb_against_bvh(const fs::path& glb, const fs::path& bvh_path, const Clip& original) {
  const tinygltf::Model m = load(glb);
  const int n = original.skeleton.size();
  CHECK(m.asset.version == "2.0");
  REQUIRE(m.skins.size() == 1);
  CHECK(m.skins[0].joints.size() == static_cast<std::size_t>(n));
  REQUIRE(m.nodes.size() == static_cast<std::size_t>(n) + 1);  // the joints and the body
  CHECK(m.nodes.back().mesh == 0);
  CHECK(m.nodes.back().skin == 0);
  REQUIRE(m.meshes.size() == 1);
  CHECK(m.accessors.at(static_cast<std::size_t>(m.meshes[0].primitives.at(0).attributes.at("POSITION"))).count > 100);
  REQUIRE(m.animations.size() == 1);
  CHECK(m.animations[0].channels.size() == static_cast<std::size_t>(n) + 1);
  const Clip back = clip_from_gltf(m, n);
  const Clip bvh = bvh::read_bvh(bvh_path.string());
  CHECK(back.skeleton.size() == bvh.skeleton.size());
  CHECK(back.frame_count() == original.frame_count());
  CHECK(back.frame_count() == bvh.frame_count());
  CHECK(back.fps == Approx(bvh.fps).epsilon(1e-4));
  const double travel_gltf = root_travel(back), travel_bvh = root_travel(bvh);
  WARN(glb.filename().string() << ": " << back.frame_count() << " frames, " << n << " bones, root travel glTF "
                               << travel_gltf << " m, BVH " << travel_bvh << " m");
  CHECK(std::abs(travel_gltf - travel_bvh) < 0.01);  // issue 14: within 1 cm
  CHECK(worst_joint_difference(back, bvh) < 0.01);   // every joint, every frame, within 1 cm
  CHECK(worst_joint_difference(back, original) < 0.002);
}

/// Checks a .vrma: extension, human bones on the right nodes, hips translation only, bone world
/// rotations equal to the character's.
void check_vrma(const fs::path& vrma, const Clip& original) {
  const tinygltf::Model m = load(vrma);
  REQUIRE(m.extensionsUsed.size() == 1);
  CHECK(m.extensionsUsed[0] == "VRMC_vrm_animation");
  REQUIRE(m.extensions.count("VRMC_vrm_animation") == 1);
  const tinygltf::Value& ext = m.extensions.at("VRMC_vrm_animation");
  CHECK(ext.Get("specVersion").Get<std::string>() == "1.0");
  const tinygltf::Value& hb = ext.Get("humanoid").Get("humanBones");
  REQUIRE(hb.IsObject());
  CHECK(m.meshes.empty());
  // The rest pose stands on the floor: hips at standing height (VRM players scale hips motion by it).
  REQUIRE(m.nodes.at(0).translation.size() == 3);
  CHECK(m.nodes[0].translation[1] > 0.5);
  const HumanoidMap map = humanoid_bones(original.skeleton);
  int mapped = 0;
  for (int j : map) mapped += j >= 0;
  CHECK(hb.Keys().size() == static_cast<std::size_t>(mapped));
  REQUIRE(m.nodes.size() == static_cast<std::size_t>(mapped));
  const Clip back = clip_from_gltf(m, mapped);
  CHECK(back.frame_count() == original.frame_count());
  double worst_deg = 0;
  for (int b = 0; b < kHumanoidBoneCount; ++b) {
    const auto bone = static_cast<HumanoidBone>(b);
    const int joint = map[static_cast<std::size_t>(b)];
    if (joint < 0) continue;
    INFO(humanoid_bone_name(bone));
    REQUIRE(hb.Has(humanoid_bone_name(bone)));
    const int node = hb.Get(humanoid_bone_name(bone)).Get("node").Get<int>();
    REQUIRE(node >= 0);
    REQUIRE(node < mapped);
    CHECK(m.nodes[static_cast<std::size_t>(node)].name == humanoid_bone_name(bone));
    if (humanoid_bone_required(bone)) CHECK(joint >= 0);
    // World rotation of the bone in the .vrma = the character's, on every 10th frame.
    for (int k = 0; k < back.frame_count(); k += 10) {
      std::vector<Eigen::Vector3d> pa(static_cast<std::size_t>(original.skeleton.size())), pb(static_cast<std::size_t>(mapped));
      std::vector<Eigen::Quaterniond> qa(pa.size()), qb(pb.size());
      forward_kinematics(original.skeleton, original.frames[static_cast<std::size_t>(k)], pa.data(), qa.data());
      forward_kinematics(back.skeleton, back.frames[static_cast<std::size_t>(k)], pb.data(), qb.data());
      worst_deg = std::max(worst_deg, qa[static_cast<std::size_t>(joint)].angularDistance(qb[static_cast<std::size_t>(node)]) * 57.2958);
      if (bone == HumanoidBone::hips) CHECK((pa[static_cast<std::size_t>(joint)] - pb[0]).norm() < 0.002);
    }
  }
  CHECK(worst_deg < 0.1);
}

/// <build>/node/node_modules with the npm `packages` installed (npm install --prefix <build>/node,
/// once); empty (and a WARN naming what is missing) when node/npm are absent or the install fails.
fs::path npm_modules(const std::vector<std::string>& packages) {
  if (!have("node") || !have("npm")) {
    WARN("SKIPPED: node/npm not installed (Debian: apt-get install nodejs npm); npm checks not run");
    return {};
  }
  const fs::path prefix = fs::path(PUPPETRY_BINARY_DIR) / "node";
  const fs::path modules = prefix / "node_modules";
  std::string test = "true", names;
  for (const auto& p : packages) {
    test += " && test -f " + sq(modules / p / "package.json");
    names += " " + p;
  }
  fs::create_directories(prefix);
  // ctest may run two cases at once: one npm install at a time (flock, util-linux), the second sees the first's.
  const std::string install = "{ " + test + "; } || npm install --no-audit --no-fund --prefix " + sq(prefix) + names;
  int rc = 0;
  const std::string log = gltf_run_capture(have("flock") ? "flock " + sq(prefix / ".install.lock") + " sh -c \"" + install + "\"" : install, rc);
  for (const auto& p : packages)
    if (rc != 0 || !fs::exists(modules / p / "package.json")) {
      WARN("SKIPPED: npm install" << names << " failed (rc " << rc << "): " << log);
      return {};
    }
  return modules;
}

/// The validator's summary line for each file; empty (and a WARN) when it cannot be run.
std::string validate(const std::vector<fs::path>& files) {
  const fs::path modules = npm_modules({"gltf-validator"});
  if (modules.empty()) return {};
  int rc = 0;
  std::string cmd = "node " + sq(fs::path(PUPPETRY_SOURCE_DIR) / "scripts" / "gltf-validate.js") + " --modules " + sq(modules);
  for (const auto& f : files) cmd += " " + sq(f);
  const std::string out = gltf_run_capture(cmd, rc);
  INFO(out);
  CHECK(rc == 0);
  WARN(out);
  return out;
}

int count_of(const std::string& report, const fs::path& file, const std::string& key) {
  const std::size_t line = report.find(file.string() + ":");
  if (line == std::string::npos) return -1;
  const std::size_t k = report.find(key + "=", line);
  return k == std::string::npos ? -1 : std::atoi(report.c_str() + k + key.size() + 1);
}

std::string extensions_of(const std::string& report, const fs::path& file) {
  const std::size_t line = report.find(file.string() + ":");
  const std::size_t k = report.find("extensions=", line);
  if (line == std::string::npos || k == std::string::npos) return {};
  return report.substr(k + 11, report.find(' ', k) - k - 11);
}

/// Runs the puppet on the shipped demo (data/demo) into `dir`; false (and a WARN) when not built.
bool run_puppet(const fs::path& dir) {
  const fs::path puppet = fs::path(PUPPETRY_BINARY_DIR) / "examples" / "puppet" / "puppetry-puppet";
  if (!fs::exists(puppet)) {
    WARN("SKIPPED: puppetry-puppet not built (" << puppet.string() << ")");
    return false;
  }
  const fs::path src = puppetry_test::source_dir();
  int rc = 0;
  const std::string log = gltf_run_capture(sq(puppet) + " --recording " + sq(src / "data" / "demo" / "performer.jsonl") + " --database " +
                                          sq(src / "data" / "demo" / "INDEX.tsv") + " --out " + sq(dir) + " --quiet",
                                      rc);
  INFO(log);
  REQUIRE(rc == 0);
  return true;
}

}  // namespace

TEST_CASE("a clip exported as glTF reads back with its bones, frames and root travel", "[io][gltf]") {
  const Clip clip = test_clip();
  const fs::path dir = out_dir("clip");
  bvh::write_bvh((dir / "clip.bvh").string(), clip);
  gltf::write_glb((dir / "clip.glb").string(), clip);
  check_glb_against_bvh(dir / "clip.glb", dir / "clip.bvh", clip);
  CHECK(root_travel(clip) > 1.0);  // a walk: the root does travel
}

TEST_CASE("a clip exported as VRM animation maps the humanoid bones to nodes", "[io][gltf][vrma]") {
  const Clip clip = test_clip();
  const fs::path dir = out_dir("vrma");
  gltf::write_vrma((dir / "clip.vrma").string(), clip);
  check_vrma(dir / "clip.vrma", clip);
}

TEST_CASE("VRM animation export rejects a skeleton without the humanoid bones or T-pose", "[io][gltf][vrma]") {
  Clip c;
  c.name = "stick";
  c.skeleton.add("a", -1, Eigen::Vector3d(0, 1, 0));
  c.skeleton.add("b", 0, Eigen::Vector3d(0, 1, 0));
  c.frames.push_back(Pose::rest(c.skeleton));
  const fs::path dir = out_dir("bad");
  CHECK_THROWS_WITH(gltf::write_vrma((dir / "x.vrma").string(), c), Catch::Contains("none of the humanoid conventions"));
  // A CMU skeleton with its arms rotated down in the rest pose is no VRM T-pose.
  Clip d = test_clip();
  d.frames.resize(2);
  for (const char* arm : {"lhumerus", "rhumerus"}) {
    const int j = d.skeleton.at(arm);
    for (int k : d.skeleton.children(j)) d.skeleton.offsets[static_cast<std::size_t>(k)] = Eigen::Vector3d(0, -d.skeleton.offsets[static_cast<std::size_t>(k)].norm(), 0);
  }
  CHECK_THROWS_WITH(gltf::write_vrma((dir / "y.vrma").string(), d), Catch::Contains("not a VRM T-pose"));
  Clip e;
  e.skeleton = c.skeleton;
  CHECK_THROWS_WITH(gltf::write_glb((dir / "z.glb").string(), e), Catch::Contains("no frames"));
  Clip f = c;
  f.frames[0].root.x() = std::nan("");
  CHECK_THROWS_WITH(gltf::write_glb((dir / "z.glb").string(), f), Catch::Contains("non-finite"));
}

TEST_CASE("glTF-Validator: the clip's .glb and .vrma have no errors", "[io][gltf][validator]") {
  const Clip clip = test_clip();
  const fs::path dir = out_dir("validate");
  gltf::write_glb((dir / "clip.glb").string(), clip);
  gltf::write_vrma((dir / "clip.vrma").string(), clip);
  const std::string report = validate({dir / "clip.glb", dir / "clip.vrma"});
  if (report.empty()) return;
  CHECK(count_of(report, dir / "clip.glb", "errors") == 0);
  CHECK(count_of(report, dir / "clip.glb", "warnings") == 0);
  CHECK(count_of(report, dir / "clip.vrma", "errors") == 0);
  CHECK(extensions_of(report, dir / "clip.vrma") == "VRMC_vrm_animation");
}

TEST_CASE("three-vrm's VRM animation loader reads the .vrma: 22 bone tracks, hips motion, no warning", "[io][gltf][vrma][three]") {
  const Clip clip = test_clip();
  const fs::path dir = out_dir("three");
  gltf::write_vrma((dir / "clip.vrma").string(), clip);
  const fs::path modules = npm_modules({"three", "@pixiv/three-vrm-animation"});
  if (modules.empty()) return;
  int rc = 0;
  const std::string out = gltf_run_capture("node " + sq(fs::path(PUPPETRY_SOURCE_DIR) / "scripts" / "vrma-three-check.mjs") + " " + sq(modules) +
                                      " " + sq(dir / "clip.vrma"), rc);
  WARN(out);
  CHECK(rc == 0);
  CHECK(out.find("rotation_tracks=22 ") != std::string::npos);
  CHECK(out.find("hips_keys=" + std::to_string(clip.frame_count()) + " ") != std::string::npos);
  CHECK(out.find("warnings=0") != std::string::npos);  // e.g. "might violate the VRM T-pose"
}

TEST_CASE("the puppet's demo run: character.glb and .vrma validate and match character.bvh", "[io][gltf][puppet]") {
  const fs::path dir = out_dir("puppet");
  if (!run_puppet(dir)) return;
  REQUIRE(fs::exists(dir / "character.glb"));
  REQUIRE(fs::exists(dir / "character.vrma"));
  const Clip bvh = bvh::read_bvh((dir / "character.bvh").string());
  CHECK(bvh.frame_count() > 1000);  // the ~51 s demo at 30 Hz
  check_glb_against_bvh(dir / "character.glb", dir / "character.bvh", bvh);
  check_vrma(dir / "character.vrma", bvh);
  const std::string report = validate({dir / "character.glb", dir / "character.vrma"});
  if (report.empty()) return;
  CHECK(count_of(report, dir / "character.glb", "errors") == 0);
  CHECK(count_of(report, dir / "character.vrma", "errors") == 0);
  CHECK(extensions_of(report, dir / "character.vrma") == "VRMC_vrm_animation");
}

TEST_CASE("headless Chromium renders the puppet's character.glb with three.js: a skinned body, all bones, lit pixels", "[io][gltf][chromium]") {
  std::string chromium;
  for (const char* c : {"chromium", "chromium-browser"})
    if (have(c)) chromium = c;
  if (chromium.empty() || !have("python3")) {
    WARN("SKIPPED: chromium or python3 not installed (Debian: apt-get install chromium python3)");
    return;
  }
  const fs::path modules = npm_modules({"three"});
  if (modules.empty()) return;
  const fs::path dir = out_dir("chromium");
  if (!run_puppet(dir)) return;
  // The page, the model and node_modules under one folder served on 127.0.0.1 only.
  const fs::path site = dir / "site";
  fs::create_directories(site);
  fs::copy_file(fs::path(PUPPETRY_SOURCE_DIR) / "tests" / "io" / "gltf_render.html", site / "page.html", fs::copy_options::overwrite_existing);
  fs::copy_file(dir / "character.glb", site / "model.glb", fs::copy_options::overwrite_existing);
  fs::remove(site / "node_modules");
  fs::create_directory_symlink(modules, site / "node_modules");
  const int port = 20000 + static_cast<int>(::getpid() % 20000);
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/page.html";
  int rc = 0;
  const std::string dom = gltf_run_capture(
      "cd " + sq(site) + " && { python3 -m http.server " + std::to_string(port) + " --bind 127.0.0.1 > http.log 2>&1 & srv=$!; sleep 1; timeout 120 " +
          chromium + " --headless --no-sandbox --disable-quic --no-first-run --disable-background-networking --disable-component-update"
          " --disable-sync --user-data-dir=" + sq(dir / "profile") + " --use-angle=swiftshader --enable-unsafe-swiftshader"
          " --virtual-time-budget=20000 --dump-dom " + url + " 2> chromium.log; kill $srv; }",
      rc);
  const std::size_t a = dom.find("<title>"), b = dom.find("</title>");
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  const std::string title = dom.substr(a + 7, b - a - 7);
  WARN("headless Chromium + three.js: " << title);
  REQUIRE(title.rfind("rendered ", 0) == 0);
  CHECK(title.find("skinned=1 ") != std::string::npos);
  CHECK(title.find("bones=31 ") != std::string::npos);
  CHECK(title.find("animations=1 ") != std::string::npos);
  const std::size_t lit = title.find("lit=");
  REQUIRE(lit != std::string::npos);
  CHECK(std::atoi(title.c_str() + lit + 4) > 1000);  // the body covers part of the 256 x 256 frame
}

TEST_CASE("Blender's glTF importer reads the .glb with all bones, frames and root travel", "[io][gltf][blender]") {
  if (!have("blender")) {
    WARN("SKIPPED: blender not installed (Debian: apt-get install blender python3-numpy)");
    return;
  }
  // The puppet's demo character.glb (30 fps) against its character.bvh; without the puppet, a clip at 30 Hz.
  const fs::path dir = out_dir("blender");
  fs::path glb = dir / "character.glb";
  Clip clip;
  if (run_puppet(dir)) {
    clip = bvh::read_bvh((dir / "character.bvh").string());
  } else {
    clip = test_clip().resampled(30.0);
    glb = dir / "clip.glb";
    gltf::write_glb(glb.string(), clip);
  }
  int rc = 0;
  const std::string cmd = "blender -b --factory-startup --python " + sq(fs::path(PUPPETRY_SOURCE_DIR) / "tests" / "io" / "blender_import_gltf.py") +
                          " -- " + sq(glb) + " " + std::to_string(clip.skeleton.size()) + " " +
                          std::to_string(clip.frame_count()) + " " + std::to_string(root_travel(clip));
  const std::string out = gltf_run_capture(cmd, rc);
  INFO(out);
  if (out.find("No module named 'numpy'") != std::string::npos) {
    WARN("SKIPPED: Blender's glTF importer needs numpy (Debian: apt-get install python3-numpy)");
    return;
  }
  WARN(out.substr(std::min(out.size(), out.find("PUPPETRY_BLENDER "))));
  CHECK(rc == 0);
  CHECK(out.find("PUPPETRY_BLENDER_OK") != std::string::npos);
}

namespace {

/// Rest transforms of two rigs agree (same names and parents).
void check_same_rig(const EngineRig& back, const EngineRig& want, double tol) {
  REQUIRE(back.names == want.names);
  REQUIRE(back.parents == want.parents);
  for (int j = 0; j < want.size(); ++j) {
    INFO(want.names[static_cast<std::size_t>(j)]);
    CHECK((back.rest_translation[static_cast<std::size_t>(j)] - want.rest_translation[static_cast<std::size_t>(j)]).norm() < tol);
    CHECK(back.rest_rotation[static_cast<std::size_t>(j)].angularDistance(want.rest_rotation[static_cast<std::size_t>(j)]) < tol);
  }
}

/// The error message read_rig_glb gives for `m` written to `name` ("" when it reads).
std::string rig_error(const tinygltf::Model& m, const fs::path& dir, const std::string& name) {
  const fs::path p = dir / name;
  gltf::detail::save(m, p.string());
  try {
    gltf::read_rig_glb(p.string());
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("engine rigs: puppetry-author's .glb files hold each convention's joints, rest rotations and skin, and read back", "[io][gltf][rig]") {
  const fs::path dir = out_dir("rigs");
  const auto files = author::write_engine_rig_files(dir);  // what puppetry-author --rigs DIR writes
  const auto authored = author::engine_rigs();
  REQUIRE(files.size() == 3);
  for (std::size_t k = 0; k < files.size(); ++k) {
    const auto& r = authored[k];
    INFO(files[k].string());
    const tinygltf::Model m = load(files[k]);
    REQUIRE(m.skins.size() == 1);
    CHECK(m.skins[0].joints.size() == static_cast<std::size_t>(r.rig.size()));
    REQUIRE(m.nodes.size() == static_cast<std::size_t>(r.rig.size()) + 1);  // the joints and the body
    CHECK(m.nodes.back().skin == 0);
    int rotated = 0;
    for (int j = 0; j < r.rig.size(); ++j) {
      CHECK(m.nodes[static_cast<std::size_t>(j)].name == r.rig.names[static_cast<std::size_t>(j)]);
      rotated += m.nodes[static_cast<std::size_t>(j)].rotation.size() == 4;
    }
    // VRM 1.0: no rest rotation on any node; Mixamo (+Y along bones) and Unreal (+X rolled): nearly all
    if (r.convention == "vrm") CHECK(rotated == 0);
    else CHECK(rotated > r.rig.size() / 2);
    const EngineRig back = gltf::read_rig_glb(files[k].string());
    check_same_rig(back, r.rig, 1e-9);
    CHECK(humanoid_convention_name(detect_humanoid_convention(names_of(back))) == r.convention);
  }
  CHECK(load(files[0]).nodes[0].name == "mixamorig:Hips");
  CHECK(load(files[1]).nodes[2].name == "chest");
  CHECK(load(files[2]).nodes[2].name == "spine_01");
  const std::string report = validate({files[0], files[1], files[2]});
  if (report.empty()) return;
  for (const auto& f : files) {
    CHECK(count_of(report, f, "errors") == 0);
    CHECK(count_of(report, f, "warnings") == 0);
  }
}

TEST_CASE("engine rigs: read_rig_glb folds an exporter's scaled armature node and reads a clip's .glb", "[io][gltf][rig]") {
  const fs::path dir = out_dir("rig_armature");
  const author::AuthoredRig r = author::engine_rigs()[2];  // unreal: Z-up root, rolled bone axes
  // An FBX-style export: the joints in centimetres under an `Armature` node scaled by 0.01 and
  // turned, the skin's root a child of it.
  tinygltf::Model m = gltf::rig_model(r.rig);
  for (int j = 0; j < r.rig.size(); ++j)
    for (double& v : m.nodes[static_cast<std::size_t>(j)].translation) v *= 100.0;
  tinygltf::Node armature;
  armature.name = "Armature";
  armature.scale = {0.01, 0.01, 0.01};
  armature.children = {0};
  m.nodes.push_back(armature);
  m.scenes[0].nodes[0] = static_cast<int>(m.nodes.size()) - 1;
  gltf::detail::save(m, (dir / "armature.glb").string());
  check_same_rig(gltf::read_rig_glb((dir / "armature.glb").string()), r.rig, 1e-9);
  // the clip writer's .glb (CMU names, no rest rotations) is a rig too: its skeleton
  const Clip clip = test_clip();
  gltf::write_glb((dir / "clip.glb").string(), clip);
  const EngineRig skel = gltf::read_rig_glb((dir / "clip.glb").string());
  REQUIRE(skel.names == clip.skeleton.names);
  for (int j = 0; j < skel.size(); ++j) {
    CHECK((skel.rest_translation[static_cast<std::size_t>(j)] - clip.skeleton.offsets[static_cast<std::size_t>(j)]).norm() < 1e-6);
    CHECK(skel.rest_rotation[static_cast<std::size_t>(j)].angularDistance(Eigen::Quaterniond::Identity()) < 1e-9);
  }
}

TEST_CASE("engine rigs: a malformed rig file is an error naming the file and the node", "[io][gltf][rig]") {
  const fs::path dir = out_dir("rig_bad");
  const author::AuthoredRig r = author::engine_rigs()[0];  // mixamo
  const tinygltf::Model good = gltf::rig_model(r.rig);
  const std::string file = (dir / "x.glb").string();
  {
    tinygltf::Model m = good;
    m.skins.clear();
    m.nodes.back().skin = -1;
    const std::string e = rig_error(m, dir, "noskin.glb");
    CHECK_THAT(e, Catch::Contains("noskin.glb") && Catch::Contains("no skin"));
  }
  {
    // node 0 (the hips) also a child of node 3 (its descendant Spine2): a cycle
    tinygltf::Model m = good;
    m.nodes[3].children.push_back(0);
    m.scenes[0].nodes.erase(m.scenes[0].nodes.begin());
    const std::string e = rig_error(m, dir, "cycle.glb");
    CHECK_THAT(e, Catch::Contains("cycle.glb") && Catch::Contains("cycle") && Catch::Contains("(node "));
    WARN(e);
  }
  {
    tinygltf::Model m = good;
    m.nodes[0].children.push_back(3);  // Spine2 under Spine1 and the hips
    CHECK_THAT(rig_error(m, dir, "twoparents.glb"), Catch::Contains("'mixamorig:Spine2' (node 3) is a child of two nodes"));
  }
  {
    tinygltf::Model m = good;
    m.nodes[9].scale = {1.0, 2.0, 1.0};
    CHECK_THAT(rig_error(m, dir, "scale.glb"), Catch::Contains("'mixamorig:LeftForeArm'") && Catch::Contains("non-uniform scale"));
  }
  {
    tinygltf::Model m = good;
    m.nodes[9].rotation = {0.0, 0.0, 0.0, 3.0};
    CHECK_THAT(rig_error(m, dir, "norm.glb"), Catch::Contains("'mixamorig:LeftForeArm'") && Catch::Contains("not a unit quaternion"));
  }
  {
    tinygltf::Model m = good;
    m.skins[0].joints.push_back(1000);
    CHECK_THAT(rig_error(m, dir, "joint.glb"), Catch::Contains("joint 1000, not a node"));
  }
  {
    tinygltf::Model m = good;
    m.nodes[15].name = m.nodes[14].name;  // LeftToeBase renamed LeftFoot
    CHECK_THAT(rig_error(m, dir, "names.glb"), Catch::Contains("'mixamorig:LeftFoot' is repeated"));
  }
  // non-finite values (JSON cannot hold them: the model as a reader of another format builds it)
  for (const char* field : {"translation", "rotation", "matrix"}) {
    tinygltf::Model m = good;
    tinygltf::Node& n = m.nodes[5];
    if (std::string(field) == "translation") n.translation = {0.0, std::nan(""), 0.0};
    if (std::string(field) == "rotation") n.rotation = {0.0, std::numeric_limits<double>::infinity(), 0.0, 1.0};
    if (std::string(field) == "matrix") {
      n.translation.clear();
      n.rotation.clear();
      n.matrix.assign(16, 0.0);
      n.matrix[0] = n.matrix[5] = n.matrix[10] = n.matrix[15] = 1.0;
      n.matrix[13] = std::nan("");
    }
    INFO(field);
    CHECK_THROWS_WITH(gltf::rig_from_model(m, "model.glb"), Catch::Contains("model.glb: node 'mixamorig:Head' (node 5): non-finite " + std::string(field)));
  }
  std::ofstream((dir / "text.glb").string()) << "not a glb\n";
  CHECK_THROWS_WITH(gltf::read_rig_glb((dir / "text.glb").string()), Catch::Contains("text.glb: not a readable glTF binary"));
  CHECK_THROWS_WITH(gltf::read_rig_glb((dir / "missing.glb").string()), Catch::Contains("missing.glb"));
  gltf::detail::save(good, file);
  CHECK_NOTHROW(gltf::read_rig_glb(file));
}
