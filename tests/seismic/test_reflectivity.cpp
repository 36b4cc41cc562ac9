#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "core/error.h"
#include "seismic/reflectivity.h"

using namespace fourd;
using seismic::Layer;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180;

// Named tolerances (STYLE.md "Named tolerances"); measured values in brackets. They live here,
// not in seismic_tolerances.h, because this change adds files only.
namespace tol {
// Relative rounding of a closed form of a few dozen flops on O(1) numbers. [<= 2e-16]
constexpr double closed_form = 1e-13;
// |explicit Zoeppritz - 4x4 solve| and |energy sum - 1|: a 4x4 LU with full pivoting on
// entries spanning rho vp^2 ~ 1e10 to vp ~ 1e3, condition ~1e7 at most. [<= 1e-15]
constexpr double scattering_matrix = 1e-11;
// |measured order - 2| of max |Aki-Richards - Zoeppritz| over 0-30 deg, contrasts
// 0.5, 1, 2 %: the next term is O(c^3), a relative shift of ~c in the fitted order. [1.99]
constexpr double linear_error_order = 0.1;
// |measured order - 2| of |Shuey G - d R / d sin^2| at contrasts 1, 2 %. [2.00]
constexpr double gradient_error_order = 0.1;
// 1 + Rpp at theta = pi/2 - 1e-6: Rpp + 1 is O(cos theta) = O(1e-6). [4.4e-7]
constexpr double grazing = 1e-5;
}  // namespace tol

// A pair with contrasts c in vp, 1.5 c in vs and 0.5 c in rho (a typical shale over a
// slightly faster, stiffer rock).
Layer upper_rock() { return {3000, 1500, 2300}; }
Layer lower_rock(double c) { return {3000 * (1 + c), 1500 * (1 + 1.5 * c), 2300 * (1 + 0.5 * c)}; }

double impedance_contrast(const Layer& u, const Layer& l) {
  return (l.rho * l.vp - u.rho * u.vp) / (l.rho * l.vp + u.rho * u.vp);
}

double max_linear_error(double c) {  // max over 0..30 deg of |Aki-Richards - Zoeppritz|
  double worst = 0;
  for (int k = 0; k <= 30; ++k) {
    const double theta = k * deg;
    const double e = std::abs(seismic::aki_richards_pp(upper_rock(), lower_rock(c), theta) -
                              seismic::zoeppritz_pp(upper_rock(), lower_rock(c), theta));
    worst = std::max(worst, e);
  }
  return worst;
}

}  // namespace

TEST_CASE("normal incidence: Zoeppritz is the impedance contrast, the linear forms its "
          "first-order part",
          "[seismic][reflectivity]") {
  for (double c : {0.01, 0.1, 0.32, -0.2}) {
    const Layer u = upper_rock(), l = lower_rock(c);
    const double exact = impedance_contrast(u, l);
    const std::complex<double> z = seismic::zoeppritz_pp(u, l, 0.0);
    CHECK(z.real() == Approx(exact).epsilon(tol::closed_form));
    CHECK(z.imag() == 0.0);
    // Aki-Richards and Shuey share the intercept R0 = (u + v), u = dvp/(2 vp), v = drho/(2 rho)
    // (means); exactly, (I2 - I1)/(I2 + I1) = (u + v)/(1 + u v), so they differ by O(c^3).
    const auto s = seismic::shuey2(u, l, 0.0);
    CHECK(seismic::aki_richards_pp(u, l, 0.0) == Approx(s.R0).epsilon(tol::closed_form));
    CHECK(s.Rpp == s.R0);
    const double uu = (l.vp - u.vp) / (l.vp + u.vp), vv = (l.rho - u.rho) / (l.rho + u.rho);
    CHECK(s.R0 / (1 + uu * vv) == Approx(exact).epsilon(tol::closed_form));
  }
  // [c = 1 %: R0 = 7.468890e-3, exact 7.468797e-3]
  CHECK(std::abs(seismic::shuey2(upper_rock(), lower_rock(0.01), 0).R0 -
                 impedance_contrast(upper_rock(), lower_rock(0.01))) < 1e-6);
}

TEST_CASE("an impedance increase downward gives a positive reflection coefficient",
          "[seismic][reflectivity]") {
  const Layer soft{2500, 1200, 2200}, hard{3500, 2000, 2500};
  CHECK(seismic::zoeppritz_pp(soft, hard, 0).real() > 0);
  CHECK(seismic::aki_richards_pp(soft, hard, 0) > 0);
  CHECK(seismic::shuey2(soft, hard, 0).R0 > 0);
  CHECK(seismic::zoeppritz_pp(hard, soft, 0).real() < 0);
  CHECK(seismic::zoeppritz_pp(hard, soft, 0).real() ==
        Approx(-seismic::zoeppritz_pp(soft, hard, 0).real()).epsilon(tol::closed_form));
  CHECK(seismic::shuey2(hard, soft, 0).R0 < 0);
}

TEST_CASE("identical half-spaces do not reflect at any angle", "[seismic][reflectivity]") {
  const Layer m{3000, 1600, 2400};
  for (int k = 0; k < 90; k += 7) {
    CHECK(std::abs(seismic::zoeppritz_pp(m, m, k * deg)) < 1e-15);
    CHECK(seismic::aki_richards_pp(m, m, k * deg) == 0.0);
    CHECK(seismic::shuey2(m, m, k * deg).Rpp == 0.0);
  }
}

TEST_CASE("the explicit Zoeppritz PP equals the 4x4 boundary-condition solve and the "
          "scattering conserves energy before and past critical angles",
          "[seismic][reflectivity]") {
  // vp2 > vp1: P critical angle asin(2000/3500) = 34.85 deg; vs2 = 2600 > vp1 in the second
  // pair: S critical angle asin(2000/2600) = 50.28 deg, past which only reflections carry energy.
  const Layer u{2000, 1000, 2000};
  for (const Layer& l : {Layer{3500, 2000, 2400}, Layer{4500, 2600, 2500}}) {
    const double theta_p = std::asin(u.vp / l.vp), theta_s = std::asin(u.vp / l.vs);
    for (int k = 0; k < 90; ++k) {
      const double theta = k * deg + 0.1 * deg * (k % 3);  // off the round angles too
      const auto all = seismic::zoeppritz_p_incidence(u, l, theta);
      const std::complex<double> rpp = seismic::zoeppritz_pp(u, l, theta);
      INFO("theta = " << theta / deg << " deg");
      CHECK(std::abs(rpp - all.Rpp) < tol::scattering_matrix);
      const double sum = all.energy_rpp + all.energy_rps + all.energy_tpp + all.energy_tps;
      CHECK(sum == Approx(1.0).margin(tol::scattering_matrix));
      CHECK(std::abs(rpp) < 1.0);  // converted waves take energy: |Rpp| < 1 past critical too
      if (theta > theta_p) {
        CHECK(all.energy_tpp == 0.0);  // evanescent transmitted P carries no vertical flux
        CHECK(std::abs(rpp.imag()) > 0);
      }
      if (theta > theta_s) CHECK(all.energy_rpp + all.energy_rps == Approx(1.0).margin(1e-11));
    }
  }
  // [first pair, 40 deg: Rpp = -0.168918 - 0.531954 i, |Rpp| = 0.5581; energies R_pp 0.3115,
  //  R_ps 0.3272, T_pp 0, T_ps 0.3612]
  const auto at40 = seismic::zoeppritz_p_incidence(u, Layer{3500, 2000, 2400}, 40 * deg);
  CHECK(std::abs(at40.Rpp) == Approx(0.558130).epsilon(1e-5));
}

TEST_CASE("Zoeppritz PP tends to -1 at grazing incidence", "[seismic][reflectivity]") {
  const Layer u{2000, 1000, 2000}, l{3500, 2000, 2400};
  const std::complex<double> r = seismic::zoeppritz_pp(u, l, pi / 2 - 1e-6);
  CHECK(std::abs(r + 1.0) < tol::grazing);
}

TEST_CASE("Aki-Richards meets Zoeppritz at small angles with an error quadratic in the "
          "contrast",
          "[seismic][reflectivity]") {
  // Weak contrasts (0.5, 1, 2 %): fit the order of max |AR - Z| over 0-30 deg.
  const std::vector<double> cs{0.005, 0.01, 0.02};
  std::vector<double> errs;
  for (double c : cs) errs.push_back(max_linear_error(c));
  for (std::size_t i = 1; i < cs.size(); ++i) {
    const double order = std::log(errs[i] / errs[i - 1]) / std::log(cs[i] / cs[i - 1]);
    INFO("c = " << cs[i] << ": error " << errs[i] << ", order " << order);
    CHECK(std::abs(order - 2) < tol::linear_error_order);
  }
  // At 1 % the error is 3.2e-5 (0.32 c^2); a strong 32 % contrast gives 2.9e-2 (0.28 c^2):
  // still ~c^2, three orders of magnitude larger.
  CHECK(errs[1] < 0.5 * 0.01 * 0.01);
  const double strong = max_linear_error(0.32);
  CHECK(strong > 500 * errs[1]);
  CHECK(strong < 0.5 * 0.32 * 0.32);
}

TEST_CASE("Shuey's gradient is the small-angle slope of Aki-Richards and Zoeppritz in "
          "sin^2 theta",
          "[seismic][reflectivity]") {
  // Slope d R / d sin^2(theta) at theta -> 0 by a one-sided difference at 1e-3 rad (the next
  // term is O(sin^2) = 1e-6 relative). Shuey's G is the first-order part of both slopes: the
  // differences fall as c^2.
  auto slope = [](auto r, double c) {
    const double th = 1e-3, s2 = std::sin(th) * std::sin(th);
    return (r(upper_rock(), lower_rock(c), th) - r(upper_rock(), lower_rock(c), 0.0)) / s2;
  };
  auto ar = [](const Layer& u, const Layer& l, double t) {
    return seismic::aki_richards_pp(u, l, t);
  };
  auto zp = [](const Layer& u, const Layer& l, double t) {
    return seismic::zoeppritz_pp(u, l, t).real();
  };
  std::vector<double> d_ar, d_zp;
  for (double c : {0.01, 0.02}) {
    const double G = seismic::shuey2(upper_rock(), lower_rock(c), 0.0).G;
    d_ar.push_back(std::abs(G - slope(ar, c)));
    d_zp.push_back(std::abs(G - slope(zp, c)));
    // [c = 1 %: G = -1.24936e-2, AR slope -1.26188e-2, Zoeppritz slope -1.24685e-2]
    CHECK(std::abs(G - slope(ar, c)) < 2 * c * c);
    CHECK(std::abs(G - slope(zp, c)) < 2 * c * c);
  }
  CHECK(std::abs(std::log2(d_ar[1] / d_ar[0]) - 2) < tol::gradient_error_order);
  CHECK(std::abs(std::log2(d_zp[1] / d_zp[0]) - 2) < tol::gradient_error_order);

  const double theta = 20 * deg;
  const auto s = seismic::shuey2(upper_rock(), lower_rock(0.05), theta);
  CHECK(s.Rpp == Approx(s.R0 + s.G * std::sin(theta) * std::sin(theta)).epsilon(1e-15));
}

TEST_CASE("bad layers and angles are input errors that name the value and the range",
          "[seismic][reflectivity]") {
  const Layer good{3000, 1500, 2300};
  using Catch::Matchers::Contains;
  REQUIRE_THROWS_AS(seismic::zoeppritz_pp(Layer{-3000, 1500, 2300}, good, 0.1), InputError);
  REQUIRE_THROWS_WITH(seismic::zoeppritz_pp(Layer{-3000, 1500, 2300}, good, 0.1),
                      Contains("upper.vp = -3000") && Contains("> 0"));
  REQUIRE_THROWS_WITH(seismic::aki_richards_pp(good, Layer{3000, 0, 2300}, 0.1),
                      Contains("lower.vs = 0") && Contains("fluids"));
  REQUIRE_THROWS_WITH(seismic::shuey2(good, Layer{3000, 1500, std::nan("")}, 0.1),
                      Contains("lower.rho = nan"));
  REQUIRE_THROWS_WITH(seismic::zoeppritz_pp(good, good, -0.1),
                      Contains("theta = -0.1 rad") && Contains("[0, 90) deg"));
  REQUIRE_THROWS_AS(seismic::zoeppritz_pp(good, good, pi / 2), InputError);
  REQUIRE_THROWS_AS(seismic::shuey2(good, good, 100 * deg), InputError);
  REQUIRE_THROWS_AS(seismic::zoeppritz_p_incidence(good, good, std::nan("")), InputError);
  // Aki-Richards past the P critical angle (asin(3000/4000) = 48.6 deg).
  REQUIRE_THROWS_WITH(seismic::aki_richards_pp(good, Layer{4000, 2000, 2400}, 50 * deg),
                      Contains("critical angle") && Contains("zoeppritz_pp"));
  CHECK_NOTHROW(seismic::aki_richards_pp(good, Layer{4000, 2000, 2400}, 48 * deg));
}

TEST_CASE("the liquid-solid coefficient is the impedance contrast at normal incidence and Zoeppritz's limit as the upper vs vanishes", "[seismic][reflectivity]") {
  const Layer sea{1470, 0, 1028}, seabed{2000, 800, 2100};
  CHECK(seismic::liquid_solid_pp(sea, seabed, 0.0).real() == Approx(impedance_contrast(sea, seabed)).epsilon(tol::closed_form));
  // A solid whose shear velocity goes to zero becomes the liquid: Zoeppritz with vs1 = e
  // differs from the liquid-solid form by O(e) (a shear wave of vanishing stiffness), so the
  // difference halves with e, before and past the P critical angle (47.3 deg).
  for (double theta_deg : {10.0, 20.0, 30.0, 40.0, 60.0}) {
    const double theta = theta_deg * deg;
    const std::complex<double> r = seismic::liquid_solid_pp(sea, seabed, theta);
    const double d1 = std::abs(seismic::zoeppritz_pp({sea.vp, 2.0, sea.rho}, seabed, theta) - r);
    const double d2 = std::abs(seismic::zoeppritz_pp({sea.vp, 1.0, sea.rho}, seabed, theta) - r);
    INFO("theta " << theta_deg << " deg: R " << r << ", |Zoeppritz(vs1 = 2, 1 m/s) - R| " << d1 << ", " << d2);
    CHECK(d2 < 2e-3);
    CHECK(d1 / d2 == Approx(2.0).epsilon(0.1));
  }
  // A liquid under the liquid: the acoustic coefficient with the angle's impedances rho / eta.
  const Layer brine{1600, 0, 1100};
  const double th = 25 * deg, p = std::sin(th) / sea.vp;
  const double z1 = sea.rho / std::sqrt(1 / (sea.vp * sea.vp) - p * p), z2 = brine.rho / std::sqrt(1 / (brine.vp * brine.vp) - p * p);
  CHECK(seismic::liquid_solid_pp(sea, brine, th).real() == Approx((z2 - z1) / (z2 + z1)).epsilon(tol::closed_form));
  CHECK_THROWS_AS(seismic::liquid_solid_pp(seabed, sea, th), InputError);
}
