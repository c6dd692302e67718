// libFuzzer target for the clip_index parser; see targets.hpp for what is checked.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  puppetry_fuzz::run_clip_index(data, size);
  return 0;
}
