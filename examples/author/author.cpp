// puppetry-author: writes the demo material the repository ships (data/demo/): a CMU-style
// skeleton, procedurally key-framed clips of the paper's 9 motions, their INDEX.tsv, and a
// scripted performer recording with its ground truth. Deterministic: running it again
// reproduces the shipped files byte for byte (tests/demo checks this).
//
//   puppetry-author [--out DIR] [--check DIR] [--stats]
//     --out DIR    write the material into DIR (default: data/demo)
//     --check DIR  compare the material with the files in DIR; exit 1 on any difference
//     --stats      print per-clip statistics (frames, root rise, heading change, speed)
#include "demo_material.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

int main(int argc, char** argv) {
  using namespace puppetry::author;
  std::string out = "data/demo", check;
  bool stats = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--check" && i + 1 < argc) check = argv[++i];
    else if (a == "--stats") stats = true;
    else {
      std::fprintf(stderr, "usage: puppetry-author [--out DIR] [--check DIR] [--stats]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  try {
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
