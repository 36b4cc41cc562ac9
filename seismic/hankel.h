#pragma once
// Hankel functions of the second kind, orders 0 and 1, of a complex argument z with
// Re z > 0: H_n^(2)(z) = J_n(z) - i Y_n(z), the outgoing waves exp(-i k r) of the e^{+i w t}
// convention (FFTW's forward transform, X(w) = sum x(t) e^{-i w t}). For the frequency-domain
// Green's functions of attenuating (complex-wavenumber, Im z < 0) media (seismic/viscoelastic.h).
// GSL has Bessel functions of real arguments only; here:
//   |z| < 12: the ascending series (Abramowitz & Stegun 9.1.10, 9.1.11), summed to double
//             precision (largest term about 4e3: about 4 digits lost to cancellation);
//   |z| >= 12: the asymptotic expansion (A&S 9.2.7-9.2.10; DLMF 10.17.4) to its smallest term
//             (relative error below 1e-10 there).
// Accuracy: relative 1e-9 on the real axis (against GSL), 1e-7 or better for -0.2 <= arg z <= 0
// (Q >= 2.5: arg(k r) = -1 / (2 Q) roughly); deeper in the lower half plane the series loses
// about exp(2 |Im z|) to cancellation (J and Y grow there, H^(2) decays).
#include <complex>

namespace fourd::seismic {

std::complex<double> hankel2_0(std::complex<double> z);
std::complex<double> hankel2_1(std::complex<double> z);

}  // namespace fourd::seismic
