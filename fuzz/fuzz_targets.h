// The fuzz targets' bodies, shared by the libFuzzer programs (fuzz_*.cpp, one line each) and by
// tests/test_fuzz_regressions.cpp, which replays every kept reproducer through the same checks.
// The property checked on every input: each call returns a status the header defines, a failure
// carries a message, no input is ever an internal error (TM_ERROR_INTERNAL means an exception
// escaped its stage: a bug), and what loads is consistent. A violation throws PropertyViolation,
// which libFuzzer sees as a crash (uncaught) and GoogleTest as a failure.
#pragma once

#include "topomatch.h"

#include "core/checksum.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace topomatch_fuzz {

inline tm_context* context() {
  static tm_context* ctx = [] {
    tm_context* c = nullptr;
    if (tm_context_create(nullptr, &c) != TM_OK) std::abort();
    return c;
  }();
  return ctx;
}

struct PropertyViolation : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] inline void bug(const char* what, tm_status status) {
  const std::string message = std::string("fuzz property violated: ") + what + ": " + tm_status_string(status) + ": " +
                              tm_context_last_error(context());
  std::fprintf(stderr, "%s\n", message.c_str());
  throw PropertyViolation(message);
}

// Checks the status contract; returns true for TM_OK.
inline bool check(tm_status status, const char* what) {
  if (status == TM_OK) return true;
  if (std::strcmp(tm_status_string(status), "TM_UNKNOWN") == 0) bug(what, status);
  if (status == TM_ERROR_INTERNAL) bug(what, status);
  if (tm_context_last_error(context())[0] == '\0') bug("failure without a message", status);
  return false;
}

// Limits small enough that one input never takes more than milliseconds to repair.
inline tm_mesh_options small_mesh_options() {
  tm_mesh_options o;
  tm_mesh_options_init(&o, sizeof o);
  o.max_vertices = 1u << 15;
  o.max_faces = 1u << 16;
  return o;
}

// A loaded mesh reads back consistently: finite positions, indices below the vertex count.
inline void check_mesh(tm_mesh* mesh) {
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  if (!check(tm_mesh_get_info(context(), mesh, &info), "tm_mesh_get_info")) bug("info of a loaded mesh", TM_OK);
  const size_t nv = static_cast<size_t>(info.vertex_count), nf = static_cast<size_t>(info.face_count);
  std::vector<double> p(3 * nv);
  std::vector<uint32_t> t(3 * nf);
  if (!check(tm_mesh_get_positions(context(), mesh, p.data(), p.size()), "positions") ||
      !check(tm_mesh_get_indices(context(), mesh, t.data(), t.size()), "indices"))
    bug("read-back of a loaded mesh", TM_OK);
  for (size_t i = 0; i < 3 * nv; ++i)
    if (!std::isfinite(p[i])) bug("non-finite position in a loaded mesh", TM_OK);
  for (size_t i = 0; i < 3 * nf; ++i)
    if (t[i] >= nv) bug("index out of range in a loaded mesh", TM_OK);
}

// Owns a handle for the scope, so a violation thrown mid-check leaks nothing.
template <class T, void (*Destroy)(T*)>
struct Owned {
  T* p = nullptr;
  ~Owned() { Destroy(p); }
};
using MeshPtr = Owned<tm_mesh, tm_mesh_destroy>;
using SignaturePtr = Owned<tm_signature, tm_signature_destroy>;

// One loader from memory (the format given), then repair.
inline void load(const uint8_t* data, size_t size, tm_mesh_format format) {
  const tm_mesh_options o = small_mesh_options();
  MeshPtr mesh;
  if (check(tm_mesh_load_memory(context(), data, size, format, &o, &mesh.p), "tm_mesh_load_memory")) {
    if (!mesh.p) bug("TM_OK without a mesh", TM_OK);
    check_mesh(mesh.p);
  } else if (mesh.p) {
    bug("a failed load returned a mesh", TM_OK);
  }
}

// One deserialise with the checks on what it gives.
inline void signature_once(const uint8_t* data, size_t size) {
  SignaturePtr owner;
  tm_signature*& s = owner.p;
  if (!check(tm_signature_deserialize(context(), data, size, &s), "tm_signature_deserialize")) {
    if (s) bug("a failed deserialise returned a signature", TM_OK);
    return;
  }
  size_t n = 0;
  if (!check(tm_signature_serialize(context(), s, nullptr, 0, &n), "serialize size")) bug("size query", TM_OK);
  std::vector<uint8_t> out(n);
  if (!check(tm_signature_serialize(context(), s, out.data(), out.size(), &n), "serialize")) bug("serialize", TM_OK);
  if (n != size || std::memcmp(out.data(), data, size) != 0) bug("serialise(deserialise(x)) != x", TM_OK);
  double d = -1;
  if (!check(tm_signature_distance(context(), s, s, nullptr, &d), "distance")) bug("self distance", TM_OK);
  if (!(d >= 0 && d < 1e-9)) bug("self distance is not 0", TM_OK);
}

// tm_signature_deserialize. Each input is tried as given and again with its last four bytes
// replaced by the CRC-32C of the rest, so mutations get past the checksum and reach the structure
// checks. What loads must serialise back to the same bytes and lie at distance 0 from itself.
inline void signature(const uint8_t* data, size_t size) {
  signature_once(data, size);
  if (size >= 4) {
    std::vector<uint8_t> fixed(data, data + size);
    const uint32_t crc = ::topomatch::crc32c(fixed.data(), size - 4);
    for (int i = 0; i < 4; ++i) fixed[size - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
    signature_once(fixed.data(), fixed.size());
  }
}

inline tm_describe_options small_describe_options() {
  tm_describe_options o;
  tm_describe_options_init(&o, sizeof o);
  o.kind = TM_SIGNATURE_BDLA;  // the pipeline matches (a flow) and reads features
  o.seed_count = 2;
  return o;
}

// A described synthetic biped of the given kind (small describe options); the callers keep one.
inline tm_signature* described_biped(tm_signature_kind kind) {
  tm_creature_options c;
  tm_creature_options_init(&c, sizeof c);
  c.resolution = 40;
  tm_mesh* mesh = nullptr;
  tm_signature* s = nullptr;
  tm_describe_options o = small_describe_options();
  o.kind = kind;
  if (!check(tm_mesh_create_creature(context(), &c, nullptr, &mesh), "creature") ||
      !check(tm_signature_compute(context(), mesh, &o, &s), "reference signature"))
    bug("cannot make a reference signature", TM_OK);
  tm_mesh_destroy(mesh);
  return s;
}

inline const tm_signature* reference() {
  static tm_signature* sig = described_biped(TM_SIGNATURE_BDLA);
  return sig;
}

inline const tm_signature* reference_heat() {
  static tm_signature* sig = described_biped(TM_SIGNATURE_HEAT);
  return sig;
}

// The whole pipeline: load with the format sniffed from the content, repair, describe with small
// settings, match against a fixed signature (a described synthetic biped). The distance must be
// finite and non-negative, the flow must carry unit mass, and the saved form must match alike.
// Meshes of at most 600 vertices are also described by the heat kernel kind.
inline void pipeline(const uint8_t* data, size_t size) {
  const tm_signature* ref = reference();
  tm_mesh_options mo = small_mesh_options();
  mo.max_vertices = 2048;  // describe is superlinear; keep one input to milliseconds
  mo.max_faces = 4096;
  MeshPtr mesh_owner;
  tm_mesh*& mesh = mesh_owner.p;
  if (!check(tm_mesh_load_memory(context(), data, size, TM_FORMAT_AUTO, &mo, &mesh), "load")) return;
  const tm_describe_options o = small_describe_options();
  SignaturePtr s_owner;
  tm_signature*& s = s_owner.p;
  if (check(tm_signature_compute(context(), mesh, &o, &s), "tm_signature_compute")) {
    double d = -1;
    size_t flows = 0;
    if (!check(tm_signature_match(context(), s, ref, nullptr, nullptr, 0, &flows, &d), "match count"))
      bug("match", TM_OK);
    std::vector<tm_flow> flow(flows);
    if (!check(tm_signature_match(context(), s, ref, nullptr, flow.data(), flow.size(), &flows, &d), "match"))
      bug("match", TM_OK);
    if (!std::isfinite(d) || d < 0) bug("distance is not finite and non-negative", TM_OK);
    double mass = 0;
    for (const tm_flow& f : flow) mass += f.mass;
    if (std::fabs(mass - 1) > 1e-6) bug("the flow does not move unit mass", TM_OK);
    size_t n = 0;
    tm_signature_serialize(context(), s, nullptr, 0, &n);
    std::vector<uint8_t> bytes(n);
    SignaturePtr back_owner;
    tm_signature*& back = back_owner.p;
    if (!check(tm_signature_serialize(context(), s, bytes.data(), n, &n), "serialize") ||
        !check(tm_signature_deserialize(context(), bytes.data(), n, &back), "deserialize"))
      bug("saved form of a computed signature", TM_OK);
    double d2 = -1;
    if (!check(tm_signature_distance(context(), back, ref, nullptr, &d2), "distance") || d2 != d)
      bug("a saved signature matches differently", TM_OK);
  }
  // The heat kernel kind (the Laplace spectrum's solver) on small inputs only, to keep an input
  // to milliseconds: a descriptor at distance 0 from itself and finite from the reference's.
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  if (!check(tm_mesh_get_info(context(), mesh, &info), "info") || info.vertex_count > 600) return;
  tm_describe_options h = small_describe_options();
  h.kind = TM_SIGNATURE_HEAT;
  SignaturePtr heat_owner;
  tm_signature*& heat = heat_owner.p;
  if (!check(tm_signature_compute(context(), mesh, &h, &heat), "heat signature")) return;
  double self = -1, other = -1;
  if (!check(tm_signature_distance(context(), heat, heat, nullptr, &self), "heat distance") || self != 0)
    bug("a heat signature is not at distance 0 from itself", TM_OK);
  if (!check(tm_signature_distance(context(), heat, reference_heat(), nullptr, &other), "heat distance") ||
      !std::isfinite(other) || other < 0)
    bug("heat distance is not finite and non-negative", TM_OK);
}

using IndexPtr = Owned<tm_index, tm_index_destroy>;

inline std::vector<uint8_t> serialized_index(const tm_index* index) {
  size_t n = 0;
  if (!check(tm_index_serialize(context(), index, nullptr, 0, &n), "index size")) bug("index size query", TM_OK);
  std::vector<uint8_t> out(n);
  if (!check(tm_index_serialize(context(), index, out.data(), out.size(), &n), "index serialize"))
    bug("index serialize", TM_OK);
  out.resize(n);
  return out;
}

// One index deserialise; what loads must answer queries (nearest first, finite distances, live
// ids) and survive its saved form: saving, loading and saving again gives the same bytes.
inline void index_once(const uint8_t* data, size_t size) {
  IndexPtr index;
  if (!check(tm_index_deserialize(context(), data, size, &index.p), "tm_index_deserialize")) {
    if (index.p) bug("a failed deserialise returned an index", TM_OK);
    return;
  }
  size_t n = 0;
  if (!check(tm_index_size(context(), index.p, &n), "index size")) bug("index size", TM_OK);
  std::vector<uint64_t> ids(n);
  size_t count = 0;
  if (!check(tm_index_ids(context(), index.p, ids.data(), ids.size(), &count), "index ids") || count != n)
    bug("index ids", TM_OK);
  std::vector<tm_index_hit> hits(4);
  const tm_status st =
      tm_index_knn(context(), index.p, reference(), hits.size(), hits.data(), hits.size(), &count, nullptr);
  if (check(st, "tm_index_knn")) {
    if (count != std::min<size_t>(n, hits.size())) bug("knn count", TM_OK);
    for (size_t i = 0; i < count; ++i) {
      if (!std::isfinite(hits[i].distance) || hits[i].distance < 0) bug("knn distance", TM_OK);
      if (i > 0 && hits[i].distance < hits[i - 1].distance) bug("knn not nearest first", TM_OK);
      int32_t contains = 0;
      if (!check(tm_index_contains(context(), index.p, hits[i].id, &contains), "contains") || !contains)
        bug("knn returned an id the index does not hold", TM_OK);
    }
  }
  const std::vector<uint8_t> once = serialized_index(index.p);
  IndexPtr again;
  if (!check(tm_index_deserialize(context(), once.data(), once.size(), &again.p), "re-deserialize"))
    bug("an index's own saved form does not load", TM_OK);
  if (serialized_index(again.p) != once) bug("save(load(save(x))) != save(x)", TM_OK);
}

// tm_index_deserialize, as given and with the trailing CRC-32C fixed (as for signatures).
inline void index_target(const uint8_t* data, size_t size) {
  index_once(data, size);
  if (size >= 4) {
    std::vector<uint8_t> fixed(data, data + size);
    const uint32_t crc = ::topomatch::crc32c(fixed.data(), size - 4);
    for (int i = 0; i < 4; ++i) fixed[size - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
    index_once(fixed.data(), fixed.size());
  }
}

// The target named as its fuzz_<name> program and its tests/fuzz_regressions/<name>/ folder;
// false for an unknown name.
inline bool run(const std::string& target, const uint8_t* data, size_t size) {
  if (target == "obj")
    load(data, size, TM_FORMAT_OBJ);
  else if (target == "off")
    load(data, size, TM_FORMAT_OFF);
  else if (target == "ply")
    load(data, size, TM_FORMAT_PLY);
  else if (target == "stl")
    load(data, size, TM_FORMAT_STL);
  else if (target == "signature")
    signature(data, size);
  else if (target == "pipeline")
    pipeline(data, size);
  else if (target == "index")
    index_target(data, size);
  else
    return false;
  return true;
}

}  // namespace topomatch_fuzz
