// libFuzzer entry point of softik::fuzz::expression_target (tests/fuzz/fuzz_targets.hpp).
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (const char* failure = softik::fuzz::expression_target(data, size)) {
    std::fprintf(stderr, "softik fuzz: expression: %s\n", failure);
    std::abort();
  }
  return 0;
}
