// Helpers shared by the test files: text edits of sample files, temporary files, rotation
// comparison. One definition here, not a copy per file: each test executable is one unity
// translation unit (tests/CMakeLists.txt, PUPPETRY_TEST_UNITY), so file-scope names must not repeat.
#pragma once

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

namespace puppetry_test {

/// A whole file as a string ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Runs `cmd` through the shell; returns its standard output, its exit status in `rc` (-1 when
/// it could not run or did not exit).
inline std::string run_capture(const std::string& cmd, int& rc) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    rc = -1;
    return out;
  }
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

/// An empty folder `name` under the build's tests/puppet/ (removed first if it exists).
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(PUPPETRY_BINARY_DIR) / "tests" / "puppet" / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// A path double-quoted for a shell command line.
inline std::string q(const std::filesystem::path& p) { return "\"" + p.string() + "\""; }

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// True when a and b are the same rotation (q and -q alike) within tol.
inline bool same_rotation(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double tol = 1e-9) {
  return std::abs(std::abs(a.normalized().dot(b.normalized())) - 1.0) < tol;
}

/// s with the first occurrence of `from` replaced by `to`; fails the test when `from` is absent.
inline std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  if (p == std::string::npos) FAIL("test table: '" << from << "' not found");
  return s.replace(p, from.size(), to);
}

/// <temp>/puppetry_test_inputs/<name> (the folder created).
inline std::filesystem::path temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "puppetry_test_inputs";
  std::filesystem::create_directories(dir);
  return dir / name;
}

/// Writes `text` (binary, as given) to temp_file(name) and returns its path.
inline std::string write_text(const std::string& name, const std::string& text) {
  const auto p = temp_file(name);
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

}  // namespace puppetry_test
