// IntentionFilter latency (issue 12 item 3): a change of motion that the raw output first shows
// as "HC of the new motion" (the window straddles two motions) is confirmed on the motion's
// evidence, a mode / parts refinement of the held motion confirms faster, and steady input with
// flicker still changes at most once per 3 s. No allocation per frame.
#include <alloc_count.hpp>

#include <puppetry/recognition/intention_filter.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace puppetry;

namespace {
constexpr double kDt = 1.0 / 30;
Intention mc(int m) {
  Intention i;
  i.mode = Mode::MC;
  i.motion = m;
  i.user_parts = 0;
  return i;
}
Intention hc(int m, BodyPartMask p) {
  Intention i = mc(m);
  i.mode = Mode::HC;
  i.user_parts = p;
  return i;
}
const BodyPartMask kArm = BodyPartMask(1u << kBodyRightArm), kArms = BodyPartMask(kArm | (1u << kBodyLeftArm));

/// Seconds from the first frame of `after` to the decided MC of motion 1, for a transition from
/// 2 s of MC 0 through `hc_frames` frames of HC 1 (both arms) to MC 1.
double transition_lag(const IntentionFilterOptions& o, int hc_frames) {
  IntentionFilter f(o);
  for (int k = 0; k < 60; ++k) f.update(mc(0), kDt);
  int k = 0;
  for (;; ++k) {
    const Intention raw = k < hc_frames ? hc(1, kArms) : mc(1);
    const Intention& out = f.update(raw, kDt);
    if (out.mode == Mode::MC && out.motion == 1) break;
    if (k > 300) return 1e9;
  }
  return k * kDt;
}

/// Decided changes over `seconds` of steady `base` with random flicker: each frame, with
/// probability `p`, a burst of 1-`max_burst` frames of another state (DM, another motion, the
/// same motion with other performer parts).
int steady_changes(const IntentionFilterOptions& o, const Intention& base, double seconds, double p, int max_burst, unsigned seed) {
  IntentionFilter f(o);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const Intention others[4] = {Intention{}, mc(2), hc(base.motion, kArms), hc(3, kArm)};
  f.update(base, kDt);
  Intention last = f.current();
  int changes = 0, burst = 0;
  Intention b;
  for (int k = 0; k < static_cast<int>(seconds / kDt); ++k) {
    if (burst == 0 && u(rng) < p) {
      burst = 1 + static_cast<int>(rng() % static_cast<unsigned>(max_burst));
      b = others[rng() % 4];
    }
    const Intention& out = f.update(burst > 0 ? b : base, kDt);
    if (burst > 0) --burst;
    if (out.mode != last.mode || out.motion != last.motion || out.user_parts != last.user_parts) ++changes;
    last = out;
  }
  return changes;
}
}  // namespace

TEST_CASE("intention filter latency: the new motion's HC frames count toward its confirmation", "[filter][latency]") {
  IntentionFilterOptions on, off;
  off.motion_evidence = false;
  off.motion_first = false;
  // 6 frames (0.2 s) of HC of the new motion, then MC of it: with motion evidence / motion first
  // MC is decided `confirm` after the first HC frame; without, the HC is taken first and the MC
  // waits for the refinement dwell.
  const double with = transition_lag(on, 6), without = transition_lag(off, 6);
  INFO("lag with motion evidence " << with << " s, without " << without << " s");
  CHECK(with <= 6 * kDt + on.confirm_fast + kDt);
  CHECK(with <= without - 0.08);
  // A clean change (no HC frames) still needs the full confirm.
  CHECK(transition_lag(on, 0) == Approx(on.confirm).margin(kDt + 1e-9));
}

TEST_CASE("intention filter latency: a refinement of the held motion confirms in refine_confirm", "[filter][latency]") {
  IntentionFilter f;
  for (int k = 0; k < 60; ++k) f.update(mc(1), kDt);
  int frames = 0;
  while (f.update(hc(1, kArm), kDt).mode != Mode::HC) ++frames;
  CHECK(frames * kDt == Approx(f.options().refine_confirm).margin(kDt + 1e-9));
  CHECK(f.current().user_parts == kArm);
  // right after, another refinement waits for refine_dwell
  frames = 0;
  while (f.update(mc(1), kDt).mode != Mode::MC) ++frames;
  CHECK(frames * kDt == Approx(f.options().refine_dwell).margin(kDt + 1e-9));
}

TEST_CASE("intention filter latency: steady input with flicker changes at most once per 3 s", "[filter][latency]") {
  const IntentionFilterOptions o;
  for (unsigned seed : {1u, 2u, 3u}) {
    // 30 s; a flicker burst (1-2 frames) starts on 15 % of frames; MC walk and HC walk + arm.
    const int a = steady_changes(o, mc(1), 30.0, 0.15, 2, seed);
    const int b = steady_changes(o, hc(1, kArm), 30.0, 0.15, 2, seed);
    INFO("seed " << seed << ": " << a << " changes on MC, " << b << " on HC in 30 s");
    CHECK(a <= 10);
    CHECK(b <= 10);
    // single-frame flicker never changes the decision
    CHECK(steady_changes(o, mc(1), 30.0, 0.3, 1, seed) == 0);
  }
}

TEST_CASE("intention filter latency: no allocation per frame", "[filter][latency][alloc]") {
  IntentionFilter f;
  int k = 0;
  const double per_call = alloc_hook::allocations_per_call([&] {
    const Intention raw = (k++ / 7) % 2 ? hc(1, kArm) : mc(k % 3);
    f.update(raw, kDt);
  }, 300);
  CHECK(per_call == 0.0);
}

TEST_CASE("intention filter latency: a change of motion keeps the held performer parts, new parts wait", "[filter][latency]") {
  IntentionFilter f;
  for (int k = 0; k < 60; ++k) f.update(hc(0, kArm), kDt);
  REQUIRE(f.current().mode == Mode::HC);
  // the raw output reads HC of motion 1 with both arms out: the held right arm stays the
  // performer's through the change, the left arm (newly out) is not taken with it
  int k = 0;
  while (f.update(hc(1, kArms), kDt).motion != 1 && k < 60) ++k;
  CHECK(k * kDt <= f.options().confirm + kDt);
  CHECK(f.current().mode == Mode::HC);
  CHECK(f.current().user_parts == kArm);
  // from MC, the same raw output is taken as MC of the new motion
  IntentionFilter g;
  for (k = 0; k < 60; ++k) g.update(mc(0), kDt);
  for (k = 0; k < 6; ++k) g.update(hc(1, kArms), kDt);
  CHECK(g.current().mode == Mode::MC);
  CHECK(g.current().motion == 1);
}

TEST_CASE("intention filter latency: a jump flickering between two one-shot motions is taken, as the one shown most", "[filter][latency]") {
  IntentionFilter f(IntentionFilterOptions{}, (std::uint64_t(1) << 4) | (std::uint64_t(1) << 5));
  for (int k = 0; k < 60; ++k) f.update(mc(0), kDt);
  // 4 (jump_low) and 5 (jump_high) alternate 2:1: neither holds confirm_one_shot on its own
  const int seq[] = {4, 5, 4, 4, 5, 4, 4, 5, 4};
  int taken = -1;
  for (int k = 0; k < 9; ++k)
    if (f.update(mc(seq[k]), kDt).motion != 0 && taken < 0) taken = k;
  REQUIRE(taken >= 0);
  CHECK(taken * kDt <= f.options().confirm_one_shot + 2 * kDt);
  CHECK(f.current().motion == 4);
  // once held, the other jump's frames do not flip it
  for (int k = 0; k < 9; ++k) CHECK(f.update(mc(seq[k]), kDt).motion == 4);
}

// The demo's jump with the CMU database (docs/latency.md "The jump row with the CMU clips"): the
// crouch reads "HC idle, four limbs out" long enough to be taken as a refinement, then the raw
// output shows the jump as HC with both arms out. Kept with the held parts (motion first), the
// jump was decided HC jump_low + arms until the raw output had shown MC for refine_confirm.
TEST_CASE("intention filter latency: a one-shot after a transitional HC state is taken as MC", "[filter][latency]") {
  const BodyPartMask limbs = BodyPartMask(kArms | (1u << kBodyLeftLeg) | (1u << kBodyRightLeg));
  for (const bool one_shot_mc : {true, false}) {
    IntentionFilterOptions o;
    o.one_shot_mc = one_shot_mc;
    IntentionFilter f(o, (std::uint64_t(1) << 4) | (std::uint64_t(1) << 5));
    for (int k = 0; k < 60; ++k) f.update(mc(0), kDt);
    for (int k = 0; k < 8; ++k) f.update(hc(0, limbs), kDt);
    REQUIRE(f.current().mode == Mode::HC);  // the crouch, as a refinement of idle
    REQUIRE(f.current().user_parts == limbs);
    int k = 0;
    while (f.update(hc(4, kArms), kDt).motion != 4 && k < 30) ++k;
    CHECK(k * kDt <= o.confirm_one_shot + 2 * kDt);
    if (one_shot_mc) {
      CHECK(f.current().mode == Mode::MC);
      CHECK(f.current().user_parts == 0);
      CHECK(f.current().g_u == 0);
    } else {
      CHECK(f.current().mode == Mode::HC);  // the held parts the raw output still shows
      CHECK(f.current().user_parts == kArms);
    }
  }
}

TEST_CASE("intention filter latency: from DM a hybrid needs hc_from_dm of itself", "[filter][latency]") {
  IntentionFilter f;
  for (int k = 0; k < 60; ++k) f.update(Intention{}, kDt);
  REQUIRE(f.current().mode == Mode::DM);
  // brief HC of changing motions (free movement) stays DM
  for (int k = 0; k < 30; ++k) CHECK(f.update(hc(k / 5, kArms), kDt).mode == Mode::DM);
  int frames = 0;
  while (f.update(hc(7, kArms), kDt).mode != Mode::HC && frames < 60) ++frames;
  CHECK(frames * kDt == Approx(f.options().hc_from_dm).margin(kDt + 1e-9));
}
