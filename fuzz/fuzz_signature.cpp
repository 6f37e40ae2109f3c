// libFuzzer target: signature deserialisation (see topomatch_fuzz::signature).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  topomatch_fuzz::signature(data, size);
  return 0;
}
