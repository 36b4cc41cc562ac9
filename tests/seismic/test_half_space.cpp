// Tests of Garvin's buried explosive line source in an elastic half-space (seismic/half_space.h)
// and, against it, of the elastic FD solver's free surface (seismic/elastic_fd.h).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <map>
#include <vector>

#include "core/error.h"
#include "seismic/elastic_fd.h"
#include "seismic/half_space.h"
#include "seismic/wavelet.h"

using namespace fourd;
using namespace fourd::seismic;

namespace {

constexpr double pi = 3.14159265358979323846;
using cplx = std::complex<double>;

// The medium and source of the FD comparisons: vp/vs = 1.732 (a Poisson solid), a 15 Hz Ricker
// moment of 1e6 N m/m at t0 = 0.1 s, 200 m deep.
constexpr double vp = 3000, vs = 1732, rho = 2000, f0 = 15, t0 = 0.1, amplitude = 1e6, h = 200;
double moment(double t) { return amplitude * ricker(t - t0, f0); }

// d^2/dt^2 of ricker(t, f): -2 a (3 - 12 a t^2 + 4 a^2 t^4) exp(-a t^2), a = pi^2 f^2.
double ricker_second_derivative(double t, double f) {
  const double a = pi * pi * f * f;
  return -2 * a * (3 - 12 * a * t * t + 4 * a * a * t * t * t * t) * std::exp(-a * t * t);
}

// Radial velocity (m/s) of the full-space explosion at distance r (m), time t (s), from the
// time-domain Green's function: phi = -(M0 *_t G) / (rho vp^2), G = H(t - r/vp) /
// (2 pi sqrt(t^2 - r^2/vp^2)) (half_space.h (1)). With tau = (r/vp) cosh s the wavefront's
// inverse square root goes away, phi = -1/(2 pi rho vp^2) int_0^inf M0(t - (r/vp) cosh s) ds, so
//   v_r = d/dt d/dr phi = 1/(2 pi rho vp^3) int_0^inf cosh s M0''(t - (r/vp) cosh s) ds,
// Simpson's rule over the s where the Ricker is above 1e-20 of its peak (|tau - t0| < 0.25 s);
// 4000 intervals resolve the smooth integrand to ~1e-10.
double full_space_radial_velocity(double r, double t) {
  const double arrival = r / vp;
  if (t <= arrival) return 0.0;
  const double s0 = std::acosh(std::max(1.0, (t - t0 - 0.25) / arrival)), s1 = std::acosh(std::max(1.0, (t - t0 + 0.25) / arrival));
  const int n = 4000;
  const double ds = (s1 - s0) / n;
  double sum = 0;
  for (int j = 0; j <= n; ++j) {
    const double s = s0 + j * ds;
    const double value = std::cosh(s) * amplitude * ricker_second_derivative(t - arrival * std::cosh(s) - t0, f0);
    sum += value * (j == 0 || j == n ? 1 : (j % 2 ? 4 : 2));
  }
  return sum * ds / 3 / (2 * pi * rho * vp * vp * vp);
}

// Relative L2 misfit of a trace (float or double) against a reference.
template <typename T>
double misfit(const T* a, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (std::size_t n = 0; n < ref.size(); ++n) num += (a[n] - ref[n]) * (a[n] - ref[n]), den += ref[n] * ref[n];
  return std::sqrt(num / den);
}

// Lag (s) of trace a behind b from their cross-correlation's peak, refined by a parabola.
template <typename T>
double lag(const T* a, const std::vector<double>& b, double dt, int max_lag) {
  const int n = static_cast<int>(b.size());
  std::vector<double> c(2 * max_lag + 1, 0.0);
  int best = 0;
  for (int l = -max_lag; l <= max_lag; ++l) {
    for (int k = std::max(0, -l); k < std::min(n, n - l); ++k) c[l + max_lag] += a[k + l] * b[k];
    if (c[l + max_lag] > c[best + max_lag]) best = l;
  }
  if (best == -max_lag || best == max_lag) return best * dt;
  const double y0 = c[best + max_lag - 1], y1 = c[best + max_lag], y2 = c[best + max_lag + 1];
  return (best + 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)) * dt;
}

}  // namespace

TEST_CASE("the half-space reference without its free surface is the full-space explosion of the time-domain Green's function",
          "[seismic]") {
  // Two receivers 500 m and 427 m from the source, one below it (the downgoing direct wave) and
  // one above it (upgoing, vz < 0 for the outward push), compared with the Green's-function
  // convolution of half_space.h (1), which shares nothing with the kx integral but the physics.
  // The brief's target is 0.1 %; f_max = 5 f0 leaves out 1e-8 of the velocity spectrum
  // [measured 2.2e-8 below, 2.0e-8 above; 1e-5 with f_max = 4 f0].
  const double dt = 0.5e-3;
  const int n = 1000;
  struct Receiver {
    double x, z;
  };
  for (const Receiver rc : {Receiver{300, h + 400}, Receiver{-400, h - 150}}) {
    CAPTURE(rc.x, rc.z);
    const auto trace = garvin_line_explosion(vp, vs, rho, h, {rc.x}, rc.z, moment, dt, n, 5 * f0, HalfSpaceWaves::direct);
    REQUIRE(trace.size() == 1);
    const double r = std::hypot(rc.x, rc.z - h);
    std::vector<double> vx(n), vz(n);
    for (int k = 0; k < n; ++k) {
      const double vr = full_space_radial_velocity(r, k * dt);
      vx[k] = vr * rc.x / r, vz[k] = vr * (rc.z - h) / r;
    }
    CHECK(misfit(trace[0].vx.data(), vx) < 1e-3);
    CHECK(misfit(trace[0].vz.data(), vz) < 1e-3);
    // Polarity: the first (compressional) swing points away from the source.
    const int first = static_cast<int>(std::ceil((r / vp + t0 - 0.5 / f0) / dt));
    const int peak = static_cast<int>(std::max_element(trace[0].vz.begin() + first, trace[0].vz.begin() + first + 40,
                                                       [](double a, double b) { return std::abs(a) < std::abs(b); }) -
                                      trace[0].vz.begin());
    CHECK(trace[0].vz[peak] * (rc.z - h) > 0);
  }
}

TEST_CASE("the reflected P and S make the surface traction-free at any slowness and frequency", "[seismic]") {
  // Stresses from half_space_spectrum's potentials (header (3), term by term) at z = 0, total vs
  // the incident wave alone, at real and complex frequencies and kx below kp, between kp and
  // ks, between ks and kR (evanescent P and S) and beyond. Rounding of the O(1) terms bounds the
  // ratio near 1e-15 [measured <= 1.1e-14]; 1e-10 is the brief's bound.
  const double cr = rayleigh_velocity(vp, vs);
  for (const cplx omega : {cplx(2 * pi * 15, 0), cplx(2 * pi * 40, 2.0), cplx(0.3, 1.5)}) {
    const double w = omega.real();
    for (const double kx_over_kp : {0.0, 0.3, 0.97, 1.2, vp / vs * 1.04, vp / cr * 1.01, 3.0}) {
      const cplx kx = kx_over_kp * w / vp;
      CAPTURE(omega, kx);
      const HalfSpaceSpectrum total = half_space_spectrum(vp, vs, rho, h, 0.0, kx, omega, HalfSpaceWaves::all);
      const HalfSpaceSpectrum incident = half_space_spectrum(vp, vs, rho, h, 0.0, kx, omega, HalfSpaceWaves::direct);
      const double reference = std::abs(incident.szz) + std::abs(incident.sxz);
      REQUIRE(reference > 0);
      CHECK(std::abs(total.szz) / reference < 1e-10);
      CHECK(std::abs(total.sxz) / reference < 1e-10);
      // The surface displacement in the closed form of header (4) (the 1/nu_p cancelled).
      const FreeSurfaceReflection r = free_surface_reflection(vp, vs, kx, omega);
      const cplx ks2 = omega * omega / (vs * vs), e = std::exp(cplx(0, 1) * r.nu_p * h) / (rho * vp * vp * r.rayleigh_denominator);
      const cplx ux = 2.0 * kx * r.nu_s * ks2 * e, uz = -(ks2 - 2.0 * kx * kx) * ks2 * e;
      CHECK(std::abs(total.ux - ux) <= 1e-12 * std::abs(uz));
      CHECK(std::abs(total.uz - uz) <= 1e-12 * std::abs(uz));
    }
  }
  // Normal incidence: Rpp = -1, no conversion, and the surface moves twice the incident wave.
  const cplx omega(2 * pi * 20, 0);
  const FreeSurfaceReflection normal = free_surface_reflection(vp, vs, 0.0, omega);
  CHECK(std::abs(normal.pp + 1.0) < 1e-14);
  CHECK(std::abs(normal.ps) == 0.0);
  const HalfSpaceSpectrum total = half_space_spectrum(vp, vs, rho, h, 0.0, 0.0, omega, HalfSpaceWaves::all);
  const HalfSpaceSpectrum incident = half_space_spectrum(vp, vs, rho, h, 0.0, 0.0, omega, HalfSpaceWaves::direct);
  CHECK(std::abs(total.uz - 2.0 * incident.uz) < 1e-13 * std::abs(incident.uz));
}

TEST_CASE("the reference's Rayleigh wave travels at cR without spreading and with the Rayleigh ellipticity", "[seismic]") {
  // Poisson solid (lambda = mu): cR = vs sqrt(2 - 2/sqrt(3)) exactly (e.g. Achenbach 1973 §5.11).
  CHECK(rayleigh_velocity(std::sqrt(3.0) * 1000, 1000) == Approx(1000 * std::sqrt(2 - 2 / std::sqrt(3.0))).epsilon(1e-12));
  // At 10 and 20 source depths the Rayleigh pulse dominates the surface record. It comes from
  // the pole of 1/D only, so it tests the pole's treatment (complex frequency, adaptive kx
  // quadrature): a 2D surface wave does not spread (the body waves decay as 1/sqrt(r)), its
  // peak arrives at t0 + x/cR, and |vx| / |vz| is the Rayleigh ellipticity 2 sqrt(1 - xi^2) /
  // (2 - xi^2), xi = cR/vs (0.6812 here). [measured: peaks equal to 0.12 %, at t0 + x/cR to the
  // sample, RMS H/V 0.6789 and 0.6795: the S and P parts in the window shift it by 0.3 %]
  const double dt = 1e-3, cr = rayleigh_velocity(vp, vs), xi = cr / vs;
  const int n = 2800;
  const std::vector<double> x = {2000, 4000};
  const auto traces = garvin_line_explosion(vp, vs, rho, h, x, 0.0, moment, dt, n, 4 * f0);
  double peak[2] = {0, 0};
  for (int j = 0; j < 2; ++j) {
    CAPTURE(x[j]);
    const double arrival = t0 + x[j] / cr;
    double energy_x = 0, energy_z = 0;
    int at = 0;
    for (int k = 0; k < n; ++k) {
      if (std::abs(k * dt - arrival) > 0.15) continue;
      energy_x += traces[j].vx[k] * traces[j].vx[k], energy_z += traces[j].vz[k] * traces[j].vz[k];
      if (std::abs(traces[j].vz[k]) > peak[j]) peak[j] = std::abs(traces[j].vz[k]), at = k;
    }
    CHECK(std::abs(at * dt - arrival) <= 1.5 * dt);
    CHECK(std::sqrt(energy_x / energy_z) == Approx(2 * std::sqrt(1 - xi * xi) / (2 - xi * xi)).epsilon(0.01));
  }
  CHECK(peak[1] == Approx(peak[0]).epsilon(0.005));
}

TEST_CASE("bad half-space inputs are refused with the value and the fix", "[seismic]") {
  const auto call = [](double vs_, double h_, double z, double f_max) {
    return garvin_line_explosion(vp, vs_, rho, h_, {100}, z, moment, 1e-3, 100, f_max);
  };
  CHECK_THROWS_WITH(call(2700, h, 0, 60), Catch::Contains("vp / vs = 1.111") && Catch::Contains("sqrt(4/3)"));
  CHECK_THROWS_WITH(call(vs, -5, 0, 60), Catch::Contains("h = -5 m") && Catch::Contains("below the free surface"));
  CHECK_THROWS_WITH(call(vs, h, -1, 60), Catch::Contains("z = -1 m"));
  CHECK_THROWS_AS(call(vs, h, h, 60), InputError);
  CHECK_THROWS_WITH(call(vs, h, h, 60), Catch::Contains("equals the source depth") && Catch::Contains("move the receivers"));
  CHECK_THROWS_WITH(call(vs, h, 0, 600), Catch::Contains("f_max = 600 Hz") && Catch::Contains("Nyquist"));
}

namespace {

// One FD run of Garvin's problem per order (shared by the tests below): dx = 5 m, dt at 0.2
// of the CFL limit (leapfrog dispersion negligible), a 1600 x 1300 m model (600 m deep, the
// bottom CPML's returns shifted the Rayleigh window's lag by 0.1 ms) with the source 300 m
// from the left edge, surface receivers at offsets 0, 250, 500, 1000 m (5 source depths) and the
// same offsets on the vz rows dz/2, 3dz/2, 5dz/2, 7dz/2, to 0.9 s (the Rayleigh wave has passed
// 1000 m by 0.85 s). The references: Garvin's solution at z = 0 and z = dz/2.
struct GarvinRun {
  ElasticRecording recording;
  std::vector<VelocityTraces> surface, half_cell;  // reference at z = 0 and z = dz/2
  std::vector<VelocityTraces> off_node;            // at z = 0, 0.37 dz beyond each offset (between the grid's columns)
};
constexpr double off_node_shift = 0.37;
constexpr double run_dx = 5;
const std::vector<double> run_offsets = {0, 250, 500, 1000};

const GarvinRun& garvin_run(int order) {
  static std::map<int, GarvinRun> runs;
  auto found = runs.find(order);
  if (found != runs.end()) return found->second;
  const double margin = 300, xs = margin;
  ElasticModel m;
  m.grid.nx = static_cast<int>(std::lround((1000 + 2 * margin) / run_dx)) + 1;
  m.grid.nz = static_cast<int>(std::lround(1300 / run_dx)) + 1;
  m.grid.dx = m.grid.dz = run_dx;
  m.vp.assign(m.grid.size(), vp), m.vs.assign(m.grid.size(), vs), m.rho.assign(m.grid.size(), rho);
  ElasticOptions o;
  o.order = order;
  o.t_max = 0.9;
  o.f_dominant = f0;
  o.free_surface = true;
  o.dt = 0.2 * elastic_max_stable_dt(m, o);
  ElasticSolver s(m, o);
  s.add_moment(xs, h, 1, 1, 0, moment);
  std::vector<double> rx, rz;
  for (double depth : {0.0, 0.5, 1.5, 2.5, 3.5})
    for (double x : run_offsets) rx.push_back(xs + x), rz.push_back(depth * run_dx);
  std::vector<double> off_offsets;
  for (double x : run_offsets) off_offsets.push_back(x + off_node_shift * run_dx), rx.push_back(xs + off_offsets.back()), rz.push_back(0.0);
  s.add_receivers(rx, rz);
  s.run();
  GarvinRun run;
  run.recording = s.recording();
  const int n = run.recording.n_samples;
  run.surface = garvin_line_explosion(vp, vs, rho, h, run_offsets, 0.0, moment, run.recording.dt, n, 5 * f0);
  run.half_cell = garvin_line_explosion(vp, vs, rho, h, run_offsets, 0.5 * run_dx, moment, run.recording.dt, n, 5 * f0);
  run.off_node = garvin_line_explosion(vp, vs, rho, h, off_offsets, 0.0, moment, run.recording.dt, n, 5 * f0);
  return runs.emplace(order, std::move(run)).first->second;
}

}  // namespace

TEST_CASE("the FD free surface reproduces Garvin's solution on its own nodes at orders 4 and 8", "[seismic]") {
  // vx is recorded on the surface row itself (its nodes sit at z = 0) and vz on its first row
  // below, z = dz/2, both without vertical interpolation; vz at z = 0 is extrapolated from the
  // rows dz/2 .. 7dz/2 by the cubic through them (Lagrange weights 35/16, -35/16, 21/16, -5/16),
  // whose own error, measured on the reference, is 0.14-0.31 %. The FD error is the free
  // surface's (its images are cubics, the rows next to it take lower vertical orders) and the
  // 5 m grid's (8 points per S wavelength at 40 Hz). The target is 0.5 % for vx and the
  // vz nodes, the extrapolated vz keeps 1 % (its extrapolation alone takes up to 0.31 %).
  // [measured, order 4 / 8: vx 0.17-0.20 % / 0.20-0.24 %, vz(dz/2) 0.13-0.18 % / 0.12-0.25 %,
  // extrapolated vz 0.35-0.47 % / 0.35-0.55 %; with the antisymmetric images of Levander (1988)
  // vx was 0.50-0.62 %]
  // The Rayleigh wave's lag at 1000 m, windowed, must stay below 0.1 ms: at 15 Hz a phase
  // error of 2 pi 15 Hz 0.1 ms = 0.009 rad, a 0.9 % misfit by itself [0.018 ms / 0.018 ms].
  const double lagrange[4] = {35.0 / 16, -35.0 / 16, 21.0 / 16, -5.0 / 16};
  const double cr = rayleigh_velocity(vp, vs);
  for (int order : {4, 8}) {
    const GarvinRun& run = garvin_run(order);
    const ElasticRecording& rec = run.recording;
    const int n = rec.n_samples;
    const std::size_t n_off = run_offsets.size();
    for (std::size_t j = 0; j < n_off; ++j) {
      CAPTURE(order, run_offsets[j]);
      const float* vx0 = rec.vx.data() + j * n;
      const float* vz_half = rec.vz.data() + (n_off + j) * n;
      std::vector<double> vz_extrapolated(n, 0.0);
      for (int q = 0; q < 4; ++q)
        for (int k = 0; k < n; ++k) vz_extrapolated[k] += lagrange[q] * rec.vz[((q + 1) * n_off + j) * n + k];
      if (j > 0) CHECK(misfit(vx0, run.surface[j].vx) < 0.005);  // vx = 0 above the source
      CHECK(misfit(vz_half, run.half_cell[j].vz) < 0.005);
      CHECK(misfit(vz_extrapolated.data(), run.surface[j].vz) < 0.01);
      if (run_offsets[j] == 1000) {
        // Rayleigh window only (the P and S have passed): its lag behind the reference.
        std::vector<double> ref(n, 0.0);
        std::vector<float> fd(n, 0.0f);
        for (int k = 0; k < n; ++k)
          if (std::abs(k * rec.dt - t0 - run_offsets[j] / cr) < 0.1) ref[k] = run.surface[j].vx[k], fd[k] = vx0[k];
        CHECK(std::abs(lag(fd.data(), ref, rec.dt, 20)) < 0.1e-3);
      }
    }
  }
}

TEST_CASE("the FD solver's receivers on the free surface match Garvin's solution at orders 4 and 8", "[seismic]") {
  // Receivers at z = 0 as a user puts them: vx on its own surface nodes, vz by the solver's
  // cubic through the three vz rows below with the traction-free slope at the surface
  // (elastic_fd.cpp surface_vz). Read from an image row, which holds no field, the surface vz
  // was 9-12 % off; by the cubic Lagrange extrapolation from four rows below (the test above's)
  // 0.35-0.55 %. Bound 0.5 %, the target [measured 0.03-0.21 %, orders 4 and 8].
  for (int order : {4, 8}) {
    const GarvinRun& run = garvin_run(order);
    const int n = run.recording.n_samples;
    for (std::size_t j = 0; j < run_offsets.size(); ++j) {
      CAPTURE(order, run_offsets[j]);
      const double mz = misfit(run.recording.vz.data() + j * n, run.surface[j].vz);
      const double mx = j > 0 ? misfit(run.recording.vx.data() + j * n, run.surface[j].vx) : 0.0;
      CAPTURE(mz, mx);
      CHECK(mz < 0.005);
      CHECK(mx < 0.005);
      // Between the grid's columns (0.37 dx on): the x sinc combined with the vx derivative's
      // stencil in the vz receiver, and the vx receiver's own sinc; vx left out beside the
      // source's axis, where it is nearly 0 [measured: vz 0.05-0.25 %, vx
      // 0.19-0.27 %, orders 4 and 8; on the columns 0.03-0.21 % and 0.16-0.24 %].
      const std::size_t off = 5 * run_offsets.size() + j;
      const double oz = misfit(run.recording.vz.data() + off * n, run.off_node[j].vz);
      const double ox = j > 0 ? misfit(run.recording.vx.data() + off * n, run.off_node[j].vx) : 0.0;
      CAPTURE(oz, ox);
      CHECK(oz < 0.005);
      CHECK(ox < 0.005);
    }
  }
}
