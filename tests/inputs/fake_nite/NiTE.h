// Test double for NiTE2's C++ API (NiTE2 is closed and no longer distributed): just the subset
// adapters/openni/openni_source.hpp uses, declared from NiTE2's documented interface, with a
// scripted user tracker so the adapter's conversion code compiles and runs without a sensor.
#pragma once

#include <OpenNI.h>

#include <cstdint>
#include <vector>

namespace nite {

enum Status { STATUS_OK = 0, STATUS_ERROR = 1 };
enum JointType {
  JOINT_HEAD, JOINT_NECK, JOINT_LEFT_SHOULDER, JOINT_RIGHT_SHOULDER, JOINT_LEFT_ELBOW, JOINT_RIGHT_ELBOW,
  JOINT_LEFT_HAND, JOINT_RIGHT_HAND, JOINT_TORSO, JOINT_LEFT_HIP, JOINT_RIGHT_HIP, JOINT_LEFT_KNEE,
  JOINT_RIGHT_KNEE, JOINT_LEFT_FOOT, JOINT_RIGHT_FOOT
};
enum SkeletonState { SKELETON_NONE, SKELETON_CALIBRATING, SKELETON_TRACKED };
typedef short int UserId;

struct Point3f {
  float x = 0, y = 0, z = 0;
};
struct Quaternion {
  float w = 1, x = 0, y = 0, z = 0;
};
struct Plane {
  Point3f point, normal;
};

class SkeletonJoint {
 public:
  Point3f position;
  Quaternion orientation;
  float confidence = 0;
  const Point3f& getPosition() const { return position; }
  float getPositionConfidence() const { return confidence; }
  const Quaternion& getOrientation() const { return orientation; }
};
class Skeleton {
 public:
  SkeletonJoint joints[15];
  SkeletonState state = SKELETON_NONE;
  const SkeletonJoint& getJoint(JointType t) const { return joints[t]; }
  SkeletonState getState() const { return state; }
};
class UserData {
 public:
  UserId id = 0;
  bool is_new = false, lost = false;
  Skeleton skeleton;
  UserId getId() const { return id; }
  bool isNew() const { return is_new; }
  bool isLost() const { return lost; }
  const Skeleton& getSkeleton() const { return skeleton; }
};
template <class T>
class Array {
 public:
  const std::vector<T>* v = nullptr;
  int getSize() const { return v ? static_cast<int>(v->size()) : 0; }
  const T& operator[](int i) const { return (*v)[static_cast<std::size_t>(i)]; }
};

/// One scripted tracker frame.
struct FakeFrame {
  std::uint64_t timestamp_us = 0;
  std::vector<UserData> users;
  Plane floor;
  float floor_confidence = 0;
};
inline std::vector<FakeFrame>& fake_script() {
  static std::vector<FakeFrame> s;
  return s;
}
inline std::vector<UserId>& fake_started() {
  static std::vector<UserId> s;
  return s;
}

class UserTrackerFrameRef {
 public:
  const FakeFrame* f = nullptr;
  Array<UserData> users;
  bool isValid() const { return f != nullptr; }
  const Array<UserData>& getUsers() const { return users; }
  float getFloorConfidence() const { return f->floor_confidence; }
  const Plane& getFloor() const { return f->floor; }
  std::uint64_t getTimestamp() const { return f->timestamp_us; }
};

class UserTracker {
 public:
  Status create(openni::Device* = nullptr) { return STATUS_OK; }
  void destroy() {}
  Status readFrame(UserTrackerFrameRef* r) {
    if (next_ >= fake_script().size()) return STATUS_ERROR;
    r->f = &fake_script()[next_++];
    r->users.v = &r->f->users;
    return STATUS_OK;
  }
  Status startSkeletonTracking(UserId id) {
    fake_started().push_back(id);
    return STATUS_OK;
  }

 private:
  std::size_t next_ = 0;
};

struct NiTE {
  static Status initialize() { return STATUS_OK; }
  static void shutdown() {}
};

}  // namespace nite
