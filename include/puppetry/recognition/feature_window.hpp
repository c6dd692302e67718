// puppetry — FeatureWindow: the last N tracker frames the features are taken over (paper Sect.
// 4.4 / 6.1: "windows of different sizes ... 16 to 512 ms", 256 ms found best).
#pragma once

#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace puppetry {

/// Fixed-capacity ring buffer of TrackerFrames. The storage is allocated once, at construction;
/// push() copies one frame and never allocates. Index 0 is the oldest frame held, size()-1 the
/// newest. When full, a push overwrites the oldest frame.
class FeatureWindow {
 public:
  /// Frames a window of `window_ms` holds at `rate_hz`: round(window_ms * rate_hz / 1000),
  /// at least 2 (a velocity needs two frames). 256 ms at 30 Hz -> 8 frames.
  static int frames_for(double window_ms, double rate_hz) {
    if (!(window_ms > 0.0) || !(rate_hz > 0.0) || !std::isfinite(window_ms) || !std::isfinite(rate_hz))
      throw Error("FeatureWindow: window " + std::to_string(window_ms) + " ms at " + std::to_string(rate_hz) +
                  " Hz is not a positive duration and rate");
    const double n = std::round(window_ms * rate_hz / 1000.0);
    if (n > 1e6) throw Error("FeatureWindow: window of " + std::to_string(n) + " frames is too long");
    return n < 2.0 ? 2 : static_cast<int>(n);
  }

  /// A window of `window_ms` milliseconds at the tracker rate `rate_hz` (see frames_for).
  FeatureWindow(double window_ms, double rate_hz) : FeatureWindow(frames_for(window_ms, rate_hz)) {}

  /// A window of exactly `capacity` frames (>= 1).
  explicit FeatureWindow(int capacity) {
    if (capacity < 1) throw Error("FeatureWindow: capacity " + std::to_string(capacity) + " < 1");
    frames_.resize(static_cast<std::size_t>(capacity));
  }

  int capacity() const { return static_cast<int>(frames_.size()); }
  int size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == capacity(); }

  /// Appends a frame (copy; no allocation). Overwrites the oldest when full.
  void push(const TrackerFrame& f) {
    frames_[static_cast<std::size_t>(head_)] = f;
    head_ = head_ + 1 == capacity() ? 0 : head_ + 1;
    if (size_ < capacity()) ++size_;
  }

  /// Forgets every frame (after a tracking gap, a user change, ...). Capacity is kept.
  void clear() {
    size_ = 0;
    head_ = 0;
  }
  void reset() { clear(); }

  /// Frame i, 0 = oldest, size()-1 = newest. Precondition 0 <= i < size() (checked by at()).
  const TrackerFrame& operator[](int i) const {
    int k = head_ - size_ + i;
    if (k < 0) k += capacity();
    return frames_[static_cast<std::size_t>(k)];
  }
  const TrackerFrame& at(int i) const {
    if (i < 0 || i >= size_)
      throw Error("FeatureWindow: frame " + std::to_string(i) + " out of range (size " + std::to_string(size_) + ")");
    return (*this)[i];
  }
  const TrackerFrame& oldest() const { return at(0); }
  const TrackerFrame& newest() const { return at(size_ - 1); }

  /// newest().time - oldest().time (0 when fewer than two frames).
  double duration() const { return size_ < 2 ? 0.0 : (*this)[size_ - 1].time - (*this)[0].time; }

 private:
  std::vector<TrackerFrame> frames_;
  int head_ = 0;  // where the next push writes
  int size_ = 0;
};

}  // namespace puppetry
