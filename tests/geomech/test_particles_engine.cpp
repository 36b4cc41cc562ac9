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
  GeomechInputs in = layer_inputs();
  const GeomechState st = run_engine("particles", in);
  // the thesis's loading on the boundary disks: the layer's strain is the same, but the
  // overburden moves as if the layer were one row thinner (5 of its 6 rows of cells)
  in.particle_loading = "inner";
  const GeomechState thin = run_engine("particles", in);
  CHECK(thin.steps[2].surface_uz.values[in.grid.nx / 2] / st.steps[2].surface_uz.values[in.grid.nx / 2] ==
        Approx(5.0 / 6.0).epsilon(2e-3));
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
  in.geometry.faults = {{{100, 100}, {200, 800}}};
  in.faults = {GeomechInputs::FaultProperties{}};
  in.faults[0].name = "f1";
  in.faults[0].kn = -1;
  CHECK_THROWS_WITH(check_engine_inputs("particles", in), Catch::Contains("faults.f1.normal_stiffness = -1"));
  in.faults[0].kn = 0;
  // shorter than a disk, at the centroid of three touching disks (2 R / sqrt3 from each centre)
  in.geometry.faults = {{{40, 20 + 20 / 1.7320508075688772}, {40.1, 20 + 20 / 1.7320508075688772}}};
  CHECK_THROWS_WITH(run_engine("particles", in), Catch::Contains("[[faults]] f1: no disk"));
  in = layer_inputs();
  in.particle_load_increment = -1;
  CHECK_THROWS_WITH(check_engine_inputs("particles", in), Catch::Contains("geomech.particle_load_increment = -1"));
  in = layer_inputs();
  in.particle_radius = 0.1;
  CHECK_THROWS_WITH(check_engine_inputs("particles", in), Catch::Contains("geomech.particle_radius = 0.1 m"));
  in = layer_inputs();
  in.particle_loading = "middle";
  CHECK_THROWS_WITH(check_engine_inputs("particles", in), Catch::Contains("geomech.particle_loading = \"middle\""));
}

namespace {

StrengthRange strength(double cohesion, double tensile, double friction_deg) {
  StrengthRange s;
  s.given = true;
  for (int i = 0; i < 2; ++i) {
    s.cohesion[i] = cohesion;
    s.tensile[i] = tensile;
    s.friction[i] = friction_deg * 3.14159265358979323846 / 180;
  }
  return s;
}

}  // namespace

TEST_CASE("with strengths the particle engine settles under gravity first; unbreakable bonds give the elastic change",
          "[geomech]") {
  GeomechInputs elastic = layer_inputs();
  elastic.dp = {{-5e6}};
  elastic.sw = {std::nullopt};
  elastic.particle_loading = "inner";  // what "auto" picks with strengths
  GeomechInputs strong = elastic;
  for (auto& m : strong.materials) m.strength = strength(1e12, 1e12, 30);
  const GeomechState a = run_engine("particles", elastic), b = run_engine("particles", strong);
  const int mid = elastic.grid.nx / 2;
  // the springs and bonds are linear: the depletion's change does not depend on the gravity
  // state under it, but for the geometry gravity changed: its strain reaches rho g D / (C33 / 2)
  // = 4e-3 at the base (the contacts carry it with half the stiffness): tolerance 5e-3
  CHECK(b.steps[1].compaction.values[mid] == Approx(a.steps[1].compaction.values[mid]).epsilon(5e-3));
  CHECK(b.steps[1].surface_uz.values[mid] == Approx(a.steps[1].surface_uz.values[mid]).epsilon(5e-3));
  const std::size_t inside = elastic.grid.index(19, mid);
  CHECK(b.steps[1].szz.data[inside] - b.steps[0].szz.data[inside] ==
        Approx(a.steps[1].szz.data[inside] - a.steps[0].szz.data[inside]).margin(1e-2 * 5e6));
  CHECK(b.steps[1].cracks.empty());
  CHECK(b.steps[1].crack_density.data.size() == elastic.grid.size());
}

TEST_CASE("weak bonds break around a depleted reservoir: cracks by mode and step, their density on the grid", "[geomech]") {
  GeomechInputs in = layer_inputs();
  // a 1000 m wide reservoir in the middle: its corners and edges concentrate the change
  in.geometry.reservoirs = {Polygon{{{500, kTop}, {1500, kTop}, {1500, kBottom}, {500, kBottom}}}};
  in.dp = {{0.0}, {-10e6}, {-20e6}};
  in.sw = {std::nullopt, std::nullopt, std::nullopt};
  for (auto& m : in.materials) m.strength = strength(5e6, 1e6, 30);
  in.particle_load_increment = 5e6;  // two increments a step (the default, 0.5 MPa, is 20)
  const GeomechState st = run_engine("particles", in);
  REQUIRE(st.steps.size() == 4);
  // the bonds hold the settled gravity state: nothing breaks without depletion
  CHECK(st.steps[1].cracks.empty());
  const auto& c1 = st.steps[2].cracks;
  const auto& c2 = st.steps[3].cracks;
  REQUIRE(c1.size() % 6 == 0);
  REQUIRE(c2.size() >= c1.size());  // cracks stay
  REQUIRE(c2.size() / 6 > 0);
  INFO(c1.size() / 6 << " cracks after step 2, " << c2.size() / 6 << " after step 3");
  double near = 0, total = 0, density = 0, expected = 0;
  for (std::size_t i = 0; i < c2.size() / 6; ++i) {
    const double x = c2[6 * i], z = c2[6 * i + 1], mode = c2[6 * i + 3], step = c2[6 * i + 4], length = c2[6 * i + 5];
    CHECK((mode == 1 || mode == 2));
    CHECK((step == 2 || step == 3));
    CHECK(length == Approx(40.0));  // the disks' diameter
    CHECK(c2[6 * i + 2] > -1.5707963267948966);
    CHECK(c2[6 * i + 2] <= 1.5707963267948966);
    // distance to the reservoir's outline
    const double dx = std::max({500.0 - x, 0.0, x - 1500.0}), dz = std::max({kTop - z, 0.0, z - kBottom});
    const double inside = (dx == 0 && dz == 0) ? std::min({x - 500, 1500 - x, z - kTop, kBottom - z}) : 0.0;
    near += std::hypot(dx, dz) + inside < 300 ? 1 : 0;
    total += 1;
    if (x >= 0 && x < 2000 + 25 && z >= 0 && z < 1000) expected += length * length / 8;
  }
  // the change concentrates at the reservoir: most cracks lie within 300 m of its outline
  CHECK(near > 0.8 * total);
  for (double e : st.steps[3].crack_density.data) density += e * in.grid.dx * in.grid.dz;
  CHECK(density == Approx(expected).epsilon(1e-9));  // (1.88): sum L^2 / (8 A_cell) per cell
  // the second step breaks more
  CHECK(c2.size() > c1.size());
}

namespace {

// The layer with a 1000 m reservoir of 40 m disks depleted by 20 MPa in 5 MPa increments: a
// bonded rock that breaks (the strength tests).
GeomechInputs breaking_layer_inputs() {
  GeomechInputs in = layer_inputs();
  in.geometry.reservoirs = {Polygon{{{500, kTop}, {1500, kTop}, {1500, kBottom}, {500, kBottom}}}};
  in.particle_radius = 40;
  in.dp = {{-20e6}};
  in.sw = {std::nullopt};
  in.particle_load_increment = 5e6;
  return in;
}

}  // namespace

TEST_CASE("bond strengths drawn per bond between low and high break between the uniform low and uniform high, the same for "
          "the same seed",
          "[geomech]") {
  GeomechInputs in = breaking_layer_inputs();
  auto cracks = [&](double low, double high, unsigned seed) {
    GeomechInputs c = in;
    c.seed = seed;
    for (auto& m : c.materials) {
      m.strength = strength(5e6, 1e6, 30);
      m.strength.tensile[0] = low;
      m.strength.tensile[1] = high;
    }
    const GeomechState st = run_engine("particles", c);
    return st.steps.back().cracks;
  };
  const std::size_t weak = cracks(0.5e6, 0.5e6, 1).size() / 6, strong = cracks(1.5e6, 1.5e6, 1).size() / 6;
  const auto a = cracks(0.5e6, 1.5e6, 1), b = cracks(0.5e6, 1.5e6, 1), c = cracks(0.5e6, 1.5e6, 2);
  INFO("uniform 0.5 MPa: " << weak << " cracks, 1.5 MPa: " << strong << ", drawn: " << a.size() / 6 << " and "
                           << c.size() / 6 << " (seed 2)");
  REQUIRE(weak > strong);
  CHECK(a.size() / 6 < weak);
  CHECK(a.size() / 6 > strong);
  CHECK(a == b);  // the same seed: the same bonds break
  CHECK(a != c);  // another seed: other strengths
}

TEST_CASE("the bonds' micro-parameters (fourd calibrate) replace the rock's strengths and friction as the bonds'",
          "[geomech]") {
  GeomechInputs in = breaking_layer_inputs();
  auto run = [&](bool micro, double rock_tensile, double friction) {
    GeomechInputs c = in;
    for (auto& m : c.materials) {
      m.strength = strength(5e6, rock_tensile, 30);
      if (micro) {
        m.bonds.given = true;
        m.bonds.tensile[0] = m.bonds.tensile[1] = 0.5e6;
        m.bonds.shear[0] = m.bonds.shear[1] = 5e6;
        m.bonds.friction = friction;
      }
    }
    return run_engine("particles", c);
  };
  auto cracks = [](const GeomechState& st) { return st.steps.back().cracks.size() / 6; };
  auto compaction = [](const GeomechState& st) {
    double sum = 0;
    for (double v : st.steps.back().compaction.values) sum += std::isfinite(v) ? v : 0.0;
    return sum;
  };
  // bonds of 0.5 MPa from the micro-parameters with a 50 MPa rock tensile strength break as
  // the 0.5 MPa rock strength's first guess (friction tan 30 deg both)
  const double tan30 = std::tan(30 * 3.14159265358979323846 / 180);
  const GeomechState guess = run(false, 0.5e6, 0), micro = run(true, 50e6, tan30), slippery = run(true, 50e6, 0.05);
  INFO("first guess " << cracks(guess) << " cracks, micro-parameters " << cracks(micro) << ", friction 0.05: " << cracks(slippery)
                      << "; compaction sums " << compaction(guess) << ", " << compaction(micro) << ", " << compaction(slippery));
  REQUIRE(cracks(guess) > 0);
  CHECK(cracks(micro) == cracks(guess));
  CHECK(compaction(micro) == compaction(guess));
  CHECK(cracks(run(false, 50e6, 0)) < cracks(guess) / 10);  // the 50 MPa rock strength itself: almost none
  // the contact friction is the micro-parameter's: at 0.05 the broken bonds' contacts slide
  // more freely and the reservoir compacts more (measured 7 %; ignored, the two runs would be
  // the same bits)
  CHECK(compaction(slippery) > compaction(micro));
  CHECK(cracks(slippery) != cracks(micro));
}

TEST_CASE("a fault of particles slides beside a depleting reservoir: the hanging wall down, more than locked, and a friction "
          "trigger adds slip",
          "[geomech]") {
  GeomechInputs in = layer_inputs();
  in.geometry.reservoirs = {Polygon{{{300, kTop}, {1200, kTop}, {1200, kBottom}, {300, kBottom}}}};
  // 600 m at 60 deg dipping away from the reservoir (it lies in the foot wall), first point the top
  const double cx = 1450, cz = 0.5 * (kTop + kBottom), hx = 150, hz = 150 * 1.7320508075688772;
  in.geometry.faults = {{{cx - hx, cz - hz}, {cx + hx, cz + hz}}};
  GeomechInputs::FaultProperties fp;
  fp.name = "f";
  fp.friction = std::atan(0.3);
  fp.kn = 1e9;
  fp.ks = 0.5e9;
  in.faults = {fp};
  in.dp = {{-20e6}, {-20e6}};
  in.sw = {std::nullopt, std::nullopt};
  in.relax.tolerance = 1e-6;
  // the normal slip's peak (t runs down-dip; + side the foot wall: normal slip = -RSD)
  auto peak = [](const GeomechState& st, std::size_t step) {
    double m = -1e30;
    for (double r : st.faults.at(0).rsd.at(step)) m = std::max(m, -r);
    return m;
  };
  GeomechInputs locked = in;
  locked.faults[0].sliding = false;
  GeomechInputs later = in;
  later.faults[0].from_step = 2;
  GeomechInputs trigger = in;
  trigger.faults[0].friction = std::atan(3.0);
  trigger.faults[0].reduced_friction = 0;
  trigger.faults[0].reduced_from_step = 2;
  const GeomechState a = run_engine("particles", in), b = run_engine("particles", locked), c = run_engine("particles", later),
                     d = run_engine("particles", trigger);
  REQUIRE(a.faults.size() == 1);
  REQUIRE(a.faults[0].rsd.size() == 3);
  REQUIRE(a.faults[0].x.size() >= 10);  // every 2 R along 600 m
  INFO("peak normal slip: sliding " << peak(a, 1) << " m, locked " << peak(b, 1) << ", sliding from step 2: " << peak(c, 1)
                                    << " then " << peak(c, 2) << ", trigger " << peak(d, 1) << " then " << peak(d, 2));
  // the hanging wall moves down, more than the locked band's elastic shear
  CHECK(peak(a, 1) > 2 * peak(b, 1));
  // the same dp again: nothing changes for a fault in equilibrium (to the relaxation's tolerance)
  CHECK(peak(a, 2) == Approx(peak(a, 1)).epsilon(0.02));
  // from_step 2: glued in step 1 (after sliding under gravity: the band's elastic shear, more
  // than the fault glued from the start, whose band also carried gravity glued), then released
  // at the same dp it slides to where the fault that slid all along is (path independence of
  // a release at the Coulomb limit; 0.1 % measured)
  CHECK(peak(c, 1) < 0.75 * peak(a, 1));
  CHECK(peak(c, 2) == Approx(peak(a, 2)).epsilon(0.05));
  // the friction trigger at step 2 (tan 71.6 deg -> 0) slips at the same dp
  // (not compared with the fault at 0.3: sliding along a lattice line means riding over the
  // next line's disks, and that interlocking, not the friction alone, bounds the slip)
  CHECK(peak(d, 2) > 1.5 * peak(d, 1));
}
