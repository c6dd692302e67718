// puppetry — the skeleton source concept: anything that yields timestamped tracker frames over a
// described joint set (paper Sect. 4.4 / 6.1: "the motion capture device captures the user's
// motion"; DESIGN.md "Real trackers"). Devices, recordings, datasets and the performer simulator
// are all skeleton sources; the recogniser sees them through a JointMap onto the 15 TrackerJoints.
//
// A type S is a skeleton source when it has
//
//   bool next(TrackerFrame& f);        // the next frame; false at the end of the stream
//   const JointSet& joints() const;    // the joint set its frames are in (names, parents)
//   double nominal_rate() const;       // frames per second it is meant to deliver (0: unknown)
//
// and its frames satisfy:
//   * f.time is in seconds on the source's own clock and never decreases (equal times are
//     allowed: duplicated samples, or several bodies seen at one instant);
//   * f.joint_count == joints().size(); f.position[j] is joint j in metres in puppetry's world
//     convention (+Y up, right-handed, a performer facing the sensor faces +Z, their left is +X)
//     or, before tilt correction, in a sensor frame with +Y roughly up;
//   * f.confidence[j] in [0, 1]; 0 means not tracked (the position is then meaningless).
//
// Optional members, detected at compile time (the free functions below give defaults):
//   const Eigen::Quaterniond* orientations() const;  // per-joint world orientation of the last
//                                                    // frame, or nullptr when it has none
//   int body() const;                                // id of the body the last frame belongs to
//
// Sources are used through templates (no virtual calls); `is_skeleton_source_v<S>` checks the
// required members, `PUPPETRY_ASSERT_SKELETON_SOURCE(S)` states it with a readable message.
#pragma once

#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <Eigen/Geometry>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace puppetry {

namespace detail {
template <class S, class = void>
struct has_next : std::false_type {};
template <class S>
struct has_next<S, std::void_t<decltype(std::declval<S&>().next(std::declval<TrackerFrame&>()))>>
    : std::is_convertible<decltype(std::declval<S&>().next(std::declval<TrackerFrame&>())), bool> {};
template <class S, class = void>
struct has_joints : std::false_type {};
template <class S>
struct has_joints<S, std::void_t<decltype(std::declval<const S&>().joints())>>
    : std::is_convertible<decltype(std::declval<const S&>().joints()), const JointSet&> {};
template <class S, class = void>
struct has_rate : std::false_type {};
template <class S>
struct has_rate<S, std::void_t<decltype(std::declval<const S&>().nominal_rate())>>
    : std::is_convertible<decltype(std::declval<const S&>().nominal_rate()), double> {};
template <class S, class = void>
struct has_orientations : std::false_type {};
template <class S>
struct has_orientations<S, std::void_t<decltype(std::declval<const S&>().orientations())>> : std::true_type {};
template <class S, class = void>
struct has_body : std::false_type {};
template <class S>
struct has_body<S, std::void_t<decltype(std::declval<const S&>().body())>> : std::true_type {};
}  // namespace detail

/// True when S has the required members of a skeleton source (next, joints, nominal_rate).
template <class S>
inline constexpr bool is_skeleton_source_v =
    detail::has_next<S>::value && detail::has_joints<S>::value && detail::has_rate<S>::value;

#define PUPPETRY_ASSERT_SKELETON_SOURCE(S)                                                       \
  static_assert(::puppetry::is_skeleton_source_v<S>,                                              \
                #S " is not a skeleton source: it needs bool next(TrackerFrame&), "             \
                   "const JointSet& joints() const and double nominal_rate() const")

/// Orientations of the source's last frame, or nullptr when the source gives none.
template <class S>
const Eigen::Quaterniond* source_orientations(const S& s) {
  if constexpr (detail::has_orientations<S>::value) return s.orientations();
  else return nullptr;
}

/// Body id of the source's last frame (0 when the source does not tell bodies apart).
template <class S>
int source_body(const S& s) {
  if constexpr (detail::has_body<S>::value) return s.body();
  else return 0;
}

/// The ready JointMap onto the 15 TrackerJoints for a joint set, chosen by the set's name
/// ("tracker15" / "nite2": identity; "kinect_v1", "kinect_v2", "msr_action3d": the maps of
/// joint_map.hpp), or, failing that, by its joint names when they equal one of those sets.
/// Throws puppetry::Error naming the set when none fits (write a JointMap for it).
inline JointMap tracker_map_for(const JointSet& set) {
  const JointMap candidates[] = {nite2_map(), kinect_v1_map(), kinect_v2_map(), msr_action3d_map()};
  if (set.name == "tracker15") return candidates[0];
  for (const JointMap& m : candidates)
    if (m.source.name == set.name) {
      if (m.source.joints != set.joints)
        throw Error("joint set '" + set.name + "': its joint names differ from puppetry's '" + set.name + "' set");
      return m;
    }
  for (const JointMap& m : candidates)
    if (m.source.joints == set.joints) return m;
  throw Error("joint set '" + set.name + "' (" + std::to_string(set.size()) +
              " joints) has no ready map onto the 15 tracker joints; pass a JointMap");
}

/// Any skeleton source seen through a JointMap onto the 15 TrackerJoints (or any other target
/// set the map names). Itself a skeleton source; next() does not allocate.
template <class Source>
class MappedSource {
  PUPPETRY_ASSERT_SKELETON_SOURCE(Source);

 public:
  /// Uses tracker_map_for(source.joints()).
  explicit MappedSource(Source& source) : MappedSource(source, tracker_map_for(source.joints())) {}
  MappedSource(Source& source, JointMap map) : src_(&source), map_(std::move(map)) {
    map_.validate();
    if (map_.source.size() != src_->joints().size())
      throw Error("MappedSource: map '" + map_.source.name + "' expects " + std::to_string(map_.source.size()) +
                  " joints, source '" + src_->joints().name + "' has " + std::to_string(src_->joints().size()));
    if (map_.target.size() > TrackerFrame::kMaxJoints) throw Error("MappedSource: target set over 32 joints");
  }

  bool next(TrackerFrame& out) {
    if (!src_->next(raw_)) return false;
    map_.apply(raw_, out);
    return true;
  }
  const JointSet& joints() const { return map_.target; }
  double nominal_rate() const { return src_->nominal_rate(); }
  int body() const { return source_body(*src_); }
  const JointMap& map() const { return map_; }
  /// The last frame in the source's own joint set.
  const TrackerFrame& raw() const { return raw_; }

 private:
  Source* src_;
  JointMap map_;
  TrackerFrame raw_;
};

/// Frames held in memory as a skeleton source (datasets, tests, offline tools). Optional
/// per-frame body ids.
class FrameSequence {
 public:
  FrameSequence() = default;
  FrameSequence(JointSet joints, double rate, std::vector<TrackerFrame> frames, std::vector<int> bodies = {})
      : joints_(std::move(joints)), rate_(rate), frames_(std::move(frames)), bodies_(std::move(bodies)) {}

  bool next(TrackerFrame& f) {
    if (cursor_ >= frames_.size()) return false;
    last_ = cursor_;
    f = frames_[cursor_++];
    return true;
  }
  const JointSet& joints() const { return joints_; }
  double nominal_rate() const { return rate_; }
  int body() const { return last_ < bodies_.size() ? bodies_[last_] : 0; }
  void rewind() { cursor_ = 0; }

  const std::vector<TrackerFrame>& frames() const { return frames_; }
  std::vector<TrackerFrame>& frames() { return frames_; }
  std::size_t size() const { return frames_.size(); }

 private:
  JointSet joints_;
  double rate_ = 0.0;
  std::vector<TrackerFrame> frames_;
  std::vector<int> bodies_;
  std::size_t cursor_ = 0, last_ = static_cast<std::size_t>(-1);
};

/// Drains a source into memory (offline use; allocates).
template <class Source>
std::vector<TrackerFrame> read_all(Source& source) {
  PUPPETRY_ASSERT_SKELETON_SOURCE(Source);
  std::vector<TrackerFrame> out;
  TrackerFrame f;
  while (source.next(f)) out.push_back(f);
  return out;
}

}  // namespace puppetry
