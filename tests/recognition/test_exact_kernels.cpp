// The default recogniser's exact speed kernels (issue 12 item 4): BruteForceSearch's one-pass
// scores have the bits of Eigen's `Yt * q` followed by the clamped distances, and the sliding
// window's HeadingTerms give compute_range()'s bits (the same decisions, not "to rounding").
#include <catch2/catch.hpp>

#include <synthetic_frames.hpp>  // tests/support

#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <cstring>
#include <random>
#include <vector>

using namespace puppetry;

TEST_CASE("BruteForceSearch scores: the bits of Eigen's GEMV and the clamped distances", "[search][speed]") {
  std::mt19937 rng(7);
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (int n : {1, 3, 15, 16, 17, 33, 2003}) {
    RecogniserModel M;
    const int dims = 16;
    M.Y.resize(dims, n);
    for (int i = 0; i < n; ++i)
      for (int r = 0; r < dims; ++r) M.Y(r, i) = g(rng);
    if (n > 2) M.Y.col(1) = M.Y.col(0);
    M.ynorm = M.Y.colwise().squaredNorm().transpose();
    M.label.assign(static_cast<std::size_t>(n), 0);
    BruteForceSearch search(M);
    const Eigen::MatrixXf Yt = M.Y.transpose();
    for (int trial = 0; trial < 4; ++trial) {
      Eigen::VectorXf q(dims);
      for (int r = 0; r < dims; ++r) q[r] = trial == 0 ? M.Y(r, 0) : g(rng);  // trial 0: on a column (score 0, clamped)
      int idx[9];
      float d[9];
      REQUIRE(search.knn(q.data(), 9, 0, n, idx, d) == std::min(9, n));
      Eigen::VectorXf dot(n);
      dot.noalias() = Yt * q;  // the product the scores were taken from before
      const float qn = q.squaredNorm();
      int same = 0;
      for (int i = 0; i < n; ++i) {
        const float v = M.ynorm[i] - 2.0f * dot[i] + qn;
        const float ref = v < 0 ? 0.0f : v;
        same += std::memcmp(&ref, &search.score[i], sizeof ref) == 0;
      }
      CHECK(same == n);
    }
  }
}

TEST_CASE("HeadingTerms: compute_terms gives compute_range's bits over a sliding window", "[heading][speed]") {
  const HeadingFeatures hf(5, 30.0);
  const int W = 16;
  FeatureWindow window(W);
  HeadingTerms terms(W);
  std::vector<double> a(static_cast<std::size_t>(hf.dims())), b(a.size());
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  int compared = 0, fell_back = 0;
  for (int k = 0; k < 120; ++k) {
    TrackerFrame f = puppetry_support::synthetic_motion_frame(k / 40, k);
    for (int j = 0; j < kTrackerJointCount; ++j)
      for (int c = 0; c < 3; ++c) f.position[j][c] += noise(rng);
    if (k == 50) f.time = window.newest().time;  // a repeated timestamp: the nominal step
    if (k == 70) {  // no heading: hip and shoulder lines vertical
      for (int j : {kLeftHip, kLeftShoulder}) f.position[j] = f.position[j == kLeftHip ? kRightHip : kRightShoulder] + Eigen::Vector3d(0, 0.1, 0);
    }
    if (k == 90) {  // a gap: both forget
      window.clear();
      terms.clear();
    }
    window.push(f);
    terms.push(f, 30.0);
    if (window.size() < 2) continue;
    auto at = [&](int i) -> const TrackerFrame& { return window[i]; };
    const bool ok = hf.compute_terms(terms, at, window.size(), a.data());
    hf.compute(window, 30.0, b.data());
    const bool degenerate_inside = k >= 70 && k < 70 + W && k < 90;
    if (degenerate_inside) {
      CHECK_FALSE(ok);  // the window's first heading stands in: compute_range's business
      ++fell_back;
      continue;
    }
    REQUIRE(ok);
    CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
    ++compared;
  }
  CHECK(compared > 80);
  CHECK(fell_back == W);
  FeatureWindow w3(3);
  HeadingTerms t2(3);
  t2.push(puppetry_support::synthetic_motion_frame(0, 0), 30.0);
  w3.push(puppetry_support::synthetic_motion_frame(0, 0));
  CHECK_FALSE(hf.compute_terms(t2, [&](int i) -> const TrackerFrame& { return w3[i]; }, 2, a.data()));  // sizes differ
}
