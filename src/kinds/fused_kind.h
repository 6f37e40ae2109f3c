// The fused kind's payload: three signatures of one mesh, of the BDLA, strings and heat kinds, each
// handled by its own kind's entry (the heat part is an empty HeatSignature in files of format
// version 1), compared as kinds/signature_distance.h's FusedDistanceOptions says.
#pragma once

#include "signature/bdla_features.h"
#include "signature/heat_kernel.h"
#include "signature/signature.h"
#include "signature/topological_strings.h"

namespace topomatch {

struct FusedSignature {
  static constexpr SignatureKind kKind = SignatureKind::kFused;
  Signature bdla{BdlaSignature{}};
  Signature strings{StringsSignature{}};
  Signature heat{HeatSignature{}};

  const BdlaSignature& bdla_part() const { return bdla.as<BdlaSignature>(); }
  const StringsSignature& strings_part() const { return strings.as<StringsSignature>(); }
  const HeatSignature& heat_part() const { return heat.as<HeatSignature>(); }
};

}  // namespace topomatch
