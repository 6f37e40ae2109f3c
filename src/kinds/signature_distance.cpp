#include "kinds/signature_distance.h"

#include "core/error.h"
#include "kinds/kind_table.h"

#include <string>

namespace topomatch {
namespace {

std::string with_article(SignatureKind kind) {
  return std::string(kind == SignatureKind::kMlsd || kind == SignatureKind::kReeb ? "an " : "a ") +
         signature_kind_name(kind);
}

const KindEntry& same_kind(const Signature& a, const Signature& b) {
  if (a.kind() != b.kind())
    fail(ErrorCode::kInvalidArgument, std::string("cannot compare ") + with_article(a.kind()) + " signature with " +
                                          with_article(b.kind()) + " signature");
  return kind_entry(a.kind());
}

}  // namespace

const char* signature_kind_name(SignatureKind kind) {
  const KindEntry* k = find_kind(kind);
  return k ? k->label : "unknown";
}

void check_distance_options(const DistanceOptions& options) {
  size_t n = 0;
  const KindEntry* const* kinds = kind_entries(&n);
  for (size_t i = 0; i < n; ++i)
    if (kinds[i]->check_distance_options) kinds[i]->check_distance_options(options);
}

double signature_distance(const Signature& a, const Signature& b, const DistanceOptions& options, EmdSolver* solver) {
  return same_kind(a, b).distance(a, b, options, solver);
}

SignatureMatch signature_match(const Signature& a, const Signature& b, const DistanceOptions& options) {
  const KindEntry& kind = same_kind(a, b);
  if (!kind.match)
    fail(ErrorCode::kInvalidArgument, with_article(a.kind()) + " signature has no correspondence to match (only a distance)");
  return kind.match(a, b, options);
}

}  // namespace topomatch
