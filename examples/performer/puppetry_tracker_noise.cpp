// puppetry-tracker-noise — the tracker model's noise floor (issue 12 item 2; tracker_model.hpp):
// per TrackerJoint and axis, the standard deviation, lag-1 autocorrelation and spectrum of the
// residual on the shared Kinect recordings' still stretches (UTKinect standing frames, MSR
// Action3D still frames; 15 joints at 30 Hz after each person's tilt correction, the
// recogniser's input), each run of >= 1 s with its mean removed: the torso's absolute position
// (body sway + the tracker's common error), every other joint relative to the torso; plus the share of untracked
// joint frames (dropouts) and the resampler's gaps. Prints a table and the C++ initialiser of
// TrackerModel's defaults.
//   puppetry-tracker-noise [--mimicry MIMICRY.tsv] [--min-run FRAMES]
#include <adapters/performer/mimicry_examples.hpp>

#include <puppetry/input/performer_space.hpp>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace puppetry;

namespace {
std::string data_dir() {
  if (const char* e = std::getenv("PUPPETRY_DATA"); e && *e) return e;
  return PUPPETRY_KINECT_EVAL_DEFAULT_DATA;
}
struct Acc {
  double ss[3] = {0, 0, 0}, lag1[3] = {0, 0, 0};
  long n = 0, n1 = 0;
  double band[3][4] = {};  // per axis: power 0-1, 1-3, 3-6, 6-15 Hz
};
}  // namespace

int main(int argc, char** argv) {
  try {
    std::string mim = data_dir() + "/kinect/MIMICRY.tsv";
    int min_run = 30;
    for (int a = 1; a < argc; ++a) {
      const std::string o = argv[a];
      if (o == "--mimicry" && a + 1 < argc) mim = argv[++a];
      else if (o == "--min-run" && a + 1 < argc) min_run = std::atoi(argv[++a]);
      else {
        std::fprintf(stderr, "usage: puppetry-tracker-noise [--mimicry MIMICRY.tsv] [--min-run FRAMES]\n");
        return 2;
      }
    }
    const auto set = performer::load_mimicry(mim);
    CalibrationOptions co;
    co.proportions = false;
    const auto cal = performer::calibrate_persons(set, nullptr, co);
    std::map<std::string, std::array<Acc, kTrackerJointCount>> acc;  // per dataset format
    std::map<std::string, std::array<long, 2>> tracked;              // untracked joint frames, joint frames
    std::map<std::string, std::array<long, 2>> gaps;                 // resets, frames
    long runs = 0;
    for (const auto& r : set.recordings) {
      auto it = cal.find(r.person);
      PerformerCalibration c = it != cal.end() ? it->second.calibration : PerformerCalibration{};
      PreparedFrames p = r.frames;
      for (auto& f : p.frames) c.apply(f);
      auto& t = tracked[r.format];
      auto& g = gaps[r.format];
      for (std::size_t k = 0; k < p.size(); ++k) {
        g[0] += p.reset[k] && k > 0;
        ++g[1];
        for (int j = 0; j < kTrackerJointCount; ++j) { t[0] += !p.frames[k].tracked(j); ++t[1]; }
      }
      // still runs: UTKinect's standing (no row), MSR's still frames (one action per file)
      const auto& sel = r.format == "utkinect" ? r.standing : r.still;
      std::size_t k = 0;
      while (k < p.size()) {
        if (!sel[k]) { ++k; continue; }
        std::size_t e = k;
        while (e < p.size() && sel[e] && (e == k || !p.reset[e])) ++e;
        const int n = static_cast<int>(e - k);
        bool all = true;
        for (std::size_t q = k; q < e && all; ++q)
          for (int j = 0; j < kTrackerJointCount; ++j) all = all && p.frames[q].tracked(j);
        if (n >= min_run && all) {
          ++runs;
          auto& A = acc[r.format];
          for (int j = 0; j < kTrackerJointCount; ++j) {
            // the torso absolute (the body's sway and the tracker's common error), every other
            // joint relative to the torso (what the limb's shape sees)
            auto at = [&](std::size_t q) -> Eigen::Vector3d {
              const auto& f = p.frames[q];
              return j == kTorso ? f.position[j] : Eigen::Vector3d(f.position[j] - f.position[kTorso]);
            };
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (std::size_t q = k; q < e; ++q) mean += at(q);
            mean /= n;
            std::vector<Eigen::Vector3d> res(static_cast<std::size_t>(n));
            for (int q = 0; q < n; ++q) res[static_cast<std::size_t>(q)] = at(k + static_cast<std::size_t>(q)) - mean;
            Acc& a = A[static_cast<std::size_t>(j)];
            for (int q = 0; q < n; ++q) {
              for (int x = 0; x < 3; ++x) a.ss[x] += res[static_cast<std::size_t>(q)][x] * res[static_cast<std::size_t>(q)][x];
              if (q > 0)
                for (int x = 0; x < 3; ++x) a.lag1[x] += res[static_cast<std::size_t>(q)][x] * res[static_cast<std::size_t>(q - 1)][x];
            }
            a.n += n;
            a.n1 += n - 1;
            // periodogram (direct DFT; runs are short)
            for (int f = 1; f <= n / 2; ++f) {
              const double hz = f * set.rate / n;
              const int b = hz < 1 ? 0 : hz < 3 ? 1 : hz < 6 ? 2 : 3;
              for (int x = 0; x < 3; ++x) {
                std::complex<double> s = 0;
                for (int q = 0; q < n; ++q) s += res[static_cast<std::size_t>(q)][x] * std::polar(1.0, -2 * M_PI * f * q / n);
                a.band[x][b] += std::norm(s) / n;
              }
            }
          }
        }
        k = e;
      }
    }
    std::printf("puppetry-tracker-noise: %ld still runs of >= %d frames (%s), residual about each run's mean (torso absolute, every other joint relative to the torso), after tilt correction\n",
                runs, min_run, mim.c_str());
    for (const auto& [fmt, t] : tracked)
      std::printf("  %-12s untracked joint frames %.3f %%, resampler gaps %ld in %ld frames\n", fmt.c_str(), 100.0 * t[0] / std::max(1L, t[1]),
                  gaps[fmt][0], gaps[fmt][1]);
    std::array<Acc, kTrackerJointCount> all{};
    for (const auto& [fmt, A] : acc) {
      std::printf("\n%s\n%-15s %18s %18s  %s\n", fmt.c_str(), "joint", "sd x y z (mm)", "lag-1 r x y z", "power share 0-1 / 1-3 / 3-6 / 6-15 Hz (x+y+z)");
      for (int j = 0; j < kTrackerJointCount; ++j) {
        const Acc& a = A[static_cast<std::size_t>(j)];
        Acc& s = all[static_cast<std::size_t>(j)];
        for (int x = 0; x < 3; ++x) {
          s.ss[x] += a.ss[x];
          s.lag1[x] += a.lag1[x];
          for (int b = 0; b < 4; ++b) s.band[x][b] += a.band[x][b];
        }
        s.n += a.n;
        s.n1 += a.n1;
        double tot = 0, bs[4] = {0, 0, 0, 0};
        for (int x = 0; x < 3; ++x)
          for (int b = 0; b < 4; ++b) { bs[b] += a.band[x][b]; tot += a.band[x][b]; }
        std::printf("%-15s %5.1f %5.1f %5.1f   %5.2f %5.2f %5.2f   %4.0f %4.0f %4.0f %4.0f %%\n", tracker_joint_name(j),
                    1e3 * std::sqrt(a.ss[0] / a.n), 1e3 * std::sqrt(a.ss[1] / a.n), 1e3 * std::sqrt(a.ss[2] / a.n),
                    a.lag1[0] / a.ss[0], a.lag1[1] / a.ss[1], a.lag1[2] / a.ss[2], 100 * bs[0] / tot, 100 * bs[1] / tot,
                    100 * bs[2] / tot, 100 * bs[3] / tot);
      }
    }
    std::printf("\nTrackerModel defaults (both datasets): sd {x, y, z} mm, then lag-1 r\n  sd = {");
    for (int j = 0; j < kTrackerJointCount; ++j) {
      const Acc& a = all[static_cast<std::size_t>(j)];
      std::printf("{%.0f, %.0f, %.0f}%s", 1e3 * std::sqrt(a.ss[0] / a.n), 1e3 * std::sqrt(a.ss[1] / a.n), 1e3 * std::sqrt(a.ss[2] / a.n),
                  j + 1 < kTrackerJointCount ? ", " : "};\n  r = {");
    }
    for (int j = 0; j < kTrackerJointCount; ++j) {
      const Acc& a = all[static_cast<std::size_t>(j)];
      std::printf("{%.2f, %.2f, %.2f}%s", a.lag1[0] / a.ss[0], a.lag1[1] / a.ss[1], a.lag1[2] / a.ss[2], j + 1 < kTrackerJointCount ? ", " : "};\n");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry-tracker-noise: %s\n", e.what());
    return 1;
  }
}
