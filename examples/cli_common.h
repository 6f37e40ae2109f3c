// What the command-line tool's files share: the one-line error report, --help detection and the
// progress bar (shown only on a terminal).
#pragma once

#include "topomatch.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

namespace cli {

// "topomatch: WHAT: MESSAGE (STATUS)" on stderr; returns the exit code for a failed call.
inline int fail(tm_context* ctx, tm_status st, const std::string& what) {
  std::fprintf(stderr, "topomatch: %s: %s (%s)\n", what.c_str(), tm_context_last_error(ctx), tm_status_string(st));
  return 2;
}

inline bool has_help(int argc, char** argv) {
  for (int i = 0; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) return true;
  return false;
}

struct Progress {
  bool enabled = isatty(2) != 0;
  void show(size_t done, size_t total, const std::string& what) const {
    if (!enabled) return;
    const int width = 30;
    const int filled = total ? static_cast<int>(width * done / total) : width;
    std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu %-30.30s", filled, "##############################", width - filled, "",
                 done, total, what.c_str());
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
};

}  // namespace cli
