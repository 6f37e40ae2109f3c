#include "match/kind_table.h"

#include "signature/signature_io.h"

namespace topomatch {
namespace {

constexpr uint32_t kV1 = 1u << 1, kV2 = 1u << 2, kV3 = 1u << 3;

// Saved forms: every kind is written as version 1 unless named (signature_io.h): the fused kind's
// heat part came in version 2 and its spectrum in 3, the heat kind's spectrum in 3.
constexpr KindEntry kKinds[] = {
    {SignatureKind::kBdla, "bdla", "BDLA", true, true, true, 1, kV1, IndexStorage::kFeatures},
    {SignatureKind::kD2, "d2", "D2", true, false, false, 1, kV1, IndexStorage::kVectors},
    {SignatureKind::kMlsd, "mlsd", "MLSD", false, true, true, 1, kV1, IndexStorage::kNone},
    {SignatureKind::kStrings, "strings", "strings", false, true, true, 1, kV1, IndexStorage::kNone},
    {SignatureKind::kReeb, "mrg", "MRG", false, true, true, 1, kV1, IndexStorage::kNone},
    {SignatureKind::kFused, "fused", "fused", false, true, true, 3, kV1 | kV2 | kV3, IndexStorage::kNone},
    {SignatureKind::kHeat, "heat", "heat", true, false, false, 3, kV1 | kV3, IndexStorage::kVectors},
};
static_assert(kSignatureFormatVersion == 3, "a new signature format version: update the kinds' versions");

}  // namespace

const KindEntry* kind_entries(size_t* count) {
  *count = sizeof kKinds / sizeof kKinds[0];
  return kKinds;
}

const KindEntry* find_kind(SignatureKind kind) {
  for (const KindEntry& k : kKinds)
    if (k.kind == kind) return &k;
  return nullptr;
}

const KindEntry* find_kind(const std::string& name) {
  for (const KindEntry& k : kKinds)
    if (name == k.name) return &k;
  return nullptr;
}

}  // namespace topomatch
