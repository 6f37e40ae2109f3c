/* A C program of the host project that embeds topomatch (tests/embed/CMakeLists.txt): it reads an
 * OBJ from memory, which goes through the tinyobjloader topomatch links, and describes a creature. */
#include <topomatch.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#ifndef TOPOMATCH_EMBED_PROGRAM
#define TOPOMATCH_EMBED_PROGRAM "host_c"
#endif
#ifndef TOPOMATCH_EMBED_HOST_FLAG
#error "the host's CMAKE_C_FLAGS did not reach the host's own target"
#endif

static const char kProgram[] = TOPOMATCH_EMBED_PROGRAM;

/* A tetrahedron with one coordinate a float cannot hold: a float tinyobjloader reads 0.1f. */
static const char kObj[] = "v 0 0 0\nv 0.1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

static int fail(tm_context* ctx, const char* what, tm_status status) {
  fprintf(stderr, "%s: %s: %s: %s\n", kProgram, what, tm_status_string(status), tm_context_last_error(ctx));
  return 1;
}

int main(void) {
  tm_context* ctx = NULL;
  tm_mesh* mesh = NULL;
  tm_mesh* creature = NULL;
  tm_signature* signature = NULL;
  tm_mesh_info info;
  tm_creature_options co;
  tm_status status;
  int rc = 1;
  if (tm_version() != TOPOMATCH_VERSION) {
    fprintf(stderr, "%s: header %u, library %u\n", kProgram, (unsigned)TOPOMATCH_VERSION, (unsigned)tm_version());
    return 1;
  }
  if ((status = tm_context_create(NULL, &ctx)) != TM_OK) return fail(ctx, "context", status);
  if ((status = tm_mesh_load_memory(ctx, kObj, strlen(kObj), TM_FORMAT_OBJ, NULL, &mesh)) != TM_OK) {
    rc = fail(ctx, "OBJ", status);
    goto done;
  }
  memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  if ((status = tm_mesh_get_info(ctx, mesh, &info)) != TM_OK) {
    rc = fail(ctx, "info", status);
    goto done;
  }
  if (info.vertex_count != 4 || info.face_count != 4 || fabs(info.bbox_max[0] - 0.1) > 1e-15) {
    fprintf(stderr, "%s: OBJ read as %llu vertices, %llu faces, max x %.17g (want 4, 4, 0.1)\n", kProgram,
            (unsigned long long)info.vertex_count, (unsigned long long)info.face_count, info.bbox_max[0]);
    goto done;
  }
  tm_creature_options_init(&co, sizeof co);
  co.creature = TM_CREATURE_BIPED;
  co.seed = 1;
  co.resolution = 48;
  if ((status = tm_mesh_create_creature(ctx, &co, NULL, &creature)) != TM_OK ||
      (status = tm_signature_compute(ctx, creature, NULL, &signature)) != TM_OK) {
    rc = fail(ctx, "describe", status);
    goto done;
  }
  printf("%s: topomatch %s; OBJ max x %.17g; a biped described\n", kProgram, tm_version_string(), info.bbox_max[0]);
  rc = 0;
done:
  tm_signature_destroy(signature);
  tm_mesh_destroy(creature);
  tm_mesh_destroy(mesh);
  tm_context_destroy(ctx);
  return rc;
}
