// puppetry-bench — where the real data is: $PUPPETRY_DATA, else ../shared/data beside the
// checkout (PUPPETRY_DEFAULT_DATA). Benchmarks that need it skip with a message when it is absent.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace puppetry_bench {

inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("PUPPETRY_DATA"); env && *env) return env;
  return PUPPETRY_DEFAULT_DATA;
}

/// The CMU folder (holding INDEX.tsv and <subject>/<subject>.asf), or empty.
inline std::filesystem::path cmu_dir() {
  const auto p = data_dir() / "cmu";
  return std::filesystem::exists(p / "INDEX.tsv") ? p : std::filesystem::path();
}

inline std::string no_data_message(const char* what) {
  return std::string("skipped: ") + what + " not found (set PUPPETRY_DATA to the folder holding cmu/; default " +
         PUPPETRY_DEFAULT_DATA + ")";
}

}  // namespace puppetry_bench
