// puppetry — the motion controller's player (paper Sect. 3 "MC" and 5.1: the recognised motion's
// clip animates the character, walks move it, walk left/right turn it, jumps play once; DESIGN.md
// item 7: crossfades on changes). Root motion is extracted per clip as heading-frame deltas and
// applied to the character's own world root transform, so any clip plays from wherever the
// character stands.
//
// Root motion, precisely: a clip frame k has root position p_k and root rotation Q_k; its heading
// is the yaw psi_k of Q_k's forward (+Z) on the floor, unwrapped over the clip, and its heading
// frame H_k = (p_k on the floor, yaw psi_k). The frame's local pose is the clip pose in H_k (root
// over the origin at its own height, facing +Z). Advancing from t0 to t1 moves the character's
// world heading frame W by  dp = Ry(-psi(t0)) (p(t1) - p(t0)) (horizontal),  dpsi = psi(t1) - psi(t0):
//   W.position += Ry(W.yaw) dp,   W.yaw += dpsi;   character pose = W * local pose(t1).
#pragma once

#include <puppetry/control/two_bone_ik.hpp>
#include <puppetry/core/angles.hpp>
#include <puppetry/core/clip.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace puppetry {

/// One database motion for the player: its name, its clips (indices into MotionLibrary::clips)
/// and whether it plays once (jumps) instead of looping.
struct MotionInfo {
  std::string name;
  std::vector<int> clips;
  bool one_shot = false;
};

/// The clips the character plays (offline data): clips on the character's skeleton topology
/// (same joint names and order) and the per-motion clip lists. `idle` is the motion a one-shot
/// returns to when nothing else is requested (-1: the motion before it).
struct MotionLibrary {
  std::vector<Clip> clips;
  std::vector<MotionInfo> motions;
  int idle = -1;

  int motion_index(const std::string& n) const {
    for (std::size_t i = 0; i < motions.size(); ++i)
      if (motions[i].name == n) return static_cast<int>(i);
    return -1;
  }
  /// Adds a motion with its clips (appended to `clips`); names starting with "jump" play once.
  int add_motion(const std::string& name, std::vector<Clip> motion_clips) {
    MotionInfo m;
    m.name = name;
    m.one_shot = name.rfind("jump", 0) == 0;
    for (auto& c : motion_clips) {
      m.clips.push_back(static_cast<int>(clips.size()));
      clips.push_back(std::move(c));
    }
    motions.push_back(std::move(m));
    if (name == "idle") idle = static_cast<int>(motions.size()) - 1;
    return static_cast<int>(motions.size()) - 1;
  }
};

struct ClipPlayerOptions {
  double crossfade = 0.2;          ///< s, blend time when the motion changes (and at loop seams)
  bool find_loops = true;          ///< search each looping clip for its best loop seam (else whole clip)
  double contact_height = 0.06;    ///< m above the clip's lowest foot height: foot may be in contact
  double contact_speed = 0.5;      ///< m/s: foot slower than this (and low) is in contact
  std::string left_foot = "lfoot", right_foot = "rfoot";
  bool scale_root_to_character = true;  ///< scale clip root motion by character / clip hip height
};

/// Per-clip data the player derives offline.
struct ClipTrack {
  std::vector<double> yaw;            ///< unwrapped heading per frame
  std::vector<Eigen::Vector3d> pos;   ///< root position per frame (scaled), world of the clip
  Clip local;                         ///< frames in their own heading frames
  std::vector<std::array<bool, 2>> contact;  ///< per frame: left, right foot in contact
  std::vector<double> strikes;        ///< left-foot contact starts (s), for phase matching
  double loop_in = 0, loop_out = 0;   ///< loop seam: at loop_out, crossfade to loop_in
  double speed = 0;                   ///< mean horizontal root speed over the loop, m/s
};

namespace detail {
inline double heading_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d z = q * Eigen::Vector3d::UnitZ();
  return std::atan2(z.x(), z.z());
}
inline Eigen::Quaterniond yaw_rotation(double a) { return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY())); }
using puppetry::wrap_angle;  // core/angles.hpp
/// Pose distance for loop search: summed angular distance of non-root local rotations.
inline double pose_distance(const Pose& a, const Pose& b) {
  double d = std::abs(a.root.y() - b.root.y()) * 4.0;
  for (int j = 1; j < a.size(); ++j) d += a.local[j].angularDistance(b.local[j]);
  return d;
}
}  // namespace detail

/// Heading-frame analysis of one clip (offline): yaw, local frames, contacts, loop seam, speed.
inline ClipTrack analyse_clip(const Clip& clip, const ClipPlayerOptions& opt, bool loop, double root_scale = 1.0) {
  clip.validate();
  ClipTrack t;
  const int n = clip.frame_count();
  if (n < 2) throw Error("clip '" + clip.name + "' needs at least 2 frames to play");
  t.yaw.resize(n);
  t.pos.resize(n);
  t.local = clip;
  for (int k = 0; k < n; ++k) {
    const Pose& f = clip.frames[k];
    double y = detail::heading_of(f.local[0]);
    if (k > 0) y = t.yaw[k - 1] + detail::wrap_angle(y - t.yaw[k - 1]);
    t.yaw[k] = y;
    t.pos[k] = root_scale * f.root;
    Pose& l = t.local.frames[k];
    l.root = Eigen::Vector3d(0, t.pos[k].y(), 0);
    l.local[0] = (detail::yaw_rotation(-y) * f.local[0]).normalized();
  }
  // Foot contacts: low and slow.
  const int feet[2] = {clip.skeleton.find(opt.left_foot), clip.skeleton.find(opt.right_foot)};
  t.contact.assign(n, {false, false});
  if (feet[0] >= 0 && feet[1] >= 0) {
    std::vector<Eigen::Vector3d> p(clip.skeleton.size());
    std::vector<std::array<Eigen::Vector3d, 2>> fp(n);
    for (int k = 0; k < n; ++k) {
      Pose f = clip.frames[k];
      f.root = t.pos[k];
      forward_kinematics(clip.skeleton, f, p.data(), nullptr);
      fp[k] = {p[feet[0]], p[feet[1]]};
    }
    for (int s = 0; s < 2; ++s) {
      double lo = fp[0][s].y();
      for (int k = 0; k < n; ++k) lo = std::min(lo, fp[k][s].y());
      for (int k = 0; k < n; ++k) {
        const int a = std::max(0, k - 1), b = std::min(n - 1, k + 1);
        Eigen::Vector3d v = (fp[b][s] - fp[a][s]) * clip.fps / std::max(1, b - a);
        v.y() = 0;
        t.contact[k][s] = fp[k][s].y() < lo + opt.contact_height && v.norm() < opt.contact_speed;
      }
    }
    // Strikes: contact starts after at least 0.35 s of swing (ignores flicker).
    int last_contact = -n;
    for (int k = 0; k < n; ++k) {
      if (!t.contact[k][0]) continue;
      if (k > 0 && !t.contact[k - 1][0] && (k - last_contact) / clip.fps > 0.35) t.strikes.push_back(k / clip.fps);
      last_contact = k;
    }
  }
  // Loop seam: the most similar pair (a early, b late), compared on pose and on pose 3 frames on.
  const double dur = clip.duration();
  const int fade = static_cast<int>(std::ceil(opt.crossfade * clip.fps));
  t.loop_in = 0;
  t.loop_out = std::max(0.0, dur - opt.crossfade);
  if (loop && opt.find_loops && n > 4 * fade + 8) {
    const int step = std::max(1, n / 150), ahead = 3;
    double best = 1e300;
    for (int a = 0; a < n * 2 / 5; a += step)
      for (int b = std::max(a + n / 2, n * 3 / 5); b < n - fade - ahead; b += step) {
        const double d = detail::pose_distance(t.local.frames[a], t.local.frames[b]) +
                         detail::pose_distance(t.local.frames[a + ahead], t.local.frames[b + ahead]);
        if (d < best) { best = d; t.loop_in = a / clip.fps; t.loop_out = b / clip.fps; }
      }
  }
  // Speed over the loop range.
  const int a = static_cast<int>(t.loop_in * clip.fps), b = std::max(a + 1, static_cast<int>(t.loop_out * clip.fps));
  double dist = 0;
  for (int k = a + 1; k <= b && k < n; ++k) {
    Eigen::Vector3d d = t.pos[k] - t.pos[k - 1];
    d.y() = 0;
    dist += d.norm();
  }
  t.speed = dist / std::max(1e-9, (b - a) / clip.fps);
  return t;
}

/// Plays library motions with root motion and crossfades. Construction allocates; request() and
/// update() do not.
class ClipPlayer {
 public:
  static constexpr int kMaxLayers = 4;

  ClipPlayer(const Skeleton& character, const MotionLibrary& lib, ClipPlayerOptions opt = {})
      : skel_(character), motions_(lib.motions), idle_(lib.idle), opt_(opt) {
    skel_.validate();
    if (lib.clips.empty()) throw Error("ClipPlayer: the motion library has no clips");
    if (lib.motions.empty()) throw Error("ClipPlayer: the motion library has no motions");
    std::vector<char> loops(lib.clips.size(), 1);
    for (const auto& m : lib.motions)
      for (int c : m.clips) {
        if (c < 0 || c >= static_cast<int>(lib.clips.size())) throw Error("motion '" + m.name + "' names a missing clip");
        loops[c] = !m.one_shot;
      }
    const double char_hip = hip_height(skel_);
    for (std::size_t c = 0; c < lib.clips.size(); ++c) {
      const Clip& clip = lib.clips[c];
      if (clip.skeleton.size() != skel_.size())
        throw Error("clip '" + clip.name + "' has " + std::to_string(clip.skeleton.size()) + " joints, the character " +
                    std::to_string(skel_.size()));
      for (int j = 0; j < skel_.size(); ++j)
        if (clip.skeleton.names[j] != skel_.names[j])
          throw Error("clip '" + clip.name + "' joint " + std::to_string(j) + " is '" + clip.skeleton.names[j] +
                      "', the character's '" + skel_.names[j] + "'");
      double scale = 1.0;
      if (opt_.scale_root_to_character) {
        const double h = hip_height(clip.skeleton);
        if (h > 1e-6 && char_hip > 1e-6) scale = char_hip / h;
      }
      tracks_.push_back(analyse_clip(clip, opt_, loops[c] != 0, scale));
    }
    motion_of_clip_.assign(lib.clips.size(), -1);
    for (std::size_t m = 0; m < motions_.size(); ++m)
      for (int c : motions_[m].clips) motion_of_clip_[c] = static_cast<int>(m);
    for (auto& l : layers_) l.pose = Pose(skel_.size());
    local_ = Pose(skel_.size());
    pose_ = Pose(skel_.size());
  }

  const ClipPlayerOptions& options() const { return opt_; }
  ClipPlayerOptions& options() { return opt_; }
  const std::vector<MotionInfo>& motions() const { return motions_; }
  int clip_count() const { return static_cast<int>(tracks_.size()); }
  const ClipTrack& track(int clip) const { return tracks_[clip]; }

  /// Asks for `motion` (from clip `clip` at `clip_time` when given: motion matching). The same
  /// motion keeps playing (phase continuity); a playing one-shot finishes first. Otherwise the
  /// new clip crossfades in, at `clip_time` or, between looping motions, at the same gait phase.
  /// `clip` is a library clip index (MotionLibrary::clips, Intention::clip); a clip >= 0 that is
  /// not a clip of `motion` is rejected with puppetry::Error (a recogniser's database index has
  /// to go through LibraryClipMap first), never replaced silently.
  void request(int motion, int clip = -1, double clip_time = -1.0) {
    if (motion < 0 || motion >= static_cast<int>(motions_.size())) return;
    if (clip >= 0 && (clip >= static_cast<int>(motion_of_clip_.size()) || motion_of_clip_[clip] != motion))
      throw Error("ClipPlayer::request: clip " + std::to_string(clip) + " is not a library clip of motion '" +
                  motions_[motion].name + "' (Intention::clip is a MotionLibrary::clips index of Intention::motion)");
    requested_ = motion;
    if (latch_ >= 0 && latch_ != motion) latch_ = -1;  // left the one-shot: it may fire again
    if (motion == latch_) return;                     // still asking for the one-shot that played
    if (count_ > 0) {
      const Layer& top = layers_[count_ - 1];
      if (top.motion == motion) return;
      if (motions_[top.motion].one_shot && !top.ending) return;  // jumps play once
    }
    start(motion, clip, clip_time);
  }

  /// Stops everything (the next request starts without a fade).
  void reset() { count_ = 0; requested_ = -1; latch_ = -1; }

  /// Advances by dt seconds: layer times, fades, loop seams, one-shot returns; root motion is
  /// accumulated into the world root transform. No allocation.
  /// `root_motion` scales the root motion applied (0 while the performer drives the root, DM).
  void update(double dt, double root_motion = 1.0) {
    if (!(dt >= 0) || !std::isfinite(dt)) dt = 0;
    if (count_ == 0) {
      if (requested_ >= 0) start(requested_, -1, -1);
      else if (idle_ >= 0) start(idle_, -1, -1);
      else start(0, -1, -1);
      if (count_ == 0) return;  // nothing playable (motions without clips)
    }
    // Fades: the newest layer rises, the others share what is left.
    Layer& top = layers_[count_ - 1];
    if (count_ > 1) {
      const double old = top.weight;
      top.weight = opt_.crossfade > 0 ? std::min(1.0, top.weight + dt / opt_.crossfade) : 1.0;
      const double rest_old = 1.0 - old, rest_new = 1.0 - top.weight;
      for (int i = 0; i < count_ - 1; ++i) layers_[i].weight = rest_old > 1e-12 ? layers_[i].weight * rest_new / rest_old : 0.0;
      int w = 0;
      for (int i = 0; i < count_; ++i)
        if (i == count_ - 1 || layers_[i].weight > 1e-6) layers_[w++] = layers_[i];
      count_ = w;
    } else {
      top.weight = 1.0;
    }
    // Advance every layer and blend its root motion.
    Eigen::Vector3d dp = Eigen::Vector3d::Zero();
    double dyaw = 0;
    for (int i = 0; i < count_; ++i) {
      Layer& l = layers_[i];
      const ClipTrack& tr = tracks_[l.clip];
      const double dur = tracks_[l.clip].local.duration();
      const double t1 = std::min(l.time + dt, dur);
      Eigen::Vector3d d;
      double y;
      delta(tr, tracks_[l.clip].local.fps, l.time, t1, d, y);
      dp += l.weight * d;
      dyaw += l.weight * y;
      l.time = t1;
    }
    root_pos_ += root_motion * (detail::yaw_rotation(root_yaw_) * dp);
    root_yaw_ = detail::wrap_angle(root_yaw_ + root_motion * dyaw);
    // Loop seams and one-shot ends start a transition on the newest layer.
    Layer& cur = layers_[count_ - 1];
    const ClipTrack& tr = tracks_[cur.clip];
    const bool one_shot = motions_[cur.motion].one_shot;
    if (!one_shot && cur.time >= tr.loop_out) {
      cur.ending = true;
      const double over = cur.time - tr.loop_out;
      push_layer(cur.motion, cur.clip, tr.loop_in + over);
    } else if (one_shot && !cur.ending && cur.time >= tracks_[cur.clip].local.duration() - opt_.crossfade) {
      cur.ending = true;
      int next = requested_ >= 0 && requested_ != cur.motion ? requested_ : before_one_shot_;
      if (next < 0 || motions_[next].one_shot) next = idle_;
      if (next >= 0 && next != cur.motion) start(next, -1, -1);
    }
    // Blend the layers' local poses, place in the world.
    for (int i = 0; i < count_; ++i) tracks_[layers_[i].clip].local.sample(layers_[i].time, layers_[i].pose, false);
    local_.root = layers_[0].pose.root;
    for (int j = 0; j < skel_.size(); ++j) local_.local[j] = layers_[0].pose.local[j];
    double acc = layers_[0].weight;
    for (int i = 1; i < count_; ++i) {
      acc += layers_[i].weight;
      const double w = acc > 1e-12 ? layers_[i].weight / acc : 1.0;
      local_.root = (1 - w) * local_.root + w * layers_[i].pose.root;
      for (int j = 0; j < skel_.size(); ++j) local_.local[j] = local_.local[j].slerp(w, layers_[i].pose.local[j]);
    }
    place();
  }

  /// The character pose in the world (after update()).
  const Pose& pose() const { return pose_; }
  /// The pose in the character's heading frame (root over the origin).
  const Pose& local_pose() const { return local_; }
  /// World root transform: position on the floor and heading yaw (radians about +Y).
  const Eigen::Vector3d& root_position() const { return root_pos_; }
  double root_yaw() const { return root_yaw_; }
  /// Moves the world root transform (walls, teleports, re-anchoring after DM); pose() follows.
  void set_root(const Eigen::Vector3d& position, double yaw) {
    root_pos_ = position;
    root_yaw_ = detail::wrap_angle(yaw);
    place();
  }
  /// The motion / clip / clip time of the newest layer (-1 before the first update).
  int motion() const { return count_ ? layers_[count_ - 1].motion : -1; }
  int clip() const { return count_ ? layers_[count_ - 1].clip : -1; }
  double clip_time() const { return count_ ? layers_[count_ - 1].time : 0.0; }
  bool fading() const { return count_ > 1; }
  /// Whether foot 0 (left) / 1 (right) is in contact in the clip, weighted over the layers (> 0.5).
  bool contact(int foot) const {
    double w = 0;
    for (int i = 0; i < count_; ++i) {
      const Layer& l = layers_[i];
      const ClipTrack& tr = tracks_[l.clip];
      const int k = std::clamp(static_cast<int>(std::lround(l.time * tracks_[l.clip].local.fps)), 0,
                               static_cast<int>(tr.contact.size()) - 1);
      if (tr.contact[k][foot]) w += l.weight;
    }
    return w > 0.5;
  }

 private:
  struct Layer {
    int motion = 0, clip = 0;
    double time = 0, weight = 1;
    bool ending = false;  ///< already handed over (loop seam passed / one-shot returning)
    Pose pose;
  };

  void place() {
    const Eigen::Quaterniond W = detail::yaw_rotation(root_yaw_);
    pose_.root = root_pos_ + W * local_.root;
    pose_.local[0] = (W * local_.local[0]).normalized();
    for (int j = 1; j < skel_.size(); ++j) pose_.local[j] = local_.local[j];
  }

  static double hip_height(const Skeleton& s) {
    // Root height above the lowest rest point (a proxy for leg length).
    std::vector<Eigen::Vector3d> p(s.size());
    std::vector<Eigen::Quaterniond> q(s.size());
    Pose r = Pose::rest(s);
    r.root.setZero();
    forward_kinematics(s, r, p.data(), q.data());
    double lo = 0;
    for (int j = 0; j < s.size(); ++j) lo = std::min({lo, p[j].y(), tip_position(s, j, p.data(), q.data()).y()});
    return -lo;
  }

  /// Heading-frame root motion of a track from t0 to t1 (0 <= t0 <= t1 <= duration).
  static void delta(const ClipTrack& tr, double fps, double t0, double t1, Eigen::Vector3d& dp, double& dyaw) {
    auto at = [&](double t, Eigen::Vector3d& p, double& y) {
      const int n = static_cast<int>(tr.pos.size());
      const double f = std::clamp(t * fps, 0.0, static_cast<double>(n - 1));
      const int a = std::min(n - 1, static_cast<int>(f));
      const int b = std::min(n - 1, a + 1);
      const double w = f - a;
      p = (1 - w) * tr.pos[a] + w * tr.pos[b];
      y = (1 - w) * tr.yaw[a] + w * tr.yaw[b];
    };
    Eigen::Vector3d p0, p1;
    double y0, y1;
    at(t0, p0, y0);
    at(t1, p1, y1);
    Eigen::Vector3d d = p1 - p0;
    d.y() = 0;
    dp = detail::yaw_rotation(-y0) * d;
    dyaw = y1 - y0;
  }

  /// Start time of `clip` for a transition from the current layer: the requested time, else the
  /// current gait phase (left-foot strikes) carried over, else the loop start.
  double start_time(int clip, double clip_time) const {
    const ClipTrack& tr = tracks_[clip];
    const double dur = tracks_[clip].local.duration();
    if (clip_time >= 0) return std::min(clip_time, dur);
    if (count_ == 0) return tr.loop_in;
    const Layer& cur = layers_[count_ - 1];
    const ClipTrack& ct = tracks_[cur.clip];
    if (motions_[cur.motion].one_shot || ct.strikes.size() < 2 || tr.strikes.size() < 2) return tr.loop_in;
    // Phase in the current clip's stride.
    double phase = -1;
    for (std::size_t k = 0; k + 1 < ct.strikes.size(); ++k)
      if (cur.time >= ct.strikes[k] && cur.time < ct.strikes[k + 1]) {
        phase = (cur.time - ct.strikes[k]) / (ct.strikes[k + 1] - ct.strikes[k]);
        break;
      }
    if (phase < 0) return tr.loop_in;
    for (std::size_t k = 0; k + 1 < tr.strikes.size(); ++k)
      if (tr.strikes[k] >= tr.loop_in) {
        const double t = tr.strikes[k] + phase * (tr.strikes[k + 1] - tr.strikes[k]);
        if (t < tr.loop_out) return t;
      }
    return tr.loop_in;
  }

  void start(int motion, int clip, double clip_time) {
    const MotionInfo& m = motions_[motion];
    if (m.clips.empty()) return;
    if (clip < 0) clip = m.clips[0];  // request() rejected a clip of another motion
    if (m.one_shot) {
      latch_ = motion;
      if (count_ > 0 && !motions_[layers_[count_ - 1].motion].one_shot) before_one_shot_ = layers_[count_ - 1].motion;
    }
    const double t = m.one_shot && clip_time < 0 ? 0.0 : start_time(clip, clip_time);
    if (count_ > 0) layers_[count_ - 1].ending = true;
    push_layer(motion, clip, t);
  }

  void push_layer(int motion, int clip, double t) {
    if (count_ == kMaxLayers) {  // drop the oldest, renormalise
      const double w0 = layers_[0].weight;
      for (int i = 1; i < count_; ++i) {
        layers_[i - 1] = layers_[i];
        layers_[i - 1].weight /= std::max(1e-12, 1.0 - w0);
      }
      --count_;
    }
    Layer& l = layers_[count_];
    l.motion = motion;
    l.clip = clip;
    l.time = t;
    l.ending = false;
    l.weight = count_ == 0 ? 1.0 : 0.0;
    ++count_;
  }

  Skeleton skel_;
  std::vector<MotionInfo> motions_;
  int idle_ = -1;
  ClipPlayerOptions opt_;
  std::vector<ClipTrack> tracks_;
  std::vector<int> motion_of_clip_;
  std::array<Layer, kMaxLayers> layers_;
  int count_ = 0;
  int requested_ = -1, before_one_shot_ = -1, latch_ = -1;
  Eigen::Vector3d root_pos_ = Eigen::Vector3d::Zero();
  double root_yaw_ = 0;
  Pose local_, pose_;
};

}  // namespace puppetry
