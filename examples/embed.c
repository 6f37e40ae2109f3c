/* Embedding topomatch in a game engine or an asset manager: the whole flow in plain C99.
 *
 *   topomatch_embed                  a built-in asset library of synthetic creatures
 *   topomatch_embed QUERY ASSET...   your own mesh files (.obj .off .ply .stl)
 *
 * 1. Meshes come in from memory: a file's bytes as the asset pipeline holds them
 *    (tm_mesh_load_memory), or the engine's own interleaved vertex and index buffers with a stride
 *    (tm_mesh_create; nothing is copied out by the caller).
 * 2. Each mesh is described once (tm_signature_compute); the signature's bytes
 *    (tm_signature_serialize, about 3 KB) are what an asset database stores.
 * 3. The query is compared with every asset (tm_signature_distance), and the best match's feature
 *    correspondence is printed (tm_signature_match: which tip or ring of the query went where).
 * 4. A metric index over the signatures gives the same answer without a full scan; it is saved
 *    and reopened from bytes, and carries the host's ids and labels.
 * 5. Everything is freed; CI runs this under AddressSanitizer with leak detection.
 *
 * Every call returns a tm_status; on failure the context's last error says why. The CHECK macro
 * below is the one piece of error handling a host needs. */
#include <topomatch.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK(ctx, call)                                                                                              \
  do {                                                                                                                \
    tm_status check_status_ = (call);                                                                                 \
    if (check_status_ != TM_OK) {                                                                                     \
      const char* why_ = tm_context_last_error(ctx);                                                                  \
      fprintf(stderr, "embed: %s failed: %s%s%s\n", #call, tm_status_string(check_status_), *why_ ? ": " : "", why_); \
      goto fail;                                                                                                      \
    }                                                                                                                 \
  } while (0)

enum { kMaxAssets = 64 };

typedef struct Asset {
  char name[96];
  tm_signature* signature;
  unsigned char* stored; /* the serialised signature, as an asset database would keep it */
  size_t stored_size;
} Asset;

/* The engine side: a vertex layout with more than positions in it. */
typedef struct EngineVertex {
  float position[3];
  float normal[3];
  float uv[2];
} EngineVertex;

static unsigned char* read_file(const char* path, size_t* out_size) {
  FILE* f = fopen(path, "rb");
  unsigned char* data = NULL;
  long size;
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (size = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
    data = (unsigned char*)malloc(size > 0 ? (size_t)size : 1);
    if (data && fread(data, 1, (size_t)size, f) != (size_t)size) {
      free(data);
      data = NULL;
    }
    *out_size = (size_t)size;
  }
  fclose(f);
  return data;
}

/* A mesh from a file's bytes already in memory (an asset pack, a network buffer, ...). */
static tm_status mesh_from_file_bytes(tm_context* ctx, const char* path, tm_mesh** out) {
  size_t size = 0;
  unsigned char* bytes = read_file(path, &size);
  tm_mesh_options options;
  tm_status status;
  if (!bytes) {
    fprintf(stderr, "embed: cannot read %s\n", path);
    return TM_ERROR_IO;
  }
  tm_mesh_options_init(&options, sizeof options);
  options.keep_largest_component = 1; /* scans often carry specks */
  /* TM_FORMAT_AUTO sniffs the content; a pipeline that knows the format passes it. */
  status = tm_mesh_load_memory(ctx, bytes, size, TM_FORMAT_AUTO, &options, out);
  free(bytes); /* the library copied what it keeps */
  return status;
}

/* Stand-in for the engine's CPU-side geometry: a synthetic creature's positions and triangles. */
static tm_status creature_buffers(tm_context* ctx, tm_creature_class creature, uint64_t seed, double** positions,
                                  uint32_t** indices, size_t* vertex_count, size_t* face_count) {
  tm_creature_options co;
  tm_mesh_info info;
  tm_mesh* source = NULL;
  tm_status status;
  *positions = NULL;
  *indices = NULL;
  tm_creature_options_init(&co, sizeof co);
  co.creature = creature;
  co.seed = seed;
  co.resolution = 48;
  status = tm_mesh_create_creature(ctx, &co, NULL, &source);
  if (status != TM_OK) return status;
  memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  status = tm_mesh_get_info(ctx, source, &info);
  if (status == TM_OK) {
    *vertex_count = (size_t)info.vertex_count;
    *face_count = (size_t)info.face_count;
    *positions = (double*)malloc(sizeof(double) * 3 * *vertex_count);
    *indices = (uint32_t*)malloc(sizeof(uint32_t) * 3 * *face_count);
    if (!*positions || !*indices) status = TM_ERROR_OUT_OF_MEMORY;
  }
  if (status == TM_OK) status = tm_mesh_get_positions(ctx, source, *positions, 3 * *vertex_count);
  if (status == TM_OK) status = tm_mesh_get_indices(ctx, source, *indices, 3 * *face_count);
  tm_mesh_destroy(source);
  return status;
}

/* A mesh from an engine's interleaved vertex buffer and index buffer, borrowed for the call. */
static tm_status mesh_from_engine_buffers(tm_context* ctx, tm_creature_class creature, uint64_t seed, tm_mesh** out) {
  double* positions;
  uint32_t* indices;
  size_t vertex_count = 0, face_count = 0, i;
  EngineVertex* vertices = NULL;
  tm_mesh_view view;
  tm_status status = creature_buffers(ctx, creature, seed, &positions, &indices, &vertex_count, &face_count);
  if (status == TM_OK && !(vertices = (EngineVertex*)calloc(vertex_count, sizeof(EngineVertex))))
    status = TM_ERROR_OUT_OF_MEMORY;
  if (status == TM_OK) {
    for (i = 0; i < vertex_count; ++i) {
      vertices[i].position[0] = (float)positions[3 * i];
      vertices[i].position[1] = (float)positions[3 * i + 1];
      vertices[i].position[2] = (float)positions[3 * i + 2];
      vertices[i].normal[2] = 1.0f; /* whatever else the engine keeps is stepped over by the stride */
    }
    /* The part an engine writes: a view of its buffers with the vertex stride; nothing is copied. */
    tm_mesh_view_init(&view, sizeof view);
    view.positions = vertices[0].position;
    view.vertex_count = vertex_count;
    view.vertex_stride = sizeof(EngineVertex);
    view.indices = indices;
    view.index_count = 3 * face_count;
    status = tm_mesh_create(ctx, &view, NULL, out);
  }
  free(vertices);
  free(indices);
  free(positions);
  return status;
}

/* A mesh from a file's bytes in memory: here an OFF file written into a buffer, as an asset pack or
 * a network message would hand it over. */
static tm_status mesh_from_off_bytes(tm_context* ctx, tm_creature_class creature, uint64_t seed, tm_mesh** out) {
  double* positions;
  uint32_t* indices;
  size_t vertex_count = 0, face_count = 0, i, capacity, used = 0;
  char* text = NULL;
  tm_status status = creature_buffers(ctx, creature, seed, &positions, &indices, &vertex_count, &face_count);
  capacity = 64 + 80 * vertex_count + 40 * face_count;
  if (status == TM_OK && !(text = (char*)malloc(capacity))) status = TM_ERROR_OUT_OF_MEMORY;
  if (status == TM_OK) {
    used += (size_t)snprintf(text + used, capacity - used, "OFF\n%zu %zu 0\n", vertex_count, face_count);
    for (i = 0; i < vertex_count; ++i)
      used += (size_t)snprintf(text + used, capacity - used, "%.9g %.9g %.9g\n", positions[3 * i], positions[3 * i + 1],
                               positions[3 * i + 2]);
    for (i = 0; i < face_count; ++i)
      used += (size_t)snprintf(text + used, capacity - used, "3 %u %u %u\n", (unsigned)indices[3 * i],
                               (unsigned)indices[3 * i + 1], (unsigned)indices[3 * i + 2]);
    /* Not NUL-terminated as far as the library is concerned: it reads exactly `used` bytes. */
    status = tm_mesh_load_memory(ctx, text, used, TM_FORMAT_OFF, NULL, out);
  }
  free(text);
  free(indices);
  free(positions);
  return status;
}

static const char* base_name(const char* path) {
  const char* slash = strrchr(path, '/');
  return slash ? slash + 1 : path;
}

static int describe_asset(tm_context* ctx, tm_mesh* mesh, const char* name, Asset* asset) {
  tm_mesh_info info;
  tm_describe_options describe;
  memset(asset, 0, sizeof *asset);
  snprintf(asset->name, sizeof asset->name, "%s", name);
  memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  CHECK(ctx, tm_mesh_get_info(ctx, mesh, &info));
  /* BDLA, the kind with a correspondence (which tip or ring went where, step 4). The library's
   * default kind, heat, ranks better on new data but has only a distance. */
  CHECK(ctx, tm_describe_options_init(&describe, sizeof describe));
  describe.kind = TM_SIGNATURE_BDLA;
  CHECK(ctx, tm_signature_compute(ctx, mesh, &describe, &asset->signature));
  /* Store the signature's bytes (an asset database column), then describe from what was stored:
   * exactly what a host that describes at import time and searches later does. */
  CHECK(ctx, tm_signature_serialize(ctx, asset->signature, NULL, 0, &asset->stored_size));
  asset->stored = (unsigned char*)malloc(asset->stored_size);
  if (!asset->stored) goto fail;
  CHECK(ctx, tm_signature_serialize(ctx, asset->signature, asset->stored, asset->stored_size, &asset->stored_size));
  printf("  %-22s %7llu vertices %7llu faces  genus %lld  signature %zu bytes\n", name,
         (unsigned long long)info.vertex_count, (unsigned long long)info.face_count, (long long)info.genus,
         asset->stored_size);
  return 0;
fail:
  return 1;
}

static void free_asset(Asset* asset) {
  tm_signature_destroy(asset->signature);
  free(asset->stored);
  asset->signature = NULL;
  asset->stored = NULL;
}

static const char* feature_kind_name(tm_feature_kind kind) {
  return kind == TM_FEATURE_RING ? "ring" : "tip";
}

int main(int argc, char** argv) {
  static const tm_creature_class kLibrary[] = {TM_CREATURE_BIPED,   TM_CREATURE_QUADRUPED, TM_CREATURE_HAND,
                                               TM_CREATURE_OCTOPUS, TM_CREATURE_TABLE,     TM_CREATURE_SNAKE};
  tm_context* ctx = NULL;
  tm_mesh* mesh = NULL;
  Asset assets[kMaxAssets];
  Asset query;
  tm_signature* restored = NULL;
  tm_feature* query_features = NULL;
  tm_feature* best_features = NULL;
  tm_flow* flow = NULL;
  tm_index* index = NULL;
  unsigned char* index_bytes = NULL;
  size_t index_size = 0;
  double distances[kMaxAssets];
  size_t asset_count = 0, best = 0, i, flow_count = 0, nq = 0, nb = 0;
  double best_distance = 0;
  int rc = 1;

  memset(assets, 0, sizeof assets);
  memset(&query, 0, sizeof query);
  if (tm_version() / 100 != TOPOMATCH_VERSION / 100) { /* same major.minor as the header */
    fprintf(stderr, "embed: built against topomatch %d.%d, running with %s\n", TOPOMATCH_VERSION_MAJOR,
            TOPOMATCH_VERSION_MINOR, tm_version_string());
    return 1;
  }
  if (argc == 2 || argc - 2 > kMaxAssets) {
    fprintf(stderr, "usage: %s [QUERY ASSET... (up to %d assets)]\n", argv[0], kMaxAssets);
    return 2;
  }
  if (tm_context_create(NULL, &ctx) != TM_OK) return 1;

  printf("topomatch %s: describing the asset library\n", tm_version_string());
  if (argc > 2) {
    for (i = 2; i < (size_t)argc; ++i) {
      CHECK(ctx, mesh_from_file_bytes(ctx, argv[i], &mesh));
      if (describe_asset(ctx, mesh, base_name(argv[i]), &assets[asset_count++])) goto fail;
      tm_mesh_destroy(mesh);
      mesh = NULL;
    }
    CHECK(ctx, mesh_from_file_bytes(ctx, argv[1], &mesh));
    printf("query:\n");
    if (describe_asset(ctx, mesh, base_name(argv[1]), &query)) goto fail;
  } else {
    char name[64];
    for (i = 0; i < sizeof kLibrary / sizeof kLibrary[0]; ++i) {
      CHECK(ctx, mesh_from_engine_buffers(ctx, kLibrary[i], 1, &mesh));
      snprintf(name, sizeof name, "%s (pose 1)", tm_creature_class_name(kLibrary[i]));
      if (describe_asset(ctx, mesh, name, &assets[asset_count++])) goto fail;
      tm_mesh_destroy(mesh);
      mesh = NULL;
    }
    /* The query: a new pose of a biped, handed over as an OFF file's bytes. */
    CHECK(ctx, mesh_from_off_bytes(ctx, TM_CREATURE_BIPED, 7, &mesh));
    printf("query:\n");
    if (describe_asset(ctx, mesh, "biped (pose 7)", &query)) goto fail;
  }
  tm_mesh_destroy(mesh);
  mesh = NULL;

  /* Search from the stored bytes: restore each asset's signature and compare. */
  printf("distances from the query (Earth Mover's Distance, smaller is more alike):\n");
  for (i = 0; i < asset_count; ++i) {
    CHECK(ctx, tm_signature_deserialize(ctx, assets[i].stored, assets[i].stored_size, &restored));
    CHECK(ctx, tm_signature_distance(ctx, query.signature, restored, NULL, &distances[i]));
    tm_signature_destroy(restored);
    restored = NULL;
    if (i == 0 || distances[i] < best_distance) {
      best = i;
      best_distance = distances[i];
    }
    printf("  %-22s %.5f\n", assets[i].name, distances[i]);
  }
  printf("best match: %s (%.5f)\n", assets[best].name, best_distance);

  /* The correspondence: which feature of the query moved its mass to which feature of the match. */
  CHECK(ctx, tm_signature_match(ctx, query.signature, assets[best].signature, NULL, NULL, 0, &flow_count, NULL));
  CHECK(ctx, tm_signature_feature_count(ctx, query.signature, &nq));
  CHECK(ctx, tm_signature_feature_count(ctx, assets[best].signature, &nb));
  flow = (tm_flow*)malloc(sizeof(tm_flow) * (flow_count ? flow_count : 1));
  query_features = (tm_feature*)malloc(sizeof(tm_feature) * (nq ? nq : 1));
  best_features = (tm_feature*)malloc(sizeof(tm_feature) * (nb ? nb : 1));
  if (!flow || !query_features || !best_features) goto fail;
  CHECK(ctx, tm_signature_match(ctx, query.signature, assets[best].signature, NULL, flow, flow_count, &flow_count,
                                &best_distance));
  CHECK(ctx, tm_signature_get_features(ctx, query.signature, query_features, nq));
  CHECK(ctx, tm_signature_get_features(ctx, assets[best].signature, best_features, nb));
  printf("feature correspondence (largest masses first):\n");
  for (i = 0; i < flow_count && i < 8; ++i) {
    const tm_feature* a = &query_features[flow[i].from];
    const tm_feature* b = &best_features[flow[i].to];
    printf("  query %-4s %2u at (%6.3f %6.3f %6.3f) -> %-4s %2u at (%6.3f %6.3f %6.3f)  mass %.3f cost %.4f\n",
           feature_kind_name(a->kind), (unsigned)flow[i].from, a->position[0], a->position[1], a->position[2],
           feature_kind_name(b->kind), (unsigned)flow[i].to, b->position[0], b->position[1], b->position[2],
           flow[i].mass, flow[i].cost);
  }
  if (flow_count > 8) printf("  ... %zu entries in all\n", flow_count);

  /* At scale: a metric index answers the same question without comparing with every asset.
   * Its results are exactly the scan's (same ids, same distances); it is saved as bytes too. */
  {
    uint64_t ids[kMaxAssets];
    const tm_signature* signatures[kMaxAssets];
    tm_index_hit hits[3];
    tm_index_options index_options;
    tm_index_query_stats stats;
    size_t hit_count = 0, k = asset_count < 3 ? asset_count : 3;
    char label[96];
    size_t label_size = 0;
    for (i = 0; i < asset_count; ++i) {
      ids[i] = 1000 + i; /* the host's own asset ids */
      signatures[i] = assets[i].signature;
    }
    CHECK(ctx, tm_index_options_init(&index_options, sizeof index_options));
    index_options.kind = TM_SIGNATURE_BDLA; /* the kind of the signatures above */
    CHECK(ctx, tm_index_create(ctx, &index_options, &index));
    CHECK(ctx, tm_index_add_batch(ctx, index, ids, signatures, asset_count));
    for (i = 0; i < asset_count; ++i) CHECK(ctx, tm_index_set_label(ctx, index, ids[i], assets[i].name));
    /* Persist and reopen, as an editor does between sessions. */
    CHECK(ctx, tm_index_serialize(ctx, index, NULL, 0, &index_size));
    if (!(index_bytes = (unsigned char*)malloc(index_size))) goto fail;
    CHECK(ctx, tm_index_serialize(ctx, index, index_bytes, index_size, &index_size));
    tm_index_destroy(index);
    index = NULL;
    CHECK(ctx, tm_index_deserialize(ctx, index_bytes, index_size, &index));
    memset(&stats, 0, sizeof stats);
    stats.struct_size = sizeof stats;
    CHECK(ctx, tm_index_knn(ctx, index, query.signature, k, hits, k, &hit_count, &stats));
    printf("index of %zu assets (%zu bytes saved): %zu nearest with %llu exact distances\n", asset_count, index_size,
           hit_count, (unsigned long long)stats.exact_evaluations);
    for (i = 0; i < hit_count; ++i) {
      CHECK(ctx, tm_index_get_label(ctx, index, hits[i].id, label, sizeof label, &label_size));
      printf("  %zu. id %llu  %-22s %.5f\n", i + 1, (unsigned long long)hits[i].id, label, hits[i].distance);
    }
    if (hit_count == 0 || hits[0].id != ids[best] || hits[0].distance != distances[best]) {
      fprintf(stderr, "embed: the index disagrees with the scan\n");
      goto fail;
    }
  }

  /* The built-in library must find the biped: a check CI relies on. */
  rc = (argc > 2 || strncmp(assets[best].name, "biped", 5) == 0) ? 0 : 1;
  if (rc) fprintf(stderr, "embed: the biped query did not match the biped\n");

fail:
  tm_index_destroy(index);
  free(index_bytes);
  free(flow);
  free(query_features);
  free(best_features);
  tm_signature_destroy(restored);
  tm_mesh_destroy(mesh);
  for (i = 0; i < asset_count; ++i) free_asset(&assets[i]);
  free_asset(&query);
  tm_context_destroy(ctx);
  return rc;
}
