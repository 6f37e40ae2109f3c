#include "index/signature_list.h"

#include "core/error.h"
#include "kinds/kind_table.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>

namespace topomatch {
namespace {

// Room for one more element, grown geometrically, so that the push_back after it cannot throw.
template <class V>
void grow(V& v) {
  if (v.size() == v.capacity()) v.reserve(std::max<size_t>(16, 2 * v.capacity()));
}

}  // namespace

bool signature_list_kind(SignatureKind kind) {
  const KindEntry* k = find_kind(kind);
  return k && k->index == IndexStorage::kSignatures;
}

SignatureList::SignatureList(SignatureKind kind, const DistanceOptions& options)
    : kind_(kind), entry_(find_kind(kind)), options_(options) {
  if (!signature_list_kind(kind))
    fail(ErrorCode::kInvalidArgument, std::string("index: no signature list for ") + signature_kind_name(kind));
}

uint32_t SignatureList::add(Signature signature) {
  if (signature.kind() != kind_)
    fail(ErrorCode::kInvalidArgument, std::string("index holds ") + signature_kind_name(kind_) +
                                          " signatures; this one is " + signature_kind_name(signature.kind()));
  if (size() >= 0xFFFFFFF0u) fail(ErrorCode::kLimitExceeded, "index: too many entries");
  entry_->quantize(signature);
  const size_t bytes = entry_->saved_size(signature);  // throws for a signature the saved form refuses
  if (bytes > UINT32_MAX) fail(ErrorCode::kLimitExceeded, "index: a signature's saved form exceeds 4 GiB");
  grow(signatures_);
  grow(saved_bytes_);
  signatures_.push_back(std::move(signature));
  saved_bytes_.push_back(static_cast<uint32_t>(bytes));
  total_saved_bytes_ += bytes;
  return static_cast<uint32_t>(signatures_.size() - 1);
}

uint32_t SignatureList::add_staged(SignatureList& staged, uint32_t slot) {
  if (staged.kind_ != kind_) fail(ErrorCode::kInternal, "index: staged signatures of another kind");
  if (size() >= 0xFFFFFFF0u) fail(ErrorCode::kLimitExceeded, "index: too many entries");
  grow(signatures_);
  grow(saved_bytes_);
  signatures_.push_back(std::move(staged.signatures_[slot]));
  saved_bytes_.push_back(staged.saved_bytes_[slot]);
  total_saved_bytes_ += staged.saved_bytes_[slot];
  return static_cast<uint32_t>(signatures_.size() - 1);
}

double SignatureList::distance(const Signature& query, uint32_t slot, EmdSolver& solver) const {
  return entry_->distance(query, signatures_[slot], options_, &solver);
}

double SignatureList::distance(uint32_t a, uint32_t b, EmdSolver& solver) const {
  return entry_->distance(signatures_[a], signatures_[b], options_, &solver);
}

void SignatureList::truncate(size_t count) {
  if (count >= size()) return;
  for (size_t s = count; s < size(); ++s) total_saved_bytes_ -= saved_bytes_[s];
  signatures_.erase(signatures_.begin() + static_cast<std::ptrdiff_t>(count), signatures_.end());
  saved_bytes_.resize(count);
}

void SignatureList::reserve(size_t entries) {
  signatures_.reserve(entries);
  saved_bytes_.reserve(entries);
}

SignatureList SignatureList::compacted(const std::vector<uint32_t>& keep) const {
  SignatureList out(kind_, options_);
  out.reserve(keep.size());
  for (uint32_t slot : keep) {
    out.signatures_.push_back(signatures_[slot]);
    out.saved_bytes_.push_back(saved_bytes_[slot]);
    out.total_saved_bytes_ += saved_bytes_[slot];
  }
  return out;
}

}  // namespace topomatch
