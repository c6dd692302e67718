// puppetry-author — the engine-style rigs (engine_rigs.hpp: Mixamo, VRM humanoid, Unreal
// mannequin conventions) written as glTF 2.0 binary files an engine imports (adapters/gltf/rig.hpp:
// nodes with the convention's rest rotations and translations, a skin, a box body). The rig test
// (tests/controller/test_rig_binding.cpp) writes them with this call and binds what it reads back.
#pragma once

#include "demo_body.hpp"
#include "engine_rigs.hpp"

#include <adapters/gltf/rig.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace puppetry {
namespace author {

/// The file name of a convention's rig: "<convention>_rig.glb".
inline std::string engine_rig_file_name(const std::string& convention) { return convention + "_rig.glb"; }

/// The three authored rigs of skeleton `cmu` (the demo character by default).
inline std::vector<AuthoredRig> engine_rigs(const Skeleton& cmu = demo_character().skeleton) {
  return {mixamo_style_rig(cmu), vrm_style_rig(cmu), unreal_style_rig(cmu)};
}

/// Writes mixamo_rig.glb, vrm_rig.glb and unreal_rig.glb into `dir` (created); returns the paths.
inline std::vector<std::filesystem::path> write_engine_rig_files(const std::filesystem::path& dir,
                                                                 const Skeleton& cmu = demo_character().skeleton) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> out;
  for (const AuthoredRig& r : engine_rigs(cmu)) {
    const std::filesystem::path p = dir / engine_rig_file_name(r.convention);
    gltf::RigFileOptions o;
    o.generator = "puppetry-author";
    o.name = r.convention + "-style rig (puppetry demo character)";
    gltf::write_rig_glb(p.string(), r.rig, o);
    out.push_back(p);
  }
  return out;
}

}  // namespace author
}  // namespace puppetry
