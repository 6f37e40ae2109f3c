// A small C++ host of the C ABI: RAII handles over topomatch.h, a library of generated creatures
// in an index of the default kind, and a query by a mesh the library has not seen. Exits 1 when
// the query's nearest entry is not of its class (so ctest runs it as a test).
//
//   topomatch_library [POSES]   (default 3 poses of each class in the library)
#include "topomatch.h"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// Each handle owns its object; the library frees it (its destroy accepts NULL).
struct Free {
  void operator()(tm_context* c) const { tm_context_destroy(c); }
  void operator()(tm_mesh* m) const { tm_mesh_destroy(m); }
  void operator()(tm_signature* s) const { tm_signature_destroy(s); }
  void operator()(tm_index* i) const { tm_index_destroy(i); }
};
using Context = std::unique_ptr<tm_context, Free>;
using Mesh = std::unique_ptr<tm_mesh, Free>;
using Signature = std::unique_ptr<tm_signature, Free>;
using Index = std::unique_ptr<tm_index, Free>;

// A status other than TM_OK becomes an exception with the context's message.
void check(tm_context* ctx, tm_status status, const char* what) {
  if (status == TM_OK) return;
  throw std::runtime_error(std::string(what) + ": " + tm_status_string(status) + ": " + tm_context_last_error(ctx));
}

Mesh creature(tm_context* ctx, tm_creature_class c, uint64_t seed) {
  tm_creature_options o;
  tm_creature_options_init(&o, sizeof o);
  o.creature = c;
  o.seed = seed;
  tm_mesh* m = nullptr;
  check(ctx, tm_mesh_create_creature(ctx, &o, nullptr, &m), "tm_mesh_create_creature");
  return Mesh(m);
}

int run(int poses) {
  tm_context* raw = nullptr;
  check(nullptr, tm_context_create(nullptr, &raw), "tm_context_create");
  Context ctx(raw);
  tm_index_options io;
  tm_index_options_init(&io, sizeof io);  // the default kind
  tm_index* index_raw = nullptr;
  check(ctx.get(), tm_index_create(ctx.get(), &io, &index_raw), "tm_index_create");
  Index index(index_raw);

  // The library: POSES poses of each class, labelled by class; the id says which.
  std::vector<tm_creature_class> class_of;
  for (tm_creature_class c = 0; tm_creature_class_name(c); ++c)
    for (int p = 0; p < poses; ++p) {
      Mesh mesh = creature(ctx.get(), c, 100 + p);
      tm_signature* s = nullptr;
      check(ctx.get(), tm_signature_compute(ctx.get(), mesh.get(), nullptr, &s), "tm_signature_compute");
      Signature sig(s);
      const uint64_t id = class_of.size();
      check(ctx.get(), tm_index_add(ctx.get(), index.get(), id, sig.get()), "tm_index_add");
      check(ctx.get(), tm_index_set_label(ctx.get(), index.get(), id, tm_creature_class_name(c)), "tm_index_set_label");
      class_of.push_back(c);
    }

  // A new pose of each class asks for its three nearest entries.
  int wrong = 0;
  for (tm_creature_class c = 0; tm_creature_class_name(c); ++c) {
    Mesh query = creature(ctx.get(), c, 7);
    tm_index_hit hits[3];
    size_t count = 0;
    check(ctx.get(), tm_index_query_mesh(ctx.get(), index.get(), query.get(), nullptr, 3, hits, 3, &count, nullptr),
          "tm_index_query_mesh");
    std::printf("%-10s ->", tm_creature_class_name(c));
    for (size_t i = 0; i < count; ++i)
      std::printf("  %s (%.4f)", tm_creature_class_name(class_of[hits[i].id]), hits[i].distance);
    std::printf("\n");
    if (count == 0 || class_of[hits[0].id] != c) ++wrong;
  }
  std::printf("%d of %zu queries found another of their class first\n",
              static_cast<int>(class_of.size() / poses) - wrong, class_of.size() / poses);
  return wrong ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int poses = argc > 1 ? std::atoi(argv[1]) : 3;
  if (poses < 1 || poses > 20) {
    std::fprintf(stderr, "usage: topomatch_library [POSES in 1..20]\n");
    return 2;
  }
  try {
    return run(poses);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "topomatch_library: %s\n", e.what());
    return 2;
  }
}
