// puppetry-demo-preview: loads the demo material the repository ships (data/demo/) and writes
// the viewer page with the character driven by the ground-truth timeline (performer.tsv), so the
// material and the viewer are exercised end to end without the recogniser.
//
//   puppetry-demo-preview [--data DIR] [--out FILE] [--step N]
//     --data DIR   the material (default: <source>/data/demo)
//     --out FILE   the page to write (default: build/demo/index.html under the current directory)
//     --step N     keep every N-th frame (default 1)
//     --clip K     instead, show clip K of INDEX.tsv (1-based) looping, in place and travelling
#include "demo_preview.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  std::string data = PUPPETRY_SOURCE_DIR "/data/demo", out = "build/demo/index.html";
  int step = 1, clip = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc) data = argv[++i];
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--step" && i + 1 < argc) step = std::max(1, std::atoi(argv[++i]));
    else if (a == "--clip" && i + 1 < argc) clip = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: puppetry-demo-preview [--data DIR] [--out FILE] [--step N] [--clip K]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  try {
    const auto m = puppetry::viewer::load_demo_material(data);
    if (clip < 0 || clip > static_cast<int>(m.clips.size())) throw puppetry::Error("--clip: no clip " + std::to_string(clip));
    const auto d = clip > 0 ? puppetry::viewer::clip_viewer_data(m.clips[clip - 1], m.index[clip - 1].cls)
                            : puppetry::viewer::preview_viewer_data(m, step);
    const std::filesystem::path p(out);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    puppetry::viewer::write_viewer_html(out, d);
    std::printf("puppetry-demo-preview: %zu clips, %zu performer frames, %zu truth segments -> %s\n", m.clips.size(),
                m.performer.frames.size(), m.truth.size(), std::filesystem::absolute(p).string().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry-demo-preview: %s\n", e.what());
    return 1;
  }
  return 0;
}
