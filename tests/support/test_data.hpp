// Test support: where the real data lives (PUPPETRY_DATA, default ../shared/data) and how a
// test that needs it skips when it is absent.
#pragma once

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace puppetry_test {

/// The data folder: $PUPPETRY_DATA, else ../shared/data beside the checkout.
inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("PUPPETRY_DATA"); env && *env) return env;
  return PUPPETRY_DEFAULT_DATA;
}

/// The real CMU folder, or empty when absent.
inline std::filesystem::path cmu_dir() {
  auto p = data_dir() / "cmu";
  return std::filesystem::exists(p / "INDEX.tsv") ? p : std::filesystem::path();
}

/// The real Kinect folder, or empty when absent.
inline std::filesystem::path kinect_dir() {
  auto p = data_dir() / "kinect";
  return std::filesystem::exists(p / "MIMICRY.tsv") ? p : std::filesystem::path();
}

/// The repository root (for data/ the project ships).
inline std::filesystem::path source_dir() { return PUPPETRY_SOURCE_DIR; }

}  // namespace puppetry_test

/// Skips the rest of a test case with a clear message when `path` is empty.
#define PUPPETRY_REQUIRE_DATA(path, what)                                                          \
  do {                                                                                             \
    if ((path).empty()) {                                                                          \
      WARN("SKIPPED: " what " not found (set PUPPETRY_DATA to the folder holding cmu/ and kinect/; " \
           "default " PUPPETRY_DEFAULT_DATA ")");                                                  \
      return;                                                                                      \
    }                                                                                              \
  } while (0)
