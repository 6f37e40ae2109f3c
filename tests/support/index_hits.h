// Two index answers are the same: the same ids in the same order, at the same distances bit for bit.
#pragma once

#include "index/signature_index.h"

#include <gtest/gtest.h>

#include <vector>

namespace topomatch::testing {

inline void expect_same(const std::vector<IndexHit>& a, const std::vector<IndexHit>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id) << "rank " << i;
    EXPECT_EQ(a[i].distance, b[i].distance) << "rank " << i;
  }
}

}  // namespace topomatch::testing
