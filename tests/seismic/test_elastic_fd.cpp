// Tests of the 2D elastic FD solver (seismic/elastic_fd.h) and its derivative coefficients
// (seismic/fd_coefficients.h) against analytic solutions (seismic/green.h).
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <array>
#include <cmath>
#include <random>
#include <omp.h>
#include <algorithm>

#include "core/error.h"
#include "rockphys/cracks.h"
#include "seismic/acoustic_kernel.h"
#include "seismic/elastic_fd.h"
#include "seismic/elastic_kernel.h"
#include "seismic/fd_accuracy.h"
#include "seismic/fd_coefficients.h"
#include "seismic/green.h"
#include "seismic/time_dispersion.h"
#include "seismic/wavelet.h"

using namespace fourd;
using namespace fourd::seismic;

namespace {

ElasticModel homogeneous(int n_x, int n_z, double dx, float vp, float vs, float rho) {
  ElasticModel m;
  m.grid.nx = n_x, m.grid.nz = n_z;
  m.grid.dx = m.grid.dz = dx;
  m.vp.assign(m.grid.size(), vp);
  m.vs.assign(m.grid.size(), vs);
  m.rho.assign(m.grid.size(), rho);
  return m;
}

// Relative L2 misfit of a float trace against a double reference.
double misfit(const float* a, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (std::size_t n = 0; n < ref.size(); ++n) num += (a[n] - ref[n]) * (a[n] - ref[n]), den += ref[n] * ref[n];
  return std::sqrt(num / den);
}

}  // namespace

TEST_CASE("Taylor staggered coefficients are consistent and the optimised ones hold 0.1 % over a wider band",
          "[seismic]") {
  for (int order : {2, 4, 6, 8}) {
    CAPTURE(order);
    const std::vector<double> t = staggered_coefficients(order, FdCoefficients::taylor);
    REQUIRE(t.size() == static_cast<std::size_t>(order / 2));
    double sum = 0;
    for (std::size_t m = 0; m < t.size(); ++m) sum += (2.0 * m + 1) * t[m];
    CHECK(sum == Approx(1.0).epsilon(1e-14));
    // Taylor: the error falls as kappa^order at small kappa (order 4: (3/640) kappa^4).
    if (order == 4) CHECK(derivative_error(t, 0.1) == Approx(-3.0 / 640.0 * 1e-4).epsilon(0.01));
    if (order == 2) continue;
    const std::vector<double> o = staggered_coefficients(order, FdCoefficients::optimised);
    const double band = accurate_band(order, FdCoefficients::optimised), band_taylor = accurate_band(order, FdCoefficients::taylor);
    CAPTURE(band, band_taylor);
    double worst = 0;
    for (int s = 0; s <= 200; ++s) worst = std::max(worst, std::abs(derivative_error(o, band * s / 200.0)));
    CHECK(worst <= 1.0001e-3);
    CHECK(band > 1.15 * band_taylor);
    CHECK(derivative_error(o, 0.0) == Approx(0.0).margin(1e-14));  // consistency kept exact
  }
  CHECK_THROWS_WITH(staggered_coefficients(5, FdCoefficients::taylor), Catch::Contains("order = 5") && Catch::Contains("2, 4, 6 or 8"));
}

TEST_CASE("a point force in a homogeneous elastic medium matches the analytic 2D response, near field included",
          "[seismic]") {
  // vp 3000, vs 1732 m/s, rho 2000 kg/m^3, dx = 5 m, 15 Hz Ricker force (energy to ~40 Hz: 8.7
  // points per S wavelength there). Receivers 250 m away along the force and at 45 deg (P, S and
  // the near field between them). dt at 0.2 of the CFL limit, so that the leapfrog's time
  // dispersion ((omega dt)^2 / 24) is negligible and the misfit measures the space scheme and
  // the source and receiver interpolation: at most 0.5 % (the target at dx = 5 m;
  // measured 0.07-0.08 % at orders 4 and 8). Order 2 at dx = 5 m is far from it (5 %).
  const double vp = 3000, vs = 1732, rho = 2000, f0 = 15, t0 = 0.1, dx = 5;
  const auto model = homogeneous(201, 201, dx, vp, vs, rho);
  for (int order : {4, 8}) {
    CAPTURE(order);
    ElasticOptions o;
    o.order = order;
    o.t_max = 0.45;
    o.f_dominant = f0;
    o.dt = 0.2 * elastic_max_stable_dt(model, o);
    ElasticSolver s(model, o);
    auto w = [&](double t) { return 1e6 * ricker(t - t0, f0); };
    s.add_force(500, 500, ForceDirection::x, w);
    const double d = 250 / std::sqrt(2.0);
    const std::vector<double> rx = {750, 500 + d}, rz = {500, 500 + d};
    s.add_receivers(rx, rz);
    s.run();
    const auto& rec = s.recording();
    for (int r = 0; r < 2; ++r) {
      CAPTURE(r);
      const VelocityTraces a = elastic_line_force(vp, vs, rho, true, rx[r] - 500, rz[r] - 500, w, rec.dt, rec.n_samples, 4 * f0);
      CHECK(misfit(rec.vx.data() + r * rec.n_samples, a.vx) < 0.005);
      if (r == 1) CHECK(misfit(rec.vz.data() + r * rec.n_samples, a.vz) < 0.005);
    }
  }
}

TEST_CASE("the elastic scheme's spatial error falls at its order under refinement at a fixed dt", "[seismic]") {
  // The same force and receiver (250 m at 45 deg) on dx = 10, 5, 2.5 m with one dt (0.25 ms,
  // stable on the finest grid for order 4). The leapfrog error depends on dt only and cancels
  // in the differences of successive refinements, d(h) = u_h - u_{h/2} ~ (1 - 2^-p) C h^p, so
  // log2 of their ratio measures the spatial order p. The sinc receivers and sources converge
  // faster than the stencils over the wavelet's band.
  const double vp = 3000, vs = 1732, rho = 2000, f0 = 15, t0 = 0.1, dt = 0.25e-3;
  for (int order : {2, 4}) {
    std::vector<std::vector<float>> vz;
    for (double dx : {10.0, 5.0, 2.5}) {
      const int n = static_cast<int>(std::lround(1000 / dx)) + 1;
      const auto model = homogeneous(n, n, dx, vp, vs, rho);
      ElasticOptions o;
      o.order = order;
      o.t_max = 0.45;
      o.dt = dt;
      o.f_dominant = f0;
      ElasticSolver s(model, o);
      s.add_force(500, 500, ForceDirection::x, [&](double t) { return 1e6 * ricker(t - t0, f0); });
      s.add_receivers({500 + 250 / std::sqrt(2.0)}, {500 + 250 / std::sqrt(2.0)});
      s.run();
      vz.push_back(s.recording().vz);
    }
    double d1 = 0, d2 = 0;
    for (std::size_t k = 0; k < vz[0].size(); ++k)
      d1 += std::pow(vz[0][k] - vz[1][k], 2), d2 += std::pow(vz[1][k] - vz[2][k], 2);
    const double measured = 0.5 * std::log2(d1 / d2);
    CAPTURE(order, measured);
    // Within 0.5 of the order: the coarsest grid (4.3 points per S wavelength at 40 Hz) is not
    // quite asymptotic.
    CHECK(std::abs(measured - order) < 0.5);
  }
}

namespace {

// Rows [k0, k1) of m set to (vp, vs, rho).
void set_rows(ElasticModel& m, int k0, int k1, float vp, float vs, float rho) {
  for (int k = k0; k < k1; ++k)
    for (int i = 0; i < m.grid.nx; ++i) m.vp[m.grid.index(k, i)] = vp, m.vs[m.grid.index(k, i)] = vs, m.rho[m.grid.index(k, i)] = rho;
}

// A long run with a free surface: an explosion at (xs, zs) firing a 30 Hz Ricker every 0.25 s
// for n_fire steps of n_steps: the largest energy of steps 1,000-6,000, the largest overall,
// and the energy at the end.
struct LongRun {
  double early = 0, peak = 0, final_energy = 0;
};
ElasticOptions long_run_options(int order) {
  ElasticOptions o;
  o.order = order;
  o.free_surface = true;
  o.f_dominant = 30;
  o.nan_check_interval = 1000;
  return o;
}
LongRun long_run(const ElasticModel& m, ElasticOptions o, double xs, double zs, int n_steps, int n_fire) {
  ElasticSolver probe(m, o);
  o.t_max = n_steps * probe.dt();
  ElasticSolver s(m, o);
  REQUIRE(s.n_steps() == n_steps);
  const double t_stop = n_fire * s.dt();
  s.add_moment(xs, zs, 1e6, 1e6, 0, [t_stop](double t) { return t < t_stop ? ricker(std::fmod(t, 0.25) - 0.05, 30) : 0.0; });
  LongRun r;
  for (int n = 0; n < s.n_steps(); ++n) {
    s.step();
    if (n % 50) continue;
    const double e = s.energy();
    if (n >= 1000 && n < 6000) r.early = std::max(r.early, e);
    r.peak = std::max(r.peak, e);
  }
  s.check_finite();
  r.final_energy = s.energy();
  return r;
}

// Bounded: the largest energy within twice the early one, and at the end below `decay` of it.
void check_bounded(const LongRun& r, double decay) {
  CAPTURE(r.early, r.peak, r.final_energy);
  REQUIRE(r.early > 0);
  CHECK(r.peak < 2 * r.early);
  CHECK(r.final_energy < decay * r.peak);
}

}  // namespace

TEST_CASE("fifty thousand elastic steps with a CPML and a free surface under a water layer stay bounded", "[seismic]") {
  // A 60 x 50 cell rock (vp 3000, vs 1500) under a 6-cell water layer (vp 1500, vs 0), free
  // surface on top, CPML elsewhere; an explosion in the rock fires a 30 Hz Ricker every 0.25 s
  // for 40,000 steps (36 s), so that waves keep reaching the layers, the surface and the
  // fluid-solid contact at every angle, then stops for the last 10,000. Bounded: the largest
  // energy while firing stays within twice the largest of steps 1,000-6,000 (it creeps up by
  // 1.41 times as the low frequencies, which a CPML with alpha = pi f_dominant absorbs slowly,
  // reach their periodic level); and once the source stops, the energy decays to below 1e-9 of
  // its peak (measured: to 0): nothing grows by itself, as a late-time instability would.
  // Orders 4 and 8 (the latter's stencils reach all four image rows above the surface).
  for (int order : {4, 8}) {
    CAPTURE(order);
    ElasticModel m = homogeneous(60, 56, 5, 3000, 1500, 2400);
    set_rows(m, 0, 6, 1500, 0, 1000);
    check_bounded(long_run(m, long_run_options(order), 150, 150, 50000, 40000), 1e-9);
  }
}

TEST_CASE("a slow surface layer reaching the side CPMLs under a free surface stays bounded", "[seismic]") {
  // A 40 m layer of vp 2000, vs 1100 m/s over rock of 4000 / 2300 m/s, free surface on top,
  // CPML on the sides and bottom (vp_max / vs at the edges 3.6); an explosion 20 m deep fires a
  // 30 Hz Ricker every 0.25 s for 20,000 steps, then stops for 10,000. With the linear alpha
  // profile the energy grew without bound (1e16 times its early level, measured); the automatic
  // choice keeps alpha constant above a ratio of 3 with a free surface (elastic_fd.h
  // cpml_constant_alpha_above): bounded while firing (twice its early peak, as the water-layer
  // case above), and decaying to below 1e-6 of its peak after the source stops [measured
  // peak / early 1.01-1.13, final / peak below 5e-9 at orders 4 and 8].
  ElasticModel layered = homogeneous(80, 70, 5, 4000, 2300, 2500);
  set_rows(layered, 0, 8, 2000, 1100, 1900);
  CHECK(cpml_shear_ratio(layered, long_run_options(4)) == Approx(4000.0 / 1100.0));
  CHECK(cpml_shear_ratio(layered, long_run_options(4)) > cpml_constant_alpha_above(long_run_options(4)));
  for (int order : {4, 8}) {
    CAPTURE(order);
    check_bounded(long_run(layered, long_run_options(order), 200, 20, 30000, 20000), 1e-6);
  }
}

TEST_CASE("water over a soft sediment of Vp/Vs 5 over hard rock and a land weathering layer stay bounded with the sponge", "[seismic]") {
  // Marine: 30 m of water (1500 m/s) over 20 m of sediment (vp 1800, vs 360 m/s: Vp/Vs 5) over
  // rock of 4500 / 2600 m/s, free surface on the water; land: the same sediment as a surface
  // layer over the rock. vp_max / vs at the side layers is 12.5, where the constant CPML
  // profile alone grows a mode of the slow layer (elastic_fd.h ElasticOptions::cpml_sponge).
  // Bounded over 50,000 steps (the criterion of the water-layer case above), and 10,000 steps
  // after the source stops the energy is below 1e-3 of its peak [measured 1.4e-4 and 5.0e-4
  // marine at orders 4 and 8, the water layer's reverberation decaying slowly; 1.5e-5 land].
  // Without the sponge the land case grows [measured: 6.7e7 times its early energy at the end],
  // so the test can fail.
  ElasticModel marine = homogeneous(80, 70, 5, 4500, 2600, 2500);
  set_rows(marine, 0, 6, 1500, 0, 1000);
  set_rows(marine, 6, 10, 1800, 360, 1900);
  ElasticModel land = homogeneous(80, 70, 5, 4500, 2600, 2500);
  set_rows(land, 0, 4, 1800, 360, 1900);
  CHECK(cpml_shear_ratio(marine, long_run_options(4)) == Approx(4500.0 / 360));
  for (int order : {4, 8}) {
    CAPTURE(order);
    check_bounded(long_run(marine, long_run_options(order), 200, 40, 50000, 40000), 1e-3);
  }
  check_bounded(long_run(land, long_run_options(4), 200, 20, 50000, 40000), 1e-3);
  ElasticOptions without = long_run_options(4);
  without.cpml_sponge = 0;
  const LongRun grown = long_run(land, without, 200, 20, 50000, 10000);
  CAPTURE(grown.early, grown.final_energy);
  CHECK(grown.final_energy > 1e3 * grown.early);
}

TEST_CASE("bad elastic models and options are refused with the value and the fix", "[seismic]") {
  ElasticModel m = homogeneous(20, 20, 5, 3000, 1732, 2000);
  ElasticOptions o;
  m.vs[m.grid.index(3, 4)] = 2700;  // vp / vs = 1.11
  CHECK_THROWS_WITH(ElasticSolver(m, o), Catch::Contains("vp / vs = 1.111") && Catch::Contains("x = 20 m, z = 15 m") &&
                                             Catch::Contains("sqrt(4/3)"));
  m.vs[m.grid.index(3, 4)] = 1732;
  m.rho[m.grid.index(2, 2)] = -1;
  CHECK_THROWS_WITH(ElasticSolver(m, o), Catch::Contains("rho = -1"));
  m.rho[m.grid.index(2, 2)] = 2000;
  m.vp[m.grid.index(5, 6)] = 4000;
  const double limit = elastic_max_stable_dt(m, o);
  o.dt = 1.01 * limit;
  CHECK_THROWS_AS(ElasticSolver(m, o), NumericalError);
  CHECK_THROWS_WITH(ElasticSolver(m, o), Catch::Contains("largest stable dt") && Catch::Contains("P velocity 4000 m/s at x = 30 m, z = 25 m"));
  o.dt = 0;
  o.order = 3;
  CHECK_THROWS_WITH(ElasticSolver(m, o), Catch::Contains("order = 3"));
  o.order = 4;
  ElasticSolver s(m, o);
  CHECK_THROWS_WITH(s.add_receivers({200}, {10}), Catch::Contains("receiver at x = 200 m") && Catch::Contains("outside"));
  CHECK_THROWS_WITH(s.add_force(-1, 10, ForceDirection::z, [](double) { return 0.0; }), Catch::Contains("force source"));
  s.add_force(50, 50, ForceDirection::z, [](double t) { return t > 0.01 ? std::nan("") : 0.0; });
  CHECK_THROWS_WITH(s.run(), Catch::Contains("NaN") && Catch::Contains("step") && Catch::Contains("smaller dt"));
}

TEST_CASE("the time-dispersion transforms remove the leapfrog's error at the default dt", "[seismic]") {
  // The point force of the analytic test at the default dt (0.9 of the CFL limit), where the
  // leapfrog's time dispersion dominates the misfit, and again with the source pre-distorted
  // (FTDT) and the traces corrected (ITDT; Koene et al. 2018): what is left is the space
  // scheme's error, about the 0.07-0.08 % of the small-dt run (measured 0.11 %; bound 0.2 %), from
  // 1.10 % before.
  const double vp = 3000, vs = 1732, rho = 2000, f0 = 15, t0 = 0.1, dx = 5;
  const auto model = homogeneous(201, 201, dx, vp, vs, rho);
  ElasticOptions o;
  o.t_max = 0.45;
  o.f_dominant = f0;
  auto w = [&](double t) { return 1e6 * ricker(t - t0, f0); };
  const double d = 250 / std::sqrt(2.0);
  const std::vector<double> rx = {750, 500 + d}, rz = {500, 500 + d};
  double before = 0, after = 0;
  for (bool corrected : {false, true}) {
    ElasticSolver s(model, o);
    const double f_max = 4 * f0;
    if (corrected)
      s.add_force(500, 500, ForceDirection::x, sampled_wavelet(predistort_source(w, s.dt(), s.n_steps() + 1, f_max), s.dt()));
    else
      s.add_force(500, 500, ForceDirection::x, w);
    s.add_receivers(rx, rz);
    s.run();
    const auto& rec = s.recording();
    for (int r = 0; r < 2; ++r) {
      const VelocityTraces a = elastic_line_force(vp, vs, rho, true, rx[r] - 500, rz[r] - 500, w, rec.dt, rec.n_samples, f_max);
      for (int c = 0; c < 2; ++c) {
        if (r == 0 && c == 1) continue;  // vz is zero along the force
        const float* tr = (c == 0 ? rec.vx : rec.vz).data() + r * rec.n_samples;
        std::vector<float> fixed(rec.n_samples);
        if (corrected) {
          const std::vector<double> u = remove_time_dispersion(tr, rec.n_samples, rec.dt, f_max, true);
          for (int n = 0; n < rec.n_samples; ++n) fixed[n] = static_cast<float>(u[n]);
          tr = fixed.data();
        }
        (corrected ? after : before) = std::max(corrected ? after : before, misfit(tr, c == 0 ? a.vx : a.vz));
      }
    }
  }
  CAPTURE(before, after);
  CHECK(before > 0.005);
  CHECK(after < 0.002);
}

TEST_CASE("a VTI medium: its isotropic special case is the vp-vs path exactly, and qP travels at sqrt(c11/rho) along x and sqrt(c33/rho) along z",
          "[seismic]") {
  const double rho = 2000, vs = 1732;
  ElasticModel iso = homogeneous(161, 161, 5, 3000, static_cast<float>(vs), static_cast<float>(rho));
  ElasticOptions o;
  o.t_max = 0.4;
  o.f_dominant = 15;
  o.dt = 0.5e-3;  // one dt for all runs (the VTI model's CFL limit is smaller)
  auto run = [&](const ElasticModel& m) {
    ElasticSolver s(m, o);
    s.add_moment(400, 400, 1e6, 1e6, 0, [](double t) { return delayed_ricker(t, 15); });
    s.add_receivers({700, 400}, {400, 700});  // 300 m along x and along z
    s.run();
    return s.recording();
  };
  // (1) c_ij of the isotropic rock: the same traces, to float rounding of the stiffness (1e-7)
  // and the CPML's 0.1 % margin on its velocity (bound 1e-5 relative L2).
  ElasticModel as_cij = iso;
  const float c33 = static_cast<float>(rho * 3000 * 3000), c55 = static_cast<float>(rho * vs * vs);
  as_cij.c11.assign(iso.grid.size(), c33), as_cij.c33.assign(iso.grid.size(), c33), as_cij.c55.assign(iso.grid.size(), c55);
  as_cij.c13.assign(iso.grid.size(), c33 - 2 * c55);
  const ElasticRecording a = run(iso), b = run(as_cij);
  auto relative = [](const std::vector<float>& x, const std::vector<float>& y) {
    double num = 0, den = 0;
    for (std::size_t k = 0; k < x.size(); ++k) num += std::pow(x[k] - y[k], 2), den += static_cast<double>(x[k]) * x[k];
    return std::sqrt(num / den);
  };
  CHECK(relative(a.vx, b.vx) < 1e-5);
  CHECK(relative(a.vz, b.vz) < 1e-5);
  // (2) VTI: vp 3500 m/s along x, 3000 along z (epsilon = 0.18), delta 0.05. The qP pulse along
  // each axis lags the isotropic rock's of that axis' velocity by less than a sample, and the
  // two axes differ by 300 m (1/3000 - 1/3500) s = 14.3 ms.
  ElasticModel vti = as_cij;
  const double c11 = rho * 3500 * 3500, delta = 0.05;
  // Thomsen's delta = ((c13 + c55)^2 - (c33 - c55)^2) / (2 c33 (c33 - c55)).
  const double c13 = std::sqrt(2 * delta * c33 * (c33 - c55) + (c33 - c55) * (c33 - c55)) - c55;
  vti.c11.assign(iso.grid.size(), static_cast<float>(c11)), vti.c13.assign(iso.grid.size(), static_cast<float>(c13));
  const ElasticRecording v = run(vti);
  ElasticModel fast = homogeneous(161, 161, 5, 3500, static_cast<float>(vs), static_cast<float>(rho));
  const ElasticRecording f = run(fast);
  // The lag of b behind a (s) by the cross-correlation peak, parabolic sub-sample.
  auto lag = [&](const float* x, const float* y, int n) {
    int best = 0;
    double best_c = -1e300;
    auto corr = [&](int l) {
      double c = 0;
      for (int k = 0; k < n; ++k)
        if (k + l >= 0 && k + l < n) c += static_cast<double>(x[k]) * y[k + l];
      return c;
    };
    for (int l = -60; l <= 60; ++l)
      if (const double c = corr(l); c > best_c) best_c = c, best = l;
    const double cm = corr(best - 1), c0 = best_c, cp = corr(best + 1);
    return (best + 0.5 * (cm - cp) / (cm - 2 * c0 + cp)) * o.dt;
  };
  const int n = v.n_samples;
  const double along_x = lag(f.vx.data(), v.vx.data(), n), along_z = lag(a.vz.data() + n, v.vz.data() + n, n);
  const double between = lag(v.vx.data(), v.vz.data() + n, n);
  CAPTURE(along_x, along_z, between);
  CHECK(std::abs(along_x) < o.dt);
  CHECK(std::abs(along_z) < o.dt);
  CHECK(between == Approx(300 * (1 / 3000.0 - 1 / 3500.0)).margin(o.dt));
  // A stiffness that is not positive definite is refused.
  vti.c13.assign(iso.grid.size(), static_cast<float>(std::sqrt(c11 * c33) * 1.01));
  CHECK_THROWS_WITH(ElasticSolver(vti, o), Catch::Contains("positive definite"));
}

TEST_CASE("the dispersion-predicted misfit tracks the measured one and picks the cheapest grid", "[seismic]") {
  // Measured by fourd_bench wave_error (the point force, 250 m, vs 1732 m/s, 15 Hz, time
  // dispersion removed; the worst of vx and vz along and at 45 deg): order 2 at dx 5 m 6.23 %,
  // order 4 at dx 10 m 1.44 %, at 7.5 m 0.458 %. The prediction takes the S wave along a grid
  // axis, the worst direction, so it bounds the measurement from above; the worst measured
  // trace is the S wave at 45 deg, where the staggered grid's error is e(kappa / sqrt 2), 1/2
  // of the axis error at order 2 and 1/4 at order 4 (e ~ kappa^order): measured <= predicted
  // <= 4.4 x measured (10 % slack on the factor 4).
  struct Point {
    int order;
    double dx, measured;
  };
  for (const Point& p : {Point{2, 5, 0.0623}, Point{4, 10, 0.0144}, Point{4, 7.5, 0.00458}}) {
    const double predicted = predicted_misfit(p.order, FdCoefficients::taylor, p.dx, 1732, 15, 250);
    CAPTURE(p.order, p.dx, predicted, p.measured);
    CHECK(predicted >= p.measured);
    CHECK(predicted <= 4.4 * p.measured);
  }
  // The cheapest grid for 0.5 %: its prediction meets the target, and a finer grid of the same
  // order costs more while a coarser one misses.
  std::vector<GridChoice> per_order;
  const GridChoice g = choose_grid(0.005, 1732, 15, 250, &per_order);
  CAPTURE(g.order, g.dx, g.predicted);
  CHECK(g.predicted <= 0.005);
  CHECK(predicted_misfit(g.order, FdCoefficients::taylor, 1.1 * g.dx, 1732, 15, 250) > 0.005);
  CHECK(per_order.size() == 2);  // order 2 would need more than 40 points per wavelength
  for (const GridChoice& c : per_order) CHECK(c.cost >= g.cost);
  CHECK_THROWS_WITH(choose_grid(1e-6, 1732, 15, 1e7), Catch::Contains("no order"));
}

TEST_CASE("a thin slow shear layer reaching the CPML under fast rock stays bounded with the constant frequency shift the solver picks",
          "[seismic]") {
  // Rock vp 3000, vs 1705 m/s with a 30 m layer of vp 1800, vs 360 m/s at 200 m (vp_max / vs at
  // the side layers 8.3), an explosion at (300, 100) m, 12 s. The usual CPML profile (alpha
  // falling to 0 at the outer edge) grows a mode of the slow layer inside the side CPML by about
  // 100 times a second from 3 s on (measured); the automatic choice keeps alpha constant there
  // and the wavefield decays. RMS of vz at (50, 215) m, in the layer near the edge.
  ElasticModel m;
  m.grid.nx = 121, m.grid.nz = 81, m.grid.dx = m.grid.dz = 5;
  for (int k = 0; k < m.grid.nz; ++k)
    for (int i = 0; i < m.grid.nx; ++i) {
      const bool slow = m.grid.z(k) >= 200 && m.grid.z(k) < 230;
      m.vp.push_back(slow ? 1800 : 3000), m.vs.push_back(slow ? 360 : 1705), m.rho.push_back(slow ? 2000 : 2200);
    }
  CHECK(cpml_shear_ratio(m, ElasticOptions{}) == Approx(3000.0 / 360));
  auto rms = [](const ElasticRecording& rec, double t0, double t1) {
    double s = 0;
    int n = 0;
    for (int i = static_cast<int>(t0 / rec.dt); i < static_cast<int>(t1 / rec.dt); ++i) s += rec.vz[i] * rec.vz[i], ++n;
    return std::sqrt(s / n);
  };
  for (auto profile : {ElasticOptions::CpmlAlpha::automatic, ElasticOptions::CpmlAlpha::linear}) {
    ElasticOptions o;
    o.t_max = 12, o.f_dominant = 15, o.cpml_alpha = profile;
    ElasticSolver s(m, o);
    s.add_moment(300, 100, 1, 1, 0, [](double t) { return ricker(t - 0.1, 15); });
    s.add_receivers({50}, {215});
    s.run();
    const double early = rms(s.recording(), 1, 2), late = rms(s.recording(), 11, 12);
    INFO("vz RMS 1-2 s " << early << ", 11-12 s " << late);
    if (profile == ElasticOptions::CpmlAlpha::automatic)
      CHECK(late < 0.5 * early);
    else
      CHECK(late > 1e3 * early);  // the test can fail: the usual profile is unstable here
  }
}

TEST_CASE("a tilted (TTI) medium is the VTI medium rotated: the pressure of an explosion at rotated receivers is the unrotated one", "[seismic]") {
  // VTI with Thomsen epsilon 0.2, delta 0.1 (vp0 3000, vs0 1500 m/s, rho 2000), its stiffness
  // tensor rotated by 30 deg in the x-z plane: c'_ijkl = R_ip R_jq R_kr R_ls c_pqrs gives all six
  // in-plane constants, c15 and c35 included. An explosion's pressure is a scalar of the
  // rotation, so p of the tilted run at R d equals p of the VTI run at d (d: 300 m along x, along
  // z, and at 45 deg). The VTI run takes the c15 = c35 = 0 path; the tilted one the averaged
  // couplings (elastic_fd.h). Order 8, dx 5 m, 15 Hz, dt 0.5 of the CFL limit. Measured 0.43, 0.76
  // and 0.16 % (the same at 0.9 of the CFL limit over 2 s: stable), which includes the linear
  // interpolation between the two runs' slightly different steps; bound 2 %.
  const double rho = 2000, c33 = rho * 3000 * 3000, c55 = rho * 1500 * 1500, eps = 0.2, delta = 0.1;
  const double c11 = c33 * (1 + 2 * eps), c13 = std::sqrt(2 * delta * c33 * (c33 - c55) + (c33 - c55) * (c33 - c55)) - c55;
  // c_pqrs of the 2D tensor from the Voigt constants (1 = xx, 3 = zz, 5 = xz).
  auto voigt = [](int p, int q) { return p == q ? (p == 0 ? 0 : 1) : 2; };
  auto tensor = [&](const std::array<double, 6>& v, int p, int q, int r, int s) {  // v: c11 c13 c33 c55 c15 c35
    const int a = voigt(p, q), b = voigt(r, s);
    const double m[3][3] = {{v[0], v[1], v[4]}, {v[1], v[2], v[5]}, {v[4], v[5], v[3]}};
    return m[a][b];
  };
  const double th = 30 * 3.14159265358979323846 / 180, R[2][2] = {{std::cos(th), -std::sin(th)}, {std::sin(th), std::cos(th)}};
  const std::array<double, 6> vti = {c11, c13, c33, c55, 0, 0};
  auto rotated = [&](int i, int j, int k, int l) {
    double sum = 0;
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q)
        for (int r = 0; r < 2; ++r)
          for (int s = 0; s < 2; ++s) sum += R[i][p] * R[j][q] * R[k][r] * R[l][s] * tensor(vti, p, q, r, s);
    return sum;
  };
  const std::array<double, 6> tti = {rotated(0, 0, 0, 0), rotated(0, 0, 1, 1), rotated(1, 1, 1, 1), rotated(0, 1, 0, 1), rotated(0, 0, 0, 1), rotated(1, 1, 0, 1)};
  REQUIRE(std::abs(tti[4]) > 0.05 * c33);  // a real tilt
  auto run = [&](const std::array<double, 6>& c, const std::vector<double>& rx, const std::vector<double>& rz) {
    ElasticModel m;
    m.grid.nx = m.grid.nz = 201, m.grid.dx = m.grid.dz = 5;
    const std::size_t n = m.grid.size();
    m.vp.assign(n, static_cast<float>(std::sqrt(c33 / rho))), m.vs.assign(n, static_cast<float>(std::sqrt(c55 / rho))), m.rho.assign(n, rho);
    m.c11.assign(n, c[0]), m.c13.assign(n, c[1]), m.c33.assign(n, c[2]), m.c55.assign(n, c[3]);
    if (c[4] != 0 || c[5] != 0) m.c15.assign(n, c[4]), m.c35.assign(n, c[5]);
    ElasticOptions o;
    o.order = 8, o.t_max = 0.4, o.f_dominant = 15;
    o.dt = 0.5 * elastic_max_stable_dt(m, o);
    ElasticSolver s(m, o);
    s.add_moment(500, 500, 1, 1, 0, [](double t) { return 1e6 * ricker(t - 0.1, 15); });
    s.add_receivers(rx, rz);
    s.run();
    return s.recording();
  };
  const double r = 300, d45 = r / std::sqrt(2.0);
  const std::vector<std::array<double, 2>> dirs = {{r, 0}, {0, r}, {d45, d45}};
  std::vector<double> ux, uz, tx, tz;
  for (const auto& d : dirs) {
    ux.push_back(500 + d[0]), uz.push_back(500 + d[1]);
    tx.push_back(500 + R[0][0] * d[0] + R[0][1] * d[1]), tz.push_back(500 + R[1][0] * d[0] + R[1][1] * d[1]);
  }
  const ElasticRecording a = run(vti, ux, uz), b = run(tti, tx, tz);
  REQUIRE(a.dt == Approx(b.dt).epsilon(0.02));
  for (std::size_t j = 0; j < dirs.size(); ++j) {
    // b at a's sample times (the CFL limits differ slightly): linear interpolation.
    std::vector<double> ref(a.n_samples);
    for (int k = 0; k < a.n_samples; ++k) ref[k] = a.p[j * a.n_samples + k];
    std::vector<float> bi(a.n_samples, 0.0f);
    for (int k = 0; k < a.n_samples; ++k) {
      const double f = k * a.dt / b.dt;
      const int i0 = std::min(static_cast<int>(f), b.n_samples - 2);
      bi[k] = static_cast<float>((1 - (f - i0)) * b.p[j * b.n_samples + i0] + (f - i0) * b.p[j * b.n_samples + i0 + 1]);
    }
    INFO("direction " << j << ": pressure misfit tilted against rotated VTI " << misfit(bi.data(), ref));
    CHECK(misfit(bi.data(), ref) < 0.02);
  }
}

TEST_CASE("tilted cells under water and a free surface: refused within five rows of it, bounded deeper", "[seismic]") {
  // The pipeline's case: a water layer (6 rows) over rock whose crack sets tilt cell by cell.
  // Rock VTI (vp0 3000, vs0 1500 m/s, rho 2400, epsilon 0.15, delta 0.05) turned per cell by a
  // random angle in [-40, 40] deg (rockphys::rotated_xz), free surface on the water. The water's
  // cells (c55 = 0, singular [[c11, c13], [c13, c33]]) gave NaN within 50 steps before their
  // strain rates were left out of the couplings. Bounded over 20,000 steps (the water-layer
  // criterion above), the energy after the source stops below 1e-3 of its peak.
  const double rho = 2400, c33 = rho * 3000 * 3000, c55 = rho * 1500 * 1500, eps = 0.15, delta = 0.05;
  const double c11 = c33 * (1 + 2 * eps), c13 = std::sqrt(2 * delta * c33 * (c33 - c55) + (c33 - c55) * (c33 - c55)) - c55;
  rockphys::Stiffness vti = rockphys::Stiffness::Zero();
  vti(0, 0) = vti(1, 1) = c11, vti(2, 2) = c33, vti(0, 2) = vti(2, 0) = vti(1, 2) = vti(2, 1) = c13;
  vti(0, 1) = vti(1, 0) = c11 - 2 * c55, vti(3, 3) = vti(4, 4) = vti(5, 5) = c55;  // the 6x6 of the x-z constants
  auto model = [&](int first_tilted_row) {
    ElasticModel m = homogeneous(80, 70, 5, 3000, 1500, static_cast<float>(rho));
    const std::size_t n = m.grid.size();
    m.c11.assign(n, 0), m.c13.assign(n, 0), m.c33.assign(n, 0), m.c55.assign(n, 0), m.c15.assign(n, 0), m.c35.assign(n, 0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> angle(-40, 40);
    for (int k = 0; k < m.grid.nz; ++k)
      for (int i = 0; i < m.grid.nx; ++i) {
        const std::size_t c = m.grid.index(k, i);
        if (k < 6) {  // water
          m.vp[c] = 1500, m.vs[c] = 0, m.rho[c] = 1000;
          m.c11[c] = m.c13[c] = m.c33[c] = static_cast<float>(1000.0 * 1500 * 1500);
          continue;
        }
        const rockphys::Stiffness t = rockphys::rotated_xz(vti, k >= first_tilted_row ? angle(rng) * 3.14159265358979323846 / 180 : 0.0);
        m.c11[c] = static_cast<float>(t(0, 0)), m.c13[c] = static_cast<float>(t(0, 2)), m.c33[c] = static_cast<float>(t(2, 2));
        m.c55[c] = static_cast<float>(t(4, 4)), m.c15[c] = static_cast<float>(t(0, 4)), m.c35[c] = static_cast<float>(t(2, 4));
      }
    return m;
  };
  // Tilted rock from the surface down (the water rows replaced by row 10's tilted rock).
  ElasticModel near = model(0);
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i < near.grid.nx; ++i) {
      const std::size_t c = near.grid.index(k, i), below = near.grid.index(10, i);
      near.vp[c] = near.vp[below], near.vs[c] = near.vs[below], near.rho[c] = near.rho[below];
      for (auto* f : {&near.c11, &near.c13, &near.c33, &near.c55, &near.c15, &near.c35}) (*f)[c] = (*f)[below];
    }
  REQUIRE_THROWS_WITH(ElasticSolver(near, long_run_options(4)), Catch::Matchers::Contains("within 5 rows of the free surface"));
  const ElasticModel deep = model(6);
  check_bounded(long_run(deep, long_run_options(4), 200, 100, 20000, 15000), 1e-3);
}

TEST_CASE("the elastic two-step sweep gives two steps of the row sweeps bit for bit, orders 2 to 8, 1-3 threads, free surface or not", "[seismic]") {
  // Random fields, coefficients and CPML memories on layouts above the threading threshold
  // (thick blocks, blocks near the band limit, and one too thin to split); hooks that add to
  // each velocity and stress row (as forces, moments and the sponge do) and read it back:
  // update_two_steps must equal update_velocity, hooks, update_stress, hooks, images, twice.
  namespace ek = elastic_kernel;
  const int threads_before = omp_get_max_threads();
  for (const ek::Layout L : {ek::Layout(700, 620), ek::Layout(7000, 60), ek::Layout(40000, 12)})
    for (int order : {2, 4, 8}) {
      CAPTURE(L.nx, L.nz, order);
      REQUIRE(static_cast<long>(L.nx) * L.nz >= kernel::min_cells_for_threads);
      std::mt19937 gen(11);
      std::uniform_real_distribution<float> u(-1.0f, 1.0f), pos(0.01f, 0.1f);
      auto field = [&](auto& d) {
        std::vector<float> v(L.size(), 0.0f);
        for (int k = 0; k < L.nz; ++k)
          for (int i = 0; i < L.nx; ++i) v[L.at(k, i)] = d(gen);
        return v;
      };
      const std::vector<std::vector<float>> f0 = {field(u), field(u), field(u), field(u), field(u)};
      const std::vector<std::vector<float>> c0 = {field(pos), field(pos), field(pos), field(pos), field(pos), field(pos)};
      ek::Stencil st;
      const std::vector<double> c = staggered_coefficients(order, FdCoefficients::taylor);
      st.n = static_cast<int>(c.size());
      for (int m = 0; m < st.n; ++m) st.c[m] = static_cast<float>(c[m]);
      for (int n = 1; n <= st.n; ++n) {
        const std::vector<double> r = staggered_coefficients(2 * n, FdCoefficients::taylor);
        for (int m = 0; m < n; ++m) st.reduced[n - 1][m] = static_cast<float>(r[m]);
      }
      for (int threads : {1, 2, 3})
        for (bool fs : {false, true}) {
          CAPTURE(threads, fs);
          omp_set_num_threads(threads);
          ek::Cpml cp0;
          cp0.n_left = cp0.n_right = cp0.n_bottom = 6, cp0.n_top = fs ? 0 : 6;
          for (auto* v : {&cp0.ax_int, &cp0.bx_int, &cp0.ax_half, &cp0.bx_half}) v->resize(12);
          for (auto* v : {&cp0.az_int, &cp0.bz_int, &cp0.az_half, &cp0.bz_half}) v->resize(cp0.n_top + cp0.n_bottom);
          for (auto* v : {&cp0.ax_int, &cp0.bx_int, &cp0.ax_half, &cp0.bx_half, &cp0.az_int, &cp0.bz_int, &cp0.az_half, &cp0.bz_half})
            for (float& x : *v) x = pos(gen);
          for (auto* v : {&cp0.x_dsxx, &cp0.x_dsxz, &cp0.x_dvx, &cp0.x_dvz}) v->assign(static_cast<std::size_t>(L.nz) * 12, 0.0f);
          for (auto* v : {&cp0.z_dsxz, &cp0.z_dszz, &cp0.z_dvz, &cp0.z_dvx}) v->assign(static_cast<std::size_t>(cp0.n_top + cp0.n_bottom) * L.nx, 0.0f);
          for (auto* v : {&cp0.x_dsxx, &cp0.x_dsxz, &cp0.x_dvx, &cp0.x_dvz, &cp0.z_dsxz, &cp0.z_dszz, &cp0.z_dvz, &cp0.z_dvx})
            for (float& x : *v) x = u(gen);
          std::vector<std::vector<float>> fa = f0, fb = f0;
          ek::Cpml ca = cp0, cb = cp0;
          auto fields = [](std::vector<std::vector<float>>& v) { return ek::Fields{v[0].data(), v[1].data(), v[2].data(), v[3].data(), v[4].data()}; };
          const ek::Coefficients co{c0[0].data(), c0[1].data(), c0[2].data(), c0[3].data(), c0[4].data(), c0[5].data()};
          // A hook's mark on row k at a level: vz (velocity) or sxz (stress) at one column; and
          // what it read there.
          std::vector<float> read_a(4 * L.nz), read_b(4 * L.nz);
          std::vector<int> calls(4 * L.nz, 0);
          auto mark = [&](std::vector<std::vector<float>>& v, std::vector<float>& read, int level, bool velocity, int k) {
            const int slot = (level - 1) * 2 + (velocity ? 0 : 1);
            float& x = v[velocity ? 1 : 4][L.at(k, (5 * k + level) % L.nx)];
            x += 0.01f * static_cast<float>(level);
            read[slot * L.nz + k] = v[velocity ? 0 : 2][L.at(k, (3 * k) % L.nx)];
          };
          for (int level = 1; level <= 2; ++level) {
            ek::update_velocity(L, st, fields(fa), co, ca);
            for (int k = 0; k < L.nz; ++k) mark(fa, read_a, level, true, k);
            ek::update_stress(L, st, fields(fa), co, ca, fs);
            for (int k = 0; k < L.nz; ++k) mark(fa, read_a, level, false, k);
            if (fs && level == 1) ek::image_stresses(L, fields(fa));
          }
          ek::StepHooks hooks;
          hooks.after_velocity = [&](int level, int k) { ++calls[((level - 1) * 2) * L.nz + k], mark(fb, read_b, level, true, k); };
          hooks.after_stress = [&](int level, int k) { ++calls[((level - 1) * 2 + 1) * L.nz + k], mark(fb, read_b, level, false, k); };
          ek::update_two_steps(L, st, fields(fb), co, cb, fs, hooks);
          // Mismatches counted (a vector comparison would print the vectors).
          auto differ = [](const std::vector<float>& a, const std::vector<float>& b) {
            long n = 0, first = -1;
            for (std::size_t q = 0; q < a.size(); ++q)
              if (a[q] != b[q] && n++ == 0) first = static_cast<long>(q);
            return std::pair{n, first};
          };
          CHECK(std::all_of(calls.begin(), calls.end(), [](int n) { return n == 1; }));
          CHECK(differ(read_a, read_b).first == 0);
          for (int q = 0; q < 5; ++q) {
            const auto [n, first] = differ(fa[q], fb[q]);
            CAPTURE(q, first, first / L.stride - ek::Layout::halo);
            CHECK(n == 0);
          }
          for (auto m : {&ek::Cpml::x_dsxx, &ek::Cpml::x_dsxz, &ek::Cpml::x_dvx, &ek::Cpml::x_dvz, &ek::Cpml::z_dsxz, &ek::Cpml::z_dszz,
                         &ek::Cpml::z_dvz, &ek::Cpml::z_dvx})
            CHECK(differ(ca.*m, cb.*m).first == 0);
        }
    }
  omp_set_num_threads(threads_before);
}

TEST_CASE("the elastic solver's two-step advance records what step() does, bit for bit", "[seismic]") {
  // A slow surface layer (the sponge on), a free surface or not, a force and a moment near the
  // surface and one deep, receivers on the surface (vz from the traction-free slope), near it and
  // deep, an odd number of steps: run() (two steps per sweep) against step() alone; orders 4
  // and 8, 1 and 2 threads; the recordings and the energy at the end, exactly.
  ElasticModel m = homogeneous(700, 600, 5, 4500, 2600, 2500);
  set_rows(m, 0, 4, 1800, 360, 1900);
  const int threads_before = omp_get_max_threads();
  struct Config {
    int order;
    bool fs;
    int n_pml;  // 2: the stencils near the top and bottom reach halo rows, advance() takes single steps
  };
  for (const Config cf : {Config{4, false, 20}, Config{4, true, 20}, Config{8, false, 20}, Config{8, true, 20}, Config{4, false, 2}})
      for (int threads : {1, 2}) {
        const int order = cf.order;
        const bool fs = cf.fs;
        CAPTURE(order, fs, cf.n_pml, threads);
        omp_set_num_threads(threads);
        ElasticOptions o;
        o.order = order, o.free_surface = fs, o.f_dominant = 30, o.n_pml = cf.n_pml;
        o.t_max = 41 * 0.9 * elastic_max_stable_dt(m, o);
        std::vector<ElasticRecording> rec;
        std::vector<double> energy;
        for (bool paired : {false, true}) {
          ElasticSolver s(m, o);
          s.add_force(1000, 12, ForceDirection::z, [](double t) { return 1e6 * ricker(t - 0.02, 30); });
          s.add_force(2000, 1500, ForceDirection::x, [](double t) { return 1e6 * ricker(t - 0.02, 30); });
          s.add_moment(1500, 7, 1e6, 2e6, 5e5, [](double t) { return ricker(t - 0.02, 30); });
          s.add_moment(900, 0, 1e6, 1e6, 0, [](double t) { return ricker(t - 0.02, 30); });  // on the surface, under a receiver
          s.add_moment(40, 2900, 1e6, 1e6, 0, [](double t) { return ricker(t - 0.01, 30); });  // in the sponge
          s.add_receivers({900, 1111.1, 1600, 2500, 60}, {0, 3.3, 10, 1400, 2800});
          if (paired)
            s.run();
          else
            while (s.step_index() < s.n_steps()) s.step();
          rec.push_back(s.recording());
          energy.push_back(s.energy());
        }
        REQUIRE(rec[0].n_samples % 2 == 0);  // n_steps odd: the last advance is one step
        CHECK(rec[0].vx == rec[1].vx);
        CHECK(rec[0].vz == rec[1].vz);
        CHECK(rec[0].p == rec[1].p);
        CHECK(energy[0] == energy[1]);
      }
  omp_set_num_threads(threads_before);
}
