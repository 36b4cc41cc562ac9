// The modified-DEM engine end to end on Gmsh meshes: the thesis §4.3 comparison of the
// explicit DEM cycle with the FEM on the same mesh, uniaxial compaction of a wide layer, a
// layered case the homogeneous Geertsma engine cannot take, and the step-0 equilibrium.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "geomech/engine.h"
#include "tests/geomech/mdem_tolerances.h"
#include "tests/geomech/vector_norms.h"

using namespace fourd;
using namespace fourd::geomech;
using namespace fourd::geomech::test;

namespace {

Grid2D grid_of(double width, double depth, double d) {
  Grid2D g;
  g.nx = static_cast<int>(width / d);
  g.nz = static_cast<int>(depth / d);
  g.dx = width / g.nx;
  g.dz = depth / g.nz;
  g.x0 = 0.5 * g.dx;
  g.z0 = 0.5 * g.dz;
  return g;
}

Polygon rect(double x0, double x1, double z0, double z1) { return Polygon{{{x0, z0}, {x1, z0}, {x1, z1}, {x0, z1}}}; }

// Thesis §4.3 (Fig 4.8): a 2000 m x 200 m reservoir at 2500 m, E = 10 GPa, nu = 0.25,
// depleted by 2 MPa, in a 12 km x 5 km section.
GeomechInputs section_4_3() {
  GeomechInputs in;
  in.grid = grid_of(12000, 5000, 250);
  in.geometry.width = 12000;
  in.geometry.depth = 5000;
  in.geometry.layer_material = {0};
  in.geometry.reservoirs = {rect(5000, 7000, 2500, 2700)};
  in.geometry.reservoir_material = {1};
  in.compartment_names = {"reservoir"};
  in.materials = {{"rock", 10e9, 0.25, 1.0, 2200}, {"reservoir", 10e9, 0.25, 1.0, 2200}};
  in.dp = {{-2e6}};
  in.sw = {std::nullopt};
  in.mesh.size_background = 500;
  in.mesh.size_reservoir = 50;
  in.mesh.growth = 1.3;
  return in;
}

}  // namespace

TEST_CASE("mdem: the explicit DEM cycle matches the FEM on the same mesh (thesis section 4.3)", "[geomech]") {
  GeomechInputs in = section_4_3();
  in.solver = StaticSolver::fem;
  const GeomechState fem = run_engine("mdem", in);
  in.solver = StaticSolver::explicit_dem;
  const GeomechState ex = run_engine("mdem", in);
  REQUIRE(fem.mesh);
  REQUIRE(ex.mesh);
  REQUIRE(fem.mesh->mesh.nodes == ex.mesh->mesh.nodes);
  const MeshStep& f = fem.mesh->steps[1];
  const MeshStep& e = ex.mesh->steps[1];
  const double scale = std::max(max_abs(f.node_ux), max_abs(f.node_uz));
  INFO(ex.mesh->log.back());
  // The figure docs/validation.md quotes (printed with -s).
  CAPTURE(max_diff(e.node_uz, f.node_uz) / scale, max_diff(e.node_ux, f.node_ux) / scale, fem.mesh->mesh.triangles.size());
  CHECK(max_diff(e.node_uz, f.node_uz) / scale < kExplicitVsFem);
  CHECK(max_diff(e.node_ux, f.node_ux) / scale < kExplicitVsFem);
  // Depletion: the reservoir compacts, the surface subsides (z down: uz > 0 at the top).
  CHECK(fem.steps[1].compaction.values[in.grid.nx / 2] > 0);
  CHECK(fem.steps[1].surface_uz.values[in.grid.nx / 2] > 0);
}

TEST_CASE("mdem: a laterally confined layer compacts by c_m alpha dP h", "[geomech]") {
  // The reservoir spans the whole width: with roller sides the strain is uniaxial and the
  // compaction c_m alpha dP h, c_m = 1 / (lambda + 2 mu), exactly on any mesh (linear u).
  GeomechInputs in;
  in.grid = grid_of(4000, 3000, 100);
  in.geometry.width = 4000;
  in.geometry.depth = 3000;
  in.geometry.layer_material = {0};
  in.geometry.reservoirs = {rect(0, 4000, 2000, 2150)};
  in.geometry.reservoir_material = {1};
  in.compartment_names = {"layer"};
  const double E = 8e9, nu = 0.3, alpha = 0.9, dp = -6e6, h = 150;
  in.materials = {{"over", 20e9, 0.2, 1.0, 2300}, {"res", E, nu, alpha, 2100}};
  in.dp = {{dp}};
  in.sw = {std::nullopt};
  in.mesh.size_background = 400;
  in.mesh.size_reservoir = 50;
  in.solver = StaticSolver::fem;
  const GeomechState st = run_engine("mdem", in);
  const double c_m = (1 + nu) * (1 - 2 * nu) / (E * (1 - nu));
  // Compaction = uz(top) - uz(bottom) (z down), positive when depleting.
  const double expected = -c_m * alpha * dp * h;
  for (double v : st.steps[1].compaction.values) CHECK(v == Approx(expected).epsilon(kSparseSolve));
  // Below the layer nothing strains (the bottom is fixed) and above it nothing strains (the
  // total vertical stress is unchanged): the surface subsides by the compaction.
  for (double v : st.steps[1].surface_uz.values) CHECK(v == Approx(expected).epsilon(kSparseSolve));
}

TEST_CASE("mdem: step 0 is in equilibrium and geostatic on flat layers", "[geomech]") {
  GeomechInputs in = section_4_3();
  in.solver = StaticSolver::fem;
  in.initial.k0 = 0.6;
  const GeomechState st = run_engine("mdem", in);
  // Flat layers: the installed field is already balanced; the vertical stress at depth z is
  // rho g z, the horizontal k0 (sigma_v - pp) + pp.
  CHECK(st.mesh->log.front().find("in equilibrium as installed") != std::string::npos);
  // Per cluster (constant-stress triangles, exact at the centroid for a linear field):
  const TriMesh& mesh = st.mesh->mesh;
  for (std::size_t e = 0; e < mesh.triangles.size(); e += 7) {
    const double z = mesh.centroid(e)[1];
    const double sv = 2200 * 9.81 * z, pp = 1e4 * z;
    CHECK(st.mesh->steps[0].cluster_szz[e] == Approx(sv).epsilon(1e-12));
    CHECK(st.mesh->steps[0].cluster_sxx[e] == Approx(0.6 * (sv - pp) + pp).epsilon(1e-12));
    CHECK(std::abs(st.mesh->steps[0].cluster_sxz[e]) < 1e-12 * sv);
  }
  // On the reporting grid: pore pressure exact; stresses recovered from the clusters to
  // first order in the element size h (the area-weighted average of centroid values of a
  // linear field at a node is off by up to gradient * h / 3).
  const StepState& s0 = st.steps[0];
  const int i = 3, k = 12;
  const double z = in.grid.z(k);
  const double sv = 2200 * 9.81 * z, pp = 1e4 * z;
  CHECK(std::abs(s0.szz(k, i) - sv) < 2200 * 9.81 * in.mesh.size_background / 3);
  CHECK(s0.pp(k, i) == Approx(pp).epsilon(1e-12));
}

TEST_CASE("mdem: soft overburden over a stiff reservoir differs from the homogeneous answer", "[geomech]") {
  GeomechInputs in = section_4_3();
  in.solver = StaticSolver::fem;
  const GeomechState homogeneous = run_engine("mdem", in);
  in.materials[0].E = 2e9;    // soft overburden
  in.materials[1].E = 20e9;   // stiff reservoir
  const GeomechState layered = run_engine("mdem", in);
  in.solver = StaticSolver::explicit_dem;
  const GeomechState layered_ex = run_engine("mdem", in);
  const int mid = in.grid.nx / 2;
  // A stiffer reservoir compacts less; the explicit cycle agrees with the FEM.
  CHECK(std::abs(layered.steps[1].compaction.values[mid]) < 0.7 * std::abs(homogeneous.steps[1].compaction.values[mid]));
  const double scale = max_abs(layered.mesh->steps[1].node_uz);
  CHECK(max_diff(layered_ex.mesh->steps[1].node_uz, layered.mesh->steps[1].node_uz) / scale < kExplicitVsFem);
  // Geertsma cannot take it, and says which materials differ.
  REQUIRE_THROWS_WITH(run_engine("geertsma", in), Catch::Contains("materials rock") && Catch::Contains("differ mechanically"));
}

TEST_CASE("run_engine refuses an unknown engine and lists the known ones", "[geomech]") {
  REQUIRE_THROWS_WITH(run_engine("pfc", section_4_3()), Catch::Contains("geertsma|mdem"));
}
