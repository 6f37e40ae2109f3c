// Describe options refused alike by C++ and by the C ABI: the message a C++ check throws, and the
// C ABI's answer to a tm_describe_options on a tetrahedron, for the tests that hold both sides to
// the same bounds (test_bidirectional_analysis, test_d2_distribution, test_mlsd,
// test_reeb_distance).
#pragma once

#include "core/error.h"
#include "topomatch.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace topomatch::testing {

// The message of the Error(kInvalidArgument) a call throws, or "" when it returns.
inline std::string refusal(const std::function<void()>& call) {
  try {
    call();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument) << e.what();
    return e.what();
  }
  return "";
}

// The C ABI's answer to describe options: "" when it takes them (the call then stops at
// max_vertices = 1, before any work), else the message it refuses them with.
class CDescribe {
 public:
  CDescribe() {
    EXPECT_EQ(tm_context_create(nullptr, &ctx_), TM_OK);
    static const double p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    static const uint32_t t[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    tm_mesh_view v;
    tm_mesh_view_init(&v, sizeof v);
    v.positions_f64 = p;
    v.vertex_count = 4;
    v.indices = t;
    v.index_count = 12;
    EXPECT_EQ(tm_mesh_create(ctx_, &v, nullptr, &mesh_), TM_OK) << tm_context_last_error(ctx_);
  }
  ~CDescribe() {
    tm_mesh_destroy(mesh_);
    tm_context_destroy(ctx_);
  }
  inline std::string refusal(tm_describe_options o) const {
    o.max_vertices = 1;
    tm_signature* sig = nullptr;
    const tm_status st = tm_signature_compute(ctx_, mesh_, &o, &sig);
    tm_signature_destroy(sig);
    if (st == TM_ERROR_LIMIT_EXCEEDED) return "";
    EXPECT_EQ(st, TM_ERROR_INVALID_ARGUMENT) << tm_context_last_error(ctx_);
    return tm_context_last_error(ctx_);
  }

 private:
  tm_context* ctx_ = nullptr;
  tm_mesh* mesh_ = nullptr;
};

}  // namespace topomatch::testing
