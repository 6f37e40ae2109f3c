// libFuzzer target: load, repair, describe, match (see topomatch_fuzz::pipeline).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  topomatch_fuzz::pipeline(data, size);
  return 0;
}
