// libFuzzer target for the mediapipe parser; see targets.hpp for what is checked.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  puppetry_fuzz::run_mediapipe(data, size);
  return 0;
}
