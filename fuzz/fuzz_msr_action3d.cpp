// libFuzzer target for the msr_action3d parser; see targets.hpp for what is checked.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  puppetry_fuzz::run_msr_action3d(data, size);
  return 0;
}
