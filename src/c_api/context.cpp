// The context: its options and log, and the per-thread error store behind report() and
// tm_context_last_error.
#include "c_api/api.h"

#include <atomic>
#include <cstdarg>
#include <cstdio>

using namespace topomatch::capi;

namespace {

// The error path allocates nothing and takes no lock: each thread keeps, in fixed buffers, the last
// message of each of the last kErrorSlots contexts it used (a context is known by an id never
// reused, so a new context at a freed one's address starts empty), and the message of its last
// failed call without a context. Longer messages are cut to kMessageBytes - 1 bytes.
constexpr size_t kMessageBytes = 1024;
constexpr size_t kErrorSlots = 8;

struct ErrorSlot {
  uint64_t context;  // 0: free
  uint64_t used;     // the thread's clock at its last use
  char message[kMessageBytes];
};

struct ThreadErrors {
  ErrorSlot slots[kErrorSlots];
  uint64_t clock;
  char no_context[kMessageBytes];
};

thread_local ThreadErrors t_errors;  // trivial, so zero-initialised without a constructor or guard
std::atomic<uint64_t> g_next_context_id{1};

ErrorSlot* find_slot(uint64_t context) noexcept {
  for (ErrorSlot& s : t_errors.slots)
    if (s.context == context) return &s;
  return nullptr;
}

// The calling thread's slot for a context, taking the least recently used one if it has none.
ErrorSlot& claim_slot(uint64_t context) noexcept {
  ErrorSlot* slot = find_slot(context);
  if (!slot) {
    slot = &t_errors.slots[0];
    for (ErrorSlot& s : t_errors.slots)
      if (s.used < slot->used) slot = &s;
    slot->context = context;
    slot->message[0] = '\0';
  }
  slot->used = ++t_errors.clock;
  return *slot;
}

// Set by hold_log on a thread while it describes one mesh of a batch.
thread_local std::vector<HeldLog>* t_held_log = nullptr;

tm_context_options context_defaults() {
  tm_context_options o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.log_level = TM_LOG_WARNING;
  return o;
}

}  // namespace

void tm_context_s::clear_error() const noexcept {
  if (ErrorSlot* s = find_slot(id)) s->message[0] = '\0';
}

void tm_context_s::log(int32_t level, const char* message) const noexcept {
  if (!logs(level)) return;
  if (t_held_log) {
    try {
      t_held_log->push_back({level, message});
    } catch (...) {  // out of memory: the line is lost, the call goes on
    }
    return;
  }
  options.log_callback(options.log_user_data, level, message);
}

namespace topomatch::capi {

void hold_log(std::vector<HeldLog>* lines) noexcept {
  t_held_log = lines;
}

void clear_no_context_error() noexcept {
  t_errors.no_context[0] = '\0';
}

__attribute__((format(printf, 3, 4))) tm_status report(const tm_context* ctx, tm_status status, const char* format,
                                                       ...) noexcept {
  char* message = ctx ? claim_slot(ctx->id).message : t_errors.no_context;
  va_list args;
  va_start(args, format);
  std::vsnprintf(message, kMessageBytes, format, args);
  va_end(args);
  if (ctx && ctx->logs(TM_LOG_ERROR)) {
    char line[kMessageBytes + 40];
    std::snprintf(line, sizeof line, "%s: %s", tm_status_string(status), message);
    ctx->log(TM_LOG_ERROR, line);
  }
  return status;
}

tm_status report_exception(const tm_context* ctx) noexcept {
  try {
    throw;
  } catch (const tp::Error& e) {
    return report(ctx, static_cast<tm_status>(e.code()), "%s", e.what());
  } catch (const std::bad_alloc&) {
    return report(ctx, TM_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::length_error& e) {
    return report(ctx, TM_ERROR_OUT_OF_MEMORY, "allocation too large: %s", e.what());
  } catch (const std::exception& e) {
    return report(ctx, TM_ERROR_INTERNAL, "internal error: %s", e.what());
  } catch (...) {
    return report(ctx, TM_ERROR_INTERNAL, "internal error: unknown exception");
  }
}

}  // namespace topomatch::capi

extern "C" {

tm_status tm_context_options_init(tm_context_options* options, size_t struct_size) noexcept {
  TM_API_BEGIN(nullptr)
  return write_defaults(options, struct_size, context_defaults(), "tm_context_options");
  TM_API_END(nullptr)
}

tm_status tm_context_create(const tm_context_options* options, tm_context** out_context) noexcept {
  TM_API_BEGIN(nullptr)
  TM_REQUIRE(nullptr, out_context, "out_context is NULL");
  *out_context = nullptr;
  tm_context_options o = context_defaults();
  TM_REQUIRE(nullptr, read_options(options, o),
             "tm_context_options.struct_size is below the first release's (use tm_context_options_init)");
  *out_context = new tm_context_s(o, g_next_context_id.fetch_add(1, std::memory_order_relaxed));
  return TM_OK;
  TM_API_END(nullptr)
}

void tm_context_destroy(tm_context* context) noexcept {
  delete context;
}

const char* tm_context_last_error(const tm_context* context) noexcept {
  if (!context) return t_errors.no_context;
  const ErrorSlot* s = find_slot(context->id);
  return s ? s->message : "";
}

}  // extern "C"
