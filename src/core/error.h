// Internal error type. Everything in src/ reports failure by throwing Error; src/c_api.cpp is the
// only place that turns it into a tm_status. The numeric codes equal the tm_status values
// (static_assert in c_api.cpp), so this file needs no knowledge of the public header.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace topomatch {

enum class ErrorCode : int32_t {
  kInvalidArgument = 1,
  kOutOfMemory = 2,
  kIo = 3,
  kUnknownFormat = 4,
  kMalformed = 5,      // syntax error, wrong token, bad header
  kTruncated = 6,      // input ended before the declared data
  kOutOfRange = 7,     // face index negative or >= vertex count
  kNonFinite = 8,      // NaN or Inf coordinate
  kEmptyMesh = 9,      // nothing usable left (no faces, all degenerate)
  kLimitExceeded = 10, // declared counts exceed the bytes present or a configured limit
  kInvalidMesh = 11,   // structure unusable for the requested operation
  kBufferTooSmall = 12,
  kCancelled = 13,
  kVersionMismatch = 14,
  kCorruptData = 15,
  kInternal = 16,
};

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

[[noreturn]] inline void fail(ErrorCode code, const std::string& message) { throw Error(code, message); }

}  // namespace topomatch
