// puppetry-inspect — a thin program over the ASF/AMC and BVH adapters: prints a skeleton's
// joint tree and a motion's frame count, rate, duration and extent, and converts to BVH, glTF
// (.glb) and VRM animation (.vrma; glTF export needs libtinygltf-dev, docs/gltf.md).
//
//   puppetry-inspect SKELETON.asf [MOTION.amc] [--fps F] [--bvh OUT.bvh] [--gltf OUT.glb] [--vrma OUT.vrma]
//   puppetry-inspect MOTION.bvh [--scale METRES_PER_UNIT] [--bvh OUT.bvh] [--gltf OUT.glb] [--vrma OUT.vrma]
//
// On bad input it prints the error (file, line, what was expected) and exits 1.
#include <adapters/asf/asf.hpp>
#include <adapters/bvh/bvh.hpp>
#ifdef PUPPETRY_HAVE_TINYGLTF
#include <adapters/gltf/gltf.hpp>
#endif

#include <puppetry/core/clip.hpp>
#include <puppetry/core/pose.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

using namespace puppetry;

namespace {

const char* kUsage =
    "usage: puppetry-inspect SKELETON.asf [MOTION.amc] [--fps F] [--bvh OUT.bvh] [--gltf OUT.glb] [--vrma OUT.vrma]\n"
    "       puppetry-inspect MOTION.bvh [--scale METRES_PER_UNIT] [--bvh OUT.bvh] [--gltf OUT.glb] [--vrma OUT.vrma]\n"
    "Prints the joint tree, frame count, rate, duration and the motion's extent; --bvh writes\n"
    "the motion (or the skeleton's rest pose) as BVH in centimetres, --gltf as binary glTF 2.0\n"
    "(skeleton, skinned box body, animation), --vrma as VRM animation (VRMC_vrm_animation, the\n"
    "humanoid bones of a CMU, Mixamo, VRM or Unreal-named skeleton). --fps sets the AMC rate\n"
    "(default 120, CMU), --scale the BVH unit (default 0.01: centimetres; 0: guess).\n";

struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string ext_of(const std::string& p) {
  std::string e = std::filesystem::path(p).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string fmt(double v, int decimals = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

void print_tree(const Skeleton& s, const asf::Asf* a) {
  std::cout << "joints: " << s.size() << "\n";
  std::vector<int> depth(static_cast<std::size_t>(s.size()), 0);
  // Depth-first print (the skeleton is topologically ordered, not necessarily depth-first).
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    const int p = s.parents[j];
    if (p >= 0) depth[static_cast<std::size_t>(j)] = depth[static_cast<std::size_t>(p)] + 1;
    std::cout << "  " << std::string(2 * static_cast<std::size_t>(depth[static_cast<std::size_t>(j)]), ' ') << s.names[j]
              << "  offset " << fmt(s.offsets[j].norm()) << " m, bone " << fmt(s.tips[j].norm()) << " m";
    if (a) {
      std::string d;
      for (asf::Dof x : a->bones[static_cast<std::size_t>(j)].dofs) d += std::string(d.empty() ? "" : " ") + asf::dof_name(x);
      std::cout << ", dof " << (d.empty() ? "-" : d);
    }
    std::cout << "\n";
    const auto kids = s.children(j);
    for (auto k = kids.rbegin(); k != kids.rend(); ++k) stack.push_back(*k);
  }
  // Rest-pose height.
  const Pose rest = Pose::rest(s);
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(s.size()));
  std::vector<Eigen::Quaterniond> q(static_cast<std::size_t>(s.size()));
  forward_kinematics(s, rest, p.data(), q.data());
  double lo = 1e300, hi = -1e300;
  for (int j = 0; j < s.size(); ++j) {
    lo = std::min({lo, p[static_cast<std::size_t>(j)].y(), tip_position(s, j, p.data(), q.data()).y()});
    hi = std::max({hi, p[static_cast<std::size_t>(j)].y(), tip_position(s, j, p.data(), q.data()).y()});
  }
  std::cout << "rest height: " << fmt(hi - lo) << " m (joints and bone tips, lowest to highest)\n";
}

void print_motion(const Clip& c) {
  std::cout << "frames: " << c.frame_count() << "\n";
  std::cout << "rate: " << fmt(c.fps, c.fps == static_cast<int>(c.fps) ? 0 : 4) << " fps\n";
  std::cout << "duration: " << fmt(c.duration()) << " s\n";
  if (c.frame_count() == 0) return;
  const int n = c.skeleton.size();
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(n));
  std::vector<Eigen::Quaterniond> q(static_cast<std::size_t>(n));
  double path = 0, rlo = 1e300, rhi = -1e300, lo = 1e300, hi = -1e300;
  for (int f = 0; f < c.frame_count(); ++f) {
    const Pose& pose = c.frames[static_cast<std::size_t>(f)];
    if (f > 0) {
      Eigen::Vector3d d = pose.root - c.frames[static_cast<std::size_t>(f - 1)].root;
      d.y() = 0;
      path += d.norm();
    }
    rlo = std::min(rlo, pose.root.y());
    rhi = std::max(rhi, pose.root.y());
    forward_kinematics(c.skeleton, pose, p.data(), q.data());
    for (int j = 0; j < n; ++j) {
      const double t = tip_position(c.skeleton, j, p.data(), q.data()).y();
      lo = std::min({lo, p[static_cast<std::size_t>(j)].y(), t});
      hi = std::max({hi, p[static_cast<std::size_t>(j)].y(), t});
    }
  }
  Eigen::Vector3d net = c.frames.back().root - c.frames.front().root;
  net.y() = 0;
  std::cout << "root travel: " << fmt(path) << " m along the path, " << fmt(net.norm()) << " m start to end (horizontal)\n";
  std::cout << "root height: " << fmt(rlo) << " .. " << fmt(rhi) << " m\n";
  std::cout << "body height range: " << fmt(lo) << " .. " << fmt(hi) << " m (lowest and highest joint or bone tip)\n";
}

int run(int argc, char** argv) {
  std::vector<std::string> files;
  std::string bvh_out, gltf_out, vrma_out;
  double fps = 120.0, scale = 0.01;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* what) {
      if (i + 1 >= argc) throw Usage(a + " needs " + what);
      return std::string(argv[++i]);
    };
    if (a == "--bvh") bvh_out = value("an output path");
    else if (a == "--gltf") gltf_out = value("an output path");
    else if (a == "--vrma") vrma_out = value("an output path");
    else if (a == "--fps") {
      const std::string v = value("a rate");
      if (!text::parse_double(v, fps) || !(fps > 0)) throw Usage("--fps: expected a positive number, found '" + v + "'");
    } else if (a == "--scale") {
      const std::string v = value("metres per unit");
      if (!text::parse_double(v, scale) || scale < 0) throw Usage("--scale: expected a number >= 0, found '" + v + "'");
    } else if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (a.size() > 1 && a[0] == '-') throw Usage("unknown option '" + a + "'");
    else files.push_back(a);
  }
  if (files.empty() || files.size() > 2) throw Usage(files.empty() ? "no input file" : "too many input files");
#ifndef PUPPETRY_HAVE_TINYGLTF
  if (!gltf_out.empty() || !vrma_out.empty())
    throw Error("--gltf/--vrma: this build has no glTF export (Debian libtinygltf-dev was not found)");
#endif

  Clip clip;
  bool have_motion = false;
  if (ext_of(files[0]) == ".bvh") {
    if (files.size() > 1) throw Usage("a BVH file holds skeleton and motion: give it alone");
    const bvh::BvhFile b = bvh::read_bvh_file(files[0], {scale});
    std::cout << "file: " << files[0] << " (BVH, " << fmt(b.scale, 6) << " m per unit";
    if (b.max_translation_change > 0) std::cout << ", non-root translation channels vary by up to " << fmt(b.max_translation_change) << " m";
    std::cout << ")\n";
    clip = b.clip;
    print_tree(clip.skeleton, nullptr);
    have_motion = true;
  } else {
    if (ext_of(files[0]) == ".amc") throw Usage("give the skeleton (.asf) before the motion (.amc)");
    const asf::Asf a = asf::read_asf(files[0]);
    std::cout << "skeleton: " << files[0] << " (ASF";
    if (!a.name.empty()) std::cout << " '" << a.name << "'";
    std::cout << ", length unit " << a.units.length << " = " << fmt(a.metres_per_unit, 6) << " m, angles "
              << (a.units.degrees ? "deg" : "rad") << ", " << a.channel_count << " AMC values per frame)\n";
    print_tree(a.skeleton, &a);
    if (files.size() == 2) {
      clip = asf::read_amc(a, files[1], fps);
      std::cout << "motion: " << files[1] << "\n";
      have_motion = true;
    } else {
      clip.name = std::filesystem::path(files[0]).stem().string();
      clip.skeleton = a.skeleton;
      clip.fps = fps;
      clip.frames.push_back(Pose::rest(a.skeleton));
    }
  }
  if (have_motion) print_motion(clip);
  if (!bvh_out.empty()) {
    bvh::write_bvh(bvh_out, clip);
    std::cout << "wrote " << bvh_out << " (" << clip.frame_count() << (have_motion ? " frames" : " frame, the rest pose")
              << ", centimetres)\n";
  }
#ifdef PUPPETRY_HAVE_TINYGLTF
  if (!gltf_out.empty()) {
    gltf::write_glb(gltf_out, clip);
    std::cout << "wrote " << gltf_out << " (glTF 2.0 binary: " << clip.skeleton.size() << " joints, " << clip.frame_count()
              << " frames at " << fmt(clip.fps, 0) << " fps)\n";
  }
  if (!vrma_out.empty()) {
    const HumanoidConvention conv = detect_humanoid_convention(clip.skeleton);
    const HumanoidMap map = humanoid_bones(clip.skeleton, conv);
    int bones = 0;
    for (int j : map) bones += j >= 0;
    gltf::write_vrma(vrma_out, clip, conv);
    std::cout << "wrote " << vrma_out << " (VRM animation: " << bones << " humanoid bones, " << humanoid_convention_name(conv)
              << " names, " << clip.frame_count() << " frames)\n";
  }
#endif
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const Usage& e) {
    std::cerr << "puppetry-inspect: " << e.what() << "\n" << kUsage;
  } catch (const std::exception& e) {
    std::cerr << "puppetry-inspect: error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "puppetry-inspect: error: unknown failure\n";
  }
  return 1;
}
