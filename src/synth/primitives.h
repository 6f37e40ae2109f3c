// Generated test meshes: manifold, consistently oriented with outward normals, no duplicate
// vertices. Used by tests and benchmarks; every shape is centred at the origin.
#pragma once

#include "io/triangle_soup.h"

#include <cstdint>

namespace topomatch {

// Subdivided icosahedron projected onto the sphere: 10 * 4^s + 2 vertices. s <= 9.
TriangleSoup icosphere(uint32_t subdivisions, double radius = 1.0);

// Latitude/longitude sphere with two poles: rings >= 2 latitude bands, segments >= 3.
TriangleSoup uv_sphere(uint32_t rings, uint32_t segments, double radius = 1.0);

// Tube along z from -height/2 to height/2 with two boundary loops; rings >= 1 bands of
// segments >= 3 vertices. Alternate rings are turned by half a segment so the triangles are
// close to equilateral (better conditioned cotangent weights than split quads).
TriangleSoup open_cylinder(double radius, double height, uint32_t segments, uint32_t rings);

// The open cylinder closed by flat discs of cap_rings >= 1 concentric bands each.
TriangleSoup capped_cylinder(double radius, double height, uint32_t segments, uint32_t rings,
                             uint32_t cap_rings);

// Cylinder of the given straight length closed by hemispheres of cap_rings >= 1 bands each;
// total length is length + 2 * radius.
TriangleSoup capsule(double radius, double length, uint32_t segments, uint32_t rings,
                     uint32_t cap_rings);

// Ring torus around z: major radius R > minor radius r; major_segments, minor_segments >= 3.
TriangleSoup torus(double major_radius, double minor_radius, uint32_t major_segments,
                   uint32_t minor_segments);

// Regular tetrahedron inscribed in the sphere of the given radius.
TriangleSoup tetrahedron(double radius = 1.0);

// Axis-aligned cube of the given edge length, each face split into n x n squares (n >= 1).
TriangleSoup cube(double size = 1.0, uint32_t subdivisions = 1);

// Flat open rectangle in the z = 0 plane, normal +z, nx x ny squares (each split in two).
TriangleSoup grid_plane(double width, double height, uint32_t nx, uint32_t ny);

}  // namespace topomatch
