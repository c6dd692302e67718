// The data of the leave-one-Kinect-subject-out evaluations (tests/performer): the CMU clip
// database and the shared Kinect recordings' MIMICRY set, or the test is skipped with a message
// when either folder is absent (PUPPETRY_DATA, test_data.hpp).
#pragma once

#include <adapters/performer/kinect_eval.hpp>

#include "test_data.hpp"

namespace puppetry_test {

/// The CMU database in the space of `config` (the evaluation's recogniser configuration) and the
/// Kinect MIMICRY examples, both read from PUPPETRY_DATA.
struct KinectEvalData {
  puppetry::MotionDatabase<puppetry::HeadingFeatures> db;
  puppetry::performer::MimicrySet set;
};

inline KinectEvalData load_kinect_eval_data(const puppetry::RecogniserConfig& config) {
  return {puppetry::performer::load_cmu((cmu_dir() / "INDEX.tsv").string(), config),
          puppetry::performer::load_mimicry((kinect_dir() / "MIMICRY.tsv").string())};
}

}  // namespace puppetry_test

/// Skips the calling test case unless both the Kinect recordings and the CMU clips are present.
#define PUPPETRY_REQUIRE_KINECT_AND_CMU()                                       \
  PUPPETRY_REQUIRE_DATA(puppetry_test::kinect_dir(), "Kinect recordings");     \
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips")
