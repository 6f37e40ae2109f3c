#include "kinds/kind_table.h"

#include "core/error.h"
#include "kinds/signature_io.h"

#include <string>

namespace topomatch {

// Each kind's entry, defined in its own file.
extern const KindEntry kBdlaKind;     // kinds/bdla_kind.cpp
extern const KindEntry kD2Kind;       // kinds/d2_kind.cpp
extern const KindEntry kMlsdKind;     // kinds/mlsd_kind.cpp
extern const KindEntry kStringsKind;  // kinds/strings_kind.cpp
extern const KindEntry kMrgKind;      // kinds/mrg_kind.cpp
extern const KindEntry kFusedKind;    // kinds/fused_kind.cpp
extern const KindEntry kHeatKind;     // kinds/heat_kind.cpp
extern const KindEntry kTreeShaKind;  // kinds/treesha_kind.cpp

namespace {

const KindEntry* const kKinds[] = {&kBdlaKind, &kD2Kind,    &kMlsdKind, &kStringsKind,
                                   &kMrgKind,  &kFusedKind, &kHeatKind, &kTreeShaKind};

}  // namespace

const KindEntry* const* kind_entries(size_t* count) {
  *count = sizeof kKinds / sizeof kKinds[0];
  return kKinds;
}

const KindEntry* find_kind(SignatureKind kind) {
  for (const KindEntry* k : kKinds)
    if (k->kind == kind) return k;
  return nullptr;
}

const KindEntry* find_kind(const std::string& name) {
  for (const KindEntry* k : kKinds)
    if (name == k->name) return k;
  return nullptr;
}

const KindEntry& kind_entry(SignatureKind kind) {
  const KindEntry* k = find_kind(kind);
  if (!k) fail(ErrorCode::kInvalidArgument, "unknown signature kind " + std::to_string(static_cast<uint32_t>(kind)));
  return *k;
}

void DescribeContext::stage(double fraction, const char* name) const {
  if (options.progress && !options.progress(fraction, name))
    fail(ErrorCode::kCancelled, std::string("describe: cancelled by the progress callback before '") + name + "'");
}

std::function<void()> DescribeContext::within(double begin, double end, const char* name) const {
  if (!options.progress) return nullptr;
  auto calls = std::make_shared<uint64_t>(0);
  const DescribeOptions* o = &options;
  return [o, begin, end, name, calls] {
    const double f = begin + (end - begin) * (1.0 - 1.0 / static_cast<double>(++*calls + 1));
    if (!o->progress(f, name))
      fail(ErrorCode::kCancelled, std::string("describe: cancelled by the progress callback during '") + name + "'");
  };
}

}  // namespace topomatch
