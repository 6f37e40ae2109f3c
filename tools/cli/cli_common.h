// What the command-line tool's files share: JSON strings, the one-line error report (text, or a
// JSON object on stderr with --json), --help detection, the exit codes and the progress bar
// (shown only on a terminal).
#pragma once

#include "topomatch.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace cli {

// Exit codes, the same for every command (listed in `topomatch --help`).
constexpr int kExitOk = 0;
constexpr int kExitUsage = 1;   // unknown command or option, missing or malformed argument
constexpr int kExitFailed = 2;  // the operation failed: unreadable input, invalid mesh, I/O, ...

// --json given anywhere after the command: results as JSON on stdout, errors as JSON on stderr.
// Set once by main before the command runs.
// --method NAME -> signature kind, from the kinds the library reports (tm_signature_kind_get_info);
// false for a name it does not have.
inline bool parse_method(const std::string& name, tm_signature_kind* kind) {
  for (tm_signature_kind k = 0; k < 64; ++k) {
    tm_signature_kind_info info;
    std::memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    if (tm_signature_kind_get_info(k, &info) == TM_OK && name == info.name) {
      *kind = k;
      return true;
    }
  }
  return false;
}

// The kind's --method name ("heat", "bdla", ...), or "unknown".
inline const char* kind_name(tm_signature_kind kind) {
  tm_signature_kind_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  return tm_signature_kind_get_info(kind, &info) == TM_OK ? info.name : "unknown";
}

inline bool& json_mode() {
  static bool on = false;
  return on;
}

// The options of any subcommand that take a value: main's scan for --json skips their values, so
// "-o --json" names an output file instead of switching JSON mode on.
inline bool takes_value(const char* option) {
  // clang-format off
  static const char* const kWithValue[] = {
      "-o", "-k", "--alpha", "--baseline", "--classes", "--curves", "--eigenpairs", "--first-id",
      "--from-matrix", "--heat-exponent", "--heat-max-time", "--heat-min-time", "--heat-quantiles",
      "--heat-times", "--html", "--html-hits", "--leaf", "--limb-scale", "--matrix", "--method",
      "--mrg-resolution", "--noise", "--out", "--proxy", "--radius", "--rerank", "--rerank-alpha",
      "--rerank-iterations", "--rerank-k", "--rerank-k2", "--rerank-lambda", "--rerank-list", "--resolution",
      "--seed", "--seeds", "--spectrum", "--spectrum-weight", "--threads"};
  // clang-format on
  for (const char* o : kWithValue)
    if (!std::strcmp(option, o)) return true;
  return false;
}

// True when --json is one of the options in argv[first..argc): not when it is an option's value.
inline bool json_requested(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) return true;
    if (takes_value(argv[i])) ++i;
  }
  return false;
}

// s as a JSON string literal (RFC 8259): quote, backslash and control characters escaped; valid
// UTF-8 passed through as is; a byte that is not part of valid UTF-8 (a Latin-1 file name, say)
// becomes U+FFFD, so the output always parses.
inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const size_t n = s.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = p[i];
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
      ++i;
    } else if (c < 0x20) {
      static const char* const kShort[] = {"b", "t", "n", nullptr, "f", "r"};  // 0x08..0x0d
      if (c >= 0x08 && c <= 0x0d && kShort[c - 0x08]) {
        out += '\\';
        out += kShort[c - 0x08];
      } else {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        out += buf;
      }
      ++i;
    } else if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
    } else {
      // The length of a well-formed UTF-8 sequence starting here (Unicode Table 3-7), else 0.
      size_t len = 0;
      const auto cont = [&](size_t k, unsigned char lo, unsigned char hi) {
        return i + k < n && p[i + k] >= lo && p[i + k] <= hi;
      };
      if (c >= 0xc2 && c <= 0xdf && cont(1, 0x80, 0xbf)) {
        len = 2;
      } else if (c >= 0xe0 && c <= 0xef) {
        const unsigned char lo = c == 0xe0 ? 0xa0 : 0x80, hi = c == 0xed ? 0x9f : 0xbf;  // no overlongs, surrogates
        if (cont(1, lo, hi) && cont(2, 0x80, 0xbf)) len = 3;
      } else if (c >= 0xf0 && c <= 0xf4) {
        const unsigned char lo = c == 0xf0 ? 0x90 : 0x80, hi = c == 0xf4 ? 0x8f : 0xbf;  // at most U+10FFFF
        if (cont(1, lo, hi) && cont(2, 0x80, 0xbf) && cont(3, 0x80, 0xbf)) len = 4;
      }
      if (len) {
        out.append(s, i, len);
        i += len;
      } else {
        out += "\\ufffd";
        ++i;
      }
    }
  }
  return out + "\"";
}

// One error, on stderr: "topomatch: MESSAGE", or with --json {"error": MESSAGE, "status": STATUS}.
inline void report(const std::string& message, const char* status) {
  if (json_mode()) {
    std::fprintf(stderr, "{\"error\":%s,\"status\":%s}\n", json_string(message).c_str(), json_string(status).c_str());
  } else {
    std::fprintf(stderr, "topomatch: %s\n", message.c_str());
  }
  std::fflush(stderr);
}

// A failed library call: "WHAT: MESSAGE (STATUS)"; returns kExitFailed.
inline int fail(tm_context* ctx, tm_status st, const std::string& what) {
  const std::string message = what + ": " + tm_context_last_error(ctx);
  if (json_mode()) {
    report(message, tm_status_string(st));
  } else {
    report(message + " (" + tm_status_string(st) + ")", nullptr);
  }
  return kExitFailed;
}

// A failure outside the library (a folder that cannot be read, a file that cannot be written).
inline int fail(const std::string& message, tm_status st = TM_ERROR_IO) {
  report(message, tm_status_string(st));
  return kExitFailed;
}

// A usage error: the message, then (in text mode) the command's usage; returns kExitUsage. With an
// empty message only the usage is printed (text) or "missing arguments" (JSON).
inline int usage_error(const std::string& message, const char* usage) {
  if (json_mode()) {
    report((message.empty() ? std::string("missing arguments") : message) + " (see --help)",
           tm_status_string(TM_ERROR_INVALID_ARGUMENT));
  } else {
    if (!message.empty()) std::fprintf(stderr, "topomatch: %s\n", message.c_str());
    std::fprintf(stderr, "%s", usage);
  }
  return kExitUsage;
}

// Numbers on the command line: the whole argument must be one (strtoul and strtod alone read
// "abc" as 0 and "5x" as 5, silently). False for anything else; ranges are the library's to check.
inline bool parse_u64(const char* text, uint64_t& out) {
  if (!text || !std::isdigit(static_cast<unsigned char>(text[0]))) return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (errno == ERANGE || *end != '\0') return false;
  out = v;
  return true;
}

inline bool parse_u32(const char* text, uint32_t& out) {
  uint64_t v = 0;
  if (!parse_u64(text, v) || v > UINT32_MAX) return false;
  out = static_cast<uint32_t>(v);
  return true;
}

inline bool parse_real(const char* text, double& out) {
  if (!text || !*text || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0') return false;
  out = v;
  return true;
}

// The usage error of an option whose value is not a number.
inline int bad_number(const std::string& option, const char* text, const char* usage) {
  return usage_error(option + " needs a number, not '" + text + "'", usage);
}

// mkdir -p without a shell (paths may hold quotes): false with errno set on failure.
inline bool make_directories(const std::string& path) {
  struct stat st;
  for (size_t at = 1; at <= path.size(); ++at) {
    if (at != path.size() && path[at] != '/') continue;
    const std::string prefix = path.substr(0, at);
    if (::mkdir(prefix.c_str(), 0777) != 0 && errno != EEXIST) return false;
  }
  if (::stat(path.c_str(), &st) != 0) return false;
  if (!S_ISDIR(st.st_mode)) {
    errno = ENOTDIR;
    return false;
  }
  return true;
}

// One CSV record split into its fields (RFC 4180: fields may be double-quoted, with "" for a quote
// and commas inside); false for an unterminated quote.
inline bool split_csv(const std::string& line, std::vector<std::string>& fields) {
  fields.assign(1, std::string());
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return !quoted;
}

struct LabelledModel {
  std::string path;   // as written in labels.csv, relative to its folder
  std::string label;  // the class
};

// DIR/labels.csv: a header naming its columns, then one model per line. The path is the column
// named "file" or "path", the class the one named "class"; without those names the first and second
// columns. Further columns (a pose, a subject) are ignored. Blank lines are skipped; a line with
// too few fields, an empty path or class, or an unterminated quote is an error naming the line.
// False with `error` set when the file cannot be read or a line is bad.
inline bool read_labels(const std::string& dir, std::vector<LabelledModel>& out, std::string& error) {
  const std::string name = dir + "/labels.csv";
  std::ifstream in(name);
  if (!in) {
    error = "cannot read " + name;
    return false;
  }
  std::string line;
  std::vector<std::string> fields;
  if (!std::getline(in, line)) {
    error = name + " is empty (a header line file,class is expected)";
    return false;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (!split_csv(line, fields)) {
    error = name + ":1: unterminated quote";
    return false;
  }
  size_t path_col = 0, class_col = 1;
  bool named_path = false, named_class = false;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (!named_path && (fields[i] == "file" || fields[i] == "path")) path_col = i, named_path = true;
    if (!named_class && fields[i] == "class") class_col = i, named_class = true;
  }
  if (path_col == class_col) {
    error = name + ":1: the header names no separate path and class columns";
    return false;
  }
  out.clear();
  for (size_t number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string where = name + ":" + std::to_string(number) + ": ";
    if (!split_csv(line, fields)) {
      error = where + "unterminated quote";
      return false;
    }
    if (fields.size() <= std::max(path_col, class_col)) {
      error = where + "expected at least " + std::to_string(std::max(path_col, class_col) + 1) + " fields, found " +
              std::to_string(fields.size());
      return false;
    }
    if (fields[path_col].empty() || fields[class_col].empty()) {
      error = where + "empty path or class";
      return false;
    }
    out.push_back({fields[path_col], fields[class_col]});
  }
  return true;
}

inline bool has_help(int argc, char** argv) {
  for (int i = 0; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) return true;
  return false;
}

// A progress bar on stderr, only when stderr is a terminal (never into a pipe, file or log).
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
  // Ends a partly drawn bar before an error line.
  void interrupt() const {
    if (enabled) std::fprintf(stderr, "\n");
  }
};

}  // namespace cli
