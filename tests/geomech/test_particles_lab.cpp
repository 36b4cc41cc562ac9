// Laboratory tests on the particle engine's bonded rock (geomech/particles_lab.h).
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "geomech/particles_lab.h"

using namespace fourd::geomech::particles;

namespace {

// The Table 2.1 packing's kn, ks (E 35.07 GPa, nu 0.125 plane strain), bonds of 5 and 10 MPa.
BondedRock table_2_1_rock() {
  const HexagonalStiffness k = hexagonal_stiffness(35.07403e9, 0.125, 1800);
  BondedRock r;
  r.kn = k.kn, r.ks = k.ks, r.density = k.density, r.friction = std::tan(30 * 3.14159265358979323846 / 180);
  r.tensile[0] = r.tensile[1] = 5e6;
  r.shear[0] = r.shear[1] = 10e6;
  return r;
}

// The confined test's slope over its first increments (no bond broken yet).
double confined_slope(const BondedRock& r, long columns) {
  LabOptions o;
  o.columns = columns;
  o.rows = 2 * columns;
  o.max_steps = 6;
  const LabCurve c = biaxial_strength_test(r, 5e6, o);
  REQUIRE(c.strain.size() == 6);
  REQUIRE(c.broken.back() == c.broken.front());
  return (c.stress.back() - c.stress.front()) / (c.strain.back() - c.strain.front());
}

}  // namespace

TEST_CASE("the hexagonal packing's stiffness from E, nu is (3.15)-(3.17), refused beyond nu = 1/4", "[geomech]") {
  const HexagonalStiffness k = hexagonal_stiffness(35.07403e9, 0.125, 1800);
  // Table 2.1: kn = 24e9, ks = 12e9 N/m give E = 35.07403 GPa, nu = 0.125 (the scene's comment)
  CHECK(k.kn == Approx(24e9).epsilon(1e-6));
  CHECK(k.ks == Approx(12e9).epsilon(1e-6));
  CHECK(k.density == Approx(1800 / (3.14159265358979323846 / (2 * std::sqrt(3.0)))).epsilon(1e-12));
  CHECK_THROWS_AS(hexagonal_stiffness(10e9, 0.3, 2000), fourd::InputError);
}

TEST_CASE("a confined biaxial test's initial slope is the packing's (3.22), whatever the cell's size", "[geomech]") {
  // Every contact stays compressed under the confinement, so contact springs and bonds both act:
  // the periodic cell is the lattice of (3.22), E = 2 sqrt3 kn (kn + ks) / (3 kn + ks), with no
  // boundary layer. Left: the finite strain (1e-4 of the increments on 2e-4 of confinement,
  // relative 1e-4), the lateral servo's tolerance (1e-3 of 5 MPa on 0.6 MPa of axial change,
  // times nu_2D = 1/7: 1e-3) and the relaxation's: within 2e-3, at 6 and at 12 disks across.
  const BondedRock r = table_2_1_rock();
  const double E = 2 * std::sqrt(3.0) * r.kn * (r.kn + r.ks) / (3 * r.kn + r.ks);
  for (long columns : {6L, 12L}) {
    INFO(columns << " columns");
    CHECK(confined_slope(r, columns) == Approx(E).epsilon(2e-3));
  }
}

TEST_CASE("the unconfined tests scale with the bonds' strengths; a Brazilian disk splits along its loaded diameter "
          "(Fig 3.18)",
          "[geomech]") {
  LabOptions o;
  o.columns = 10, o.rows = 24, o.brazilian_diameter = 12;
  BondedRock r = table_2_1_rock();
  r.tensile[0] = 4e6, r.tensile[1] = 6e6, r.shear[0] = 8e6, r.shear[1] = 12e6;  // drawn per bond
  BondedRock half = r;
  for (int i = 0; i < 2; ++i) half.tensile[i] *= 0.5, half.shear[i] *= 0.5;
  const LabCurve b = brazilian_test(r, o), b_half = brazilian_test(half, o);
  const LabCurve u = biaxial_strength_test(r, 0, o), u_half = biaxial_strength_test(half, 0, o);
  // Linear springs and bonds, Coulomb friction and a strain step in proportion to the strength:
  // every force scales with the strengths but for the geometry's own nonlinearity (strains of
  // 1.5e-3 at the peak turn the contacts' normals by as much) and the neighbour lists' rebuilds
  // (an absolute skin: the masses are re-scaled at other points of the path): within 1 %
  CHECK(b_half.peak == Approx(0.5 * b.peak).epsilon(0.01));
  CHECK(u_half.peak == Approx(0.5 * u.peak).epsilon(0.01));
  CHECK(b.failed);
  CHECK(u.failed);
  // T = F_p / (pi R_s) (3.48) of a few MPa for 5 MPa bonds, the UCS several times it
  CHECK(b.peak > 0.5 * r.tensile[0]);
  CHECK(b.peak < 4 * r.tensile[0]);
  CHECK(u.peak > 2 * b.peak);
  // the Brazilian test's cracks: tensile, along the loaded (vertical) diameter
  REQUIRE(!b.crack_x.empty());
  long central = 0;
  for (std::size_t k = 0; k < b.crack_x.size(); ++k) {
    CHECK(b.crack_mode[k] == 1);
    if (std::fabs(b.crack_x[k] - b.centre_x) < 0.25 * static_cast<double>(o.brazilian_diameter) * o.radius) ++central;
  }
  CHECK(static_cast<double>(central) >= 2.0 / 3.0 * static_cast<double>(b.crack_x.size()));
}

TEST_CASE("the Mohr-Coulomb line through biaxial peaks gives back S and phi", "[geomech]") {
  const double S = 10e6, phi = 30 * 3.14159265358979323846 / 180;
  const double q = (1 + std::sin(phi)) / (1 - std::sin(phi)), ucs = 2 * S * std::cos(phi) / (1 - std::sin(phi));
  const std::vector<double> s3 = {5e6, 10e6, 20e6, 40e6};
  std::vector<double> s1;
  for (double s : s3) s1.push_back(ucs + q * s);
  s1[1] += 1e6, s1[2] -= 1e6;  // residuals of +-1 MPa, symmetric about the mean confinement's
  const MohrCoulombFit f = fit_mohr_coulomb(s3, s1);
  CHECK(f.worst_residual > 0.5e6);
  const MohrCoulombFit exact = fit_mohr_coulomb({5e6, 40e6}, {ucs + q * 5e6, ucs + q * 40e6});
  CHECK(exact.cohesion == Approx(S).epsilon(1e-12));
  CHECK(exact.friction_angle == Approx(phi).epsilon(1e-12));
  CHECK(exact.ucs == Approx(ucs).epsilon(1e-12));
  CHECK_THROWS_AS(fit_mohr_coulomb({5e6, 5e6}, {1e7, 2e7}), fourd::InputError);
  CHECK_THROWS_AS(fit_mohr_coulomb({5e6}, {1e7}), fourd::InputError);
}

TEST_CASE("the lab refuses strengths and options out of range", "[geomech]") {
  BondedRock r = table_2_1_rock();
  LabOptions o;
  r.tensile[0] = 0;
  CHECK_THROWS_WITH(brazilian_test(r, o), Catch::Matchers::Contains("need 0 < low <= high"));
  r = table_2_1_rock();
  CHECK_THROWS_WITH(biaxial_strength_test(r, -1e6, o), Catch::Matchers::Contains("must be >= 0"));
  CHECK_THROWS_WITH(calibrate_loose_packing(-1, 0.1, {}), Catch::Matchers::Contains("need E > 0"));
  LoosePackingOptions lo;
  lo.ratios = {0.5};
  CHECK_THROWS_WITH(calibrate_loose_packing(1e10, 0.1, lo), Catch::Matchers::Contains("at least two ks / kn ratios"));
  o.failure_fraction = 0;
  CHECK_THROWS_WITH(biaxial_strength_test(r, 0, o), Catch::Matchers::Contains("failure_fraction = 0: allowed in (0, 1]"));
}
