// Statuses, versions and what this build has: tm_status_string, tm_version, tm_capabilities and
// tm_signature_kind_get_info.
#include "c_api/api.h"

#include "index/index_io.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"

using namespace topomatch::capi;

// report_exception turns an Error's ErrorCode into the tm_status of the same value.
static_assert(TM_ERROR_INVALID_ARGUMENT == static_cast<int>(tp::ErrorCode::kInvalidArgument), "status");
static_assert(TM_ERROR_OUT_OF_MEMORY == static_cast<int>(tp::ErrorCode::kOutOfMemory), "status");
static_assert(TM_ERROR_IO == static_cast<int>(tp::ErrorCode::kIo), "status");
static_assert(TM_ERROR_UNKNOWN_FORMAT == static_cast<int>(tp::ErrorCode::kUnknownFormat), "status");
static_assert(TM_ERROR_MALFORMED == static_cast<int>(tp::ErrorCode::kMalformed), "status");
static_assert(TM_ERROR_TRUNCATED == static_cast<int>(tp::ErrorCode::kTruncated), "status");
static_assert(TM_ERROR_OUT_OF_RANGE == static_cast<int>(tp::ErrorCode::kOutOfRange), "status");
static_assert(TM_ERROR_NON_FINITE == static_cast<int>(tp::ErrorCode::kNonFinite), "status");
static_assert(TM_ERROR_EMPTY_MESH == static_cast<int>(tp::ErrorCode::kEmptyMesh), "status");
static_assert(TM_ERROR_LIMIT_EXCEEDED == static_cast<int>(tp::ErrorCode::kLimitExceeded), "status");
static_assert(TM_ERROR_INVALID_MESH == static_cast<int>(tp::ErrorCode::kInvalidMesh), "status");
static_assert(TM_ERROR_BUFFER_TOO_SMALL == static_cast<int>(tp::ErrorCode::kBufferTooSmall), "status");
static_assert(TM_ERROR_CANCELLED == static_cast<int>(tp::ErrorCode::kCancelled), "status");
static_assert(TM_ERROR_VERSION_MISMATCH == static_cast<int>(tp::ErrorCode::kVersionMismatch), "status");
static_assert(TM_ERROR_CORRUPT_DATA == static_cast<int>(tp::ErrorCode::kCorruptData), "status");
static_assert(TM_ERROR_INTERNAL == static_cast<int>(tp::ErrorCode::kInternal), "status");

namespace {

// A mask of the kinds of kinds/kind_table.h for which `has` holds (every kind when it is null).
uint64_t kind_mask(bool (*has)(const tp::KindEntry&)) {
  size_t n = 0;
  const tp::KindEntry* const* kinds = tp::kind_entries(&n);
  uint64_t m = 0;
  for (size_t i = 0; i < n; ++i)
    if (!has || has(*kinds[i])) m |= uint64_t{1} << static_cast<uint32_t>(kinds[i]->kind);
  return m;
}

}  // namespace

extern "C" {

const char* tm_status_string(tm_status status) noexcept {
  switch (status) {
    case TM_OK:
      return "TM_OK";
    case TM_ERROR_INVALID_ARGUMENT:
      return "TM_ERROR_INVALID_ARGUMENT";
    case TM_ERROR_OUT_OF_MEMORY:
      return "TM_ERROR_OUT_OF_MEMORY";
    case TM_ERROR_IO:
      return "TM_ERROR_IO";
    case TM_ERROR_UNKNOWN_FORMAT:
      return "TM_ERROR_UNKNOWN_FORMAT";
    case TM_ERROR_MALFORMED:
      return "TM_ERROR_MALFORMED";
    case TM_ERROR_TRUNCATED:
      return "TM_ERROR_TRUNCATED";
    case TM_ERROR_OUT_OF_RANGE:
      return "TM_ERROR_OUT_OF_RANGE";
    case TM_ERROR_NON_FINITE:
      return "TM_ERROR_NON_FINITE";
    case TM_ERROR_EMPTY_MESH:
      return "TM_ERROR_EMPTY_MESH";
    case TM_ERROR_LIMIT_EXCEEDED:
      return "TM_ERROR_LIMIT_EXCEEDED";
    case TM_ERROR_INVALID_MESH:
      return "TM_ERROR_INVALID_MESH";
    case TM_ERROR_BUFFER_TOO_SMALL:
      return "TM_ERROR_BUFFER_TOO_SMALL";
    case TM_ERROR_CANCELLED:
      return "TM_ERROR_CANCELLED";
    case TM_ERROR_VERSION_MISMATCH:
      return "TM_ERROR_VERSION_MISMATCH";
    case TM_ERROR_CORRUPT_DATA:
      return "TM_ERROR_CORRUPT_DATA";
    case TM_ERROR_INTERNAL:
      return "TM_ERROR_INTERNAL";
    default:
      return "TM_UNKNOWN";
  }
}

uint32_t tm_version(void) noexcept {
  return TOPOMATCH_VERSION;
}

const char* tm_version_string(void) noexcept {
#define TM_STR2(x) #x
#define TM_STR(x) TM_STR2(x)
  return TM_STR(TOPOMATCH_VERSION_MAJOR) "." TM_STR(TOPOMATCH_VERSION_MINOR) "." TM_STR(TOPOMATCH_VERSION_PATCH);
#undef TM_STR
#undef TM_STR2
}

tm_status tm_capabilities(tm_capabilities_info* out) noexcept {
  TM_API_BEGIN(nullptr)
  TM_REQUIRE(nullptr, out, "tm_capabilities: out is NULL");
  TM_REQUIRE(nullptr, caller_end<tm_capabilities_info>(out->struct_size) != 0,
             "tm_capabilities_info.struct_size is below the first release's (set it to sizeof)");
  tm_capabilities_info c;
  std::memset(&c, 0, sizeof c);
  c.struct_size = sizeof c;
  c.version = TOPOMATCH_VERSION;
  c.signature_kinds = kind_mask(nullptr);
  c.metric_kinds = kind_mask([](const tp::KindEntry& k) { return k.metric; });
  c.indexable_kinds = kind_mask([](const tp::KindEntry& k) { return k.index != tp::IndexStorage::kNone; });
  c.signature_format_version = tp::kSignatureFormatVersion;
  c.index_format_version = tp::kIndexFormatVersion;
#ifdef TOPOMATCH_HAVE_FLANN
  c.with_flann = 1;
#endif
#ifdef TOPOMATCH_HAVE_ASSIMP
  c.with_assimp = 1;
#endif
  c.options_types = link_type_mask();
  write_result(out, c);
  return TM_OK;
  TM_API_END(nullptr)
}

tm_status tm_signature_kind_get_info(tm_signature_kind kind, tm_signature_kind_info* out) noexcept {
  TM_API_BEGIN(nullptr)
  TM_REQUIRE(nullptr, out, "tm_signature_kind_get_info: out is NULL");
  TM_REQUIRE(nullptr, caller_end<tm_signature_kind_info>(out->struct_size) != 0,
             "tm_signature_kind_info.struct_size is below the first release's (set it to sizeof)");
  const tp::KindEntry* k = kind >= 0 ? tp::find_kind(static_cast<tp::SignatureKind>(kind)) : nullptr;
  TM_REQUIRE(nullptr, k, "unknown tm_signature_kind (see tm_capabilities)");
  tm_signature_kind_info i;
  std::memset(&i, 0, sizeof i);
  i.struct_size = sizeof i;
  i.kind = static_cast<tm_signature_kind>(k->kind);
  i.name = k->name;
  i.is_metric = k->metric;
  i.indexable = k->index != tp::IndexStorage::kNone;
  i.has_features = k->features;
  i.has_correspondence = k->correspondence;
  i.format_version = k->format_version;
  i.format_versions_read = k->versions_read;
  write_result(out, i);
  return TM_OK;
  TM_API_END(nullptr)
}

}  // extern "C"
