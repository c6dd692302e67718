// puppetry adapters — BVH (Biovision hierarchy) motion files: write a puppetry Clip for engines,
// Blender, MotionBuilder (the paper's output path to the character, Sect. 6.1), and read BVH
// files from other tools back into a Clip.
//
// BVH rest frames are world-aligned, like puppetry's, so a joint's channels are its local
// rotation directly. Conventions of this adapter (tested in tests/io):
//   * channels: rotations in degrees, composed in the order listed, the first listed leftmost
//     ("Zrotation Xrotation Yrotation" is Rz*Rx*Ry); any order and subset is read. Position
//     channels give the joint's translation in its parent (they replace OFFSET): on the root
//     they are Pose::root, on other joints (6-channel files from MotionBuilder or Blender) the
//     first frame's value becomes the skeleton offset (a Pose has no per-joint translation;
//     BvhFile::max_translation_change says how much the file's values moved after that).
//   * End Site offsets become Skeleton::tips of their joint; an inner joint without one gets the
//     offset of its first child as tip.
//   * units: BVH carries none. The writer writes centimetres (WriteOptions::units_per_metre);
//     the reader takes ReadOptions::scale metres per file unit, default 0.01 (centimetres);
//     scale = 0 guesses the unit from the rest skeleton's size for human figures (metres,
//     centimetres, millimetres, inches or CMU ASF units).
//   * the writer writes ROOT channels "Xposition Yposition Zposition Zrotation Yrotation
//     Xrotation" and "Zrotation Yrotation Xrotation" on every other joint, angles kept continuous
//     from frame to frame; Frame Time = 1/fps. The reader turns 1/Frame Time back into the rate
//     (snapped to a whole number when within 1e-4 of one, as printed frame times are rounded).
// Bad input throws puppetry::Error "file:line: what was expected".
#pragma once

#include "../common/text.hpp"

#include <puppetry/core/clip.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace puppetry::bvh {

inline constexpr double kPi = 3.14159265358979323846;

/// A BVH channel.
enum class Channel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

inline const char* channel_name(Channel c) {
  static const char* const n[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  return n[static_cast<int>(c)];
}
inline bool is_rotation(Channel c) { return static_cast<int>(c) >= 3; }
inline int channel_axis(Channel c) { return static_cast<int>(c) % 3; }

struct WriteOptions {
  double units_per_metre = 100.0;  ///< file units per metre (100: centimetres)
  int decimals = 6;                ///< digits after the point for offsets, positions and angles
};

struct ReadOptions {
  double scale = 0.01;  ///< metres per file unit (0.01: centimetres; 1: metres); 0: guess
};

/// A parsed BVH file: the clip plus what the file said beyond it.
struct BvhFile {
  Clip clip;
  std::vector<std::vector<Channel>> channels;  ///< per joint (skeleton order), as in the file
  double frame_time = 0.0;                     ///< seconds, as written
  double scale = 0.01;                         ///< metres per file unit used
  double max_translation_change = 0.0;         ///< metres; non-root position channels vs frame 0
};

namespace detail {

inline Eigen::Quaterniond axis_rotation(int axis, double radians) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)));
}

/// Angles (a, b, c) with R = Rz(a) * Ry(b) * Rx(c), the solution closest to `prev` (continuity).
inline Eigen::Vector3d zyx_angles(const Eigen::Matrix3d& R, const Eigen::Vector3d& prev) {
  const double cb = std::hypot(R(0, 0), R(1, 0));
  double a, b, c;
  b = std::atan2(-R(2, 0), cb);
  if (cb > 1e-9) {
    a = std::atan2(R(1, 0), R(0, 0));
    c = std::atan2(R(2, 1), R(2, 2));
  } else {  // gimbal lock: only a - c (or a + c) is defined; keep c at its previous value's wrap
    c = 0.0;
    a = std::atan2(-R(0, 1), R(1, 1));
  }
  auto unwrap = [](double x, double ref) { return x + 2.0 * kPi * std::round((ref - x) / (2.0 * kPi)); };
  const Eigen::Vector3d s1(unwrap(a, prev[0]), unwrap(b, prev[1]), unwrap(c, prev[2]));
  const Eigen::Vector3d s2(unwrap(a + kPi, prev[0]), unwrap(kPi - b, prev[1]), unwrap(c + kPi, prev[2]));
  return (s1 - prev).squaredNorm() <= (s2 - prev).squaredNorm() ? s1 : s2;
}

inline std::string bvh_name(const std::string& n, int j) {
  std::string r = n;
  for (char& ch : r)
    if (text::is_space(ch) || ch == '{' || ch == '}' || ch == '\n') ch = '_';
  return r.empty() ? "joint" + std::to_string(j) : r;
}

inline void append_number(std::string& s, double v, int decimals) {
  char buf[64];
  if (v == 0.0) v = 0.0;  // no "-0"
  const int k = std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  if (k > 0 && k < static_cast<int>(sizeof buf)) s.append(buf, static_cast<std::size_t>(k));
  else s += std::to_string(v);
}

}  // namespace detail

/// Writes `clip` as BVH. Throws puppetry::Error on an invalid clip.
inline void write_bvh(std::ostream& out, const Clip& clip, const WriteOptions& opt = {}) {
  clip.validate();
  if (!(opt.units_per_metre > 0) || !std::isfinite(opt.units_per_metre))
    throw Error("write_bvh: invalid units_per_metre for clip '" + clip.name + "'");
  const Skeleton& s = clip.skeleton;
  const int n = s.size();
  const double k = opt.units_per_metre;
  const int dec = std::clamp(opt.decimals, 0, 17);

  // Depth-first order of the joints (the order of the BVH channels).
  std::vector<std::vector<int>> kids(static_cast<std::size_t>(n));
  for (int j = 1; j < n; ++j) kids[static_cast<std::size_t>(s.parents[j])].push_back(j);
  std::vector<int> order;
  std::vector<std::string> names(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    std::string nm = detail::bvh_name(s.names[j], j);
    for (int i = 0; i < j; ++i)
      if (names[static_cast<std::size_t>(i)] == nm) nm += "_" + std::to_string(j);
    names[static_cast<std::size_t>(j)] = nm;
  }

  std::string h = "HIERARCHY\n";
  auto vec = [&](const Eigen::Vector3d& v) {
    std::string r;
    for (int a = 0; a < 3; ++a) {
      r += ' ';
      detail::append_number(r, v[a] * k, dec);
    }
    return r;
  };
  struct Item { int joint; int depth; bool close; };
  std::vector<Item> stack{{0, 0, false}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const std::string ind(static_cast<std::size_t>(it.depth), '\t');
    if (it.close) {
      h += ind + "}\n";
      continue;
    }
    const int j = it.joint;
    order.push_back(j);
    h += ind + (j == 0 ? "ROOT " : "JOINT ") + names[static_cast<std::size_t>(j)] + "\n" + ind + "{\n";
    h += ind + "\tOFFSET" + vec(s.offsets[j]) + "\n";
    h += ind + (j == 0 ? "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                       : "\tCHANNELS 3 Zrotation Yrotation Xrotation\n");
    const auto& c = kids[static_cast<std::size_t>(j)];
    if (c.empty()) {
      h += ind + "\tEnd Site\n" + ind + "\t{\n" + ind + "\t\tOFFSET" + vec(s.tips[j]) + "\n" + ind + "\t}\n";
    }
    stack.push_back({j, it.depth, true});
    for (auto r = c.rbegin(); r != c.rend(); ++r) stack.push_back({*r, it.depth + 1, false});
  }
  h += "MOTION\nFrames: " + std::to_string(clip.frame_count()) + "\n";
  char ft[64];
  std::snprintf(ft, sizeof ft, "%.10g", 1.0 / clip.fps);
  h += std::string("Frame Time: ") + ft + "\n";
  out << h;

  std::vector<Eigen::Vector3d> prev(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  std::string line;
  const double deg = 180.0 / kPi;
  for (const Pose& p : clip.frames) {
    line.clear();
    for (int a = 0; a < 3; ++a) {
      if (a) line += ' ';
      detail::append_number(line, p.root[a] * k, dec);
    }
    for (int j : order) {
      const Eigen::Matrix3d R = p.local[static_cast<std::size_t>(j)].normalized().toRotationMatrix();
      const Eigen::Vector3d e = detail::zyx_angles(R, prev[static_cast<std::size_t>(j)]);
      prev[static_cast<std::size_t>(j)] = e;
      for (int a = 0; a < 3; ++a) {  // Z Y X
        line += ' ';
        detail::append_number(line, e[a] * deg, dec);
      }
    }
    line += '\n';
    out << line;
  }
  if (!out) throw Error("write_bvh: write failed for clip '" + clip.name + "'");
}

/// Writes `clip` to a BVH file.
inline void write_bvh(const std::string& path, const Clip& clip, const WriteOptions& opt = {}) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open for writing");
  write_bvh(f, clip, opt);
  f.close();
  if (!f) throw Error(path + ": write failed");
}

/// Metres per unit that makes a human figure of rest extent `extent` (file units) plausible
/// (1.75 m): metres, centimetres, millimetres, inches or CMU ASF units (1/0.45 inch).
inline double guess_scale(double extent) {
  const double candidates[] = {1.0, 0.01, 0.001, 0.0254, 0.0254 / 0.45};
  double best = 0.01, err = 1e300;
  if (!(extent > 0) || !std::isfinite(extent)) return best;
  for (double c : candidates) {
    const double e = std::abs(std::log(extent * c / 1.75));
    if (e < err) err = e, best = c;
  }
  return best;
}

/// Parses a BVH file held in `buf`.
inline BvhFile parse_bvh_text(std::string_view buf, const std::string& name_for_errors, const ReadOptions& opt = {}) {
  using text::fail;
  using text::quote;
  const std::string& file = name_for_errors;
  if (!(opt.scale >= 0) || !std::isfinite(opt.scale)) throw Error(file + ": invalid BVH scale");

  struct Node {
    std::string name;
    int parent = -1;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::vector<Channel> channels;
    bool have_offset = false, have_tip = false;
    Eigen::Vector3d tip = Eigen::Vector3d::Zero();
    int line = 0;
  };
  std::vector<Node> nodes;
  text::LineScanner sc(buf);
  std::string_view raw;
  std::vector<std::string_view> tok;

  auto next_tokens = [&]() -> bool {  // next non-empty line into tok
    while (sc.next(raw)) {
      if (raw.find('\0') != std::string_view::npos) fail(file, sc.number(), "not a BVH file: contains NUL bytes");
      text::split(raw, tok);
      if (!tok.empty()) return true;
    }
    return false;
  };

  if (!next_tokens()) fail(file, 1, "empty file: expected a BVH file starting with 'HIERARCHY'");
  if (!text::iequals(tok[0], "HIERARCHY") || tok.size() != 1)
    fail(file, sc.number(), "not a BVH file: expected 'HIERARCHY', found " + quote(tok[0]));

  // Hierarchy: a stack of open nodes (-2 marks an open End Site).
  std::vector<int> open;
  int pending = -1;  // node (or -2: End Site) declared, waiting for '{'
  bool saw_root = false, in_motion = false;
  for (;;) {
    if (!next_tokens()) break;
    const int ln = sc.number();
    std::size_t t = 0;
    while (t < tok.size()) {
      const std::string_view w = tok[t];
      if (pending != -1 && w != "{")
        fail(file, ln, "expected '{' after " + std::string(pending == -2 ? "End Site" : "joint '" + nodes[static_cast<std::size_t>(pending)].name + "'") +
                           ", found " + quote(w));
      if (w == "{") {
        if (pending == -1) fail(file, ln, "unexpected '{' (expected ROOT, JOINT or End Site before it)");
        open.push_back(pending);
        pending = -1;
        ++t;
        continue;
      }
      if (w == "}") {
        if (open.empty()) fail(file, ln, "unexpected '}' (no open joint)");
        const int top = open.back();
        if (top >= 0 && !nodes[static_cast<std::size_t>(top)].have_offset)
          fail(file, nodes[static_cast<std::size_t>(top)].line, "joint '" + nodes[static_cast<std::size_t>(top)].name + "' has no OFFSET");
        open.pop_back();
        ++t;
        continue;
      }
      if (text::iequals(w, "ROOT") || text::iequals(w, "JOINT")) {
        const bool is_root = text::iequals(w, "ROOT");
        if (t != 0) fail(file, ln, "expected " + std::string(w) + " at the start of a line");
        if (is_root && saw_root) fail(file, ln, "second ROOT: files with several hierarchies are not supported");
        if (!is_root && !saw_root) fail(file, ln, "expected ROOT before the first JOINT");
        if (!is_root && (open.empty() || open.back() < 0)) fail(file, ln, "JOINT outside a joint (expected it inside ROOT's braces)");
        if (is_root && !open.empty()) fail(file, ln, "ROOT inside a joint");
        std::size_t e = tok.size();
        if (e > 1 && tok[e - 1] == "{") --e;
        if (e < 2) fail(file, ln, "expected a joint name after " + std::string(w));
        Node nd;
        nd.name = std::string(tok[1]);
        for (std::size_t q = 2; q < e; ++q) nd.name += " " + std::string(tok[q]);
        nd.parent = is_root ? -1 : open.back();
        nd.line = ln;
        for (const Node& o : nodes)
          if (o.name == nd.name) fail(file, ln, "joint name '" + nd.name + "' repeated (first at line " + std::to_string(o.line) + ")");
        nodes.push_back(std::move(nd));
        saw_root = true;
        pending = static_cast<int>(nodes.size()) - 1;
        t = e;
        continue;
      }
      if (text::iequals(w, "End")) {
        if (t != 0 || tok.size() < 2 || !text::iequals(tok[1], "Site")) fail(file, ln, "expected 'End Site'");
        if (open.empty() || open.back() < 0) fail(file, ln, "End Site outside a joint");
        pending = -2;
        t = 2;
        continue;
      }
      if (text::iequals(w, "OFFSET")) {
        if (open.empty()) fail(file, ln, "OFFSET outside a joint");
        if (tok.size() - t < 4) fail(file, ln, "expected 3 numbers after OFFSET, found " + std::to_string(tok.size() - t - 1));
        Eigen::Vector3d v;
        for (int a = 0; a < 3; ++a)
          if (!text::parse_double(tok[t + 1 + static_cast<std::size_t>(a)], v[a]))
            fail(file, ln, "expected a number in OFFSET, found " + quote(tok[t + 1 + static_cast<std::size_t>(a)]));
        const int top = open.back();
        if (top == -2) {
          Node& par = nodes[static_cast<std::size_t>(open[open.size() - 2])];
          if (!par.have_tip) par.tip = v, par.have_tip = true;
        } else {
          Node& nd = nodes[static_cast<std::size_t>(top)];
          if (nd.have_offset) fail(file, ln, "second OFFSET for joint '" + nd.name + "'");
          nd.offset = v;
          nd.have_offset = true;
        }
        t += 4;
        continue;
      }
      if (text::iequals(w, "CHANNELS")) {
        if (open.empty() || open.back() < 0) fail(file, ln, "CHANNELS outside a joint (End Sites have no channels)");
        Node& nd = nodes[static_cast<std::size_t>(open.back())];
        if (!nd.channels.empty()) fail(file, ln, "second CHANNELS line for joint '" + nd.name + "'");
        int count = 0;
        if (t + 1 >= tok.size() || !text::parse_int(tok[t + 1], count) || count < 0 || count > 6)
          fail(file, ln, "expected a channel count 0-6 after CHANNELS, found " + (t + 1 < tok.size() ? quote(tok[t + 1]) : std::string("nothing")));
        if (tok.size() - t - 2 < static_cast<std::size_t>(count))
          fail(file, ln, "CHANNELS " + std::to_string(count) + " lists only " + std::to_string(tok.size() - t - 2) + " channels");
        for (int c = 0; c < count; ++c) {
          const std::string_view cn = tok[t + 2 + static_cast<std::size_t>(c)];
          int found = -1;
          for (int q = 0; q < 6; ++q)
            if (text::iequals(cn, channel_name(static_cast<Channel>(q)))) found = q;
          if (found < 0)
            fail(file, ln, "expected a channel name (Xposition ... Zrotation), found " + quote(cn));
          const Channel ch = static_cast<Channel>(found);
          if (std::find(nd.channels.begin(), nd.channels.end(), ch) != nd.channels.end())
            fail(file, ln, "channel " + quote(cn) + " repeated for joint '" + nd.name + "'");
          nd.channels.push_back(ch);
        }
        t += 2 + static_cast<std::size_t>(count);
        continue;
      }
      if (text::iequals(w, "MOTION")) {
        if (!saw_root) fail(file, ln, "MOTION before any ROOT (expected 'ROOT <name>')");
        if (!open.empty() || pending != -1)
          fail(file, ln, "MOTION inside joint '" + (open.empty() || open.back() < 0 ? std::string("End Site") : nodes[static_cast<std::size_t>(open.back())].name) +
                             "' (missing '}')");
        in_motion = true;
        break;
      }
      fail(file, ln, "expected ROOT, JOINT, End Site, OFFSET, CHANNELS, '{', '}' or MOTION, found " + quote(w));
    }
    if (in_motion) break;
  }
  if (!saw_root) fail(file, sc.number(), "no ROOT joint: expected 'ROOT <name>' after HIERARCHY");
  if (!in_motion) {
    if (!open.empty() || pending != -1) fail(file, sc.number(), "file ends inside the hierarchy (missing '}')");
    fail(file, sc.number(), "missing MOTION section after the hierarchy");
  }

  // MOTION header.
  int frames = 0;
  double frame_time = 0.0;
  if (!next_tokens()) fail(file, sc.number(), "expected 'Frames: <count>' after MOTION, found end of file");
  {
    std::vector<std::string_view> w = tok;
    std::string joined;
    for (auto x : w) joined += std::string(x) + " ";
    std::string_view j = joined;
    if (!(text::iequals(w[0], "Frames:") && w.size() == 2 && text::parse_int(w[1], frames)) &&
        !(w.size() == 3 && text::iequals(w[0], "Frames") && w[1] == ":" && text::parse_int(w[2], frames)))
      fail(file, sc.number(), "expected 'Frames: <count>', found " + quote(text::trim(j)));
    if (frames < 0) fail(file, sc.number(), "expected a non-negative frame count, found " + std::to_string(frames));
  }
  const int frames_line = sc.number();
  if (!next_tokens()) fail(file, sc.number(), "expected 'Frame Time: <seconds>' after 'Frames:', found end of file");
  {
    bool ok = false;
    if (tok.size() == 3 && text::iequals(tok[0], "Frame") && text::iequals(tok[1], "Time:"))
      ok = text::parse_double(tok[2], frame_time);
    else if (tok.size() == 4 && text::iequals(tok[0], "Frame") && text::iequals(tok[1], "Time") && tok[2] == ":")
      ok = text::parse_double(tok[3], frame_time);
    if (!ok) fail(file, sc.number(), "expected 'Frame Time: <seconds>', found " + quote(text::trim(raw)));
    if (!(frame_time > 0)) fail(file, sc.number(), "expected a positive frame time, found " + quote(tok.back()));
  }

  const int nj = static_cast<int>(nodes.size());
  std::size_t total = 0;
  for (const Node& nd : nodes) total += nd.channels.size();
  std::vector<std::vector<double>> values;
  std::vector<int> value_lines;
  values.reserve(static_cast<std::size_t>(std::min(frames, 4096)));
  while (next_tokens()) {
    if (static_cast<int>(values.size()) >= frames)
      fail(file, sc.number(), "more frames than 'Frames: " + std::to_string(frames) + "' (line " + std::to_string(frames_line) + ") declares");
    if (tok.size() != total)
      fail(file, sc.number(), "frame " + std::to_string(values.size() + 1) + " has " + std::to_string(tok.size()) +
                                  " values, expected " + std::to_string(total) + " (one per channel)");
    std::vector<double> v(total);
    for (std::size_t c = 0; c < total; ++c)
      if (!text::parse_double(tok[c], v[c]))
        fail(file, sc.number(), "expected a finite number in frame " + std::to_string(values.size() + 1) + ", found " + quote(tok[c]));
    values.push_back(std::move(v));
    value_lines.push_back(sc.number());
  }
  if (static_cast<int>(values.size()) < frames)
    fail(file, sc.number(), "truncated: 'Frames: " + std::to_string(frames) + "' (line " + std::to_string(frames_line) +
                                ") but the file ends after " + std::to_string(values.size()) + " frames");

  // Scale.
  double scale = opt.scale;
  if (scale == 0.0) {
    std::vector<Eigen::Vector3d> pos(static_cast<std::size_t>(nj));
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (int j = 0; j < nj; ++j) {
      const Node& nd = nodes[static_cast<std::size_t>(j)];
      pos[static_cast<std::size_t>(j)] = nd.parent < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(pos[static_cast<std::size_t>(nd.parent)] + nd.offset);
      lo = lo.cwiseMin(pos[static_cast<std::size_t>(j)]);
      hi = hi.cwiseMax(pos[static_cast<std::size_t>(j)]);
      if (nd.have_tip) {
        lo = lo.cwiseMin(pos[static_cast<std::size_t>(j)] + nd.tip);
        hi = hi.cwiseMax(pos[static_cast<std::size_t>(j)] + nd.tip);
      }
    }
    scale = guess_scale((hi - lo).maxCoeff());
  }

  BvhFile out;
  out.frame_time = frame_time;
  out.scale = scale;
  Clip& clip = out.clip;
  clip.name = std::filesystem::path(file).stem().string();
  double fps = 1.0 / frame_time;
  if (std::abs(fps - std::round(fps)) < 1e-4 * fps) fps = std::round(fps);
  if (!std::isfinite(fps) || !(fps > 0)) fail(file, frames_line + 1, "frame time gives an invalid frame rate");
  clip.fps = fps;

  // Skeleton: offsets (non-root position channels: frame 0), tips.
  std::vector<std::size_t> first_channel(static_cast<std::size_t>(nj));
  {
    std::size_t c = 0;
    for (int j = 0; j < nj; ++j) {
      first_channel[static_cast<std::size_t>(j)] = c;
      c += nodes[static_cast<std::size_t>(j)].channels.size();
    }
  }
  for (int j = 0; j < nj; ++j) {
    Node& nd = nodes[static_cast<std::size_t>(j)];
    Eigen::Vector3d off = nd.offset;
    if (j > 0 && !values.empty())
      for (std::size_t c = 0; c < nd.channels.size(); ++c)
        if (!is_rotation(nd.channels[c])) off[channel_axis(nd.channels[c])] = values[0][first_channel[static_cast<std::size_t>(j)] + c];
    clip.skeleton.add(nd.name, nd.parent, off * scale, nd.tip * scale);
    if (!std::isfinite(clip.skeleton.offsets.back().squaredNorm()) || !std::isfinite(clip.skeleton.tips.back().squaredNorm()))
      fail(file, nd.line, "joint '" + nd.name + "' offset is too large");
  }
  for (int j = 0; j < nj; ++j)
    if (!nodes[static_cast<std::size_t>(j)].have_tip) {
      const auto kids = clip.skeleton.children(j);
      if (!kids.empty()) clip.skeleton.tips[static_cast<std::size_t>(j)] = clip.skeleton.offsets[static_cast<std::size_t>(kids.front())];
    }
  for (int j = 0; j < nj; ++j) out.channels.push_back(nodes[static_cast<std::size_t>(j)].channels);

  // Frames.
  const double rad = kPi / 180.0;
  clip.frames.resize(values.size(), Pose(nj));
  for (std::size_t f = 0; f < values.size(); ++f) {
    Pose& p = clip.frames[f];
    p.root = clip.skeleton.offsets[0];
    for (int j = 0; j < nj; ++j) {
      const Node& nd = nodes[static_cast<std::size_t>(j)];
      const double* x = values[f].data() + first_channel[static_cast<std::size_t>(j)];
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      for (std::size_t c = 0; c < nd.channels.size(); ++c) {
        const Channel ch = nd.channels[c];
        if (is_rotation(ch)) {
          q = q * detail::axis_rotation(channel_axis(ch), x[c] * rad);
        } else if (j == 0) {
          p.root[channel_axis(ch)] = x[c] * scale;
        } else {
          const double d = std::abs(x[c] * scale - clip.skeleton.offsets[static_cast<std::size_t>(j)][channel_axis(ch)]);
          out.max_translation_change = std::max(out.max_translation_change, d);
        }
      }
      p.local[static_cast<std::size_t>(j)] = q.normalized();
    }
    if (!p.valid()) fail(file, value_lines[f], "frame " + std::to_string(f + 1) + " gives a non-finite pose");
  }
  return out;
}

/// Parses a BVH file from a stream into a Clip (named after the stem of `name_for_errors`).
inline Clip parse_bvh(std::istream& in, const std::string& name_for_errors, const ReadOptions& opt = {}) {
  const std::string buf = text::slurp(in);
  return parse_bvh_text(buf, name_for_errors, opt).clip;
}

/// Reads a BVH file into a Clip (named after the file's stem).
inline Clip read_bvh(const std::string& path, const ReadOptions& opt = {}) {
  const std::string buf = text::read_file(path);
  return parse_bvh_text(buf, path, opt).clip;
}

/// Reads a BVH file with the details (channels, frame time, scale used).
inline BvhFile read_bvh_file(const std::string& path, const ReadOptions& opt = {}) {
  const std::string buf = text::read_file(path);
  return parse_bvh_text(buf, path, opt);
}

}  // namespace puppetry::bvh
