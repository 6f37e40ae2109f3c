// libFuzzer target: the OBJ reader from memory, then repair.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  topomatch_fuzz::load(data, size, TM_FORMAT_OBJ);
  return 0;
}
