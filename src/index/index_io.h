// The saved form of a SignatureIndex: little-endian, self-describing, checksummed. Version 1 holds
// BDLA signatures (and is still what BDLA indexes are written as); version 2 the vector kinds;
// version 3 the filter-and-refine kinds; version 4 the kinds kept as whole signatures. Each kind's
// indexes are written in its version, so a library that reads the kind reads them.
//
// Version 1 (BDLA):
//   offset  size  field
//   0       4     magic "TMIX"
//   4       2     format version (1)
//   6       2     byte-order mark 0x0102
//   8       4     signature kind (1, BDLA)
//   12      4     histogram bands (20)
//   16      40    ground distance: W1..W4, kind penalty (f64)
//   56      4     leaf size
//   60      4     centroid bands per group
//   64      8     seed
//   72      8     max dead fraction (f64)
//   80      8     slots N (live and tombstoned)
//   88      8     features F
//   96      8     tree nodes T
//   104     8     tree leaves L
//   112     8     leaf entries E
//   120     8     label bytes B (0: no labels)
//   128     8     entries in the tree at its last full build
//   136     8     flags (0)
//   144     ...   N slots: id u64, feature count u32, live u8, 3 zero bytes
//                 F features: weight f64, geodesic sum f64, kind u8, 0 u8, K A H 60 x u16
//                 T nodes: vantage u32, inner u32, outer u32, lo f32 x 2, hi f32 x 2
//                 L leaves: entry count u32;  E leaf entries: slot u32, parent distance f32
//                 if B > 0: N labels: length u16, bytes
//   end-4   4     CRC-32C of every byte before it
//
// Version 2 (heat, D2): as version 1 but for
//   4       2     format version (2)
//   8       4     signature kind (7 heat, 2 D2)
//   12      4     floats per entry Q (heat: times x quantiles; D2: 0)
//   16      4     doubles per entry S (heat: eigenvalues; D2: bins)
//   20      4     times T (heat; D2: 0)
//   24      8     heat: spectrum weight (f64); D2: 0
//   32      24    zero
//   88      8     features: 0
//   144     ...   T times (f64); N slots as above with feature count 1; N entries: Q x f32, S x f64;
//                 then the tree, labels and CRC as above
//
// Version 4 (the kinds kept as whole signatures, IndexStorage::kSignatures: TreeSha;
// signature_list.h): as version 1 but for
//   4       2     format version (4)
//   8       4     signature kind (8, TreeSha)
//   12      4     distance parameter bytes D = 8 x the parameters of the kind's distance
//                 (KindEntry::distance_parameters; TreeSha: sigma_degree, sigma_area, sigma_edge, so
//                 D = 24); a loader refuses parameters its kind does not take or accept (kVersionMismatch
//                 for a kind without any, kCorruptData for another count or a refused value)
//   16      40    zero
//   60      4     centroid bands per group (unused, kept as the options hold it)
//   88      8     signature bytes S: the entries' lengths summed
//   144     ...   D / 8 parameters (f64); N slots as version 1's with the feature count replaced
//                 by the entry's signature length (>= 28); N entries, back to back (S bytes): each
//                 signature's own saved form (signature_io.h: header, payload, CRC), which loads
//                 through its kind's reader; then the tree, labels and CRC as above
//
// Version 3 (filter-and-refine kinds: fused, filtered by heat; signature_index.h):
//   0       4     magic "TMIX"
//   4       2     format version (3)
//   6       2     byte-order mark 0x0102
//   8       4     signature kind (6, fused)
//   12      4     filter kind (7, heat)
//   16      4     refine factor
//   20      4     zero
//   24      64    the kind's distance: W1..W4, kind penalty, strings alpha, strings weight, heat exponent (f64)
//   88      8     entries N
//   96      8     filter index bytes L
//   104     L     the filter index's saved form (a complete version 1 or 2 file with its own checksum;
//                 its options are the index's leaf size, seed, ... and the heat spectrum weight)
//   ...           N entries by increasing id: id u64, signature bytes u32, the signature's saved form
//   end-4   4     CRC-32C of every byte before it
//
// Every count is checked against the bytes present before anything is allocated, the checksum
// before anything is parsed, and every value (masses summing to 1, histogram values, ids unique
// among live entries, a tree that reaches each slot exactly once) before the index is returned.
#pragma once

#include "index/signature_index.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace topomatch {

constexpr uint16_t kIndexFormatVersion = 4;  // the newest this library reads and writes

std::string serialize_index(const SignatureIndex& index);
// serialize_index(index).size() from the index's counts, without encoding (versions 1, 2 and 4: a
// pass over the slots' labels and the tree's leaves, no signature is read, version 4's lengths
// being the serialized_signature_size each entry was added with; version 3 adds each entry's
// serialized_signature_size).
size_t serialized_index_size(const SignatureIndex& index);
// Throws Error: kTruncated, kMalformed, kVersionMismatch (newer version, other byte order, other
// kind), kCorruptData (checksum or structure).
SignatureIndex deserialize_index(const uint8_t* data, size_t size);

// The same saved form streamed to a file (AtomicFileWriter: a temporary, fsync, rename), and read
// back from a mapping of the file; errors name the path.
void save_index_file(const SignatureIndex& index, const std::string& path);
SignatureIndex load_index_file(const std::string& path);

}  // namespace topomatch
