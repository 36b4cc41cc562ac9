#include <catch2/catch.hpp>

#include <cmath>

#include "geomech/state.h"
#include "rockphys/stress_sensitivity.h"
#include "rockphys/batzle_wang.h"
#include "rockphys/cracks.h"
#include "rockphys/gassmann.h"
#include "rockphys/stress_models.h"
#include "rockphys/velocity_builder.h"
#include "rockphys/walton_anisotropic.h"
#include "tests/support/tolerances.h"

using namespace fourd;

TEST_CASE("Hertz-Mindlin velocity scales with the sixth root of mean effective stress", "[rockphys]") {
  // (1.97)-(1.98): K*, mu* ~ sigma'^(1/3), so V ~ sigma'^(1/6); doubling the stress 6 times = x2.
  CHECK(rockphys::hertz_mindlin_velocity_ratio(1e6, 64e6) == Approx(2.0).epsilon(test::kRoundoff));
  CHECK(rockphys::hertz_mindlin_velocity_ratio(10e6, 10e6) == 1.0);
  CHECK(rockphys::hertz_mindlin_velocity_ratio(10e6, 5e6) < 1.0);
}

TEST_CASE("the R-factor gives dt/t = (1 + R) eps_zz to first order in strain", "[rockphys]") {
  // Layer of thickness h stretched by eps: t1/t0 = (1 + eps) / (1 - R eps) = 1 + (1 + R) eps + O(eps^2).
  const double R = 5, eps = 1e-5;
  const double ratio = (1 + eps) / rockphys::r_factor_velocity_ratio(R, eps);
  // O(eps^2) remainder: R (1 + R) eps^2 = 3e-9.
  CHECK(ratio - 1 == Approx(rockphys::r_factor_time_strain(R, eps)).margin(R * (1 + R) * eps * eps * 1.01));
  CHECK(rockphys::density_after_strain(2000, 1e-3) == Approx(2000 / 1.001));
}

namespace {

// A state on a 3 x 3 reporting grid with uniform fields: everything but what a test sets is 0.
geomech::GeomechState uniform_state(double ux, double uz, double ezz, double sm0, double sm1) {
  geomech::GeomechState st;
  st.grid = Grid2D{5, 5, 0.0, 100.0, 0.0, 100.0, VerticalAxis::depth};
  st.region.assign(st.grid.size(), geomech::kOutside);
  for (int step = 0; step < 2; ++step) {
    geomech::StepState s;
    auto f = [&](double v, const char* u) { return Field(st.grid, u, v); };
    const bool mon = step == 1;
    s.ux = f(mon ? ux : 0, "m");
    s.uz = f(mon ? uz : 0, "m");
    s.exx = f(0, "1");
    s.ezz = f(mon ? ezz : 0, "1");
    s.exz = f(0, "1");
    const double sm = mon ? sm1 : sm0;
    s.sxx = f(sm, "Pa");
    s.szz = f(sm, "Pa");
    s.syy = f(sm, "Pa");
    s.sxz = f(0, "Pa");
    s.pp = f(0, "Pa");
    st.steps.push_back(s);
  }
  return st;
}

rockphys::BaseModel two_layer_base(bool reservoir) {
  rockphys::BaseModel b;
  b.grid = Grid2D{40, 40, 5.0, 10.0, 5.0, 10.0, VerticalAxis::depth};
  b.vp = Field(b.grid, "m/s", 2000);
  b.vs = Field(b.grid, "m/s", 1000);
  b.rho = Field(b.grid, "kg/m^3", 2000);
  rockphys::UnitRockPhysics unit;
  unit.name = "rock";
  unit.r_factor = 4.0;
  b.units = {unit};
  b.unit.assign(b.grid.size(), 0);
  b.reservoir.assign(b.grid.size(), reservoir ? 1 : 0);
  for (int k = 20; k < 40; ++k)
    for (int i = 0; i < 40; ++i) b.vp(k, i) = 3000;  // interface at z = 200 m
  return b;
}


// A uniform reservoir sand of baseline (vp, vs, rho) with a fluid, no stress dependence.
rockphys::BaseModel fluid_sand(double vp, double vs, double rho, double porosity, rockphys::FluidKind fluid,
                               double temperature) {
  auto base = two_layer_base(true);
  for (double& v : base.vp.data) v = vp;
  for (double& v : base.vs.data) v = vs;
  for (double& v : base.rho.data) v = rho;
  rockphys::UnitRockPhysics& u = base.units[0];
  u.stress = rockphys::StressModel::none;
  u.porosity = porosity;
  u.K_min = 36e9;
  u.fluid.kind = fluid;
  u.fluid.temperature = temperature;
  u.fluid.salinity = 0.05;
  return base;
}

}  // namespace

TEST_CASE("the base velocity model reproduces the baseline exactly", "[rockphys]") {
  const auto base = two_layer_base(false);
  const auto models = rockphys::build_velocity_models(base, uniform_state(0, 0.5, 1e-4, 1e6, 1e6));
  REQUIRE(models.size() == 2);
  CHECK(models[0].vp.data == base.vp.data);
  CHECK(models[0].rho.data == base.rho.data);
}

TEST_CASE("monitor material moves with the displacement and slows by the R-factor", "[rockphys]") {
  const auto base = two_layer_base(false);
  // Uniform downward shift of 2.5 m (a quarter cell) and a vertical strain of 1e-4.
  const auto models = rockphys::build_velocity_models(base, uniform_state(0, 2.5, 1e-4, 1e6, 1e6));
  const auto& m = models[1];
  const double slow = 1 - 4.0 * 1e-4;
  CHECK(m.vp(5, 10) == Approx(2000 * slow).epsilon(1e-12));  // far from the interface: R-factor only
  CHECK(m.vp(30, 10) == Approx(3000 * slow).epsilon(1e-12));
  // The cell just below the interface (centre z = 205 m) now holds material from z = 202.5 m:
  // log-linear interpolation between the centres at 195 m (2000) and 205 m (3000):
  // 2000^(1/4) 3000^(3/4), so the log-contrast splits 3 : 1 between the two interfaces.
  CHECK(m.vp(20, 10) == Approx(std::pow(2000.0, 0.25) * std::pow(3000.0, 0.75) * slow).epsilon(1e-12));
  const double upper = std::log(m.vp(20, 10) / m.vp(19, 10)), lower = std::log(m.vp(21, 10) / m.vp(20, 10));
  CHECK(lower / (upper + lower) == Approx(0.25).epsilon(1e-9));  // centroid moved by 2.5 m = 1/4 cell
  CHECK(m.rho(5, 10) == Approx(2000 / (1 + 1e-4)).epsilon(1e-12));
}

TEST_CASE("the sea above the seabed fills its subsidence: the column's two-way time grows by 2 u (1 / v_w - 1 / v_rock)", "[rockphys]") {
  // 10 cells of water (z < 0) over rock; the whole rock column moves down by u = 2.5 m (a
  // quarter cell) without strain. The water keeps its baseline, the first rock cell holds a
  // quarter cell of water (slowness and density by volume, vs linearly), and the column's
  // vertical two-way time grows by exactly the water that replaced rock: 2 u (1/1500 - 1/2000).
  rockphys::BaseModel b;
  b.grid = Grid2D{20, 40, 5.0, 10.0, -95.0, 10.0, VerticalAxis::depth};
  b.vp = Field(b.grid, "m/s", 2000);
  b.vs = Field(b.grid, "m/s", 1000);
  b.rho = Field(b.grid, "kg/m^3", 2000);
  rockphys::UnitRockPhysics rock, water;
  rock.name = "rock";
  rock.r_factor = 4.0;
  water.name = "water";
  water.stress = rockphys::StressModel::none;
  water.liquid = true;
  b.units = {rock, water};
  b.unit.assign(b.grid.size(), 0);
  b.reservoir.assign(b.grid.size(), 0);
  for (int k = 0; k < 10; ++k)
    for (int i = 0; i < 20; ++i) {
      b.vp(k, i) = 1500, b.vs(k, i) = 0, b.rho(k, i) = 1025;
      b.unit[b.grid.index(k, i)] = 1;
    }
  const double u = 2.5;
  const auto models = rockphys::build_velocity_models(b, uniform_state(0, u, 0, 1e6, 1e6));
  const auto& m = models[1];
  CHECK(m.vp(3, 10) == Approx(1500).epsilon(1e-12));
  CHECK(m.vs(3, 10) == 0);
  CHECK(m.rho(9, 10) == Approx(1025).epsilon(1e-12));
  CHECK(m.vp(10, 10) == Approx(1.0 / (0.75 / 2000 + 0.25 / 1500)).epsilon(1e-12));
  CHECK(m.rho(10, 10) == Approx(0.75 * 2000 + 0.25 * 1025).epsilon(1e-12));
  CHECK(m.vs(10, 10) == Approx(750).epsilon(1e-12));
  CHECK(m.vp(20, 10) == Approx(2000).epsilon(1e-12));
  double t0 = 0, t1 = 0;
  for (int k = 0; k < b.grid.nz; ++k) t0 += 2 * b.grid.dz / b.vp(k, 10), t1 += 2 * b.grid.dz / m.vp(k, 10);
  CHECK(t1 - t0 == Approx(2 * u * (1 / 1500.0 - 1 / 2000.0)).epsilon(1e-9));
}

TEST_CASE("reservoir velocity follows Hertz-Mindlin from the mean effective stress", "[rockphys]") {
  const auto base = two_layer_base(true);
  auto st = uniform_state(0, 0, 0, 10e6, 15e6);
  st.region.assign(st.grid.size(), geomech::kReservoir);
  const auto models = rockphys::build_velocity_models(base, st);
  CHECK(models[1].vp(5, 5) == Approx(2000 * std::pow(1.5, 1.0 / 6.0)).epsilon(1e-12));
  CHECK(models[1].vs(5, 5) == Approx(1000 * std::pow(1.5, 1.0 / 6.0)).epsilon(1e-12));
}

TEST_CASE("a non-compressive reservoir stress is an error naming the place and the fix", "[rockphys]") {
  const auto base = two_layer_base(true);
  auto st = uniform_state(0, 0, 0, -1e6, 1e6);
  st.region.assign(st.grid.size(), geomech::kReservoir);
  REQUIRE_THROWS_WITH(rockphys::build_velocity_models(base, st),
                      Catch::Matchers::Contains("initial mean effective stress") && Catch::Matchers::Contains("pp_gradient"));
}

TEST_CASE("a MacBeth unit changes its moduli by the ratio of the exponential law", "[rockphys]") {
  auto base = two_layer_base(false);
  base.units[0].stress = rockphys::StressModel::macbeth;
  base.units[0].macbeth_E = 2.0;
  base.units[0].macbeth_P = 10e6;
  const auto models = rockphys::build_velocity_models(base, uniform_state(0, 0, 0, 10e6, 20e6));
  // M ~ 1 / (1 + E exp(-P / P_m)): ratio (1 + 2 e^-1) / (1 + 2 e^-2); V ~ sqrt(M).
  const double ratio = (1 + 2 * std::exp(-1.0)) / (1 + 2 * std::exp(-2.0));
  CHECK(models[1].vp(5, 5) == Approx(2000 * std::sqrt(ratio)).epsilon(1e-12));
}

TEST_CASE("fluid substitution keeps the baseline and follows the pore pressure through Batzle-Wang", "[rockphys]") {
  // A brine sand: K_min 36 GPa, porosity 0.25; baseline Vp 3000, Vs 1500, rho 2100.
  const auto base = fluid_sand(3000, 1500, 2100, 0.25, rockphys::FluidKind::brine, 353.15);
  auto st = uniform_state(0, 0, 0, 10e6, 10e6);
  st.region.assign(st.grid.size(), geomech::kReservoir);
  for (auto& v : st.steps[0].pp.data) v = 30e6;
  for (auto& v : st.steps[1].pp.data) v = 10e6;  // depleted by 20 MPa, no frame change
  const auto models = rockphys::build_velocity_models(base, st);
  // Independent evaluation of the same chain.
  const auto f0 = rockphys::batzle_wang_brine(353.15, 30e6, 0.05), f1 = rockphys::batzle_wang_brine(353.15, 10e6, 0.05);
  const double G = 2100.0 * 1500 * 1500, Ksat0 = 2100.0 * 3000 * 3000 - 4.0 / 3.0 * G;
  const double Kdry = rockphys::gassmann_dry(Ksat0, 36e9, f0.K, 0.25);
  const double Ksat1 = rockphys::gassmann_saturated(Kdry, 36e9, f1.K, 0.25);
  const double rho1 = 2100 + 0.25 * (f1.rho - f0.rho);
  CHECK(models[1].vp(5, 5) == Approx(std::sqrt((Ksat1 + 4.0 / 3.0 * G) / rho1)).epsilon(1e-12));
  CHECK(models[1].vs(5, 5) == Approx(std::sqrt(G / rho1)).epsilon(1e-12));
  CHECK(models[1].rho(5, 5) == Approx(rho1).epsilon(1e-12));
  // Brine softens as the pressure drops: the saturated rock slows a little.
  CHECK(models[1].vp(5, 5) < 3000.0);
  // With no pressure change the chain returns the baseline.
  for (auto& v : st.steps[1].pp.data) v = 30e6;
  const auto same = rockphys::build_velocity_models(base, st);
  CHECK(same[1].vp(5, 5) == Approx(3000.0).epsilon(1e-12));
}

TEST_CASE("a water flood of an oil sand raises Vp through Wood's fluid and Gassmann", "[rockphys]") {
  auto base = fluid_sand(2800, 1500, 2050, 0.28, rockphys::FluidKind::oil, 343.15);
  base.units[0].fluid.oil_rho0 = 850;
  base.units[0].fluid.sw = 0.2;
  auto st = uniform_state(0, 0, 0, 10e6, 10e6);
  st.region.assign(st.grid.size(), geomech::kReservoir);
  for (auto& step : st.steps)
    for (auto& v : step.pp.data) v = 25e6;
  st.steps[1].sw = 0.8;  // flooded, same pressure
  const auto models = rockphys::build_velocity_models(base, st);
  const auto b = rockphys::batzle_wang_brine(343.15, 25e6, 0.05);
  const auto o = rockphys::batzle_wang_oil(343.15, 25e6, 850);
  auto mix = [&](double sw) {
    const double K = 1.0 / (sw / b.K + (1 - sw) / o.K);  // Wood
    return std::pair<double, double>{K, sw * b.rho + (1 - sw) * o.rho};
  };
  const auto [K0, r0] = mix(0.2);
  const auto [K1, r1] = mix(0.8);
  const double G = 2050.0 * 1500 * 1500, Ksat0 = 2050.0 * 2800 * 2800 - 4.0 / 3.0 * G;
  const double Kdry = rockphys::gassmann_dry(Ksat0, 36e9, K0, 0.28);
  const double rho1 = 2050 + 0.28 * (r1 - r0);
  const double vp1 = std::sqrt((rockphys::gassmann_saturated(Kdry, 36e9, K1, 0.28) + 4.0 / 3.0 * G) / rho1);
  CHECK(models[1].vp(5, 5) == Approx(vp1).epsilon(1e-12));
  CHECK(models[1].vp(5, 5) > 2800.0);  // brine is stiffer than the oil it replaces
  CHECK(models[1].vs(5, 5) < 1500.0);  // and denser: Vs falls
}

namespace {

geomech::GeomechState cracked_state(double e0, double e1) {
  auto st = uniform_state(0, 0, 0, 10e6, 10e6);
  st.steps[0].crack_density = Field(st.grid, "1", e0);
  st.steps[1].crack_density = Field(st.grid, "1", e1);
  return st;
}

}  // namespace

TEST_CASE("new cracks soften a Budiansky-O'Connell unit by the self-consistent ratio", "[rockphys]") {
  auto base = two_layer_base(false);
  base.units[0].stress = rockphys::StressModel::none;
  base.units[0].crack = rockphys::CrackModel::budiansky_oconnell;
  const auto same = rockphys::build_velocity_models(base, cracked_state(0.05, 0.05));
  CHECK(same[1].vp(5, 5) == Approx(2000.0).epsilon(1e-12));  // unchanged crack density: baseline
  const auto m = rockphys::build_velocity_models(base, cracked_state(0.0, 0.1));
  const double rho = 2000, G = rho * 1000 * 1000, K = rho * 2000 * 2000 - 4.0 / 3.0 * G;
  const auto bo = rockphys::budiansky_oconnell_dry(K, G, 0.1, rockphys::CrackForm::self_consistent);
  CHECK(m[1].vp(5, 5) == Approx(std::sqrt((bo.K + 4.0 / 3.0 * bo.G) / rho)).epsilon(1e-12));
  CHECK(m[1].vs(5, 5) == Approx(std::sqrt(bo.G / rho)).epsilon(1e-12));
  CHECK(m[1].c33.data.empty());  // isotropic: no stiffness fields
}

TEST_CASE("Hudson cracks make the unit VTI with a slower vertical P wave", "[rockphys]") {
  auto base = two_layer_base(false);
  base.units[0].stress = rockphys::StressModel::none;
  base.units[0].crack = rockphys::CrackModel::hudson;
  const auto m = rockphys::build_velocity_models(base, cracked_state(0.0, 0.05));
  REQUIRE_FALSE(m[1].c33.data.empty());
  REQUIRE_FALSE(m[0].c33.data.empty());
  CHECK(m[0].c33(5, 5) == Approx(2000.0 * 2000 * 2000).epsilon(1e-12));  // base: isotropic M = rho vp^2
  // Horizontal cracks: C33 drops far more than C11 (dry Hudson, tests/rockphys/test_cracks.cpp).
  CHECK(m[1].c33(5, 5) < m[1].c11(5, 5));
  CHECK(m[1].vp(5, 5) == Approx(std::sqrt(m[1].c33(5, 5) / 2000.0)).epsilon(1e-12));
  CHECK(m[1].vp(5, 5) < 2000.0);
  const double G = 2000.0 * 1000 * 1000, K = 2000.0 * 2000 * 2000 - 4.0 / 3.0 * G;
  const auto h = rockphys::hudson_first_order(K, G, 0.05, 1e-3, 0, 0, rockphys::CrackNormal::x3);
  CHECK(m[1].c33(5, 5) == Approx(h(2, 2)).epsilon(1e-12));
  CHECK(m[1].c55(5, 5) == Approx(h(4, 4)).epsilon(1e-12));
}

TEST_CASE("uniaxial compaction of a Walton pack stiffens C33 more than C11", "[rockphys]") {
  auto base = two_layer_base(true);
  rockphys::UnitRockPhysics& u = base.units[0];
  u.stress = rockphys::StressModel::walton_anisotropic;
  u.K_min = 36.6e9;
  u.G_min = 45e9;
  u.porosity = 0.36;
  u.coordination = 9;
  auto st = uniform_state(0, 0, -1e-3, 10e6, 10e6);  // eps_zz = -1e-3: vertical compaction
  st.region.assign(st.grid.size(), geomech::kReservoir);
  const auto m = rockphys::build_velocity_models(base, st);
  REQUIRE_FALSE(m[1].c33.data.empty());
  const double M = 2000.0 * 2000 * 2000, G = 2000.0 * 1000 * 1000;
  const double e0 = rockphys::walton_hydrostatic_strain(36.6e9, 45e9, 0.36, 9, 10e6);
  const auto C0 = rockphys::walton_anisotropic(36.6e9, 45e9, 0.36, 9, e0, e0, rockphys::WaltonLimit::rough);
  const auto C1 = rockphys::walton_anisotropic(36.6e9, 45e9, 0.36, 9, e0, e0 + 1e-3, rockphys::WaltonLimit::rough);
  CHECK(m[1].c33(5, 5) == Approx(M * C1(2, 2) / C0(2, 2)).epsilon(1e-12));
  CHECK(m[1].c55(5, 5) == Approx(G * C1(4, 4) / C0(4, 4)).epsilon(1e-12));
  CHECK(m[1].c33(5, 5) / M > m[1].c11(5, 5) / M);
  CHECK(m[1].vp(5, 5) > 2000.0);
  // No strain change: the baseline, as an isotropic stiffness.
  const auto same = rockphys::build_velocity_models(base, [&] {
    auto s0 = uniform_state(0, 0, 0, 10e6, 10e6);
    s0.region.assign(s0.grid.size(), geomech::kReservoir);
    return s0;
  }());
  CHECK(same[1].c33(5, 5) == Approx(M).epsilon(1e-12));
  CHECK(same[1].vp(5, 5) == Approx(2000.0).epsilon(1e-12));
}

TEST_CASE("tilted crack sets from the engine's orientation: the sets' stiffness turned by the crack tensor's principal angle", "[rockphys]") {
  // Linear-slip cracks with crack_normal = "cracks": the monitor's cracks of density 0.06 given
  // as the <cos 2 theta>, <sin 2 theta> of two orthogonal sets, normals at phi (density e_a) and
  // phi + 90 deg (e_b): c = (e_a - e_b) / e cos 2 phi, s = (e_a - e_b) / e sin 2 phi. The builder
  // must recover the sets from the crack tensor and give their stiffness, linear_slip_dry(e_a,
  // e_b) in their frame, turned by phi (rotated_xz, itself checked against the tensor rotation in
  // test_cracks.cpp). Round-off only: 1e-10.
  auto base = two_layer_base(false);
  base.units[0].stress = rockphys::StressModel::none;
  base.units[0].crack = rockphys::CrackModel::linear_slip;
  base.units[0].crack_normal_from_engine = true;
  const double rho = 2000, G = rho * 1000 * 1000, K = rho * 2000 * 2000 - 4.0 / 3.0 * G, e = 0.06, deg = 3.14159265358979323846 / 180;
  struct Case {
    double phi_deg, e_a;
  };
  for (const Case cs : {Case{30, 0.06}, Case{50, 0.045}, Case{-20, 0.04}, Case{0, 0.06}}) {
    CAPTURE(cs.phi_deg, cs.e_a);
    const double phi = cs.phi_deg * deg, f = (2 * cs.e_a - e) / e;
    auto st = cracked_state(0.0, e);
    st.steps[0].crack_orientation = st.steps[0].crack_orientation_sin = Field(st.grid, "1", 0.0);
    st.steps[1].crack_orientation = Field(st.grid, "1", f * std::cos(2 * phi));
    st.steps[1].crack_orientation_sin = Field(st.grid, "1", f * std::sin(2 * phi));
    const auto m = rockphys::build_velocity_models(base, st);
    REQUIRE_FALSE(m[1].c15.data.empty());
    const rockphys::Stiffness c = rockphys::rotated_xz(rockphys::linear_slip_dry(K, G, cs.e_a, e - cs.e_a), phi);
    const double scale = c(0, 0);
    CHECK(std::abs(m[1].c11(5, 5) - c(0, 0)) < 1e-10 * scale);
    CHECK(std::abs(m[1].c13(5, 5) - c(0, 2)) < 1e-10 * scale);
    CHECK(std::abs(m[1].c33(5, 5) - c(2, 2)) < 1e-10 * scale);
    CHECK(std::abs(m[1].c55(5, 5) - c(4, 4)) < 1e-10 * scale);
    CHECK(std::abs(m[1].c15(5, 5) - c(0, 4)) < 1e-10 * scale);
    CHECK(std::abs(m[1].c35(5, 5) - c(2, 4)) < 1e-10 * scale);
    if (cs.phi_deg == 0) CHECK((m[1].c15(5, 5) == 0.0 && m[1].c35(5, 5) == 0.0));  // sets along x and z: no tilt
    if (cs.e_a == e) {
      // One set: the qP phase velocity is slowest along its normal (within the 1 deg scan).
      double slowest = 1e30, at = 0;
      for (int a = 0; a < 180; ++a) {
        const double n1 = std::cos(a * deg), n3 = std::sin(a * deg);
        const double c11 = m[1].c11(5, 5), c13 = m[1].c13(5, 5), c33 = m[1].c33(5, 5), c55 = m[1].c55(5, 5), c15 = m[1].c15(5, 5), c35 = m[1].c35(5, 5);
        const double g11 = c11 * n1 * n1 + 2 * c15 * n1 * n3 + c55 * n3 * n3, g33 = c55 * n1 * n1 + 2 * c35 * n1 * n3 + c33 * n3 * n3,
                     g13 = c15 * n1 * n1 + (c13 + c55) * n1 * n3 + c35 * n3 * n3;
        const double qp2 = 0.5 * (g11 + g33 + std::sqrt((g11 - g33) * (g11 - g33) + 4 * g13 * g13));
        if (qp2 < slowest) slowest = qp2, at = a;
      }
      CHECK(std::abs(at - std::fmod(cs.phi_deg + 180, 180)) <= 1);
    }
  }
  // The base (no cracks) has no tilt.
  CHECK(rockphys::build_velocity_models(base, cracked_state(0.0, e))[0].c15(5, 5) == 0.0);
}
