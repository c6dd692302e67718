// puppetry — tracker jitter filter: the One Euro filter (G. Casiez, N. Roussel, D. Vogel, "1 Euro
// Filter: A Simple Speed-based Low-pass Filter for Noisy Input in Interactive Systems", CHI 2012),
// applied to every coordinate of every tracked joint (DESIGN.md "Real trackers": tracker noise;
// item 7: confidence handling for tracker joints belongs before the controller). Optional: the
// recogniser works on raw frames too.
//
// Per coordinate x with time step dt (from the frames' timestamps):
//   dx  = (x - x_prev) / dt, smoothed by a low-pass at d_cutoff Hz      (the speed estimate)
//   fc  = min_cutoff + beta * |dx|                                      (the adaptive cutoff)
//   x^  = x^_prev + a * (x - x^_prev), a = 1 / (1 + 1 / (2 pi fc dt))  (first-order low-pass)
// so slow movement (a performer standing) is smoothed hard (cutoff min_cutoff) and fast movement
// follows with little lag (cutoff grows by beta per m/s).
//
// Parameters (units for positions in metres):
//   min_cutoff  Hz, the cutoff at rest: lower = less jitter, more lag when slow (default 0.5);
//   beta        Hz per (m/s), how fast the cutoff rises with speed: higher = less lag when
//               moving (default 4.0);
//   d_cutoff    Hz, the cutoff of the speed estimate (default 1.0, the paper's recommendation);
//   reset_after seconds: a longer step between frames restarts the filter (default 0.5, the
//               resampler's gap), as do reset() and a joint becoming untracked.
// Measured on UTKinect (tests/inputs/test_filter.cpp): see docs/inputs.md.
// Runtime: fixed-size state, apply() does not allocate.
#pragma once

#include <puppetry/core/tracker_frame.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>

namespace puppetry {

struct OneEuroParams {
  double min_cutoff = 0.5;
  double beta = 4.0;
  double d_cutoff = 1.0;
  double reset_after = 0.5;
};

/// The One Euro filter on one scalar.
class OneEuroFilter {
 public:
  explicit OneEuroFilter(const OneEuroParams& p = {}) : p_(p) {}

  /// Filters x taken dt seconds after the previous value (dt <= 0 or > reset_after restarts).
  double filter(double x, double dt) {
    if (!started_ || !(dt > 0) || dt > p_.reset_after) {
      started_ = true;
      x_ = x;
      dx_ = 0.0;
      return x;
    }
    const double dx = (x - x_) / dt;
    dx_ += alpha(p_.d_cutoff, dt) * (dx - dx_);
    const double fc = p_.min_cutoff + p_.beta * std::abs(dx_);
    x_ += alpha(fc, dt) * (x - x_);
    return x_;
  }
  void reset() { started_ = false; }
  const OneEuroParams& params() const { return p_; }
  void set_params(const OneEuroParams& p) { p_ = p; }

  static double alpha(double cutoff, double dt) {
    const double tau = 1.0 / (2.0 * 3.14159265358979323846 * cutoff);
    return 1.0 / (1.0 + tau / dt);
  }

 private:
  OneEuroParams p_;
  bool started_ = false;
  double x_ = 0.0, dx_ = 0.0;
};

/// The One Euro filter on every coordinate of every tracked joint of a tracker stream. Untracked
/// joints pass through unchanged and their filters restart when they are tracked again.
class TrackerFilter {
 public:
  explicit TrackerFilter(const OneEuroParams& p = {}) { set_params(p); }

  void set_params(const OneEuroParams& p) {
    p_ = p;
    for (auto& f : f_) f.set_params(p);
  }
  const OneEuroParams& params() const { return p_; }

  /// Filters f in place (its time gives dt).
  void apply(TrackerFrame& f) {
    const double dt = started_ ? f.time - last_time_ : 0.0;
    const bool restart = !started_ || !(dt > 0) || dt > p_.reset_after;
    started_ = true;
    last_time_ = f.time;
    for (int j = 0; j < f.joint_count; ++j) {
      if (!f.tracked(j)) {
        for (int c = 0; c < 3; ++c) f_[3 * j + c].reset();
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        if (restart) f_[3 * j + c].reset();
        f.position[j][c] = f_[3 * j + c].filter(f.position[j][c], dt);
      }
    }
  }
  /// Restarts every joint (call on the normaliser's window reset).
  void reset() {
    started_ = false;
    for (auto& f : f_) f.reset();
  }

 private:
  OneEuroParams p_;
  std::array<OneEuroFilter, 3 * TrackerFrame::kMaxJoints> f_;
  bool started_ = false;
  double last_time_ = 0.0;
};

}  // namespace puppetry
