// libFuzzer target: load, repair, describe, match (see topomatch_fuzz::pipeline).
#include "fuzz_targets.h"

// The reference signatures (a described biped, BDLA and heat) are made once here, before the
// first input: made lazily, they were charged to the first input's time, about 10 s under the
// sanitizers on this 2-core machine, which a -timeout=10 run reported as a hang.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  topomatch_fuzz::reference();
  topomatch_fuzz::reference_heat();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  topomatch_fuzz::pipeline(data, size);
  return 0;
}
