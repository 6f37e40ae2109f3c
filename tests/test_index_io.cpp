// The saved form of an index: serialized_index_size is the encoded length, computed from the counts,
// for every index kind (BDLA, format version 1; heat and D2, version 2) in every state.
#include "index/index_io.h"
#include "index/signature_index.h"
#include "support/signature_jitter.h"

#include <gtest/gtest.h>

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

void expect_size_is_exact(const SignatureIndex& index, const char* state) {
  SCOPED_TRACE(state);
  const std::string bytes = serialize_index(index);
  EXPECT_EQ(serialized_index_size(index), bytes.size());
  EXPECT_EQ(version_of(bytes), index.kind() == SignatureKind::kBdla ? 1 : 2);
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
                         ::testing::Values(SignatureKind::kBdla, SignatureKind::kHeat, SignatureKind::kD2),
                         [](const ::testing::TestParamInfo<SignatureKind>& p) {
                           return p.param == SignatureKind::kBdla   ? std::string("bdla")
                                  : p.param == SignatureKind::kHeat ? std::string("heat")
                                                                    : std::string("d2");
                         });

}  // namespace
}  // namespace topomatch
