#include "seismic/green.h"

#include <cmath>
#include <complex>

#include "seismic/hankel.h"

namespace fourd::seismic {

namespace {
constexpr double pi = 3.14159265358979323846;
using cplx = std::complex<double>;

cplx hankel1(int order, double x) { return {std::cyl_bessel_j(order, x), std::cyl_neumann(order, x)}; }
// H^(1)(z) = conj(H^(2)(conj z)) (real order), for Im z >= 0 (waves decaying outward).
cplx hankel1(int order, cplx z) {
  if (z.imag() == 0) return hankel1(order, z.real());
  return std::conj(order == 0 ? hankel2_0(std::conj(z)) : hankel2_1(std::conj(z)));
}
}  // namespace

VelocityTraces elastic_line_force(double vp, double vs, double rho, bool along_x, double x, double z,
                                  const std::function<double(double)>& force, double dt, int n, double f_max) {
  return viscoelastic_line_force([vp](double) { return cplx(vp); }, [vs](double) { return cplx(vs); }, rho, along_x, x, z, force, dt, n, f_max);
}

VelocityTraces viscoelastic_line_force(const std::function<std::complex<double>(double)>& vp_of,
                                       const std::function<std::complex<double>(double)>& vs_of, double rho, bool along_x, double x,
                                       double z, const std::function<double(double)>& force, double dt, int n, double f_max) {
  const double r = std::hypot(x, z);
  const double g[2] = {x / r, z / r};
  const int j = along_x ? 0 : 1;
  const long m = 8L * n;  // padded length
  const double T = m * dt;
  const int k_max = static_cast<int>(std::floor(f_max * T));
  std::vector<double> w(n);
  for (int s = 0; s < n; ++s) w[s] = force(s * dt);
  VelocityTraces out;
  out.vx.assign(n, 0.0);
  out.vz.assign(n, 0.0);
  for (int k = 1; k <= k_max; ++k) {
    const double omega = 2 * pi * k / T;
    cplx W = 0;  // F(omega) = integral f(t) exp(i omega t) dt
    for (int s = 0; s < n; ++s) W += w[s] * std::polar(1.0, omega * s * dt);
    W *= dt;
    // d_i d_j g for g = (i/4) H0(k r), and g itself, at k_p and k_s.
    const cplx vp = vp_of(omega), vs = vs_of(omega), mu = rho * vs * vs;
    auto hess = [&](cplx kc, int a, int b) {
      const cplx h0 = hankel1(0, kc * r), h1 = hankel1(1, kc * r);
      const double d = a == b ? 1.0 : 0.0;
      return cplx(0, 0.25) * (-kc * kc * (h0 - h1 / (kc * r)) * g[a] * g[b] - kc / r * h1 * (d - g[a] * g[b]));
    };
    const cplx kp = omega / vp, ks = omega / vs;
    const cplx gs = cplx(0, 0.25) * hankel1(0, ks * r);
    for (int i = 0; i < 2; ++i) {
      const cplx G = (i == j ? gs / mu : cplx(0)) + (hess(ks, i, j) - hess(kp, i, j)) / (rho * omega * omega);
      const cplx V = cplx(0, -omega) * G * W;  // v = du/dt
      std::vector<double>& tr = i == 0 ? out.vx : out.vz;
      for (int s = 0; s < n; ++s) tr[s] += 2.0 / T * (V * std::polar(1.0, -omega * s * dt)).real();
    }
  }
  return out;
}

std::vector<double> viscoacoustic_line_explosion(const std::function<std::complex<double>(double)>& vp_of, double rho, double r,
                                                 const std::function<double(double)>& moment, double dt, int n, double f_max) {
  (void)rho;  // p = -k^2 M0 g does not depend on it (the moment enters the stress directly)
  const long m = 8L * n;  // padded length
  const double T = m * dt;
  const int k_max = static_cast<int>(std::floor(f_max * T));
  std::vector<double> w(n);
  for (int s = 0; s < n; ++s) w[s] = moment(s * dt);
  std::vector<double> out(n, 0.0);
  for (int k = 1; k <= k_max; ++k) {
    const double omega = 2 * pi * k / T;
    cplx W = 0;
    for (int s = 0; s < n; ++s) W += w[s] * std::polar(1.0, omega * s * dt);
    W *= dt;
    const cplx kc = omega / vp_of(omega);
    const cplx P = -kc * kc * cplx(0, 0.25) * hankel1(0, kc * r) * W;
    for (int s = 0; s < n; ++s) out[s] += 2.0 / T * (P * std::polar(1.0, -omega * s * dt)).real();
  }
  return out;
}

}  // namespace fourd::seismic
