// puppetry — the paper's per-motion, per-joint thresholds (Sect. 4.4: "equal to the maximum
// differences computed by the existing motion data"), separate for position and velocity.
#pragma once

#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/recognition/paper/features.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace puppetry {

/// The layout of PaperFeatures over `joints` joints: dimension k = position of joint k,
/// dimension joints + k = its velocity (groups 0 and 1).
inline FeatureLayout paper_layout(int joints) {
  FeatureLayout l;
  l.dimension = 2 * joints;
  l.joint_count = joints;
  for (int d = 0; d < 2 * joints; ++d) {
    l.joint.push_back(d % joints);
    l.group.push_back(d / joints);
  }
  return l;
}

/// The deviation of one joint's group of features from a mean, shared by the thresholds and the
/// searches so that both use identical arithmetic: a_m = q[dims[m]] − mean[m] over the n
/// dimensions; `*sq` = Σ a_m² (summed in order); returns |a_0| for one dimension (the paper's
/// scalar features), sqrt(Σ a_m²) for several (vector features), 0 for none.
template <class S>
inline S group_deviation(const S* q, const int* dims, const S* mean, int n, S* sq) {
  S acc = S(0);
  S first = S(0);
  for (int m = 0; m < n; ++m) {
    const S a = q[dims[m]] - mean[m];
    if (m == 0) first = a;
    acc += a * a;
  }
  *sq = acc;
  return n == 1 ? std::abs(first) : std::sqrt(acc);
}

/// Per motion i and joint k (row-major [i * joints + k]), from every training window w of motion
/// i's clips (features in the PaperFeatures layout: K positions, then K velocities):
///   mean_p[i,k] = mean_w p_w,k                          (the motion's feature, Eq. 1 over its windows)
///   max_dev_p[i,k] = max_w |p_w,k − mean_p[i,k]|         (the largest deviation of any window)
///   tau_p[i,k] = slack · max_dev_p[i,k]                  (the threshold; slack = 1 is the paper)
/// and the same for velocity (Eq. 2). The normalisers of the combined distance
/// d = d_p/σp + d_v/σv (DESIGN item 5) are pooled over all motions:
///   sigma_p = Σ_i Σ_w Σ_{k ∈ pool(i)} (p_w,k − mean_p[i,k])² / Σ_i W_i·|pool(i)|
/// i.e. the pooled within-motion variance of the position features (squared units, like d_p);
/// pool(i) = motion i's active joints when active masks are given, else every joint. A σ that is
/// not positive and finite (one window per motion, constant data) is replaced by 1.
///
/// Generic feature sets (paper_thresholds(layout, ...)): a joint's "position" is all its
/// dimensions of group 0 and its "velocity" all of group 1 (FeatureSet::group_of); |·| becomes
/// the Euclidean norm over those dimensions, mean_p / mean_v are left empty and the per-dimension
/// means are in `mean` ([i * layout.dimension + d]). Other groups and global dimensions are not
/// used by the paper's search.
template <class S = float>
struct PaperThresholds {
  using Scalar = S;
  int motions = 0;
  int joints = 0;
  double slack = 1.0;
  std::vector<S> mean_p, mean_v;        ///< [i * joints + k]
  std::vector<S> max_dev_p, max_dev_v;  ///< [i * joints + k], before slack
  std::vector<S> tau_p, tau_v;          ///< slack · max_dev
  S sigma_p = S(1), sigma_v = S(1);
  std::vector<int> windows;             ///< training windows per motion
  FeatureLayout layout;                 ///< empty (dimension 0): the PaperFeatures layout over `joints`
  std::vector<S> mean;                  ///< with a layout: [i * layout.dimension + d]; may be empty otherwise

  /// Query length: layout.dimension, or 2 · joints for the PaperFeatures layout.
  int dimension() const { return layout.dimension > 0 ? layout.dimension : 2 * joints; }

  std::size_t at(int motion, int joint) const { return static_cast<std::size_t>(motion) * static_cast<std::size_t>(joints) + static_cast<std::size_t>(joint); }

  /// Re-derives tau from max_dev with a new global slack factor (>= 0).
  void set_slack(double s) {
    if (!(s >= 0.0) || !std::isfinite(s)) throw Error("PaperThresholds: slack " + std::to_string(s) + " is not a finite non-negative factor");
    slack = s;
    for (std::size_t x = 0; x < tau_p.size(); ++x) {
      tau_p[x] = static_cast<S>(s * double(max_dev_p[x]));
      tau_v[x] = static_cast<S>(s * double(max_dev_v[x]));
    }
  }

  /// Throws puppetry::Error when the arrays do not match motions × joints or hold non-finite values.
  void validate() const {
    const std::size_t n = static_cast<std::size_t>(motions) * static_cast<std::size_t>(joints);
    if (motions < 1 || joints < 1 || joints > 32) throw Error("PaperThresholds: " + std::to_string(motions) + " motions × " + std::to_string(joints) + " joints");
    const bool generic = layout.dimension > 0;
    if (generic) {
      if (layout.joint_count != joints || static_cast<int>(layout.joint.size()) != layout.dimension ||
          static_cast<int>(layout.group.size()) != layout.dimension)
        throw Error("PaperThresholds: layout of " + std::to_string(layout.joint_count) + " joints / " + std::to_string(layout.dimension) +
                    " dimensions does not match " + std::to_string(joints) + " joints");
      if (mean.size() != static_cast<std::size_t>(motions) * static_cast<std::size_t>(layout.dimension))
        throw Error("PaperThresholds: " + std::to_string(mean.size()) + " means, expected motions × dimension");
      for (S m : mean)
        if (!std::isfinite(double(m))) throw Error("PaperThresholds: non-finite mean");
    }
    for (const std::vector<S>* v : {&mean_p, &mean_v, &max_dev_p, &max_dev_v, &tau_p, &tau_v}) {
      if (generic && (v == &mean_p || v == &mean_v)) continue;
      if (v->size() != n) throw Error("PaperThresholds: an array has " + std::to_string(v->size()) + " values, expected " + std::to_string(n));
      for (std::size_t x = 0; x < n; ++x)
        if (!std::isfinite(double((*v)[x])) || (v != &mean_p && v != &mean_v && (*v)[x] < S(0)))
          throw Error("PaperThresholds: bad value at motion " + std::to_string(x / joints) + " joint " + std::to_string(x % joints));
    }
    if (!(sigma_p > S(0)) || !(sigma_v > S(0)) || !std::isfinite(double(sigma_p)) || !std::isfinite(double(sigma_v)))
      throw Error("PaperThresholds: sigma_p / sigma_v must be positive and finite");
  }
};

/// Computes PaperThresholds for any feature layout from per-motion lists of per-window feature
/// vectors (`windows[i][w]` has layout.dimension values). Offline. `active` (optional, one mask
/// per motion) restricts the σ pooling to each motion's active joints. Throws puppetry::Error
/// naming the motion and window on a motion without windows, a vector of the wrong length or a
/// non-finite value.
template <class S>
PaperThresholds<S> paper_thresholds(const FeatureLayout& layout, const std::vector<std::vector<std::vector<S>>>& windows, double slack = 1.0,
                                    const std::vector<JointMask>& active = {}) {
  const int joints = layout.joint_count, D = layout.dimension;
  if (joints < 1 || joints > 32) throw Error("paper_thresholds: " + std::to_string(joints) + " joints (1..32)");
  if (D < 1 || static_cast<int>(layout.joint.size()) != D || static_cast<int>(layout.group.size()) != D)
    throw Error("paper_thresholds: inconsistent layout (" + std::to_string(D) + " dimensions)");
  if (windows.empty()) throw Error("paper_thresholds: no motions");
  if (!active.empty() && active.size() != windows.size())
    throw Error("paper_thresholds: " + std::to_string(active.size()) + " active masks for " + std::to_string(windows.size()) + " motions");
  // The dimensions of each (joint, group 0/1), ascending.
  std::vector<std::vector<int>> dims(2 * static_cast<std::size_t>(joints));
  for (int d = 0; d < D; ++d) {
    const int k = layout.joint[static_cast<std::size_t>(d)], g = layout.group[static_cast<std::size_t>(d)];
    if (k >= 0 && k < joints && (g == 0 || g == 1)) dims[static_cast<std::size_t>(2 * k + g)].push_back(d);
  }
  PaperThresholds<S> t;
  t.motions = static_cast<int>(windows.size());
  t.joints = joints;
  t.layout = layout;
  const std::size_t n = windows.size() * static_cast<std::size_t>(joints);
  t.max_dev_p.assign(n, S(0));
  t.max_dev_v.assign(n, S(0));
  t.mean.assign(windows.size() * static_cast<std::size_t>(D), S(0));
  double pool[2] = {0.0, 0.0}, pool_n = 0.0;
  std::vector<double> md(static_cast<std::size_t>(D));
  std::vector<S> gm;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const auto& ws = windows[i];
    if (ws.empty()) throw Error("paper_thresholds: motion " + std::to_string(i) + " has no training windows");
    for (std::size_t w = 0; w < ws.size(); ++w) {
      if (ws[w].size() != static_cast<std::size_t>(D))
        throw Error("paper_thresholds: motion " + std::to_string(i) + " window " + std::to_string(w) + " has " + std::to_string(ws[w].size()) +
                    " features, expected " + std::to_string(D));
      for (int d = 0; d < D; ++d)
        if (!std::isfinite(double(ws[w][static_cast<std::size_t>(d)])))
          throw Error("paper_thresholds: motion " + std::to_string(i) + " window " + std::to_string(w) + " feature " + std::to_string(d) +
                      " is not finite (joint " + std::to_string(layout.joint[static_cast<std::size_t>(d)]) + " untracked?)");
    }
    std::fill(md.begin(), md.end(), 0.0);
    for (const auto& f : ws)
      for (int d = 0; d < D; ++d) md[static_cast<std::size_t>(d)] += double(f[static_cast<std::size_t>(d)]);
    S* const mean_i = t.mean.data() + i * static_cast<std::size_t>(D);
    for (int d = 0; d < D; ++d) {
      md[static_cast<std::size_t>(d)] /= double(ws.size());
      mean_i[d] = static_cast<S>(md[static_cast<std::size_t>(d)]);
    }
    const JointMask pool_mask = active.empty() ? ~JointMask(0) : active[i];
    for (int k = 0; k < joints; ++k) {
      const bool pooled = (pool_mask & (JointMask(1) << k)) != 0;
      for (int g = 0; g < 2; ++g) {
        const std::vector<int>& dk = dims[static_cast<std::size_t>(2 * k + g)];
        gm.clear();
        for (int d : dk) gm.push_back(mean_i[d]);
        // Deviations in S arithmetic against the S-rounded means, exactly as a search compares a
        // query (group_deviation <= tau), so every training window lies within its motion's thresholds.
        S dev = S(0), sq = S(0);
        for (const auto& f : ws) {
          const S a = group_deviation(f.data(), dk.data(), gm.data(), static_cast<int>(dk.size()), &sq);
          if (a > dev) dev = a;
          if (pooled)
            for (int d : dk) {
              const double e = double(f[static_cast<std::size_t>(d)]) - md[static_cast<std::size_t>(d)];
              pool[g] += e * e;
            }
        }
        (g == 0 ? t.max_dev_p : t.max_dev_v)[t.at(static_cast<int>(i), k)] = dev;
      }
      if (pooled) pool_n += double(ws.size());
    }
    t.windows.push_back(static_cast<int>(ws.size()));
  }
  const double sp = pool_n > 0 ? pool[0] / pool_n : 0.0, sv = pool_n > 0 ? pool[1] / pool_n : 0.0;
  t.sigma_p = (sp > 0.0 && std::isfinite(sp) && S(sp) > S(0)) ? S(sp) : S(1);
  t.sigma_v = (sv > 0.0 && std::isfinite(sv) && S(sv) > S(0)) ? S(sv) : S(1);
  t.tau_p = t.max_dev_p;
  t.tau_v = t.max_dev_v;
  t.set_slack(slack);
  return t;
}

/// Computes PaperThresholds from per-motion lists of per-window PaperFeatures vectors
/// (`windows[i][w]` has 2·joints values): the paper's Sect. 4.4. Offline. `active` (optional,
/// one mask per motion) restricts the σ pooling to each motion's active joints. The result
/// holds mean_p / mean_v and an empty layout (the PaperFeatures layout).
template <class S>
PaperThresholds<S> paper_thresholds(const std::vector<std::vector<std::vector<S>>>& windows, int joints, double slack = 1.0,
                                    const std::vector<JointMask>& active = {}) {
  if (joints < 1 || joints > 32) throw Error("paper_thresholds: " + std::to_string(joints) + " joints (1..32)");
  PaperThresholds<S> t = paper_thresholds<S>(paper_layout(joints), windows, slack, active);
  t.mean_p.resize(static_cast<std::size_t>(t.motions) * static_cast<std::size_t>(joints));
  t.mean_v.resize(t.mean_p.size());
  for (int i = 0; i < t.motions; ++i)
    for (int k = 0; k < joints; ++k) {
      t.mean_p[t.at(i, k)] = t.mean[static_cast<std::size_t>(i) * static_cast<std::size_t>(2 * joints) + static_cast<std::size_t>(k)];
      t.mean_v[t.at(i, k)] = t.mean[static_cast<std::size_t>(i) * static_cast<std::size_t>(2 * joints) + static_cast<std::size_t>(joints + k)];
    }
  t.layout = FeatureLayout();
  t.mean.clear();
  return t;
}

}  // namespace puppetry
