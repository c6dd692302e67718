// libFuzzer target for the live stream's line parser (adapters/stream); see targets.hpp.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  puppetry_fuzz::run_stream(data, size);
  return 0;
}
