// puppetry adapters — small text-parsing helpers shared by the file-format adapters (ASF/AMC,
// BVH, the clip index): whole-file reading, line splitting with numbers (LF or CRLF), tokens,
// strict number parsing and errors that name the file and the line (ARCHITECTURE.md: errors).
#pragma once

#include <puppetry/core/skeleton.hpp>

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <iterator>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace puppetry::text {

/// Throws puppetry::Error("file:line: what").
[[noreturn]] inline void fail(const std::string& file, int line, const std::string& what) {
  throw Error(file + ":" + std::to_string(line) + ": " + what);
}

/// Reads a whole stream into a string (binary-safe; no newline translation).
inline std::string slurp(std::istream& in) {
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s;
}

/// Reads a whole file; throws puppetry::Error naming the path when it cannot be read.
inline std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a directory, expected a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open file");
  std::string s = slurp(f);
  if (f.bad()) throw Error(path + ": read error");
  return s;
}

/// Iterates the lines of a buffer: strips a trailing '\r' (CRLF files), a UTF-8 byte-order mark
/// on the first line, and tracks 1-based line numbers.
class LineScanner {
 public:
  explicit LineScanner(std::string_view buf) : buf_(buf) {
    if (buf_.size() >= 3 && static_cast<unsigned char>(buf_[0]) == 0xEF &&
        static_cast<unsigned char>(buf_[1]) == 0xBB && static_cast<unsigned char>(buf_[2]) == 0xBF)
      pos_ = 3;
  }
  /// Next line into `line`; false at the end of the buffer.
  bool next(std::string_view& line) {
    if (pos_ >= buf_.size()) return false;
    std::size_t end = buf_.find('\n', pos_);
    if (end == std::string_view::npos) end = buf_.size();
    line = buf_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  int number() const { return number_; }  ///< number of the line last returned (1-based)

 private:
  std::string_view buf_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Removes everything from the first '#' on (ASF/AMC comments).
inline std::string_view strip_comment(std::string_view line) {
  const std::size_t h = line.find('#');
  return h == std::string_view::npos ? line : line.substr(0, h);
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits on blanks and tabs into `out` (cleared first; views into `line`).
inline void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && is_space(line[i])) ++i;
    if (i >= n) break;
    std::size_t j = i;
    while (j < n && !is_space(line[j])) ++j;
    out.push_back(line.substr(i, j - i));
    i = j;
  }
}

inline std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> v;
  split(line, v);
  return v;
}

/// Splits on one delimiter (empty fields kept).
inline std::vector<std::string_view> split_on(std::string_view s, char delim) {
  std::vector<std::string_view> v;
  std::size_t start = 0;
  for (;;) {
    const std::size_t d = s.find(delim, start);
    if (d == std::string_view::npos) {
      v.push_back(s.substr(start));
      return v;
    }
    v.push_back(s.substr(start, d - start));
    start = d + 1;
  }
}

inline std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

/// Parses the whole token as a double (C locale, optional leading '+'); also accepts "inf",
/// "-inf" when `allow_inf`. NaN is never accepted. Returns false on anything else.
inline bool parse_double(std::string_view s, double& out, bool allow_inf = false) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return false;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ptr != s.data() + s.size()) return false;
  if (r.ec == std::errc::result_out_of_range) {
    // Underflow (e.g. 1e-400) is harmlessly zero; overflow (1e400) is not a finite number.
    const bool tiny = s.find("e-") != std::string_view::npos || s.find("E-") != std::string_view::npos;
    if (!tiny) return false;
    v = 0.0;
  } else if (r.ec != std::errc()) {
    return false;
  }
  if (std::isnan(v)) return false;
  if (std::isinf(v) && !allow_inf) return false;
  out = v;
  return true;
}

/// Parses the whole token as an int.
inline bool parse_int(std::string_view s, int& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
  out = v;
  return true;
}

/// Quotes a token for an error message, shortened when long.
inline std::string quote(std::string_view s) {
  std::string r(s.substr(0, 60));
  for (char& c : r)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + r + (s.size() > 60 ? "...'" : "'");
}

}  // namespace puppetry::text
