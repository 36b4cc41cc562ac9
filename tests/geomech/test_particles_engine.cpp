// The particle engine (geomech/particles_engine.cpp, `[geomech] engine = "particles"`).
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "geomech/engine.h"

using namespace fourd;
using namespace fourd::geomech;

namespace {

// A 2000 m x 1000 m section; a reservoir layer across the whole width (uniaxial strain: the
// exact answer is 1D); disks of 20 m, rows at z = 20 + 20 sqrt3 j: the layer's outline on the
// faces between rows 10 | 11 and 16 | 17, so that its six rows of cells are the layer, 6 x
// 20 sqrt3 = 207.8 m thick.
constexpr double kTop = 20 + 10.5 * 20 * 1.7320508075688772, kBottom = 20 + 16.5 * 20 * 1.7320508075688772;
GeomechInputs layer_inputs() {
  GeomechInputs in;
  in.grid.nx = 41;
  in.grid.nz = 40;
  in.grid.dx = 50;
  in.grid.dz = 25;
  in.grid.x0 = 0;
  in.grid.z0 = 12.5;
  in.geometry.width = 2000;
  in.geometry.depth = 1000;
  in.geometry.layer_material = {0};
  in.geometry.reservoirs = {Polygon{{{0, kTop}, {2000, kTop}, {2000, kBottom}, {0, kBottom}}}};
  in.geometry.reservoir_material = {1};
  in.compartment_names = {"reservoir"};
  // the same stiffness (the face contacts between the layer and the rock are then the layer's:
  // the lattice's answer is the continuum's), different biot and density
  in.materials = {{"rock", 10e9, 0.15, 1.0, 2200}, {"sand", 10e9, 0.15, 0.9, 2100}};
  in.dp = {{-5e6}, {-10e6}};
  in.sw = {std::nullopt, std::nullopt};
  in.particle_radius = 20;
  in.relax.tolerance = 1e-8;
  return in;
}

}  // namespace

TEST_CASE("the particle engine compacts a reservoir layer by c_m alpha dp h (uniaxial strain), the overburden rigidly",
          "[geomech]") {
  const GeomechInputs in = layer_inputs();
  const GeomechState st = run_engine("particles", in);
  REQUIRE(st.steps.size() == 3);
  const MechanicalMaterial& s = in.materials[1];
  const double E = s.E, nu = s.nu;
  const double c_m = (1 + nu) * (1 - 2 * nu) / ((1 - nu) * E);  // 1 / (lambda + 2 mu)
  const int mid = in.grid.nx / 2;
  for (std::size_t k = 1; k <= 2; ++k) {
    const double expected = -c_m * s.biot * in.dp[k - 1][0] * (kBottom - kTop);  // compaction, m (> 0)
    INFO("step " << k << ": expected compaction " << expected << " m");
    // the lattice deforms affinely under uniaxial strain: (3.15)-(3.17) exactly; what is left
    // is the relaxation's residual (unbalanced ratio 1e-8)
    CHECK(st.steps[k].compaction.values[mid] == Approx(expected).epsilon(1e-3));
    CHECK(st.steps[k].surface_uz.values[mid] == Approx(expected).epsilon(1e-3));
    CHECK(st.steps[k].compaction.values[2] == Approx(expected).epsilon(1e-3));  // x = 100 m: near the side rollers too
    // effective vertical stress change inside: alpha dp more compression; total: alpha dp less
    // of the pore pressure's share: d sigma_zz (total) = 0 (the overburden is unchanged). The
    // measurement window (6 R) samples the lattice's contacts against its disks' cells: 0.37 %
    // of alpha dp in the layer's middle (measured with the (1 - r^2/rho^2)^3 weight; 1.3 % with
    // its square and 4 R): tolerance 1 %.
    // z = 487.5 m, the layer's middle (its faces 104 m away, beyond the 80 m window), and 162.5 m
    const std::size_t inside = in.grid.index(19, mid), above = in.grid.index(6, mid);
    const double dszz = st.steps[k].szz.data[inside] - st.steps[0].szz.data[inside];
    CHECK(std::fabs(dszz) < 1e-2 * std::fabs(in.dp[k - 1][0]));
    CHECK(std::fabs(st.steps[k].szz.data[above] - st.steps[0].szz.data[above]) < 1e-2 * std::fabs(in.dp[k - 1][0]));
    CHECK(st.steps[k].pp.data[inside] - st.steps[0].pp.data[inside] == Approx(in.dp[k - 1][0]));
    // the vertical strain inside: -c_m alpha dp (shortening), zero above
    CHECK(st.steps[k].ezz.data[inside] == Approx(c_m * s.biot * in.dp[k - 1][0]).epsilon(2e-3));
    CHECK(std::fabs(st.steps[k].ezz.data[above]) < 1e-3 * std::fabs(c_m * in.dp[k - 1][0]));
  }
  CHECK(st.steps[0].uz.data[in.grid.index(19, mid)] == 0.0);
  CHECK(st.region[in.grid.index(19, mid)] == kReservoir);
  CHECK(st.region[in.grid.index(6, mid)] == kOutside);
}

TEST_CASE("the particle engine refuses what it cannot model, naming the key", "[geomech]") {
  GeomechInputs in = layer_inputs();
  in.materials[1].nu = 0.3;
  CHECK_THROWS_WITH(run_engine("particles", in), Catch::Contains("materials.sand.nu = 0.3") && Catch::Contains("0.25"));
  in = layer_inputs();
  in.materials[0].strength.given = true;
  CHECK_THROWS_WITH(check_engine_inputs("particles", in), Catch::Contains("materials.rock") && Catch::Contains("strength"));
  in = layer_inputs();
  in.geometry.faults = {{{100, 100}, {200, 800}}};
  CHECK_THROWS_WITH(check_engine_inputs("particles", in), Catch::Contains("faults"));
  in = layer_inputs();
  in.particle_radius = 0.1;
  CHECK_THROWS_WITH(check_engine_inputs("particles", in), Catch::Contains("geomech.particle_radius = 0.1 m"));
}
