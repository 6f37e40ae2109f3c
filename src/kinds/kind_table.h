// The signature kinds as plug-ins: one table entry per kind, each defined in the kind's own file
// (kinds/<name>_kind.cpp) with its names, its properties and its operations: describe a mesh, the
// memory describe needs, the distance (and whether it is a metric), the correspondence when it has
// one, the rounding to its saved form, and the saved form's encoding. describe_mesh,
// signature_distance, signature_match, the saved form's reader and writer, the C ABI, the command
// line and the index iterate this table and never switch on a kind. A new kind is its file, its
// tests and its line in kind_table.cpp; a composite kind (fused) calls its parts' entries.
#pragma once

#include "core/byte_io.h"
#include "kinds/describe.h"
#include "kinds/saved_form.h"
#include "kinds/signature_distance.h"
#include "match/emd.h"
#include "mesh/surface_mesh.h"
#include "signature/signature.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace topomatch {

// How SignatureIndex keeps a kind's signatures (index/signature_index.h).
enum class IndexStorage : uint8_t {
  kNone = 0,        // not indexable: the distance is not a metric (any metric kind can be kSignatures)
  kFeatures = 1,    // weighted feature sets under the EMD (index/signature_store.h)
  kVectors = 2,     // fixed-length values (index/vector_store.h)
  kRefine = 3,      // not a metric, but holding a metric kind's signature (filter_part): served by
                    // filter-and-refine, candidates from that kind re-ranked by this kind's distance
  kSignatures = 4,  // whole signatures under the kind's own distance, a metric, with no per-kind lower
                    // bound: the tree's triangle-inequality pruning alone (index/signature_list.h)
};

// What a kind's describe gets beside the mesh: the options, where the BDLA partition goes when the
// caller asked for it, and the progress callback's stage reports.
struct DescribeContext {
  const DescribeOptions& options;
  BdlaResult* regions = nullptr;  // kinds without a partition leave it (describe_mesh empties it first)
  // Reports a stage boundary; Error(kCancelled) when the callback says stop.
  void stage(double fraction, const char* name) const;
  // A check to call before each geodesic field or sweep of a stage: it reports the stage with a
  // fraction that climbs from begin towards end and stops (kCancelled) when told to; unset when
  // there is no callback.
  std::function<void()> within(double begin, double end, const char* name) const;
};

// describe for a kind that runs as one stage: reports `name`, computes, rounds the result to its
// saved form (quantize) and reports "quantize" and "done". compute gets the within-stage check.
template <typename Compute>
Signature describe_in_one_stage(const DescribeContext& context, const char* name, void (*quantize)(Signature&),
                                const Compute& compute) {
  context.stage(0.0, name);
  Signature s(compute(context.within(0.0, 0.95, name)));
  context.stage(0.95, "quantize");
  quantize(s);
  context.stage(1.0, "done");
  return s;
}

// One feature of a signature as the C ABI's read-back and export-features show it, whatever its kind.
struct FeatureRecord {
  FeatureKind kind = FeatureKind::kPoint;
  uint32_t vertex = UINT32_MAX;  // the feature's vertex; UINT32_MAX when it has none (an MRG node)
  uint32_t region = 0;  // BDLA: its region; strings: the node count; MLSD: 1 for a saddle; MRG: the node's interval
  std::array<double, 3> position{};  // mesh coordinates
  double weight = 0;                 // BDLA, MRG: its share of the area; strings, MLSD: 1 / count
  double geodesic_sum = 0;           // normalised integral geodesic; MRG: the node's mean mu
};

struct KindEntry {
  SignatureKind kind;
  const char* name;         // --method and tm_signature_kind_info name: "heat", "bdla", ...
  const char* label;        // in messages: "heat", "BDLA", ...
  bool metric;              // the distance is a metric (the triangle inequality holds)
  bool features;            // the signature lists features (points, rings, strings, nodes)
  bool correspondence;      // match gives a flow between the features
  uint16_t format_version;  // the saved form written with the default options (signature_io.h)
  uint32_t versions_read;   // bit v set: saved forms of format version v load
  IndexStorage index;       // kNone: the index refuses the kind

  // Peak bytes describe adds for this mesh (describe_memory_estimate).
  uint64_t (*memory_estimate)(const SurfaceMesh& mesh, const DescribeOptions& options);
  // The signature of the mesh, already rounded by quantize.
  Signature (*describe)(const SurfaceMesh& mesh, const DescribeContext& context);
  // Throws Error(kInvalidArgument) when this kind's fields of the distance options are invalid.
  void (*check_distance_options)(const DistanceOptions& options);
  // The distance between two signatures of this kind (solver: reusable EMD buffers, may be null).
  double (*distance)(const Signature& a, const Signature& b, const DistanceOptions& options, EmdSolver* solver);
  // The distance and the correspondence that realises it; nullptr when correspondence is false.
  SignatureMatch (*match)(const Signature& a, const Signature& b, const DistanceOptions& options);
  // Rounds the signature to the values its saved form holds; idempotent.
  void (*quantize)(Signature& signature);
  // The saved form (header, payload, CRC), its size from the counts alone, and the reader of the
  // payload after a header of this kind (r at byte 24 of data).
  std::string (*save)(const Signature& signature);
  size_t (*saved_size)(const Signature& signature);
  Signature (*load)(ByteReader& r, const uint8_t* data, const SavedHeader& header);
  // IndexStorage::kRefine: the metric kind the index filters by, and the signature of that kind a
  // signature of this one holds (Error(kInvalidArgument) when it holds none); else 0 and nullptr.
  SignatureKind filter_kind;
  Signature (*filter_part)(const Signature& signature);
  // The features the signature lists (features is true), else nullptr.
  std::vector<FeatureRecord> (*read_features)(const Signature& signature);
  // Replaces each vertex id v the signature names by to.at(v) (a proxy's ids as the original
  // mesh's); nullptr when the kind names no vertex.
  void (*map_vertices)(Signature& signature, const std::vector<uint32_t>& to);
  // The distance options the kind's distance reads, as numbers (the index's saved form of the
  // kinds kept as whole signatures stores them), and their inverse, which throws
  // Error(kInvalidArgument) for another count or a value the kind's check refuses; both nullptr
  // when the saved form does not need them.
  std::vector<double> (*distance_parameters)(const DistanceOptions& options) = nullptr;
  void (*set_distance_parameters)(DistanceOptions& options, const std::vector<double>& values) = nullptr;
};

// The library's default kind: of the kinds the index can hold exactly, the one with the best
// held-out figures (docs/HELD_OUT.md; the fused kind scores higher there but is not a metric).
constexpr SignatureKind kDefaultSignatureKind = SignatureKind::kHeat;

// Every kind, in the order of their numbers.
const KindEntry* const* kind_entries(size_t* count);
// The entry of a kind, or of a --method name; nullptr when there is none.
const KindEntry* find_kind(SignatureKind kind);
const KindEntry* find_kind(const std::string& name);
// The entry of a kind; Error(kInvalidArgument) "unknown signature kind N" when there is none.
const KindEntry& kind_entry(SignatureKind kind);

}  // namespace topomatch
