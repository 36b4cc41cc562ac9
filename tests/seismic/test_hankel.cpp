// Hankel functions of complex argument (seismic/hankel.h) against GSL on the real axis and
// reference values off it, H0' = -H1, and continuity where the series hands over to the
// asymptotic expansion.
#include <catch2/catch.hpp>

#include <gsl/gsl_sf_bessel.h>

#include <cmath>
#include <complex>

#include "seismic/hankel.h"

using namespace fourd;
using cd = std::complex<double>;

TEST_CASE("H0 and H1 of the second kind match GSL's J and Y on the real axis", "[seismic][hankel]") {
  for (double x : {0.05, 0.5, 1.0, 3.7, 8.0, 11.9, 12.1, 20.0, 55.5, 300.0}) {
    INFO("x = " << x);
    const cd h0 = seismic::hankel2_0(x), h1 = seismic::hankel2_1(x);
    const double j0 = gsl_sf_bessel_J0(x), y0 = gsl_sf_bessel_Y0(x), j1 = gsl_sf_bessel_J1(x), y1 = gsl_sf_bessel_Y1(x);
    // 1e-9 of the modulus: the series loses about 4 digits to cancellation at |z| near 12.
    CHECK(std::abs(h0 - cd(j0, -y0)) < 1e-9 * std::abs(h0));
    CHECK(std::abs(h1 - cd(j1, -y1)) < 1e-9 * std::abs(h1));
  }
}

TEST_CASE("H0 and H1 of complex argument obey H0' = -H1 and are continuous at the series' hand-over", "[seismic][hankel]") {
  // Along rays into the lower half plane (attenuating waves: arg z = -1 / (2 Q) for Q >= 2),
  // d/dz H0^(2) = -H1^(2) by a central difference (step 1e-5 |z|: truncation 2e-9).
  for (double arg : {0.0, -0.02, -0.2}) {
    for (double r : {2.0, 11.99, 12.01, 40.0}) {
      const cd z = std::polar(r, arg);
      INFO("z = " << z);
      const double h = 1e-5 * r;
      const cd d = (seismic::hankel2_0(z + h) - seismic::hankel2_0(z - h)) / (2 * h);
      CHECK(std::abs(d + seismic::hankel2_1(z)) < 1e-7 * std::abs(seismic::hankel2_1(z)));
    }
    // Across |z| = 12 (series below, asymptotic above): the difference quotient over a step
    // that straddles it; a jump of 1e-9 |H| would show as 5e-7 of it, the step's truncation is
    // 2e-7.
    const cd z = std::polar(12.0, arg);
    const double h = 1e-3;
    const cd d = (seismic::hankel2_0(z + h) - seismic::hankel2_0(z - h)) / (2 * h);
    CHECK(std::abs(d + seismic::hankel2_1(z)) < 4e-7 * std::abs(seismic::hankel2_1(z)));
  }
}

TEST_CASE("H0 and H1 of the second kind off the real axis match reference values", "[seismic][hankel]") {
  // mpmath 1.x hankel2 at 20 digits (the series below |z| = 12, the asymptotic expansion above).
  struct Ref {
    cd z, h0, h1;
  };
  const Ref refs[] = {
      {{5.0, -0.5}, {-0.11622886689603916845, 0.18074028884858600739}, {-0.19462455803769212813, -0.10030606038527643326}},
      {{11.0, -0.2}, {-0.14136608702267546797, 0.13692469481677519282}, {-0.14358222447456785021, -0.13542201052292640394}},
      {{20.0, -2.0}, {0.02292671644428990608, -0.0073203397878299813266}, {0.0079064027325827294544, 0.022809646851484393855}},
  };
  for (const Ref& r : refs) {
    INFO("z = " << r.z);
    CHECK(std::abs(seismic::hankel2_0(r.z) - r.h0) < 1e-9 * std::abs(r.h0));
    CHECK(std::abs(seismic::hankel2_1(r.z) - r.h1) < 1e-9 * std::abs(r.h1));
  }
}
