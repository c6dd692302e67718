// puppetry adapters — Acclaim ASF skeletons and AMC motions (the CMU database the paper's
// implementation uses, Sect. 6.1) converted to puppetry's Skeleton / Clip (world-aligned rest
// frames, metres, +Y up).
//
// Reading (whole Acclaim format, not only CMU's common case):
//   ASF  :version :name :units (mass, length, angle deg|rad) :documentation
//        :root (order = AMC channel order, axis = rotation order, position, orientation)
//        :bonedata (begin/end blocks: id name direction length axis <x y z ORDER>
//                   dof <any order and subset of rx ry rz tx ty tz l> limits bodymass cofmass)
//        :hierarchy (begin, "parent child child ...", end); :skin and unknown sections skipped.
//   AMC  comment/header lines (#..., :FULLY-SPECIFIED, :DEGREES or :RADIANS), then frames: a
//        line holding the frame number, then one line per bone "name v1 v2 ..." in the bone's
//        dof order (the root's values in its `order`). LF and CRLF both accepted.
//
// Conversion (documented contract, tested in tests/io):
//   * joints = the ASF root + every bone, in depth-first :hierarchy order (CMU: 31 joints), named
//     as in the ASF ("root" for the root).
//   * lengths: metres = value * metres_per_unit, metres_per_unit = 0.0254 / (:units length; 1 when absent)
//     (Acclaim lengths are inches scaled by the `length` factor: CMU's `length 0.45` makes one
//     unit 1/0.45 inch = 0.056444 m). Root translations in the AMC use the same factor.
//   * rotation orders: an order string "ABC" (axis line, root axis) or a dof list "ra rb rc"
//     means A applied first: R = R_C * R_B * R_A (so `axis XYZ` is Rz*Ry*Rx).
//   * every rest frame is world-aligned: a bone's local rotation is C * M * C^-1, with C the
//     rotation of the bone's `axis` (its own order) and M the AMC rotation composed in the dof
//     order. For the root, C comes from `orientation` and M from the RX RY RZ values composed in
//     the root's `axis` order.
//   * offsets[j] = direction * length of j's parent bone (children of the root: zero, they start
//     at the root); offsets[0] = the root `position`; tips[j] = j's own direction * length.
//   * Pose::root = the AMC root translation in metres (root axes without a translation channel
//     keep the ASF root `position`).
//   * Bone translation dofs (tx ty tz l on a non-root bone) are parsed, checked and kept in
//     AmcMotion, but a puppetry::Pose carries rotations only, so they do not reach the Clip.
// Bad input throws puppetry::Error "file:line: what was expected"; values are never NaN.
#pragma once

#include "../common/text.hpp"

#include <puppetry/core/clip.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <istream>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace puppetry::asf {

/// One degree of freedom of an ASF bone or of the root.
enum class Dof { rx, ry, rz, tx, ty, tz, l };

inline const char* dof_name(Dof d) {
  static const char* const n[] = {"rx", "ry", "rz", "tx", "ty", "tz", "l"};
  return n[static_cast<int>(d)];
}
inline bool is_rotation(Dof d) { return d == Dof::rx || d == Dof::ry || d == Dof::rz; }
inline int dof_axis(Dof d) {  // 0,1,2 for x,y,z rotations/translations; -1 for l
  switch (d) {
    case Dof::rx: case Dof::tx: return 0;
    case Dof::ry: case Dof::ty: return 1;
    case Dof::rz: case Dof::tz: return 2;
    default: return -1;
  }
}

/// The :units section. `length` is the Acclaim scale factor (see metres_per_unit).
struct Units {
  double mass = 1.0;
  double length = 1.0;
  bool degrees = true;  ///< `angle deg` (default) or `angle rad`
};

/// One ASF joint: the root (index 0) or a bone. Angles are stored in radians, lengths in ASF
/// units as written (multiply by Asf::metres_per_unit for metres).
struct Bone {
  std::string name;
  int id = 0;                                            ///< `id` (0 for the root)
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();   ///< unit vector, world axes at rest
  double length = 0.0;                                   ///< ASF units
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();        ///< `axis` angles (root: `orientation`), radians
  std::string axis_order = "XYZ";                        ///< order of `axis` (root: `axis`)
  std::vector<Dof> dofs;                                 ///< AMC channel order (root: `order`)
  /// Per dof (min, max): radians for rotations, ASF units for translations; +-inf allowed.
  std::vector<std::pair<double, double>> limits;
  double bodymass = 0.0, cofmass = 0.0;
  int line = 0;                                          ///< line of `begin` (root: `:root`)
  int channel = 0;                                       ///< first AMC value of this joint in AmcMotion
};

/// A parsed ASF file and its conversion to a puppetry Skeleton. bones[j] describes skeleton joint j.
struct Asf {
  puppetry::Skeleton skeleton;
  std::vector<Bone> bones;                 ///< bones[0] is the root; same order as skeleton
  std::vector<Eigen::Quaterniond> axis_rotation;  ///< C per joint (bone `axis`, root `orientation`)
  Units units;
  double metres_per_unit = 0.0254;         ///< 0.0254 / units.length
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();  ///< `:root position`, ASF units
  std::string version, name, documentation;
  std::string file;                        ///< path or name used in error messages
  int channel_count = 0;                   ///< AMC values per frame (all joints' dofs)

  /// Joint index of a bone name, or -1.
  int find(const std::string& bone) const { return skeleton.find(bone); }
};

/// Raw AMC values: per frame, channel_count numbers (joint j's dofs start at bones[j].channel),
/// in the file's units (angles as the file says, lengths in ASF units).
struct AmcMotion {
  std::vector<std::vector<double>> frames;
  std::vector<int> frame_numbers;  ///< as written in the file
  std::vector<int> frame_lines;    ///< line of each frame number
  bool degrees = true;             ///< angle unit of the values
  std::string file;
};

/// Rotation from three angles (radians, x y z) applied in `order` ("XYZ": x first, Rz*Ry*Rx).
inline Eigen::Quaterniond euler_rotation(const Eigen::Vector3d& xyz, const std::string& order) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (char c : order) {
    const int a = (c == 'X' || c == 'x') ? 0 : (c == 'Y' || c == 'y') ? 1 : 2;
    q = Eigen::Quaterniond(Eigen::AngleAxisd(xyz[a], Eigen::Vector3d::Unit(a))) * q;
  }
  return q.normalized();
}

inline constexpr double kPi = 3.14159265358979323846;

namespace detail {

using text::fail;
using text::quote;

struct SrcLine {
  int number = 0;
  std::string_view text;                   // comment-stripped, trimmed
  std::vector<std::string_view> tok;
};

inline bool parse_order(std::string_view s, std::string& out) {
  if (s.size() != 3) return false;
  std::string o = text::lower(s);
  for (char& c : o) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  std::string sorted = o;
  std::sort(sorted.begin(), sorted.end());
  if (sorted != "XYZ") return false;
  out = o;
  return true;
}

inline bool parse_dof(std::string_view s, Dof& d) {
  const std::string l = text::lower(s);
  static const char* const names[] = {"rx", "ry", "rz", "tx", "ty", "tz", "l"};
  for (int k = 0; k < 7; ++k)
    if (l == names[k]) {
      d = static_cast<Dof>(k);
      return true;
    }
  return false;
}

inline double number(const std::string& file, const SrcLine& L, std::size_t k, const char* what,
                     bool allow_inf = false) {
  if (k >= L.tok.size())
    fail(file, L.number, std::string("expected ") + what + " after " + quote(L.tok[0]) + ", found end of line");
  double v = 0;
  if (!text::parse_double(L.tok[k], v, allow_inf))
    fail(file, L.number, std::string("expected a number for ") + what + ", found " + quote(L.tok[k]));
  return v;
}

inline Eigen::Vector3d vec3(const std::string& file, const SrcLine& L, const char* what) {
  if (L.tok.size() < 4)
    fail(file, L.number, std::string("expected 3 numbers for ") + what + ", found " + std::to_string(L.tok.size() - 1));
  Eigen::Vector3d v;
  for (int a = 0; a < 3; ++a) v[a] = number(file, L, static_cast<std::size_t>(a + 1), what);
  return v;
}

inline void expect_count(const std::string& file, const SrcLine& L, std::size_t n, const char* what) {
  if (L.tok.size() != n + 1)
    fail(file, L.number, std::string("expected ") + std::to_string(n) + " value" + (n == 1 ? "" : "s") + " for " +
                             what + ", found " + std::to_string(L.tok.size() - 1));
}

inline bool is_section(const SrcLine& L) { return !L.tok.empty() && L.tok[0].size() > 1 && L.tok[0][0] == ':'; }

}  // namespace detail

/// Parses an ASF skeleton held in `buf`. `name_for_errors` names the source in error messages.
inline Asf parse_asf_text(std::string_view buf, const std::string& name_for_errors) {
  using namespace detail;
  const std::string& file = name_for_errors;

  std::vector<SrcLine> lines;
  {
    text::LineScanner sc(buf);
    std::string_view l;
    while (sc.next(l)) {
      SrcLine s;
      s.number = sc.number();
      s.text = text::trim(text::strip_comment(l));
      if (s.text.empty()) continue;
      text::split(s.text, s.tok);
      lines.push_back(std::move(s));
    }
  }
  if (lines.empty())
    fail(file, 1, "empty file: expected an ASF skeleton (sections ':units', ':root', ':bonedata', ':hierarchy')");
  if (!is_section(lines[0]))
    fail(file, lines[0].number,
         "not an ASF file: expected a section keyword such as ':version', ':units', ':root' or ':bonedata', found " +
             quote(lines[0].tok[0]));
  for (char c : buf)
    if (c == '\0') fail(file, 1, "not an ASF file: contains NUL bytes (binary data)");

  Asf asf;
  asf.file = file;
  Bone root;
  root.name = "root";
  root.dofs = {Dof::tx, Dof::ty, Dof::tz, Dof::rx, Dof::ry, Dof::rz};
  std::vector<Bone> bones;  // in :bonedata order
  bool have_root = false, have_bonedata = false, have_hierarchy = false;
  struct HierEntry { std::string parent; int line; };
  std::unordered_map<std::string, HierEntry> parent_of;
  std::vector<std::pair<std::string, std::vector<std::string>>> hier_children;  // in file order
  std::unordered_map<std::string, int> hier_line;
  int bonedata_line = 0, hierarchy_line = 0;
  const int last_line = lines.back().number;

  std::size_t i = 0;
  const std::size_t n = lines.size();
  while (i < n) {
    const SrcLine& S = lines[i];
    if (!is_section(S))
      fail(file, S.number, "expected a section keyword (':units', ':root', ':bonedata', ':hierarchy', ...), found " +
                               quote(S.tok[0]));
    const std::string key = text::lower(S.tok[0]);
    ++i;
    if (key == ":version") {
      asf.version = S.tok.size() > 1 ? std::string(S.tok[1]) : std::string();
    } else if (key == ":name") {
      asf.name = S.tok.size() > 1 ? std::string(text::trim(S.text.substr(S.tok[0].size()))) : std::string();
    } else if (key == ":units") {
      for (; i < n && !is_section(lines[i]); ++i) {
        const SrcLine& L = lines[i];
        const std::string k = text::lower(L.tok[0]);
        if (k == "mass") {
          expect_count(file, L, 1, "mass");
          asf.units.mass = number(file, L, 1, "mass");
        } else if (k == "length") {
          expect_count(file, L, 1, "length");
          asf.units.length = number(file, L, 1, "length");
          if (!(asf.units.length > 0))
            fail(file, L.number, "expected a positive length unit, found " + quote(L.tok[1]));
        } else if (k == "angle") {
          expect_count(file, L, 1, "angle");
          const std::string v = text::lower(L.tok[1]);
          if (v == "deg" || v == "degree" || v == "degrees") asf.units.degrees = true;
          else if (v == "rad" || v == "radian" || v == "radians") asf.units.degrees = false;
          else fail(file, L.number, "expected 'deg' or 'rad' for the angle unit, found " + quote(L.tok[1]));
        } else if (L.tok.size() < 2) {
          fail(file, L.number, "expected '<unit> <value>' in :units, found " + quote(L.tok[0]));
        }  // other units (e.g. time) are allowed and ignored
      }
    } else if (key == ":documentation") {
      for (; i < n && !is_section(lines[i]); ++i) {
        asf.documentation += std::string(lines[i].text);
        asf.documentation += '\n';
      }
    } else if (key == ":root") {
      if (have_root) fail(file, S.number, "second ':root' section");
      have_root = true;
      root.line = S.number;
      for (; i < n && !is_section(lines[i]); ++i) {
        const SrcLine& L = lines[i];
        const std::string k = text::lower(L.tok[0]);
        if (k == "order") {
          root.dofs.clear();
          for (std::size_t t = 1; t < L.tok.size(); ++t) {
            Dof d;
            if (!parse_dof(L.tok[t], d) || d == Dof::l)
              fail(file, L.number, "expected a root channel (TX TY TZ RX RY RZ) in 'order', found " + quote(L.tok[t]));
            if (std::find(root.dofs.begin(), root.dofs.end(), d) != root.dofs.end())
              fail(file, L.number, "root channel " + quote(L.tok[t]) + " repeated in 'order'");
            root.dofs.push_back(d);
          }
        } else if (k == "axis") {
          expect_count(file, L, 1, "the root axis order");
          if (!parse_order(L.tok[1], root.axis_order))
            fail(file, L.number, "expected a rotation order such as XYZ for the root axis, found " + quote(L.tok[1]));
        } else if (k == "position") {
          expect_count(file, L, 3, "the root position");
          asf.root_position = vec3(file, L, "the root position");
        } else if (k == "orientation") {
          expect_count(file, L, 3, "the root orientation");
          root.axis = vec3(file, L, "the root orientation");
        } else {
          fail(file, L.number, "unknown :root keyword " + quote(L.tok[0]) +
                                   " (expected 'order', 'axis', 'position' or 'orientation')");
        }
      }
    } else if (key == ":bonedata") {
      if (have_bonedata) fail(file, S.number, "second ':bonedata' section");
      have_bonedata = true;
      bonedata_line = S.number;
      while (i < n && !is_section(lines[i])) {
        const SrcLine& B = lines[i];
        if (!text::iequals(B.tok[0], "begin") || B.tok.size() != 1)
          fail(file, B.number, "expected 'begin' to start a bone in :bonedata, found " + quote(B.tok[0]));
        ++i;
        Bone bone;
        bone.line = B.number;
        bool have_name = false, have_dir = false, have_len = false, have_limits = false, ended = false;
        while (i < n) {
          const SrcLine& L = lines[i];
          if (is_section(L)) break;
          const std::string k = text::lower(L.tok[0]);
          if (k == "end") {
            if (L.tok.size() != 1) fail(file, L.number, "expected nothing after 'end'");
            ended = true;
            ++i;
            break;
          }
          if (k == "begin")
            fail(file, L.number, "expected 'end' before the next 'begin' (bone begun at line " +
                                     std::to_string(B.number) + ")");
          if (k == "id") {
            expect_count(file, L, 1, "id");
            if (!text::parse_int(L.tok[1], bone.id)) fail(file, L.number, "expected an integer id, found " + quote(L.tok[1]));
          } else if (k == "name") {
            expect_count(file, L, 1, "name");
            bone.name = std::string(L.tok[1]);
            have_name = true;
          } else if (k == "direction") {
            expect_count(file, L, 3, "direction");
            bone.direction = vec3(file, L, "direction");
            have_dir = true;
          } else if (k == "length") {
            expect_count(file, L, 1, "length");
            bone.length = number(file, L, 1, "length");
            if (bone.length < 0) fail(file, L.number, "expected a non-negative bone length, found " + quote(L.tok[1]));
            have_len = true;
          } else if (k == "axis") {
            if (L.tok.size() != 5 && L.tok.size() != 4)
              fail(file, L.number, "expected 'axis <x> <y> <z> <order>', found " + std::to_string(L.tok.size() - 1) + " values");
            for (int a = 0; a < 3; ++a) bone.axis[a] = number(file, L, static_cast<std::size_t>(a + 1), "axis");
            if (L.tok.size() == 5 && !parse_order(L.tok[4], bone.axis_order))
              fail(file, L.number, "expected a rotation order such as XYZ after the axis angles, found " + quote(L.tok[4]));
          } else if (k == "dof") {
            if (have_limits) fail(file, L.number, "'dof' after 'limits' (limits must follow the dof line)");
            bone.dofs.clear();
            for (std::size_t t = 1; t < L.tok.size(); ++t) {
              Dof d;
              if (!parse_dof(L.tok[t], d))
                fail(file, L.number, "expected a dof (rx ry rz tx ty tz l), found " + quote(L.tok[t]));
              if (std::find(bone.dofs.begin(), bone.dofs.end(), d) != bone.dofs.end())
                fail(file, L.number, "dof " + quote(L.tok[t]) + " repeated");
              bone.dofs.push_back(d);
            }
          } else if (k == "limits") {
            // Pairs "(min max)", possibly spread over the following lines, one per dof.
            have_limits = true;
            std::vector<std::pair<int, std::string_view>> toks;  // (line, token) with parens split
            const std::size_t want = bone.dofs.size();
            if (want == 0) fail(file, L.number, "'limits' without a preceding 'dof' line");
            auto add_tokens = [&toks](const SrcLine& src, std::size_t from) {
              for (std::size_t t = from; t < src.tok.size(); ++t) {
                std::string_view s = src.tok[t];
                while (!s.empty()) {
                  if (s.front() == '(' || s.front() == ')') {
                    toks.push_back({src.number, s.substr(0, 1)});
                    s.remove_prefix(1);
                    continue;
                  }
                  std::size_t e = s.find_first_of("()");
                  if (e == std::string_view::npos) e = s.size();
                  toks.push_back({src.number, s.substr(0, e)});
                  s.remove_prefix(e);
                }
              }
            };
            add_tokens(L, 1);
            auto pairs_in = [&toks]() {
              std::size_t c = 0;
              for (auto& t : toks) c += t.second == ")";
              return c;
            };
            while (pairs_in() < want && i + 1 < n && !lines[i + 1].tok.empty() && lines[i + 1].tok[0].front() == '(') {
              ++i;
              add_tokens(lines[i], 0);
            }
            std::size_t t = 0;
            for (std::size_t p = 0; p < want; ++p) {
              const int ln = t < toks.size() ? toks[t].first : lines[i].number;
              if (t + 4 > toks.size())
                fail(file, ln, "expected " + std::to_string(want) + " limit pairs '(min max)' for the " +
                                   std::to_string(want) + " dofs, found " + std::to_string(p));
              double lo = 0, hi = 0;
              if (toks[t].second != "(") fail(file, toks[t].first, "expected '(' to open a limit pair, found " + quote(toks[t].second));
              if (!text::parse_double(toks[t + 1].second, lo, true))
                fail(file, toks[t + 1].first, "expected a number for a limit, found " + quote(toks[t + 1].second));
              if (!text::parse_double(toks[t + 2].second, hi, true))
                fail(file, toks[t + 2].first, "expected a number for a limit, found " + quote(toks[t + 2].second));
              if (toks[t + 3].second != ")") fail(file, toks[t + 3].first, "expected ')' to close a limit pair, found " + quote(toks[t + 3].second));
              if (lo > hi) fail(file, toks[t].first, "limit minimum is greater than its maximum");
              bone.limits.push_back({lo, hi});
              t += 4;
            }
            if (t != toks.size())
              fail(file, toks[t].first, "expected " + std::to_string(want) + " limit pairs for the dofs (" +
                                            std::to_string(want) + "), found more");
          } else if (k == "bodymass") {
            expect_count(file, L, 1, "bodymass");
            bone.bodymass = number(file, L, 1, "bodymass");
          } else if (k == "cofmass") {
            expect_count(file, L, 1, "cofmass");
            bone.cofmass = number(file, L, 1, "cofmass");
          } else {
            fail(file, L.number, "unknown bone keyword " + quote(L.tok[0]) +
                                     " (expected id, name, direction, length, axis, dof, limits, bodymass, cofmass or end)");
          }
          ++i;
        }
        if (!ended)
          fail(file, i < n ? lines[i].number : last_line,
               "expected 'end' to close the bone begun at line " + std::to_string(B.number));
        if (!have_name) fail(file, B.number, "bone has no 'name'");
        if (!have_dir) fail(file, B.number, "bone '" + bone.name + "' has no 'direction'");
        if (!have_len) fail(file, B.number, "bone '" + bone.name + "' has no 'length'");
        if (text::iequals(bone.name, "root")) fail(file, B.number, "a bone may not be called 'root'");
        const double dn = bone.direction.norm();
        if (dn > 0) bone.direction /= dn;
        else if (bone.length > 0) fail(file, B.number, "bone '" + bone.name + "' has a zero direction and a non-zero length");
        if (!bone.limits.empty() && bone.limits.size() != bone.dofs.size())
          fail(file, B.number, "bone '" + bone.name + "' has " + std::to_string(bone.limits.size()) + " limits for " +
                                   std::to_string(bone.dofs.size()) + " dofs");
        for (const Bone& o : bones)
          if (o.name == bone.name)
            fail(file, B.number, "bone name '" + bone.name + "' repeated (first at line " + std::to_string(o.line) + ")");
        bones.push_back(std::move(bone));
      }
    } else if (key == ":hierarchy") {
      if (have_hierarchy) fail(file, S.number, "second ':hierarchy' section");
      have_hierarchy = true;
      hierarchy_line = S.number;
      if (i >= n || is_section(lines[i]) || !text::iequals(lines[i].tok[0], "begin"))
        fail(file, i < n ? lines[i].number : S.number, "expected 'begin' after ':hierarchy'");
      ++i;
      bool ended = false;
      for (; i < n && !is_section(lines[i]); ++i) {
        const SrcLine& L = lines[i];
        if (text::iequals(L.tok[0], "end") && L.tok.size() == 1) {
          ended = true;
          ++i;
          break;
        }
        if (L.tok.size() < 2) fail(file, L.number, "expected 'parent child [child ...]' in :hierarchy, found " + quote(L.tok[0]));
        std::string parent(L.tok[0]);
        std::vector<std::string> kids;
        for (std::size_t t = 1; t < L.tok.size(); ++t) {
          std::string c(L.tok[t]);
          if (c == "root") fail(file, L.number, "'root' cannot be a child in :hierarchy (cycle through the root)");
          if (c == parent) fail(file, L.number, "bone '" + c + "' is its own parent (cycle) in :hierarchy");
          auto it = parent_of.find(c);
          if (it != parent_of.end())
            fail(file, L.number, "bone '" + c + "' has two parents in :hierarchy ('" + it->second.parent + "' at line " +
                                     std::to_string(it->second.line) + " and '" + parent + "')");
          parent_of[c] = {parent, L.number};
          kids.push_back(c);
        }
        if (!hier_line.count(parent)) hier_line[parent] = L.number;
        hier_children.push_back({parent, std::move(kids)});
      }
      if (!ended) fail(file, i < n ? lines[i].number : last_line, "expected 'end' to close :hierarchy (begun at line " +
                                                                      std::to_string(S.number) + ")");
    } else {
      // :skin and unknown sections: skip their lines.
      while (i < n && !is_section(lines[i])) ++i;
    }
  }
  if (!have_root) fail(file, last_line, "missing ':root' section (expected 'order', 'axis', 'position', 'orientation')");
  if (!have_bonedata)
    fail(file, hierarchy_line ? hierarchy_line : last_line, "missing ':bonedata' section (expected before ':hierarchy')");
  if (!have_hierarchy && !bones.empty())
    fail(file, last_line, "missing ':hierarchy' section (expected after ':bonedata', line " + std::to_string(bonedata_line) + ")");

  // Resolve the hierarchy into a depth-first joint order.
  std::unordered_map<std::string, int> bone_index;
  for (std::size_t b = 0; b < bones.size(); ++b) bone_index[bones[b].name] = static_cast<int>(b);
  std::unordered_map<std::string, std::vector<std::string>> children;
  for (const auto& [parent, kids] : hier_children) {
    const int ln = parent_of.count(kids.front()) ? parent_of[kids.front()].line : hierarchy_line;
    if (parent != "root" && !bone_index.count(parent))
      fail(file, ln, "bone '" + parent + "' in :hierarchy is not defined in :bonedata");
    for (const auto& c : kids) {
      if (!bone_index.count(c)) fail(file, parent_of[c].line, "bone '" + c + "' in :hierarchy is not defined in :bonedata");
      children[parent].push_back(c);
    }
  }
  for (const Bone& b : bones)
    if (!parent_of.count(b.name))
      fail(file, b.line, "bone '" + b.name + "' is not attached in :hierarchy (no parent, expected a line '<parent> " + b.name + "')");
  // Cycles: every bone has one parent; walking up must reach the root.
  for (const Bone& b : bones) {
    std::string cur = b.name;
    for (std::size_t steps = 0; cur != "root"; ++steps) {
      if (steps > bones.size())
        fail(file, parent_of[b.name].line, "cycle in :hierarchy through bone '" + b.name + "' (never reaches 'root')");
      cur = parent_of[cur].parent;
    }
  }

  std::vector<std::string> order;
  std::vector<int> parent_joint;
  {
    std::vector<std::pair<std::string, int>> stack{{"root", -1}};
    while (!stack.empty()) {
      auto [name, par] = stack.back();
      stack.pop_back();
      const int me = static_cast<int>(order.size());
      order.push_back(name);
      parent_joint.push_back(par);
      auto it = children.find(name);
      if (it != children.end())
        for (auto k = it->second.rbegin(); k != it->second.rend(); ++k) stack.push_back({*k, me});
    }
  }

  asf.units.length = asf.units.length > 0 ? asf.units.length : 1.0;
  asf.metres_per_unit = 0.0254 / asf.units.length;
  const double ang = asf.units.degrees ? kPi / 180.0 : 1.0;
  const double mpu = asf.metres_per_unit;

  root.axis *= ang;
  asf.bones.push_back(root);
  for (std::size_t j = 1; j < order.size(); ++j) {
    Bone b = bones[static_cast<std::size_t>(bone_index[order[j]])];
    b.axis *= ang;
    for (std::size_t d = 0; d < b.limits.size(); ++d)
      if (is_rotation(b.dofs[d])) {
        b.limits[d].first *= ang;
        b.limits[d].second *= ang;
      }
    asf.bones.push_back(std::move(b));
  }
  int channel = 0;
  for (Bone& b : asf.bones) {
    b.channel = channel;
    channel += static_cast<int>(b.dofs.size());
    asf.axis_rotation.push_back(euler_rotation(b.axis, b.axis_order));
  }
  asf.channel_count = channel;

  for (std::size_t j = 0; j < order.size(); ++j) {
    const Bone& b = asf.bones[j];
    const int p = parent_joint[j];
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    if (p < 0) offset = asf.root_position * mpu;
    else offset = asf.bones[static_cast<std::size_t>(p)].direction * asf.bones[static_cast<std::size_t>(p)].length * mpu;
    asf.skeleton.add(b.name, p, offset, b.direction * b.length * mpu);
  }
  try {
    asf.skeleton.validate();
  } catch (const Error& e) {
    fail(file, last_line, std::string("invalid skeleton: ") + e.what());
  }
  return asf;
}

/// Parses an ASF skeleton from a stream. `name_for_errors` names the source in error messages.
inline Asf parse_asf(std::istream& in, const std::string& name_for_errors) {
  const std::string buf = text::slurp(in);
  return parse_asf_text(buf, name_for_errors);
}

/// Reads an ASF skeleton file.
inline Asf read_asf(const std::string& path) {
  const std::string buf = text::read_file(path);
  return parse_asf_text(buf, path);
}

/// Parses AMC values for `asf` held in `buf` (no conversion).
inline AmcMotion parse_amc_values(const Asf& asf, std::string_view buf, const std::string& name_for_errors) {
  using text::fail;
  using text::quote;
  const std::string& file = name_for_errors;
  AmcMotion m;
  m.file = file;
  m.degrees = asf.units.degrees;

  const int nj = asf.skeleton.size();
  std::unordered_map<std::string, int> joint_of;
  for (int j = 0; j < nj; ++j) joint_of[asf.bones[static_cast<std::size_t>(j)].name] = j;
  int with_dofs = 0;
  for (int j = 0; j < nj; ++j) with_dofs += !asf.bones[static_cast<std::size_t>(j)].dofs.empty();

  text::LineScanner sc(buf);
  std::string_view raw;
  std::vector<std::string_view> tok;
  bool fully_specified = false, in_frames = false, any_line = false;
  std::vector<double> current(static_cast<std::size_t>(asf.channel_count), 0.0);
  std::vector<int> seen(static_cast<std::size_t>(nj), 0);
  int seen_count = 0, expect_next = 0, prev = -1;
  std::vector<int> follows(static_cast<std::size_t>(nj) + 1, -1);  // joint after joint k-1 last frame

  auto close_frame = [&](int line) {
    if (m.frames.empty()) return;
    if (fully_specified && seen_count != with_dofs) {
      std::string missing;
      for (int j = 0; j < nj; ++j)
        if (!seen[static_cast<std::size_t>(j)] && !asf.bones[static_cast<std::size_t>(j)].dofs.empty()) {
          missing = asf.bones[static_cast<std::size_t>(j)].name;
          break;
        }
      fail(file, line, "truncated frame " + std::to_string(m.frame_numbers.back()) + " (begun at line " +
                           std::to_string(m.frame_lines.back()) + "): " + std::to_string(seen_count) + " of " +
                           std::to_string(with_dofs) + " bones, expected a line for bone '" + missing + "'");
    }
    m.frames.back() = current;
  };

  for (;;) {
    const bool got = sc.next(raw);
    if (!got) break;
    if (!raw.empty() && raw.find('\0') != std::string_view::npos)
      fail(file, sc.number(), "not an AMC file: contains NUL bytes (binary data)");
    const std::string_view line = text::trim(text::strip_comment(raw));
    if (line.empty()) continue;
    any_line = true;
    text::split(line, tok);
    if (!in_frames && tok[0].front() == ':') {
      const std::string k = text::lower(tok[0]);
      if (k == ":fully-specified") fully_specified = true;
      else if (k == ":degrees") m.degrees = true;
      else if (k == ":radians") m.degrees = false;
      // other header keywords are ignored
      continue;
    }
    int fno = 0;
    if (tok.size() == 1 && text::parse_int(tok[0], fno)) {
      close_frame(sc.number());
      if (in_frames && fno != expect_next)
        fail(file, sc.number(), "expected frame number " + std::to_string(expect_next) + ", found " + std::to_string(fno));
      in_frames = true;
      expect_next = fno + 1;
      m.frames.emplace_back();
      m.frame_numbers.push_back(fno);
      m.frame_lines.push_back(sc.number());
      std::fill(seen.begin(), seen.end(), 0);
      seen_count = 0;
      prev = -1;
      continue;
    }
    if (!in_frames) {
      if (tok[0].front() == ':')
        continue;
      fail(file, sc.number(), "expected a frame number (the AMC header is ':FULLY-SPECIFIED', ':DEGREES'), found " +
                                  quote(tok[0]));
    }
    // A bone line: find the joint, predicting the next one in the joint order.
    int j = follows[static_cast<std::size_t>(prev + 1)];
    if (j < 0 || asf.bones[static_cast<std::size_t>(j)].name != tok[0]) {
      auto it = joint_of.find(std::string(tok[0]));
      if (it == joint_of.end())
        fail(file, sc.number(), "bone " + quote(tok[0]) + " is not in the skeleton " + quote(asf.file) +
                                    " (expected a bone name or a frame number)");
      j = it->second;
    }
    const Bone& b = asf.bones[static_cast<std::size_t>(j)];
    if (seen[static_cast<std::size_t>(j)])
      fail(file, sc.number(), "bone '" + b.name + "' appears twice in frame " + std::to_string(m.frame_numbers.back()));
    seen[static_cast<std::size_t>(j)] = 1;
    seen_count += !b.dofs.empty();
    if (tok.size() - 1 != b.dofs.size()) {
      std::string dofs;
      for (Dof d : b.dofs) dofs += std::string(dofs.empty() ? "" : " ") + dof_name(d);
      fail(file, sc.number(), "bone '" + b.name + "' has " + std::to_string(tok.size() - 1) + " values, expected " +
                                  std::to_string(b.dofs.size()) + " (dof " + (dofs.empty() ? "none" : dofs) + ")");
    }
    for (std::size_t d = 0; d < b.dofs.size(); ++d) {
      double v = 0;
      if (!text::parse_double(tok[d + 1], v))
        fail(file, sc.number(), "expected a finite number for " + std::string(dof_name(b.dofs[d])) + " of bone '" + b.name +
                                    "', found " + quote(tok[d + 1]));
      current[static_cast<std::size_t>(b.channel) + d] = v;
    }
    follows[static_cast<std::size_t>(prev + 1)] = j;
    prev = j;
  }
  if (!any_line) fail(file, 1, "empty file: expected an AMC motion (':FULLY-SPECIFIED', ':DEGREES', frames)");
  if (m.frames.empty()) fail(file, sc.number(), "no frames: expected a frame number followed by one line per bone");
  close_frame(sc.number());
  return m;
}

/// The pose of AMC frame values `v` (channel_count numbers in the file's units).
inline void pose_from_values(const Asf& asf, const double* v, bool degrees, Pose& out) {
  const int nj = asf.skeleton.size();
  out.local.resize(static_cast<std::size_t>(nj));
  const double ang = degrees ? kPi / 180.0 : 1.0;
  const double mpu = asf.metres_per_unit;
  for (int j = 0; j < nj; ++j) {
    const Bone& b = asf.bones[static_cast<std::size_t>(j)];
    const double* x = v + b.channel;
    Eigen::Quaterniond M = Eigen::Quaterniond::Identity();
    if (j == 0) {
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      out.root = asf.root_position * mpu;
      for (std::size_t d = 0; d < b.dofs.size(); ++d) {
        const int a = dof_axis(b.dofs[d]);
        if (is_rotation(b.dofs[d])) r[a] = x[d] * ang;
        else out.root[a] = x[d] * mpu;
      }
      M = euler_rotation(r, b.axis_order);
    } else {
      for (std::size_t d = 0; d < b.dofs.size(); ++d)
        if (is_rotation(b.dofs[d]))
          M = Eigen::Quaterniond(Eigen::AngleAxisd(x[d] * ang, Eigen::Vector3d::Unit(dof_axis(b.dofs[d])))) * M;
    }
    const Eigen::Quaterniond& C = asf.axis_rotation[static_cast<std::size_t>(j)];
    out.local[static_cast<std::size_t>(j)] = (C * M * C.conjugate()).normalized();
  }
}

/// Converts parsed AMC values to a Clip at `fps`.
inline Clip to_clip(const Asf& asf, const AmcMotion& m, double fps, const std::string& clip_name) {
  if (!(fps > 0) || !std::isfinite(fps)) throw Error(m.file + ": invalid frame rate " + std::to_string(fps));
  Clip c;
  c.name = clip_name;
  c.skeleton = asf.skeleton;
  c.fps = fps;
  c.frames.resize(m.frames.size(), Pose(asf.skeleton.size()));
  for (std::size_t k = 0; k < m.frames.size(); ++k) {
    pose_from_values(asf, m.frames[k].data(), m.degrees, c.frames[k]);
    if (!c.frames[k].valid())
      text::fail(m.file, m.frame_lines[k], "frame " + std::to_string(m.frame_numbers[k]) + " gives a non-finite pose");
  }
  return c;
}

/// Parses an AMC motion for `asf` from a stream into a Clip at `fps` (CMU: 120), named after
/// the stem of `name_for_errors`.
inline Clip parse_amc(const Asf& asf, std::istream& in, const std::string& name_for_errors, double fps = 120.0) {
  const std::string buf = text::slurp(in);
  const AmcMotion m = parse_amc_values(asf, buf, name_for_errors);
  return to_clip(asf, m, fps, std::filesystem::path(name_for_errors).stem().string());
}

/// Reads an AMC motion file for `asf` into a Clip at `fps` (CMU: 120). The clip is named after
/// the file's stem ("16_15").
inline Clip read_amc(const Asf& asf, const std::string& path, double fps = 120.0) {
  const std::string buf = text::read_file(path);
  const AmcMotion m = parse_amc_values(asf, buf, path);
  return to_clip(asf, m, fps, std::filesystem::path(path).stem().string());
}

}  // namespace puppetry::asf
