// Property tests: ExhaustiveSearch (Algorithm 1 as DESIGN item 5 reads it) and MaskSearch return
// the same table index on random databases and queries (paper Sect. 4.4, Eq. 3-5), and the
// returned entry is the optimum under the documented order (checked by a naive reference).
#include <puppetry/recognition/paper/exhaustive_search.hpp>
#include <puppetry/recognition/paper/mask_search.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <algorithm>
#include <random>

using namespace puppetry;

namespace {

struct RandomDb {
  std::shared_ptr<const PaperModel<float>> model;
  float grid = 0.0f;  // > 0: values quantised (many exact ties)
};

// Random labels + thresholds. `max_active` bounds |active(i)|; `dup` copies motions to force ties.
RandomDb random_db(std::mt19937& rng, int max_active, bool force_big = false) {
  std::uniform_int_distribution<int> jd(1, 32);
  const int J = force_big ? std::max(20, jd(rng)) : jd(rng);
  const int I = force_big ? std::uniform_int_distribution<int>(1, 3)(rng) : std::uniform_int_distribution<int>(1, 12)(rng);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const bool quantised = u(rng) < 0.5f;
  const float grid = quantised ? 0.25f : 0.0f;
  auto q = [&](float x) { return quantised ? std::round(x / grid) * grid : x; };
  std::vector<JointMask> active, constrained;
  PaperThresholds<float> t;
  t.motions = I;
  t.joints = J;
  const std::size_t n = std::size_t(I) * std::size_t(J);
  t.mean_p.resize(n); t.mean_v.resize(n); t.max_dev_p.resize(n); t.max_dev_v.resize(n);
  for (int i = 0; i < I; ++i) {
    const bool dup = i > 0 && u(rng) < 0.25f;  // duplicate an earlier motion: exact ties
    const int src = dup ? std::uniform_int_distribution<int>(0, i - 1)(rng) : -1;
    if (dup) {
      active.push_back(active[std::size_t(src)]);
      constrained.push_back(constrained[std::size_t(src)]);
      for (int k = 0; k < J; ++k) {
        t.mean_p[t.at(i, k)] = t.mean_p[t.at(src, k)];
        t.mean_v[t.at(i, k)] = t.mean_v[t.at(src, k)];
        t.max_dev_p[t.at(i, k)] = t.max_dev_p[t.at(src, k)];
        t.max_dev_v[t.at(i, k)] = t.max_dev_v[t.at(src, k)];
      }
      continue;
    }
    int want = force_big && i == 0 ? std::min(J, std::uniform_int_distribution<int>(18, 20)(rng))
                                   : std::uniform_int_distribution<int>(1, std::min(J, max_active))(rng);
    if (!(force_big && i == 0) && u(rng) < 0.15f) want = 1;  // single-joint motions
    JointMask a = 0;
    while (popcount_u32(a) < want) a |= JointMask(1) << std::uniform_int_distribution<int>(0, J - 1)(rng);
    active.push_back(a);
    JointMask c = 0;
    if (u(rng) < 0.4f) c |= JointMask(1) << std::uniform_int_distribution<int>(0, J - 1)(rng);
    if (u(rng) < 0.2f) c |= JointMask(1) << std::uniform_int_distribution<int>(0, J - 1)(rng);
    constrained.push_back(c);
    for (int k = 0; k < J; ++k) {
      t.mean_p[t.at(i, k)] = q(u(rng));
      t.mean_v[t.at(i, k)] = q(2.0f * u(rng));
      t.max_dev_p[t.at(i, k)] = u(rng) < 0.05f ? 0.0f : q(0.5f * u(rng));  // some zero thresholds
      t.max_dev_v[t.at(i, k)] = u(rng) < 0.05f ? 0.0f : q(1.0f * u(rng));
    }
  }
  t.tau_p = t.max_dev_p;
  t.tau_v = t.max_dev_v;
  t.sigma_p = quantised ? 0.5f : 0.05f + u(rng);
  t.sigma_v = quantised ? 0.25f : 0.05f + u(rng);
  RandomDb db;
  db.model = std::make_shared<const PaperModel<float>>(active, constrained, t);
  db.grid = grid;
  return db;
}

// A query near a random motion's means (so many joints are in threshold), sometimes far,
// sometimes with NaN, on the db's grid when quantised.
std::vector<float> random_query(std::mt19937& rng, const RandomDb& db, int kind) {
  const PaperModel<float>& m = *db.model;
  const PaperThresholds<float>& t = m.thresholds();
  const int J = m.joints();
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> q(std::size_t(2 * J));
  const int i = std::uniform_int_distribution<int>(0, m.motions() - 1)(rng);
  auto grid = [&](float x) { return db.grid > 0 ? std::round(x / db.grid) * db.grid : x; };
  for (int k = 0; k < J; ++k) {
    if (kind == 1) {  // far from every motion (means < 2, thresholds < 1)
      q[std::size_t(k)] = grid(10.0f + u(rng));
      q[std::size_t(J + k)] = grid(-10.0f - u(rng));
      continue;
    }
    q[std::size_t(k)] = grid(t.mean_p[t.at(i, k)] + 1.3f * (2 * u(rng) - 1) * t.tau_p[t.at(i, k)]);
    q[std::size_t(J + k)] = grid(t.mean_v[t.at(i, k)] + 1.3f * (2 * u(rng) - 1) * t.tau_v[t.at(i, k)]);
    if (kind == 3 && u(rng) < 0.3f) q[std::size_t(u(rng) < 0.5f ? k : J + k)] = std::numeric_limits<float>::quiet_NaN();
  }
  if (kind == 4)
    for (float& x : q) x = std::numeric_limits<float>::quiet_NaN();
  return q;
}

// Naive reference: every entry, joints of S from the stored g_mc, distances in double.
struct Naive {
  int best_n = 0, best_a = 1;
  double best_d = std::numeric_limits<double>::infinity();
};
bool entry_valid(const PaperModel<float>& m, const float* q, JointMask still, int index, double* d) {
  const Combination& c = m.table()[index];
  const auto& t = m.thresholds();
  const int J = m.joints();
  if (m.constrained(c.motion) & ~still) return false;
  double sp = 0, sv = 0;
  int n = 0;
  for (int k = 0; k < J; ++k) {
    if (!(c.g_mc & (JointMask(1) << k))) continue;
    const float ap = q[k] - t.mean_p[t.at(c.motion, k)], av = q[J + k] - t.mean_v[t.at(c.motion, k)];
    if (!(std::abs(ap) <= t.tau_p[t.at(c.motion, k)] && std::abs(av) <= t.tau_v[t.at(c.motion, k)])) return false;
    sp += double(ap) * ap;
    sv += double(av) * av;
    ++n;
  }
  *d = sp / n / t.sigma_p + sv / n / t.sigma_v;
  return true;
}

void check_optimal(const PaperModel<float>& m, const float* q, JointMask still, const SearchResult& r) {
  double dr = 0;
  if (r.index != 0) {
    REQUIRE(entry_valid(m, q, still, r.index, &dr));
    REQUIRE(r.distance == Approx(dr).epsilon(1e-4).margin(1e-6));
  }
  const auto& tab = m.table();
  for (int e = 1; e < tab.size(); ++e) {
    double d = 0;
    if (!entry_valid(m, q, still, e, &d)) continue;
    REQUIRE(r.index != 0);  // a valid entry exists: not DM
    const long n = popcount_u32(tab[e].g_mc), a = popcount_u32(tab.active(tab[e].motion));
    const long lhs = n * r.active, rhs = long(r.matched) * a;
    REQUIRE(lhs <= rhs);  // nothing explains more of its motion
    if (lhs == rhs) REQUIRE(d >= dr - 1e-4 * std::max(1.0, dr));
  }
}

}  // namespace

TEST_CASE("ExhaustiveSearch and MaskSearch agree on 100 000+ random queries", "[recognition][search][property]") {
  std::mt19937 rng(20170401u);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  long queries = 0, dm = 0, mc = 0, hc = 0, ties = 0, gate_failed = 0, naive_checked = 0;
  for (int db_i = 0; db_i < 520; ++db_i) {
    const RandomDb db = random_db(rng, db_i % 4 == 0 ? 12 : 7);
    ExhaustiveSearch<float> ex(db.model);
    MaskSearch<float> ms(db.model);
    const PaperModel<float>& m = *db.model;
    REQUIRE(m.table().size() == CombinationTable::expected_size(m.table().active_masks()));
    for (int qi = 0; qi < 200; ++qi) {
      const int kind = qi % 10 == 0 ? 1 : qi % 10 == 1 ? 3 : qi % 50 == 2 ? 4 : 0;
      const std::vector<float> q = random_query(rng, db, kind);
      JointMask still = kAllJoints;
      if (u(rng) < 0.3f) still = JointMask(rng());  // some constrained gates fail
      const SearchResult a = ex.run(q.data(), still);
      const SearchResult b = ms.run(q.data(), still);
      REQUIRE(a.index == b.index);
      REQUIRE(a.motion == b.motion);
      REQUIRE(a.g_mc == b.g_mc);
      REQUIRE(a.g_u == b.g_u);
      REQUIRE(a.distance == b.distance);  // bit-identical, not just close
      REQUIRE(a.d_p == b.d_p);
      REQUIRE(a.d_v == b.d_v);
      if (kind == 1 || kind == 4) REQUIRE(a.index == 0);
      if (a.index == 0) {
        REQUIRE(a.motion == -1);
        ++dm;
      } else {
        REQUIRE(m.table()[a.index].motion == a.motion);
        REQUIRE(m.table().index_of(a.motion, a.g_mc) == a.index);
        (a.g_u == 0 ? mc : hc)++;
      }
      for (int i = 0; i < m.motions(); ++i)
        if (m.constrained(i) & ~still) { ++gate_failed; break; }
      // exact ties between distinct motions (duplicated motions / quantised values)
      if (a.index != 0)
        for (int i = a.motion + 1; i < m.motions(); ++i)  // a later motion ties exactly: the lower index won
          if (m.table().active(i) == m.table().active(a.motion) && !(m.constrained(i) & ~still)) {
            double d = 0;
            const int e = m.table().index_of(i, a.g_mc);
            if (entry_valid(m, q.data(), still, e, &d) && std::abs(d - a.distance) < 1e-9) {
              REQUIRE(e > a.index);
              ++ties;
            }
          }
      if (qi % 20 == 0 && m.table().size() < 20000) {
        check_optimal(m, q.data(), still, a);
        ++naive_checked;
      }
      ++queries;
    }
  }
  INFO("queries " << queries << " DM " << dm << " MC " << mc << " HC " << hc << " exact-tie candidates " << ties
                  << " with a failed gate " << gate_failed << " naive-checked " << naive_checked);
  CHECK(queries >= 100000);
  CHECK(dm > 1000);
  CHECK(mc > 1000);
  CHECK(hc > 1000);
  CHECK(gate_failed > 1000);
  CHECK(naive_checked > 3000);
  CHECK(ties > 1000);
  WARN("search property: " << queries << " queries, DM " << dm << " MC " << mc << " HC " << hc << ", " << gate_failed
                           << " with a failed gate, " << ties << " exact ties won by the lower motion, " << naive_checked << " naive-checked");
}

TEST_CASE("Searches agree on databases with up to 20 active joints per motion", "[recognition][search][property]") {
  std::mt19937 rng(4242u);
  for (int db_i = 0; db_i < 3; ++db_i) {
    const RandomDb db = random_db(rng, 20, true);
    REQUIRE(db.model->max_active() >= 18);
    ExhaustiveSearch<float> ex(db.model);
    MaskSearch<float> ms(db.model);
    for (int qi = 0; qi < 12; ++qi) {
      const auto q = random_query(rng, db, qi % 6 == 5 ? 1 : 0);
      const SearchResult a = ex.run(q.data()), b = ms.run(q.data());
      REQUIRE(a.index == b.index);
      REQUIRE(a.distance == b.distance);
    }
  }
}

TEST_CASE("Search edge cases: everything out of threshold, gate, NaN, dimensions", "[recognition][search]") {
  // Two motions over 3 joints; motion 0 constrains joint 2.
  PaperThresholds<float> t;
  t.motions = 2;
  t.joints = 3;
  t.mean_p = {0.f, 0.f, 0.f, 1.f, 1.f, 1.f};
  t.mean_v = {0.f, 0.f, 0.f, 1.f, 1.f, 1.f};
  t.max_dev_p = t.tau_p = {0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f};
  t.max_dev_v = t.tau_v = t.tau_p;
  auto model = std::make_shared<const PaperModel<float>>(std::vector<JointMask>{0b011, 0b111}, std::vector<JointMask>{0b100, 0}, t);
  ExhaustiveSearch<float> ex(model);
  MaskSearch<float> ms(model);
  REQUIRE(model->table().size() == 1 + 3 + 7);
  Intention in;
  // Exactly motion 0 on both active joints: MC.
  std::vector<float> q = {0.f, 0.f, 5.f, 0.f, 0.f, 5.f};
  SearchResult r = ms.run(q.data(), kAllJoints, in);
  CHECK(r.index == model->table().index_of(0, 0b011));
  CHECK(in.mode == Mode::MC);
  CHECK(in.motion == 0);
  CHECK(r.distance == 0.0);
  // Gate fails (joint 2 not still): motion 0 is no candidate, motion 1 is far: DM.
  r = ex.run(q.data(), JointMask(0b011), in);
  CHECK(r.index == 0);
  CHECK(in.mode == Mode::DM);
  CHECK(in.user_parts == kAllBodyParts);
  // One joint of motion 0 off: HC with g_U = that joint.
  q = {0.f, 0.5f, 5.f, 0.f, 0.f, 5.f};
  r = ex.run(q.data(), kAllJoints, in);
  CHECK(r.index == model->table().index_of(0, 0b001));
  CHECK(in.mode == Mode::HC);
  CHECK(in.g_mc == 0b001);
  CHECK(in.g_u == 0b010);
  CHECK(in.user_parts == (1u << body_part_of(1)));
  CHECK(ms.run(q.data()).index == r.index);
  // Ratio beats distance: motion 1 explains 3/3 far from its mean, motion 0 only 1/2 exactly.
  q = {1.05f, 1.05f, 1.05f, 1.05f, 1.05f, 1.05f};
  CHECK(ex.run(q.data()).motion == 1);
  // NaN anywhere: that joint is never in threshold; all NaN: DM.
  q = {0.f, std::nanf(""), 5.f, 0.f, 0.f, 5.f};
  r = ex.run(q.data());
  CHECK(r.g_mc == 0b001);
  CHECK(ms.run(q.data()).index == r.index);
  std::vector<float> allnan(6, std::nanf(""));
  CHECK(ex.run(allnan.data()).index == 0);
  CHECK(ms.run(allnan.data()).index == 0);
  std::vector<float> inf(6, std::numeric_limits<float>::infinity());
  CHECK(ex.run(inf.data()).index == 0);
  // Dimension checks.
  CHECK_THROWS_AS(ex.run(q.data(), 5, kAllJoints), Error);
  CHECK_THROWS_AS(ms.run(q.data(), 7, kAllJoints), Error);
  CHECK_NOTHROW(ms.run(q.data(), 6, kAllJoints));
  // Model consistency.
  CHECK_THROWS_AS(PaperModel<float>(std::vector<JointMask>{0b011}, std::vector<JointMask>{0}, t), Error);
  CHECK_THROWS_AS(PaperModel<float>(std::vector<JointMask>{0b011, 0b1000}, std::vector<JointMask>{0, 0}, t), Error);
  auto bad = t;
  bad.tau_p[0] = std::nanf("");
  CHECK_THROWS_AS(PaperModel<float>(std::vector<JointMask>{1, 1}, std::vector<JointMask>{0, 0}, bad), Error);
  CHECK_THROWS_AS(ExhaustiveSearch<float>(nullptr), Error);
}

namespace {
// A random layout: each joint 0-3 dimensions in group 0 and in group 1 (at least one in all),
// some global dimensions and a third group, all interleaved in random order.
FeatureLayout random_layout(std::mt19937& rng, int J) {
  std::vector<std::pair<int, int>> slots;
  for (int k = 0; k < J; ++k) {
    int np = std::uniform_int_distribution<int>(0, 3)(rng), nv = std::uniform_int_distribution<int>(0, 3)(rng);
    if (np + nv == 0) np = 1;
    for (int m = 0; m < np; ++m) slots.push_back({k, 0});
    for (int m = 0; m < nv; ++m) slots.push_back({k, 1});
    if (rng() % 4 == 0) slots.push_back({k, 2});
  }
  for (int m = 0; m < 3; ++m) slots.push_back({-1, 3});
  std::shuffle(slots.begin(), slots.end(), rng);
  FeatureLayout l;
  l.dimension = static_cast<int>(slots.size());
  l.joint_count = J;
  for (auto [k, g] : slots) {
    l.joint.push_back(k);
    l.group.push_back(g);
  }
  return l;
}
}  // namespace

TEST_CASE("Generic feature layouts: thresholds from windows, searches agree, training windows in threshold", "[recognition][search][property]") {
  std::mt19937 rng(31337u);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  long queries = 0, non_dm = 0;
  for (int db_i = 0; db_i < 60; ++db_i) {
    const int J = std::uniform_int_distribution<int>(1, 16)(rng), I = std::uniform_int_distribution<int>(1, 8)(rng);
    const FeatureLayout layout = random_layout(rng, J);
    const int D = layout.dimension;
    std::vector<std::vector<std::vector<float>>> windows(static_cast<std::size_t>(I));
    std::vector<JointMask> active, constrained;
    for (int i = 0; i < I; ++i) {
      std::vector<float> centre(static_cast<std::size_t>(D));
      for (float& c : centre) c = 2.0f * g(rng);
      const int nw = std::uniform_int_distribution<int>(1, 30)(rng);
      for (int w = 0; w < nw; ++w) {
        std::vector<float> f(static_cast<std::size_t>(D));
        for (int d = 0; d < D; ++d) f[std::size_t(d)] = centre[std::size_t(d)] + 0.3f * g(rng);
        windows[std::size_t(i)].push_back(f);
      }
      JointMask a = 0;
      const int want = std::uniform_int_distribution<int>(1, std::min(J, 8))(rng);
      while (popcount_u32(a) < want) a |= JointMask(1) << std::uniform_int_distribution<int>(0, J - 1)(rng);
      active.push_back(a);
      constrained.push_back(u(rng) < 0.3f ? JointMask(1) << std::uniform_int_distribution<int>(0, J - 1)(rng) : 0);
    }
    const auto t = paper_thresholds<float>(layout, windows, 1.0, active);
    REQUIRE(t.dimension() == D);
    auto model = std::make_shared<const PaperModel<float>>(active, constrained, t);
    ExhaustiveSearch<float> ex(model);
    MaskSearch<float> ms(model);
    // Every training window is within its own motion's thresholds on every active joint.
    for (int i = 0; i < I; ++i)
      for (const auto& f : windows[std::size_t(i)]) {
        std::vector<float> ep(std::size_t(model->slots())), ev(ep.size());
        std::vector<std::uint32_t> in(static_cast<std::size_t>(I));
        model->prepare(f.data(), kAllJoints, ep.data(), ev.data(), in.data());
        REQUIRE(in[std::size_t(i)] == (std::uint32_t(1) << popcount_u32(active[std::size_t(i)])) - 1u);
      }
    for (int qi = 0; qi < 400; ++qi) {
      const auto& base = windows[std::size_t(rng() % I)];
      std::vector<float> q = base[rng() % base.size()];
      for (float& x : q) x += (qi % 3) * 0.2f * g(rng);
      if (qi % 17 == 0) q[rng() % q.size()] = std::nanf("");
      const JointMask still = u(rng) < 0.3f ? JointMask(rng()) : kAllJoints;
      const SearchResult a = ex.run(q.data(), D, still), b = ms.run(q.data(), D, still);
      REQUIRE(a.index == b.index);
      REQUIRE(a.distance == b.distance);
      non_dm += a.index != 0;
      ++queries;
    }
    CHECK_THROWS_AS(ms.run(windows[0][0].data(), D + 1, kAllJoints), Error);
  }
  CHECK(queries == 24000);
  CHECK(non_dm > 8000);
  // The paper layout through the generic path gives the paper's thresholds exactly.
  std::vector<std::vector<std::vector<float>>> w(3);
  for (auto& m : w)
    for (int n = 0; n < 10; ++n) {
      std::vector<float> f(10);
      for (float& x : f) x = g(rng);
      m.push_back(f);
    }
  const auto a = paper_thresholds<float>(w, 5), b = paper_thresholds<float>(paper_layout(5), w);
  CHECK(a.tau_p == b.tau_p);
  CHECK(a.tau_v == b.tau_v);
  CHECK(a.sigma_p == b.sigma_p);
  CHECK(a.sigma_v == b.sigma_v);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 5; ++k) {
      CHECK(a.mean_p[a.at(i, k)] == b.mean[std::size_t(i * 10 + k)]);
      CHECK(a.mean_v[a.at(i, k)] == b.mean[std::size_t(i * 10 + 5 + k)]);
    }
}

TEST_CASE("MaskSearch's portable pass (double) agrees with ExhaustiveSearch", "[recognition][search][property]") {
  // MaskSearch<float> takes the SSE2 pass on x86-64; MaskSearch<double> always takes the
  // portable one. The same random databases, in double.
  std::mt19937 rng(777u);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  long queries = 0, non_dm = 0;
  for (int db_i = 0; db_i < 60; ++db_i) {
    const RandomDb db = random_db(rng, 9);
    const PaperModel<float>& mf = *db.model;
    const PaperThresholds<float>& tf = mf.thresholds();
    PaperThresholds<double> td;
    td.motions = tf.motions;
    td.joints = tf.joints;
    auto widen = [](const std::vector<float>& v) { return std::vector<double>(v.begin(), v.end()); };
    td.mean_p = widen(tf.mean_p);
    td.mean_v = widen(tf.mean_v);
    td.max_dev_p = widen(tf.max_dev_p);
    td.max_dev_v = widen(tf.max_dev_v);
    td.tau_p = widen(tf.tau_p);
    td.tau_v = widen(tf.tau_v);
    td.sigma_p = tf.sigma_p;
    td.sigma_v = tf.sigma_v;
    std::vector<JointMask> constrained;
    for (int i = 0; i < mf.motions(); ++i) constrained.push_back(mf.constrained(i));
    auto md = std::make_shared<const PaperModel<double>>(mf.table().active_masks(), constrained, td);
    REQUIRE(md->scalar());
    ExhaustiveSearch<double> ex(md);
    MaskSearch<double> ms(md);
    for (int qi = 0; qi < 200; ++qi) {
      const int kind = qi % 10 == 0 ? 1 : qi % 10 == 1 ? 3 : 0;
      const std::vector<float> qf = random_query(rng, db, kind);
      const std::vector<double> q(qf.begin(), qf.end());
      const JointMask still = u(rng) < 0.3f ? JointMask(rng()) : kAllJoints;
      const SearchResult a = ex.run(q.data(), still), b = ms.run(q.data(), still);
      REQUIRE(a.index == b.index);
      REQUIRE(a.distance == b.distance);
      REQUIRE(a.d_p == b.d_p);
      REQUIRE(a.d_v == b.d_v);
      non_dm += a.index != 0;
      ++queries;
    }
  }
  CHECK(queries == 12000);
  CHECK(non_dm > 3000);
}
