#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "core/error.h"
#include "rockphys/cracks.h"
#include "tests/support/tolerances.h"

using namespace fourd;
using namespace fourd::rockphys;
using Catch::Matchers::Contains;

namespace {
constexpr double GPa = 1e9;
constexpr double kPi = 3.14159265358979323846;

// A mineral with nu0 = 1/4 (lambda = mu), for hand-derived values: mu = 10 GPa, K = 5/3 mu.
constexpr double G_quarter = 10.0 * GPa, K_quarter = 50.0 / 3.0 * GPa;
// Quartz-like mineral used by rockphypy's tests (K 37, G 44 GPa, nu0 = 23/310).
constexpr double K_qz = 37.0 * GPa, G_qz = 44.0 * GPa;

// Named tolerances (STYLE.md "Tests").
// Bisection on nu* stops at a 1e-15 bracket; moduli follow to a few ulp times the condition.
constexpr double kBisection = 1e-11;
// Reference values computed by an independent bisection script (Python, double precision),
// quoted to 13 significant digits.
constexpr double kIndependentScript = 1e-11;
// Third-party implementation (rockphypy tests) using c = 9/16 (1 - 2 nu*)/(1 - nu0^2) in the
// saturation quadratic instead of our (1 - nu*^2): the two forms differ by ~1e-5 at e = 0.1.
constexpr double kOtherSaturatedForm = 1e-4;
// RPH's closed-form approximation nu* ~ nu0 (1 - 16 e / 9) against the exact SC root at e = 0.1:
// 0.06 % in K*, 0.02 % in G* (second order in e).
constexpr double kRphApproximation = 1e-3;
// Observed convergence order may deviate from the asymptotic 2 by the next term, O(e).
constexpr double kRateSlack = 0.1;

double poisson(double K, double G) { return (3 * K - 2 * G) / (2 * (3 * K + G)); }

bool symmetric_positive_definite(const Stiffness& C) {
  if (!(C - C.transpose()).isZero(0.0)) return false;
  Eigen::LLT<Stiffness> llt(C);
  return llt.info() == Eigen::Success;
}

Stiffness swap13(const Stiffness& C) {
  const int p[6] = {2, 1, 0, 5, 4, 3};
  Stiffness out;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) out(i, j) = C(p[i], p[j]);
  return out;
}

double max_rel_diff(const Stiffness& A, const Stiffness& B) { return (A - B).cwiseAbs().maxCoeff() / B.cwiseAbs().maxCoeff(); }
}  // namespace

// ---------------------------------------------------------------------------------------------
// Crack density (1.88)

TEST_CASE("crack density (1.88) of circular cracks equals the penny form N a^3 / V", "[rockphys][cracks]") {
  // 1000 pennies of radius 1 cm in 1 m^3: e = 1000 * 1e-6 = 1e-3.
  CHECK(crack_density_penny(1000, 0.01, 1.0) == Approx(1e-3).epsilon(test::kRoundoff));
  const double a = 0.01;
  std::vector<double> areas(1000, kPi * a * a), perimeters(1000, 2 * kPi * a);
  CHECK(crack_density_from_cracks(areas, perimeters, 1.0) == Approx(1e-3).epsilon(test::kRoundoff));
  CHECK(crack_density_from_cracks({}, {}, 1.0) == 0.0);
  CHECK(crack_density_penny(0, 0.01, 1.0) == 0.0);
}

TEST_CASE("crack density (1.88) of square cracks is N s^3 / (2 pi V)", "[rockphys][cracks]") {
  // Hand-derived: A = s^2, P = 4 s, A^2/P = s^3/4, zeta = (2/(pi V)) N s^3/4 = N s^3 / (2 pi V).
  const double s = 0.02;
  std::vector<double> areas(50, s * s), perimeters(50, 4 * s);
  CHECK(crack_density_from_cracks(areas, perimeters, 0.5) ==
        Approx(50 * s * s * s / (2 * kPi * 0.5)).epsilon(test::kRoundoff));
}

TEST_CASE("crack density rejects bad geometry with the value and the allowed range", "[rockphys][cracks]") {
  REQUIRE_THROWS_AS(crack_density_from_cracks({1.0}, {}, 1.0), InputError);
  REQUIRE_THROWS_WITH(crack_density_from_cracks({1.0}, {}, 1.0), Contains("1 areas but 0 perimeters"));
  REQUIRE_THROWS_WITH(crack_density_from_cracks({-1.0}, {4.0}, 1.0), Contains("areas[0] = -1"));
  REQUIRE_THROWS_WITH(crack_density_from_cracks({1.0}, {1.0}, 1.0), Contains("perimeters[0] = 1: must be >= 2 sqrt(pi A)"));
  REQUIRE_THROWS_WITH(crack_density_from_cracks({1.0}, {4.0}, 0.0), Contains("volume = 0: must be finite and > 0"));
  REQUIRE_THROWS_WITH(crack_density_penny(-3, 0.01, 1.0), Contains("n_cracks = -3: must be >= 0"));
  REQUIRE_THROWS_WITH(crack_density_penny(3, 0.0, 1.0), Contains("radius = 0"));
}

// ---------------------------------------------------------------------------------------------
// Budiansky & O'Connell, isotropic

TEST_CASE("zero crack density returns the intact moduli and the intact stiffness", "[rockphys][cracks]") {
  for (auto form : {CrackForm::dilute, CrackForm::self_consistent}) {
    const auto m = budiansky_oconnell_dry(K_qz, G_qz, 0.0, form);
    CHECK(m.K == K_qz);
    CHECK(m.G == G_qz);
    CHECK(m.nu == Approx(poisson(K_qz, G_qz)).epsilon(test::kRoundoff));
  }
  const auto s = budiansky_oconnell_saturated(K_qz, G_qz, 0.0, 2.25 * GPa, 0.01);
  CHECK(s.K == K_qz);
  CHECK(s.G == G_qz);
  const Stiffness C0 = isotropic_stiffness(K_qz, G_qz);
  CHECK(C0(0, 0) == Approx(K_qz + 4.0 / 3.0 * G_qz).epsilon(test::kRoundoff));
  CHECK(C0(0, 1) == Approx(K_qz - 2.0 / 3.0 * G_qz).epsilon(test::kRoundoff));
  CHECK(C0(3, 3) == G_qz);
  for (auto normal : {CrackNormal::x1, CrackNormal::x3}) {
    CHECK(hudson_first_order(K_qz, G_qz, 0.0, 0.01, 0.0, 0.0, normal) == C0);
    CHECK(hudson_first_order(K_qz, G_qz, 0.0, 0.01, 2.25 * GPa, 0.0, normal) == C0);
    CHECK(thesis_aligned_cracks(K_qz, G_qz, 0.0, normal) == C0);
  }
}

TEST_CASE("dilute (1.86)-(1.90) at nu0 = 1/4: Q1 = 10/3, Q2 = 152/105", "[rockphys][cracks]") {
  // Hand-derived: Q1 = 16/9 (15/16)/(1/2) = 10/3; Q2 = 32/45 (3/4)(19/4)/(7/4) = 152/105.
  // At e = 0.1: K* = K0 (1 - 1/3), G* = G0 (1 - 15.2/105).
  const auto m = budiansky_oconnell_dry(K_quarter, G_quarter, 0.1, CrackForm::dilute);
  CHECK(m.K == Approx(K_quarter * 2.0 / 3.0).epsilon(test::kRoundoff));
  CHECK(m.G == Approx(G_quarter * (1 - 15.2 / 105)).epsilon(test::kRoundoff));
  CHECK(m.nu == Approx(poisson(m.K, m.G)).epsilon(test::kRoundoff));
  // The bulk modulus vanishes first, at e = 1/Q1 = 0.3; beyond is an error naming that limit.
  CHECK(budiansky_oconnell_dry(K_quarter, G_quarter, 0.3, CrackForm::dilute).K == Approx(0.0).margin(1e-6 * GPa));
  REQUIRE_THROWS_WITH(budiansky_oconnell_dry(K_quarter, G_quarter, 0.31, CrackForm::dilute),
                      Contains("crack_density = 0.31: must be <= 0.3"));
}

TEST_CASE("self-consistent and dilute agree to first order in e: difference converges at rate 2", "[rockphys][cracks]") {
  const double nu0 = poisson(K_qz, G_qz);
  const double Q1 = 16.0 / 9.0 * (1 - nu0 * nu0) / (1 - 2 * nu0);
  const double Q2 = 32.0 / 45.0 * (1 - nu0) * (5 - nu0) / (2 - nu0);
  // Slope at e -> 0: (K*/K0 - 1)/e -> -Q1, (G*/G0 - 1)/e -> -Q2, error O(e).
  const double e_small = 1e-5;
  const auto sc = budiansky_oconnell_dry(K_qz, G_qz, e_small, CrackForm::self_consistent);
  CHECK((sc.K / K_qz - 1) / e_small == Approx(-Q1).epsilon(1e-4));
  CHECK((sc.G / G_qz - 1) / e_small == Approx(-Q2).epsilon(1e-4));
  // |K_SC - K_dilute| = O(e^2): halve e four times and fit the order.
  std::vector<double> dK, dG;
  for (double e = 0.02; e > 0.001; e /= 2) {
    const auto s = budiansky_oconnell_dry(K_qz, G_qz, e, CrackForm::self_consistent);
    const auto d = budiansky_oconnell_dry(K_qz, G_qz, e, CrackForm::dilute);
    dK.push_back(std::abs(s.K - d.K) / K_qz);
    dG.push_back(std::abs(s.G - d.G) / G_qz);
  }
  for (std::size_t i = 0; i + 1 < dK.size(); ++i) {
    const double rate_K = std::log2(dK[i] / dK[i + 1]);
    const double rate_G = std::log2(dG[i] / dG[i + 1]);
    INFO("halving " << i << ": rate_K = " << rate_K << ", rate_G = " << rate_G);
    CHECK(rate_K + kRateSlack > 2.0);
    CHECK(rate_K - kRateSlack < 2.0);
    CHECK(rate_G + kRateSlack > 2.0);
    CHECK(rate_G - kRateSlack < 2.0);
  }
}

TEST_CASE("self-consistent dry: quartz-like e = 0.1 matches an independent solve and RPH's approximation",
          "[rockphys][cracks]") {
  const auto m = budiansky_oconnell_dry(K_qz, G_qz, 0.1, CrackForm::self_consistent);
  // Independent Python bisection of the same relation: nu* = 0.06201960362212, K* = 29.51966884583,
  // G* = 36.52202713945 GPa.
  CHECK(m.nu == Approx(0.06201960362212).epsilon(kIndependentScript));
  CHECK(m.K == Approx(29.51966884583 * GPa).epsilon(kIndependentScript));
  CHECK(m.G == Approx(36.52202713945 * GPa).epsilon(kIndependentScript));
  // RPH §4.9 approximation nu* ~ nu0 (1 - 16 e/9) = 0.0610036 gives K* = 29.53604, G* = 36.51631 GPa
  // (hand-evaluated; rockphypy's OConnell_Budiansky test lists the same 29.53604499, 36.51631015).
  CHECK(m.K == Approx(29.53604499 * GPa).epsilon(kRphApproximation));
  CHECK(m.G == Approx(36.51631015 * GPa).epsilon(kRphApproximation));
}

TEST_CASE("self-consistent dry: nu* falls to 0 as e -> 9/16, and beyond is an error naming 9/16", "[rockphys][cracks]") {
  double previous_nu = poisson(K_qz, G_qz);
  for (double e : {0.1, 0.3, 0.5, 0.56, 0.5625 - 1e-4, 0.5625 - 1e-7}) {
    const auto m = budiansky_oconnell_dry(K_qz, G_qz, e, CrackForm::self_consistent);
    CHECK(m.nu < previous_nu);
    CHECK(m.nu >= 0.0);
    CHECK(m.K > 0.0);
    CHECK(m.G > 0.0);
    previous_nu = m.nu;
  }
  // nu* is linear in (9/16 - e) near the limit.
  CHECK(budiansky_oconnell_dry(K_qz, G_qz, 0.5625 - 1e-7, CrackForm::self_consistent).nu < 1e-5);
  const auto at_limit = budiansky_oconnell_dry(K_qz, G_qz, 0.5625, CrackForm::self_consistent);
  CHECK(at_limit.nu == 0.0);
  CHECK(at_limit.K == Approx(0.0).margin(test::kRoundoff * K_qz));
  CHECK(at_limit.G == Approx(0.0).margin(test::kRoundoff * G_qz));
  REQUIRE_THROWS_AS(budiansky_oconnell_dry(K_qz, G_qz, 0.57, CrackForm::self_consistent), InputError);
  REQUIRE_THROWS_WITH(budiansky_oconnell_dry(K_qz, G_qz, 0.57, CrackForm::self_consistent),
                      Contains("crack_density = 0.57: must be <= 9/16 = 0.5625"));
  // The same limit for another mineral.
  CHECK(budiansky_oconnell_dry(K_quarter, G_quarter, 0.5625 - 1e-7, CrackForm::self_consistent).nu < 1e-5);
}

TEST_CASE("saturated self-consistent with K_fl = 0 is the dry result, and K_fl -> 0 approaches it", "[rockphys][cracks]") {
  for (double e : {0.02, 0.1, 0.2, 0.35, 0.5}) {
    const auto dry = budiansky_oconnell_dry(K_qz, G_qz, e, CrackForm::self_consistent);
    const auto sat0 = budiansky_oconnell_saturated(K_qz, G_qz, e, 0.0, 0.01);
    CHECK(sat0.K == Approx(dry.K).epsilon(kBisection));
    CHECK(sat0.G == Approx(dry.G).epsilon(kBisection));
    CHECK(sat0.nu == Approx(dry.nu).epsilon(kBisection));
    // The fluid's effect is first order in omega = K_fl / (alpha K0): a tenfold smaller K_fl gives
    // a ~tenfold smaller departure from dry.
    std::vector<double> dK;
    for (double K_fl : {1e5, 1e4, 1e3}) {
      const auto s = budiansky_oconnell_saturated(K_qz, G_qz, e, K_fl, 0.01);
      CHECK(s.K >= dry.K);
      CHECK(s.G >= dry.G);
      dK.push_back((s.K - dry.K) / K_qz);
    }
    INFO("e = " << e << ": dK = " << dK[0] << ", " << dK[1] << ", " << dK[2]);
    CHECK(dK[0] / dK[1] == Approx(10.0).epsilon(0.02));
    CHECK(dK[1] / dK[2] == Approx(10.0).epsilon(0.02));
  }
}

TEST_CASE("saturated self-consistent: quartz with K_fl 2.1 GPa, alpha 0.1, e 0.1", "[rockphys][cracks]") {
  const auto s = budiansky_oconnell_saturated(K_qz, G_qz, 0.1, 2.1 * GPa, 0.1);
  // Independent Python solve of the form in cracks.h: K* = 31.24916539364, G* = 37.30722028231 GPa.
  CHECK(s.K == Approx(31.24916539364 * GPa).epsilon(kIndependentScript));
  CHECK(s.G == Approx(37.30722028231 * GPa).epsilon(kIndependentScript));
  // rockphypy's OConnell_Budiansky_fl test: 31.248892685984856, 37.30710074731592 GPa.
  CHECK(s.K == Approx(31.248892685984856 * GPa).epsilon(kOtherSaturatedForm));
  CHECK(s.G == Approx(37.30710074731592 * GPa).epsilon(kOtherSaturatedForm));
  // Stiffer than dry, softer than the mineral.
  const auto dry = budiansky_oconnell_dry(K_qz, G_qz, 0.1, CrackForm::self_consistent);
  CHECK(s.K > dry.K);
  CHECK(s.G > dry.G);
  CHECK(s.K < K_qz);
  CHECK(s.G < G_qz);
}

TEST_CASE("saturated self-consistent: stiff fluid in thin cracks keeps K near K0 and raises nu*", "[rockphys][cracks]") {
  // omega = K_fl/(alpha K0) = 2.25/(1e-4 * 37) ~ 600: D ~ 1e-3, the bulk modulus barely drops,
  // the shear modulus still loses the 3/(2 - nu*) term, so nu* rises above nu0.
  const auto s = budiansky_oconnell_saturated(K_qz, G_qz, 0.1, 2.25 * GPa, 1e-4);
  CHECK(s.K > 0.99 * K_qz);
  CHECK(s.G < 0.9 * G_qz);
  CHECK(s.nu > poisson(K_qz, G_qz));
}

TEST_CASE("every isotropic and Hudson stiffness is symmetric and positive definite for e in [0, 0.1]",
          "[rockphys][cracks]") {
  for (int i = 0; i <= 10; ++i) {
    const double e = 0.01 * i;
    INFO("e = " << e);
    for (auto form : {CrackForm::dilute, CrackForm::self_consistent}) {
      const auto m = budiansky_oconnell_dry(K_qz, G_qz, e, form);
      CHECK(symmetric_positive_definite(isotropic_stiffness(m.K, m.G)));
    }
    const auto s = budiansky_oconnell_saturated(K_qz, G_qz, e, 2.25 * GPa, 0.01);
    CHECK(symmetric_positive_definite(isotropic_stiffness(s.K, s.G)));
    for (auto normal : {CrackNormal::x1, CrackNormal::x3}) {
      for (double K_mineral : {K_qz, K_quarter, 40.0 * GPa}) {
        const double G_mineral = K_mineral == K_qz ? G_qz : (K_mineral == K_quarter ? G_quarter : 10.0 * GPa);
        CHECK(symmetric_positive_definite(hudson_first_order(K_mineral, G_mineral, e, 0.01, 0.0, 0.0, normal)));
        CHECK(symmetric_positive_definite(
            hudson_first_order(K_mineral, G_mineral, e, 0.01, 2.25 * GPa, 0.0, normal)));
        CHECK(symmetric_positive_definite(thesis_aligned_cracks(K_mineral, G_mineral, e, normal)));
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Hudson, aligned cracks

TEST_CASE("Hudson dry VTI at nu0 = 1/4, mu = 10 GPa, e = 0.05: hand-derived Cij", "[rockphys][cracks]") {
  // lambda = mu: U3 = 4 (3 mu)/(3 (2 mu)) = 2, U1 = 16 (3 mu)/(3 (7 mu)) = 16/7.
  // C33 = 3mu - 9mu e U3 = 21, C11 = 3mu - mu e U3 = 29, C12 = mu - mu e U3 = 9,
  // C13 = mu - 3 mu e U3 = 7, C44 = C55 = mu (1 - e U1) = 62/7, C66 = mu = 10 (GPa).
  const Stiffness C = hudson_first_order(K_quarter, G_quarter, 0.05, 0.01, 0.0, 0.0, CrackNormal::x3);
  const double tol = test::kRoundoff;
  CHECK(C(2, 2) == Approx(21 * GPa).epsilon(tol));
  CHECK(C(0, 0) == Approx(29 * GPa).epsilon(tol));
  CHECK(C(1, 1) == Approx(29 * GPa).epsilon(tol));
  CHECK(C(0, 1) == Approx(9 * GPa).epsilon(tol));
  CHECK(C(0, 2) == Approx(7 * GPa).epsilon(tol));
  CHECK(C(1, 2) == Approx(7 * GPa).epsilon(tol));
  CHECK(C(3, 3) == Approx(62.0 / 7.0 * GPa).epsilon(tol));
  CHECK(C(4, 4) == Approx(62.0 / 7.0 * GPa).epsilon(tol));
  CHECK(C(5, 5) == Approx(10 * GPa).epsilon(tol));
  // Transverse isotropy: C66 = (C11 - C12)/2.
  CHECK(C(5, 5) == Approx((C(0, 0) - C(0, 1)) / 2).epsilon(tol));
}

TEST_CASE("Hudson dry VTI: C33 drops with e, C11 nine times less (nu0 = 1/4), C44 = C55 drop, C66 fixed",
          "[rockphys][cracks]") {
  const Stiffness C0 = isotropic_stiffness(K_quarter, G_quarter);
  Stiffness previous = C0;
  for (double e : {0.02, 0.04, 0.06, 0.08, 0.1}) {
    const Stiffness C = hudson_first_order(K_quarter, G_quarter, e, 0.01, 0.0, 0.0, CrackNormal::x3);
    CHECK(C(2, 2) < previous(2, 2));
    CHECK(C(3, 3) < previous(3, 3));
    CHECK(C(3, 3) == C(4, 4));
    CHECK(C(5, 5) == C0(5, 5));
    // Relative drop of C11 / relative drop of C33 = (lambda / (lambda + 2 mu))^2 = (nu/(1-nu))^2 = 1/9.
    const double drop11 = 1 - C(0, 0) / C0(0, 0), drop33 = 1 - C(2, 2) / C0(2, 2);
    CHECK(drop11 / drop33 == Approx(1.0 / 9.0).epsilon(test::kRoundoff));
    CHECK(drop11 < 0.07);  // "barely": 6.7 % at e = 0.1 while C33 loses 60 %
    previous = C;
  }
}

TEST_CASE("Hudson HTI (normal x1) is the VTI tensor with axes 1 and 3 exchanged", "[rockphys][cracks]") {
  for (double K_incl : {0.0, 2.25 * GPa}) {
    const Stiffness vti = hudson_first_order(K_qz, G_qz, 0.07, 0.02, K_incl, 0.0, CrackNormal::x3);
    const Stiffness hti = hudson_first_order(K_qz, G_qz, 0.07, 0.02, K_incl, 0.0, CrackNormal::x1);
    CHECK(hti == swap13(vti));
    CHECK(hti(0, 0) == vti(2, 2));
    CHECK(hti(2, 2) == vti(0, 0));
    CHECK(hti(3, 3) == vti(5, 5));  // C44 of HTI (plane 23, containing no normal) is unchanged
    CHECK(hti(5, 5) == vti(3, 3));
  }
}

TEST_CASE("Hudson dry first-order correction averaged over orientations is the dilute (1.89), (1.90)",
          "[rockphys][cracks]") {
  // Isotropic projection of a stiffness tensor: K = C_iijj / 9, G = (3 C_ijij - C_iijj) / 30.
  // For randomly oriented cracks the first-order corrections add, so the orientation average of
  // Hudson's C1 must reproduce -K0 Q1 e and -G0 Q2 e (Budiansky & O'Connell dilute limit).
  for (double nu_target : {0.1, 0.25, 0.4}) {
    const double G0 = 10 * GPa, K0 = G0 * 2 * (1 + nu_target) / (3 * (1 - 2 * nu_target));
    const double e = 0.05;
    const Stiffness C1 = hudson_first_order(K0, G0, e, 0.01, 0.0, 0.0, CrackNormal::x3) - isotropic_stiffness(K0, G0);
    double iijj = 0, ijij = 0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) iijj += C1(i, j);
      ijij += C1(i, i) + 2 * C1(i + 3, i + 3);
    }
    const auto dilute = budiansky_oconnell_dry(K0, G0, e, CrackForm::dilute);
    CHECK(iijj / 9 == Approx(dilute.K - K0).epsilon(1e-10));
    CHECK((3 * ijij - iijj) / 30 == Approx(dilute.G - G0).epsilon(1e-10));
  }
}

TEST_CASE("Hudson water-filled cracks: C33 correction shrinks by 1/(1 + kappa), C44 stays dry", "[rockphys][cracks]") {
  // nu0 = 1/4, mu = 10 GPa, alpha = 0.01, K' = 2.25 GPa: kappa = K' (lambda + 2mu)/(pi alpha mu (lambda + mu))
  // = 2.25 * 30 / (pi 0.01 * 10 * 20) = 67.5 / (2 pi); dC33 = -(9mu e U3dry)/(1 + kappa) = -9/(1 + kappa) GPa at e = 0.05.
  const double kappa = 67.5 / (2 * kPi);
  const Stiffness wet = hudson_first_order(K_quarter, G_quarter, 0.05, 0.01, 2.25 * GPa, 0.0, CrackNormal::x3);
  const Stiffness dry = hudson_first_order(K_quarter, G_quarter, 0.05, 0.01, 0.0, 0.0, CrackNormal::x3);
  CHECK(wet(2, 2) == Approx((30 - 9 / (1 + kappa)) * GPa).epsilon(test::kRoundoff));
  CHECK(wet(3, 3) == dry(3, 3));
  CHECK(wet(5, 5) == dry(5, 5));
  // A solid fill with shear stiffness also shrinks the shear correction: M > 0.
  const Stiffness solid = hudson_first_order(K_quarter, G_quarter, 0.05, 0.01, 2.25 * GPa, 1 * GPa, CrackNormal::x3);
  CHECK(solid(3, 3) > dry(3, 3));
  CHECK(solid(2, 2) > wet(2, 2));
}

// ---------------------------------------------------------------------------------------------
// Thesis (1.91)-(1.95)

TEST_CASE("thesis (1.91)-(1.95) equals Hudson dry first order at e = 3 zeta / 16", "[rockphys][cracks]") {
  for (double nu_target : {0.05, 0.25, 0.4}) {
    const double G0 = 10 * GPa, K0 = G0 * 2 * (1 + nu_target) / (3 * (1 - 2 * nu_target));
    for (auto normal : {CrackNormal::x1, CrackNormal::x3}) {
      const double zeta = 0.2;
      const Stiffness thesis = thesis_aligned_cracks(K0, G0, zeta, normal);
      const Stiffness hudson = hudson_first_order(K0, G0, 3 * zeta / 16, 0.01, 0.0, 0.0, normal);
      CHECK(max_rel_diff(thesis, hudson) < test::kRoundoff);
    }
  }
  // Hand-derived at nu0 = 1/4: Q33 = (9/16)/(1/2) = 9/8, so C33 = 30 (1 - 9/8 * 0.2) = 23.25 GPa.
  CHECK(thesis_aligned_cracks(K_quarter, G_quarter, 0.2, CrackNormal::x3)(2, 2) ==
        Approx(23.25 * GPa).epsilon(test::kRoundoff));
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST_CASE("bad mineral moduli name both moduli and the Poisson's ratio range", "[rockphys][cracks]") {
  REQUIRE_THROWS_AS(budiansky_oconnell_dry(-1 * GPa, G_qz, 0.1, CrackForm::dilute), InputError);
  REQUIRE_THROWS_WITH(budiansky_oconnell_dry(-1 * GPa, G_qz, 0.1, CrackForm::dilute),
                      Contains("K0 = -1000000000") && Contains("nu0") && Contains("(-1, 0.5)"));
  REQUIRE_THROWS_WITH(budiansky_oconnell_saturated(K_qz, 0.0, 0.1, 1 * GPa, 0.01), Contains("G0 = 0"));
  REQUIRE_THROWS_WITH(hudson_first_order(0.0, G_qz, 0.1, 0.01, 0, 0, CrackNormal::x3), Contains("(-1, 0.5)"));
  REQUIRE_THROWS_WITH(thesis_aligned_cracks(K_qz, -G_qz, 0.1, CrackNormal::x3), Contains("(-1, 0.5)"));
  REQUIRE_THROWS_WITH(isotropic_stiffness(K_qz, 0.0), Contains("G = 0"));
  // Self-consistent forms need nu0 > 0: K0 = 1, G0 = 2 GPa gives nu0 = -0.1.
  REQUIRE_THROWS_WITH(budiansky_oconnell_dry(1 * GPa, 2 * GPa, 0.1, CrackForm::self_consistent),
                      Contains("nu0 = -0.1") && Contains("(0, 0.5)"));
  CHECK_NOTHROW(budiansky_oconnell_dry(1 * GPa, 2 * GPa, 0.1, CrackForm::dilute));
}

TEST_CASE("negative crack density and non-positive aspect ratio are errors with the value and range",
          "[rockphys][cracks]") {
  for (auto form : {CrackForm::dilute, CrackForm::self_consistent}) {
    REQUIRE_THROWS_WITH(budiansky_oconnell_dry(K_qz, G_qz, -0.1, form), Contains("crack_density = -0.1: must be finite and >= 0"));
  }
  REQUIRE_THROWS_WITH(budiansky_oconnell_saturated(K_qz, G_qz, -0.1, 1 * GPa, 0.01), Contains("crack_density = -0.1"));
  REQUIRE_THROWS_WITH(hudson_first_order(K_qz, G_qz, -0.1, 0.01, 0, 0, CrackNormal::x3), Contains("crack_density = -0.1"));
  REQUIRE_THROWS_WITH(thesis_aligned_cracks(K_qz, G_qz, -0.1, CrackNormal::x1), Contains("crack_density = -0.1"));
  REQUIRE_THROWS_WITH(budiansky_oconnell_saturated(K_qz, G_qz, 0.1, 1 * GPa, 0.0), Contains("aspect_ratio = 0: must be in (0, 1]"));
  REQUIRE_THROWS_WITH(budiansky_oconnell_saturated(K_qz, G_qz, 0.1, 1 * GPa, -0.01), Contains("aspect_ratio = -0.01"));
  REQUIRE_THROWS_WITH(hudson_first_order(K_qz, G_qz, 0.1, 0.0, 0, 0, CrackNormal::x3), Contains("aspect_ratio = 0"));
  REQUIRE_THROWS_WITH(budiansky_oconnell_saturated(K_qz, G_qz, 0.1, -1.0, 0.01), Contains("K_fl = -1"));
  REQUIRE_THROWS_WITH(hudson_first_order(K_qz, G_qz, 0.1, 0.01, -1.0, 0, CrackNormal::x3), Contains("K_incl = -1"));
  REQUIRE_THROWS_WITH(hudson_first_order(K_qz, G_qz, 0.1, 0.01, 0, -1.0, CrackNormal::x3), Contains("G_incl = -1"));
}

TEST_CASE("first-order Hudson beyond its range (not positive definite) is an error naming the crack density",
          "[rockphys][cracks]") {
  // nu0 = 1/4: C33 = 3 mu (1 - 6 e) turns negative at e = 1/6.
  REQUIRE_THROWS_WITH(hudson_first_order(K_quarter, G_quarter, 0.2, 0.01, 0, 0, CrackNormal::x3),
                      Contains("crack_density = 0.2") && Contains("not positive definite"));
  REQUIRE_THROWS_WITH(thesis_aligned_cracks(K_quarter, G_quarter, 1.0, CrackNormal::x1),
                      Contains("crack_density = 1") && Contains("not positive definite"));
  // Saturated SC: too many cracks for the dry-like limit.
  REQUIRE_THROWS_WITH(budiansky_oconnell_saturated(K_qz, G_qz, 0.6, 0.0, 0.01), Contains("crack_density = 0.6"));
}

TEST_CASE("linear-slip cracks are Hudson's to first order and stay positive definite where Hudson's first order does not", "[rockphys]") {
  // Quartz-like rock: K 37 GPa, G 44 GPa. The difference from hudson_first_order is second
  // order: relative to the first-order change it is about ||C0 dS|| = e U3 P / mu (2.7 % at
  // e = 0.005 here; measured 2.5 %), and it halves when e halves (ratio 0.5 within 5 %).
  const double K = 37e9, G = 44e9, lambda = K - 2 * G / 3, P = lambda + 2 * G, U3 = 4 * P / (3 * (lambda + G));
  for (auto normal : {rockphys::CrackNormal::x3, rockphys::CrackNormal::x1}) {
    auto relative = [&](double e) {
      const rockphys::Stiffness h = rockphys::hudson_first_order(K, G, e, 0.01, 0.0, 0.0, normal);
      const rockphys::Stiffness l = normal == rockphys::CrackNormal::x3 ? rockphys::linear_slip_dry(K, G, 0, e) : rockphys::linear_slip_dry(K, G, e, 0);
      return (l - h).norm() / (h - rockphys::isotropic_stiffness(K, G)).norm();
    };
    const double r1 = relative(0.005), r2 = relative(0.0025);
    CAPTURE(r1, r2);
    CHECK(r1 < 0.005 * U3 * P / G);
    CHECK(r2 / r1 == Approx(0.5).epsilon(0.05));
  }
  // At e = 0.3 (beyond Hudson's ~0.1) the linear slip's stiffness is positive definite and softer
  // than at 0.15; Hudson's first order is refused there.
  const rockphys::Stiffness a = rockphys::linear_slip_dry(K, G, 0, 0.15), b = rockphys::linear_slip_dry(K, G, 0, 0.3);
  CHECK(symmetric_positive_definite(b));
  CHECK(b(2, 2) < a(2, 2));
  CHECK(b(4, 4) < a(4, 4));
  CHECK(b(0, 0) < rockphys::isotropic_stiffness(K, G)(0, 0));  // C11 softens through C13's coupling
  CHECK_THROWS_AS(rockphys::hudson_first_order(K, G, 0.3, 0.01, 0.0, 0.0, rockphys::CrackNormal::x3), InputError);
  // Vertical cracks (normal x1): C11 < C33 (HTI); horizontal: C33 < C11 (VTI).
  const rockphys::Stiffness v = rockphys::linear_slip_dry(K, G, 0.2, 0), hz = rockphys::linear_slip_dry(K, G, 0, 0.2);
  CHECK(v(0, 0) < v(2, 2));
  CHECK(hz(2, 2) < hz(0, 0));
  CHECK(v(0, 0) == Approx(hz(2, 2)).epsilon(1e-12));  // the same set, turned
  const rockphys::Stiffness both = rockphys::linear_slip_dry(K, G, 0.1, 0.1);
  CHECK(both(0, 0) < rockphys::linear_slip_dry(K, G, 0, 0.1)(0, 0));
  CHECK(both(2, 2) < rockphys::linear_slip_dry(K, G, 0.1, 0)(2, 2));
}

namespace {

// The fourth-order tensor c_ijkl of a Voigt stiffness (11 22 33 23 13 12, C44 = mu), turned
// index by index, c'_ijkl = a_ip a_jq a_kr a_ls c_pqrs: an implementation independent of the
// Bond matrix rotated_xz uses.
Stiffness tensor_rotated(const Stiffness& C, double phi) {
  const int voigt[3][3] = {{0, 5, 4}, {5, 1, 3}, {4, 3, 2}};
  const double c = std::cos(phi), s = std::sin(phi);
  const double a[3][3] = {{c, 0, -s}, {0, 1, 0}, {s, 0, c}};
  double t[3][3][3][3], u[3][3][3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) t[i][j][k][l] = C(voigt[i][j], voigt[k][l]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          for (int p = 0; p < 3; ++p)
            for (int q = 0; q < 3; ++q)
              for (int r = 0; r < 3; ++r)
                for (int v = 0; v < 3; ++v) u[i][j][k][l] += a[i][p] * a[j][q] * a[k][r] * a[l][v] * t[p][q][r][v];
  Stiffness out;
  const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
  for (int m = 0; m < 6; ++m)
    for (int n = 0; n < 6; ++n) out(m, n) = u[pairs[m][0]][pairs[m][1]][pairs[n][0]][pairs[n][1]];
  return out;
}

}  // namespace

TEST_CASE("a stiffness turned in the x-z plane: Bond's matrix is the tensor rotation, isotropy is kept, HTI turned 90 deg is VTI", "[rockphys][cracks]") {
  const double K = 20 * GPa, G = 12 * GPa;
  const Stiffness hti = hudson_first_order(K, G, 0.08, 1e-3, 0, 0, CrackNormal::x1);
  const Stiffness vti = hudson_first_order(K, G, 0.08, 1e-3, 0, 0, CrackNormal::x3);
  const double scale = hti.cwiseAbs().maxCoeff();
  // Against the tensor rotation at several angles: round-off only (about 10 operations deep).
  for (double deg : {-60.0, 15.0, 30.0, 45.0, 80.0}) {
    CAPTURE(deg);
    const Stiffness a = rotated_xz(hti, deg * kPi / 180), b = tensor_rotated(hti, deg * kPi / 180);
    CHECK((a - b).cwiseAbs().maxCoeff() < 1e-13 * scale);
    // A tilt couples the normal stresses to the x-z shear.
    CHECK(std::abs(a(0, 4)) > 1e-3 * scale);
    CHECK(std::abs(a(2, 4)) > 1e-3 * scale);
    // The compliance turns consistently.
    const Stiffness s = rotated_xz_compliance(hti.inverse(), deg * kPi / 180);
    CHECK((s.inverse() - a).cwiseAbs().maxCoeff() < 1e-11 * scale);
  }
  const Stiffness iso = isotropic_stiffness(K, G);
  CHECK((rotated_xz(iso, 0.7) - iso).cwiseAbs().maxCoeff() < 1e-13 * iso.cwiseAbs().maxCoeff());
  // The normal x1 turned by 90 deg (toward +x3) is the normal x3.
  CHECK((rotated_xz(hti, kPi / 2) - vti).cwiseAbs().maxCoeff() < 1e-12 * scale);
  // The qP velocity along the turned normal is the one along the unturned normal (rho 1).
  const double phi = 0.5, n1 = std::cos(phi), n3 = std::sin(phi);
  const Stiffness t = rotated_xz(hti, phi);
  const double g11 = t(0, 0) * n1 * n1 + 2 * t(0, 4) * n1 * n3 + t(4, 4) * n3 * n3, g33 = t(4, 4) * n1 * n1 + 2 * t(2, 4) * n1 * n3 + t(2, 2) * n3 * n3,
               g13 = t(0, 4) * n1 * n1 + (t(0, 2) + t(4, 4)) * n1 * n3 + t(2, 4) * n3 * n3;
  const double qp2 = 0.5 * (g11 + g33 + std::sqrt((g11 - g33) * (g11 - g33) + 4 * g13 * g13));
  CHECK(qp2 == Approx(hti(0, 0)).epsilon(1e-12));
}
