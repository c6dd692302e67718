// Fuzz regressions (issue 7): every input in fuzz/regressions/<target>/ (inputs that once crashed
// a parser) and every seed in fuzz/corpus/<target>/ goes through the same entry point the
// libFuzzer target uses (fuzz/targets.hpp): each must give a parse or a clean puppetry::Error,
// never another exception or a broken promise (which aborts). Under the ASan+UBSan tree
// (tests/sanitize) this replays the corpus with the sanitizers on.
#include <catch2/catch.hpp>

#include "../../fuzz/targets.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using Entry = void (*)(const std::uint8_t*, std::size_t);

int replay(const std::string& target, Entry run) {
  int n = 0;
  for (const char* kind : {"regressions", "corpus"}) {
    const fs::path dir = fs::path(PUPPETRY_SOURCE_DIR) / "fuzz" / kind / target;
    if (!fs::is_directory(dir)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& p : files) {
      std::ifstream in(p, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      INFO(p.string());
      CHECK_NOTHROW(run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
      ++n;
    }
  }
  return n;
}

}  // namespace

TEST_CASE("fuzz regressions: asf", "[reliability][fuzz]") { CHECK(replay("asf", puppetry_fuzz::run_asf) > 0); }
TEST_CASE("fuzz regressions: amc", "[reliability][fuzz]") { CHECK(replay("amc", puppetry_fuzz::run_amc) > 0); }
TEST_CASE("fuzz regressions: bvh", "[reliability][fuzz]") { CHECK(replay("bvh", puppetry_fuzz::run_bvh) > 0); }
TEST_CASE("fuzz regressions: clip_index", "[reliability][fuzz]") {
  CHECK(replay("clip_index", puppetry_fuzz::run_clip_index) > 0);
}
TEST_CASE("fuzz regressions: utkinect", "[reliability][fuzz]") { CHECK(replay("utkinect", puppetry_fuzz::run_utkinect) > 0); }
TEST_CASE("fuzz regressions: msr_action3d", "[reliability][fuzz]") {
  CHECK(replay("msr_action3d", puppetry_fuzz::run_msr_action3d) > 0);
}
TEST_CASE("fuzz regressions: mimicry", "[reliability][fuzz]") { CHECK(replay("mimicry", puppetry_fuzz::run_mimicry) > 0); }
#ifdef PUPPETRY_FUZZ_HAVE_JSON
TEST_CASE("fuzz regressions: labels_json", "[reliability][fuzz]") {
  CHECK(replay("labels_json", puppetry_fuzz::run_labels_json) > 0);
}
TEST_CASE("fuzz regressions: recording", "[reliability][fuzz]") {
  CHECK(replay("recording", puppetry_fuzz::run_recording) > 0);
}
TEST_CASE("fuzz regressions: mediapipe", "[reliability][fuzz]") {
  CHECK(replay("mediapipe", puppetry_fuzz::run_mediapipe) > 0);
}
TEST_CASE("fuzz regressions: k4abt", "[reliability][fuzz]") { CHECK(replay("k4abt", puppetry_fuzz::run_k4abt) > 0); }
TEST_CASE("fuzz regressions: stream", "[reliability][fuzz]") { CHECK(replay("stream", puppetry_fuzz::run_stream) > 0); }
#endif
