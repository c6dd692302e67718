#include "filter_metrics.hpp"
#include "synthetic_cmu.hpp"

#include <puppetry/input/performer_simulator.hpp>
#include <puppetry/input/tracker_filter.hpp>

#include <test_data.hpp>

#include <catch2/catch.hpp>

#include <cstdio>

using namespace puppetry;

TEST_CASE("One Euro filter: smooths a still noisy point, follows a moving one", "[inputs][filter]") {
  puppetry::detail::Rng rng(3);
  OneEuroFilter f;
  double s_raw = 0, s_f = 0;
  for (int k = 0; k < 3000; ++k) {
    const double x = 0.01 * rng.normal();
    const double y = f.filter(x, 1.0 / 30);
    if (k > 60) s_raw += x * x, s_f += y * y;
  }
  WARN("still point, 1 cm noise at 30 Hz: sd reduced " << std::sqrt(s_raw / s_f) << "x");
  CHECK(std::sqrt(s_raw / s_f) > 2.5);
  // a ramp at 1.2 m/s: the steady-state lag is below 40 ms
  OneEuroFilter g;
  double y = 0;
  for (int k = 0; k <= 90; ++k) y = g.filter(1.2 * k / 30.0, 1.0 / 30);
  const double lag = (1.2 * 3.0 - y) / 1.2;
  WARN("ramp at 1.2 m/s: lag " << lag * 1000 << " ms");
  CHECK(lag < 0.04);
  CHECK(lag > 0.0);
  // a long step restarts
  CHECK(g.filter(5.0, 0.6) == 5.0);
}

TEST_CASE("tracker filter passes untracked joints and restarts them", "[inputs][filter]") {
  TrackerFilter tf;
  TrackerFrame f;
  for (int j = 0; j < 15; ++j) f.confidence[j] = 1.0f;
  f.time = 0;
  tf.apply(f);
  f.time = 1.0 / 30;
  f.position[2] = Eigen::Vector3d(1, 1, 1);
  f.confidence[3] = 0.0f;
  f.position[3] = Eigen::Vector3d(9, 9, 9);
  tf.apply(f);
  CHECK(f.position[3] == Eigen::Vector3d(9, 9, 9));
  CHECK(f.position[2].x() > 0.0);
  CHECK(f.position[2].x() < 1.0);
  f.time = 2.0 / 30;
  f.confidence[3] = 1.0f;
  f.position[3] = Eigen::Vector3d(5, 5, 5);
  tf.apply(f);
  CHECK(f.position[3] == Eigen::Vector3d(5, 5, 5));  // restarted, not blended with 0 or 9
}

TEST_CASE("tracker filter on real UTKinect: jitter down at rest, bounded lag on the walks", "[inputs][filter][data]") {
  const auto dir = puppetry_test::kinect_dir();
  PUPPETRY_REQUIRE_DATA(dir, "Kinect recordings");
  datasets::MimicryIndex idx((dir / "MIMICRY.tsv").string());
  const OneEuroParams p;  // the documented defaults
  double sr = 0, sf = 0, lag_sum = 0, lag_max = 0;
  long nr = 0, nf = 0, standing = 0;
  for (int s = 1; s <= 7; ++s) {
    const std::string file = "utkinect_action3d/joints_s0" + std::to_string(s) + "_e01.txt";
    std::vector<std::pair<int, int>> labelled;
    const datasets::MimicryRow* walk = nullptr;
    for (const auto& r : idx.rows())
      if (r.file == file) {
        labelled.push_back({r.first, r.last});
        if (r.cls == "walk_forward") walk = &r;
      }
    REQUIRE(walk);
    const auto track = filter_metrics::tracker15(idx.file(*walk));
    const auto st = filter_metrics::standing(track, labelled);
    for (bool b : st) standing += b;
    const auto filt = filter_metrics::filtered(track.frames, p);
    filter_metrics::jerk_standing(st, track.frames, sr, nr);
    filter_metrics::jerk_standing(st, filt, sf, nf);
    const double lag = filter_metrics::lag(track, filt, walk->first + 15, walk->last);
    lag_sum += lag;
    lag_max = std::max(lag_max, lag);
  }
  const double factor = std::sqrt(sr / nr) / std::sqrt(sf / nf);
  WARN("UTKinect s01-s07, One Euro defaults (min_cutoff " << p.min_cutoff << " Hz, beta " << p.beta
       << "): jitter (RMS second difference over " << standing << " standing frames) " << std::sqrt(sr / nr) * 1000
       << " -> " << std::sqrt(sf / nf) * 1000 << " mm, factor " << factor << "; walk lag mean " << lag_sum / 7 * 1000
       << " ms, max " << lag_max * 1000 << " ms");
  CHECK(standing > 500);
  CHECK(factor > 1.25);
  CHECK(lag_max < 0.09);
}

// Hidden (not run by ctest): the parameter sweep behind the table in docs/inputs.md.
//   ./build-in/tests/inputs/test_inputs "[.filter-sweep]"
TEST_CASE("One Euro parameter sweep on UTKinect", "[.filter-sweep]") {
  const auto dir = puppetry_test::kinect_dir();
  PUPPETRY_REQUIRE_DATA(dir, "Kinect recordings");
  datasets::MimicryIndex idx((dir / "MIMICRY.tsv").string());
  std::vector<filter_metrics::Track> tracks;
  std::vector<std::vector<bool>> standing;
  std::vector<std::pair<int, int>> walks;
  for (int s = 1; s <= 7; ++s) {
    const std::string file = "utkinect_action3d/joints_s0" + std::to_string(s) + "_e01.txt";
    std::vector<std::pair<int, int>> labelled;
    const datasets::MimicryRow* walk = nullptr;
    for (const auto& r : idx.rows())
      if (r.file == file) {
        labelled.push_back({r.first, r.last});
        if (r.cls == "walk_forward") walk = &r;
      }
    tracks.push_back(filter_metrics::tracker15(idx.file(*walk)));
    standing.push_back(filter_metrics::standing(tracks.back(), labelled));
    walks.push_back({walk->first, walk->last});
  }
  for (double mc : {0.25, 0.5, 1.0, 2.0})
    for (double beta : {0.5, 1.0, 2.0, 4.0, 8.0}) {
      OneEuroParams p;
      p.min_cutoff = mc;
      p.beta = beta;
      double sr = 0, sf = 0, lag_sum = 0, lag_max = 0;
      long nr = 0, nf = 0;
      for (std::size_t s = 0; s < tracks.size(); ++s) {
        const auto filt = filter_metrics::filtered(tracks[s].frames, p);
        filter_metrics::jerk_standing(standing[s], tracks[s].frames, sr, nr);
        filter_metrics::jerk_standing(standing[s], filt, sf, nf);
        const double lag = filter_metrics::lag(tracks[s], filt, walks[s].first + 15, walks[s].second);
        lag_sum += lag;
        lag_max = std::max(lag_max, lag);
      }
      std::printf("min_cutoff %.2f Hz  beta %4.1f  jitter %.1f -> %.1f mm (/%.2f)  walk lag mean %.0f ms max %.0f ms\n", mc,
                  beta, std::sqrt(sr / nr) * 1000, std::sqrt(sf / nf) * 1000, std::sqrt(sr / nr) / std::sqrt(sf / nf),
                  lag_sum / tracks.size() * 1000, lag_max * 1000);
    }
}
