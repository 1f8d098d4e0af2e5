// libFuzzer entry point of softik::fuzz::png_target (tests/fuzz/fuzz_targets.hpp).
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (const char* failure = softik::fuzz::png_target(data, size)) {
    std::fprintf(stderr, "softik fuzz: png: %s\n", failure);
    std::abort();
  }
  return 0;
}
