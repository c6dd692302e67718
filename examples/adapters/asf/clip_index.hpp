// puppetry adapters — the clip index of a motion database folder (the format of
// ../shared/data/cmu/INDEX.tsv: which clip holds which motion class, paper Sect. 4.1 "motion
// sequences s_i, one class each"), loading the indexed clips through the ASF/AMC adapter, and
// add_indexed_clips(): an index into a MotionDatabase.
//
// Format: tab-separated, one header row, columns found by name (others are ignored):
//   file      AMC path relative to the index file (required)
//   class     motion class of the clip (required)
//   frames    frame count (required, >= 1)
//   subject   subject id; the skeleton is <subject>.asf beside the AMC (default: the AMC's
//             folder name)
//   trial     trial id (default: empty)
//   fps       frame rate (default 120, the CMU rate)
//   segments  "cls:first-last;cls:first-last..." 1-based inclusive frame ranges (may be empty)
// Errors name the index file and line.
#pragma once

#include "../common/text.hpp"
#include "asf.hpp"

#include <puppetry/build/puppet_sources.hpp>
#include <puppetry/core/clip.hpp>
#include <puppetry/recognition/motion_database.hpp>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace puppetry::asf {

/// A labelled frame range of a clip, 1-based and inclusive.
struct Segment {
  std::string cls;
  int first = 1, last = 1;
};

/// One row of the clip index.
struct IndexRow {
  std::string file;      ///< as written (relative to the index)
  std::string subject, trial, cls;
  int frames = 0;
  double fps = 120.0;
  std::vector<Segment> segments;
  std::string path;      ///< absolute path of the AMC file
  std::string asf_path;  ///< absolute path of <subject>.asf beside the AMC
  int line = 0;          ///< line in the index file
};

namespace detail {

inline std::vector<Segment> parse_segments(std::string_view s, int frames, const std::string& file, int line) {
  std::vector<Segment> out;
  s = text::trim(s);
  if (s.empty() || s == "-") return out;
  for (std::string_view part : text::split_on(s, ';')) {
    part = text::trim(part);
    if (part.empty()) continue;
    const std::size_t colon = part.rfind(':');
    if (colon == std::string_view::npos || colon == 0)
      text::fail(file, line, "expected a segment 'class:first-last', found " + text::quote(part));
    const std::string_view range = part.substr(colon + 1);
    const std::size_t dash = range.find('-');
    Segment seg;
    seg.cls = std::string(text::trim(part.substr(0, colon)));
    if (dash == std::string_view::npos || !text::parse_int(text::trim(range.substr(0, dash)), seg.first) ||
        !text::parse_int(text::trim(range.substr(dash + 1)), seg.last))
      text::fail(file, line, "expected a frame range 'first-last' in segment " + text::quote(part));
    if (seg.first < 1 || seg.last < seg.first || seg.last > frames)
      text::fail(file, line, "segment " + text::quote(part) + " is outside frames 1-" + std::to_string(frames));
    out.push_back(std::move(seg));
  }
  return out;
}

}  // namespace detail

/// Reads a clip index (see the format above). Checks that every AMC and its ASF exist.
inline std::vector<IndexRow> read_clip_index(const std::string& tsv_path) {
  namespace fs = std::filesystem;
  const std::string buf = text::read_file(tsv_path);
  const std::string& file = tsv_path;
  std::error_code ec;
  fs::path base = fs::absolute(fs::path(tsv_path), ec).parent_path();

  text::LineScanner sc(buf);
  std::string_view line;
  std::vector<std::string> header;
  int c_file = -1, c_subject = -1, c_trial = -1, c_class = -1, c_frames = -1, c_fps = -1, c_segments = -1;
  std::vector<IndexRow> rows;
  while (sc.next(line)) {
    if (text::trim(line).empty()) continue;
    if (line.find('\0') != std::string_view::npos) text::fail(file, sc.number(), "not a clip index: contains NUL bytes");
    const auto fields = text::split_on(line, '\t');
    if (header.empty()) {
      for (auto f : fields) header.push_back(text::lower(text::trim(f)));
      auto col = [&](const char* name) {
        for (std::size_t k = 0; k < header.size(); ++k)
          if (header[k] == name) return static_cast<int>(k);
        return -1;
      };
      c_file = col("file"), c_subject = col("subject"), c_trial = col("trial"), c_class = col("class");
      c_frames = col("frames"), c_fps = col("fps"), c_segments = col("segments");
      std::string missing;
      if (c_file < 0) missing += " file";
      if (c_class < 0) missing += " class";
      if (c_frames < 0) missing += " frames";
      if (!missing.empty())
        text::fail(file, sc.number(), "expected a tab-separated header row with the columns file, class and frames; missing:" +
                                          missing);
      continue;
    }
    if (fields.size() > header.size())
      text::fail(file, sc.number(), "row has " + std::to_string(fields.size()) + " fields, the header has " +
                                        std::to_string(header.size()));
    auto get = [&](int c) -> std::string_view {
      return (c >= 0 && static_cast<std::size_t>(c) < fields.size()) ? text::trim(fields[static_cast<std::size_t>(c)])
                                                                      : std::string_view();
    };
    IndexRow r;
    r.line = sc.number();
    r.file = std::string(get(c_file));
    r.cls = std::string(get(c_class));
    if (r.file.empty()) text::fail(file, r.line, "empty 'file' field (expected the AMC path relative to the index)");
    if (r.cls.empty()) text::fail(file, r.line, "empty 'class' field for " + text::quote(r.file));
    if (!text::parse_int(get(c_frames), r.frames) || r.frames < 1)
      text::fail(file, r.line, "expected a positive integer in 'frames', found " + text::quote(get(c_frames)));
    if (c_fps >= 0 && !get(c_fps).empty()) {
      if (!text::parse_double(get(c_fps), r.fps) || !(r.fps > 0))
        text::fail(file, r.line, "expected a positive number in 'fps', found " + text::quote(get(c_fps)));
    }
    const fs::path amc = (base / fs::path(r.file)).lexically_normal();
    r.subject = std::string(get(c_subject));
    if (r.subject.empty()) r.subject = amc.parent_path().filename().string();
    r.trial = std::string(get(c_trial));
    r.segments = detail::parse_segments(get(c_segments), r.frames, file, r.line);
    r.path = amc.string();
    r.asf_path = (amc.parent_path() / (r.subject + ".asf")).string();
    if (!fs::is_regular_file(amc, ec)) text::fail(file, r.line, "clip file not found: " + r.path);
    if (!fs::is_regular_file(r.asf_path, ec)) text::fail(file, r.line, "skeleton file not found: " + r.asf_path);
    rows.push_back(std::move(r));
  }
  if (header.empty()) text::fail(file, 1, "empty clip index: expected a tab-separated header row");
  return rows;
}

/// Loads indexed clips, reading each subject's ASF once.
class ClipLoader {
 public:
  /// The skeleton of a row (cached by path).
  const Asf& skeleton(const IndexRow& row) {
    auto it = cache_.find(row.asf_path);
    if (it == cache_.end()) it = cache_.emplace(row.asf_path, std::make_shared<Asf>(read_asf(row.asf_path))).first;
    return *it->second;
  }

  /// The clip of a row at the row's fps; throws when its frame count differs from the index.
  Clip load(const IndexRow& row) {
    Clip c = read_amc(skeleton(row), row.path, row.fps);
    if (c.frame_count() != row.frames)
      throw Error(row.path + ": " + std::to_string(c.frame_count()) + " frames, the clip index (line " +
                  std::to_string(row.line) + ") says " + std::to_string(row.frames));
    return c;
  }

 private:
  std::map<std::string, std::shared_ptr<Asf>> cache_;
};

/// Loads one indexed clip (reads its ASF; use a ClipLoader to share skeletons between clips).
inline Clip load_indexed_clip(const IndexRow& row) {
  ClipLoader loader;
  return loader.load(row);
}

// ------------------------------------------------------------------------------------------------
// A clip index into a MotionDatabase (offline; paper Sect. 6.1: the database of labelled clips):
// the one loop shared by puppetry-eval, puppetry-kinect-eval and puppetry-puppet.
// ------------------------------------------------------------------------------------------------

/// The label segments of an index row, as MotionDatabase::add_clip takes them.
inline std::vector<LabelSegment> label_segments(const IndexRow& r) {
  std::vector<LabelSegment> segs;
  segs.reserve(r.segments.size());
  for (const auto& s : r.segments) segs.push_back({s.cls, s.first, s.last});
  return segs;
}

/// Reads `index_path` and adds every clip to `db` (add_clip with the row's subject, class and
/// segments), in index order. After each clip, `on_clip(row, clip)` is called (the clip may be
/// moved from). `progress` prints the file being loaded on stderr. Returns the rows. Errors
/// (puppetry::Error) name the index and line, or the clip and frame.
template <class Features, class OnClip>
std::vector<IndexRow> add_indexed_clips(MotionDatabase<Features>& db, const std::string& index_path, bool progress,
                                        OnClip&& on_clip) {
  std::vector<IndexRow> rows = read_clip_index(index_path);
  ClipLoader loader;
  for (const auto& r : rows) {
    if (progress) std::fprintf(stderr, "\rloading %-40s", r.file.c_str());
    Clip c = loader.load(r);
    db.add_clip(c, r.subject, r.cls, label_segments(r));
    on_clip(r, c);
  }
  if (progress) std::fprintf(stderr, "\r%-60s\r", "");
  return rows;
}

/// The same without a per-clip callback.
template <class Features>
std::vector<IndexRow> add_indexed_clips(MotionDatabase<Features>& db, const std::string& index_path, bool progress = false) {
  return add_indexed_clips(db, index_path, progress, [](const IndexRow&, Clip&) {});
}

/// Reads `index_path` and loads every clip with its labels, in index order, as build_puppet's
/// sources (PuppetSources::clips; skeleton_name = the ASF file name). `progress` prints the file
/// being loaded on stderr. Errors name the index and line, or the clip and frame.
inline std::vector<LabelledClip> read_labelled_clips(const std::string& index_path, bool progress = false) {
  namespace fs = std::filesystem;
  if (!fs::exists(index_path)) throw Error(index_path + ": clip index not found");
  const std::vector<IndexRow> rows = read_clip_index(index_path);
  if (rows.empty()) throw Error(index_path + ": no clips");
  ClipLoader loader;
  std::vector<LabelledClip> out;
  out.reserve(rows.size());
  for (const auto& r : rows) {
    if (progress) std::fprintf(stderr, "\rloading %-40s", r.file.c_str());
    LabelledClip c;
    c.clip = loader.load(r);
    c.subject = r.subject;
    c.row_class = r.cls;
    c.segments = label_segments(r);
    c.skeleton_name = fs::path(r.asf_path).filename().string();
    out.push_back(std::move(c));
  }
  if (progress) std::fprintf(stderr, "\r%-60s\r", "");
  return out;
}

}  // namespace puppetry::asf
