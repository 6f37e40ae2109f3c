#include "signature/signature_io.h"

#include "core/byte_io.h"
#include "core/checksum.h"
#include "core/error.h"
#include "signature/d2_distribution.h"
#include "signature/heat_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace topomatch {
namespace {

constexpr char kMagic[4] = {'T', 'M', 'S', 'G'};
constexpr uint16_t kByteOrderMark = 0x0102;

uint16_t quantize_unit(double x) {
  if (!(x > 0)) return 0;  // also NaN
  if (x >= 1) return 65535;
  return static_cast<uint16_t>(std::lround(x * 65535.0));
}
double dequantize_unit(uint16_t q) {
  return q / 65535.0;
}

// GCC 12's SLP vectoriser dropped two of the three double->float->double round trips of a
// position when this was inlined into the loop (caught by the round-trip test at -O2/-O3; fine
// with -fno-tree-slp-vectorize and with clang), so the rounding stays out of line.
[[gnu::noinline]] double to_float_precision(double x) {
  return static_cast<double>(static_cast<float>(x));
}

}  // namespace

namespace {

// kReeb: the finest level's area shares become multiples of 2^-32 that sum to exactly 1 (the
// rounding residual goes to the largest node), so the rebuilt levels' shares are exact binary
// fractions and the saved f64 reproduces them bit for bit; mu extents and positions become floats.
// The coarser levels are then rebuilt from the rounded finest level, as the loader does.
void quantize_reeb(Signature& s) {
  if (s.reeb.levels.empty()) return;
  std::vector<ReebFinestNode> finest = reeb_finest_nodes(s.reeb);
  constexpr double kUnit = 4294967296.0;  // 2^32
  int64_t sum = 0;
  size_t largest = 0;
  std::vector<int64_t> q(finest.size());
  for (size_t i = 0; i < finest.size(); ++i) {
    q[i] = std::llround(std::min(1.0, std::max(0.0, finest[i].area)) * kUnit);
    sum += q[i];
    if (q[i] > q[largest]) largest = i;
  }
  q[largest] = std::max<int64_t>(0, q[largest] + (static_cast<int64_t>(kUnit) - sum));
  for (size_t i = 0; i < finest.size(); ++i) {
    ReebFinestNode& n = finest[i];
    n.area = static_cast<double>(q[i]) / kUnit;
    n.mu_min = to_float_precision(n.mu_min);
    n.mu_max = to_float_precision(n.mu_max);
    for (double& x : n.position) x = to_float_precision(x);
  }
  const std::vector<std::pair<uint32_t, uint32_t>> edges = s.reeb.levels.back().edges;
  s.reeb = reeb_graph_from_finest(s.reeb.resolution, std::move(finest), edges);
}

}  // namespace

void quantize_signature(Signature& s) {
  for (TopologicalString& t : s.strings) {
    for (double& x : t.position) x = to_float_precision(x);
    for (double& x : t.sdf) x = to_float_precision(x);
    t.geodesic_sum = std::min(1.0, std::max(0.0, t.geodesic_sum));
  }
  if (s.kind == SignatureKind::kReeb) quantize_reeb(s);
  for (double& x : s.heat) x = to_float_precision(x);
  for (MlsdPoint& p : s.points) {
    for (double& x : p.position) x = to_float_precision(x);
    for (double& x : p.curvature) x = dequantize_unit(quantize_unit(x));
    p.geodesic_sum = std::min(1.0, std::max(0.0, p.geodesic_sum));
  }
  double total = 0;
  for (BdlaFeature& f : s.features) {
    for (double& p : f.position) p = to_float_precision(p);
    for (auto* hist : {&f.k, &f.a, &f.h})
      for (double& x : *hist) x = dequantize_unit(quantize_unit(x));
    f.geodesic_sum = std::min(1.0, std::max(0.0, f.geodesic_sum));
    total += f.weight;
  }
  // Renormalise only when off by more than rounding, so that a second call changes nothing.
  if (total > 0 && std::abs(total - 1.0) > 1e-12)
    for (BdlaFeature& f : s.features) f.weight /= total;
}

namespace {

void write_header(ByteWriter& w, SignatureKind kind, uint32_t bands, uint32_t count, uint16_t version = 1) {
  w.bytes(kMagic, 4);
  w.u16(version);
  w.u16(kByteOrderMark);
  w.u32(static_cast<uint32_t>(kind));
  w.u32(bands);
  w.u32(count);
  w.u32(0);
}

std::string finish(ByteWriter& w) {
  const uint32_t crc = crc32c(reinterpret_cast<const uint8_t*>(w.buffer().data()), w.size());
  w.u32(crc);
  return std::move(w.buffer());
}

// The checks each serialize_* makes before writing, shared with serialized_signature_size so that a
// size query fails exactly when serialising would.
void check_bdla(const std::vector<BdlaFeature>& features) {
  if (features.size() > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature has more than " + std::to_string(kMaxSignatureFeatures) + " features");
}

void check_d2(const Signature& s) {
  if (s.histogram.empty() || s.histogram.size() > kMaxD2Bins)
    fail(ErrorCode::kInvalidArgument, "D2 signature has " + std::to_string(s.histogram.size()) + " bins");
}

void check_mlsd(const Signature& s) {
  if (s.points.empty()) fail(ErrorCode::kInvalidArgument, "MLSD signature has no points");
  if (s.points.size() > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature has more than " + std::to_string(kMaxSignatureFeatures) + " points");
}

// Returns the total node count.
uint32_t check_strings(const std::vector<TopologicalString>& strings) {
  if (strings.empty()) fail(ErrorCode::kInvalidArgument, "strings signature has no strings");
  if (strings.size() > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature has more than " + std::to_string(kMaxSignatureFeatures) + " strings");
  uint64_t nodes = 0;
  for (const TopologicalString& t : strings) {
    if (t.sdf.empty()) fail(ErrorCode::kInvalidArgument, "strings signature has an empty string");
    nodes += t.sdf.size();
  }
  if (nodes > kMaxStringNodes)
    fail(ErrorCode::kLimitExceeded, "signature has more than " + std::to_string(kMaxStringNodes) + " string nodes");
  return static_cast<uint32_t>(nodes);
}

void check_reeb(const ReebGraph& g) {
  if (g.levels.empty() || g.levels.size() != g.resolution + 1 || g.levels.back().nodes.empty())
    fail(ErrorCode::kInvalidArgument, "MRG signature has no graph");
  const ReebLevel& finest = g.levels.back();
  if (finest.nodes.size() > kMaxSignatureFeatures || finest.edges.size() > kMaxReebEdges)
    fail(ErrorCode::kLimitExceeded, "MRG signature has more than " + std::to_string(kMaxSignatureFeatures) + " nodes");
}

void check_heat(const std::vector<double>& heat_times, const std::vector<double>& heat,
                const std::vector<double>& spectrum) {
  const size_t times = heat_times.size();
  if (times == 0 || times > kMaxHeatTimes || heat.empty() || heat.size() % times != 0 ||
      heat.size() / times > kMaxHeatQuantiles)
    fail(ErrorCode::kInvalidArgument,
         "heat signature has " + std::to_string(times) + " times and " + std::to_string(heat.size()) + " values");
  if (spectrum.size() > kMaxHeatSpectrum)
    fail(ErrorCode::kInvalidArgument, "heat signature has " + std::to_string(spectrum.size()) + " eigenvalues");
  for (size_t i = 0; i < spectrum.size(); ++i)
    if (!std::isfinite(spectrum[i]) || !(spectrum[i] >= 0) || (i > 0 && spectrum[i] < spectrum[i - 1]))
      fail(ErrorCode::kInvalidArgument, "heat signature's eigenvalues must be finite, non-negative, ascending");
}

// A fused signature has a heat part when it has heat values or times.
bool fused_has_heat(const Signature& s) {
  if (s.heat.empty() && s.heat_times.empty() && !s.heat_spectrum.empty())
    fail(ErrorCode::kInvalidArgument, "fused signature has a heat spectrum but no heat descriptor");
  return !s.heat.empty() || !s.heat_times.empty();
}

std::string serialize_d2(const Signature& s) {
  check_d2(s);
  ByteWriter w;
  write_header(w, s.kind, static_cast<uint32_t>(s.histogram.size()), 1);
  for (double x : s.histogram) w.f64(x);
  return finish(w);
}

std::string serialize_mlsd(const Signature& s) {
  check_mlsd(s);
  ByteWriter w;
  write_header(w, s.kind, kHistogramBands, static_cast<uint32_t>(s.points.size()));
  for (const MlsdPoint& p : s.points) {
    w.u8(static_cast<uint8_t>(p.type));
    w.u8(0);
    w.u8(0);
    w.u8(0);
    w.u32(p.vertex);
    for (double x : p.position) w.f32(static_cast<float>(x));
    w.f64(p.geodesic_sum);
    for (double x : p.curvature) w.u16(quantize_unit(x));
  }
  return finish(w);
}

std::string serialize_strings(const Signature& s) {
  const uint32_t nodes = check_strings(s.strings);
  ByteWriter w;
  write_header(w, s.kind, nodes, static_cast<uint32_t>(s.strings.size()));
  for (const TopologicalString& t : s.strings) {
    w.u32(t.tip);
    w.u32(static_cast<uint32_t>(t.sdf.size()));
    for (double x : t.position) w.f32(static_cast<float>(x));
    w.f64(t.geodesic_sum);
    for (double x : t.sdf) w.f32(static_cast<float>(x));
  }
  return finish(w);
}

std::string serialize_reeb(const Signature& s) {
  const ReebGraph& g = s.reeb;
  check_reeb(g);
  const ReebLevel& finest = g.levels.back();
  ByteWriter w;
  write_header(w, s.kind, g.resolution, static_cast<uint32_t>(finest.nodes.size()));
  w.u32(static_cast<uint32_t>(finest.edges.size()));
  for (const ReebNode& n : finest.nodes) {
    w.u32(n.interval);
    w.f64(n.area);
    w.f32(static_cast<float>(n.mu_min));
    w.f32(static_cast<float>(n.mu_max));
    for (double x : n.position) w.f32(static_cast<float>(x));
  }
  for (const auto& e : finest.edges) {
    w.u32(e.first);
    w.u32(e.second);
  }
  return finish(w);
}

// Checks the body size and the checksum; r is at byte 24.
void check_body(const ByteReader& r, const uint8_t* data, uint64_t payload) {
  const uint64_t body = payload + 4;
  r.need(body);
  if (r.remaining() != body)
    fail(ErrorCode::kMalformed, "signature has " + std::to_string(r.remaining() - body) + " trailing bytes");
  const size_t crc_offset = kSignatureHeaderBytes + static_cast<size_t>(payload);
  uint32_t stored = 0;
  for (int i = 0; i < 4; ++i) stored |= static_cast<uint32_t>(data[crc_offset + i]) << (8 * i);
  if (crc32c(data, crc_offset) != stored) fail(ErrorCode::kCorruptData, "signature checksum mismatch");
}

Signature deserialize_d2(ByteReader& r, const uint8_t* data, uint32_t bins, uint32_t count) {
  if (bins == 0 || bins > kMaxD2Bins)
    fail(ErrorCode::kMalformed, "signature byte 12: D2 bin count " + std::to_string(bins) + " outside [1, 4096]");
  if (count != 1) fail(ErrorCode::kMalformed, "signature byte 16: a D2 signature holds one histogram");
  check_body(r, data, static_cast<uint64_t>(bins) * 8);
  Signature s;
  s.kind = SignatureKind::kD2;
  s.histogram.resize(bins);
  double total = 0;
  for (double& x : s.histogram) {
    const size_t at = r.offset();
    x = r.f64();
    if (!(x >= 0) || !(x <= 1))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": D2 bin outside [0, 1]");
    total += x;
  }
  if (std::abs(total - 1.0) > 1e-9)
    fail(ErrorCode::kMalformed, "D2 histogram sums to " + std::to_string(total) + ", not 1");
  return s;
}

std::string serialize_heat(const Signature& s) {
  check_heat(s.heat_times, s.heat, s.heat_spectrum);
  const size_t times = s.heat_times.size();
  // Version 3 adds the spectrum; without one, version 1 is written, which older readers read.
  const bool spectrum = !s.heat_spectrum.empty();
  ByteWriter w;
  write_header(w, s.kind, static_cast<uint32_t>(s.heat.size() / times), static_cast<uint32_t>(times), spectrum ? 3 : 1);
  if (spectrum) w.u32(static_cast<uint32_t>(s.heat_spectrum.size()));
  for (double t : s.heat_times) w.f64(t);
  for (double x : s.heat) w.f32(static_cast<float>(x));
  for (double x : s.heat_spectrum) w.f64(x);
  return finish(w);
}

Signature deserialize_heat(ByteReader& r, const uint8_t* data, uint16_t version, uint32_t quantiles, uint32_t times) {
  if (quantiles == 0 || quantiles > kMaxHeatQuantiles)
    fail(ErrorCode::kMalformed,
         "signature byte 12: heat quantile count " + std::to_string(quantiles) + " outside [1, 64]");
  if (times == 0 || times > kMaxHeatTimes)
    fail(ErrorCode::kMalformed, "signature byte 16: heat time count " + std::to_string(times) + " outside [1, 64]");
  uint32_t eigenvalues = 0;  // version 3: the u32 at byte 24, read here so the body's size is known
  if (version >= 3) {
    r.need(4);
    for (int i = 0; i < 4; ++i) eigenvalues |= static_cast<uint32_t>(data[kSignatureHeaderBytes + i]) << (8 * i);
    if (eigenvalues == 0 || eigenvalues > kMaxHeatSpectrum)
      fail(ErrorCode::kMalformed, "signature byte 24: heat eigenvalue count " + std::to_string(eigenvalues) +
                                      " outside [1, " + std::to_string(kMaxHeatSpectrum) + "]");
  }
  check_body(r, data,
             (version >= 3 ? 4 + static_cast<uint64_t>(eigenvalues) * 8 : 0) + static_cast<uint64_t>(times) * 8 +
                 static_cast<uint64_t>(times) * quantiles * 4);
  if (version >= 3) r.u32();
  Signature s;
  s.kind = SignatureKind::kHeat;
  s.heat_times.resize(times);
  for (size_t i = 0; i < times; ++i) {
    const size_t at = r.offset();
    const double t = r.f64();
    if (!std::isfinite(t) || !(t > 0) || (i > 0 && !(t > s.heat_times[i - 1])))
      fail(ErrorCode::kMalformed,
           "signature byte " + std::to_string(at) + ": heat times must be finite, positive, ascending");
    s.heat_times[i] = t;
  }
  s.heat.resize(static_cast<size_t>(times) * quantiles);
  for (double& x : s.heat) {
    const size_t at = r.offset();
    x = r.f32();
    if (!std::isfinite(x))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": non-finite heat value");
  }
  s.heat_spectrum.resize(eigenvalues);
  for (size_t i = 0; i < eigenvalues; ++i) {
    const size_t at = r.offset();
    const double x = r.f64();
    if (!std::isfinite(x) || !(x >= 0) || (i > 0 && x < s.heat_spectrum[i - 1]))
      fail(ErrorCode::kMalformed,
           "signature byte " + std::to_string(at) + ": heat eigenvalues must be finite, non-negative, ascending");
    s.heat_spectrum[i] = x;
  }
  return s;
}

Signature deserialize_mlsd(ByteReader& r, const uint8_t* data, uint32_t bands, uint32_t n) {
  if (bands != kHistogramBands)
    fail(ErrorCode::kVersionMismatch, "signature has " + std::to_string(bands) + " histogram bands, not 20");
  if (n == 0) fail(ErrorCode::kMalformed, "signature byte 16: no points");
  if (n > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature byte 16: declares " + std::to_string(n) + " points");
  check_body(r, data, static_cast<uint64_t>(n) * kSignatureMlsdPointBytes);
  Signature s;
  s.kind = SignatureKind::kMlsd;
  s.points.resize(n);
  for (MlsdPoint& p : s.points) {
    const size_t at = r.offset();
    const uint8_t type = r.u8();
    if (type > static_cast<uint8_t>(MlsdPointType::kSaddle))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": unknown point type");
    p.type = static_cast<MlsdPointType>(type);
    if (r.u8() != 0 || r.u8() != 0 || r.u8() != 0)
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at + 1) + ": reserved bytes are not 0");
    p.vertex = r.u32();
    for (double& x : p.position) {
      x = r.f32();
      if (!std::isfinite(x))
        fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": non-finite position");
    }
    p.geodesic_sum = r.f64();
    if (!(p.geodesic_sum >= 0) || !(p.geodesic_sum <= 1))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": geodesic sum outside [0, 1]");
    for (double& x : p.curvature) x = dequantize_unit(r.u16());
  }
  return s;
}

Signature deserialize_strings(ByteReader& r, const uint8_t* data, uint32_t nodes, uint32_t m) {
  if (m == 0) fail(ErrorCode::kMalformed, "signature byte 16: no strings");
  if (m > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature byte 16: declares " + std::to_string(m) + " strings");
  if (nodes > kMaxStringNodes)
    fail(ErrorCode::kLimitExceeded, "signature byte 12: declares " + std::to_string(nodes) + " string nodes");
  if (nodes < m) fail(ErrorCode::kMalformed, "signature byte 12: fewer nodes than strings");
  check_body(r, data, static_cast<uint64_t>(m) * kSignatureStringBytes + static_cast<uint64_t>(nodes) * 4);
  Signature s;
  s.kind = SignatureKind::kStrings;
  s.strings.resize(m);
  uint32_t left = nodes;
  for (TopologicalString& t : s.strings) {
    const size_t at = r.offset();
    t.tip = r.u32();
    const uint32_t count = r.u32();
    if (count == 0 || count > left)
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at + 4) + ": string node count " +
                                      std::to_string(count) + " is 0 or more than the nodes left");
    left -= count;
    for (double& x : t.position) {
      x = r.f32();
      if (!std::isfinite(x))
        fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": non-finite position");
    }
    t.geodesic_sum = r.f64();
    if (!(t.geodesic_sum >= 0) || !(t.geodesic_sum <= 1))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": geodesic sum outside [0, 1]");
    t.sdf.resize(count);
    for (double& x : t.sdf) {
      const size_t node_at = r.offset();
      x = r.f32();
      if (!(x >= 0) || !std::isfinite(x))
        fail(ErrorCode::kMalformed, "signature byte " + std::to_string(node_at) + ": SDF value negative or not finite");
    }
  }
  // The body size matched m strings and `nodes` nodes, so the counts add up exactly here.
  if (left != 0) fail(ErrorCode::kMalformed, "signature: the string node counts do not add up to byte 12's total");
  return s;
}

Signature deserialize_reeb(ByteReader& r, const uint8_t* data, uint32_t resolution, uint32_t n) {
  if (resolution < 1 || resolution > kMaxReebResolution)
    fail(ErrorCode::kMalformed, "signature byte 12: MRG resolution " + std::to_string(resolution) + " outside [1, " +
                                    std::to_string(kMaxReebResolution) + "]");
  if (n == 0) fail(ErrorCode::kMalformed, "signature byte 16: no nodes");
  if (n > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature byte 16: declares " + std::to_string(n) + " nodes");
  r.need(4);
  uint32_t edge_count = 0;
  for (int i = 0; i < 4; ++i) edge_count |= static_cast<uint32_t>(data[kSignatureHeaderBytes + i]) << (8 * i);
  if (edge_count > kMaxReebEdges)
    fail(ErrorCode::kLimitExceeded, "signature byte 24: declares " + std::to_string(edge_count) + " edges");
  check_body(r, data, 4 + static_cast<uint64_t>(n) * kSignatureReebNodeBytes + static_cast<uint64_t>(edge_count) * 8);
  r.u32();
  std::vector<ReebFinestNode> nodes(n);
  for (ReebFinestNode& node : nodes) {
    node.interval = r.u32();
    node.area = r.f64();
    node.mu_min = r.f32();
    node.mu_max = r.f32();
    for (double& x : node.position) x = r.f32();
  }
  // Only the canonical form is accepted (nodes by interval, then by decreasing area; edges as
  // increasing pairs i < j), the one serialize writes, so what loads re-serialises byte for byte.
  for (uint32_t i = 1; i < n; ++i)
    if (nodes[i].interval < nodes[i - 1].interval ||
        (nodes[i].interval == nodes[i - 1].interval && nodes[i].area > nodes[i - 1].area))
      fail(ErrorCode::kMalformed, "MRG signature node " + std::to_string(i) + " is out of order");
  std::vector<std::pair<uint32_t, uint32_t>> edges(edge_count);
  for (size_t i = 0; i < edges.size(); ++i) {
    edges[i].first = r.u32();
    edges[i].second = r.u32();
    if (edges[i].first >= edges[i].second || (i > 0 && !(edges[i - 1] < edges[i])))
      fail(ErrorCode::kMalformed, "MRG signature edge " + std::to_string(i) + " is out of order");
  }
  Signature s;
  s.kind = SignatureKind::kReeb;
  s.reeb = reeb_graph_from_finest(resolution, std::move(nodes), edges);  // kMalformed on an inconsistent graph
  return s;
}

// kFused: the parts as complete signatures of their own kinds (header, payload, checksum), each
// behind its byte length, so a part is checked and read exactly as a file of that kind. Format
// version 1 holds the BDLA and strings parts; version 2 adds the heat part (a reader of version 1
// refuses it with kVersionMismatch rather than misreading it); version 3 is version 2 with a heat
// part of version 3 (with its spectrum). Without heat, version 1 is written.
std::string serialize_fused(const Signature& s) {
  Signature bdla;
  bdla.kind = SignatureKind::kBdla;
  bdla.features = s.features;
  Signature strings;
  strings.kind = SignatureKind::kStrings;
  strings.strings = s.strings;
  std::vector<std::string> parts = {serialize_signature(bdla), serialize_signature(strings)};
  if (fused_has_heat(s)) {
    Signature heat;
    heat.kind = SignatureKind::kHeat;
    heat.heat_times = s.heat_times;
    heat.heat = s.heat;
    heat.heat_spectrum = s.heat_spectrum;
    parts.push_back(serialize_signature(heat));
  }
  const uint16_t version = parts.size() < 3 ? 1 : s.heat_spectrum.empty() ? 2 : 3;
  ByteWriter w;
  write_header(w, SignatureKind::kFused, 0, static_cast<uint32_t>(parts.size()), version);
  for (const std::string& part : parts) {
    w.u32(static_cast<uint32_t>(part.size()));
    w.bytes(part.data(), part.size());
  }
  return finish(w);
}

Signature deserialize_fused(ByteReader& r, const uint8_t* data, uint16_t version, uint32_t bands, uint32_t count) {
  if (bands != 0) fail(ErrorCode::kMalformed, "signature byte 12: a fused signature's band count is not 0");
  const uint32_t parts = version >= 2 ? 3 : 2;
  if (count != parts)
    fail(ErrorCode::kMalformed, "signature byte 16: a version " + std::to_string(version) + " fused signature holds " +
                                    std::to_string(parts) + " parts, not " + std::to_string(count));
  r.need(4);
  check_body(r, data, r.remaining() - 4);  // the whole payload, whatever the parts' lengths say
  Signature s;
  s.kind = SignatureKind::kFused;
  const SignatureKind kinds[3] = {SignatureKind::kBdla, SignatureKind::kStrings, SignatureKind::kHeat};
  for (uint32_t p = 0; p < parts; ++p) {
    const SignatureKind kind = kinds[p];
    const size_t at = r.offset();
    r.need(4);
    const uint32_t length = r.u32();
    if (length > r.remaining() - 4)
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": part length " + std::to_string(length) +
                                      " runs past the payload");
    const uint8_t* bytes = r.take(length);
    // The part's kind is checked before it is read, so a fused part cannot nest another (no
    // recursion for a crafted file to exhaust the stack with).
    uint32_t part_kind = 0;
    for (int i = 0; i < 4 && length >= 12; ++i) part_kind |= static_cast<uint32_t>(bytes[8 + i]) << (8 * i);
    if (length >= 12 && part_kind != static_cast<uint32_t>(kind))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at + 12) + ": fused part is of kind " +
                                      std::to_string(part_kind) + ", not " +
                                      std::to_string(static_cast<uint32_t>(kind)));
    Signature part = deserialize_signature(bytes, length);
    if (kind == SignatureKind::kBdla) {
      s.features = std::move(part.features);
    } else if (kind == SignatureKind::kStrings) {
      s.strings = std::move(part.strings);
    } else {
      // The outer version names the heat part's: 2 without a spectrum, 3 with one, so that the
      // signature saves back to the same bytes.
      if (part.heat_spectrum.empty() != (version == 2))
        fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at + 4) + ": a version " +
                                        std::to_string(version) + " fused signature's heat part must be of version " +
                                        (version == 2 ? "1" : "3"));
      s.heat_times = std::move(part.heat_times);
      s.heat = std::move(part.heat);
      s.heat_spectrum = std::move(part.heat_spectrum);
    }
  }
  if (r.remaining() != 4)
    fail(ErrorCode::kMalformed, "signature has " + std::to_string(r.remaining() - 4) + " bytes after its parts");
  return s;
}

}  // namespace

std::string serialize_signature(const Signature& s) {
  if (s.kind == SignatureKind::kReeb) return serialize_reeb(s);
  if (s.kind == SignatureKind::kD2) return serialize_d2(s);
  if (s.kind == SignatureKind::kHeat) return serialize_heat(s);
  if (s.kind == SignatureKind::kStrings) return serialize_strings(s);
  if (s.kind == SignatureKind::kMlsd) return serialize_mlsd(s);
  if (s.kind == SignatureKind::kFused) return serialize_fused(s);
  if (s.kind != SignatureKind::kBdla)
    fail(ErrorCode::kInvalidArgument, "unknown signature kind " + std::to_string(static_cast<uint32_t>(s.kind)));
  check_bdla(s.features);
  ByteWriter w;
  w.bytes(kMagic, 4);
  w.u16(1);
  w.u16(kByteOrderMark);
  w.u32(static_cast<uint32_t>(s.kind));
  w.u32(kHistogramBands);
  w.u32(static_cast<uint32_t>(s.features.size()));
  w.u32(0);
  for (const BdlaFeature& f : s.features) {
    w.u8(static_cast<uint8_t>(f.kind));
    w.u8(0);
    w.u8(0);
    w.u8(0);
    w.u32(f.vertex);
    w.u32(f.region);
    for (double p : f.position) w.f32(static_cast<float>(p));
    w.f64(f.weight);
    w.f64(f.geodesic_sum);
    for (const auto* hist : {&f.k, &f.a, &f.h})
      for (double x : *hist) w.u16(quantize_unit(x));
  }
  const uint32_t crc = crc32c(reinterpret_cast<const uint8_t*>(w.buffer().data()), w.size());
  w.u32(crc);
  return std::move(w.buffer());
}

namespace {

// Header + payload + CRC, each payload as the format table of signature_io.h gives it.
constexpr size_t framed(size_t payload) {
  return kSignatureHeaderBytes + payload + 4;
}

size_t heat_bytes(const std::vector<double>& heat_times, const std::vector<double>& heat,
                  const std::vector<double>& spectrum) {
  check_heat(heat_times, heat, spectrum);
  const size_t version3 = spectrum.empty() ? 0 : 4 + 8 * spectrum.size();
  return framed(version3 + 8 * heat_times.size() + 4 * heat.size());
}

size_t bdla_bytes(const std::vector<BdlaFeature>& features) {
  check_bdla(features);
  return framed(features.size() * kSignatureFeatureBytes);
}

size_t strings_bytes(const std::vector<TopologicalString>& strings) {
  const uint32_t nodes = check_strings(strings);
  return framed(strings.size() * kSignatureStringBytes + 4 * size_t(nodes));
}

}  // namespace

size_t serialized_signature_size(const Signature& s) {
  switch (s.kind) {
    case SignatureKind::kBdla:
      return bdla_bytes(s.features);
    case SignatureKind::kD2:
      check_d2(s);
      return framed(8 * s.histogram.size());
    case SignatureKind::kMlsd:
      check_mlsd(s);
      return framed(s.points.size() * kSignatureMlsdPointBytes);
    case SignatureKind::kStrings:
      return strings_bytes(s.strings);
    case SignatureKind::kReeb: {
      check_reeb(s.reeb);
      const ReebLevel& finest = s.reeb.levels.back();
      return framed(4 + finest.nodes.size() * kSignatureReebNodeBytes + 8 * finest.edges.size());
    }
    case SignatureKind::kHeat:
      return heat_bytes(s.heat_times, s.heat, s.heat_spectrum);
    case SignatureKind::kFused: {
      // Each part behind its u32 length, checked in the order serialize_fused makes them.
      size_t payload = 4 + bdla_bytes(s.features);
      payload += 4 + strings_bytes(s.strings);
      if (fused_has_heat(s)) payload += 4 + heat_bytes(s.heat_times, s.heat, s.heat_spectrum);
      return framed(payload);
    }
  }
  fail(ErrorCode::kInvalidArgument, "unknown signature kind " + std::to_string(static_cast<uint32_t>(s.kind)));
}

Signature deserialize_signature(const uint8_t* data, size_t size) {
  if (!data && size) fail(ErrorCode::kInvalidArgument, "signature data is NULL");
  ByteReader r(data, size, "signature");
  r.need(kSignatureHeaderBytes);
  for (int i = 0; i < 4; ++i)
    if (r.u8() != static_cast<uint8_t>(kMagic[i])) fail(ErrorCode::kMalformed, "not a topomatch signature (bad magic)");
  const uint16_t version = r.u16();
  if (version == 0 || version > kSignatureFormatVersion)
    fail(ErrorCode::kVersionMismatch, "signature format version " + std::to_string(version) +
                                          " is not supported (this library reads 1.." +
                                          std::to_string(kSignatureFormatVersion) + ")");
  const uint16_t bom = r.u16();
  if (bom != kByteOrderMark) fail(ErrorCode::kVersionMismatch, "signature byte order is not little-endian");
  const uint32_t kind = r.u32();
  if (kind != static_cast<uint32_t>(SignatureKind::kBdla) && kind != static_cast<uint32_t>(SignatureKind::kD2) &&
      kind != static_cast<uint32_t>(SignatureKind::kMlsd) && kind != static_cast<uint32_t>(SignatureKind::kStrings) &&
      kind != static_cast<uint32_t>(SignatureKind::kReeb) && kind != static_cast<uint32_t>(SignatureKind::kFused) &&
      kind != static_cast<uint32_t>(SignatureKind::kHeat))
    fail(ErrorCode::kVersionMismatch, "unknown signature kind " + std::to_string(kind));
  // Version 2 changed the fused kind only (its heat part), version 3 the heat kind and the fused
  // kind's heat part (the spectrum); every other kind is written as version 1, so one claiming
  // more was not written by this library (and would not re-serialise to itself).
  if (version == 2 && kind != static_cast<uint32_t>(SignatureKind::kFused))
    fail(ErrorCode::kMalformed,
         "signature byte 4: format version 2 is for fused signatures only, not kind " + std::to_string(kind));
  if (version == 3 && kind != static_cast<uint32_t>(SignatureKind::kFused) &&
      kind != static_cast<uint32_t>(SignatureKind::kHeat))
    fail(ErrorCode::kMalformed,
         "signature byte 4: format version 3 is for heat and fused signatures only, not kind " + std::to_string(kind));
  const uint32_t bands = r.u32();
  if (kind != static_cast<uint32_t>(SignatureKind::kBdla)) {
    const uint32_t count = r.u32();
    if (r.u32() != 0) fail(ErrorCode::kMalformed, "signature byte 20: unknown flags");
    if (kind == static_cast<uint32_t>(SignatureKind::kD2)) return deserialize_d2(r, data, bands, count);
    if (kind == static_cast<uint32_t>(SignatureKind::kHeat)) return deserialize_heat(r, data, version, bands, count);
    if (kind == static_cast<uint32_t>(SignatureKind::kStrings)) return deserialize_strings(r, data, bands, count);
    if (kind == static_cast<uint32_t>(SignatureKind::kReeb)) return deserialize_reeb(r, data, bands, count);
    if (kind == static_cast<uint32_t>(SignatureKind::kFused)) return deserialize_fused(r, data, version, bands, count);
    return deserialize_mlsd(r, data, bands, count);
  }
  if (bands != kHistogramBands)
    fail(ErrorCode::kVersionMismatch, "signature has " + std::to_string(bands) + " histogram bands, not 20");
  const uint32_t n = r.u32();
  const uint32_t flags = r.u32();
  if (flags != 0) fail(ErrorCode::kMalformed, "signature byte 20: unknown flags");
  if (n == 0) fail(ErrorCode::kMalformed, "signature byte 16: no features");
  if (n > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature byte 16: declares " + std::to_string(n) + " features");
  const uint64_t body = static_cast<uint64_t>(n) * kSignatureFeatureBytes + 4;
  r.need(body);
  if (r.remaining() != body)
    fail(ErrorCode::kMalformed, "signature has " + std::to_string(r.remaining() - body) + " trailing bytes");
  const size_t crc_offset = kSignatureHeaderBytes + static_cast<size_t>(n) * kSignatureFeatureBytes;
  uint32_t stored = 0;
  for (int i = 0; i < 4; ++i) stored |= static_cast<uint32_t>(data[crc_offset + i]) << (8 * i);
  if (crc32c(data, crc_offset) != stored) fail(ErrorCode::kCorruptData, "signature checksum mismatch");

  Signature s;
  s.kind = SignatureKind::kBdla;
  s.features.resize(n);
  double total = 0;
  for (uint32_t i = 0; i < n; ++i) {
    BdlaFeature& f = s.features[i];
    const size_t at = r.offset();
    const uint8_t kind_byte = r.u8();
    if (kind_byte > static_cast<uint8_t>(FeatureKind::kRing))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": unknown feature kind");
    f.kind = static_cast<FeatureKind>(kind_byte);
    // Reserved bytes must be 0, so a later version can use them (found by fuzz/fuzz_signature).
    if (r.u8() != 0 || r.u8() != 0 || r.u8() != 0)
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at + 1) + ": reserved bytes are not 0");
    f.vertex = r.u32();
    f.region = r.u32();
    for (double& p : f.position) {
      p = r.f32();
      if (!std::isfinite(p))
        fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": non-finite position");
    }
    f.weight = r.f64();
    f.geodesic_sum = r.f64();
    if (!(f.weight > 0) || !(f.weight <= 1) || !(f.geodesic_sum >= 0) || !(f.geodesic_sum <= 1))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": weight or geodesic sum out of range");
    total += f.weight;
    for (auto* hist : {&f.k, &f.a, &f.h})
      for (double& x : *hist) x = dequantize_unit(r.u16());
  }
  if (std::abs(total - 1.0) > 1e-9)
    fail(ErrorCode::kMalformed, "signature weights sum to " + std::to_string(total) + ", not 1");
  return s;
}

}  // namespace topomatch
