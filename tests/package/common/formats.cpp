// Packaging test consumer: the puppetry::formats component (find_package(puppetry COMPONENTS
// formats)) reads the project's own ASF/AMC clip (data/demo, written by puppetry-author), writes
// it as BVH and reads the BVH back, parses a hand-written BVH, and reads a recording.
#include <adapters/asf/asf.hpp>
#include <adapters/bvh/bvh.hpp>
#include <adapters/recording/recording.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#ifndef DEMO_DATA
#error "DEMO_DATA (the data/demo folder) must be defined"
#endif

namespace {
bool check(bool ok, const char* what) {
  if (!ok) std::printf("consumer formats: FAILED: %s\n", what);
  return ok;
}
}  // namespace

int main(int argc, char** argv) {
  const std::string demo = DEMO_DATA;
  const std::string out_bvh = argc > 1 ? argv[1] : "formats_demo_04.bvh";
  bool ok = true;
  try {
    const auto asf = puppetry::asf::read_asf(demo + "/demo.asf");
    const puppetry::Clip amc = puppetry::asf::read_amc(asf, demo + "/demo_04.amc");
    ok &= check(asf.skeleton.size() > 10, "ASF skeleton has joints");
    ok &= check(amc.frame_count() > 100, "AMC clip has frames");
    ok &= check(amc.skeleton.size() == asf.skeleton.size(), "AMC clip on the ASF skeleton");

    puppetry::bvh::write_bvh(out_bvh, amc);
    const puppetry::Clip back = puppetry::bvh::read_bvh(out_bvh);
    ok &= check(back.frame_count() == amc.frame_count(), "BVH round trip keeps the frame count");
    ok &= check(back.skeleton.size() == amc.skeleton.size(), "BVH round trip keeps the joints");
    ok &= check(std::abs(back.fps - amc.fps) < 1e-6 * amc.fps, "BVH round trip keeps the rate");

    const std::string text =
        "HIERARCHY\nROOT hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "  JOINT spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "    End Site\n    {\n      OFFSET 0 10 0\n    }\n  }\n}\n"
        "MOTION\nFrames: 2\nFrame Time: 0.033333\n0 90 0 0 0 0 0 0 0\n0 90 0 0 0 0 10 0 0\n";
    const auto hand = puppetry::bvh::parse_bvh_text(text, "hand.bvh");
    ok &= check(hand.clip.frame_count() == 2, "hand-written BVH has 2 frames");
    ok &= check(hand.clip.skeleton.find("spine") >= 0, "hand-written BVH has the joint 'spine'");

    const auto rec = puppetry::recording::read_recording(demo + "/performer.jsonl");
    ok &= check(!rec.frames.empty(), "recording has frames");
    std::printf("consumer formats: %d ASF joints, %d AMC frames, %d BVH frames back, %zu recorded frames\n",
                asf.skeleton.size(), amc.frame_count(), back.frame_count(), rec.frames.size());
  } catch (const std::exception& e) {
    std::printf("consumer formats: FAILED: %s\n", e.what());
    return 1;
  }
  std::printf("consumer formats: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
