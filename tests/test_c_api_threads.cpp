// The C ABI's thread contract: host callbacks run on the calling thread only (the log in a batch
// describe, the progress of an index build), and no thread is started unless an option asks.
#include "topomatch.h"

#include <dirent.h>
#include <gtest/gtest.h>

#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

// Threads of this process now (the entries of /proc/self/task).
size_t thread_count() {
  size_t n = 0;
  if (DIR* d = opendir("/proc/self/task")) {
    while (dirent* e = readdir(d))
      if (e->d_name[0] != '.') ++n;
    closedir(d);
  }
  return n;
}

struct LogRecord {
  std::mutex mutex;
  std::vector<std::thread::id> threads;
  std::vector<std::string> messages;
  static void callback(void* user, int32_t, const char* message) {
    auto* r = static_cast<LogRecord*>(user);
    std::lock_guard<std::mutex> lock(r->mutex);
    r->threads.push_back(std::this_thread::get_id());
    r->messages.push_back(message);
  }
};

struct ProgressRecord {
  std::vector<std::thread::id> threads;
  std::vector<size_t> thread_counts;
  std::vector<double> fractions;
  static int32_t callback(void* user, double fraction, const char*) {
    auto* r = static_cast<ProgressRecord*>(user);
    r->threads.push_back(std::this_thread::get_id());
    r->thread_counts.push_back(thread_count());
    r->fractions.push_back(fraction);
    return 0;
  }
};

tm_mesh* creature(tm_context* ctx, int kind, uint64_t seed, uint32_t resolution) {
  tm_creature_options o;
  tm_creature_options_init(&o, sizeof o);
  o.creature = static_cast<tm_creature_class>(kind);
  o.seed = seed;
  o.resolution = resolution;
  tm_mesh* m = nullptr;
  EXPECT_EQ(tm_mesh_create_creature(ctx, &o, nullptr, &m), TM_OK) << tm_context_last_error(ctx);
  return m;
}

uint64_t vertex_count(tm_context* ctx, const tm_mesh* m) {
  tm_mesh_info info;
  info.struct_size = sizeof info;
  EXPECT_EQ(tm_mesh_get_info(ctx, m, &info), TM_OK);
  return info.vertex_count;
}

struct Signatures {
  tm_context* ctx = nullptr;
  std::vector<tm_signature*> sigs;
  std::vector<uint64_t> ids;
  Signatures() {
    EXPECT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
    for (int c = 0; c < 6; ++c)
      for (int pose = 0; pose < 2; ++pose) {
        tm_mesh* m = creature(ctx, c, 10 + pose, 40);
        tm_signature* s = nullptr;
        EXPECT_EQ(tm_signature_compute(ctx, m, nullptr, &s), TM_OK) << tm_context_last_error(ctx);
        tm_mesh_destroy(m);
        sigs.push_back(s);
        ids.push_back(100u * c + pose);
      }
  }
  ~Signatures() {
    for (tm_signature* s : sigs) tm_signature_destroy(s);
    tm_context_destroy(ctx);
  }
};

}  // namespace


// A context whose every log line (debug and up) goes to `record`.
static tm_context* logging_context(LogRecord& record) {
  tm_context_options co;
  tm_context_options_init(&co, sizeof co);
  co.log_level = TM_LOG_DEBUG;
  co.log_callback = LogRecord::callback;
  co.log_user_data = &record;
  tm_context* ctx = nullptr;
  return tm_context_create(&co, &ctx) == TM_OK ? ctx : nullptr;
}

// Mesh 0 is within the describe's vertex limit, the others over it: whichever thread takes mesh 1
// fails and logs, and the host must hear that line (and the batch's own) on the calling thread,
// mesh 1's line first. Repeated, as which thread takes which mesh is up to the scheduler.
TEST(CApiThreads, batch_describe_logs_only_on_the_calling_thread) {
  LogRecord record;
  tm_context* ctx = logging_context(record);
  ASSERT_NE(ctx, nullptr);
  std::vector<tm_mesh*> meshes = {creature(ctx, 0, 1, 40)};
  for (int i = 0; i < 7; ++i) meshes.push_back(creature(ctx, 0, 2 + i, 80));
  const uint64_t small = vertex_count(ctx, meshes[0]);
  ASSERT_LT(small, vertex_count(ctx, meshes[1]));
  tm_describe_options d;
  tm_describe_options_init(&d, sizeof d);
  d.max_vertices = small;
  tm_batch_options b;
  tm_batch_options_init(&b, sizeof b);
  b.num_threads = 2;
  const std::thread::id caller = std::this_thread::get_id();
  for (int round = 0; round < 8; ++round) {
    {
      std::lock_guard<std::mutex> lock(record.mutex);
      record.threads.clear();
      record.messages.clear();
    }
    std::vector<tm_signature*> out(meshes.size(), nullptr);
    EXPECT_EQ(tm_signature_compute_batch(ctx, meshes.data(), meshes.size(), &d, &b, out.data()),
              TM_ERROR_LIMIT_EXCEEDED)
        << tm_context_last_error(ctx);
    for (tm_signature* s : out) EXPECT_EQ(s, nullptr);
    std::lock_guard<std::mutex> lock(record.mutex);
    ASSERT_GE(record.messages.size(), 2u);
    for (size_t i = 0; i < record.threads.size(); ++i)
      EXPECT_EQ(record.threads[i], caller) << "round " << round << ", log line " << i << ": " << record.messages[i];
    // The batch's line names the first failing mesh and comes last.
    EXPECT_NE(record.messages.back().find("mesh 1:"), std::string::npos) << record.messages.back();
  }
  for (tm_mesh* m : meshes) tm_mesh_destroy(m);
  tm_context_destroy(ctx);
}

// The same batch without failures on one thread and on two: the same signatures, nothing logged.
TEST(CApiThreads, batch_describe_on_two_threads_matches_one_thread) {
  LogRecord record;
  tm_context* ctx = logging_context(record);
  ASSERT_NE(ctx, nullptr);
  std::vector<tm_mesh*> meshes;
  for (int i = 0; i < 4; ++i) meshes.push_back(creature(ctx, i, 3 + i, 40));
  tm_batch_options b;
  tm_batch_options_init(&b, sizeof b);
  std::vector<tm_signature*> one(meshes.size()), two(meshes.size());
  ASSERT_EQ(tm_signature_compute_batch(ctx, meshes.data(), meshes.size(), nullptr, &b, one.data()), TM_OK);
  b.num_threads = 2;
  ASSERT_EQ(tm_signature_compute_batch(ctx, meshes.data(), meshes.size(), nullptr, &b, two.data()), TM_OK);
  for (size_t i = 0; i < meshes.size(); ++i) {
    double dist = -1;
    ASSERT_EQ(tm_signature_distance(ctx, one[i], two[i], nullptr, &dist), TM_OK) << tm_context_last_error(ctx);
    EXPECT_EQ(dist, 0.0);
    tm_signature_destroy(one[i]);
    tm_signature_destroy(two[i]);
  }
  EXPECT_TRUE(record.messages.empty());
  for (tm_mesh* m : meshes) tm_mesh_destroy(m);
  tm_context_destroy(ctx);
}

// num_threads = 0 asks for no thread: progress is called on the calling thread, and no other
// thread exists during the build (counted in the callback and after).
TEST(CApiThreads, index_add_batch_without_threads_starts_no_thread) {
  Signatures lib;
  ProgressRecord record;
  tm_index_options o;
  tm_index_options_init(&o, sizeof o);
  o.num_threads = 0;
  o.progress = ProgressRecord::callback;
  o.progress_user_data = &record;
  tm_index* ix = nullptr;
  ASSERT_EQ(tm_index_create(lib.ctx, &o, &ix), TM_OK);
  const size_t before = thread_count();
  ASSERT_GE(before, 1u);
  ASSERT_EQ(tm_index_add_batch(lib.ctx, ix, lib.ids.data(), lib.sigs.data(), lib.sigs.size()), TM_OK)
      << tm_context_last_error(lib.ctx);
  EXPECT_EQ(thread_count(), before);
  ASSERT_FALSE(record.threads.empty());
  for (size_t i = 0; i < record.threads.size(); ++i) {
    EXPECT_EQ(record.threads[i], std::this_thread::get_id()) << "progress call " << i;
    EXPECT_EQ(record.thread_counts[i], before) << "progress call " << i;
  }
  EXPECT_EQ(record.fractions.front(), 0.0);
  EXPECT_EQ(record.fractions.back(), 1.0);
  size_t n = 0;
  ASSERT_EQ(tm_index_size(lib.ctx, ix, &n), TM_OK);
  EXPECT_EQ(n, lib.sigs.size());
  tm_index_destroy(ix);
}

// Cancelling from the first progress call leaves the index as it was, still on this thread only.
TEST(CApiThreads, index_add_batch_without_threads_cancels_on_the_calling_thread) {
  Signatures lib;
  struct Cancel {
    std::thread::id thread;
    int calls = 0;
    static int32_t callback(void* user, double, const char*) {
      auto* c = static_cast<Cancel*>(user);
      c->thread = std::this_thread::get_id();
      ++c->calls;
      return 1;
    }
  } cancel;
  tm_index_options o;
  tm_index_options_init(&o, sizeof o);
  o.progress = Cancel::callback;
  o.progress_user_data = &cancel;
  tm_index* ix = nullptr;
  ASSERT_EQ(tm_index_create(lib.ctx, &o, &ix), TM_OK);
  EXPECT_EQ(tm_index_add_batch(lib.ctx, ix, lib.ids.data(), lib.sigs.data(), lib.sigs.size()), TM_ERROR_CANCELLED);
  EXPECT_EQ(cancel.calls, 1);
  EXPECT_EQ(cancel.thread, std::this_thread::get_id());
  size_t n = 99;
  ASSERT_EQ(tm_index_size(lib.ctx, ix, &n), TM_OK);
  EXPECT_EQ(n, 0u);
  tm_index_destroy(ix);
}

// The documented contract of tm_index_options.progress: the index keeps the function pointer and
// user data (not the options struct) until tm_index_destroy, and every later add_batch calls it on
// the calling thread, also when num_threads asks for build threads.
TEST(CApiThreads, index_keeps_progress_for_later_add_batch_on_the_calling_thread) {
  Signatures lib;
  ProgressRecord record;
  tm_index* ix = nullptr;
  {
    tm_index_options o;
    tm_index_options_init(&o, sizeof o);
    o.num_threads = 2;
    o.progress = ProgressRecord::callback;
    o.progress_user_data = &record;
    ASSERT_EQ(tm_index_create(lib.ctx, &o, &ix), TM_OK);
    std::memset(&o, 0xab, sizeof o);  // the options struct is not kept
  }
  const size_t half = lib.sigs.size() / 2;
  ASSERT_EQ(tm_index_add_batch(lib.ctx, ix, lib.ids.data(), lib.sigs.data(), half), TM_OK)
      << tm_context_last_error(lib.ctx);
  const size_t first_calls = record.threads.size();
  EXPECT_GE(first_calls, 1u);
  ASSERT_EQ(tm_index_add_batch(lib.ctx, ix, lib.ids.data() + half, lib.sigs.data() + half, lib.sigs.size() - half),
            TM_OK)
      << tm_context_last_error(lib.ctx);
  EXPECT_GT(record.threads.size(), first_calls);
  for (size_t i = 0; i < record.threads.size(); ++i)
    EXPECT_EQ(record.threads[i], std::this_thread::get_id()) << "progress call " << i;
  EXPECT_EQ(record.fractions.back(), 1.0);
  tm_index_destroy(ix);
}
