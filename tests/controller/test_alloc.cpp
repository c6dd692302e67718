// Controller::update allocates nothing after construction and warm-up (DESIGN.md: runtime jobs
// do not allocate): global operator new / delete are counted in this test executable.
#include <puppetry/control/controller.hpp>

#include "scenario.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_news{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
// The nothrow forms too (Catch2 registers test cases with `new (std::nothrow)`): under
// AddressSanitizer the default nothrow new is ASan's own and does not call the replaced
// operator new, so its blocks reached the replaced delete's std::free — an alloc-dealloc
// mismatch report when the full suite first ran under ASan (at exit, in Catch's cleanup).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return operator new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace puppetry;
using synth::V;

TEST_CASE("Controller::update allocates nothing after construction (all modes, E and B on)", "[controller][alloc]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.75);
  const BodyPartMask arms = BodyPartMask((1u << kBodyLeftArm) | (1u << kBodyRightArm));
  const BodyPartMask leg = BodyPartMask(1u << kBodyLeftLeg);
  using S = ScriptedRecogniser;
  ScriptedRecogniser script({{1.0, S::dm()},
                             {3.0, S::mc(synth::kWalk)},
                             {5.0, S::hc(synth::kWalk, arms)},
                             {6.0, S::mc(synth::kJump)},
                             {8.0, S::mc(synth::kWalkLeft, synth::kWalkLeft, 0.5)},  // library clip 2 = walk_left's
                             {9.0, S::hc(synth::kIdle, leg)},
                             {10.0, S::dm()},
                             {1e300, S::mc(synth::kWalkRight)}});
  ControllerOptions opt;
  opt.auto_calibrate_frames = 10;  // exercise the auto-calibration path too
  Controller<ScriptedRecogniser> ctl(character, synth::library(character), script, opt);
  ctl.environment().ceilings.push_back({Eigen::Vector2d(-3, 2), Eigen::Vector2d(3, 4), 1.55});
  ctl.environment().walls.push_back({Eigen::Vector2d(-10, 9), Eigen::Vector2d(10, 9)});
  SceneObject box;
  box.position = V(0.3, 1.0, 3.0);
  ctl.objects().objects.push_back(box);
  ctl.objects().goals.push_back({V(-1, 0, 5), V(1, 2, 6)});
  ctl.set_constrained_foot(Foot::Right);
  // Performer frames are made before measuring.
  std::vector<TrackerFrame> frames;
  const double dt = 1.0 / 30;
  for (int k = 0; k < 360; ++k) {
    const double t = k * dt;
    Pose q = k < 10 ? synth::standing(performer) : (k % 60 < 30 ? synth::waving(performer, t) : synth::reaching(performer));
    TrackerFrame f = synth::sensor_frame(performer, q, t);
    if (k % 17 == 0) f.confidence[kLeftHand] = 0.0f;  // dropouts
    frames.push_back(f);
  }
  for (int k = 0; k < 12; ++k) ctl.update(frames[k], dt);  // warm-up (calibration happens here)
  int modes = 0;
  g_news = 0;
  g_counting = true;
  ::operator delete(::operator new(16));  // the hook counts (a direct call cannot be elided)
  { std::vector<int> v(8, 1); REQUIRE(v[7] == 1); }
  g_counting = false;
  REQUIRE(g_news.load() == 2);
  g_news = 0;
  g_counting = true;
  for (std::size_t k = 12; k < frames.size(); ++k) {
    const CharacterState& st = ctl.update(frames[k], dt);
    modes |= 1 << static_cast<int>(st.mode);
  }
  g_counting = false;
  CHECK(g_news.load() == 0);
  CHECK(modes == 7);  // DM, MC and HC all ran
  CHECK(ctl.state().pose.valid());
}
