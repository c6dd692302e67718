// puppetry-bench — the straightforward baseline: Algorithm 1 (paper Sect. 4.3-4.4, Eq. 3-5)
// implemented as plainly as the paper describes it. The powerset of each motion's active joints
// is stored as lists of joint indices (std::vector<std::vector<int>>: g_MC and g_U per entry,
// entry 0 the empty set), and every query walks the whole table: first it computes the position
// and velocity distances of every entry into the arrays P and V (Eq. 3-4, "the resulted distances
// are stored in the corresponding arrays"), then it walks the table again, re-checking each
// entry's joints against the thresholds (Eq. 5) and keeping the best valid entry.
//
// Selection rule (the reading of DESIGN.md item 5, the same contract ExhaustiveSearch and
// MaskSearch hold): an entry (i, S) is valid when motion i's constrained joints are static and
// every joint of S is within its position and velocity thresholds; among valid entries prefer the
// largest |S| / |active(i)|, then the smallest d = d_p / sigma_p + d_v / sigma_v; ties keep the
// lower index. No valid entry: index 0 (DM).
//
// Lives in the benchmark tree only: it is the yardstick of issue 6, not library code.
#pragma once

#include "synthetic_db.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace puppetry_bench {

struct BaselineCombination {
  int motion = -1;
  std::vector<int> g_mc;  // joints the clip explains (S)
  std::vector<int> g_u;   // joints the performer drives (active(i) \ S)
};

struct BaselineTable {
  std::vector<BaselineCombination> combinations;
  std::vector<std::vector<int>> active;       // [motion] joint list
  std::vector<std::vector<int>> constrained;  // [motion] joint list
};

/// The powerset algorithm (the paper's [47]): per motion, every non-empty subset of its active
/// joints, in bitmask order (subset k holds active[i][b] for every set bit b of k); entry 0 is the
/// one shared empty set.
inline BaselineTable baseline_table(const TableShape& shape) {
  BaselineTable t;
  t.active = shape.active;
  t.constrained = shape.constrained;
  t.combinations.push_back(BaselineCombination{});
  for (int i = 0; i < shape.motions(); ++i) {
    const std::vector<int>& a = shape.active[static_cast<std::size_t>(i)];
    const long long n = 1LL << a.size();
    for (long long k = 1; k < n; ++k) {
      BaselineCombination c;
      c.motion = i;
      for (std::size_t b = 0; b < a.size(); ++b) {
        if (k & (1LL << b)) c.g_mc.push_back(a[b]);
        else c.g_u.push_back(a[b]);
      }
      t.combinations.push_back(c);
    }
  }
  return t;
}

class BaselineSearch {
 public:
  BaselineSearch(const SyntheticDb& db, const BaselineTable& table) : db_(db), table_(table) {
    P_.resize(table.combinations.size());
    V_.resize(table.combinations.size());
  }

  /// Index of the best combination for the query (0 = DM).
  int search(const std::vector<double>& p, const std::vector<double>& v, const std::vector<bool>& is_static) {
    const std::vector<BaselineCombination>& combinations = table_.combinations;
    // Eq. 3-4 for every combination: distances into P and V.
    for (std::size_t index = 1; index < combinations.size(); ++index) {
      const BaselineCombination& c = combinations[index];
      double dp = 0.0, dv = 0.0;
      for (int j : c.g_mc) {
        const double ep = p[j] - db_.p_mean[c.motion][j];
        const double ev = v[j] - db_.v_mean[c.motion][j];
        dp += ep * ep;
        dv += ev * ev;
      }
      const double M = static_cast<double>(c.g_mc.size());
      P_[index] = dp / M;
      V_[index] = dv / M;
    }
    // Algorithm 1: keep the valid entry that explains most of its motion, then the closest.
    int best = 0;
    double best_fraction = -1.0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t index = 1; index < combinations.size(); ++index) {
      const BaselineCombination& c = combinations[index];
      bool valid = true;
      for (int j : table_.constrained[c.motion])
        if (!is_static[j]) valid = false;
      for (int j : c.g_mc) {
        if (std::abs(p[j] - db_.p_mean[c.motion][j]) > db_.p_thres[c.motion][j]) valid = false;
        if (std::abs(v[j] - db_.v_mean[c.motion][j]) > db_.v_thres[c.motion][j]) valid = false;
      }
      if (!valid) continue;
      const double fraction = static_cast<double>(c.g_mc.size()) / static_cast<double>(table_.active[c.motion].size());
      const double distance = P_[index] / db_.sigma_p + V_[index] / db_.sigma_v;
      if (fraction > best_fraction || (fraction == best_fraction && distance < best_distance)) {
        best = static_cast<int>(index);
        best_fraction = fraction;
        best_distance = distance;
      }
    }
    return best;
  }

 private:
  const SyntheticDb& db_;
  const BaselineTable& table_;
  std::vector<double> P_, V_;  // reused across queries (the allocation is not what is measured)
};

}  // namespace puppetry_bench
