// The saved form of a Signature: little-endian, self-describing, checksummed.
//
//   offset  size  field
//   0       4     magic "TMSG"
//   4       2     format version (1; 2 for a fused signature with a heat part, 3 for a heat
//                 signature or fused heat part with a spectrum)
//   6       2     byte-order mark 0x0102 (read back as 0x0201 on a big-endian writer's file)
//   8       4     signature kind (SignatureKind)
//   12      4     histogram bands (20)
//   16      4     feature count n
//   20      4     flags (0)
//   24      n*F   features: kind u8, 3 reserved u8, vertex u32, region u32, position 3 x f32,
//                 weight f64, geodesic sum f64, K, A, H as 3 x 20 u16 (value * 65535, rounded)
//   24+n*F  4     CRC-32C of every byte before it
//
// F = 160 bytes, so a typical 20-feature signature takes 3.2 KB. Values are quantised when a
// signature is made (quantize_signature), so a loaded signature equals the computed one exactly
// and distances do not depend on whether a signature went through a file.
//
// The same header (format version 1: readers before the other kinds already refused an unknown
// kind with kVersionMismatch) carries a payload per kind after byte 24:
//   kind 2 (D2):   bands = bin count b (1..4096), count = 1; b x f64 probabilities (sum 1)
//   kind 3 (MLSD): bands = 20, count = points n (>= 1); n x 68 bytes: type u8 (0 local maximum,
//                  1 saddle), 3 zero u8, vertex u32, position 3 x f32, geodesic sum f64,
//                  curvature distribution 20 x u16 (value * 65535, rounded)
//   kind 4 (strings): bands = total node count N (>= count), count = strings m (>= 1); per string
//                  28 bytes: tip vertex u32, node count c u32 (>= 1), tip position 3 x f32,
//                  tip geodesic sum f64, then its c nodes' nsdf as f32 (>= 0), tip first; the
//                  node counts sum to N, so the payload is 28 m + 4 N bytes
//   kind 5 (MRG):  bands = resolution R (1..10), count = finest-level nodes n (>= 1); edge count
//                  E u32; n x 32 bytes: interval u32 (< 2^R), area share f64 (a multiple of
//                  2^-32; all sum to 1), mu_min f32, mu_max f32, position 3 x f32; E x (u32, u32)
//                  pairs of nodes of neighbouring intervals. The coarser levels are rebuilt from
//                  these (reeb_graph_from_finest), so they are not stored.
//   kind 6 (fused): bands = 0, count = 2 parts (format version 1) or 3 (versions 2 and 3); the
//                  BDLA part, the strings part and (versions 2, 3) the heat part, each as u32 byte
//                  length L and L bytes holding a complete signature of kind 1 / 4 / 7 (its own
//                  header and CRC), so a part reads exactly as a file of its kind; the heat part is
//                  of version 1 in a version 2 file and of version 3 in a version 3 file. Every
//                  other kind is written as version 1, so readers of version 1 still read them.
//   kind 7 (heat): bands = quantile count Q (1..64), count = time count T (1..64); version 3 only:
//                  eigenvalue count n u32 (1..999); then T x f64 times (finite, positive,
//                  ascending), T x Q f32 log HKS quantiles, time-major, and (version 3) n x f64
//                  eigenvalues lambda_1 .. lambda_n (finite, >= 0, ascending). Written as version 1
//                  when there is no spectrum.
// then the CRC-32C as for BDLA.
#pragma once

#include "signature/signature.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace topomatch {

constexpr uint16_t kSignatureFormatVersion = 3;  // the newest this library reads (and writes for heat with a spectrum)
constexpr size_t kSignatureHeaderBytes = 24;
constexpr size_t kSignatureFeatureBytes = 160;
constexpr size_t kSignatureMlsdPointBytes = 68;
constexpr size_t kSignatureStringBytes = 28;  // per string, before its nodes
constexpr uint32_t kMaxSignatureFeatures = 1u << 16;
constexpr uint32_t kMaxStringNodes = 1u << 22;
constexpr size_t kSignatureReebNodeBytes = 32;
constexpr uint32_t kMaxReebEdges = 1u << 20;

// Rounds positions to float, histograms to multiples of 1/65535 and renormalises the weights to
// sum to 1, the values the saved form holds (BDLA and MLSD; strings' positions and SDF values
// to float; heat values to float; D2 is saved exactly; MRG as the format above says, its coarser levels rebuilt from
// the rounded finest). Idempotent.
void quantize_signature(Signature& signature);

std::string serialize_signature(const Signature& signature);

// serialize_signature(signature).size() from the counts alone, without encoding (every kind, and
// the format version serialize_signature picks for it); throws what serialize_signature throws for
// a signature it refuses.
size_t serialized_signature_size(const Signature& signature);

// Throws Error: kTruncated (fewer bytes than the header or the counts need), kMalformed (bad magic,
// unknown flags, out-of-range values), kVersionMismatch (newer format version, other byte order,
// unknown kind or band count), kCorruptData (checksum mismatch). Trailing bytes are kMalformed.
Signature deserialize_signature(const uint8_t* data, size_t size);

}  // namespace topomatch
