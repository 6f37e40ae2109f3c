// The signature kinds as data: one entry per kind with what the rest of the library needs to know
// about it (its names, whether its distance is a metric, whether it has a correspondence or
// features, its saved-form versions, how the index stores it). The C ABI's capability queries,
// the command line's --method names, messages and the index read this table instead of switching
// on kinds; a new kind adds its entry here.
#pragma once

#include "signature/signature.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace topomatch {

// How SignatureIndex keeps a kind's signatures (index/signature_index.h).
enum class IndexStorage : uint8_t {
  kNone = 0,      // not indexable: the distance is not a metric
  kFeatures = 1,  // weighted feature sets under the EMD (index/signature_store.h)
  kVectors = 2,   // fixed-length values (index/vector_store.h)
};

struct KindEntry {
  SignatureKind kind;
  const char* name;         // --method and tm_signature_kind_info name: "heat", "bdla", ...
  const char* label;        // in messages: "heat", "BDLA", ...
  bool metric;              // the distance is a metric (the triangle inequality holds)
  bool features;            // the signature lists features (points, rings, strings, nodes)
  bool correspondence;      // signature_match gives a flow between the features
  uint16_t format_version;  // the saved form written with the default options (signature_io.h)
  uint32_t versions_read;   // bit v set: saved forms of format version v load
  IndexStorage index;       // kNone: the index refuses the kind
};

// The library's default kind: of the kinds the index can hold exactly, the one with the best
// held-out figures (docs/HELD_OUT.md; the fused kind scores higher there but is not a metric).
constexpr SignatureKind kDefaultSignatureKind = SignatureKind::kHeat;

// Every kind, in the order of their numbers.
const KindEntry* kind_entries(size_t* count);
// The entry of a kind, or of a --method name; nullptr when there is none.
const KindEntry* find_kind(SignatureKind kind);
const KindEntry* find_kind(const std::string& name);

}  // namespace topomatch
