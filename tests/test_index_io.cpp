// The saved form of an index: serialized_index_size is the encoded length, computed from the counts,
// for every index kind (BDLA, format version 1; heat and D2, version 2; TreeSha, version 4) in every
// state; indexes of versions 1-3 are written byte for byte as the library wrote them before version
// 4 and load; a version 3 file cannot nest another.
#include "core/checksum.h"
#include "core/error.h"
#include "index/index_io.h"
#include "index/signature_index.h"
#include "kinds/fused_kind.h"
#include "signature/tree_sha.h"
#include "support/error_code.h"
#include "support/signature_jitter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

namespace topomatch {
namespace {

// Entry i of a library of the kind: random valid signatures, the vector kinds of one layout.
Signature entry(SignatureKind kind, size_t i) {
  std::mt19937_64 rng(1000 + i);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (kind == SignatureKind::kBdla) return testing::random_signature(rng, 1 + static_cast<int>(i % 9));
  if (kind == SignatureKind::kTreeSha) {
    // A well-formed tree: a root at level 10, then maxima each below an earlier node's level.
    TreeShaSignature t;
    for (int j = 0; j < 10; ++j) t.times.push_back(0.01 * (j + 1));
    t.nodes.resize(1);
    t.nodes[0].level = 10;
    t.nodes[0].area = 1;
    const size_t n = 2 + i % 17;
    while (t.nodes.size() < n) {
      const uint32_t parent = static_cast<uint32_t>(rng() % t.nodes.size());
      if (t.nodes[parent].level == 0) continue;
      TreeShaNode node;
      node.parent = parent;
      node.level = static_cast<uint32_t>(rng() % t.nodes[parent].level);
      node.vertex = static_cast<uint32_t>(t.nodes.size());
      node.area = static_cast<float>(u(rng));
      node.persistence = static_cast<float>(u(rng));
      t.nodes.push_back(node);
    }
    return Signature(std::move(t));
  }
  if (kind == SignatureKind::kHeat) {
    HeatSignature s;
    for (int t = 0; t < 7; ++t) s.times.push_back(0.01 * (t + 1));
    for (int q = 0; q < 7 * 19; ++q) s.quantiles.push_back(static_cast<float>(-3 * u(rng)));
    for (int e = 0; e < 20; ++e) s.spectrum.push_back(e + u(rng));
    return Signature(std::move(s));
  }
  D2Signature s;
  double total = 0;
  for (int b = 0; b < 64; ++b) total += s.histogram.emplace_back(u(rng));
  for (double& x : s.histogram) x /= total;
  return Signature(std::move(s));
}

uint16_t version_of(const std::string& bytes) {
  return static_cast<uint16_t>(static_cast<uint8_t>(bytes[4]) | static_cast<uint8_t>(bytes[5]) << 8);
}

// The format version each kind's indexes are written in.
uint16_t version_for(SignatureKind kind) {
  return kind == SignatureKind::kBdla ? 1 : kind == SignatureKind::kTreeSha ? 4 : 2;
}

void expect_size_is_exact(const SignatureIndex& index, const char* state) {
  SCOPED_TRACE(state);
  const std::string bytes = serialize_index(index);
  EXPECT_EQ(serialized_index_size(index), bytes.size());
  EXPECT_EQ(version_of(bytes), version_for(index.kind()));
  const SignatureIndex back = deserialize_index(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  EXPECT_EQ(serialized_index_size(back), bytes.size());
}

class IndexIo : public ::testing::TestWithParam<SignatureKind> {};

TEST_P(IndexIo, size_is_the_encoded_length_in_every_state) {
  const SignatureKind kind = GetParam();
  IndexOptions o;
  o.kind = kind;
  o.leaf_size = 4;
  SignatureIndex index(o);
  expect_size_is_exact(index, "empty");
  std::vector<Signature> lib;
  for (size_t i = 0; i < 120; ++i) lib.push_back(entry(kind, i));
  index.add(1, lib[0]);
  expect_size_is_exact(index, "one entry");
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 1; i < lib.size(); ++i) ids.push_back(10 + i), ptrs.push_back(&lib[i]);
  ASSERT_TRUE(index.add_batch(ids, ptrs));
  expect_size_is_exact(index, "many entries");
  index.set_label(1, "first");
  index.set_label(15, std::string(300, 'x'));
  expect_size_is_exact(index, "with labels");
  index.set_label(15, "");
  expect_size_is_exact(index, "with an emptied label");
  for (uint64_t id = 11; id < 40; id += 3) ASSERT_TRUE(index.remove(id));
  expect_size_is_exact(index, "after remove");
  index.rebuild();
  expect_size_is_exact(index, "after rebuild");
  for (uint64_t id : index.ids()) ASSERT_TRUE(index.remove(id));
  expect_size_is_exact(index, "every entry removed");
}

INSTANTIATE_TEST_SUITE_P(Kinds, IndexIo,
                         ::testing::Values(SignatureKind::kBdla, SignatureKind::kHeat, SignatureKind::kD2,
                                           SignatureKind::kTreeSha),
                         [](const ::testing::TestParamInfo<SignatureKind>& p) {
                           return p.param == SignatureKind::kBdla      ? std::string("bdla")
                                  : p.param == SignatureKind::kHeat    ? std::string("heat")
                                  : p.param == SignatureKind::kTreeSha ? std::string("treesha")
                                                                       : std::string("d2");
                         });

// Entry i of a small library of the kind from arithmetic alone (no <random> distribution, whose
// values differ between standard libraries), so that its saved bytes can be pinned.
Signature fixed_entry(SignatureKind kind, int i) {
  if (kind == SignatureKind::kBdla) {
    BdlaSignature s;
    for (int j = 0; j < 2; ++j) {
      BdlaFeature f;
      f.kind = j == 0 ? FeatureKind::kPoint : FeatureKind::kRing;
      f.vertex = static_cast<uint32_t>(10 * i + j);
      f.geodesic_sum = (1 + i + j) / 8.0;
      f.weight = (1 + i + 2 * j) / 16.0;
      for (int b = 0; b < kHistogramBands; ++b) {
        f.k[b] = ((3 * b + i + j) % 7) / 7.0;
        f.a[b] = (1 + (b + i) % 5) / 60.0;
        f.h[b] = ((5 * b + 2 * i + j) % 11) / 11.0;
      }
      s.features.push_back(f);
    }
    Signature out(std::move(s));
    quantize_signature(out);  // renormalises the masses and the A histograms
    return out;
  }
  if (kind == SignatureKind::kD2) {
    D2Signature s;
    double total = 0;
    for (int b = 0; b < 8; ++b) total += s.histogram.emplace_back(1 + (b + i) % 3);
    for (double& x : s.histogram) x /= total;
    return Signature(std::move(s));
  }
  HeatSignature heat;
  heat.times = {0.01, 0.1};
  for (int q = 0; q < 6; ++q) heat.quantiles.push_back(-(1 + 0.25 * (q + i)));
  heat.spectrum = {1.0 + i, 2.0 + i, 4.0 + i};
  if (kind == SignatureKind::kHeat) return Signature(std::move(heat));
  FusedSignature fused;
  fused.bdla = fixed_entry(SignatureKind::kBdla, i);
  StringsSignature strings;
  TopologicalString string;
  string.tip = static_cast<uint32_t>(i);
  string.geodesic_sum = 0.5;
  string.sdf = {0.25, 0.5 + 0.125 * i};
  strings.strings.push_back(string);
  fused.strings = Signature(std::move(strings));
  fused.heat = Signature(std::move(heat));
  Signature out(std::move(fused));
  quantize_signature(out);
  return out;
}

// Three entries (ids 11, 22, 33: one leaf, so no vantage point is drawn), 22 removed, 33 labelled.
SignatureIndex fixed_index(SignatureKind kind) {
  IndexOptions o;
  o.kind = kind;
  SignatureIndex index(o);
  std::vector<Signature> lib;
  for (int i = 0; i < 3; ++i) lib.push_back(fixed_entry(kind, i));
  EXPECT_TRUE(index.add_batch({11, 22, 33}, {&lib[0], &lib[1], &lib[2]}));
  EXPECT_TRUE(index.remove(22));
  index.set_label(33, "meshes/x.off");
  return index;
}

TEST(IndexIoVersions, versions_one_to_three_are_written_as_before_version_four_and_load) {
  // Size and CRC-32C (of every byte before it, the file's own last four bytes) of each kind's
  // fixed_index as a build of the library before format version 4 (the tree of commit 74a9a0a)
  // saved it through tm_index_add_batch, tm_index_remove and tm_index_set_label.
  struct Pinned {
    SignatureKind kind;
    uint16_t version;
    size_t size;
    uint32_t crc;
  };
  for (const Pinned& p :
       {Pinned{SignatureKind::kBdla, 1, 1098, 0x62c098cf}, Pinned{SignatureKind::kHeat, 2, 430, 0x3e3dd62f},
        Pinned{SignatureKind::kD2, 2, 462, 0x90364b27}, Pinned{SignatureKind::kFused, 3, 1658, 0x9bbe2ce5}}) {
    SCOPED_TRACE(static_cast<int>(p.kind));
    const SignatureIndex index = fixed_index(p.kind);
    const std::string bytes = serialize_index(index);
    EXPECT_EQ(version_of(bytes), p.version);
    EXPECT_EQ(bytes.size(), p.size);
    EXPECT_EQ(crc32c(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size() - 4), p.crc);
    // The old bytes load and save back to themselves.
    const SignatureIndex back = deserialize_index(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    EXPECT_EQ(back.kind(), p.kind);
    EXPECT_EQ(back.size(), 2u);
    EXPECT_EQ(back.label(33), "meshes/x.off");
    EXPECT_TRUE(serialize_index(back) == bytes);
    const Signature query = fixed_entry(p.kind, 2);
    const auto hits = back.knn(query, 2);
    ASSERT_EQ(hits.size(), 2u);
    EXPECT_EQ(hits[0].id, 33u);
    EXPECT_EQ(hits[0].distance, 0.0);
    EXPECT_EQ(hits[1].id, 11u);
  }
}

// A version 3 file whose filter index is an empty fused index, `depth` times over, each with a
// valid checksum (what a forger can write): depth headers up to the filter index's length
// (index_io.h), the empty index, then each level's CRC-32C, innermost first.
std::string nested_refine_file(size_t depth) {
  IndexOptions o;
  o.kind = SignatureKind::kFused;
  const std::string empty = serialize_index(SignatureIndex(o));
  constexpr size_t kHead = 104;
  std::string file(depth * (kHead + 4) + empty.size(), '\0');
  std::copy(empty.begin(), empty.end(), file.begin() + static_cast<std::ptrdiff_t>(depth * kHead));
  for (size_t level = 1; level <= depth; ++level) {
    const size_t begin = (depth - level) * kHead, inner = empty.size() + (level - 1) * (kHead + 4);
    const size_t end = begin + kHead + inner + 4;
    std::copy(empty.begin(), empty.begin() + 96, file.begin() + static_cast<std::ptrdiff_t>(begin));
    for (int b = 0; b < 8; ++b) file[begin + 96 + b] = static_cast<char>((uint64_t{inner} >> (8 * b)) & 0xff);
    const uint32_t crc = crc32c(reinterpret_cast<const uint8_t*>(file.data()) + begin, end - begin - 4);
    for (int b = 0; b < 4; ++b) file[end - 4 + b] = static_cast<char>(crc >> (8 * b));
  }
  return file;
}

TEST(IndexIoVersions, a_version_three_file_whose_filter_index_is_version_three_is_refused) {
  const std::string empty = nested_refine_file(0);
  EXPECT_EQ(deserialize_index(reinterpret_cast<const uint8_t*>(empty.data()), empty.size()).size(), 0u);
  // 20,000 levels (2.2 MB) overflowed the stack when each level loaded the next before its kind was checked.
  for (size_t depth : {1, 2, 20000}) {
    const std::string file = nested_refine_file(depth);
    EXPECT_EQ(testing::code_of([&] { deserialize_index(reinterpret_cast<const uint8_t*>(file.data()), file.size()); }),
              ErrorCode::kCorruptData)
        << depth;
  }
}

}  // namespace
}  // namespace topomatch
