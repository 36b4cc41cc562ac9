#pragma once
// Attenuation by generalised standard linear solids (GSLS), the tau-method (Blanch, Robertsson
// & Symes 1995, Geophysics 60(1) 176): L relaxation mechanisms with stress relaxation times
// tau_sigma_l shared by P and S, and one dimensionless tau per wave type fitted to a constant Q
// over a frequency band. Modulus (time dependence exp(-i w t), FFTW's inverse sign; the
// e^{+i w t} form is its conjugate):
//   M(w) = M_R m(w),   m(w) = 1 + tau sum_l (-i w tau_sigma_l) / (1 - i w tau_sigma_l),     (1)
//   Q^-1(w) = -Im m / Re m = tau sum_l w ts_l / (1 + w^2 ts_l^2)
//             / (1 + tau sum_l w^2 ts_l^2 / (1 + w^2 ts_l^2)),                               (2)
// unrelaxed M_U = M_R (1 + L tau). In time (Robertsson, Blanch & Symes 1994, Geophysics 59(9)
// 1444; Bohlen 2002, Computers & Geosciences 28 887, eqs. 3-5), with P = lambda + 2 mu:
//   dsxx/dt = P_U div v - 2 mu_U dvz/dz + sum_l r_xx,l   (szz alike with dvx/dx),
//   dsxz/dt = mu_U (dvx/dz + dvz/dx) + sum_l r_xz,l,
//   dr_xx,l/dt = -(r_xx,l + P_R tau_p div v - 2 mu_R tau_s dvz/dz) / tau_sigma_l,        (3)
//   dr_xz,l/dt = -(r_xz,l + mu_R tau_s (dvx/dz + dvz/dx)) / tau_sigma_l.
// The relaxation frequencies 1 / (2 pi tau_sigma_l) are log-spaced over [f_min, f_max]; tau
// minimises the squared misfit of (2) to 1 / Q over 64 log-spaced frequencies of the band.
// The velocities a model states are the phase velocities at f_ref: M_R = rho v^2 Re(1/sqrt(m(w_ref)))^2.
// Valid for Q >= 5 (the fit's error grows as Q falls; stated per fit by max_q_error).
#include <complex>
#include <vector>

namespace fourd::seismic {

struct Sls {
  std::vector<double> tau_sigma;  // s, one per mechanism
  double f_min = 0, f_max = 0;    // Hz, the band fitted

  // m(w) of (1) for a tau; w in rad/s.
  std::complex<double> modulus(double tau, double omega) const;
  // 1 / Q of (2).
  double inverse_q(double tau, double omega) const;
  // The tau whose Q(w) best fits q over the band (least squares on 1/Q); q > 0; inf: 0.
  double fit(double q) const;
  // The largest relative |Q(w) - q| / q over the band for the fitted tau.
  double max_q_error(double q) const;
  // Phase velocity at w of a wave whose relaxed modulus is m_relaxed (Pa) in density rho.
  double phase_velocity(double tau, double m_relaxed, double rho, double omega) const;
  // The relaxed modulus (Pa) that gives phase velocity v (m/s) at f_ref (Hz).
  double relaxed_modulus(double tau, double rho, double v, double f_ref) const;
  int n() const { return static_cast<int>(tau_sigma.size()); }
};

// L mechanisms (1 to 8) over [f_min, f_max] (0 < f_min < f_max); InputError otherwise.
Sls make_sls(int n_mechanisms, double f_min, double f_max);

}  // namespace fourd::seismic
