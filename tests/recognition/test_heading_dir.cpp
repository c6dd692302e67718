// HeadingFeatures without trigonometry per frame (issue 12 item 4, speed): heading_dir's unit
// vector and the (cross, dot) yaw difference give the features of the per-frame atan2 / sin / cos
// reference (the computation before the change), to rounding, on turning, degenerate and
// untracked-root input.
#include <catch2/catch.hpp>

#include <puppetry/recognition/heading_features.hpp>
#include <synthetic_frames.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

using namespace puppetry;

namespace {

/// The former compute_range: one atan2 per frame and per difference, cos / sin of it.
void heading_reference_features(const HeadingFeatures& hf, const std::vector<TrackerFrame>& fr, double* out) {
  const int P = hf.parts, J = HeadingFeatures::kJoints, n = static_cast<int>(fr.size());
  for (int d = 0; d < hf.dims(); ++d) out[d] = 0.0;
  const int pj = P * J * 3;
  double *pos = out, *vel = out + pj, *yaw = out + 2 * pj, *vert = yaw + P, *vspeed = vert + P, *speed = vspeed + P, *travel = speed + P * J;
  const double y0 = HeadingFeatures::heading_yaw(fr[0]);
  for (int c = 0; c < P; ++c) {
    int a, b;
    hf.run(n, c, a, b);
    for (int t = a; t < b; ++t) {
      const double psi = HeadingFeatures::heading_yaw(fr[static_cast<std::size_t>(t)], y0);
      const double cs = std::cos(psi), sn = std::sin(psi);
      for (int k = 0; k < J; ++k) {
        const Eigen::Vector3d d = fr[static_cast<std::size_t>(t)].position[HeadingFeatures::joint_of_slot(k)] - fr[static_cast<std::size_t>(t)].position[kTorso];
        double* o = pos + (c * J + k) * 3;
        o[0] += (cs * d.x() - sn * d.z()) / (b - a);
        o[1] += d.y() / (b - a);
        o[2] += (sn * d.x() + cs * d.z()) / (b - a);
      }
    }
  }
  for (int c = 0; c < P; ++c) {
    int a, b;
    hf.run(n - 1, c, a, b);
    double tdt = 0;
    for (int s = a; s < b; ++s) {
      const TrackerFrame &f0 = fr[static_cast<std::size_t>(s)], &f1 = fr[static_cast<std::size_t>(s) + 1];
      const double dt = f1.time - f0.time;
      const double p0 = HeadingFeatures::heading_yaw(f0), p1 = HeadingFeatures::heading_yaw(f1, p0);
      const double cs = std::cos(p1), sn = std::sin(p1);
      for (int k = 0; k < J; ++k) {
        const int j = HeadingFeatures::joint_of_slot(k);
        const Eigen::Vector3d v = ((f1.position[j] - f1.position[kTorso]) - (f0.position[j] - f0.position[kTorso])) / dt;
        double* o = vel + (c * J + k) * 3;
        speed[c * J + k] += v.norm() / (b - a);
        o[0] += (cs * v.x() - sn * v.z()) / (b - a);
        o[1] += v.y() / (b - a);
        o[2] += (sn * v.x() + cs * v.z()) / (b - a);
      }
      yaw[c] += HeadingFeatures::wrap_angle(p1 - p0) / dt / (b - a);
      vert[c] += (f1.position[kTorso].y() - f0.position[kTorso].y()) / dt / (b - a);
      vspeed[c] += std::abs(f1.position[kTorso].y() - f0.position[kTorso].y()) / dt / (b - a);
      tdt += dt;
    }
    const Eigen::Vector3d dr = fr[static_cast<std::size_t>(b)].position[kTorso] - fr[static_cast<std::size_t>(a)].position[kTorso];
    travel[c] = std::max(0.0, std::sqrt(dr.x() * dr.x() + dr.z() * dr.z()) / tdt - hf.travel_dead_zone);
  }
}

std::vector<TrackerFrame> heading_turning_frames(int n, double yaw_rate, double yaw0) {
  std::vector<TrackerFrame> fr;
  for (int k = 0; k < n; ++k) {
    TrackerFrame f = puppetry_support::synthetic_motion_frame(1, k);
    const double psi = yaw0 + yaw_rate * f.time;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitY()).toRotationMatrix();
    for (int j = 0; j < kTrackerJointCount; ++j) f.position[j] = R * f.position[j];
    fr.push_back(f);
  }
  return fr;
}

}  // namespace

TEST_CASE("HeadingFeatures without per-frame trigonometry equal the atan2 reference", "[heading][speed]") {
  for (int parts : {1, 5}) {
    const HeadingFeatures hf(parts, 30.0);
    std::vector<double> got(static_cast<std::size_t>(hf.dims())), want(got.size());
    // turning at up to 6 rad/s through +-pi, and frames whose hip and shoulder lines are vertical
    for (double rate : {0.0, 1.5, -6.0})
      for (double yaw0 : {0.0, 3.0, -3.1}) {
        std::vector<TrackerFrame> fr = heading_turning_frames(15, rate, yaw0);
        if (rate == 1.5) {  // degenerate heading in frame 0 and frame 7 (left = right)
          for (int k : {0, 7})
            for (int j : {kLeftHip, kLeftShoulder}) fr[static_cast<std::size_t>(k)].position[j] = fr[static_cast<std::size_t>(k)].position[j + 1];
        }
        hf.compute_range([&](int i) -> const TrackerFrame& { return fr[static_cast<std::size_t>(i)]; }, 15, 30.0, got.data());
        heading_reference_features(hf, fr, want.data());
        double worst = 0;
        for (std::size_t d = 0; d < got.size(); ++d) {
          REQUIRE(std::isfinite(got[d]));
          worst = std::max(worst, std::abs(got[d] - want[d]));
        }
        CAPTURE(parts, rate, yaw0);
        CHECK(worst < 1e-9);
      }
  }
}

TEST_CASE("One-run HeadingFeatures merged from the five-run ones equal a direct computation", "[heading][speed]") {
  const HeadingFeatures one(1, 30.0), five(5, 30.0);
  for (double rate : {0.0, 2.0}) {
    std::vector<TrackerFrame> fr = heading_turning_frames(15, rate, 0.5);
    for (auto& f : fr) f.position[kTorso].x() += 0.6 * f.time;  // travelling: the travel block is not zero
    fr[9].time = fr[8].time;  // a repeated time stamp: the nominal dt
    auto at = [&](int i) -> const TrackerFrame& { return fr[static_cast<std::size_t>(i)]; };
    std::vector<double> f5(static_cast<std::size_t>(five.dims())), direct(static_cast<std::size_t>(one.dims())), merged(direct.size());
    five.compute_range(at, 15, 30.0, f5.data());
    one.compute_range(at, 15, 30.0, direct.data());
    REQUIRE(one.merge_runs(five, f5.data(), at, 15, 30.0, merged.data()));
    double worst = 0;
    for (std::size_t d = 0; d < direct.size(); ++d) worst = std::max(worst, std::abs(direct[d] - merged[d]));
    CHECK(worst < 1e-9);
    CHECK(direct.back() > 0.1);  // travel
  }
  // the runs do not partition a window of 5 frames (4 differences, 5 runs): refused
  std::vector<TrackerFrame> fr = heading_turning_frames(5, 0.0, 0.0);
  std::vector<double> f5(static_cast<std::size_t>(five.dims())), out(static_cast<std::size_t>(one.dims()), -7.0);
  auto at = [&](int i) -> const TrackerFrame& { return fr[static_cast<std::size_t>(i)]; };
  five.compute_range(at, 5, 30.0, f5.data());
  CHECK_FALSE(one.merge_runs(five, f5.data(), at, 5, 30.0, out.data()));
  CHECK(out[0] == -7.0);
}
