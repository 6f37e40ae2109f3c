// A test whose real data or oracle (POT, scipy, the baselines) is missing: skipped with the message
// on a developer's machine, but a failure under CI=true, where scripts/setup.sh has installed the
// oracles and ../shared/data is there, so that such a test can never pass in CI by not running.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

namespace topomatch::testing {

inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::strcmp(ci, "true") == 0;
}

}  // namespace topomatch::testing

#define TM_SKIP_IF_MISSING(message)                                                     \
  do {                                                                                  \
    if (::topomatch::testing::in_ci()) {                                                \
      GTEST_FAIL() << message << " (CI=true: the data and the oracles must be there)"; \
    } else {                                                                            \
      GTEST_SKIP() << message;                                                          \
    }                                                                                   \
  } while (0)
