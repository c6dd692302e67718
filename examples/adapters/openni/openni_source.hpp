// puppetry — OpenNI2 (+ NiTE2) live input as a puppetry skeleton source (paper Sect. 6.1 captures
// the performer with a Microsoft Kinect and its SDK's skeleton; OpenNI2 + NiTE2 give the same
// 15-joint skeleton from Kinect v1 / Xtion / PrimeSense sensors, on Linux too). Optional example adapter: built only when
// OpenNI2 is found; the skeleton part (NiteSource) only when NiTE2 is (PUPPETRY_HAVE_NITE2).
//
//   openni::Session     OpenNI2 initialised and one device opened: a sensor (uri empty: any
//                       device) or an .oni recording (a path). Throws puppetry::Error saying what
//                       failed ("no OpenNI2 device found", "cannot open recording '<path>'", the
//                       OpenNI extended error).
//   openni::NiteSource  (with NiTE2) NiTE2's user tracker on that device as a skeleton source on
//                       the 15 tracker joints (NiTE2's joint order is the TrackerJoint order):
//                       every tracked user is one frame per NiTE frame, all with the NiTE
//                       timestamp (microseconds -> seconds) and body() = the NiTE user id, so
//                       FollowedBody (tracker_normaliser.hpp) picks one performer. Joint
//                       positions are NiTE's real-world millimetres -> metres, turned into
//                       puppetry's world convention like the Kinect datasets ((x, y, z) ->
//                       (-x, y, -z): a performer facing the sensor faces +Z with their left at
//                       +X), or with x kept (flip_x) for a stream whose left joints come out at
//                       -X (a non-mirrored depth stream); confidence = getPositionConfidence()
//                       (NiTE gives 0, 0.5 or 1); orientations = NiTE's joint quaternions turned
//                       the same way; floor() = NiTE's floor plane in the same coordinates (for
//                       TiltCorrection::from_floor) when its confidence is > 0.
// NiTE2 needs its data folder (NiTE2/ with the .dat/.ini files) in the working directory or
// beside the executable, as NiTE's own samples do.
#pragma once

#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <OpenNI.h>
#ifdef PUPPETRY_HAVE_NITE2
#include <NiTE.h>
#endif

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <filesystem>
#include <string>

namespace puppetry {
namespace openni {

namespace detail {
/// OpenNI's extended error on one line.
inline std::string extended_error() {
  std::string s = ::openni::OpenNI::getExtendedError();
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  const auto b = s.find_first_not_of(' '), e = s.find_last_not_of(' ');
  return b == std::string::npos ? std::string("no detail") : s.substr(b, e - b + 1);
}
}  // namespace detail

/// OpenNI2 initialised with one device (sensor or .oni file) open.
class Session {
 public:
  /// `uri` empty: the first sensor; otherwise a device URI or an .oni file path.
  explicit Session(const std::string& uri = "") {
    is_file_ = !uri.empty() && uri.find("://") == std::string::npos &&
               (std::filesystem::path(uri).extension() == ".oni" || std::filesystem::exists(uri));
    if (is_file_ && !std::filesystem::exists(uri))
      throw Error("cannot open recording '" + uri + "': file not found");
    if (::openni::OpenNI::initialize() != ::openni::STATUS_OK)
      throw Error(std::string("OpenNI2 initialisation failed: ") + detail::extended_error());
    initialised_ = true;
    if (uri.empty()) {
      ::openni::Array<::openni::DeviceInfo> devices;
      ::openni::OpenNI::enumerateDevices(&devices);
      if (devices.getSize() == 0) {
        shutdown();
        throw Error("no OpenNI2 device found (is a Kinect / Xtion / PrimeSense sensor connected, with its driver?)");
      }
    }
    if (device_.open(uri.empty() ? ::openni::ANY_DEVICE : uri.c_str()) != ::openni::STATUS_OK) {
      const std::string why = detail::extended_error();
      shutdown();
      if (is_file_) throw Error("cannot open recording '" + uri + "': " + why);
      throw Error("cannot open OpenNI2 device" + (uri.empty() ? std::string() : " '" + uri + "'") + ": " + why);
    }
  }
  ~Session() { shutdown(); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  ::openni::Device& device() { return device_; }
  bool is_file() const { return is_file_; }
  std::string name() const { return device_.isValid() ? device_.getDeviceInfo().getName() : std::string(); }

 private:
  void shutdown() {
    if (device_.isValid()) device_.close();
    if (initialised_) ::openni::OpenNI::shutdown();
    initialised_ = false;
  }
  ::openni::Device device_;
  bool initialised_ = false, is_file_ = false;
};

#ifdef PUPPETRY_HAVE_NITE2
/// NiTE2's user tracker as a skeleton source (see the file comment). next() blocks until NiTE
/// delivers a frame with a tracked user (or returns false when the stream ends or fails).
class NiteSource {
 public:
  struct Options {
    bool flip_x = false;       ///< keep NiTE's x (see above)
    int max_empty_reads = 0;   ///< give up after this many frames without a tracked user (0: never)
  };

  explicit NiteSource(Session& session) : NiteSource(&session.device(), Options()) {}
  NiteSource(Session& session, const Options& o) : NiteSource(&session.device(), o) {}
  /// On an open device, or (null) on the first device NiTE finds itself.
  NiteSource(::openni::Device* device, const Options& o) : opt_(o), joints_(tracker_joint_set()) {
    if (nite::NiTE::initialize() != nite::STATUS_OK) throw Error("NiTE2 initialisation failed");
    nite_ = true;
    if (tracker_.create(device) != nite::STATUS_OK)
      throw Error("NiTE2 user tracker could not start on this device (is the NiTE2/ data folder in the working directory?)");
    rate_ = 30.0;
  }
  ~NiteSource() {
    tracker_.destroy();
    if (nite_) nite::NiTE::shutdown();
  }
  NiteSource(const NiteSource&) = delete;
  NiteSource& operator=(const NiteSource&) = delete;

  const JointSet& joints() const { return joints_; }
  double nominal_rate() const { return rate_; }
  int body() const { return body_; }
  const Eigen::Quaterniond* orientations() const { return has_q_ ? q_.data() : nullptr; }
  /// NiTE's floor plane [a,b,c,d] in the output coordinates; false when NiTE has none yet.
  bool floor(Eigen::Vector4d& plane) const {
    if (!has_floor_) return false;
    plane = floor_;
    return true;
  }

  bool next(TrackerFrame& f) {
    int empty = 0;
    for (;;) {
      while (pending_ < frame_.getUsers().getSize()) {
        const nite::UserData& u = frame_.getUsers()[pending_++];
        if (u.isNew()) tracker_.startSkeletonTracking(u.getId());
        if (u.isLost() || u.getSkeleton().getState() != nite::SKELETON_TRACKED) continue;
        fill(u, f);
        return true;
      }
      if (opt_.max_empty_reads > 0 && empty++ >= opt_.max_empty_reads) return false;
      if (tracker_.readFrame(&frame_) != nite::STATUS_OK || !frame_.isValid()) return false;
      pending_ = 0;
      time_ = static_cast<double>(frame_.getTimestamp()) * 1e-6;
      has_floor_ = frame_.getFloorConfidence() > 0.0f;
      if (has_floor_) {
        const auto& pl = frame_.getFloor();
        const Eigen::Vector3d p = convert(pl.point.x, pl.point.y, pl.point.z);
        Eigen::Vector3d n = axes() * Eigen::Vector3d(pl.normal.x, pl.normal.y, pl.normal.z);
        if (n.norm() > 0) n.normalize();
        floor_ = Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(p));
      }
    }
  }

 private:
  Eigen::Matrix3d axes() const {
    return opt_.flip_x ? Eigen::Vector3d(1, 1, -1).asDiagonal().toDenseMatrix()
                       : Eigen::Vector3d(-1, 1, -1).asDiagonal().toDenseMatrix();
  }
  Eigen::Vector3d convert(float x, float y, float z) const {
    return axes() * (Eigen::Vector3d(x, y, z) * 1e-3);
  }
  void fill(const nite::UserData& u, TrackerFrame& f) {
    f.time = time_;
    f.joint_count = kTrackerJointCount;
    const nite::Skeleton& s = u.getSkeleton();
    const Eigen::Matrix3d A = axes();
    // a rotation of the axes when it is one (det +1), else a mirror: orientations only for rotations
    has_q_ = !opt_.flip_x;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      const nite::SkeletonJoint& jt = s.getJoint(static_cast<nite::JointType>(j));
      const auto& p = jt.getPosition();
      f.position[j] = convert(p.x, p.y, p.z);
      f.confidence[j] = jt.getPositionConfidence();
      const auto& q = jt.getOrientation();
      if (has_q_) q_[j] = Eigen::Quaterniond(A) * Eigen::Quaterniond(q.w, q.x, q.y, q.z);
    }
    for (int j = kTrackerJointCount; j < TrackerFrame::kMaxJoints; ++j) f.confidence[j] = 0.0f;
    body_ = u.getId();
  }

  Options opt_;
  JointSet joints_;
  bool nite_ = false;
  nite::UserTracker tracker_;
  nite::UserTrackerFrameRef frame_;
  int pending_ = 0, body_ = 0;
  double time_ = 0.0, rate_ = 30.0;
  bool has_q_ = false, has_floor_ = false;
  Eigen::Vector4d floor_ = Eigen::Vector4d(0, 1, 0, 0);
  std::array<Eigen::Quaterniond, TrackerFrame::kMaxJoints> q_;
};
#endif

}  // namespace openni
}  // namespace puppetry
