// puppetry — MIMICRY.tsv: motion-class labels over the real Kinect recordings, for using tracker
// recordings as performer-space examples of database motions (DESIGN.md "Real trackers":
// `run_forward` for jogging on the spot, `walk_forward` for real walks, `other:...` outside the
// motion database).
//
// TSV with a header line `file format subject class first last action note`; `file` is relative
// to the folder holding MIMICRY.tsv; `format` is `utkinect` or `msr-action3d`; `first`/`last`
// are inclusive (UTKinect: frame ids of its 30 fps stream; MSR Action3D: 1-based frame index).
#pragma once

#include <adapters/datasets/common.hpp>
#include <adapters/datasets/msr_action3d.hpp>
#include <adapters/datasets/utkinect.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace puppetry {
namespace datasets {

struct MimicryRow {
  std::string file;     ///< relative to the MIMICRY.tsv folder
  std::string format;   ///< "utkinect" or "msr-action3d"
  std::string subject;  ///< "s01"...
  std::string cls;      ///< one of the 9 motion classes, or "other:<action>"
  int first = 0, last = 0;  ///< inclusive range (ids or 1-based indices, see above)
  std::string action, note;
  int line = 0;         ///< line in MIMICRY.tsv
  bool in_database() const { return cls.rfind("other:", 0) != 0; }
};

namespace detail {
inline std::vector<std::string> split_tabs(const std::string& s) {
  std::vector<std::string> out;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = s.find('\t', b);
    out.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return out;
}
inline int parse_int(const std::string& s, const std::string& path, int line, const char* what) {
  int v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    fail(path, line, std::string(what) + " '" + s + "' is not an integer");
  return v;
}
}  // namespace detail

/// Reads MIMICRY.tsv. Throws puppetry::Error "<file>:<line>: ..." on a wrong header, a row with
/// fewer than 6 columns, a non-integer first/last, first > last or an unknown format.
inline std::vector<MimicryRow> read_mimicry(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open MIMICRY.tsv");
  std::vector<MimicryRow> rows;
  std::string s;
  int line = 0;
  while (std::getline(in, s)) {
    ++line;
    if (!s.empty() && s.back() == '\r') s.pop_back();
    if (s.empty()) continue;
    const auto c = detail::split_tabs(s);
    if (line == 1) {
      if (c.size() < 6 || c[0] != "file" || c[1] != "format" || c[2] != "subject" || c[3] != "class" ||
          c[4] != "first" || c[5] != "last")
        detail::fail(path, line, "header must start with file, format, subject, class, first, last");
      continue;
    }
    if (c.size() < 6) detail::fail(path, line, "expected at least 6 tab-separated columns, found " + std::to_string(c.size()));
    MimicryRow r;
    r.file = c[0];
    r.format = c[1];
    r.subject = c[2];
    r.cls = c[3];
    r.first = detail::parse_int(c[4], path, line, "first");
    r.last = detail::parse_int(c[5], path, line, "last");
    if (c.size() > 6) r.action = c[6];
    if (c.size() > 7) r.note = c[7];
    r.line = line;
    if (r.format != "utkinect" && r.format != "msr-action3d")
      detail::fail(path, line, "unknown format '" + r.format + "' (utkinect or msr-action3d)");
    if (r.first > r.last) detail::fail(path, line, "first " + c[4] + " is after last " + c[5]);
    if (r.file.empty() || r.cls.empty()) detail::fail(path, line, "empty file or class");
    rows.push_back(std::move(r));
  }
  return rows;
}

/// Reads a dataset file by its MIMICRY format name.
inline DatasetFrames read_dataset_file(const std::string& format, const std::string& path) {
  if (format == "utkinect") return read_utkinect(path);
  if (format == "msr-action3d") return read_msr_action3d(path);
  throw Error(path + ": unknown dataset format '" + format + "'");
}

/// Loads the labelled frames of MIMICRY rows, reading each file once. `base` is the folder
/// holding MIMICRY.tsv.
class MimicryIndex {
 public:
  MimicryIndex(const std::string& tsv_path) : base_(std::filesystem::path(tsv_path).parent_path()), tsv_(tsv_path),
                                              rows_(read_mimicry(tsv_path)) {}

  const std::vector<MimicryRow>& rows() const { return rows_; }

  /// The whole file a row refers to (cached). Throws puppetry::Error naming the TSV line when the
  /// file is missing or malformed.
  const DatasetFrames& file(const MimicryRow& r) {
    auto it = cache_.find(r.file);
    if (it != cache_.end()) return *it->second;
    const std::string p = (base_ / r.file).string();
    if (!std::filesystem::exists(p))
      throw Error(tsv_ + ":" + std::to_string(r.line) + ": file '" + r.file + "' not found in " + base_.string());
    auto d = std::make_unique<DatasetFrames>(read_dataset_file(r.format, p));
    return *cache_.emplace(r.file, std::move(d)).first->second;
  }

  /// The frames of a row's labelled range [first, last].
  DatasetFrames labelled(const MimicryRow& r) { return file(r).range(r.first, r.last); }

 private:
  std::filesystem::path base_;
  std::string tsv_;
  std::vector<MimicryRow> rows_;
  std::map<std::string, std::unique_ptr<DatasetFrames>> cache_;
};

/// Checks that every row's class is one of `motions` or "other:<action>". Throws puppetry::Error
/// "<path>:<line>: unknown class ..." naming the motions otherwise (a typo would silently drop
/// the row's examples).
inline void check_mimicry_classes(const std::vector<MimicryRow>& rows, const std::vector<std::string>& motions,
                                  const std::string& path) {
  for (const auto& r : rows) {
    if (!r.in_database()) {
      if (r.cls.size() <= 6) detail::fail(path, r.line, "class 'other:' needs an action name (other:<action>)");
      continue;
    }
    bool ok = false;
    for (const auto& m : motions) ok = ok || m == r.cls;
    if (ok) continue;
    std::string names;
    for (const auto& m : motions) names += (names.empty() ? "" : ", ") + m;
    detail::fail(path, r.line, "unknown class '" + r.cls + "' (a motion of the database: " + names + "; or other:<action>)");
  }
}

}  // namespace datasets
}  // namespace puppetry
