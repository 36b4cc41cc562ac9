#include "geomech/polygon.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace fourd::geomech {
double orient2d(const Point2& o, const Point2& a, const Point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Distance from p to the segment [a, b].
double segment_distance(const Point2& p, const Point2& a, const Point2& b) {
  const double ex = b[0] - a[0], ez = b[1] - a[1];
  const double len2 = ex * ex + ez * ez;
  double s = len2 > 0.0 ? ((p[0] - a[0]) * ex + (p[1] - a[1]) * ez) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + s * ex), p[1] - (a[1] + s * ez));
}

// Whether the closed segments [a, b] and [c, d] share a point; `tol` is an area tolerance
// for collinearity.
bool segments_touch(const Point2& a, const Point2& b, const Point2& c, const Point2& d,
                    double tol) {
  const double d1 = orient2d(c, d, a), d2 = orient2d(c, d, b);
  const double d3 = orient2d(a, b, c), d4 = orient2d(a, b, d);
  auto sgn = [tol](double v) { return v > tol ? 1 : (v < -tol ? -1 : 0); };
  const int s1 = sgn(d1), s2 = sgn(d2), s3 = sgn(d3), s4 = sgn(d4);
  if (s1 * s2 < 0 && s3 * s4 < 0) return true;
  auto on_segment = [](const Point2& p, const Point2& q, const Point2& r) {
    // r collinear with p-q: is it within their bounding box?
    return std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) &&
           std::min(p[1], q[1]) <= r[1] && r[1] <= std::max(p[1], q[1]);
  };
  if (s1 == 0 && on_segment(c, d, a)) return true;
  if (s2 == 0 && on_segment(c, d, b)) return true;
  if (s3 == 0 && on_segment(a, b, c)) return true;
  if (s4 == 0 && on_segment(a, b, d)) return true;
  return false;
}

namespace {

bool point_in_triangle(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  // Closed test for a counter-clockwise triangle.
  return orient2d(a, b, p) >= 0.0 && orient2d(b, c, p) >= 0.0 && orient2d(c, a, p) >= 0.0;
}

}  // namespace

double Polygon::signed_area() const {
  const std::size_t n = vertices.size();
  double twice = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& p = vertices[i];
    const Point2& q = vertices[(i + 1) % n];
    twice += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * twice;
}

double Polygon::area() const { return std::abs(signed_area()); }

double Polygon::diameter() const {
  double d = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i)
    for (std::size_t j = i + 1; j < vertices.size(); ++j)
      d = std::max(d, std::hypot(vertices[i][0] - vertices[j][0], vertices[i][1] - vertices[j][1]));
  return d;
}

double Polygon::boundary_tolerance() const {
  if (vertices.empty()) return 0.0;
  double xmin = vertices[0][0], xmax = xmin, zmin = vertices[0][1], zmax = zmin;
  for (const Point2& p : vertices) {
    xmin = std::min(xmin, p[0]);
    xmax = std::max(xmax, p[0]);
    zmin = std::min(zmin, p[1]);
    zmax = std::max(zmax, p[1]);
  }
  return 1e-9 * std::hypot(xmax - xmin, zmax - zmin);
}

bool Polygon::contains(double x, double z) const {
  const std::size_t n = vertices.size();
  if (n < 3) return false;
  const Point2 p{x, z};
  const double tol = boundary_tolerance();
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2& a = vertices[i];
    const Point2& b = vertices[j];
    if (segment_distance(p, a, b) <= tol) return true;
    // Crossing number: edges straddling the horizontal line through p, crossing right of p.
    if ((a[1] > z) != (b[1] > z)) {
      const double x_cross = a[0] + (z - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
      if (x < x_cross) inside = !inside;
    }
  }
  return inside;
}

void validate_reservoir_polygon(const Polygon& polygon, const std::string& what) {
  validate_simple_polygon(polygon, what);
  const auto& v = polygon.vertices;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i][1] > 0.0))
      throw InputError(fmt::format(
          "{} polygon vertex {} = ({}, {}) m: z = {} must be > 0 (below the free surface z = 0, "
          "z positive down); move the reservoir down",
          what, i, v[i][0], v[i][1], v[i][1]));
}

void validate_simple_polygon(const Polygon& polygon, const std::string& what) {
  const auto& v = polygon.vertices;
  const std::size_t n = v.size();
  if (n < 3)
    throw InputError(fmt::format(
        "{} polygon has {} vertices: a polygon needs at least 3 (x, z) vertices", what, n));
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i][0]) || !std::isfinite(v[i][1]))
      throw InputError(fmt::format("{} polygon vertex {} = ({}, {}) m: coordinates must be finite",
                                   what, i, v[i][0], v[i][1]));
  const double diam = polygon.diameter();
  // Simple: non-adjacent edges must not touch; adjacent edges share only their common vertex.
  const double tol = 1e-12 * diam * diam;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = v[i];
    const Point2& b = v[(i + 1) % n];
    if (a == b)
      throw InputError(fmt::format("{} polygon vertices {} and {} coincide at ({}, {}) m", what, i,
                                   (i + 1) % n, a[0], a[1]));
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      if (adjacent) continue;
      const Point2& c = v[j];
      const Point2& d = v[(j + 1) % n];
      if (segments_touch(a, b, c, d, tol))
        throw InputError(fmt::format(
            "{} polygon edges {} ({}, {})-({}, {}) and {} ({}, {})-({}, {}) m cross or touch: "
            "the outline must be a simple polygon",
            what, i, a[0], a[1], b[0], b[1], j, c[0], c[1], d[0], d[1]));
    }
  }
  const double area = polygon.area();
  if (!(diam > 0.0) || !(area > 1e-12 * diam * diam))
    throw InputError(fmt::format(
        "{} polygon area = {} m^2 with diameter {} m: the polygon is degenerate (area must be "
        "> 1e-12 * diameter^2)",
        what, area, diam));
  // Adjacent edges folding back onto each other (a spike) also make it non-simple.
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& prev = v[(i + n - 1) % n];
    const Point2& cur = v[i];
    const Point2& next = v[(i + 1) % n];
    const double c = orient2d(prev, cur, next);
    const double dot =
        (cur[0] - prev[0]) * (next[0] - cur[0]) + (cur[1] - prev[1]) * (next[1] - cur[1]);
    if (std::abs(c) <= tol && dot < 0.0)
      throw InputError(fmt::format(
          "{} polygon folds back on itself at vertex {} ({}, {}) m: the outline must be a simple "
          "polygon",
          what, i, cur[0], cur[1]));
  }
}

Polygon counter_clockwise(const Polygon& polygon) {
  Polygon out = polygon;
  if (out.signed_area() < 0.0) std::reverse(out.vertices.begin(), out.vertices.end());
  return out;
}

std::vector<Triangle> triangulate(const Polygon& polygon) {
  const Polygon ccw = counter_clockwise(polygon);
  std::vector<Point2> ring = ccw.vertices;
  const double diam = ccw.diameter();
  const double collinear = 1e-14 * diam * diam;
  std::vector<Triangle> triangles;
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    bool clipped = false;
    for (std::size_t i = 0; i < n && !clipped; ++i) {
      const Point2& a = ring[(i + n - 1) % n];
      const Point2& b = ring[i];
      const Point2& c = ring[(i + 1) % n];
      const double turn = orient2d(a, b, c);
      if (std::abs(turn) <= collinear) {
        // b lies on the chord a-c: dropping it leaves the outline unchanged.
        ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
        clipped = true;
        break;
      }
      if (turn < 0.0) continue;  // reflex vertex
      bool empty = true;
      for (std::size_t j = 0; j < n && empty; ++j) {
        if (j == i || j == (i + 1) % n || j == (i + n - 1) % n) continue;
        if (ring[j] == a || ring[j] == b || ring[j] == c) continue;
        if (point_in_triangle(ring[j], a, b, c)) empty = false;
      }
      if (!empty) continue;
      triangles.push_back({a, b, c});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped)
      throw NumericalError(fmt::format(
          "triangulate: no ear found with {} vertices left; the polygon is not simple (check "
          "it with validate_reservoir_polygon)",
          ring.size()));
  }
  if (ring.size() == 3 && std::abs(orient2d(ring[0], ring[1], ring[2])) > collinear)
    triangles.push_back({ring[0], ring[1], ring[2]});
  return triangles;
}

}  // namespace fourd::geomech
