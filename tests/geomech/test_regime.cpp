// Failure criteria (geomech/failure.h) and the analytic failure regimes of thesis §5.2-5.3
// (geomech/regime.h). Reference values: the thesis's own (e_crit 0.24 of Fig 5.5, read from
// a plot: two digits) and an independent re-implementation of (1.82)-(1.83) and (5.1)-(5.7)
// made for this check (quoted to its printed digits).
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "geomech/failure.h"
#include "geomech/regime.h"

using namespace fourd;
using namespace fourd::geomech;

namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double MPa = 1e6;
}  // namespace

TEST_CASE("principal stresses of a rotated state, and the Mohr-Coulomb and tension margins", "[geomech][failure]") {
  const double s1 = 10 * MPa, s2 = 4 * MPa, th = 30 * pi / 180;
  const double c = std::cos(th), s = std::sin(th);
  const PrincipalStress p = principal_stresses(s1 * c * c + s2 * s * s, s1 * s * s + s2 * c * c, (s1 - s2) * s * c);
  CHECK(p.s1 == Approx(s1).epsilon(1e-14));
  CHECK(p.s2 == Approx(s2).epsilon(1e-14));
  CHECK(p.theta == Approx(th).epsilon(1e-14));
  // On the envelope: S = 1 MPa, phi = 30 deg, tan(beta) = tan 60 deg = sqrt 3, s3 = 5 MPa:
  // s1 = 2 sqrt(3) + 15 MPa (5.4).
  const Strength st{1 * MPa, 30 * pi / 180, 0.5 * MPa};
  CHECK(shear_margin(2 * std::sqrt(3.0) * MPa + 15 * MPa, 5 * MPa, st) == Approx(0).margin(1e-6));  // 1e-13 of 20 MPa
  CHECK(failure_mode({2 * std::sqrt(3.0) * MPa + 15.1 * MPa, 5 * MPa, 0}, st) == FailureMode::shear);
  CHECK(failure_mode({1 * MPa, -0.6 * MPa, 0}, st) == FailureMode::tensile);
  CHECK(failure_mode({1 * MPa, -0.4 * MPa, 0}, st) == FailureMode::intact);
  CHECK_THROWS_AS(validate(Strength{1 * MPa, pi / 2, 0}, "test"), InputError);
  CHECK_THROWS_AS(validate(Strength{-1, 0.5, 0}, "test"), InputError);
}

TEST_CASE("the tensile regime (5.3): Fig 5.5's critical aspect ratio and the §5.2.1 test", "[geomech][failure]") {
  RegimeInputs in;
  in.nu = 0.25;
  in.sh0 = 3 * MPa;
  in.sv0 = 8 * MPa;
  in.dp = 7 * MPa;
  const auto roots = critical_aspect_ratios([&](double e) { return regime_at(in, e).f_h; });
  REQUIRE(roots.size() == 1);
  CHECK(std::abs(roots[0] - 0.24) < 0.005);         // the thesis, Fig 5.5, read to two digits
  CHECK(roots[0] == Approx(0.2382).margin(1e-4));   // the independent implementation
  CHECK(regime_at(in, 0.1).f_h > 0);                // e = 0.1 (Gullfaks): no vertical fractures
  CHECK(regime_at(in, 0.5).f_h < 0);
  // §5.2.1: nu = 0.3, sigma'_v 12, sigma'_h 4.5 MPa, dP = +10 MPa, e = 0.1: vertical fractures
  // (f_h < 0, barely), none horizontal (f_v > 0).
  in.nu = 0.3;
  in.sh0 = 4.5 * MPa;
  in.sv0 = 12 * MPa;
  in.dp = 10 * MPa;
  const RegimeState r = regime_at(in, 0.1);
  CHECK(r.gamma_h == Approx(0.53166).margin(1e-5));
  CHECK(r.gamma_v == Approx(0.07954).margin(1e-5));
  CHECK(r.f_h == Approx(-0.0183).margin(1e-4));
  CHECK(r.f_v == Approx(0.2795).margin(1e-4));
  CHECK(r.sh < 0);  // the final horizontal effective stress is tensile: T = 0 fails it
  CHECK(r.mode == FailureMode::tensile);
  // The plane-strain section's coefficients put that critical e at 0.0390 (the spheroid's 0.0509).
  const auto r3 = critical_aspect_ratios([&](double e) { return regime_at(in, e).f_h; });
  REQUIRE(r3.size() == 1);
  CHECK(r3[0] == Approx(0.0509).margin(1e-4));
  in.shape = InclusionShape::elliptic_cylinder;
  const auto r2 = critical_aspect_ratios([&](double e) { return regime_at(in, e).f_h; });
  REQUIRE(r2.size() == 1);
  CHECK(r2[0] == Approx(0.0390).margin(1e-4));
}

TEST_CASE("the shear regime: (5.7) as printed equals Mohr-Coulomb on the final stresses; its critical e", "[geomech][failure]") {
  // §5.3's values: S = 1 MPa, nu = 0.1, tan(beta) = 1.7320 (phi = 30 deg), K0 = 0.2,
  // sigma'_h,ini = 5 MPa, dP = -10 MPa.
  RegimeInputs in;
  in.nu = 0.1;
  in.sh0 = 5 * MPa;
  in.sv0 = 25 * MPa;
  in.dp = -10 * MPa;
  in.strength = {1 * MPa, 30 * pi / 180, 0};
  for (double e : {0.01, 0.05, 0.11, 0.3, 1.0})
    CHECK(thesis_shear_envelope(in, e) == Approx(regime_at(in, e).f_shear).epsilon(1e-12));
  CHECK(regime_at(in, 0.1).f_shear == Approx(-10.11 * MPa).margin(0.01 * MPa));  // independent: -10.11 MPa
  // f rises with e (the thesis: "as e increases the reservoir becomes more stable") and
  // crosses zero at e = 0.768, not the 0.11 the thesis states for these values (its own
  // formula gives 0.768; see docs/geomech.md "Failure regimes").
  const auto roots = critical_aspect_ratios([&](double e) { return regime_at(in, e).f_shear; });
  REQUIRE(roots.size() == 1);
  CHECK(roots[0] == Approx(0.768).margin(1e-3));
  // Stability rises with nu (the thesis: the opposite of the tensile condition).
  RegimeInputs stiffer = in;
  stiffer.nu = 0.3;
  CHECK(regime_at(stiffer, 0.1).f_shear > regime_at(in, 0.1).f_shear);
  // The uniaxial limit e -> 0: gamma_v -> 0, the total vertical stress (the overburden) does not
  // change, so sigma'_v = sigma_v - alpha p grows by -alpha dP, for alpha 1 and 0.8.
  CHECK(regime_at(in, 1e-6).sv == Approx(in.sv0 - in.dp).epsilon(1e-5));
  RegimeInputs soft = in;
  soft.biot = 0.8;
  CHECK(regime_at(soft, 1e-6).sv == Approx(in.sv0 - 0.8 * in.dp).epsilon(1e-5));
  // And laterally: gamma_h -> alpha (1 - 2 nu) / (1 - nu) (uniaxial strain), so sigma'_h
  // changes by (gamma_h - alpha) dP = -alpha nu / (1 - nu) dP = nu / (1 - nu) d sigma'_v.
  CHECK(regime_at(soft, 1e-6).sh == Approx(in.sh0 - 0.8 * 0.1 / 0.9 * in.dp).epsilon(1e-5));
}
