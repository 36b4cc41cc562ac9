// Attenuation: the standard-linear-solid fit (seismic/viscoelastic.h) and the elastic solver's
// viscoelastic option against the frequency-domain Green's tensor of the same Q(w) (the
// correspondence principle, seismic/green.h).
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <limits>

#include "core/error.h"
#include "seismic/elastic_fd.h"
#include "seismic/green.h"
#include "seismic/viscoelastic.h"
#include "seismic/wavelet.h"

using namespace fourd;
using namespace fourd::seismic;

namespace {
constexpr double kPi = 3.14159265358979323846;

double misfit(const float* a, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (std::size_t n = 0; n < ref.size(); ++n) num += (a[n] - ref[n]) * (a[n] - ref[n]), den += ref[n] * ref[n];
  return std::sqrt(num / den);
}
}  // namespace

TEST_CASE("three standard linear solids hold a constant Q over a 15x band and relax to the stated velocity at f_ref", "[seismic][attenuation]") {
  const Sls sls = make_sls(3, 3, 45);
  for (double q : {10.0, 40.0, 200.0}) {
    CAPTURE(q);
    const double tau = sls.fit(q);
    // Q(w) across the band: measured largest deviations 6.4 % (Q 200), 8.4 % (40), 16.6 % (10),
    // the ripple of three mechanisms over a 15x band (more mechanisms flatten it, below); the
    // bounds 10 % for Q >= 40 and 20 % at Q = 10 fail for an unoptimised spacing (15-49 %).
    INFO("largest |Q - q| / q over the band: " << sls.max_q_error(q));
    CHECK(sls.max_q_error(q) < (q >= 40 ? 0.1 : 0.2));
    // Small tau: Q^-1 = tau G(w), so tau Q is the same for every large Q (within 5 %).
    if (q > 10) CHECK(tau * q == Approx(sls.fit(1000) * 1000).epsilon(0.05));
    // Phase velocity at f_ref is the stated one; dispersion: faster above it, slower below
    // (Kjartansson 1979: v(f2) / v(f1) = 1 + ln(f2 / f1) / (pi Q) to first order).
    const double m_r = sls.relaxed_modulus(tau, 2000, 3000, 15);
    CHECK(sls.phase_velocity(tau, m_r, 2000, 2 * kPi * 15) == Approx(3000).epsilon(1e-12));
    const double v5 = sls.phase_velocity(tau, m_r, 2000, 2 * kPi * 5), v30 = sls.phase_velocity(tau, m_r, 2000, 2 * kPi * 30);
    CHECK(v30 / v5 - 1 == Approx(std::log(30.0 / 5.0) / (kPi * q)).epsilon(0.15));
  }
  // Five mechanisms over the same band: flatter.
  CHECK(make_sls(5, 3, 45).max_q_error(40) < 0.5 * sls.max_q_error(40));
  CHECK(make_sls(3, 3, 45).fit(std::numeric_limits<double>::infinity()) == 0.0);
  CHECK_THROWS_AS(make_sls(0, 3, 45), InputError);
  CHECK_THROWS_AS(make_sls(3, 45, 3), InputError);
}

TEST_CASE("a point force in an attenuating medium matches the viscoelastic Green's tensor of the solids' Q(w)", "[seismic][attenuation]") {
  // The elastic point-force test's medium (vp 3000, vs 1732 m/s at 15 Hz, rho 2000, dx 5 m,
  // order 8, dt 0.2 of the CFL limit) with Qp = 40, Qs = 25 by 3 mechanisms over 3-45 Hz.
  // Reference: (1) of green.h with c(w) = sqrt(M_R m(w) / rho), the same m(w) (viscoelastic.h
  // (1)); so the misfit measures the time stepping of the memory variables and the space
  // scheme, not the constant-Q fit. Bound 0.5 %, the elastic test's; the elastic response
  // misses these traces by more than 10 % (the attenuation is large and seen).
  const double vp = 3000, vs = 1732, rho = 2000, f0 = 15, t0 = 0.1, dx = 5, qp = 40, qs = 25;
  ElasticModel m;
  m.grid.nx = m.grid.nz = 201;
  m.grid.dx = m.grid.dz = dx;
  m.vp.assign(m.grid.size(), vp), m.vs.assign(m.grid.size(), vs), m.rho.assign(m.grid.size(), rho);
  m.qp.assign(m.grid.size(), qp), m.qs.assign(m.grid.size(), qs);
  ElasticOptions o;
  o.order = 8, o.t_max = 0.45, o.f_dominant = f0, o.q_f_min = 3, o.q_f_max = 45, o.q_f_ref = 15;
  o.dt = 0.2 * elastic_max_stable_dt(m, o);
  ElasticSolver s(m, o);
  auto w = [&](double t) { return 1e6 * ricker(t - t0, f0); };
  s.add_force(500, 500, ForceDirection::x, w);
  const double d = 250 / std::sqrt(2.0);
  const std::vector<double> rx = {750, 500 + d, 850}, rz = {500, 500 + d, 500};
  s.add_receivers(rx, rz);
  s.run();
  const auto& rec = s.recording();
  const Sls sls = make_sls(3, 3, 45);
  const double tp = sls.fit(qp), ts = sls.fit(qs);
  const double p_r = sls.relaxed_modulus(tp, rho, vp, 15), mu_r = sls.relaxed_modulus(ts, rho, vs, 15);
  auto cp = [&](double om) { return std::sqrt(p_r * sls.modulus(tp, om) / rho); };
  auto cs = [&](double om) { return std::sqrt(mu_r * sls.modulus(ts, om) / rho); };
  for (int r = 0; r < 3; ++r) {
    CAPTURE(r);
    const VelocityTraces a = viscoelastic_line_force(cp, cs, rho, true, rx[r] - 500, rz[r] - 500, w, rec.dt, rec.n_samples, 4 * f0);
    const VelocityTraces e = elastic_line_force(vp, vs, rho, true, rx[r] - 500, rz[r] - 500, w, rec.dt, rec.n_samples, 4 * f0);
    const float* fx = rec.vx.data() + r * rec.n_samples;
    INFO("vx misfit " << misfit(fx, a.vx) << ", against the elastic response " << misfit(fx, e.vx));
    CHECK(misfit(fx, a.vx) < 0.005);
    CHECK(misfit(fx, e.vx) > 0.1);
    if (r == 1) CHECK(misfit(rec.vz.data() + r * rec.n_samples, a.vz) < 0.005);
  }
}

TEST_CASE("an explosion in an attenuating fluid (vs = 0) matches the viscoacoustic line-source pressure as well as the lossless one matches", "[seismic][attenuation]") {
  // Water-like fluid, vp 1500 m/s at 15 Hz, rho 1000, Qp 30 (3 solids over 3-45 Hz), the elastic
  // solver's fluid path (alpha = eta_p / 2, no shear); order 8, dx 5 m, dt 0.2 of the CFL limit.
  // Receivers 200 and 400 m away. Reference (green.h): p = -k^2 M0 (i/4) H0(k r) with the
  // solids' complex velocity, and with the real one for the lossless run. The lossless misfit is
  // the scheme's own (measured 0.24 and 0.48 %: 5 points per wavelength at 60 Hz in this slow
  // fluid); the attenuation may add at most 0.1 % to it (measured: none, 0.21 and 0.39 %).
  const double vp = 1500, rho = 1000, f0 = 15, qp = 30;
  double lossless[2] = {0, 0};
  for (bool lossy : {false, true}) {
    CAPTURE(lossy);
    ElasticModel m;
    m.grid.nx = m.grid.nz = 241;
    m.grid.dx = m.grid.dz = 5;
    m.vp.assign(m.grid.size(), vp), m.vs.assign(m.grid.size(), 0.0f), m.rho.assign(m.grid.size(), rho);
    if (lossy) m.qp.assign(m.grid.size(), qp), m.qs.assign(m.grid.size(), std::numeric_limits<float>::infinity());
    ElasticOptions o;
    o.order = 8, o.t_max = 0.5, o.f_dominant = f0, o.q_f_min = 3, o.q_f_max = 45, o.q_f_ref = 15;
    o.dt = 0.2 * elastic_max_stable_dt(m, o);
    ElasticSolver s(m, o);
    auto w = [&](double t) { return 1e6 * ricker(t - 0.1, f0); };
    s.add_moment(600, 600, 1, 1, 0, w);
    s.add_receivers({800, 600}, {600, 1000});
    s.run();
    const auto& rec = s.recording();
    const Sls sls = make_sls(3, 3, 45);
    const double tp = lossy ? sls.fit(qp) : 0.0;
    const double p_r = sls.relaxed_modulus(tp, rho, vp, 15);
    auto c = [&](double om) { return lossy ? std::sqrt(p_r * sls.modulus(tp, om) / rho) : std::complex<double>(vp); };
    for (int r = 0; r < 2; ++r) {
      const std::vector<double> a = viscoacoustic_line_explosion(c, rho, r == 0 ? 200.0 : 400.0, w, rec.dt, rec.n_samples, 4 * f0);
      const double e = misfit(rec.p.data() + r * rec.n_samples, a);
      INFO("receiver " << r << ": pressure misfit " << e);
      if (!lossy) {
        lossless[r] = e;
        CHECK(e < 0.006);
      } else {
        CHECK(e < lossless[r] + 0.001);
      }
    }
  }
}
