// The C ABI's error boundary: every entry point is noexcept, the last-error messages live in
// per-thread fixed buffers (no lock, no map that grows, nothing allocated when a call fails).
#include "topomatch.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

// A failing call on ctx whose message names `tag` (a missing file's path).
void fail_on(tm_context* ctx, const std::string& tag) {
  tm_mesh* m = nullptr;
  EXPECT_EQ(tm_mesh_load(ctx, ("/nonexistent/" + tag + ".off").c_str(), nullptr, &m), TM_ERROR_IO);
}

}  // namespace

TEST(CApiErrors, entry_points_are_noexcept_to_cpp) {
  static_assert(noexcept(tm_version()), "noexcept");
  static_assert(noexcept(tm_context_last_error(nullptr)), "noexcept");
  static_assert(noexcept(tm_mesh_load(nullptr, nullptr, nullptr, nullptr)), "noexcept");
  static_assert(noexcept(tm_signature_compute(nullptr, nullptr, nullptr, nullptr)), "noexcept");
  static_assert(noexcept(tm_index_knn(nullptr, nullptr, nullptr, 0, nullptr, 0, nullptr, nullptr)), "noexcept");
  static_assert(noexcept(tm_capabilities(nullptr)), "noexcept");
  SUCCEED();
}

// Each of the last 8 contexts a thread used keeps its own message; a ninth evicts the least recently
// used one, whose message then reads "" (never another context's).
TEST(CApiErrors, a_thread_keeps_the_messages_of_its_last_eight_contexts) {
  std::vector<tm_context*> ctx(9, nullptr);
  for (auto& c : ctx) ASSERT_EQ(tm_context_create(nullptr, &c), TM_OK);
  for (size_t i = 0; i < 8; ++i) fail_on(ctx[i], "ctx" + std::to_string(i));
  for (size_t i = 0; i < 8; ++i)
    EXPECT_NE(std::string(tm_context_last_error(ctx[i])).find("ctx" + std::to_string(i) + ".off"), std::string::npos)
        << i;
  fail_on(ctx[8], "ctx8");
  EXPECT_STREQ(tm_context_last_error(ctx[0]), "");  // the least recently used
  EXPECT_NE(std::string(tm_context_last_error(ctx[8])).find("ctx8.off"), std::string::npos);
  EXPECT_NE(std::string(tm_context_last_error(ctx[1])).find("ctx1.off"), std::string::npos);
  // A context made where a destroyed one was starts without its message.
  tm_context_destroy(ctx[8]);
  tm_context* again = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &again), TM_OK);
  EXPECT_STREQ(tm_context_last_error(again), "");
  tm_context_destroy(again);
  for (size_t i = 0; i < 8; ++i) tm_context_destroy(ctx[i]);
}

// A message longer than the buffer is cut, not overrun; another thread's message is its own.
TEST(CApiErrors, long_messages_are_cut_and_threads_do_not_share_them) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  const std::string tag(3000, 'x');
  fail_on(ctx, tag);
  const std::string message = tm_context_last_error(ctx);
  EXPECT_EQ(message.size(), 1023u);
  EXPECT_NE(message.find("xxxx"), std::string::npos);
  std::string other = "unset";
  std::thread([&] {
    other = tm_context_last_error(ctx);
    fail_on(ctx, "other-thread");
  }).join();
  EXPECT_EQ(other, "");
  EXPECT_EQ(std::string(tm_context_last_error(ctx)), message);  // untouched by the other thread
  // A successful call clears the thread's message.
  tm_mesh* m = nullptr;
  const char off[] = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  ASSERT_EQ(tm_mesh_load_memory(ctx, off, sizeof off - 1, TM_FORMAT_OFF, nullptr, &m), TM_OK);
  EXPECT_STREQ(tm_context_last_error(ctx), "");
  tm_mesh_destroy(m);
  tm_context_destroy(ctx);
}

// The error log line is formatted without allocating and names the status.
TEST(CApiErrors, the_log_callback_gets_the_status_and_the_message) {
  std::vector<std::string> lines;
  tm_context_options o;
  ASSERT_EQ(tm_context_options_init(&o, sizeof o), TM_OK);
  o.log_level = TM_LOG_ERROR;
  o.log_user_data = &lines;
  o.log_callback = [](void* user, int32_t, const char* message) {
    static_cast<std::vector<std::string>*>(user)->push_back(message);
  };
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(&o, &ctx), TM_OK);
  fail_on(ctx, "logged");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("TM_ERROR_IO: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("logged.off"), std::string::npos);
  tm_context_destroy(ctx);
}
