// The sparse FEM reference and the explicit modified-DEM relaxation on the same mesh:
// uniaxial compaction against its closed form, explicit against FEM for each damping,
// thread-count invariance, and a relaxation that does not converge.
#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>

#include "core/error.h"
#include "geomech/elastic_problem.h"
#include "geomech/fem.h"
#include "geomech/relax.h"
#include "geomech/structured_mesh.h"
#include "tests/geomech/mdem_tolerances.h"
#include "tests/geomech/vector_norms.h"

using namespace fourd;
using namespace fourd::geomech;
using namespace fourd::geomech::test;

namespace {

// Rollers on the sides (ux = 0), the bottom fixed (ux = uz = 0), the top free.
ElasticProblem problem(const TriMesh& m, const Eigen::Matrix3d& C, const std::vector<std::uint8_t>& cons) {
  ElasticProblem p;
  p.mesh = &m;
  p.C.assign(m.triangles.size(), C);
  p.constrained = cons;
  return p;
}

// Pore-pressure term of the effective-stress law in compartment triangles: s0 = -alpha dp (1, 1, 0).
void deplete(ElasticProblem& p, double alpha, double dp) {
  p.prestress.assign(p.mesh->triangles.size(), Voigt3::Zero());
  for (std::size_t e = 0; e < p.mesh->triangles.size(); ++e)
    if (p.mesh->compartment[e] >= 0) p.prestress[e] = Voigt3(-alpha * dp, -alpha * dp, 0.0);
}

// The section of the explicit-vs-FEM checks: 4 km x 2 km, a 1 km x 200 m reservoir at 1 km.
TriMesh reservoir_box(int nx, int nz) {
  TriMesh m = structured_mesh(0, 0, 4000, 2000, nx, nz);
  for (std::size_t e = 0; e < m.triangles.size(); ++e) {
    const Point2 c = m.centroid(e);
    if (c[0] > 1500 && c[0] < 2500 && c[1] > 900 && c[1] < 1100) m.compartment[e] = 0;
  }
  return m;
}

}  // namespace

TEST_CASE("FEM: uniaxial compaction of a laterally confined layer is c_m alpha dP h", "[geomech]") {
  const double h = 200, E = 10e9, nu = 0.25, alpha = 0.8, dp = -5e6;
  TriMesh m = structured_mesh(0, 2000, 1000, h, 10, 4);
  m.compartment.assign(m.triangles.size(), 0);
  const PlaneStiffness s = isotropic_plane_strain(E, nu);
  ElasticProblem p = problem(m, s.C, box_constraints(m, 1000, 2000 + h, Bottom::fixed));
  deplete(p, alpha, dp);
  FemSolver fem(p);
  const std::vector<double> u = fem.solve(p);
  const double c_m = 1.0 / s.C(0, 0);  // uniaxial compressibility 1 / (lambda + 2 mu)
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const double depth_above_bottom = 2000 + h - m.nodes[i][1];
    CHECK(u[2 * i + 1] == Approx(-c_m * alpha * dp * depth_above_bottom).epsilon(kSparseSolve).margin(1e-15));
    CHECK(std::abs(u[2 * i]) < kSparseSolve * c_m * alpha * std::abs(dp) * h);
  }
  // Stress: total vertical unchanged, total horizontal change alpha dp (1 - 2 nu) / (1 - nu)
  // (compression positive), i.e. tension-positive -alpha dp 2 mu / (lambda + 2 mu).
  const std::vector<Voigt3> sig = triangle_stresses(p, u);
  for (const Voigt3& sg : sig) {
    CHECK(std::abs(sg(1)) < kSparseSolve * std::abs(dp));
    CHECK(-sg(0) == Approx(alpha * dp * (1 - 2 * nu) / (1 - nu)).epsilon(kSparseSolve));
  }
}

TEST_CASE("explicit relaxation matches the FEM on the same mesh for every damping", "[geomech]") {
  const TriMesh m = reservoir_box(40, 20);
  ElasticProblem p = problem(m, isotropic_plane_strain(10e9, 0.25).C, box_constraints(m, 4000, 2000, Bottom::fixed));
  deplete(p, 1.0, -2e6);
  FemSolver fem(p);
  const std::vector<double> ref = fem.solve(p);
  ExplicitSolver ex(p);
  for (Damping d : {Damping::cundall, Damping::adaptive, Damping::fire}) {
    RelaxOptions opt;
    opt.damping = d;
    const RelaxResult r = ex.relax(p, opt);
    INFO(damping_name(d) << ": " << r.cycles << " cycles, ratio " << r.ratio);
    CHECK(r.converged);
    CHECK(max_diff(r.u, ref) / max_abs(ref) < kExplicitVsFem);
  }
}

TEST_CASE("the explicit cycle gives bitwise the same answer on 1 and 2 threads", "[geomech]") {
  const TriMesh m = reservoir_box(20, 10);
  ElasticProblem p = problem(m, isotropic_plane_strain(10e9, 0.25).C, box_constraints(m, 4000, 2000, Bottom::fixed));
  deplete(p, 1.0, -2e6);
  ExplicitSolver ex(p);
  RelaxOptions opt;
  opt.max_cycles = 500;
  opt.throw_on_failure = false;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const RelaxResult one = ex.relax(p, opt);
  omp_set_num_threads(2);
  const RelaxResult two = ex.relax(p, opt);
  omp_set_num_threads(threads);
  CHECK(one.u == two.u);
  CHECK(one.cycles == two.cycles);
}

TEST_CASE("a relaxation that does not converge stops with its residual history", "[geomech]") {
  const TriMesh m = reservoir_box(20, 10);
  ElasticProblem p = problem(m, isotropic_plane_strain(10e9, 0.25).C, box_constraints(m, 4000, 2000, Bottom::fixed));
  deplete(p, 1.0, -2e6);
  ExplicitSolver ex(p);
  RelaxOptions opt;
  opt.max_cycles = 50;
  opt.history_every = 10;
  REQUIRE_THROWS_WITH(ex.relax(p, opt), Catch::Contains("did not converge") && Catch::Contains("cycle        40") &&
                                             Catch::Contains("Fix:"));
}

TEST_CASE("a body held in one direction only is refused before solving", "[geomech]") {
  const TriMesh m = structured_mesh(0, 0, 100, 100, 2, 2);
  std::vector<std::uint8_t> cons(2 * m.nodes.size(), 0);
  cons[1] = 1;  // only uz of one node
  ElasticProblem p = problem(m, isotropic_plane_strain(10e9, 0.25).C, cons);
  REQUIRE_THROWS_WITH(FemSolver(p), Catch::Contains("no horizontal displacement is constrained"));
}
