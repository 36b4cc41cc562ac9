#pragma once
// A triangle mesh with per-node and per-cell fields as a VTK XML UnstructuredGrid (.vtu,
// ASCII), for looking at meshes and results in ParaView.
//
// Coordinates. FourD sections have x to the right and z downward (CONVENTIONS.md); ParaView
// has y upward. Points are written as (x, -z, 0) in metres, so depth points down on screen
// with ParaView's default view (the free surface z = 0 is y = 0, the section lies at y <= 0).
// This is the one place where the sign of z is turned for display (STYLE.md "one sign
// convention, converted in one place"); a ParaView reader of these files sees y = -depth.
//
// Fields. A field with components == 1 is a scalar, written as is (one value per node or
// per cell, SI units as given). A field with components == 2 is a vector given in FourD
// axes, (ux, uz) with uz positive downward, stored interleaved (ux0, uz0, ux1, uz1, ...); it
// is written as the 3-component VTK vector (ux, -uz, 0), i.e. in the same turned axes as the
// points, so ParaView's glyphs and "Warp By Vector" move points the right way. Other
// component counts are refused.
//
// Cells are VTK_TRIANGLE (type 5). TriMesh triangles are counter-clockwise in (x, z); after
// z -> -z they would be clockwise in ParaView's (x, y), so each triangle (n0, n1, n2) is
// written as (n0, n2, n1): counter-clockwise in (x, y), normal +z (towards the default
// camera). Node indices are unchanged (zero-based, as in TriMesh).
//
// Every file has the Int32 cell arrays "material" and "compartment" from the mesh (their
// names are therefore reserved), then the caller's cell fields.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geomech/mesh.h"

namespace fourd::geomech {

struct VtuField {
  std::string name;             // non-empty, unique within the file
  int components = 1;           // 1: scalar; 2: vector (ux, uz), z down (see above)
  std::vector<double> values;   // components values per node (or per cell), interleaved
};

// Writes `mesh` with its fields to `path` (conventionally ending in ".vtu"). The file is
// written to path + ".tmp" and renamed to `path` when complete, so no half-written file
// remains. Throws InputError naming the path and the item when: a field's name is empty,
// reserved ("material", "compartment") or repeated; a field's components is not 1 or 2; a
// point field does not have components * n_nodes values (cell field: components *
// n_triangles); a value or a node coordinate is not finite (ParaView's ASCII reader cannot
// read NaN or Inf); a triangle refers to a node that does not exist; mesh.material or
// mesh.compartment does not have one entry per triangle; the file cannot be written.
// O(n_nodes + n_triangles + values).
void write_vtu(const std::string& path, const TriMesh& mesh,
               const std::vector<VtuField>& point_fields,
               const std::vector<VtuField>& cell_fields);

// Points, or lines between them, as a VTK XML PolyData (.vtp, ASCII), in the same axes and
// with the same field conventions as write_vtu: e.g. a particle model's disks (each point a
// vertex cell, `lines` empty) or its contacts (a line from disk i's centre to disk j's per
// contact; then the cells are the lines and `cell_fields` has one value per line). Throws
// InputError as write_vtu does: fields of the wrong size, a name empty or repeated, non-finite
// values, a line's end that is not a point, cell fields without lines.
void write_vtp(const std::string& path, const std::vector<Point2>& points,
               const std::vector<VtuField>& point_fields,
               const std::vector<std::array<std::uint32_t, 2>>& lines,
               const std::vector<VtuField>& cell_fields);

}  // namespace fourd::geomech
