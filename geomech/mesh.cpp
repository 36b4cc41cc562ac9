#include "geomech/mesh.h"

#include "geomech/section_column.h"

#include <fmt/format.h>
#include <gmsh.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>

#include "core/error.h"

namespace fourd::geomech {
namespace {

constexpr double kPi = 3.14159265358979323846;

double outline_distance(const Polygon& polygon, const Point2& p) {
  const auto& v = polygon.vertices;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i)
    d = std::min(d, segment_distance(p, v[i], v[(i + 1) % v.size()]));
  return d;
}

// Inside and farther than boundary_tolerance() from the outline.
bool strictly_inside(const Polygon& polygon, const Point2& p) {
  return polygon.contains(p[0], p[1]) &&
         outline_distance(polygon, p) > polygon.boundary_tolerance();
}

int sign(double v, double tol) { return v > tol ? 1 : (v < -tol ? -1 : 0); }

// Segments crossing at a single point interior to both (touching and overlap excluded).
bool segments_cross_properly(const Point2& a, const Point2& b, const Point2& c, const Point2& d,
                             double tol) {
  return sign(orient2d(c, d, a), tol) * sign(orient2d(c, d, b), tol) < 0 &&
         sign(orient2d(a, b, c), tol) * sign(orient2d(a, b, d), tol) < 0;
}

std::string point_text(const Point2& p) { return fmt::format("({}, {})", p[0], p[1]); }

void validate_inside_section(const Polygon& polygon, const std::string& what, double width,
                             double depth) {
  for (std::size_t i = 0; i < polygon.vertices.size(); ++i) {
    const Point2& p = polygon.vertices[i];
    if (p[0] < 0.0 || p[0] > width || p[1] < 0.0 || p[1] > depth)
      throw InputError(fmt::format(
          "{}: vertex {} {} m lies outside the section [0, {}] x [0, {}] m: polygons must lie "
          "inside the section (on its boundary is allowed); move the vertex or enlarge the "
          "section",
          what, i, point_text(p), width, depth));
  }
}

// The horizon as a polyline from x = 0 to x = width (end points inserted or clipped),
// consecutive duplicates dropped.
std::vector<Point2> section_polyline(const std::vector<Point2>& horizon, double width) {
  std::vector<Point2> out{{0.0, horizon_depth_at(horizon, 0.0)}};
  for (const Point2& p : horizon)
    if (p[0] > 0.0 && p[0] < width && p != out.back()) out.push_back(p);
  const Point2 last{width, horizon_depth_at(horizon, width)};
  if (last != out.back()) out.push_back(last);
  return out;
}

}  // namespace

// Estimated triangle count: the integral of 1 / (equilateral area sqrt(3)/4 h^2) over the
// section. The area within distance d of the reservoirs is taken as Steiner's formula for
// convex outlines, A(d) = A_res + P d + n_res pi d^2 (P the summed perimeters), capped at the
// section area. Overlapping growth zones and zones cut by the section boundary make it too
// high, Gmsh's triangles being somewhat smaller than equilateral ones of side h makes it too
// low; on the scenes tried it came within 25 % of Gmsh's count (the test requires a factor 2).
double estimate_triangles(const SectionGeometry& g, const MeshOptions& o) {
  const double section_area = g.width * g.depth;
  const double per_area = 4.0 / std::sqrt(3.0);
  const double hb = o.size_background, hr = o.size_reservoir;
  if (g.reservoirs.empty()) return per_area * section_area / (hb * hb);
  double a_res = 0.0, perimeter = 0.0;
  for (const Polygon& r : g.reservoirs) {
    a_res += r.area();
    for (std::size_t i = 0; i < r.vertices.size(); ++i) {
      const Point2& a = r.vertices[i];
      const Point2& b = r.vertices[(i + 1) % r.vertices.size()];
      perimeter += std::hypot(b[0] - a[0], b[1] - a[1]);
    }
  }
  a_res = std::min(a_res, section_area);
  const double n_res = static_cast<double>(g.reservoirs.size());
  auto zone_area = [&](double d) {
    return std::min(section_area, a_res + perimeter * d + n_res * kPi * d * d);
  };
  // Distance where the size reaches size_background, and where the zone fills the section.
  const double d_cap =
      o.growth > 1.0 ? (hb - hr) / (o.growth - 1.0) : std::numeric_limits<double>::infinity();
  const double d_full =
      (-perimeter +
       std::sqrt(perimeter * perimeter + 4.0 * n_res * kPi * std::max(0.0, section_area - a_res))) /
      (2.0 * n_res * kPi);
  const double d_end = std::min(d_cap, d_full);
  double count = per_area * a_res / (hr * hr);
  // Midpoint rule on the growth zone: dA = (P + 2 n pi d) dd, h = hr + (g - 1) d.
  constexpr int n_steps = 400;
  const double step = d_end / n_steps;
  for (int k = 0; k < n_steps; ++k) {
    const double d = (k + 0.5) * step;
    const double h = std::min(hb, hr + (o.growth - 1.0) * d);
    count += per_area * (perimeter + 2.0 * n_res * kPi * d) * step / (h * h);
  }
  count += per_area * std::max(0.0, section_area - zone_area(d_end)) / (hb * hb);
  return count;
}

namespace {

// Gmsh keeps one global state: initialise once, serialise every call.
std::mutex& gmsh_mutex() {
  static std::mutex m;
  return m;
}

void ensure_gmsh_initialized() {
  static bool initialized = false;
  if (initialized) return;
  gmsh::initialize(0, nullptr, false);
  initialized = true;
}

// Gmsh applies General.NumThreads (and its initialisation) through omp_set_num_threads, which
// would leave every later OpenMP loop of the process (the explicit cycle, the sampler) on one
// thread. Restores the caller's thread count on every exit path.
struct OmpThreadsGuard {
  int threads = omp_get_max_threads();
  ~OmpThreadsGuard() { omp_set_num_threads(threads); }
};

// Removes the call's Gmsh model on every exit path.
struct GmshModelGuard {
  GmshModelGuard() { gmsh::model::add("fourd_section"); }
  ~GmshModelGuard() {
    try {
      gmsh::model::setCurrent("fourd_section");
      gmsh::model::remove();
    } catch (...) {
    }
  }
  GmshModelGuard(const GmshModelGuard&) = delete;
  GmshModelGuard& operator=(const GmshModelGuard&) = delete;
};

std::string num(double v) { return fmt::format("{:.17g}", v); }

// A closed polygon as an OCC plane surface; returns the surface tag.
int add_polygon_surface(const Polygon& polygon) {
  std::vector<int> points, lines;
  for (const Point2& p : polygon.vertices)
    points.push_back(gmsh::model::occ::addPoint(p[0], p[1], 0.0));
  for (std::size_t i = 0; i < points.size(); ++i)
    lines.push_back(gmsh::model::occ::addLine(points[i], points[(i + 1) % points.size()]));
  const int loop = gmsh::model::occ::addCurveLoop(lines);
  return gmsh::model::occ::addPlaneSurface({loop});
}

struct RawMesh {
  std::vector<Point2> nodes;
  std::vector<std::array<int, 3>> triangles;
};

RawMesh gmsh_mesh(const SectionGeometry& geometry, const MeshOptions& options) {
  std::lock_guard<std::mutex> lock(gmsh_mutex());
  const OmpThreadsGuard threads;
  ensure_gmsh_initialized();
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 0);
  gmsh::option::setNumber("General.NumThreads", 1);
  GmshModelGuard model;
  namespace occ = gmsh::model::occ;
  namespace field = gmsh::model::mesh::field;

  // Gmsh's (x, y) is our (x, z); orientation is fixed after reading the triangles.
  const int section = occ::addRectangle(0.0, 0.0, 0.0, geometry.width, geometry.depth);
  gmsh::vectorpair tools;
  for (const auto& horizon : geometry.horizons) {
    const std::vector<Point2> line = section_polyline(horizon, geometry.width);
    const bool on_top =
        std::all_of(line.begin(), line.end(), [](const Point2& p) { return p[1] <= 0.0; });
    const bool on_bottom = std::all_of(line.begin(), line.end(),
                                       [&](const Point2& p) { return p[1] >= geometry.depth; });
    if (on_top || on_bottom) continue;  // the section boundary already is that horizon
    std::vector<int> points;
    for (const Point2& p : line) points.push_back(occ::addPoint(p[0], p[1], 0.0));
    for (std::size_t i = 0; i + 1 < points.size(); ++i)
      tools.push_back({1, occ::addLine(points[i], points[i + 1])});
  }
  for (const Polygon& unit : geometry.units) tools.push_back({2, add_polygon_surface(unit)});
  const std::size_t first_reservoir_tool = tools.size();
  for (const Polygon& reservoir : geometry.reservoirs)
    tools.push_back({2, add_polygon_surface(reservoir)});
  const std::size_t first_fault_tool = tools.size();
  for (const auto& fault : geometry.faults) {
    std::vector<int> points;
    for (const Point2& p : fault) points.push_back(occ::addPoint(p[0], p[1], 0.0));
    for (std::size_t i = 0; i + 1 < points.size(); ++i) tools.push_back({1, occ::addLine(points[i], points[i + 1])});
  }

  gmsh::vectorpair fragments;
  std::vector<gmsh::vectorpair> fragment_map;  // object first, then the tools in order
  occ::fragment({{2, section}}, tools, fragments, fragment_map);
  occ::synchronize();

  const double hb = options.size_background, hr = options.size_reservoir;
  int size_field = 0;
  // The fault curves after fragmenting (refined like the reservoir outlines).
  std::vector<double> fault_curves;
  for (std::size_t t = first_fault_tool; t < tools.size(); ++t)
    for (const auto& dt : fragment_map.at(1 + t))
      if (dt.first == 1) fault_curves.push_back(dt.second);
  if (geometry.reservoirs.empty() && fault_curves.empty()) {
    size_field = field::add("MathEval");
    field::setString(size_field, "F", num(hb));
  } else {
    gmsh::vectorpair reservoir_surfaces;
    for (std::size_t r = 0; r < geometry.reservoirs.size(); ++r)
      for (const auto& dt : fragment_map.at(1 + first_reservoir_tool + r))
        if (dt.first == 2) reservoir_surfaces.push_back(dt);
    gmsh::vectorpair outline;
    if (!reservoir_surfaces.empty()) gmsh::model::getBoundary(reservoir_surfaces, outline, true, false, false);
    std::vector<double> curves = fault_curves, surfaces;
    for (const auto& dt : outline) curves.push_back(std::abs(dt.second));
    for (const auto& dt : reservoir_surfaces) surfaces.push_back(dt.second);
    // The Distance field samples each curve at evenly spaced points; a spacing of a quarter
    // of size_reservoir keeps the distance error below size_reservoir / 8.
    double longest = 0.0;
    for (double c : curves) {
      double xmin, ymin, zmin, xmax, ymax, zmax;
      gmsh::model::getBoundingBox(1, static_cast<int>(c), xmin, ymin, zmin, xmax, ymax, zmax);
      longest = std::max(longest, std::hypot(xmax - xmin, ymax - ymin));
    }
    const double n_samples = std::clamp(std::ceil(longest / (0.25 * hr)) + 1.0, 2.0, 1e5);
    const int distance = field::add("Distance");
    field::setNumbers(distance, "CurvesList", curves);
    field::setNumber(distance, "NumPointsPerCurve", n_samples);
    // h(d) = size_reservoir + (growth - 1) d, capped at size_background (mesh.h).
    const int graded = field::add("MathEval");
    field::setString(graded, "F",
                     fmt::format("min({}, {} + {} * F{})", num(hb), num(hr),
                                 num(options.growth - 1.0), distance));
    // Inside the compartments the distance to the outline would grow the size again.
    const int constant = field::add("MathEval");
    field::setString(constant, "F", num(hr));
    if (surfaces.empty()) {
      size_field = graded;
    } else {
      const int inside = field::add("Restrict");
      field::setNumber(inside, "IField", constant);
      field::setNumbers(inside, "SurfacesList", surfaces);
      size_field = field::add("Min");
      field::setNumbers(size_field, "FieldsList", {double(graded), double(inside)});
    }
  }
  field::setAsBackgroundMesh(size_field);
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.MeshSizeMin", hr);
  gmsh::option::setNumber("Mesh.MeshSizeMax", hb);
  // Delaunay (5) rather than Frontal-Delaunay (6): on the test scenes and graded variants
  // (growth 1 to 2) its smallest angle away from sharp geometric wedges was 22-34 degrees,
  // against 19-39 for Frontal-Delaunay, for 5-12 % more triangles.
  gmsh::option::setNumber("Mesh.Algorithm", 5);
  gmsh::option::setNumber("Mesh.ElementOrder", 1);
  gmsh::option::setNumber("Mesh.RecombineAll", 0);
  gmsh::model::mesh::generate(2);

  std::vector<std::size_t> node_tags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);
  std::vector<std::size_t> element_tags, element_nodes;
  gmsh::model::mesh::getElementsByType(2, element_tags, element_nodes);

  std::size_t max_tag = 0;
  for (std::size_t t : node_tags) max_tag = std::max(max_tag, t);
  std::vector<std::size_t> position(max_tag + 1, std::numeric_limits<std::size_t>::max());
  for (std::size_t i = 0; i < node_tags.size(); ++i) position[node_tags[i]] = i;
  // Compact numbering, in order of first use by a triangle.
  std::vector<int> index(max_tag + 1, -1);
  RawMesh mesh;
  mesh.triangles.reserve(element_tags.size());
  for (std::size_t e = 0; e < element_tags.size(); ++e) {
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const std::size_t tag = element_nodes[3 * e + k];
      if (tag > max_tag || position[tag] == std::numeric_limits<std::size_t>::max())
        throw NumericalError(fmt::format(
            "mesh_section: Gmsh triangle {} refers to node {} which it did not return; report "
            "the geometry",
            element_tags[e], tag));
      if (index[tag] < 0) {
        index[tag] = static_cast<int>(mesh.nodes.size());
        mesh.nodes.push_back({coords[3 * position[tag]], coords[3 * position[tag] + 1]});
      }
      tri[k] = index[tag];
    }
    if (orient2d(mesh.nodes[tri[0]], mesh.nodes[tri[1]], mesh.nodes[tri[2]]) < 0.0)
      std::swap(tri[1], tri[2]);
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

}  // namespace

double TriMesh::area(std::size_t t) const {
  const auto& tri = triangles.at(t);
  return 0.5 * orient2d(nodes[tri[0]], nodes[tri[1]], nodes[tri[2]]);
}

Point2 TriMesh::centroid(std::size_t t) const {
  const auto& tri = triangles.at(t);
  const Point2 &a = nodes[tri[0]], &b = nodes[tri[1]], &c = nodes[tri[2]];
  return {(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0};
}

MeshQuality mesh_quality(const TriMesh& mesh) {
  MeshQuality q;
  q.n_triangles = mesh.triangles.size();
  q.n_nodes = mesh.nodes.size();
  q.min_angle_per_triangle.resize(q.n_triangles);
  q.min_angle_deg = q.n_triangles ? 180.0 : 0.0;
  q.max_angle_deg = 0.0;
  for (std::size_t t = 0; t < q.n_triangles; ++t) {
    const auto& tri = mesh.triangles[t];
    double smallest = 180.0, largest = 0.0;
    for (int k = 0; k < 3; ++k) {
      const Point2& o = mesh.nodes[tri[k]];
      const Point2& a = mesh.nodes[tri[(k + 1) % 3]];
      const Point2& b = mesh.nodes[tri[(k + 2) % 3]];
      const double ax = a[0] - o[0], az = a[1] - o[1], bx = b[0] - o[0], bz = b[1] - o[1];
      // atan2 of |cross| and dot: accurate for small and near-180-degree angles alike.
      const double angle = std::atan2(std::abs(ax * bz - az * bx), ax * bx + az * bz) * 180.0 / kPi;
      smallest = std::min(smallest, angle);
      largest = std::max(largest, angle);
    }
    q.min_angle_per_triangle[t] = smallest;
    q.min_angle_deg = std::min(q.min_angle_deg, smallest);
    q.max_angle_deg = std::max(q.max_angle_deg, largest);
    if (largest > 90.0) ++q.n_obtuse;
    if (smallest < 20.0) ++q.n_below_20deg;
  }
  return q;
}

void validate(const SectionGeometry& geometry, const MeshOptions& options) {
  const double width = geometry.width, depth = geometry.depth;
  if (!std::isfinite(width) || !(width > 0.0) || !std::isfinite(depth) || !(depth > 0.0))
    throw InputError(fmt::format("section width = {} m, depth = {} m: both must be finite and > 0",
                                 width, depth));

  const auto& o = options;
  if (!std::isfinite(o.size_background) || !(o.size_background > 0.0))
    throw InputError(
        fmt::format("mesh size_background = {} m: must be finite and > 0", o.size_background));
  if (!std::isfinite(o.size_reservoir) || !(o.size_reservoir > 0.0))
    throw InputError(
        fmt::format("mesh size_reservoir = {} m: must be finite and > 0", o.size_reservoir));
  if (o.size_reservoir > o.size_background)
    throw InputError(fmt::format(
        "mesh size_reservoir = {} m > size_background = {} m: the reservoir size must be <= the "
        "background size; lower size_reservoir or raise size_background",
        o.size_reservoir, o.size_background));
  if (!(o.growth >= 1.0 && o.growth <= 3.0))
    throw InputError(fmt::format(
        "mesh growth = {}: the size growth rate must be in [1, 3] (1: uniform size_reservoir, "
        "about 1.1-1.3 for a smooth grading)",
        o.growth));
  if (!(o.min_angle_deg >= 0.0 && o.min_angle_deg < 60.0))
    throw InputError(fmt::format(
        "mesh min_angle_deg = {}: must be in [0, 60) degrees (no triangle has a smallest angle "
        "above 60)",
        o.min_angle_deg));
  if (o.max_triangles == 0) throw InputError("mesh max_triangles = 0: must be > 0");

  const std::size_t n_horizons = geometry.horizons.size();
  for (std::size_t h = 0; h < n_horizons; ++h) {
    const auto& horizon = geometry.horizons[h];
    if (horizon.empty())
      throw InputError(
          fmt::format("horizons[{}]: no points: a horizon needs at least one (x, z) "
                      "point",
                      h));
    for (std::size_t i = 0; i < horizon.size(); ++i) {
      const Point2& p = horizon[i];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
        throw InputError(fmt::format("horizons[{}]: point {} {} m: coordinates must be finite", h,
                                     i, point_text(p)));
      if (p[1] < 0.0 || p[1] > depth)
        throw InputError(fmt::format(
            "horizons[{}]: point {} {} m: z = {} lies outside the section depth [0, {}] m; move "
            "the point or deepen the section",
            h, i, point_text(p), p[1], depth));
      if (i > 0 && !(p[0] > horizon[i - 1][0]))
        throw InputError(fmt::format(
            "horizons[{}]: point {} {} m: x = {} must be greater than x = {} of point {} (points "
            "in increasing x)",
            h, i, point_text(p), p[0], horizon[i - 1][0], i - 1));
    }
    if (h > 0) {
      // Both horizons are piecewise linear, so checking at every break point of either (and
      // the section sides) suffices.
      const auto& above = geometry.horizons[h - 1];
      std::vector<double> xs{0.0, width};
      for (const Point2& p : above) xs.push_back(p[0]);
      for (const Point2& p : horizon) xs.push_back(p[0]);
      const double tol = 1e-9 * depth;
      for (double x : xs) {
        if (x < 0.0 || x > width) continue;
        const double z_above = horizon_depth_at(above, x), z_here = horizon_depth_at(horizon, x);
        if (z_here < z_above - tol)
          throw InputError(fmt::format(
              "horizons[{}] at x = {} m: z = {} m lies above horizons[{}] (z = {} m): horizons "
              "are listed top down and must not cross (they may touch); reorder them or move the "
              "points",
              h, x, z_here, h - 1, z_above));
      }
    }
  }
  if (geometry.layer_material.size() != n_horizons + 1)
    throw InputError(fmt::format(
        "layer_material has {} entries for {} horizons: it needs one per layer, {} (the last "
        "layer's base is the section bottom)",
        geometry.layer_material.size(), n_horizons, n_horizons + 1));

  for (std::size_t u = 0; u < geometry.units.size(); ++u) {
    const std::string what = fmt::format("units[{}]", u);
    validate_simple_polygon(geometry.units[u], what);
    validate_inside_section(geometry.units[u], what, width, depth);
  }
  if (geometry.unit_material.size() != geometry.units.size())
    throw InputError(fmt::format("unit_material has {} entries for {} units: it needs one per unit",
                                 geometry.unit_material.size(), geometry.units.size()));

  const auto& res = geometry.reservoirs;
  for (std::size_t r = 0; r < res.size(); ++r) {
    const std::string what = fmt::format("reservoirs[{}]", r);
    validate_reservoir_polygon(res[r], what);
    validate_inside_section(res[r], what, width, depth);
  }
  // Disjoint interiors: no proper edge crossing, and no vertex, edge midpoint or interior
  // point (ear-triangle centroid) of one strictly inside the other. The midpoints and interior
  // points catch overlaps whose outlines only touch (e.g. identical or nested outlines).
  for (std::size_t r = 0; r < res.size(); ++r) {
    for (std::size_t s = r + 1; s < res.size(); ++s) {
      const auto& a = res[r].vertices;
      const auto& b = res[s].vertices;
      const double scale = std::max(res[r].diameter(), res[s].diameter());
      const double tol = 1e-12 * scale * scale;
      for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j) {
          const Point2 &p = a[i], &q = a[(i + 1) % a.size()];
          const Point2 &c = b[j], &d = b[(j + 1) % b.size()];
          if (segments_cross_properly(p, q, c, d, tol))
            throw InputError(fmt::format(
                "reservoirs[{}]: edge {} {}-{} m crosses edge {} {}-{} m of reservoirs[{}]: "
                "compartments must not overlap (they may share edges); move the vertices",
                s, j, point_text(c), point_text(d), i, point_text(p), point_text(q), r));
        }
      for (const auto& [inner, outer] : {std::pair{s, r}, std::pair{r, s}}) {
        const auto& v = res[inner].vertices;
        for (std::size_t i = 0; i < v.size(); ++i) {
          if (strictly_inside(res[outer], v[i]))
            throw InputError(fmt::format(
                "reservoirs[{}]: vertex {} {} m lies inside reservoirs[{}]: compartments must "
                "not overlap (they may share edges); move the vertex",
                inner, i, point_text(v[i]), outer));
          const Point2& next = v[(i + 1) % v.size()];
          const Point2 mid{0.5 * (v[i][0] + next[0]), 0.5 * (v[i][1] + next[1])};
          if (strictly_inside(res[outer], mid))
            throw InputError(fmt::format(
                "reservoirs[{}]: edge {} (midpoint {} m) lies inside reservoirs[{}]: "
                "compartments must not overlap (they may share edges); move the vertices",
                inner, i, point_text(mid), outer));
        }
        for (const Triangle& t : triangulate(res[inner])) {
          const Point2 c{(t[0][0] + t[1][0] + t[2][0]) / 3.0, (t[0][1] + t[1][1] + t[2][1]) / 3.0};
          if (strictly_inside(res[outer], c))
            throw InputError(fmt::format(
                "reservoirs[{}]: its interior point {} m lies inside reservoirs[{}]: "
                "compartments must not overlap (they may share edges); move the outlines apart",
                inner, point_text(c), outer));
        }
      }
    }
  }
  if (geometry.reservoir_material.size() != res.size())
    throw InputError(fmt::format(
        "reservoir_material has {} entries for {} reservoirs: it needs one per reservoir",
        geometry.reservoir_material.size(), res.size()));

  const auto& faults = geometry.faults;
  const double size_tol = 1e-9 * std::max(width, depth);
  for (std::size_t f = 0; f < faults.size(); ++f) {
    if (faults[f].size() < 2)
      throw InputError(fmt::format("faults[{}]: {} point(s): a fault needs at least two points", f, faults[f].size()));
    for (std::size_t i = 0; i < faults[f].size(); ++i) {
      const Point2& p = faults[f][i];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
        throw InputError(fmt::format("faults[{}]: point {} {} m: coordinates must be finite", f, i, point_text(p)));
      if (p[0] < 0.0 || p[0] > width || p[1] < 0.0 || p[1] > depth)
        throw InputError(fmt::format("faults[{}]: point {} {} m leaves the section [0, {}] x [0, {}] m: faults must lie inside "
                                     "it (on its boundary is allowed); move the point or enlarge the section",
                                     f, i, point_text(p), width, depth));
      if (i > 0 && std::hypot(p[0] - faults[f][i - 1][0], p[1] - faults[f][i - 1][1]) <= size_tol)
        throw InputError(fmt::format("faults[{}]: points {} and {} coincide at {} m: remove one", f, i - 1, i, point_text(p)));
    }
  }
  for (std::size_t f = 0; f < faults.size(); ++f)
    for (std::size_t g = f + 1; g < faults.size(); ++g)
      for (std::size_t i = 0; i + 1 < faults[f].size(); ++i)
        for (std::size_t j = 0; j + 1 < faults[g].size(); ++j) {
          const Point2 &a = faults[f][i], &b = faults[f][i + 1], &c = faults[g][j], &d = faults[g][j + 1];
          const double scale = std::max(std::hypot(b[0] - a[0], b[1] - a[1]), std::hypot(d[0] - c[0], d[1] - c[1]));
          if (segments_cross_properly(a, b, c, d, 1e-12 * scale * scale))
            throw InputError(fmt::format(
                "faults[{}]: segment {} {}-{} m crosses segment {} {}-{} m of faults[{}]: crossing faults have no rule for "
                "which one offsets the other; end one at the other (touching is allowed)",
                g, j, point_text(c), point_text(d), i, point_text(a), point_text(b), f));
        }
}

namespace {

// Interleaves the bits of two 16-bit integers (x in the even bits): the Morton (Z-order) code.
std::uint32_t morton(std::uint32_t x, std::uint32_t z) {
  auto spread = [](std::uint32_t v) {
    v &= 0xFFFF;
    v = (v | (v << 8)) & 0x00FF00FF;
    v = (v | (v << 4)) & 0x0F0F0F0F;
    v = (v | (v << 2)) & 0x33333333;
    v = (v | (v << 1)) & 0x55555555;
    return v;
  };
  return spread(x) | (spread(z) << 1);
}

// Triangles in Z-order of their centroids (on a 65536 x 65536 lattice over the bounding box),
// nodes renumbered in order of first use: neighbours in the mesh become neighbours in memory,
// which the explicit cycle's gather of nodal displacements needs (Gmsh's numbering scatters
// them; measured: about 2x fewer cluster updates per second on 1e5 clusters).
void spatial_order(TriMesh& mesh, const SectionGeometry& g) {
  const std::size_t nt = mesh.triangles.size();
  std::vector<std::pair<std::uint32_t, std::size_t>> key(nt);
  const double sx = 65535.0 / g.width, sz = 65535.0 / g.depth;
  for (std::size_t t = 0; t < nt; ++t) {
    const Point2 c = mesh.centroid(t);
    const auto qx = static_cast<std::uint32_t>(std::clamp(c[0] * sx, 0.0, 65535.0));
    const auto qz = static_cast<std::uint32_t>(std::clamp(c[1] * sz, 0.0, 65535.0));
    key[t] = {morton(qx, qz), t};
  }
  std::sort(key.begin(), key.end());
  std::vector<int> new_index(mesh.nodes.size(), -1);
  std::vector<Point2> nodes;
  nodes.reserve(mesh.nodes.size());
  std::vector<std::array<int, 3>> triangles(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& old = mesh.triangles[key[t].second];
    for (int m = 0; m < 3; ++m) {
      int& ni = new_index[old[m]];
      if (ni < 0) {
        ni = static_cast<int>(nodes.size());
        nodes.push_back(mesh.nodes[old[m]]);
      }
      triangles[t][m] = ni;
    }
  }
  mesh.nodes = std::move(nodes);
  mesh.triangles = std::move(triangles);
}

}  // namespace

TriMesh mesh_section(const SectionGeometry& geometry, const MeshOptions& options) {
  validate(geometry, options);
  const double estimate = estimate_triangles(geometry, options);
  if (estimate > static_cast<double>(options.max_triangles))
    throw InputError(fmt::format(
        "mesh_section: estimated {:.0f} triangles (size_reservoir = {} m, size_background = {} "
        "m, growth = {}) exceed max_triangles = {}: use coarser sizes (the count scales as "
        "1 / size^2) or a larger growth, or raise max_triangles if memory allows",
        estimate, options.size_reservoir, options.size_background, options.growth,
        options.max_triangles));

  RawMesh raw;
  try {
    raw = gmsh_mesh(geometry, options);
  } catch (const Error&) {
    throw;
  } catch (...) {
    std::string last;
    try {
      gmsh::logger::getLastError(last);
    } catch (...) {
    }
    throw NumericalError(fmt::format(
        "mesh_section: Gmsh failed ({}) on a {} x {} m section with {} horizons, {} units and {} "
        "reservoirs; check for nearly coincident features (vertices or edges closer than "
        "size_reservoir) and move them apart",
        last.empty() ? "no message" : last, geometry.width, geometry.depth,
        geometry.horizons.size(), geometry.units.size(), geometry.reservoirs.size()));
  }

  TriMesh mesh;
  mesh.nodes = std::move(raw.nodes);
  mesh.triangles = std::move(raw.triangles);
  const std::size_t n = mesh.triangles.size();
  if (n == 0)
    throw NumericalError(fmt::format(
        "mesh_section: Gmsh returned no triangles for the {} x {} m section; report the geometry",
        geometry.width, geometry.depth));
  spatial_order(mesh, geometry);
  mesh.material.resize(n);
  mesh.compartment.assign(n, -1);
  for (std::size_t t = 0; t < n; ++t) {
    const Point2 c = mesh.centroid(t);
    // Override rule (mesh.h): layer, then units in order, then reservoirs in order.
    const PointClass pc = classify(geometry, c[0], c[1]);
    mesh.material[t] = pc.material;
    mesh.compartment[t] = pc.compartment;
  }

  const MeshQuality quality = mesh_quality(mesh);
  if (quality.min_angle_deg < options.min_angle_deg) {
    const auto worst =
        static_cast<std::size_t>(std::min_element(quality.min_angle_per_triangle.begin(),
                                                  quality.min_angle_per_triangle.end()) -
                                 quality.min_angle_per_triangle.begin());
    const Point2 c = mesh.centroid(worst);
    throw InputError(fmt::format(
        "mesh_section: smallest angle {:.3g} deg (triangle {} of {}, centroid ({:.1f}, {:.1f}) "
        "m) is below min_angle_deg = {}: where two features (horizons, unit or reservoir "
        "outlines) meet at a sharp angle or nearly touch there, move one of them; otherwise use "
        "finer sizes (size_reservoir, size_background) or a growth closer to 1; or lower "
        "min_angle_deg",
        quality.min_angle_deg, worst, n, c[0], c[1], options.min_angle_deg));
  }
  return mesh;
}

Polygon ellipse_polygon(Point2 centre, double semi_axis_x, double semi_axis_z,
                        double max_chord_error) {
  if (!std::isfinite(centre[0]) || !std::isfinite(centre[1]))
    throw InputError(fmt::format("ellipse_polygon: centre {} m: coordinates must be finite",
                                 point_text(centre)));
  if (!std::isfinite(semi_axis_x) || !(semi_axis_x > 0.0) || !std::isfinite(semi_axis_z) ||
      !(semi_axis_z > 0.0))
    throw InputError(
        fmt::format("ellipse_polygon: semi-axes ({}, {}) m: both must be finite and > 0",
                    semi_axis_x, semi_axis_z));
  if (!std::isfinite(max_chord_error) || !(max_chord_error > 0.0))
    throw InputError(fmt::format("ellipse_polygon: max_chord_error = {} m: must be finite and > 0",
                                 max_chord_error));
  // Vertices at equal steps dt of the parameter t, r(t) = centre + (a cos t, b sin t). The
  // chord is the linear interpolant of r between two vertices; its error is bounded by
  // dt^2 / 8 * max|r''| (the Peano kernel of linear interpolation is non-negative) and
  // |r''| <= max(a, b), so dt = sqrt(8 e / max(a, b)) keeps every chord within e.
  const double a_max = std::max(semi_axis_x, semi_axis_z);
  const double n_needed = std::ceil(2.0 * kPi / std::sqrt(8.0 * max_chord_error / a_max));
  constexpr double kMaxVertices = 1e6;
  if (n_needed > kMaxVertices)
    throw InputError(fmt::format(
        "ellipse_polygon: max_chord_error = {} m on semi-axes ({}, {}) m needs {:.0f} vertices, "
        "more than {:.0f}: use a larger max_chord_error",
        max_chord_error, semi_axis_x, semi_axis_z, n_needed, kMaxVertices));
  const auto n = static_cast<std::size_t>(std::max(32.0, n_needed));
  Polygon polygon;
  polygon.vertices.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n);
    // t increasing runs counter-clockwise in (x, z): signed_area() > 0.
    polygon.vertices.push_back(
        {centre[0] + semi_axis_x * std::cos(t), centre[1] + semi_axis_z * std::sin(t)});
  }
  return polygon;
}

}  // namespace fourd::geomech
