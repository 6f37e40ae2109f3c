// Typed access to a signature's payload in tests: heat_of(s).quantiles for a Signature or a
// HeatSignature alike, so a test reads the same whether it holds the kind's payload or the
// type-erased signature. Each throws Error(kInvalidArgument) for a signature of another kind.
#pragma once

#include "kinds/fused_kind.h"
#include "signature/d2_distribution.h"
#include "signature/heat_kernel.h"
#include "signature/mlsd_features.h"
#include "signature/mrg_features.h"
#include "signature/signature.h"
#include "signature/topological_strings.h"

namespace topomatch::testing {

#define TOPOMATCH_TEST_PAYLOAD_OF(name, P)   \
  inline P& name(Signature& s) {             \
    return s.as<P>();                        \
  }                                          \
  inline const P& name(const Signature& s) { \
    return s.as<P>();                        \
  }                                          \
  inline P& name(P& p) {                     \
    return p;                                \
  }                                          \
  inline const P& name(const P& p) {         \
    return p;                                \
  }

TOPOMATCH_TEST_PAYLOAD_OF(bdla_of, BdlaSignature)
TOPOMATCH_TEST_PAYLOAD_OF(d2_of, D2Signature)
TOPOMATCH_TEST_PAYLOAD_OF(mlsd_of, MlsdSignature)
TOPOMATCH_TEST_PAYLOAD_OF(strings_of, StringsSignature)
TOPOMATCH_TEST_PAYLOAD_OF(mrg_of, MrgSignature)
TOPOMATCH_TEST_PAYLOAD_OF(heat_of, HeatSignature)
TOPOMATCH_TEST_PAYLOAD_OF(fused_of, FusedSignature)

#undef TOPOMATCH_TEST_PAYLOAD_OF

}  // namespace topomatch::testing
