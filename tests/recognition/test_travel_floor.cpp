// RecogniserConfig::travel_sd_floor (docs/latency.md "The jump row with the CMU clips"): on a
// training set where almost nothing travels, the root travel block's standard deviation is a few
// mm/s and one window's drift becomes hundreds of standard deviations; the floor bounds the
// block's scale at travel_weight / floor. Synthetic clips: two motions, two subjects, one clip
// drifting 0.16 m/s along x on top of the synthetic swing (HeadingFeatures' dead zone 0.15 m/s).
#include <catch2/catch.hpp>

#include <synthetic_frames.hpp>  // tests/support

#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace {
puppetry::MotionDatabase<puppetry::HeadingFeatures> travel_floor_database(const puppetry::RecogniserConfig& cfg) {
  using namespace puppetry;
  MotionDatabase<HeadingFeatures> db({"idle", "walk_forward"}, HeadingFeatures(cfg.parts), 30.0);
  for (int i = 0; i < 2; ++i)
    for (int s = 0; s < 2; ++s) {
      std::vector<TrackerFrame> frames;
      for (int k = 0; k < 90; ++k) {
        TrackerFrame f = puppetry_support::synthetic_motion_frame(i, k + 13 * s);
        if (i == 0 && s == 1)  // the one clip that travels: the whole body drifts along x
          for (int j = 0; j < kTrackerJointCount; ++j) f.position[j].x() += 0.16 * k / 30.0;
        frames.push_back(f);
      }
      db.add_frames("m" + std::to_string(i) + "_" + std::to_string(s), "s" + std::to_string(s), i, frames);
    }
  db.build_windows(FeatureWindow::frames_for(cfg.window_ms, 30.0));
  return db;
}
}  // namespace

TEST_CASE("travel block: its scale is travel_weight / max(sd, travel_sd_floor)", "[recogniser][travel]") {
  using namespace puppetry;
  RecogniserConfig cfg;
  cfg.travel_weight = 32.0;
  const auto db = travel_floor_database(cfg);
  std::vector<int> train(db.windows.size());
  for (std::size_t w = 0; w < train.size(); ++w) train[w] = static_cast<int>(w);
  // the travel block's pooled standard deviation over the training windows
  const int D = db.features.dims();
  double var = 0;
  int dims = 0, travel_dim = -1;
  for (int d = 0; d < D; ++d) {
    if (db.features.block_of(d) != kBlockTravel) continue;
    double m = 0, v = 0;
    for (int w : train) m += db.raw(d, w);
    m /= static_cast<double>(train.size());
    for (int w : train) v += (db.raw(d, w) - m) * (db.raw(d, w) - m);
    var += v / static_cast<double>(train.size());
    ++dims;
    travel_dim = d;
  }
  REQUIRE(dims > 0);
  const double sd = std::sqrt(var / dims);
  INFO("travel sd " << sd << " m/s");
  REQUIRE(sd > 1e-6);  // windows travel beyond the dead zone ...
  REQUIRE(sd < 0.1);   // ... little: the floor below binds (measured 0.043 m/s)
  const RecogniserModel off = train_recogniser(db, train, cfg);
  CHECK(off.space.scale[travel_dim] == Approx(32.0 / sd).epsilon(1e-9));  // no floor
  cfg.travel_sd_floor = 0.1;
  const RecogniserModel floored = train_recogniser(db, train, cfg);
  CHECK(floored.space.scale[travel_dim] == Approx(32.0 / 0.1).epsilon(1e-9));
  for (int d = 0; d < D; ++d)  // every other block as without the floor
    if (d != travel_dim && db.features.block_of(d) != kBlockTravel) CHECK(floored.space.scale[d] == off.space.scale[d]);
  cfg.travel_sd_floor = sd / 2;  // a floor under the block's sd changes nothing
  CHECK(train_recogniser(db, train, cfg).space.scale[travel_dim] == off.space.scale[travel_dim]);
  cfg.travel_sd_floor = -0.1;
  CHECK_THROWS_WITH(cfg.validate(), Catch::Contains("travel_sd_floor"));
}
