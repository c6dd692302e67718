// Zero-allocation test (ARCHITECTURE.md "runtime: no heap allocation after construction";
// issue 6). Not a timing test: every runtime call below runs many times after construction and
// one warm-up call, under a counting global allocator (alloc_hook.hpp), and must allocate nothing.
// Each component's case is compiled in when its header is in the tree.
#include "alloc_hook.hpp"

#include <catch2/catch.hpp>

#include <puppetry/tracker_frame.hpp>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace {

/// A performer swinging arms and legs in place: frame k at rate_hz with `joints` joints.
puppetry::TrackerFrame frame_at(int k, int joints = puppetry::kTrackerJointCount, double rate_hz = 30.0) {
  using namespace puppetry;
  static const double rest15[kTrackerJointCount][3] = {
      {0, 1.65, 0},     {0, 1.45, 0},     {0.18, 1.42, 0},  {-0.18, 1.42, 0}, {0.22, 1.15, 0},
      {-0.22, 1.15, 0}, {0.24, 0.88, 0},  {-0.24, 0.88, 0}, {0, 1.15, 0},     {0.1, 0.95, 0},
      {-0.1, 0.95, 0},  {0.1, 0.5, 0.02}, {-0.1, 0.5, 0.02}, {0.1, 0.08, 0},  {-0.1, 0.08, 0}};
  TrackerFrame f;
  f.time = k / rate_hz;
  f.joint_count = joints;
  for (int j = 0; j < joints; ++j) {
    const double* r = rest15[j % kTrackerJointCount];
    const double a = 0.05 + 0.01 * (j % 7), w = 6.0 + 0.3 * j;
    f.position[j] = Eigen::Vector3d(r[0], r[1] + a * std::sin(w * f.time + j), r[2] + a * std::cos(w * f.time + 0.5 * j));
    f.confidence[j] = 1.0f;
  }
  return f;
}

}  // namespace

TEST_CASE("alloc hook: counts operator new, std::vector growth and malloc", "[alloc]") {
  CHECK(allocations_during([] {
          int* p = new int(3);
          delete p;
        }) == 1);
  CHECK(allocations_during([] {
          std::vector<double> v;
          v.push_back(1.0);
        }) >= 1);
  CHECK(allocations_during([] { auto p = std::make_unique<double[]>(64); }) == 1);
  CHECK(allocations_during([] { Eigen::VectorXd v = Eigen::VectorXd::Zero(64); (void)v; }) == 1);
#if ALLOC_HOOK_MALLOC
  CHECK(allocations_during([] { std::free(std::malloc(32)); }) == 1);
#else
  WARN("malloc interposition off (sanitizer build): Eigen's std::malloc allocations are not counted");
#endif
  CHECK(allocations_during([] { volatile int x = 1; (void)x; }) == 0);
}

#if __has_include(<puppetry/feature_window.hpp>)
#include <puppetry/feature_window.hpp>

TEST_CASE("alloc: FeatureWindow::push allocates nothing", "[alloc]") {
  puppetry::FeatureWindow w(8);
  int k = 0;
  const long long n = allocations_during([&] {
    for (; k < 1000; ++k) w.push(frame_at(k));
  });
  CHECK(n == 0);
}
#endif

#if __has_include(<puppetry/features.hpp>)
#include <puppetry/features.hpp>

TEST_CASE("alloc: PaperFeatures::compute allocates nothing (15 and 31 joints)", "[alloc]") {
  for (int joints : {15, 31}) {
    const auto fs = joints == 15 ? puppetry::PaperFeatures<float>() : puppetry::PaperFeatures<float>::all_joints(joints, 0);
    puppetry::FeatureWindow w(joints == 15 ? 8 : 31);
    std::vector<float> out(static_cast<std::size_t>(fs.dimension()));
    for (int k = 0; k < w.capacity(); ++k) w.push(frame_at(k, joints));
    fs.compute(w, out.data());  // warm-up
    puppetry::JointMask valid = 0;
    const long long n = allocations_during([&] {
      for (int k = 0; k < 500; ++k) {
        w.push(frame_at(w.capacity() + k, joints));
        valid |= fs.compute(w, out.data());
      }
    });
    INFO("joints " << joints);
    CHECK(n == 0);
    CHECK(valid != 0);
  }
}
#endif

#if __has_include(<puppetry/heading_features.hpp>)
#include <puppetry/heading_features.hpp>

TEST_CASE("alloc: HeadingFeatures::compute allocates nothing", "[alloc]") {
  for (int parts : {1, 2, 3}) {
    const puppetry::HeadingFeatures fs(parts);
    puppetry::FeatureWindow w(8);
    std::vector<double> out(static_cast<std::size_t>(fs.dims()));
    for (int k = 0; k < w.capacity(); ++k) w.push(frame_at(k));
    fs.compute(w, 30.0, out.data());
    const long long n = allocations_during([&] {
      for (int k = 0; k < 500; ++k) {
        w.push(frame_at(8 + k));
        fs.compute(w, 30.0, out.data());
      }
    });
    INFO("parts " << parts);
    CHECK(n == 0);
  }
}
#endif
