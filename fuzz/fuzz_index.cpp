// libFuzzer target: index deserialisation (see topomatch_fuzz::index_target).
#include "fuzz_targets.h"

// The reference signature queries are made with is described once here, not in the first
// input's time (see fuzz_pipeline.cpp).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  topomatch_fuzz::reference();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  topomatch_fuzz::index_target(data, size);
  return 0;
}
