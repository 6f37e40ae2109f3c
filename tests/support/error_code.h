// The status a library call ends with, for tests that expect one: the code of the topomatch::Error
// the call throws, or ErrorCode 0 when it returns normally.
#pragma once

#include "core/error.h"

#include <functional>

namespace topomatch::testing {

inline ErrorCode code_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.code();
  }
  return static_cast<ErrorCode>(0);
}

}  // namespace topomatch::testing
