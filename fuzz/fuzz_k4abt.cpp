// libFuzzer target for the k4abt parser; see targets.hpp for what is checked.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  puppetry_fuzz::run_k4abt(data, size);
  return 0;
}
