#pragma once
// A structured triangle mesh of a rectangle, independent of Gmsh: nx x nz cells, each split
// into two triangles along alternating diagonals (a "union jack"-free criss-cross pattern that
// keeps the mesh symmetric under x -> width - x for even nx). For tests, benchmarks and
// uniaxial-strain checks where the mesh must be known exactly. Material 0 everywhere,
// compartment -1, unless a caller edits them.
#include "geomech/mesh.h"

namespace fourd::geomech {

// Rectangle [x0, x0 + width] x [z0, z0 + depth], m; nx, nz >= 1. Node (i, k) has index
// k (nx + 1) + i. Throws InputError for non-positive sizes or counts.
TriMesh structured_mesh(double x0, double z0, double width, double depth, int nx, int nz);

}  // namespace fourd::geomech
