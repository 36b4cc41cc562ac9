#pragma once
// Conforming triangular meshes of a 2D geological section for the modified-DEM engine
// (thesis ch. 4, Fig 4.2): every layer horizon, unit outline and reservoir outline is a chain
// of mesh edges, so each triangle lies in exactly one material. Meshed with Gmsh's C++ API
// (Debian libgmsh-dev, OpenCASCADE kernel: the geometry is fragmented into a conforming
// partition, then meshed with a size field). Units and axes: CONVENTIONS.md (m, x to the
// right, z down, z = 0 the free surface).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "geomech/polygon.h"

namespace fourd::geomech {

// The geometry of a section. Materials are indices into a caller's list; the mesher only
// carries them. Later entries override earlier ones, as in the scene: layers, then units
// (in order), then reservoirs (in order).
struct SectionGeometry {
  double width = 0, depth = 0;  // m; the section is [0, width] x [0, depth]
  // Bases of the layers, top down: piecewise-linear horizons through (x, z) points with
  // increasing x, constant depth beyond their end points (as scene::horizon_depth). The last
  // layer's base is the section bottom and is not listed, so layer_material has one more
  // entry than horizons. Horizons must not cross (they may touch).
  std::vector<std::vector<Point2>> horizons;
  std::vector<int> layer_material;
  std::vector<Polygon> units;  // polygon units (simple polygons inside the section)
  std::vector<int> unit_material;
  std::vector<Polygon> reservoirs;  // compartments: simple, pairwise disjoint interiors
  std::vector<int> reservoir_material;
  // Faults: polylines (at least two points) inside the section, meshed as chains of mesh edges
  // and refined to size_reservoir like the reservoir outlines. Faults must not cross each
  // other (touching at a point is allowed); they may cross horizons and outlines.
  std::vector<std::vector<Point2>> faults;
};

// Element size: size_reservoir inside the reservoirs, growing away from them by the
// geometric growth rate g (adjacent elements differ by a factor of about g, so the size at a
// distance d from the nearest reservoir outline is h(d) = size_reservoir + (g - 1) d), capped
// at size_background. Without reservoirs, size_background everywhere.
struct MeshOptions {
  double size_background = 200;  // m, > 0
  double size_reservoir = 50;    // m, > 0, <= size_background
  double growth = 1.2;           // [1, 3]
  double min_angle_deg = 10;     // quality threshold: a smallest angle below it is refused
  // Refuse (InputError) before meshing when the estimated triangle count exceeds this, so a
  // mesh finer than memory allows fails at once with the estimate and the fix.
  std::size_t max_triangles = 5'000'000;
};

struct TriMesh {
  std::vector<Point2> nodes;                   // (x, z), m
  // Node indices, counter-clockwise in (x, z) (signed area > 0, as Polygon::signed_area).
  // mesh_section orders the triangles along a Z-order curve of their centroids and the nodes
  // by first use (memory locality for the explicit cycle).
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> material;                   // per triangle, from SectionGeometry
  std::vector<int> compartment;                // per triangle: reservoir index, -1 outside

  double area(std::size_t t) const;            // m^2, > 0
  Point2 centroid(std::size_t t) const;
};

struct MeshQuality {
  double min_angle_deg = 0, max_angle_deg = 0;  // over all triangles
  std::size_t n_triangles = 0, n_nodes = 0;
  std::size_t n_obtuse = 0;                     // largest angle > 90 degrees (thesis 4.2.4,
                                                // Fig 4.7: one cluster edge is "imaginary")
  std::size_t n_below_20deg = 0;                // smallest angle below 20 degrees
  std::vector<double> min_angle_per_triangle;   // degrees, per triangle
};

// Smallest and largest angles per triangle and the counts above. O(n_triangles).
MeshQuality mesh_quality(const TriMesh& mesh);

// Checks the geometry (finite values, positive section size, horizons inside the section
// with increasing x, units and reservoirs simple polygons inside the section, reservoirs
// below z = 0 with disjoint interiors, material vectors of the right sizes) and the options
// (ranges above). Throws InputError naming the item (e.g. "reservoirs[1]"), the value and the
// rule.
void validate(const SectionGeometry& geometry, const MeshOptions& options);

// Estimated triangle count of mesh_section for these sizes (the integral of one equilateral
// triangle of the local size per area; within 25 % of Gmsh's count on the scenes tried, within
// a factor 2 by test). Used to refuse meshes before they are made.
double estimate_triangles(const SectionGeometry& geometry, const MeshOptions& options);

// Meshes the section. Each triangle's material is the one at its centroid by the override
// rule above; compartment likewise. Throws InputError for bad geometry or options, for an
// estimated triangle count above options.max_triangles, and for a mesh whose smallest angle
// is below options.min_angle_deg (naming the angle, where it is and the fix). Thread-safe
// (Gmsh is global; calls are serialised).
TriMesh mesh_section(const SectionGeometry& geometry, const MeshOptions& options);

// A polygon approximating the ellipse with the given centre and semi-axes (m), vertices
// counter-clockwise, with enough vertices that no chord deviates from the ellipse by more
// than max_chord_error (m) and at least 32.
Polygon ellipse_polygon(Point2 centre, double semi_axis_x, double semi_axis_z,
                        double max_chord_error);

}  // namespace fourd::geomech
