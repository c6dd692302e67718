// build_puppet (issue 13 item 1): one call from the shipped demo material (data/demo: clips, a
// mimicry take) to a model whose library, recogniser and index maps agree; Intention::clip in
// library space, Intention::combination never colliding; the window from the config; errors.
#include <alloc_hook.hpp>

#include <adapters/asf/clip_index.hpp>
#include <adapters/recording/performer_labels.hpp>
#include <adapters/recording/recording.hpp>

#include <puppetry/build/build_puppet.hpp>
#include <puppetry/build/performer_take.hpp>
#include <puppetry/character.hpp>
#include <puppetry/control/controller.hpp>
#include <puppetry/io/puppet_model_io.hpp>
#include <puppetry/recognition/paper/combination_table.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

using namespace puppetry;

namespace {

const std::string kDemo = PUPPETRY_SOURCE_DIR "/data/demo";

PuppetSources demo_sources(bool with_take = true) {
  PuppetSources s;
  s.name = kDemo + "/INDEX.tsv";
  s.clips = asf::read_labelled_clips(kDemo + "/INDEX.tsv");
  if (with_take) {
    FrameSequence take = recording::read_recording(kDemo + "/mimicry.jsonl").sequence();
    s.takes.push_back(labelled_take(take, "mimicry.jsonl", recording::read_performer_labels(kDemo + "/mimicry.tsv"), puppet_motions()));
  }
  return s;
}

struct Performer {
  std::vector<TrackerFrame> frames;
  std::vector<std::uint8_t> reset;
};

Performer demo_performer() {
  Performer p;
  FrameSequence seq = recording::read_recording(kDemo + "/performer.jsonl").sequence();
  read_tracker_frames(seq, p.frames, p.reset);
  return p;
}

/// The demo model of each method, built once for the test cases that only read it.
std::shared_ptr<const PuppetModel> demo_model(PuppetMethod method = PuppetMethod::Default) {
  static std::shared_ptr<const PuppetModel> m[2];
  const int i = method == PuppetMethod::Paper ? 1 : 0;
  if (!m[i]) {
    PuppetConfig c;
    c.method = method;
    m[i] = build_puppet(demo_sources(), c);
  }
  return m[i];
}

}  // namespace

TEST_CASE("build_puppet: library, recogniser and clip map over the same motions, window from the config", "[puppet][build]") {
  const PuppetSources src = demo_sources();
  const auto model = demo_model();
  REQUIRE(model->motions == puppet_motions());
  REQUIRE(model->library.motions.size() == model->motions.size());
  for (std::size_t i = 0; i < model->motions.size(); ++i) CHECK(model->library.motions[i].name == model->motions[i]);
  REQUIRE(model->recogniser_model);
  CHECK(model->recogniser_model->motions == model->motions);
  // the puppet's configuration with performer takes: 512 ms at 30 Hz
  CHECK(model->window_frames() == FeatureWindow::frames_for(puppet_recogniser_config(true).window_ms, 30.0));
  CHECK(model->recogniser().window_frames() == model->window_frames());
  REQUIRE(model->report.takes.size() == 1);
  CHECK(model->report.takes[0].clips > 0);
  CHECK(model->idle_proportions.valid());
  // every library clip is one piece of the map, of the piece's motion
  REQUIRE(model->clip_map->pieces.size() == model->library.clips.size());
  for (const LibraryPiece& p : model->clip_map->pieces) {
    const auto& clips = model->library.motions[static_cast<std::size_t>(p.motion)].clips;
    CHECK(std::find(clips.begin(), clips.end(), p.library_clip) != clips.end());
    CHECK(p.t1 > p.t0);
  }
  // another window in the config is the model's window
  PuppetConfig c;
  RecogniserConfig r = puppet_recogniser_config(true);
  r.window_ms = 256.0;
  c.recogniser = r;
  CHECK(build_puppet(src, c)->window_frames() == FeatureWindow::frames_for(256.0, 30.0));
}

TEST_CASE("PuppetRecogniser: Intention::clip is a library clip of the intention's motion, combination -1, no allocation",
          "[puppet][build][alloc]") {
  const auto model = demo_model();
  const Performer perf = demo_performer();
  REQUIRE(perf.frames.size() > 1000);
  Controller<PuppetRecogniser> ctl(model->character, model->library, model->recogniser(), model->controller_options());
  int with_clip = 0, moving = 0;
  std::set<int> motions;
  for (std::size_t k = 0; k < perf.frames.size(); ++k) {
    const CharacterState& s = ctl.update(perf.frames[k], k ? perf.frames[k].time - perf.frames[k - 1].time : 1.0 / 30);
    if (!s.calibrated) continue;  // the Controller has not asked the recogniser yet (raw = Intention{})
    const Intention& raw = s.raw;
    CHECK(raw.combination == -1);
    if (raw.mode == Mode::DM) {
      CHECK(raw.clip == -1);
      continue;
    }
    ++moving;
    motions.insert(raw.motion);
    REQUIRE(raw.motion >= 0);
    REQUIRE(raw.motion < static_cast<int>(model->library.motions.size()));
    if (raw.clip < 0) continue;
    ++with_clip;
    const auto& clips = model->library.motions[static_cast<std::size_t>(raw.motion)].clips;
    CHECK(std::find(clips.begin(), clips.end(), raw.clip) != clips.end());
    CHECK(raw.clip_time >= 0.0);
    CHECK(raw.clip_time <= model->library.clips[static_cast<std::size_t>(raw.clip)].duration() + 0.5);
    CHECK(raw.db_clip >= 0);
  }
  CHECK(moving > static_cast<int>(perf.frames.size()) / 2);
  // Motion matching names a library clip only when the nearest window is one of the library's
  // mocap segments: on the demo the performer's own take (in the database, not playable) is
  // nearest most of the time (measured: 12 of 1282 moving frames). Any mapped clip was checked above.
  CHECK(with_clip > 0);
  CHECK(motions.size() >= 4);
  // per frame: the recogniser and its clip map allocate nothing
  PuppetRecogniser rec = model->recogniser();
  for (std::size_t k = 0; k < 60; ++k) rec.push(perf.frames[k]);
  const long long before = alloc_hook::allocation_count();
  for (std::size_t k = 60; k < perf.frames.size(); ++k) rec.push(perf.frames[k]);
  CHECK(alloc_hook::allocation_count() - before == 0);
}

TEST_CASE("PaperPuppetRecogniser: combination is a CombinationTable index, motions in library space, no clip", "[puppet][build]") {
  const auto model = demo_model(PuppetMethod::Paper);
  CHECK(model->window_frames() == FeatureWindow::frames_for(256.0, 30.0));
  CHECK_THROWS_AS(model->recogniser(), Error);
  PaperPuppetRecogniser rec = model->paper_recogniser();
  const int table = CombinationTable(model->labels.active_masks()).size();
  const Performer perf = demo_performer();
  std::set<int> combos;
  for (const auto& f : perf.frames) {
    const Intention& in = rec.push(f);
    CHECK(in.combination >= 0);
    CHECK(in.combination < table);
    CHECK(in.clip == -1);
    CHECK((in.mode == Mode::DM) == (in.combination == 0));
    if (in.mode != Mode::DM) {
      REQUIRE(in.motion >= 0);
      CHECK(in.motion < static_cast<int>(model->library.motions.size()));
    }
    combos.insert(in.combination);
  }
  CHECK(combos.size() >= 3);
}

TEST_CASE("LibraryClipMap: a database time inside a piece maps to its library clip, anything else to -1", "[puppet][build]") {
  LibraryClipMap map;
  map.pieces = {{3, 1.0, 2.0, 1, 0}, {3, 2.5, 4.0, 2, 1}, {5, 0.0, 1.0, 1, 2}};
  Intention in;
  in.mode = Mode::MC;
  in.motion = 2;
  in.db_clip = 3;
  in.db_clip_time = 3.0;
  map.map(in);
  CHECK(in.clip == 1);
  CHECK(in.clip_time == Approx(0.5));
  in.motion = 1;  // the time is in motion 2's piece, not in motion 1's
  map.map(in);
  CHECK(in.clip == -1);
  in.db_clip_time = 1.25;
  map.map(in);
  CHECK(in.clip == 0);
  CHECK(in.clip_time == Approx(0.25));
  in.db_clip = -1;
  map.map(in);
  CHECK(in.clip == -1);
}

TEST_CASE("build_puppet: clear errors", "[puppet][build][errors]") {
  PuppetSources none;
  none.name = "empty.tsv";
  CHECK_THROWS_WITH(build_puppet(none, PuppetConfig{}), Catch::Contains("empty.tsv: no clips"));
  PuppetSources src = demo_sources(false);
  PuppetConfig twice;
  twice.motions = {"idle", "walk_forward", "idle"};
  CHECK_THROWS_WITH(build_puppet(src, twice), Catch::Contains("motion 'idle' is listed twice"));
  PuppetConfig other;
  other.motions = {"cartwheel"};
  CHECK_THROWS_WITH(build_puppet(src, other), Catch::Contains("no labelled segment of the model's motions"));
  PuppetSources bad = demo_sources();
  bad.takes[0].segments[0].motion = "cartwheel";
  CHECK_THROWS_WITH(build_puppet(bad, PuppetConfig{}), Catch::Contains("mimicry.jsonl: examples of 'cartwheel'"));
  PuppetSources labels = demo_sources();
  labels.takes[0].segment.pop_back();
  CHECK_THROWS_WITH(build_puppet(labels, PuppetConfig{}), Catch::Contains("frame labels for"));
}

TEST_CASE("save / load of a built model: the loaded model decides every demo frame as the built one", "[puppet][build][io]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(PUPPETRY_BINARY_DIR) / "tests" / "puppet" / "model_io";
  fs::create_directories(dir);
  const std::string file = (dir / "demo.puppet").string();
  for (PuppetMethod method : {PuppetMethod::Default, PuppetMethod::Paper}) {
    const auto built = demo_model(method);
    save_puppet_model(*built, file);
    const auto loaded = load_puppet_model(file);
    CHECK(loaded->motions == built->motions);
    CHECK(loaded->library.clips.size() == built->library.clips.size());
    CHECK(loaded->window_frames() == built->window_frames());
    if (method == PuppetMethod::Default) {  // the vote's switches round-trip (model file version 4: limb_cost)
      PuppetModel edited = *built;
      auto rm = std::make_shared<RecogniserModel>(*built->recogniser_model);
      rm->config.limb_cost = !rm->config.limb_cost;
      rm->config.mc_skip_cost += 0.5;
      rm->config.contrast_thresholds = !rm->config.contrast_thresholds;
      rm->config.contrast_miss = 0.03;
      rm->config.contrast_low = 0.25;
      rm->config.travel_sd_floor += 0.05;
      rm->config.swing_fraction = 0.1;  // version 7: arm swing
      rm->config.swing_gate = 0.3;
      rm->swing_floor = std::vector<double>(2 * rm->motions.size(), -std::numeric_limits<double>::infinity());
      rm->swing_floor[3] = 0.045;
      edited.recogniser_model = rm;
      const std::string edited_file = (dir / "edited.puppet").string();
      save_puppet_model(edited, edited_file);
      const auto back = load_puppet_model(edited_file);
      CHECK(back->recogniser_model->config.limb_cost == rm->config.limb_cost);
      CHECK(back->recogniser_model->config.mc_skip_cost == rm->config.mc_skip_cost);
      CHECK(back->recogniser_model->config.contrast_thresholds == rm->config.contrast_thresholds);  // version 5
      CHECK(back->recogniser_model->config.contrast_miss == rm->config.contrast_miss);
      CHECK(back->recogniser_model->config.contrast_low == rm->config.contrast_low);
      CHECK(back->recogniser_model->config.travel_sd_floor == rm->config.travel_sd_floor);  // version 6
      CHECK(back->recogniser_model->config.swing_fraction == rm->config.swing_fraction);  // version 7
      CHECK(back->recogniser_model->config.swing_gate == rm->config.swing_gate);
      CHECK(back->recogniser_model->swing_floor == rm->swing_floor);
    }
    const Performer perf = demo_performer();
    auto run = [&](const PuppetModel& m) {
      std::vector<Intention> out;
      if (m.method == PuppetMethod::Paper) {
        Controller<PaperPuppetRecogniser> ctl(m.character, m.library, m.paper_recogniser(), m.controller_options());
        for (std::size_t k = 0; k < perf.frames.size(); ++k) out.push_back(ctl.update(perf.frames[k], 1.0 / 30).intention);
      } else {
        Controller<PuppetRecogniser> ctl(m.character, m.library, m.recogniser(), m.controller_options());
        for (std::size_t k = 0; k < perf.frames.size(); ++k) out.push_back(ctl.update(perf.frames[k], 1.0 / 30).intention);
      }
      return out;
    };
    const auto a = run(*built), b = run(*loaded);
    REQUIRE(a.size() == b.size());
    int same = 0, moving = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      same += a[k].mode == b[k].mode && a[k].motion == b[k].motion && a[k].clip == b[k].clip && a[k].clip_time == b[k].clip_time &&
              a[k].user_parts == b[k].user_parts && a[k].combination == b[k].combination && a[k].distance == b[k].distance;
      moving += a[k].mode != Mode::DM;
    }
    CHECK(same == static_cast<int>(a.size()));
    CHECK(moving > 100);
  }
  // bad files: clear errors naming the file
  std::ofstream(dir / "not.puppet") << "hello";
  CHECK_THROWS_WITH(load_puppet_model((dir / "not.puppet").string()), Catch::Contains("not.puppet"));
  std::string bytes;
  {
    std::ifstream f(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  std::ofstream(dir / "cut.puppet", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  CHECK_THROWS_WITH(load_puppet_model((dir / "cut.puppet").string()), Catch::Contains("cut.puppet: truncated") || Catch::Contains("cut.puppet: corrupt"));
  std::string v99 = bytes;
  v99[8] = 99;  // the version field (this build writes kPuppetModelVersion)
  std::ofstream(dir / "v99.puppet", std::ios::binary) << v99;
  CHECK_THROWS_WITH(load_puppet_model((dir / "v99.puppet").string()), Catch::Contains("version 99"));
  CHECK_THROWS_WITH(load_puppet_model((dir / "missing.puppet").string()), Catch::Contains("missing.puppet: puppet model not found"));
}

TEST_CASE("Character (the facade): the same character as its Controller, both methods, allocation-free per frame",
          "[puppet][build][character][alloc]") {
  const Performer perf = demo_performer();
  for (PuppetMethod method : {PuppetMethod::Default, PuppetMethod::Paper}) {
    const auto model = demo_model(method);
    Character character(model);
    REQUIRE((character.controller() != nullptr) == (method == PuppetMethod::Default));
    REQUIRE((character.paper_controller() != nullptr) == (method == PuppetMethod::Paper));
    REQUIRE(character.skeleton().size() == model->character.size());
    CHECK(&character.model() == model.get());
    CHECK(character.motion_name(-1) == "-");
    CHECK(character.motion_name(static_cast<int>(model->motions.size())) == "-");
    for (std::size_t m = 0; m < model->motions.size(); ++m) CHECK(character.motion_name(static_cast<int>(m)) == model->motions[m]);
    // the Controller the facade hides, driven by hand: the same decisions and pose every frame
    auto compare = [&](auto& ctl) {
      int same = 0, moving = 0;
      for (std::size_t k = 0; k < perf.frames.size(); ++k) {
        if (perf.reset[k] && k > 0) {
          ctl.recogniser().reset();
          character.reset_tracking();
        }
        const double dt = k ? perf.frames[k].time - perf.frames[k - 1].time : 1.0 / 30;
        const CharacterState& a = ctl.update(perf.frames[k], dt);
        const CharacterState& b = character.update(perf.frames[k], dt);
        bool eq = a.mode == b.mode && a.motion == b.motion && a.clip == b.clip && a.calibrated == b.calibrated &&
                  a.pose.root == b.pose.root && a.pose.size() == b.pose.size();
        for (int j = 0; eq && j < a.pose.size(); ++j) eq = a.pose.local[j].coeffs() == b.pose.local[j].coeffs();
        same += eq;
        moving += b.mode != Mode::DM;
      }
      CHECK(same == static_cast<int>(perf.frames.size()));
      CHECK(moving > 100);
    };
    if (method == PuppetMethod::Paper) {
      Controller<PaperPuppetRecogniser> ctl(model->character, model->library, model->paper_recogniser(), model->controller_options());
      compare(ctl);
    } else {
      Controller<PuppetRecogniser> ctl(model->character, model->library, model->recogniser(), model->controller_options());
      compare(ctl);
    }
    // outputs into the caller's spans, and no allocation in update / advance / write_transforms
    const int n = character.skeleton().size();
    std::vector<JointTransform<float>> local(static_cast<std::size_t>(n)), world(static_cast<std::size_t>(n));
    std::vector<JointTransform<double>> world_d(static_cast<std::size_t>(n));
    Character again(model);
    for (std::size_t k = 0; k < 60; ++k) again.update(perf.frames[k]);
    const long long before = alloc_hook::allocation_count();
    for (std::size_t k = 60; k < perf.frames.size(); ++k) {
      again.update(perf.frames[k]);
      again.advance(1.0 / 90);
      again.advance(1.0 / 90);
      again.write_transforms(local.data(), world.data(), n);
      again.write_transforms(nullptr, world_d.data(), n, OutputSpace::Root);
    }
    CHECK(alloc_hook::allocation_count() - before == 0);
    for (int j = 0; j < n; ++j) {
      CHECK(world[static_cast<std::size_t>(j)].position.allFinite());
      CHECK(std::abs(world[static_cast<std::size_t>(j)].rotation.norm() - 1.0f) < 1e-4f);
    }
    CHECK_THROWS_AS(again.write_transforms(local.data(), world.data(), n - 1), Error);
  }
  CHECK_THROWS_AS(Character(nullptr), Error);
  // a saved model drives a facade character as the built one does
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(PUPPETRY_BINARY_DIR) / "tests" / "puppet" / "model_io";
  fs::create_directories(dir);
  const std::string file = (dir / "facade.puppet").string();
  save_puppet_model(*demo_model(), file);
  Character built(demo_model()), loaded(load_puppet_model(file));
  int same = 0;
  for (std::size_t k = 0; k < perf.frames.size(); ++k) {
    const CharacterState& a = built.update(perf.frames[k]);
    const CharacterState& b = loaded.update(perf.frames[k]);
    same += a.mode == b.mode && a.motion == b.motion && a.pose.root == b.pose.root;
  }
  CHECK(same == static_cast<int>(perf.frames.size()));
}
