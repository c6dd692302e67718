// puppetry-bench — synthetic recognition databases for the search benchmarks (paper Sect. 6.2.1,
// Fig. 8: "different numbers of joints ... all possible combinations ... pre-computed").
// Synthetic on purpose: the cost of a search depends on the table's shape (motions, active joints
// per motion), not on what the features mean; real features would only change how many joints
// fall inside their thresholds, which the query generator below controls directly.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace puppetry_bench {

/// The shape of a table: per motion, its active joints (indices into `joints` recogniser joints)
/// and its constrained joints. Size = sum_i (2^|active(i)| - 1) + 1 (DESIGN.md item 4).
struct TableShape {
  std::string name;
  int joints = 15;                            ///< recogniser joints J (15 tracker / 31 CMU)
  std::vector<std::vector<int>> active;       ///< per motion, active joint indices
  std::vector<std::vector<int>> constrained;  ///< per motion, constrained joint indices

  int motions() const { return static_cast<int>(active.size()); }
  long long size() const {
    long long n = 1;
    for (const auto& a : active) n += (1LL << a.size()) - 1;
    return n;
  }
};

/// Per motion and joint: mean features and thresholds; pooled normalisers.
struct SyntheticDb {
  TableShape shape;
  std::vector<std::vector<double>> p_mean, v_mean, p_thres, v_thres;  // [motion][joint]
  double sigma_p = 1.0, sigma_v = 1.0;
};

/// One query: the performer's window features and which joints are static.
struct SyntheticQuery {
  std::vector<double> p, v;         // [joint]
  std::vector<bool> is_static;      // [joint]: constrained-joint gate input
};

/// The paper's configuration (Sect. 6.1, Table 1, Fig. 7; as MotionLabels::paper()): 9 motions on
/// the 15 tracker joints; idle, walk x3, run x3 with 5 active joints (head, elbows, hands) and the
/// feet constrained; jump low/high with 7 (those + knees), nothing constrained -> 472 entries.
inline TableShape paper_shape() {
  // TrackerJoint order (tracker_frame.hpp): 0 head 1 neck 2 lsh 3 rsh 4 lel 5 rel 6 lha 7 rha
  // 8 torso 9 lhip 10 rhip 11 lknee 12 rknee 13 lfoot 14 rfoot.
  TableShape s;
  s.name = "paper";
  s.joints = 15;
  const std::vector<int> upper = {0, 4, 5, 6, 7};
  const std::vector<int> jump = {0, 4, 5, 6, 7, 11, 12};
  for (int i = 0; i < 7; ++i) {
    s.active.push_back(upper);
    s.constrained.push_back({13, 14});
  }
  for (int i = 0; i < 2; ++i) {
    s.active.push_back(jump);
    s.constrained.push_back({});
  }
  return s;
}

/// `motions` motions with `mu` active joints each over `joints` recogniser joints (the active sets
/// rotate through the joints so motions differ). Size motions*2^mu - (motions-1).
inline TableShape uniform_shape(int motions, int mu, int joints) {
  TableShape s;
  s.name = std::to_string(motions) + "x" + std::to_string(mu) + "/" + std::to_string(joints);
  s.joints = joints;
  for (int i = 0; i < motions; ++i) {
    std::vector<int> a;
    for (int k = 0; k < mu; ++k) a.push_back((i + k) % joints);
    std::sort(a.begin(), a.end());  // the powerset ranks subsets over ascending joints
    s.active.push_back(a);
    s.constrained.push_back(i % 2 == 0 ? std::vector<int>{} : std::vector<int>{(i + mu) % joints});
  }
  return s;
}

/// Random means in [0.1, 1] m and [0, 2] m/s, thresholds 5-20 % of the range (values rounded to
/// float, so the float library searches and the double baseline see the same numbers).
inline SyntheticDb make_db(const TableShape& shape, std::uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> up(0.1, 1.0), uv(0.0, 2.0), ut(0.05, 0.2);
  SyntheticDb db;
  db.shape = shape;
  const int I = shape.motions(), J = shape.joints;
  db.p_mean.assign(I, std::vector<double>(J));
  db.v_mean = db.p_thres = db.v_thres = db.p_mean;
  for (int i = 0; i < I; ++i)
    for (int j = 0; j < J; ++j) {
      db.p_mean[i][j] = static_cast<float>(up(rng));
      db.v_mean[i][j] = static_cast<float>(uv(rng));
      db.p_thres[i][j] = static_cast<float>(ut(rng) * 0.9);
      db.v_thres[i][j] = static_cast<float>(ut(rng) * 2.0);
    }
  db.sigma_p = 0.05;
  db.sigma_v = 0.2;
  return db;
}

/// Queries near a random motion: each active joint lands inside its thresholds with probability
/// ~0.6 (so the best entry has a proper subset and the whole table is in play), constrained joints
/// are static with probability 0.8.
inline std::vector<SyntheticQuery> make_queries(const SyntheticDb& db, int count, std::uint32_t seed = 7) {
  std::mt19937 rng(seed);
  const int I = db.shape.motions(), J = db.shape.joints;
  std::uniform_int_distribution<int> pick(0, I - 1);
  std::uniform_real_distribution<double> u(-1.6, 1.6), u01(0.0, 1.0);
  std::vector<SyntheticQuery> qs(static_cast<std::size_t>(count));
  for (auto& q : qs) {
    const int i = pick(rng);
    q.p.resize(J);
    q.v.resize(J);
    q.is_static.assign(J, false);
    for (int j = 0; j < J; ++j) {
      q.p[j] = static_cast<float>(db.p_mean[i][j] + u(rng) * db.p_thres[i][j]);
      q.v[j] = static_cast<float>(db.v_mean[i][j] + u(rng) * db.v_thres[i][j]);
      q.is_static[j] = u01(rng) < 0.8;
    }
  }
  return qs;
}

}  // namespace puppetry_bench
