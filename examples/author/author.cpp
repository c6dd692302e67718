// puppetry-author: writes the demo material the repository ships (data/demo/): a CMU-style
// skeleton, procedurally key-framed clips of the paper's 9 motions, their INDEX.tsv, and a
// scripted performer recording with its ground truth. Deterministic: running it again
// reproduces the shipped files byte for byte (tests/demo checks this).
//
//   puppetry-author [--out DIR] [--check DIR] [--stats] [--rigs DIR]
//     --out DIR    write the material into DIR (default: data/demo)
//     --check DIR  compare the material with the files in DIR; exit 1 on any difference
//     --stats      print per-clip statistics (frames, root rise, heading change, speed)
//     --rigs DIR   write the engine-style rigs of the demo character instead (glTF 2.0 binary:
//                  DIR/mixamo_rig.glb, vrm_rig.glb, unreal_rig.glb; needs TinyGLTF, docs/rigs.md)
#include "demo_material.hpp"
#if PUPPETRY_HAVE_TINYGLTF
#include "engine_rig_files.hpp"
#endif

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

int main(int argc, char** argv) {
  using namespace puppetry::author;
  std::string out = "data/demo", check, rigs;
  bool stats = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--check" && i + 1 < argc) check = argv[++i];
    else if (a == "--stats") stats = true;
    else if (a == "--rigs" && i + 1 < argc) rigs = argv[++i];
    else {
      std::fprintf(stderr, "usage: puppetry-author [--out DIR] [--check DIR] [--stats] [--rigs DIR]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  try {
    if (!rigs.empty()) {
#if PUPPETRY_HAVE_TINYGLTF
      const auto files = write_engine_rig_files(rigs);
      const auto authored = engine_rigs();
      for (std::size_t k = 0; k < files.size(); ++k)
        std::printf("puppetry-author: wrote %s (glTF 2.0 binary: %s-style rig, %d joints, %ju bytes)\n", files[k].string().c_str(),
                    authored[k].convention.c_str(), authored[k].rig.size(), static_cast<std::uintmax_t>(std::filesystem::file_size(files[k])));
      return 0;
#else
      std::fprintf(stderr, "puppetry-author: --rigs needs glTF support (built without TinyGLTF, Debian libtinygltf-dev)\n");
      return 1;
#endif
    }
    if (!check.empty()) {
      int bad = 0;
      std::size_t total = 0;
      for (const auto& [name, text] : demo_material()) {
        std::ifstream f(std::filesystem::path(check) / name, std::ios::binary);
        std::stringstream ss;
        ss << f.rdbuf();
        total += text.size();
        if (!f.good() && !f.eof()) { std::printf("missing  %s\n", name.c_str()); ++bad; continue; }
        if (ss.str() != text) { std::printf("differs  %s\n", name.c_str()); ++bad; }
      }
      std::printf("puppetry-author: %s (%zu bytes of material)\n", bad ? "material differs" : "material matches", total);
      return bad ? 1 : 0;
    }
    if (stats) std::fputs(index_text(authored_clips()).c_str(), stdout);
    std::size_t total = 0;
    const auto names = write_demo_material(out);
    for (const auto& n : names) total += std::filesystem::file_size(std::filesystem::path(out) / n);
    std::printf("puppetry-author: wrote %zu files (%zu bytes) into %s\n", names.size(), total, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry-author: %s\n", e.what());
    return 1;
  }
  return 0;
}
