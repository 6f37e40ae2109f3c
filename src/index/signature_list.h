// The index's own copy of the signatures of a kind it keeps whole (IndexStorage::kSignatures in
// kinds/kind_table.h: a metric kind whose payload is no fixed-length vector and no weighted feature
// set, such as TreeSha's trees). Each entry is the Signature itself, a value, rounded to what its
// saved form holds (the kind's quantize: a no-op on every signature the library makes or loads), so
// an index that went through a file answers the same. The distance is the kind's own
// (KindEntry::distance, with the index's options), bit for bit what signature_distance returns.
//
// There is no lower bound: the vantage-point tree's triangle-inequality pruning is what spares
// distances, so the kind needs only to be a metric.
#pragma once

#include "kinds/signature_distance.h"
#include "match/emd.h"
#include "signature/signature.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

struct KindEntry;

// Whether the index keeps signatures of `kind` in a SignatureList (its entry says kSignatures).
bool signature_list_kind(SignatureKind kind);

class SignatureList {
 public:
  // kind must satisfy signature_list_kind (Error(kInvalidArgument) otherwise); the options are the
  // index's, checked by the index.
  SignatureList(SignatureKind kind, const DistanceOptions& options);

  SignatureKind kind() const { return kind_; }

  // Appends the signature (a copy, or the caller's moved in) rounded to its saved form. Throws
  // Error(kInvalidArgument) for another kind or a signature its kind's saved form refuses (e.g. a
  // malformed tree), so every entry can be saved; the list is unchanged on any failure.
  uint32_t add(Signature signature);
  // Moves entry `slot` of a staged list of the same kind (add_batch's staging, checked by its add)
  // to the end of this one; that entry of `staged` is left empty. Allocates before it changes
  // anything, so the list is unchanged if it throws.
  uint32_t add_staged(SignatureList& staged, uint32_t slot);

  size_t size() const { return signatures_.size(); }
  const Signature& signature(uint32_t slot) const { return signatures_[slot]; }
  // The bytes of the entry's saved form (serialized_signature_size), and their sum over the entries.
  uint32_t saved_bytes(uint32_t slot) const { return saved_bytes_[slot]; }
  size_t total_saved_bytes() const { return total_saved_bytes_; }

  // The kind's distance from `query` to entry `slot`, and between two entries (solver: the calling
  // thread's reusable EMD buffers, for kinds whose distance solves EMDs). Throws what the kind's
  // distance throws (e.g. TreeSha trees of different time counts).
  double distance(const Signature& query, uint32_t slot, EmdSolver& solver) const;
  double distance(uint32_t a, uint32_t b, EmdSolver& solver) const;

  // Drops the slots from `count` on.
  void truncate(size_t count);
  // The slots listed in `keep`, in that order (slot i of the result is keep[i]).
  SignatureList compacted(const std::vector<uint32_t>& keep) const;
  void reserve(size_t entries);

  // Memory beside the entries themselves (which memory() counts as total_saved_bytes(), what they
  // hold near enough): the arrays that hold them.
  size_t bookkeeping_bytes() const {
    return signatures_.capacity() * sizeof(Signature) + saved_bytes_.capacity() * sizeof(uint32_t);
  }

 private:
  SignatureKind kind_;
  const KindEntry* entry_;
  DistanceOptions options_;
  std::vector<Signature> signatures_;
  std::vector<uint32_t> saved_bytes_;  // per slot
  size_t total_saved_bytes_ = 0;
};

}  // namespace topomatch
