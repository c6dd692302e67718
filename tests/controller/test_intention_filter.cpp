// Stability layer (DESIGN.md item 7): hysteresis / minimum dwell on mode and motion, fast
// one-shots, pass-through of clip times within a held state, off-able. And the recogniser
// concept: the default Recogniser and the ScriptedRecogniser both satisfy it.
#include <puppetry/control/controller.hpp>
#include <puppetry/recognition/intention_filter.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace puppetry;

static_assert(is_recogniser_v<Recogniser<>>, "the default recogniser plugs into Controller");
static_assert(is_recogniser_v<ScriptedRecogniser>, "");
static_assert(!is_recogniser_v<int>, "");

namespace {
Intention walk() { return ScriptedRecogniser::mc(1); }
Intention jump() { return ScriptedRecogniser::mc(4); }
Intention wave() { return ScriptedRecogniser::hc(1, BodyPartMask(1u << kBodyRightArm)); }
}  // namespace

TEST_CASE("intention filter: flicker is held, a lasting change is taken after confirm", "[controller][filter]") {
  IntentionFilter f;  // confirm 0.1 s, dwell 0.2 s, HC from DM 0.4 s
  const double dt = 1.0 / 30;
  f.update(walk(), dt);
  // 1 s of 70 % walk with random single-frame flickers to DM / HC: stays walk.
  std::mt19937 rng(3);
  int changes = 0;
  Mode last = Mode::MC;
  for (int k = 0; k < 30; ++k) {
    const int r = rng() % 10;
    const Intention& out = f.update(r < 7 ? walk() : (r < 9 ? Intention{} : wave()), dt);
    if (out.mode != last) ++changes;
    last = out.mode;
  }
  CHECK(changes == 0);
  // A lasting DM is taken after confirm.
  int frames = 0;
  while (f.update(Intention{}, dt).mode != Mode::DM) ++frames;
  CHECK(frames * dt == Approx(f.options().confirm).margin(dt + 1e-9));
  // Right after the switch, a lasting HC waits for the dwell and for hc_from_dm.
  frames = 0;
  while (f.update(wave(), dt).mode != Mode::HC) ++frames;
  CHECK(frames * dt == Approx(std::max(f.options().min_dwell, f.options().hc_from_dm)).margin(dt + 1e-9));
  CHECK(f.current().user_parts == BodyPartMask(1u << kBodyRightArm));
}

TEST_CASE("intention filter: one-shots confirm fast, clip times pass through, disabled passes all",
          "[controller][filter]") {
  const double dt = 1.0 / 30;
  IntentionFilter f(IntentionFilterOptions{}, std::uint64_t(1) << 4);
  f.update(walk(), dt);
  int frames = 0;
  while (f.update(jump(), dt).motion != 4) ++frames;
  CHECK(frames * dt <= 0.1);
  Intention j = jump();
  j.clip = 7;
  j.clip_time = 1.25;
  CHECK(f.update(j, dt).clip_time == 1.25);
  CHECK(f.current().clip == 7);
  IntentionFilterOptions off;
  off.enabled = false;
  IntentionFilter g(off);
  g.update(walk(), dt);
  CHECK(g.update(Intention{}, dt).mode == Mode::DM);
  CHECK(g.update(wave(), dt).mode == Mode::HC);
}
