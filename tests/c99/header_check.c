/* The public header must compile as strict C99 and link against the shared library. */
#include "topomatch.h"

#include <stdio.h>
#include <string.h>

int main(void) {
  tm_context* ctx = NULL;
  tm_mesh* mesh = NULL;
  tm_mesh* bad = NULL;
  tm_mesh_options options;
  tm_mesh_info info;
  tm_capabilities_info caps;
  tm_signature_kind_info heat;
  tm_distance_options distance;
  tm_heat_distance_options heat_distance;
  static const char off[] = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  if (tm_version() != TOPOMATCH_VERSION) {
    fprintf(stderr, "header/library version mismatch: %u vs %u\n", (unsigned)tm_version(), (unsigned)TOPOMATCH_VERSION);
    return 1;
  }
  if (tm_context_create(NULL, &ctx) != TM_OK) return 1;
  /* The capability query: which kinds this build has, and one kind's saved-format versions. */
  memset(&caps, 0, sizeof caps);
  caps.struct_size = sizeof caps;
  if (tm_capabilities(&caps) != TM_OK || !(caps.signature_kinds & ((uint64_t)1 << TM_SIGNATURE_HEAT))) return 1;
  memset(&heat, 0, sizeof heat);
  heat.struct_size = sizeof heat;
  if (tm_signature_kind_get_info(TM_SIGNATURE_HEAT, &heat) != TM_OK || strcmp(heat.name, "heat") != 0) return 1;
  /* A per-kind link (0.5.0) chained from the shared options, as a C host writes it. */
  if (!(caps.options_types & ((uint64_t)1 << TM_OPTIONS_HEAT_DISTANCE))) return 1;
  if (tm_distance_options_init(&distance, sizeof distance) != TM_OK || distance.next != NULL) return 1;
  if (tm_heat_distance_options_init(&heat_distance, sizeof heat_distance) != TM_OK ||
      heat_distance.type != TM_OPTIONS_HEAT_DISTANCE || heat_distance.spectrum_weight != distance.heat_spectrum_weight)
    return 1;
  distance.next = &heat_distance;
  /* Sized init: a size below the first release's is refused (nothing written), sizeof works. */
  if (tm_mesh_options_init(&options, 4) != TM_ERROR_INVALID_ARGUMENT || tm_context_last_error(NULL)[0] == '\0')
    return 1;
  if (tm_mesh_options_init(&options, sizeof options) != TM_OK || options.struct_size != sizeof options) return 1;
  if (tm_mesh_load_memory(ctx, off, strlen(off), TM_FORMAT_OFF, &options, &mesh) != TM_OK) {
    fprintf(stderr, "%s\n", tm_context_last_error(ctx));
    return 1;
  }
  memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  if (tm_mesh_get_info(ctx, mesh, &info) != TM_OK || info.vertex_count != 4 || info.face_count != 4) return 1;
  if (tm_mesh_load_memory(ctx, "OFF\n", 4, TM_FORMAT_OFF, NULL, &bad) == TM_OK || bad != NULL) return 1;
  printf("C99 consumer: topomatch %s (heat format %u), tetrahedron with %u faces, genus %d; bad input -> %s\n", tm_version_string(),
         (unsigned)heat.format_version, (unsigned)info.face_count, (int)info.genus, tm_status_string(TM_ERROR_TRUNCATED));
  tm_mesh_destroy(mesh);
  tm_context_destroy(ctx);
  return 0;
}
