// Soak (issue 7): a long simulated session through one Controller — real CMU clips (synthetic
// without the data folder) played by the PerformerSimulator with noise, timestamp jitter and
// random joint dropouts, a different clip every 20 s (in place and travelling alternately), and
// every 60 s one 3 s tracker fault from the fault list (faults.hpp) in turn. Measures every
// frame's result (finite, valid pose) and the process's resident memory (VmRSS / VmHWM from
// /proc/self/status) after the first simulated minute and at the end.
#pragma once

#include "faults.hpp"
#include "rig.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

namespace reliability {

/// VmRSS and VmHWM of this process in kB (0 when /proc is unavailable).
inline void memory_kb(long& rss, long& hwm) {
  rss = hwm = 0;
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmRSS:", 0) == 0) rss = std::stol(line.substr(6));
    if (line.rfind("VmHWM:", 0) == 0) hwm = std::stol(line.substr(6));
  }
}

struct SoakResult {
  long frames = 0;            ///< tracker frames produced by the stream
  long updates = 0;           ///< Controller::update calls (= frames)
  long poses = 0;             ///< updates that returned a finite, valid pose with finite joints
  long non_finite = 0;        ///< updates with any non-finite / invalid value
  long faults = 0;            ///< fault spans injected
  long rss_start_kb = 0, hwm_start_kb = 0;  ///< after the first simulated minute
  long rss_end_kb = 0, hwm_end_kb = 0;
  double wall_s = 0.0;
  double simulated_s = 0.0;
  double max_update_us = 0.0;
};

inline SoakResult soak(const Rig& rig, double minutes, bool progress = false) {
  using clock = std::chrono::steady_clock;
  SoakResult r;
  const auto t0 = clock::now();
  auto ctl = rig.controller();
  const double rate = 30.0, segment = 20.0, total = minutes * 60.0;
  const Fault cycle[] = {Fault::kDropFrames, Fault::kRepeatTime,      Fault::kBackwardsTime, Fault::kNaN,
                         Fault::kInf,        Fault::kOrigin,          Fault::kZeroConfidence, Fault::kLimbLost,
                         Fault::kPerformerLeaves, Fault::kSecondPerson, Fault::kJump};
  const int nfaults = sizeof cycle / sizeof cycle[0];
  double offset = 0.0;
  bool measured_start = false;
  TrackerFrame f;
  for (long seg = 0; offset < total - 1e-9; ++seg) {
    SimulatorOptions o;
    o.rate = rate;
    o.duration = std::min(segment, total - offset) - 0.5 / rate;
    o.loop = true;
    o.in_place = seg % 2 == 0;
    o.noise = 0.006;
    o.jitter = 0.004;
    o.dropout_rate = 0.05;
    o.dropout_duration = 0.3;
    o.seed = static_cast<std::uint64_t>(seg + 1);
    PerformerSimulator sim(rig.performer[static_cast<std::size_t>(seg) % rig.performer.size()], o);
    std::vector<FaultSpan> spans;
    if (seg % 3 == 1) {  // one fault a minute, in turn
      FaultSpan s;
      s.fault = cycle[(seg / 3) % nfaults];
      s.begin = 8.0;
      s.end = 11.0;
      s.joints = right_arm() | left_leg();
      spans.push_back(s);
      ++r.faults;
    }
    FaultInjector<PerformerSimulator> in(sim, spans);
    double last = -1.0;
    while (in.next(f)) {
      const double t = in.true_time();
      const double dt = last < 0 ? 1.0 / rate : std::max(0.0, t - last);
      last = t;
      f.time += offset;
      const auto u0 = clock::now();
      const CharacterState& st = ctl->update(f, dt);
      const double us = std::chrono::duration<double, std::micro>(clock::now() - u0).count();
      if (us > r.max_update_us) r.max_update_us = us;
      ++r.frames;
      ++r.updates;
      bool ok = st.pose.valid() && st.root_position.allFinite() && std::isfinite(st.root_yaw) &&
                static_cast<int>(st.positions.size()) == rig.character.size();
      for (const auto& p : st.positions) ok = ok && p.allFinite();
      if (ok) ++r.poses;
      else ++r.non_finite;
    }
    offset += segment;
    if (!measured_start && offset >= 60.0 - 1e-9) {
      memory_kb(r.rss_start_kb, r.hwm_start_kb);
      measured_start = true;
    }
    if (progress && seg % 9 == 8)
      std::fprintf(stderr, "\rsoak: %.0f of %.0f simulated minutes", offset / 60.0, minutes);
  }
  if (!measured_start) memory_kb(r.rss_start_kb, r.hwm_start_kb);
  memory_kb(r.rss_end_kb, r.hwm_end_kb);
  r.simulated_s = std::min(offset, total);
  r.wall_s = std::chrono::duration<double>(clock::now() - t0).count();
  if (progress) std::fprintf(stderr, "\r%60s\r", "");
  return r;
}

inline void print(const SoakResult& r, std::FILE* out = stdout) {
  std::fprintf(out,
               "soak: %.1f simulated min, %ld frames, %ld updates, %ld valid poses, %ld non-finite, %ld faults injected\n"
               "soak: VmRSS %ld kB -> %ld kB (growth %+ld kB), VmHWM %ld kB -> %ld kB\n"
               "soak: wall %.1f s (%.1f us per frame, slowest update %.0f us)\n",
               r.simulated_s / 60.0, r.frames, r.updates, r.poses, r.non_finite, r.faults, r.rss_start_kb, r.rss_end_kb,
               r.rss_end_kb - r.rss_start_kb, r.hwm_start_kb, r.hwm_end_kb, r.wall_s,
               r.frames ? 1e6 * r.wall_s / r.frames : 0.0, r.max_update_us);
}

}  // namespace reliability
