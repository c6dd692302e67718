// puppetry — save / load a built PuppetModel (build/puppet_model.hpp) as a versioned binary file,
// so an engine loads the character's model at start-up instead of retraining (issue 13 item 1).
// Every field of every type is listed once, in the describe() overloads below (one function per
// type, used for writing and reading alike): a field added to RecogniserModel etc. goes there,
// with kPuppetModelVersion bumped. Plain structs of numbers (RetargetOptions,
// PaperRecogniserOptions) are stored as bytes, their sizes in the header: a file written by a
// build with other fields is refused ("retrain"), never misread. Little-endian hosts (x86, ARM).
// Errors (puppetry::Error) name the file.
#pragma once

#include <puppetry/build/puppet_model.hpp>
#include <puppetry/detail/header_only.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace puppetry {

inline constexpr std::uint32_t kPuppetModelVersion = 7;  // 2: RecogniserConfig field by field (hypotheses), Zv; 3: mc_skip_cost; 4: limb_cost; 5: step_quantile, step_floor, contrast_thresholds; 6: travel_sd_floor; 7: swing_fraction, swing_min_median, swing_gate, swing_floor

namespace model_io {

inline constexpr char kMagic[8] = {'P', 'U', 'P', 'M', 'O', 'D', 'E', 'L'};

/// Writes into a byte buffer.
struct Writer {
  static constexpr bool reading = false;
  std::string out;
  void bytes(const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
  void count(std::size_t n) {
    const std::uint64_t v = n;
    bytes(&v, sizeof v);
  }
  std::size_t count_of(std::size_t n) { return n; }
};

/// Reads from a byte buffer; every read is bounds-checked.
struct Reader {
  static constexpr bool reading = true;
  const std::string& in;
  std::string path;
  std::size_t pos = 0;
  void bytes(void* p, std::size_t n) {
    if (n > in.size() - pos) throw Error(path + ": truncated puppet model (need " + std::to_string(n) + " bytes at offset " + std::to_string(pos) + ")");
    std::memcpy(p, in.data() + pos, n);
    pos += n;
  }
  std::size_t count_of(std::size_t) {
    std::uint64_t v = 0;
    bytes(&v, sizeof v);
    if (v > in.size() - pos) throw Error(path + ": corrupt puppet model (a count of " + std::to_string(v) + " at offset " + std::to_string(pos) + ")");
    return static_cast<std::size_t>(v);
  }
  void count(std::size_t) {}
};

// Scalars, enums and the plain structs stored as bytes.
template <class A, class T>
std::enable_if_t<std::is_arithmetic<T>::value || std::is_enum<T>::value> describe(A& a, T& v) {
  a.bytes(&v, sizeof v);
}
template <class A>
void describe_raw(A& a, RetargetOptions& v) { a.bytes(&v, sizeof v); }
template <class A>
void describe_raw(A& a, PaperRecogniserOptions& v) { a.bytes(&v, sizeof v); }
static_assert(std::is_trivially_copyable<RetargetOptions>::value, "RetargetOptions: stored as bytes");
static_assert(std::is_trivially_copyable<PaperRecogniserOptions>::value, "PaperRecogniserOptions: stored as bytes");

template <class A>
void describe(A& a, std::string& s) {
  const std::size_t n = a.count_of(s.size());
  a.count(n);
  if (A::reading) s.resize(n);
  if (n) a.bytes(&s[0], n);
}
template <class A, class T>
void describe(A& a, std::vector<T>& v) {
  const std::size_t n = a.count_of(v.size());
  a.count(n);
  if (A::reading) v.resize(n);
  for (auto& x : v) describe(a, x);
}
template <class A>
void describe(A& a, std::vector<std::uint8_t>& v) {
  const std::size_t n = a.count_of(v.size());
  a.count(n);
  if (A::reading) v.resize(n);
  if (n) a.bytes(v.data(), n);
}
template <class A, class T, std::size_t N>
void describe(A& a, std::array<T, N>& v) {
  for (auto& x : v) describe(a, x);
}
template <class A, class S, int R, int C, int O, int MR, int MC>
void describe(A& a, Eigen::Matrix<S, R, C, O, MR, MC>& m) {
  std::int64_t rows = m.rows(), cols = m.cols();
  describe(a, rows);
  describe(a, cols);
  if (A::reading) {
    if (rows < 0 || cols < 0 || (R != Eigen::Dynamic && rows != R) || (C != Eigen::Dynamic && cols != C))
      throw Error("corrupt puppet model: matrix of " + std::to_string(rows) + " x " + std::to_string(cols));
    if (rows && cols && static_cast<std::uint64_t>(rows) * static_cast<std::uint64_t>(cols) * sizeof(S) > (1ull << 34))
      throw Error("corrupt puppet model: matrix of " + std::to_string(rows) + " x " + std::to_string(cols));
    m.resize(rows, cols);
  }
  if (m.size()) a.bytes(m.data(), sizeof(S) * static_cast<std::size_t>(m.size()));
}
template <class A>
void describe(A& a, Eigen::Quaterniond& q) { describe(a, q.coeffs()); }

// The model's types, field by field.
template <class A>
void describe(A& a, Skeleton& s) { describe(a, s.names), describe(a, s.parents), describe(a, s.offsets), describe(a, s.tips); }
template <class A>
void describe(A& a, Pose& p) { describe(a, p.root), describe(a, p.local); }
template <class A>
void describe(A& a, Clip& c) { describe(a, c.name), describe(a, c.skeleton), describe(a, c.fps), describe(a, c.frames); }
template <class A>
void describe(A& a, MotionInfo& m) { describe(a, m.name), describe(a, m.clips), describe(a, m.one_shot); }
template <class A>
void describe(A& a, MotionLibrary& l) { describe(a, l.clips), describe(a, l.motions), describe(a, l.idle); }
template <class A>
void describe(A& a, LibraryPiece& p) { describe(a, p.db_clip), describe(a, p.t0), describe(a, p.t1), describe(a, p.motion), describe(a, p.library_clip); }
template <class A>
void describe(A& a, BodyProportions& b) { describe(a, b.offset), describe(a, b.length), describe(a, b.height), describe(a, b.frames); }
template <class A>
void describe(A& a, HeadingFeatures& f) { describe(a, f.parts), describe(a, f.rate_hz), describe(a, f.travel_dead_zone); }
template <class A>
void describe(A& a, FeatureSpace& s) { describe(a, s.mean), describe(a, s.scale), describe(a, s.basis), describe(a, s.in_dims), describe(a, s.out_dims); }
template <class A>
void describe(A& a, MotionLabel& m) { describe(a, m.name), describe(a, m.active), describe(a, m.constrained); }
template <class A>
void describe(A& a, MotionLabels& l) { describe(a, l.joints), describe(a, l.motions), describe(a, l.source); }
template <class A>
void describe(A& a, RecogniserConfig& c) {
  describe(a, c.window_ms), describe(a, c.parts), describe(a, c.root_weight), describe(a, c.vspeed_weight);
  describe(a, c.speed_weight), describe(a, c.travel_weight), describe(a, c.per_block_scale), describe(a, c.pca_dims);
  describe(a, c.k), describe(a, c.balance), describe(a, c.part_candidates), describe(a, c.percentile);
  describe(a, c.dm_percentile), describe(a, c.slack), describe(a, c.hc_parts), describe(a, c.dm_out_parts);
  describe(a, c.max_calibration_windows), describe(a, c.local_scale), describe(a, c.search_every), describe(a, c.part_pool);
  describe(a, c.part_subwindows), describe(a, c.hypotheses), describe(a, c.vote_pool), describe(a, c.part_penalty);
  describe(a, c.switch_margin);
  describe(a, c.mc_skip_cost), describe(a, c.limb_cost), describe(a, c.step_quantile);
  describe(a, c.contrast_thresholds), describe(a, c.contrast_miss), describe(a, c.contrast_low), describe(a, c.contrast_high);
  describe(a, c.travel_sd_floor);
  describe(a, c.swing_fraction), describe(a, c.swing_min_median), describe(a, c.swing_gate);
}
template <class A>
void describe(A& a, RecogniserModel& m) {
  describe(a, m.config);
  describe(a, m.motions), describe(a, m.features), describe(a, m.rate), describe(a, m.window_frames), describe(a, m.space);
  describe(a, m.Y), describe(a, m.Z), describe(a, m.ynorm), describe(a, m.label), describe(a, m.clip), describe(a, m.db_window);
  describe(a, m.time), describe(a, m.class_begin), describe(a, m.class_end), describe(a, m.vote_weight);
  describe(a, m.threshold), describe(a, m.dm_threshold), describe(a, m.local), describe(a, m.part_dims), describe(a, m.clip_names);
  describe(a, m.Zv), describe(a, m.zv_perm), describe(a, m.zv_begin);
  describe(a, m.part_features), describe(a, m.part_space), describe(a, m.Zp);
  describe(a, m.part_perm), describe(a, m.part_begin);
  describe(a, m.step_floor);
  describe(a, m.swing_floor);
}
template <class A>
void describe(A& a, PuppetModel& m) {
  describe(a, m.motions), describe(a, m.method), describe(a, m.rate), describe(a, m.character), describe(a, m.character_name);
  describe(a, m.library);
  std::vector<LibraryPiece> pieces = m.clip_map ? m.clip_map->pieces : std::vector<LibraryPiece>{};
  describe(a, pieces);
  if (A::reading) m.clip_map = std::make_shared<const LibraryClipMap>(LibraryClipMap{std::move(pieces)});
  describe_raw(a, m.retarget);
  describe(a, m.idle_proportions);
  std::uint8_t has = m.recogniser_model ? 1 : 0;
  describe(a, has);
  if (has) {
    RecogniserModel r = m.recogniser_model ? *m.recogniser_model : RecogniserModel{};
    describe(a, r);
    if (A::reading) m.recogniser_model = std::make_shared<const RecogniserModel>(std::move(r));
  }
  describe(a, m.labels), describe_raw(a, m.paper_options), describe(a, m.paper_window_frames), describe(a, m.paper_training);
  describe(a, m.paper_to_library);
  describe(a, m.report.database_clips), describe(a, m.report.windows), describe(a, m.report.library_clips);
}

inline std::array<std::uint32_t, 5> header() {
  return {kPuppetModelVersion, static_cast<std::uint32_t>(sizeof(RecogniserConfig)), static_cast<std::uint32_t>(sizeof(RetargetOptions)),
          static_cast<std::uint32_t>(sizeof(PaperRecogniserOptions)), static_cast<std::uint32_t>(kBodyPartCount)};
}

}  // namespace model_io

/// Writes `model` to `path` (binary, version kPuppetModelVersion). Throws naming the file.
void save_puppet_model(const PuppetModel& model, const std::string& path);
/// Reads a model written by save_puppet_model. A file of another version or another build's
/// field layout is an error that says to rebuild the model (build_puppet), never a misread.
std::shared_ptr<const PuppetModel> load_puppet_model(const std::string& path);

#if PUPPETRY_DEFINE(PUPPET_MODEL_IO)
/// Writes `model` to `path` (binary, version kPuppetModelVersion). Throws naming the file.
PUPPETRY_FUNC void save_puppet_model(const PuppetModel& model, const std::string& path) {
  model_io::Writer w;
  w.bytes(model_io::kMagic, sizeof model_io::kMagic);
  auto h = model_io::header();
  model_io::describe(w, h);
  PuppetModel copy = model;  // describe() takes non-const references (one function for both directions)
  model_io::describe(w, copy);
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot write the puppet model");
  f.write(w.out.data(), static_cast<std::streamsize>(w.out.size()));
  if (!f) throw Error(path + ": write failed");
}

/// Reads a model written by save_puppet_model. A file of another version or another build's
/// field layout is an error that says to rebuild the model (build_puppet), never a misread.
PUPPETRY_FUNC std::shared_ptr<const PuppetModel> load_puppet_model(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": puppet model not found");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string buf = ss.str();
  model_io::Reader r{buf, path};
  char magic[8] = {};
  r.bytes(magic, sizeof magic);
  if (std::memcmp(magic, model_io::kMagic, sizeof magic) != 0) throw Error(path + ": not a puppet model file");
  std::array<std::uint32_t, 5> h{};
  model_io::describe(r, h);
  const auto want = model_io::header();
  if (h[0] != want[0])
    throw Error(path + ": puppet model version " + std::to_string(h[0]) + ", this build reads version " + std::to_string(want[0]) +
                " (rebuild the model with build_puppet)");
  if (h != want) throw Error(path + ": puppet model written by a build with other recogniser / retarget fields (rebuild it with build_puppet)");
  auto m = std::make_shared<PuppetModel>();
  try {
    model_io::describe(r, *m);
  } catch (const Error& e) {
    const std::string what = e.what();
    throw Error(what.rfind(path, 0) == 0 ? what : path + ": " + what);
  }
  if (r.pos != buf.size()) throw Error(path + ": " + std::to_string(buf.size() - r.pos) + " trailing bytes after the puppet model");
  // the checks build_puppet makes
  if (m->library.motions.size() != m->motions.size()) throw Error(path + ": the library's motions are not the model's");
  for (std::size_t i = 0; i < m->motions.size(); ++i)
    if (m->library.motions[i].name != m->motions[i]) throw Error(path + ": library motion " + std::to_string(i) + " is not '" + m->motions[i] + "'");
  if (m->recogniser_model && m->recogniser_model->motions != m->motions) throw Error(path + ": the recogniser's motions are not the model's");
  for (const LibraryPiece& p : m->clip_map->pieces)
    if (p.library_clip < 0 || p.library_clip >= static_cast<int>(m->library.clips.size()) || p.motion < 0 ||
        p.motion >= static_cast<int>(m->motions.size()))
      throw Error(path + ": corrupt clip map");
  return m;
}

#endif  // PUPPETRY_DEFINE(PUPPET_MODEL_IO)

}  // namespace puppetry
