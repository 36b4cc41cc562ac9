// Conforming section meshes (geomech/mesh.h): tiling, conformity to horizons and outlines,
// materials by the override rule, size grading, angles, input checks, ellipse outlines.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <limits>
#include <omp.h>
#include <thread>
#include <vector>

#include "core/error.h"
#include "geomech/mesh.h"
#include "tests/geomech/tolerances.h"

using namespace fourd;
using namespace fourd::geomech;
using namespace fourd::geomech::test;
using Catch::Contains;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWidth = 10000, kDepth = 4000;

Polygon rectangle(double x0, double x1, double z0, double z1) {
  return Polygon{{{x0, z0}, {x1, z0}, {x1, z1}, {x0, z1}}};
}

// One flat horizon and an elliptic reservoir well inside the section.
SectionGeometry plain_scene() {
  SectionGeometry g;
  g.width = kWidth;
  g.depth = kDepth;
  g.horizons = {{{0, 1500}, {kWidth, 1500}}};
  g.layer_material = {0, 1};
  g.reservoirs = {ellipse_polygon({5000, 2500}, 1500, 300, 2.0)};
  g.reservoir_material = {2};
  return g;
}
MeshOptions plain_options() {
  MeshOptions o;
  o.size_background = 300;
  o.size_reservoir = 75;
  o.growth = 1.2;
  return o;
}

// Layered scene: an outcropping dipping horizon, a horizon that stops short of both sides
// (constant beyond its end points), a horizon on the section bottom (an empty last layer);
// a rectangular unit across the first horizon; two compartments sharing an edge, the second
// overlapping the unit (the reservoir wins), both cut by the second horizon.
double h0(double x) { return x <= 4000 ? x / 4 : 1000 + 400 * (x - 4000) / 6000; }
double h1(double x) {
  return x <= 3000 ? 2500 : (x >= 7000 ? 2700 : 2500 + 200 * (x - 3000) / 4000);
}
SectionGeometry layered_scene() {
  SectionGeometry g;
  g.width = kWidth;
  g.depth = kDepth;
  g.horizons = {{{0, 0}, {4000, 1000}, {10000, 1400}},
                {{3000, 2500}, {7000, 2700}},
                {{0, kDepth}, {kWidth, kDepth}}};
  g.layer_material = {10, 11, 12, 13};
  g.units = {rectangle(6000, 9000, 500, 2600)};
  g.unit_material = {20};
  g.reservoirs = {rectangle(2000, 4500, 2300, 2800), rectangle(4500, 6500, 2300, 2800)};
  g.reservoir_material = {30, 31};
  return g;
}
MeshOptions layered_options() {
  MeshOptions o;
  o.size_background = 400;
  o.size_reservoir = 100;
  o.growth = 1.3;
  return o;
}
// The layered scene's material and compartment by explicit coordinate tests (not Polygon).
std::pair<int, int> layered_expected(double x, double z) {
  if (x > 2000 && x < 4500 && z > 2300 && z < 2800) return {30, 0};
  if (x > 4500 && x < 6500 && z > 2300 && z < 2800) return {31, 1};
  if (x > 6000 && x < 9000 && z > 500 && z < 2600) return {20, -1};
  if (z < h0(x)) return {10, -1};
  if (z < h1(x)) return {11, -1};
  return {12, -1};
}

// Shared across test cases: each mesh is built once (Gmsh runs take ~0.1 s each).
const TriMesh& plain_mesh() {
  static const TriMesh mesh = mesh_section(plain_scene(), plain_options());
  return mesh;
}
const TriMesh& layered_mesh() {
  static const TriMesh mesh = mesh_section(layered_scene(), layered_options());
  return mesh;
}

double edge_length(const TriMesh& m, std::size_t t, int k) {
  const Point2& a = m.nodes[m.triangles[t][k]];
  const Point2& b = m.nodes[m.triangles[t][(k + 1) % 3]];
  return std::hypot(b[0] - a[0], b[1] - a[1]);
}
double mean_edge(const TriMesh& m, std::size_t t) {
  return (edge_length(m, t, 0) + edge_length(m, t, 1) + edge_length(m, t, 2)) / 3;
}
double longest_edge(const TriMesh& m, std::size_t t) {
  return std::max({edge_length(m, t, 0), edge_length(m, t, 1), edge_length(m, t, 2)});
}

// Distance from p to the polygon outline, 0 inside.
double distance_outside(const Polygon& polygon, const Point2& p) {
  if (polygon.contains(p[0], p[1])) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  const auto& v = polygon.vertices;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2& a = v[i];
    const Point2& b = v[(i + 1) % v.size()];
    const double ex = b[0] - a[0], ez = b[1] - a[1];
    const double s =
        std::clamp(((p[0] - a[0]) * ex + (p[1] - a[1]) * ez) / (ex * ex + ez * ez), 0.0, 1.0);
    d = std::min(d, std::hypot(p[0] - a[0] - s * ex, p[1] - a[1] - s * ez));
  }
  return d;
}

double total_area(const TriMesh& m) {
  double sum = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) sum += m.area(t);
  return sum;
}

}  // namespace

TEST_CASE("section mesh tiles the section with counter-clockwise triangles and compact nodes",
          "[geomech]") {
  for (const TriMesh* m : {&plain_mesh(), &layered_mesh()}) {
    const std::size_t n = m->triangles.size();
    REQUIRE(n > 0);
    REQUIRE(m->material.size() == n);
    REQUIRE(m->compartment.size() == n);
    std::vector<int> uses(m->nodes.size(), 0);
    std::size_t n_clockwise = 0;
    for (std::size_t t = 0; t < n; ++t) {
      const auto& tri = m->triangles[t];
      for (int v : tri) {
        REQUIRE(v >= 0);
        REQUIRE(static_cast<std::size_t>(v) < m->nodes.size());
        ++uses[v];
      }
      const Point2 &a = m->nodes[tri[0]], &b = m->nodes[tri[1]], &c = m->nodes[tri[2]];
      const double signed_area = Polygon{{a, b, c}}.signed_area();
      if (!(signed_area > 0)) ++n_clockwise;
      CHECK(m->area(t) == Approx(signed_area).epsilon(kRounding));
    }
    CHECK(n_clockwise == 0);
    CHECK(std::count(uses.begin(), uses.end(), 0) == 0);  // only nodes used by triangles
    for (const Point2& p : m->nodes) {
      CHECK(p[0] >= -kMeshCoordinate * kWidth);
      CHECK(p[0] <= (1 + kMeshCoordinate) * kWidth);
      CHECK(p[1] >= -kMeshCoordinate * kDepth);
      CHECK(p[1] <= (1 + kMeshCoordinate) * kDepth);
    }
    CHECK(total_area(*m) == Approx(kWidth * kDepth).epsilon(kRounding));
  }
}

TEST_CASE("no triangle straddles a horizon and each layer's area is the area between horizons",
          "[geomech]") {
  const TriMesh& m = layered_mesh();
  const std::vector<double (*)(double)> horizons{h0, h1};
  const double tol = kMeshCoordinate * kDepth;
  std::size_t n_straddling = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (auto h : horizons) {
      bool above = false, below = false;
      for (int v : m.triangles[t]) {
        const Point2& p = m.nodes[v];
        above = above || p[1] < h(p[0]) - tol;
        below = below || p[1] > h(p[0]) + tol;
      }
      if (above && below) ++n_straddling;
    }
  CHECK(n_straddling == 0);
  // A horizon's break points inside a triangle would bend it through the interior.
  for (const Point2& kink : {Point2{4000, 1000}, Point2{3000, 2500}, Point2{7000, 2700}}) {
    bool is_node = false;
    for (const Point2& p : m.nodes)
      is_node = is_node || (std::hypot(p[0] - kink[0], p[1] - kink[1]) < tol);
    CHECK(is_node);
  }
  // Layer areas by classification of the triangle centroids against the horizons alone, vs
  // the trapezoid integrals (exact for piecewise-linear horizons through the break points).
  double area_above_h0 = 0, area_above_h1 = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Point2 c = m.centroid(t);
    if (c[1] < h0(c[0])) area_above_h0 += m.area(t);
    if (c[1] < h1(c[0])) area_above_h1 += m.area(t);
  }
  const double exact_h0 = 4000 * 500 + 6000 * 1200;
  const double exact_h1 = 3000 * 2500 + 4000 * 2600 + 3000 * 2700;
  CHECK(area_above_h0 == Approx(exact_h0).epsilon(kRounding));
  CHECK(area_above_h1 == Approx(exact_h1).epsilon(kRounding));
}

TEST_CASE("meshing leaves the caller's OpenMP thread count as it was (Gmsh sets its own)", "[geomech]") {
  const int before = omp_get_max_threads();
  omp_set_num_threads(3);
  (void)mesh_section(plain_scene(), plain_options());
  CHECK(omp_get_max_threads() == 3);
  omp_set_num_threads(before);
}

TEST_CASE("compartment triangles add up to the reservoir polygon areas", "[geomech]") {
  SECTION("rectangular compartments cut by a horizon and a unit") {
    const TriMesh& m = layered_mesh();
    const SectionGeometry g = layered_scene();
    std::vector<double> area(g.reservoirs.size(), 0.0);
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      if (m.compartment[t] >= 0) area[m.compartment[t]] += m.area(t);
    for (std::size_t r = 0; r < area.size(); ++r)
      CHECK(area[r] == Approx(g.reservoirs[r].area()).epsilon(kRounding));
  }
  SECTION("an ellipse outline of many short edges") {
    const TriMesh& m = plain_mesh();
    double area = 0;
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      if (m.compartment[t] == 0) area += m.area(t);
    CHECK(area == Approx(plain_scene().reservoirs[0].area()).epsilon(kRounding));
  }
}

TEST_CASE("materials follow layers, then units, then reservoirs at each triangle centroid",
          "[geomech]") {
  const TriMesh& m = layered_mesh();
  std::size_t n_wrong = 0;
  std::vector<double> area_by_material(40, 0.0);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Point2 c = m.centroid(t);
    const auto [material, compartment] = layered_expected(c[0], c[1]);
    if (m.material[t] != material || m.compartment[t] != compartment) {
      ++n_wrong;
      UNSCOPED_INFO("triangle " << t << " centroid (" << c[0] << ", " << c[1] << "): material "
                                << m.material[t] << " expected " << material);
    }
    area_by_material.at(m.material[t]) += m.area(t);
  }
  CHECK(n_wrong == 0);
  CHECK(area_by_material[13] == 0.0);  // the layer below the bottom horizon is empty
  CHECK(area_by_material[20] == Approx(3000.0 * 2100 - 500.0 * 300).epsilon(kRounding));
  CHECK(area_by_material[31] == Approx(2000.0 * 500).epsilon(kRounding));
}

TEST_CASE(
    "element size is size_reservoir inside, grows by at most the growth rate, and reaches "
    "size_background far away",
    "[geomech]") {
  const TriMesh& m = plain_mesh();
  const MeshOptions o = plain_options();
  const SectionGeometry scene = plain_scene();
  const Polygon& reservoir = scene.reservoirs[0];
  // The size reaches size_background at d_cap; one more background size away it is plateau.
  const double d_cap = (o.size_background - o.size_reservoir) / (o.growth - 1);
  double sum_inside = 0, sum_far = 0;
  std::size_t n_inside = 0, n_far = 0, n_too_large = 0;
  double worst_ratio = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const double d = distance_outside(reservoir, m.centroid(t));
    if (m.compartment[t] == 0) {
      sum_inside += mean_edge(m, t);
      ++n_inside;
    } else if (d > d_cap + o.size_background) {
      sum_far += mean_edge(m, t);
      ++n_far;
    }
    const double h = std::min(o.size_background, o.size_reservoir + (o.growth - 1) * d);
    const double ratio = longest_edge(m, t) / h;
    worst_ratio = std::max(worst_ratio, ratio);
    if (ratio > kMeshLongestEdgeFactor) ++n_too_large;
  }
  REQUIRE(n_inside > 100);
  REQUIRE(n_far > 100);
  const double mean_inside = sum_inside / n_inside, mean_far = sum_far / n_far;
  INFO("mean edge inside " << mean_inside << " m, far " << mean_far << " m, worst longest-edge / "
                           << "h(d) " << worst_ratio);
  CHECK(mean_inside == Approx(o.size_reservoir).epsilon(kMeshMeanSizeFactor - 1));
  CHECK(mean_far == Approx(o.size_background).epsilon(kMeshMeanSizeFactor - 1));
  CHECK(n_too_large == 0);
}

TEST_CASE(
    "a plain scene meshes with every angle above 20 degrees, a layered one only fails "
    "it at its sharp outcrop wedge",
    "[geomech]") {
  {
    const MeshQuality q = mesh_quality(plain_mesh());
    INFO("plain: min angle " << q.min_angle_deg << " deg, max " << q.max_angle_deg << " deg, "
                             << q.n_triangles << " triangles, " << q.n_nodes << " nodes, "
                             << q.n_obtuse << " obtuse");
    CHECK(q.n_triangles == plain_mesh().triangles.size());
    CHECK(q.n_nodes == plain_mesh().nodes.size());
    CHECK(q.min_angle_deg > 20.0);
    CHECK(q.n_below_20deg == 0);
    CHECK(q.max_angle_deg < 180.0 - 2 * 20.0);
  }
  // The first horizon leaves the corner (0, 0) at atan(1/4) = 14.04 degrees below the free
  // surface: no mesh can do better there, and it must do no worse elsewhere.
  const TriMesh& m = layered_mesh();
  const MeshQuality q = mesh_quality(m);
  const double wedge_deg = std::atan(0.25) * 180 / kPi;
  CHECK(q.min_angle_deg <= wedge_deg + kMeshAngleDeg);
  CHECK(q.min_angle_deg >= wedge_deg - kMeshAngleDeg);
  std::size_t n_small_elsewhere = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Point2 c = m.centroid(t);
    if (q.min_angle_per_triangle[t] < 20.0 &&
        std::hypot(c[0], c[1]) > kMeshWedgeReach * layered_options().size_background)
      ++n_small_elsewhere;
  }
  CHECK(n_small_elsewhere == 0);
}

TEST_CASE("mesh quality reports the angles of known triangles", "[geomech]") {
  // Right isosceles (45, 45, 90), equilateral (60), obtuse isosceles (30, 30, 120) and a
  // needle with a 10-degree apex.
  const double r = std::tan(5 * kPi / 180);
  TriMesh m;
  m.nodes = {{0, 0}, {1, 0},        {0, 1},
             {2, 0}, {3, 0},        {2.5, std::sqrt(3) / 2},
             {4, 0}, {6, 0},        {5, 1 / std::sqrt(3)},
             {7, 0}, {17, -r * 10}, {17, r * 10}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {9, 10, 11}};
  const MeshQuality q = mesh_quality(m);
  REQUIRE(q.min_angle_per_triangle.size() == 4);
  CHECK(q.min_angle_per_triangle[0] == Approx(45));
  CHECK(q.min_angle_per_triangle[1] == Approx(60));
  CHECK(q.min_angle_per_triangle[2] == Approx(30));
  CHECK(q.min_angle_per_triangle[3] == Approx(10));
  CHECK(q.min_angle_deg == Approx(10));
  CHECK(q.max_angle_deg == Approx(120));
  CHECK(q.n_obtuse == 1);  // the right angle is not obtuse
  CHECK(q.n_below_20deg == 1);
  CHECK(q.n_triangles == 4);
  CHECK(q.n_nodes == 12);
}

TEST_CASE("a unit edge meeting a horizon at 5 degrees is refused with the angle and where",
          "[geomech]") {
  SectionGeometry g;
  g.width = kWidth;
  g.depth = kDepth;
  g.horizons = {{{0, 2000}, {kWidth, 2000}}};
  g.layer_material = {0, 1};
  // The lower edge runs from (3000, 1900) to (6000, 1900 + 3000 tan 5deg), crossing z = 2000
  // at x ~ 4143 at 5 degrees: a 5-degree wedge between two constrained edges.
  const double z_end = 1900 + 3000 * std::tan(5 * kPi / 180);
  g.units = {Polygon{{{3000, 1500}, {6000, 1500}, {6000, z_end}, {3000, 1900}}}};
  g.unit_material = {2};
  MeshOptions o;
  o.size_background = 400;
  o.size_reservoir = 400;
  REQUIRE_THROWS_WITH(mesh_section(g, o), Contains("smallest angle") &&
                                              Contains("below min_angle_deg = 10") &&
                                              Contains("centroid (4") && Contains("move one"));
  o.min_angle_deg = 0;  // accepted when the caller lowers the threshold
  const MeshQuality q = mesh_quality(mesh_section(g, o));
  CHECK(q.min_angle_deg <= 5.0 + kMeshAngleDeg);
}

TEST_CASE("bad geometry and options are refused naming the item, the value and the rule",
          "[geomech]") {
  const SectionGeometry good = layered_scene();
  const MeshOptions opts = layered_options();
  REQUIRE_NOTHROW(validate(good, opts));
  SECTION("self-intersecting unit") {
    SectionGeometry g = good;
    g.units[0] = Polygon{{{6000, 500}, {9000, 2600}, {9000, 500}, {6000, 2600}}};
    REQUIRE_THROWS_WITH(validate(g, opts),
                        Contains("units[0]") && Contains("cross or touch") && Contains("simple"));
  }
  SECTION("overlapping compartments: a vertex inside") {
    SectionGeometry g = good;
    g.reservoirs[1] = rectangle(4000, 6500, 2400, 2600);  // crosses reservoirs[0]'s right edge
    REQUIRE_THROWS_WITH(validate(g, opts), Contains("reservoirs[1]") && Contains("crosses") &&
                                               Contains("reservoirs[0]") &&
                                               Contains("must not overlap"));
    g.reservoirs[1] = rectangle(3000, 3500, 2400, 2600);  // nested
    REQUIRE_THROWS_WITH(validate(g, opts),
                        Contains("reservoirs[1]: vertex 0 (3000, 2400) m lies inside "
                                 "reservoirs[0]: compartments must not overlap"));
    g.reservoirs[1] = g.reservoirs[0];  // identical: every vertex and edge on the outline
    REQUIRE_THROWS_WITH(validate(g, opts), Contains("lies inside reservoirs[0]"));
  }
  SECTION("reservoir touching the free surface") {
    SectionGeometry g = good;
    g.reservoirs[0] = rectangle(2000, 4500, 0, 2800);
    REQUIRE_THROWS_WITH(validate(g, opts),
                        Contains("reservoirs[0]") && Contains("z = 0") && Contains("must be > 0"));
  }
  SECTION("vertex outside the section") {
    SectionGeometry g = good;
    g.reservoirs[1] = rectangle(4500, 10500, 2300, 2800);
    REQUIRE_THROWS_WITH(validate(g, opts),
                        Contains("reservoirs[1]: vertex 1 (10500, 2300) m lies outside the "
                                 "section [0, 10000] x [0, 4000] m"));
    g = good;
    g.units[0] = rectangle(6000, 9000, 500, 4100);
    REQUIRE_THROWS_WITH(validate(g, opts), Contains("units[0]: vertex 2 (9000, 4100) m lies "
                                                    "outside the section"));
  }
  SECTION("horizons out of order, outside the section or with decreasing x") {
    SectionGeometry g = good;
    std::swap(g.horizons[0], g.horizons[1]);
    REQUIRE_THROWS_WITH(validate(g, opts), Contains("horizons[1]") && Contains("must not cross"));
    g = good;
    g.horizons[1] = {{3000, 2500}, {2000, 2700}};
    REQUIRE_THROWS_WITH(validate(g, opts), Contains("horizons[1]: point 1 (2000, 2700) m") &&
                                               Contains("increasing x"));
    g.horizons[1] = {{3000, 4500}};
    REQUIRE_THROWS_WITH(validate(g, opts), Contains("horizons[1]") && Contains("z = 4500"));
  }
  SECTION("material lists of the wrong length") {
    SectionGeometry g = good;
    g.layer_material.pop_back();
    REQUIRE_THROWS_WITH(validate(g, opts), Contains("layer_material has 3 entries for 3 "
                                                    "horizons"));
    g = good;
    g.reservoir_material.push_back(1);
    REQUIRE_THROWS_WITH(validate(g, opts), Contains("reservoir_material has 3 entries"));
  }
  SECTION("size_reservoir above size_background") {
    MeshOptions o = opts;
    o.size_reservoir = 500;
    REQUIRE_THROWS_WITH(validate(good, o), Contains("size_reservoir = 500 m > size_background "
                                                    "= 400 m"));
  }
  SECTION("growth out of range") {
    MeshOptions o = opts;
    o.growth = 0.9;
    REQUIRE_THROWS_WITH(validate(good, o), Contains("growth = 0.9") && Contains("[1, 3]"));
    o.growth = 3.5;
    REQUIRE_THROWS_WITH(mesh_section(good, o), Contains("growth = 3.5"));
  }
  SECTION("non-positive section size") {
    SectionGeometry g = good;
    g.depth = 0;
    REQUIRE_THROWS_AS(validate(g, opts), InputError);
    REQUIRE_THROWS_WITH(validate(g, opts), Contains("depth = 0 m"));
  }
}

TEST_CASE(
    "the triangle-count estimate is within a factor of 2 and refuses meshes above "
    "max_triangles before meshing",
    "[geomech]") {
  const std::size_t n_plain = plain_mesh().triangles.size();
  const std::size_t n_layered = layered_mesh().triangles.size();
  MeshOptions o = plain_options();
  o.max_triangles = n_plain / 2;
  REQUIRE_THROWS_WITH(mesh_section(plain_scene(), o),
                      Contains("estimated") &&
                          Contains("exceed max_triangles = " + std::to_string(n_plain / 2)) &&
                          Contains("coarser sizes"));
  o.max_triangles = 2 * n_plain;
  CHECK_NOTHROW(mesh_section(plain_scene(), o));
  MeshOptions ol = layered_options();
  ol.max_triangles = n_layered / 2;
  REQUIRE_THROWS_WITH(mesh_section(layered_scene(), ol), Contains("estimated"));
  // 1 m elements on a 10 x 4 km section: ~4.6e7 triangles, refused at once.
  MeshOptions fine = plain_options();
  fine.size_reservoir = 1;
  fine.size_background = 1;
  REQUIRE_THROWS_WITH(mesh_section(plain_scene(), fine),
                      Contains("exceed max_triangles = 5000000") && Contains("coarser sizes"));
}

TEST_CASE("concurrent calls are serialised and give the sequential mesh", "[geomech]") {
  const TriMesh& reference = layered_mesh();
  TriMesh a, b;
  std::thread ta([&] { a = mesh_section(layered_scene(), layered_options()); });
  std::thread tb([&] { b = mesh_section(layered_scene(), layered_options()); });
  ta.join();
  tb.join();
  CHECK(a.triangles.size() == reference.triangles.size());
  CHECK(b.triangles.size() == reference.triangles.size());
  CHECK(a.nodes == reference.nodes);
  CHECK(b.triangles == reference.triangles);
}

TEST_CASE("ellipse polygon keeps every chord within the error and runs counter-clockwise",
          "[geomech]") {
  struct Case {
    double a, b, error;
  };
  for (const Case& c :
       {Case{1500, 300, 2.0}, Case{1000, 1000, 0.5}, Case{200, 2000, 10.0}, Case{100, 50, 50.0}}) {
    const Point2 centre{5000, 2500};
    const Polygon p = ellipse_polygon(centre, c.a, c.b, c.error);
    const std::size_t n = p.vertices.size();
    INFO("semi-axes " << c.a << ", " << c.b << " m, error " << c.error << " m: " << n
                      << " vertices");
    CHECK(n >= 32);
    CHECK(p.signed_area() > 0);
    CHECK(p.area() < kPi * c.a * c.b);  // inscribed
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Point2& u = p.vertices[i];
      const Point2& w = p.vertices[(i + 1) % n];
      const double tu = std::atan2((u[1] - centre[1]) / c.b, (u[0] - centre[0]) / c.a);
      double tw = std::atan2((w[1] - centre[1]) / c.b, (w[0] - centre[0]) / c.a);
      if (tw <= tu) tw += 2 * kPi;
      const double ex = w[0] - u[0], ez = w[1] - u[1], len = std::hypot(ex, ez);
      for (int k = 1; k < 64; ++k) {
        const double t = tu + (tw - tu) * k / 64.0;
        const double x = centre[0] + c.a * std::cos(t), z = centre[1] + c.b * std::sin(t);
        worst = std::max(worst, std::abs((x - u[0]) * ez - (z - u[1]) * ex) / len);
      }
    }
    CHECK(worst <= c.error);
    // Not wastefully fine where the 32-vertex floor does not apply: the worst chord uses
    // more than a quarter of the allowance (the bound is within a factor 2 of the sagitta).
    if (n > 32) CHECK(worst > 0.25 * c.error);
  }
  REQUIRE_THROWS_WITH(ellipse_polygon({0, 100}, 0, 10, 1), Contains("semi-axes (0, 10) m"));
  REQUIRE_THROWS_WITH(ellipse_polygon({0, 100}, 10, 10, 0), Contains("max_chord_error = 0 m"));
}

TEST_CASE("a fault is a chain of mesh edges, refined like the reservoir; crossing faults are refused", "[geomech]") {
  SectionGeometry g = plain_scene();
  // A two-segment fault through the reservoir and the horizon, and one ending on it.
  g.faults = {{{4000, 1000}, {4600, 2500}, {4900, 3500}}, {{6500, 2000}, {6000, 3000}}};
  const TriMesh mesh = mesh_section(g, plain_options());
  for (const auto& fault : g.faults)
    for (std::size_t s = 0; s + 1 < fault.size(); ++s) {
      const Point2 a = fault[s], b = fault[s + 1];
      const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      auto on_segment = [&](const Point2& p) {
        const double t = ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])) / (len * len);
        const double d = std::abs((p[0] - a[0]) * (b[1] - a[1]) - (p[1] - a[1]) * (b[0] - a[0])) / len;
        return t >= -1e-9 && t <= 1 + 1e-9 && d < 1e-6 * len;
      };
      // Each mesh edge counted once (edges shared by two triangles appear twice).
      std::set<std::pair<int, int>> edges;
      double covered = 0, longest = 0;
      for (const auto& tri : mesh.triangles)
        for (int m = 0; m < 3; ++m) {
          const int i = tri[m], j = tri[(m + 1) % 3];
          if (!on_segment(mesh.nodes[i]) || !on_segment(mesh.nodes[j])) continue;
          if (!edges.insert({std::min(i, j), std::max(i, j)}).second) continue;
          const double l = std::hypot(mesh.nodes[i][0] - mesh.nodes[j][0], mesh.nodes[i][1] - mesh.nodes[j][1]);
          covered += l;
          longest = std::max(longest, l);
        }
      INFO("fault segment " << s << " of length " << len << " m");
      CHECK(covered == Approx(len).epsilon(1e-9));
      // Refined to size_reservoir (75 m) along the fault, within Gmsh's sizing (1.5 x).
      CHECK(longest < 1.5 * 75);
    }
  SectionGeometry crossing = plain_scene();
  crossing.faults = {{{4000, 1000}, {5000, 3000}}, {{4000, 3000}, {5000, 1000}}};
  REQUIRE_THROWS_WITH(mesh_section(crossing, plain_options()), Contains("faults[1]") && Contains("crosses") &&
                                                                   Contains("no rule"));
  SectionGeometry outside = plain_scene();
  outside.faults = {{{4000, 1000}, {5000, 5000}}};
  REQUIRE_THROWS_WITH(mesh_section(outside, plain_options()), Contains("faults[0]") && Contains("leaves the section"));
}
