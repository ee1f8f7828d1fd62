// libFuzzer entry point; BUBBLES_FUZZ_TARGET picks the target (tests/fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>
#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  bubbles::fuzz::BUBBLES_FUZZ_TARGET(data, size);
  return 0;
}
