#pragma once
// Reservoir outlines in the (x, z) section plane: a simple polygon, z down (CONVENTIONS.md).
// Used by the analytic engines (geomech/geertsma.h) to integrate nuclei of strain over the
// reservoir and by the drivers to mark reservoir nodes.
#include <array>
#include <string>
#include <vector>

namespace fourd::geomech {

using Point2 = std::array<double, 2>;  // (x, z), m
using Triangle = std::array<Point2, 3>;

// A simple polygon (no self-intersections), vertices in metres as (x, z), either orientation,
// the closing edge (last -> first) implied. Holes are not supported.
struct Polygon {
  std::vector<Point2> vertices;

  // True for points inside or on the boundary (closed polygon). A point within
  // boundary_tolerance() of an edge counts as on it.
  bool contains(double x, double z) const;
  // Enclosed area, m^2 (positive for either orientation).
  double area() const;
  // Shoelace area, positive when the vertices run counter-clockwise in the (x, z) plane
  // (x to the right as the first axis, z as the second).
  double signed_area() const;
  // Largest vertex-to-vertex distance, m (O(n^2)).
  double diameter() const;
  // Distance below which a point counts as on an edge: 1e-9 * the diagonal of the bounding
  // box (O(n); the same tolerance log_potential_derivatives uses for "on an edge").
  double boundary_tolerance() const;
};

// Twice the signed area of the triangle o, a, b: > 0 when counter-clockwise in (x, z).
double orient2d(const Point2& o, const Point2& a, const Point2& b);
// Distance from p to the segment [a, b], m.
double segment_distance(const Point2& p, const Point2& a, const Point2& b);
// Whether the closed segments [a, b] and [c, d] share a point; `tol` is an area tolerance
// (of orient2d) for collinearity.
bool segments_touch(const Point2& a, const Point2& b, const Point2& c, const Point2& d, double tol);

// Checks an outline: at least 3 vertices, finite coordinates, non-zero area, simple (no two
// edges cross or overlap, no fold-back). Throws InputError naming `what`, the vertex or edges
// and the rule.
void validate_simple_polygon(const Polygon& polygon, const std::string& what);

// Checks a reservoir outline: at least 3 vertices, finite coordinates, every vertex strictly
// below the free surface (z > 0), non-zero area, simple (no two edges cross or overlap).
// Throws InputError naming `what` (e.g. "reservoir"), the vertex and value, and the rule.
void validate_reservoir_polygon(const Polygon& polygon, const std::string& what = "reservoir");

// The same polygon with its vertices counter-clockwise in (x, z) (signed_area() > 0).
Polygon counter_clockwise(const Polygon& polygon);

// Ear-clipping triangulation of a simple polygon (either orientation): n - 2 triangles for n
// vertices (fewer when collinear vertices are dropped), each counter-clockwise in (x, z),
// areas summing to area(). O(n^2) per ear, meant for outlines of tens to hundreds of vertices.
// Throws NumericalError if no ear is found (the polygon is not simple).
std::vector<Triangle> triangulate(const Polygon& polygon);

}  // namespace fourd::geomech
