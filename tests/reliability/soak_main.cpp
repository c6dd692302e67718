// puppetry-soak: the full soak (issue 7). Usage: puppetry-soak [--minutes N] (default 60).
// Exit status 1 when any frame lacked a valid pose, a value was non-finite, or resident memory
// grew by more than 2 MB after the first simulated minute.
#include "soak.hpp"

#include <cstdlib>
#include <cstring>

int main(int argc, char** argv) {
  double minutes = 60.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--minutes") && i + 1 < argc) minutes = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: %s [--minutes N]\n", argv[0]);
      return 2;
    }
  }
  try {
    const reliability::Rig rig = reliability::make_rig();
    std::printf("soak: %s clips, %zu performer clips, %.0f minutes at 30 Hz\n", rig.real ? "real CMU" : "synthetic",
                rig.performer.size(), minutes);
    const reliability::SoakResult r = reliability::soak(rig, minutes, true);
    reliability::print(r);
    const bool ok = r.non_finite == 0 && r.poses == r.updates && r.rss_end_kb - r.rss_start_kb < 2048;
    std::printf("soak: %s\n", ok ? "PASS" : "FAIL");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry-soak: %s\n", e.what());
    return 1;
  }
}
