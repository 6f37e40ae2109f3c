#include "kinds/signature_io.h"

#include "core/byte_io.h"
#include "core/error.h"
#include "kinds/kind_table.h"

#include <string>

namespace topomatch {

void quantize_signature(Signature& s) {
  kind_entry(s.kind()).quantize(s);
}

std::string serialize_signature(const Signature& s) {
  return kind_entry(s.kind()).save(s);
}

size_t serialized_signature_size(const Signature& s) {
  return kind_entry(s.kind()).saved_size(s);
}

Signature deserialize_signature(const uint8_t* data, size_t size) {
  if (!data && size) fail(ErrorCode::kInvalidArgument, "signature data is NULL");
  ByteReader r(data, size, "signature");
  SavedHeader header;
  const uint32_t kind = read_signature_header(r, kSignatureFormatVersion, &header);
  const KindEntry* entry = find_kind(static_cast<SignatureKind>(kind));
  if (!entry) fail(ErrorCode::kVersionMismatch, "unknown signature kind " + std::to_string(kind));
  // Each kind names the format versions it was ever written in (version 2 changed the fused kind
  // only, version 3 the heat kind and the fused kind's heat part); a kind claiming another was not
  // written by this library and would not re-serialise to itself.
  if (!(entry->versions_read & (1u << header.version)))
    fail(ErrorCode::kMalformed, "signature byte 4: format version " + std::to_string(header.version) +
                                    " is not one of the " + entry->label + " kind's (kind " + std::to_string(kind) +
                                    ")");
  return entry->load(r, data, header);
}

}  // namespace topomatch
