#include "seismic/viscoelastic.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace fourd::seismic {

namespace {
constexpr double kPi = 3.14159265358979323846;
using cd = std::complex<double>;

// The band's 64 log-spaced angular frequencies.
std::vector<double> band(const Sls& s) {
  std::vector<double> w(64);
  for (int i = 0; i < 64; ++i) w[i] = 2 * kPi * s.f_min * std::pow(s.f_max / s.f_min, i / 63.0);
  return w;
}
}  // namespace

Sls make_sls(int n, double f_min, double f_max) {
  if (n < 1 || n > 8) throw InputError(fmt::format("attenuation: {} relaxation mechanisms; must be 1 to 8", n));
  if (!(f_min > 0 && f_max > f_min))
    throw InputError(fmt::format("attenuation band [{:g}, {:g}] Hz: needs 0 < f_min < f_max", f_min, f_max));
  Sls s;
  s.f_min = f_min, s.f_max = f_max;
  // Relaxation frequencies that make the mechanisms' summed loss flat over the band: in the
  // small-tau limit Q^-1(w) = tau G(w), G = sum_l w ts_l / (1 + w^2 ts_l^2), so the shape of
  // Q^-1 is G's whatever Q. Pattern search on ln f_l minimising the mean squared relative
  // deviation of G from its mean over the band's 64 frequencies, from an even spacing.
  std::vector<double> lf(n);
  for (int l = 0; l < n; ++l) lf[l] = std::log(f_min) + std::log(f_max / f_min) * (l + 0.5) / n;
  const std::vector<double> w = [&] {
    Sls b;
    b.f_min = f_min, b.f_max = f_max;
    return band(b);
  }();
  auto flatness = [&](const std::vector<double>& f) {
    std::vector<double> g(w.size(), 0.0);
    double mean = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      for (double lfl : f) {
        const double ts = 1 / (2 * kPi * std::exp(lfl));
        g[i] += w[i] * ts / (1 + w[i] * w[i] * ts * ts);
      }
      mean += g[i] / w.size();
    }
    double e = 0;
    for (double gi : g) e += (gi / mean - 1) * (gi / mean - 1);
    return e;
  };
  double best = flatness(lf);
  for (double step = 0.2; step > 1e-5;) {
    bool moved = false;
    for (int l = 0; l < n; ++l)
      for (double sgn : {1.0, -1.0}) {
        std::vector<double> t = lf;
        t[l] += sgn * step;
        const double e = flatness(t);
        if (e < best) best = e, lf = t, moved = true;
      }
    if (!moved) step *= 0.5;
  }
  std::sort(lf.begin(), lf.end());
  for (double lfl : lf) s.tau_sigma.push_back(1 / (2 * kPi * std::exp(lfl)));
  return s;
}

cd Sls::modulus(double tau, double omega) const {
  cd m = 1;
  for (double ts : tau_sigma) {
    const cd iwt(0, -omega * ts);
    m += tau * iwt / (1.0 + iwt);
  }
  return m;
}

double Sls::inverse_q(double tau, double omega) const {
  const cd m = modulus(tau, omega);
  return -m.imag() / m.real();
}

double Sls::fit(double q) const {
  if (!std::isfinite(q)) return 0;
  if (!(q > 0)) throw InputError(fmt::format("attenuation: Q = {:g}; must be positive", q));
  const std::vector<double> w = band(*this);
  auto misfit = [&](double tau) {
    double e = 0;
    for (double om : w) e += std::pow(inverse_q(tau, om) - 1 / q, 2);
    return e;
  };
  // Start from the linearised fit (Q^-1 ~ tau sum w ts / (1 + w^2 ts^2)), then golden-section
  // search on [0, 4 tau0] (the misfit is unimodal in tau there).
  double num = 0, den = 0;
  for (double om : w) {
    double g = 0;
    for (double ts : tau_sigma) g += om * ts / (1 + om * om * ts * ts);
    num += g / q, den += g * g;
  }
  double a = 0, b = 4 * num / den;
  const double r = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - r * (b - a), d = a + r * (b - a);
  for (int it = 0; it < 200 && b - a > 1e-14 * (1 + b); ++it) {
    if (misfit(c) < misfit(d)) b = d;
    else a = c;
    c = b - r * (b - a), d = a + r * (b - a);
  }
  return 0.5 * (a + b);
}

double Sls::max_q_error(double q) const {
  if (!std::isfinite(q)) return 0;
  const double tau = fit(q);
  double e = 0;
  for (double om : band(*this)) e = std::max(e, std::abs(1 / inverse_q(tau, om) - q) / q);
  return e;
}

double Sls::phase_velocity(double tau, double m_relaxed, double rho, double omega) const {
  const cd c = std::sqrt(m_relaxed * modulus(tau, omega) / rho);
  return 1 / (1.0 / c).real();
}

double Sls::relaxed_modulus(double tau, double rho, double v, double f_ref) const {
  const double s = (1.0 / std::sqrt(modulus(tau, 2 * kPi * f_ref))).real();
  return rho * v * v * s * s;
}

}  // namespace fourd::seismic
