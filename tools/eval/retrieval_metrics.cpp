#include "eval/retrieval_metrics.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>

#include "core/error.h"

namespace topomatch {

namespace {

constexpr size_t kPrLevels = 20;
constexpr size_t kMaxJsonBytes = size_t(64) << 20;
constexpr int kMaxJsonDepth = 256;

}  // namespace

std::vector<double> precision_recall_levels() {
  // numpy.linspace(start, stop, num): y = arange(num) * ((stop - start) / (num - 1)) + start, y[-1] = stop.
  const double start = 0.05, stop = 1.0;
  const double step = (stop - start) / static_cast<double>(kPrLevels - 1);
  std::vector<double> levels(kPrLevels);
  for (size_t i = 0; i < kPrLevels; ++i) {
    const double scaled = static_cast<double>(i) * step;  // two roundings, as numpy (no fused multiply-add)
    levels[i] = scaled + start;
  }
  levels.back() = stop;
  return levels;
}

double round_like_numpy(double x, int decimals) {
  if (decimals >= 0) {
    const double f = std::pow(10.0, decimals);
    return std::nearbyint(x * f) / f;
  }
  const double f = std::pow(10.0, -decimals);
  return std::nearbyint(x / f) * f;
}

RetrievalScores evaluate_retrieval(const std::vector<double>& distances, const std::vector<std::string>& labels,
                                   const RetrievalOptions& options) {
  const size_t n_all = labels.size();
  if (n_all == 0) fail(ErrorCode::kInvalidArgument, "retrieval evaluation needs at least one model");
  if (distances.size() % n_all != 0 || distances.size() / n_all != n_all) {
    fail(ErrorCode::kInvalidArgument, "distance matrix has " + std::to_string(distances.size()) +
                                          " entries, expected " + std::to_string(n_all) + " x " +
                                          std::to_string(n_all));
  }
  if (options.e_cut == 0) fail(ErrorCode::kInvalidArgument, "e_cut must be at least 1");

  // Class restriction: keep the models of the requested classes, in their original order.
  std::vector<size_t> keep;
  if (options.classes.empty()) {
    keep.resize(n_all);
    std::iota(keep.begin(), keep.end(), size_t(0));
  } else {
    const std::set<std::string> present(labels.begin(), labels.end());
    for (const std::string& c : options.classes) {
      if (!present.count(c)) fail(ErrorCode::kInvalidArgument, "class '" + c + "' is not among the labels");
    }
    const std::set<std::string> wanted(options.classes.begin(), options.classes.end());
    for (size_t i = 0; i < n_all; ++i) {
      if (wanted.count(labels[i])) keep.push_back(i);
    }
  }
  const size_t n = keep.size();

  RetrievalScores out;
  out.queries = n;
  std::map<std::string, size_t> class_index;
  for (size_t i : keep) class_index.emplace(labels[i], 0);
  for (auto& [name, idx] : class_index) {
    idx = out.classes.size();
    out.classes.push_back(name);
  }
  std::vector<size_t> cls(n);
  for (size_t a = 0; a < n; ++a) cls[a] = class_index[labels[keep[a]]];
  out.per_class.resize(out.classes.size());
  for (size_t c = 0; c < out.classes.size(); ++c) {
    out.per_class[c].label = out.classes[c];
    out.per_class[c].precision.assign(kPrLevels, 0.0);
  }
  for (size_t a = 0; a < n; ++a) ++out.per_class[cls[a]].size;

  for (size_t a = 0; a < n; ++a) {
    for (size_t b = 0; b < n; ++b) {
      if (a != b && std::isnan(distances[keep[a] * n_all + keep[b]])) {
        fail(ErrorCode::kNonFinite,
             "distance from model " + std::to_string(keep[a]) + " to model " + std::to_string(keep[b]) + " is NaN");
      }
    }
  }

  const std::vector<double> levels = precision_recall_levels();
  // disc[i] = 1 / log2(i + 1) for i >= 1, disc[0] = 1 (the reference's DCG weights).
  std::vector<double> disc(n > 0 ? n - 1 : 0);
  for (size_t i = 0; i < disc.size(); ++i) disc[i] = i == 0 ? 1.0 : 1.0 / std::log2(static_cast<double>(i + 1));

  std::vector<double> pr_sum(kPrLevels, 0.0);
  std::vector<size_t> order;
  std::vector<size_t> relevant_at;  // ranks (0-based) of the relevant results
  order.reserve(n);
  for (size_t q = 0; q < n; ++q) {
    const double* row = distances.data() + keep[q] * n_all;
    order.clear();
    for (size_t b = 0; b < n; ++b) {
      if (b != q) order.push_back(b);
    }
    // Stable: equal distances keep index order, as argsort(kind="stable").
    std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return row[keep[x]] < row[keep[y]]; });
    relevant_at.clear();
    for (size_t i = 0; i < order.size(); ++i) {
      if (cls[order[i]] == cls[q]) relevant_at.push_back(i);
    }
    const size_t k = relevant_at.size();
    ClassScores& pc = out.per_class[cls[q]];
    if (k == 0) {
      ++out.unanswerable;
      continue;
    }
    const double kd = static_cast<double>(k);
    const auto found_before = [&](size_t cut) {  // relevant results among the first 'cut'
      return static_cast<double>(std::lower_bound(relevant_at.begin(), relevant_at.end(), cut) - relevant_at.begin());
    };
    const double nn = relevant_at[0] == 0 ? 1.0 : 0.0;
    const double ft = found_before(k) / kd;
    const double st = found_before(2 * k) / kd;
    double e = 0;
    const double r = found_before(options.e_cut);
    if (r > 0) {
      const double p_ = r / static_cast<double>(options.e_cut), r_ = r / kd;
      e = 2.0 / (1.0 / p_ + 1.0 / r_);
    }
    double gain = 0, ideal = 0;
    for (size_t i : relevant_at) gain += disc[i];
    for (size_t i = 0; i < k; ++i) ideal += disc[i];
    const double dcg = gain / ideal;

    out.nn += nn;
    out.ft += ft;
    out.st += st;
    out.e += e;
    out.dcg += dcg;
    pc.nn += nn;
    pc.ft += ft;
    pc.st += st;
    pc.e += e;
    pc.dcg += dcg;
    for (size_t j = 0; j < kPrLevels; ++j) {
      // ceil(r k - 1e-9) relevant results needed; they are in hand at rank relevant_at[need - 1] + 1.
      const double need = std::ceil(levels[j] * kd - 1e-9);
      const size_t need_i = static_cast<size_t>(need);  // 1..k: levels in (0, 1] and k >= 1
      const double pos = static_cast<double>(relevant_at[need_i - 1] + 1);
      pr_sum[j] += need / pos;
      pc.precision[j] += need / pos;
    }
  }

  const double nd = static_cast<double>(n);
  out.nn /= nd;
  out.ft /= nd;
  out.st /= nd;
  out.e /= nd;
  out.dcg /= nd;
  out.recall.resize(kPrLevels);
  out.precision.resize(kPrLevels);
  for (size_t j = 0; j < kPrLevels; ++j) {
    out.recall[j] = round_like_numpy(levels[j], 2);
    out.precision[j] = pr_sum[j] / nd;
  }
  for (ClassScores& pc : out.per_class) {
    const double s = static_cast<double>(pc.size);
    pc.nn /= s;
    pc.ft /= s;
    pc.st /= s;
    pc.e /= s;
    pc.dcg /= s;
    for (double& p : pc.precision) p /= s;
  }
  return out;
}

NamedCurve precision_recall_curve(const RetrievalScores& scores, const std::string& name) {
  return NamedCurve{name, scores.recall, scores.precision};
}

// ---------------------------------------------------------------------------------------------------
// A minimal JSON reader (RFC 8259) for the baselines' small fixed-structure files: no JSON library is
// available in Debian's set we depend on, and a full DOM is not needed.

namespace {

struct JsonValue {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = Kind::kNull;
  double number = 0;
  std::string string;
  std::vector<JsonValue> array;
  std::vector<std::pair<std::string, JsonValue>> object;

  const JsonValue* member(const std::string& key) const {
    for (const auto& [k, v] : object) {
      if (k == key) return &v;
    }
    return nullptr;
  }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : s_(text) {}

  JsonValue parse_document() {
    JsonValue v = parse_value(0);
    skip_space();
    if (i_ != s_.size()) error("trailing characters after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    fail(ErrorCode::kMalformed, "baseline JSON: " + what + " at byte " + std::to_string(i_));
  }

  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }

  bool consume(const char* word) {
    const size_t len = std::char_traits<char>::length(word);
    if (s_.compare(i_, len, word) == 0) {
      i_ += len;
      return true;
    }
    return false;
  }

  JsonValue parse_value(int depth) {
    if (depth > kMaxJsonDepth) fail(ErrorCode::kLimitExceeded, "baseline JSON nests too deeply");
    skip_space();
    if (i_ >= s_.size()) error("unexpected end of input");
    JsonValue v;
    const char ch = s_[i_];
    if (ch == '{') {
      v.kind = JsonValue::Kind::kObject;
      ++i_;
      skip_space();
      if (i_ < s_.size() && s_[i_] == '}') {
        ++i_;
        return v;
      }
      for (;;) {
        skip_space();
        if (i_ >= s_.size() || s_[i_] != '"') error("expected a member name");
        std::string key = parse_string();
        skip_space();
        if (i_ >= s_.size() || s_[i_] != ':') error("expected ':'");
        ++i_;
        JsonValue member = parse_value(depth + 1);
        v.object.emplace_back(std::move(key), std::move(member));
        skip_space();
        if (i_ < s_.size() && s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (i_ < s_.size() && s_[i_] == '}') {
          ++i_;
          return v;
        }
        error("expected ',' or '}'");
      }
    }
    if (ch == '[') {
      v.kind = JsonValue::Kind::kArray;
      ++i_;
      skip_space();
      if (i_ < s_.size() && s_[i_] == ']') {
        ++i_;
        return v;
      }
      for (;;) {
        v.array.push_back(parse_value(depth + 1));
        skip_space();
        if (i_ < s_.size() && s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (i_ < s_.size() && s_[i_] == ']') {
          ++i_;
          return v;
        }
        error("expected ',' or ']'");
      }
    }
    if (ch == '"') {
      v.kind = JsonValue::Kind::kString;
      v.string = parse_string();
      return v;
    }
    if (consume("true") || consume("false")) {
      v.kind = JsonValue::Kind::kBool;
      return v;
    }
    if (consume("null")) return v;
    // Python's json.dump writes NaN / Infinity for non-finite floats; accept them as numbers.
    if (consume("NaN")) {
      v.kind = JsonValue::Kind::kNumber;
      v.number = std::nan("");
      return v;
    }
    if (consume("Infinity")) {
      v.kind = JsonValue::Kind::kNumber;
      v.number = HUGE_VAL;
      return v;
    }
    if (consume("-Infinity")) {
      v.kind = JsonValue::Kind::kNumber;
      v.number = -HUGE_VAL;
      return v;
    }
    v.kind = JsonValue::Kind::kNumber;
    v.number = parse_number();
    return v;
  }

  double parse_number() {
    // Grammar check first (from_chars alone would accept "1." or leading '+'/'0's differently).
    const size_t begin = i_;
    size_t j = i_;
    if (j < s_.size() && s_[j] == '-') ++j;
    const auto digits = [&] {
      const size_t d0 = j;
      while (j < s_.size() && s_[j] >= '0' && s_[j] <= '9') ++j;
      return j - d0;
    };
    if (j >= s_.size() || !(s_[j] >= '0' && s_[j] <= '9')) error("expected a value");
    if (s_[j] == '0') {
      ++j;
    } else {
      digits();
    }
    if (j < s_.size() && s_[j] == '.') {
      ++j;
      if (digits() == 0) error("expected digits after '.'");
    }
    if (j < s_.size() && (s_[j] == 'e' || s_[j] == 'E')) {
      ++j;
      if (j < s_.size() && (s_[j] == '+' || s_[j] == '-')) ++j;
      if (digits() == 0) error("expected exponent digits");
    }
    double value = 0;
    const auto res = std::from_chars(s_.data() + begin, s_.data() + j, value);
    if (res.ec == std::errc::result_out_of_range) {
      value = s_[begin] == '-' ? -HUGE_VAL : HUGE_VAL;  // 1e999: take it as infinite, as Python does
    } else if (res.ec != std::errc() || res.ptr != s_.data() + j) {
      error("bad number");
    }
    i_ = j;
    return value;
  }

  std::string parse_string() {
    ++i_;  // opening quote
    std::string out;
    while (i_ < s_.size()) {
      const char ch = s_[i_++];
      if (ch == '"') return out;
      if (static_cast<unsigned char>(ch) < 0x20) error("control character in a string");
      if (ch != '\\') {
        out += ch;
        continue;
      }
      if (i_ >= s_.size()) break;
      const char esc = s_[i_++];
      switch (esc) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          if (s_.size() - i_ < 4) error("truncated \\u escape");
          unsigned code = 0;
          for (int d = 0; d < 4; ++d) {
            const char h = s_[i_++];
            code <<= 4;
            if (h >= '0' && h <= '9')
              code |= unsigned(h - '0');
            else if (h >= 'a' && h <= 'f')
              code |= unsigned(h - 'a' + 10);
            else if (h >= 'A' && h <= 'F')
              code |= unsigned(h - 'A' + 10);
            else
              error("bad \\u escape");
          }
          // Method names are ASCII in practice; write the code unit as UTF-8 (surrogates unpaired).
          if (code < 0x80) {
            out += static_cast<char>(code);
          } else if (code < 0x800) {
            out += static_cast<char>(0xC0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code & 0x3F));
          }
          break;
        }
        default:
          error("bad escape");
      }
    }
    error("unterminated string");
  }

  const std::string& s_;
  size_t i_ = 0;
};

double number_member(const JsonValue& method, const char* key, const std::string& name) {
  const JsonValue* v = method.member(key);
  if (!v) return std::nan("");  // a figure may be missing; the curve is what matters
  if (v->kind != JsonValue::Kind::kNumber) {
    fail(ErrorCode::kMalformed, std::string("baseline JSON: ") + name + "." + key + " is not a number");
  }
  return v->number;
}

}  // namespace

std::vector<BaselineScores> parse_baseline_scores(const std::string& json_text) {
  if (json_text.size() > kMaxJsonBytes) fail(ErrorCode::kLimitExceeded, "baseline JSON is larger than 64 MiB");
  const JsonValue root = JsonParser(json_text).parse_document();
  if (root.kind != JsonValue::Kind::kObject) fail(ErrorCode::kMalformed, "baseline JSON: top level is not an object");
  std::vector<BaselineScores> out;
  for (const auto& [name, method] : root.object) {
    if (method.kind != JsonValue::Kind::kObject) continue;
    const JsonValue* pr = method.member("PR");
    if (!pr) continue;  // e.g. "seconds_per_mesh"
    if (pr->kind != JsonValue::Kind::kArray)
      fail(ErrorCode::kMalformed, "baseline JSON: " + name + ".PR is not an array");
    BaselineScores s;
    s.method = name;
    s.nn = number_member(method, "NN", name);
    s.ft = number_member(method, "FT", name);
    s.st = number_member(method, "ST", name);
    s.e = number_member(method, "E", name);
    s.dcg = number_member(method, "DCG", name);
    s.curve.name = name;
    for (const JsonValue& point : pr->array) {
      if (point.kind != JsonValue::Kind::kArray || point.array.size() != 2 ||
          point.array[0].kind != JsonValue::Kind::kNumber || point.array[1].kind != JsonValue::Kind::kNumber) {
        fail(ErrorCode::kMalformed, "baseline JSON: " + name + ".PR holds something other than [recall, precision]");
      }
      s.curve.recall.push_back(point.array[0].number);
      s.curve.precision.push_back(point.array[1].number);
    }
    out.push_back(std::move(s));
  }
  if (out.empty()) fail(ErrorCode::kMalformed, "baseline JSON: no method with a \"PR\" curve");
  return out;
}

std::vector<BaselineScores> read_baseline_scores(const std::string& json_path) {
  std::ifstream in(json_path, std::ios::binary);
  if (!in) fail(ErrorCode::kIo, "cannot open baseline JSON '" + json_path + "'");
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxJsonBytes)
      fail(ErrorCode::kLimitExceeded, "baseline JSON '" + json_path + "' is larger than 64 MiB");
  }
  if (in.bad()) fail(ErrorCode::kIo, "error reading baseline JSON '" + json_path + "'");
  return parse_baseline_scores(text);
}

std::vector<NamedCurve> read_baseline_curves(const std::string& json_path) {
  std::vector<NamedCurve> curves;
  for (BaselineScores& s : read_baseline_scores(json_path)) curves.push_back(std::move(s.curve));
  return curves;
}

}  // namespace topomatch
