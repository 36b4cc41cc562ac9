#pragma once
// Analytic responses of homogeneous 2D media, the references of the FD solvers' tests and
// validation cases (docs/validation.md).
//
// Elastic full space, line force F(t) e_j (N/m) at the origin, plane strain: in the frequency
// domain (time dependence exp(-i omega t)) the displacement is u_i = G_ij F_j with
//   G_ij = g_s delta_ij / mu + d_i d_j (g_s - g_p) / (rho omega^2),                     (1)
// g_c = (i/4) H0^(1)(k_c r) the 2D Helmholtz Green's function (lap g + k^2 g = -delta),
// k_p = omega / vp, k_s = omega / vs; (1) solves rho omega^2 u + (lambda + mu) grad div u
// + mu lap u = -F delta (direct substitution; the 2D form of Aki & Richards 2002 eq. 4.23, near
// field included). With gamma = x / r,
//   d_i d_j H0(k r) = -k^2 (H0 - H1 / (k r)) gamma_i gamma_j - (k / r) H1 (delta_ij - gamma_i gamma_j).
// The traces are synthesised by a discrete Fourier sum over the wavelet's band (up to f_max),
// with the record padded eightfold against wrap-around of the 2D response's slow tail.
#include <complex>
#include <functional>
#include <vector>

namespace fourd::seismic {

struct VelocityTraces {
  std::vector<double> vx, vz;  // m/s, sample n at t = n dt
};

// Particle velocity at the offset (x, z) (m, z down) from a line force along x (along_x) or z
// whose time function is force(t) (N/m), in a medium of vp, vs (m/s, vs > 0) and rho (kg/m^3);
// n samples at dt; frequencies above f_max (Hz) left out (the wavelet must be negligible there).
VelocityTraces elastic_line_force(double vp, double vs, double rho, bool along_x, double x, double z,
                                  const std::function<double(double)>& force, double dt, int n, double f_max);

// The same in a viscoelastic medium (the correspondence principle): complex velocities
// c(omega) = sqrt(M(omega) / rho) of the exp(-i omega t) convention (Im c <= 0: waves that decay
// as they travel), e.g. from seismic/viscoelastic.h's modulus. H0, H1 of complex argument from
// seismic/hankel.h.
VelocityTraces viscoelastic_line_force(const std::function<std::complex<double>(double)>& vp,
                                       const std::function<std::complex<double>(double)>& vs, double rho, bool along_x, double x,
                                       double z, const std::function<double(double)>& force, double dt, int n, double f_max);

// Pressure (Pa) at distance r (m) from an explosion M0(t) = moment(t) (N m/m, sigma = c : e -
// M0 I delta) in a fluid of complex velocity vp(omega) (as above; a real one for no
// attenuation): (lap + k^2) p = k^2 M0 delta, so p = -k^2 M0 (i/4) H0^(1)(k r), k = omega / vp.
std::vector<double> viscoacoustic_line_explosion(const std::function<std::complex<double>(double)>& vp, double rho, double r,
                                                 const std::function<double(double)>& moment, double dt, int n, double f_max);

}  // namespace fourd::seismic
