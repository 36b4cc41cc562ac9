// The pipe network on the cluster mesh (geomech/flow_network.h, thesis §4.7).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "geomech/flow_network.h"
#include "geomech/mesh.h"
#include "geomech/structured_mesh.h"

using namespace fourd;
using namespace fourd::geomech;

namespace {

TriMesh random_box(double h) {
  SectionGeometry g;
  g.width = 100;
  g.depth = 40;
  g.horizons = {{{0.0, 15.0}, {100.0, 25.0}}};
  g.layer_material = {0, 0};
  MeshOptions o;
  o.size_background = o.size_reservoir = h;
  return mesh_section(g, o);
}

}  // namespace

TEST_CASE("a linear pressure is the network's steady state on a random mesh: the circumcentre pipes are consistent",
          "[geomech]") {
  // The two-point flux between circumcentres across the edges (the Voronoi dual) with (4.30)'s
  // permeabilities carries a uniform gradient exactly for an isotropic K: P = P_L (1 - x / L)
  // at every domain's centre once the transient has gone (one implicit step of 1e12 s)
  const TriMesh mesh = random_box(5);
  const std::vector<FlowProperties> prop(mesh.triangles.size(), FlowProperties{2e-12, 2e-12, 0, 0.2, 1e-3, 1e-9});
  PipeNetwork net(mesh, prop, [](double x, double) -> std::optional<double> {
    if (x < 1e-9) return 1e6;
    if (x > 100 - 1e-9) return 0.0;
    return std::nullopt;
  });
  CHECK(net.negative_permeabilities() == 0);
  std::vector<double> p(net.n_domains(), 0.0);
  net.step_implicit(p, 1e12);
  double worst = 0;
  for (std::size_t d = 0; d < p.size(); ++d)
    if (net.centres()[d][0] > 0 && net.centres()[d][0] < 100)
      worst = std::max(worst, std::fabs(p[d] - 1e6 * (1 - net.centres()[d][0] / 100)));
  CHECK(worst < 1e-6 * 1e6);
  // and the fluxes balance: every domain's outflow 0 but for those with a boundary pipe
  const std::vector<double> q = net.outflow(p);
  double interior = 0, scale = 0;
  std::vector<char> at_boundary(p.size(), 0);
  for (const auto& pipe : net.pipes())
    if (pipe.b < 0) at_boundary[static_cast<std::size_t>(pipe.a)] = 1;
  for (const auto& pipe : net.pipes()) scale = std::max(scale, pipe.g * 1e6);
  for (std::size_t d = 0; d < p.size(); ++d)
    if (!at_boundary[d]) interior = std::max(interior, std::fabs(q[d]));
  CHECK(interior < 1e-9 * scale);
}

TEST_CASE("(4.30)'s pipe permeabilities: k times the edge for an isotropic tensor, the five-point scheme of an "
          "anisotropic one on squares",
          "[geomech]") {
  // one equilateral triangle and its neighbours: for an isotropic K the solution is k_i = k e_i,
  // and the pipe between two equilateral clusters (side a) the finite-volume k e / (mu h),
  // h = a / sqrt3 between their centres: conductance sqrt3 k / mu for e = a
  const double a = 10, s3 = std::sqrt(3.0);
  TriMesh m;
  m.nodes = {{0, 0}, {a, 0}, {0.5 * a, -0.5 * s3 * a}, {0.5 * a, 0.5 * s3 * a}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}};
  // orientation: counter-clockwise in (x, z) as the mesher gives (signed area > 0)
  for (auto& t : m.triangles) {
    const auto &p0 = m.nodes[static_cast<std::size_t>(t[0])], &p1 = m.nodes[static_cast<std::size_t>(t[1])],
               &p2 = m.nodes[static_cast<std::size_t>(t[2])];
    if ((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]) < 0) std::swap(t[1], t[2]);
  }
  m.material = {0, 0};
  m.compartment = {-1, -1};
  const double k = 3e-13, mu = 2e-3;
  PipeNetwork net(m, {FlowProperties{k, k, 0, 0.3, mu, 1e-9}, FlowProperties{k, k, 0, 0.3, mu, 1e-9}}, nullptr);
  REQUIRE(net.pipes().size() == 1);
  CHECK(net.pipes()[0].g == Approx(s3 * k / mu).epsilon(1e-12));
  CHECK(net.capacity()[0] == Approx(0.25 * s3 * a * a * 0.3 * 1e-9).epsilon(1e-12));
  // an anisotropic tensor on squares cut by diagonals (the pairs merged): (4.30) on the right
  // triangles' legs gives pipes of kxx / mu along x and kzz / mu along z (kxz = 0: the
  // hypotenuses carry nothing), the five-point scheme of the tensor
  const TriMesh sq = structured_mesh(0, 0, 20, 20, 4, 4);
  const FlowProperties aniso{4e-13, 1e-13, 0, 0.2, 1e-3, 1e-9};
  PipeNetwork grid(sq, std::vector<FlowProperties>(sq.triangles.size(), aniso), nullptr);
  REQUIRE(grid.n_domains() == 16);
  REQUIRE(grid.pipes().size() == 24);
  long along_x = 0, along_z = 0;
  for (const auto& pipe : grid.pipes()) {
    const Point2 &ca = grid.centres()[static_cast<std::size_t>(pipe.a)], &cb = grid.centres()[static_cast<std::size_t>(pipe.b)];
    if (std::fabs(ca[1] - cb[1]) < 1e-9) {
      ++along_x;
      CHECK(pipe.g == Approx(aniso.kxx / aniso.viscosity).epsilon(1e-12));
    } else {
      ++along_z;
      CHECK(pipe.g == Approx(aniso.kzz / aniso.viscosity).epsilon(1e-12));
    }
  }
  CHECK(along_x == 12);
  CHECK(along_z == 12);
  CHECK(grid.negative_permeabilities() == 0);
}

TEST_CASE("the explicit step refuses a step above the network's computed stability limit", "[geomech]") {
  const TriMesh mesh = structured_mesh(0, 0, 50, 10, 10, 2);
  const std::vector<FlowProperties> prop(mesh.triangles.size(), FlowProperties{1, 1, 0, 1, 1, 1});
  PipeNetwork net(mesh, prop, [](double x, double) -> std::optional<double> { return x < 1e-9 ? std::optional<double>(1.0) : std::nullopt; });
  // squares of 5 m, the diagonals' pairs merged: 20 domains of 25 m^2, pipes of k / mu = 1:
  // the x = 0 column's domains have three neighbours' pipes at most and the fixed pressure's
  // half-length pipe (conductance 2): C / sum G = 25 / 4 there, the smallest
  CHECK(net.n_domains() == 20);
  CHECK(net.stable_timestep() == Approx(25.0 / 4).epsilon(1e-12));
  std::vector<double> p(net.n_domains(), 0.0);
  CHECK_THROWS_WITH(net.step_explicit(p, 1.01 * net.stable_timestep()), Catch::Matchers::Contains("stability limit"));
  for (int s = 0; s < 200; ++s) net.step_explicit(p, net.stable_timestep());
  for (double v : p) {  // bounded, between its bounds (a monotone scheme at the limit)
    CHECK(v >= -1e-12);
    CHECK(v <= 1.0 + 1e-12);
  }
  CHECK_THROWS_AS(PipeNetwork(mesh, std::vector<FlowProperties>(mesh.triangles.size(), FlowProperties{-1, 1, 0, 1, 1, 1}), nullptr),
                  InputError);
}

TEST_CASE("a well's injected volume is the network's stored volume in a closed box, explicit and implicit", "[geomech]") {
  // no flow out: sum_d C_d P_d = Q t exactly (each step conserves the pipes' exchange)
  const TriMesh mesh = random_box(10);
  const std::vector<FlowProperties> prop(mesh.triangles.size(), FlowProperties{1e-13, 1e-13, 0, 0.2, 1e-3, 1e-9});
  PipeNetwork net(mesh, prop, nullptr);
  const int well = net.domain_at(50, 20);
  REQUIRE(well >= 0);
  CHECK(net.domain_at(150, 20) == -1);
  std::vector<double> source(net.n_domains(), 0.0);
  source[static_cast<std::size_t>(well)] = 1e-4;  // m^2/s
  for (bool implicit : {false, true}) {
    INFO((implicit ? "implicit" : "explicit"));
    std::vector<double> p(net.n_domains(), 0.0);
    const double dt = implicit ? 50 * net.stable_timestep() : net.stable_timestep();
    for (int s = 0; s < 100; ++s) implicit ? net.step_implicit(p, dt, &source) : net.step_explicit(p, dt, &source);
    double stored = 0;
    for (std::size_t d = 0; d < p.size(); ++d) stored += net.capacity()[d] * p[d];
    CHECK(stored == Approx(1e-4 * 100 * dt).epsilon(1e-9));
    CHECK(p[static_cast<std::size_t>(well)] == *std::max_element(p.begin(), p.end()));
  }
}

TEST_CASE("(4.30) with a full tensor: the sub-pipes' permeabilities sum back to K, kxz included", "[geomech]") {
  // one acute triangle held at fixed pressures on its three edges: each boundary pipe is the
  // sub-pipe itself, g_i = k_i / (mu l_i), so k_i = g_i mu l_i; (1 / 2A) sum_i 2 l_i k_i n_i n_i^T
  // must be the tensor
  TriMesh m;
  m.nodes = {{0, 0}, {9, 1}, {3, 7}};
  m.triangles = {{0, 1, 2}};
  m.material = {0};
  m.compartment = {-1};
  // a tensor mild enough that (4.30)'s three k_i stay positive on this triangle (a stronger
  // anisotropy gives a negative one, clamped and counted)
  const FlowProperties f{1.2e-13, 1e-13, 0.1e-13, 0.2, 1e-3, 1e-9};
  PipeNetwork net(m, {f}, [](double, double) -> std::optional<double> { return 0.0; });
  REQUIRE(net.negative_permeabilities() == 0);
  REQUIRE(net.pipes().size() == 3);
  const Point2 c = net.centres()[0];
  const double A = 0.5 * (9 * 7 - 1 * 3);
  double kxx = 0, kzz = 0, kxz = 0;
  for (int i = 0; i < 3; ++i) {
    const Point2 &u = m.nodes[static_cast<std::size_t>(i)], &v = m.nodes[static_cast<std::size_t>((i + 1) % 3)];
    const double e = std::hypot(v[0] - u[0], v[1] - u[1]), nx = (v[1] - u[1]) / e, nz = -(v[0] - u[0]) / e;
    const double l = (0.5 * (u[0] + v[0]) - c[0]) * nx + (0.5 * (u[1] + v[1]) - c[1]) * nz;
    REQUIRE(l > 0.05 * e);  // acute: c inside, no length floor
    // the boundary pipes come in the order of their edges' sorted node pairs
    const std::pair<int, int> key{std::min(i, (i + 1) % 3), std::max(i, (i + 1) % 3)};
    const int order = key == std::pair<int, int>{0, 1} ? 0 : key == std::pair<int, int>{0, 2} ? 1 : 2;
    const double g = net.pipes()[static_cast<std::size_t>(order)].g;
    const double k = g * f.viscosity * l;
    kxx += 2 * l * k * nx * nx / (2 * A);
    kzz += 2 * l * k * nz * nz / (2 * A);
    kxz += 2 * l * k * nx * nz / (2 * A);
  }
  CHECK(kxx == Approx(f.kxx).epsilon(1e-9));
  CHECK(kzz == Approx(f.kzz).epsilon(1e-9));
  CHECK(kxz == Approx(f.kxz).epsilon(1e-9));
  // the stronger anisotropy: clamped and counted
  PipeNetwork strong(m, {FlowProperties{4e-13, 1e-13, 0.8e-13, 0.2, 1e-3, 1e-9}}, [](double, double) -> std::optional<double> { return 0.0; });
  CHECK(strong.negative_permeabilities() == 1);
  // a clockwise triangle is refused
  TriMesh cw = m;
  cw.triangles = {{0, 2, 1}};
  CHECK_THROWS_WITH(PipeNetwork(cw, {f}, nullptr), Catch::Matchers::Contains("counter-clockwise"));
}
