#include "signature/signature.h"

#include "core/error.h"
#include "signature/bdla_features.h"

#include <string>

namespace topomatch {

Signature::Signature() : kind_(SignatureKind::kBdla), payload_(BdlaSignature{}) {}

void Signature::wrong_kind(SignatureKind wanted) const {
  fail(ErrorCode::kInvalidArgument, "a signature of kind " + std::to_string(static_cast<uint32_t>(kind_)) +
                                        " where one of kind " + std::to_string(static_cast<uint32_t>(wanted)) +
                                        " is needed");
}

}  // namespace topomatch
