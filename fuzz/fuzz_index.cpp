// libFuzzer target: index deserialisation (see topomatch_fuzz::index_target).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  topomatch_fuzz::index_target(data, size);
  return 0;
}
