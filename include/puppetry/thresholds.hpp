// puppetry — the paper's per-motion, per-joint thresholds (Sect. 4.4: "equal to the maximum
// differences computed by the existing motion data"), separate for position and velocity.
#pragma once

#include <puppetry/skeleton.hpp>
#include <puppetry/tracker_frame.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace puppetry {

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
    for (const std::vector<S>* v : {&mean_p, &mean_v, &max_dev_p, &max_dev_v, &tau_p, &tau_v}) {
      if (v->size() != n) throw Error("PaperThresholds: an array has " + std::to_string(v->size()) + " values, expected " + std::to_string(n));
      for (std::size_t x = 0; x < n; ++x)
        if (!std::isfinite(double((*v)[x])) || (v != &mean_p && v != &mean_v && (*v)[x] < S(0)))
          throw Error("PaperThresholds: bad value at motion " + std::to_string(x / joints) + " joint " + std::to_string(x % joints));
    }
    if (!(sigma_p > S(0)) || !(sigma_v > S(0)) || !std::isfinite(double(sigma_p)) || !std::isfinite(double(sigma_v)))
      throw Error("PaperThresholds: sigma_p / sigma_v must be positive and finite");
  }
};

/// Computes PaperThresholds from per-motion lists of per-window PaperFeatures vectors
/// (`windows[i][w]` has 2·joints values). Offline. `active` (optional, one mask per motion)
/// restricts the σ pooling to each motion's active joints. Throws puppetry::Error naming the
/// motion and window on a motion without windows, a vector of the wrong length or a non-finite value.
template <class S>
PaperThresholds<S> paper_thresholds(const std::vector<std::vector<std::vector<S>>>& windows, int joints, double slack = 1.0,
                                    const std::vector<JointMask>& active = {}) {
  if (joints < 1 || joints > 32) throw Error("paper_thresholds: " + std::to_string(joints) + " joints (1..32)");
  if (windows.empty()) throw Error("paper_thresholds: no motions");
  if (!active.empty() && active.size() != windows.size())
    throw Error("paper_thresholds: " + std::to_string(active.size()) + " active masks for " + std::to_string(windows.size()) + " motions");
  PaperThresholds<S> t;
  t.motions = static_cast<int>(windows.size());
  t.joints = joints;
  const std::size_t n = windows.size() * static_cast<std::size_t>(joints);
  t.mean_p.assign(n, S(0));
  t.mean_v.assign(n, S(0));
  t.max_dev_p.assign(n, S(0));
  t.max_dev_v.assign(n, S(0));
  double pool_p = 0.0, pool_v = 0.0, pool_n = 0.0;
  const std::size_t dim = 2 * static_cast<std::size_t>(joints);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const auto& ws = windows[i];
    if (ws.empty()) throw Error("paper_thresholds: motion " + std::to_string(i) + " has no training windows");
    for (std::size_t w = 0; w < ws.size(); ++w) {
      if (ws[w].size() != dim)
        throw Error("paper_thresholds: motion " + std::to_string(i) + " window " + std::to_string(w) + " has " + std::to_string(ws[w].size()) +
                    " features, expected " + std::to_string(dim) + " (2 × " + std::to_string(joints) + " joints)");
      for (std::size_t d = 0; d < dim; ++d)
        if (!std::isfinite(double(ws[w][d])))
          throw Error("paper_thresholds: motion " + std::to_string(i) + " window " + std::to_string(w) + " feature " + std::to_string(d) +
                      " is not finite (joint " + std::to_string(d % joints) + " untracked?)");
    }
    const JointMask pool = active.empty() ? ~JointMask(0) : active[i];
    for (int k = 0; k < joints; ++k) {
      double mp = 0.0, mv = 0.0;
      for (const auto& f : ws) {
        mp += double(f[static_cast<std::size_t>(k)]);
        mv += double(f[static_cast<std::size_t>(joints + k)]);
      }
      mp /= double(ws.size());
      mv /= double(ws.size());
      // Deviations in S arithmetic against the S-rounded mean, exactly as a search compares a
      // query (|q - mean| <= tau), so every training window lies within its motion's thresholds.
      const S msp = static_cast<S>(mp), msv = static_cast<S>(mv);
      S dp = S(0), dv = S(0);
      for (const auto& f : ws) {
        const S ap = std::abs(f[static_cast<std::size_t>(k)] - msp), av = std::abs(f[static_cast<std::size_t>(joints + k)] - msv);
        if (ap > dp) dp = ap;
        if (av > dv) dv = av;
        if (pool & (JointMask(1) << k)) {
          const double ep = double(f[static_cast<std::size_t>(k)]) - mp, ev = double(f[static_cast<std::size_t>(joints + k)]) - mv;
          pool_p += ep * ep;
          pool_v += ev * ev;
        }
      }
      if (pool & (JointMask(1) << k)) pool_n += double(ws.size());
      const std::size_t x = t.at(static_cast<int>(i), k);
      t.mean_p[x] = msp;
      t.mean_v[x] = msv;
      t.max_dev_p[x] = dp;
      t.max_dev_v[x] = dv;
    }
    t.windows.push_back(static_cast<int>(ws.size()));
  }
  const double sp = pool_n > 0 ? pool_p / pool_n : 0.0, sv = pool_n > 0 ? pool_v / pool_n : 0.0;
  t.sigma_p = (sp > 0.0 && std::isfinite(sp) && S(sp) > S(0)) ? S(sp) : S(1);
  t.sigma_v = (sv > 0.0 && std::isfinite(sv) && S(sv) > S(0)) ? S(sv) : S(1);
  t.tau_p = t.max_dev_p;
  t.tau_v = t.max_dev_v;
  t.set_slack(slack);
  return t;
}

}  // namespace puppetry
