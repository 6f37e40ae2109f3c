// Describe options of one kind with the library's defaults otherwise, for C ABI tests that need a
// particular kind (the default kind, heat, has no features or correspondence).
#pragma once

#include "topomatch.h"

namespace topomatch::testing {

inline const tm_describe_options* describe_kind(tm_signature_kind kind) {
  static thread_local tm_describe_options o;
  tm_describe_options_init(&o, sizeof o);
  o.kind = kind;
  return &o;
}

inline const tm_describe_options* bdla_describe() {
  return describe_kind(TM_SIGNATURE_BDLA);
}

}  // namespace topomatch::testing
