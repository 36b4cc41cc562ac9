// The elastic FD solver's validation cases (`fourd validate elastic.`; docs/validation.md):
// misfits in percent (relative L2 over the record) against analytic solutions, at the grid the
// issue names (dx 5 m, f0 15 Hz, vp 3000, vs 1732 m/s), the default dt, with the time
// dispersion removed as `fourd wave` does by default (and without, for the record).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "seismic/elastic_fd.h"
#include "seismic/elastic_validation.h"
#include "seismic/fd_coefficients.h"
#include "seismic/green.h"
#include "seismic/half_space.h"
#include "seismic/time_dispersion.h"
#include "seismic/viscoelastic.h"
#include "seismic/wavelet.h"

namespace fourd::seismic {

using validation::Compare;
using validation::Result;
using validation::Table;

namespace {

constexpr double vp = 3000, vs = 1732, rho = 2000, f0 = 15, t0 = 0.1;
double ricker_source(double t) { return 1e6 * ricker(t - t0, f0); }

ElasticModel homogeneous(double x_min, double x_max, double z_max, double dx) {
  ElasticModel m;
  m.grid.x0 = x_min, m.grid.z0 = 0;
  m.grid.nx = static_cast<int>(std::lround((x_max - x_min) / dx)) + 1;
  m.grid.nz = static_cast<int>(std::lround(z_max / dx)) + 1;
  m.grid.dx = m.grid.dz = dx;
  m.vp.assign(m.grid.size(), static_cast<float>(vp));
  m.vs.assign(m.grid.size(), static_cast<float>(vs));
  m.rho.assign(m.grid.size(), static_cast<float>(rho));
  return m;
}

double misfit(const std::vector<double>& a, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (std::size_t n = 0; n < ref.size(); ++n) num += (a[n] - ref[n]) * (a[n] - ref[n]), den += ref[n] * ref[n];
  return std::sqrt(num / den);
}

// A run's traces (vx then vz per receiver), raw or with the time dispersion removed (the source
// then pre-distorted too).
struct Traces {
  double dt = 0;
  int n = 0;
  std::vector<std::vector<double>> vx, vz;
};
enum class Source { force_x, explosion };
Traces run(const ElasticModel& m, ElasticOptions o, Source type, double xs, double zs, const std::vector<double>& rx,
           const std::vector<double>& rz, bool remove_dispersion) {
  ElasticSolver s(m, o);
  const double band = 4 * f0;  // |W(4 f0)| = 5e-6 of the Ricker's peak
  const Wavelet w = remove_dispersion ? sampled_wavelet(predistort_source(ricker_source, s.dt(), s.n_steps() + 2, band), s.dt())
                                      : Wavelet(ricker_source);
  if (type == Source::force_x)
    s.add_force(xs, zs, ForceDirection::x, w);
  else
    s.add_moment(xs, zs, 1, 1, 0, w);
  s.add_receivers(rx, rz);
  s.run();
  const ElasticRecording& rec = s.recording();
  Traces t;
  t.dt = rec.dt, t.n = rec.n_samples;
  for (std::size_t r = 0; r < rx.size(); ++r)
    for (int c = 0; c < 2; ++c) {
      const float* tr = (c == 0 ? rec.vx : rec.vz).data() + r * rec.n_samples;
      std::vector<double> v(tr, tr + rec.n_samples);
      if (remove_dispersion) v = remove_time_dispersion(tr, rec.n_samples, rec.dt, band, true);
      (c == 0 ? t.vx : t.vz).push_back(std::move(v));
    }
  return t;
}

// A point force in the full space against the analytic Green's tensor (seismic/green.h).
Result point_force() {
  Result r;
  const double dx = 5, d = 250 / std::sqrt(2.0);
  const ElasticModel m = homogeneous(0, 1000, 1000, dx);
  const std::vector<double> rx = {750, 500 + d}, rz = {500, 500 + d};
  Table t{"Point force along x at (500, 500) m, 15 Hz Ricker, dx 5 m; relative L2 misfit (%) against the analytic 2D response, "
          "near field included; receivers 250 m along the force (vx) and at 45 deg (vx, vz)",
          {"order", "coefficients", "dt (ms)", "time dispersion", "vx along", "vx at 45 deg", "vz at 45 deg"},
          {}};
  for (int order : {2, 4, 8})
    for (bool remove : {false, true}) {
      ElasticOptions o;
      o.order = order;
      o.t_max = 0.45;
      o.f_dominant = f0;
      const Traces tr = run(m, o, Source::force_x, 500, 500, rx, rz, remove);
      double worst = 0;
      std::vector<std::string> row = {fmt::format("{}", order), "taylor", fmt::format("{:.3f}", tr.dt * 1e3), remove ? "removed" : "raw"};
      for (int k = 0; k < 3; ++k) {
        const int rec = k == 0 ? 0 : 1;
        const VelocityTraces a = elastic_line_force(vp, vs, rho, true, rx[rec] - 500, rz[rec] - 500, ricker_source, tr.dt, tr.n, 4 * f0);
        const double e = misfit(k == 2 ? tr.vz[rec] : tr.vx[rec], k == 2 ? a.vz : a.vx);
        worst = std::max(worst, e);
        row.push_back(fmt::format("{:.3f}", 100 * e));
      }
      t.rows.push_back(row);
      if (remove && order >= 4)
        r.figures.push_back({fmt::format("order {}, default dt, time dispersion removed: worst misfit", order), 100 * worst, 0, 0.5,
                             Compare::at_most, "%"});
    }
  r.tables.push_back(t);
  r.notes.push_back("The issue's target is 0.5 % at dx 5 m (the peers measured 0.7-2.2 % for a force); order 2 at dx 5 m "
                    "(8.7 points per S wavelength at 40 Hz) is shown for scale.");
  return r;
}

// Attenuation: a point force in a medium of Qp 40, Qs 25 (three standard linear solids over
// 3-45 Hz) against the viscoelastic Green's tensor of the same Q(w) (green.h, viscoelastic.h).
Result attenuation() {
  Result r;
  const double dx = 5, d = 250 / std::sqrt(2.0), qp = 40, qs = 25;
  ElasticModel m = homogeneous(0, 1000, 1000, dx);
  m.qp.assign(m.grid.size(), static_cast<float>(qp)), m.qs.assign(m.grid.size(), static_cast<float>(qs));
  const std::vector<double> rx = {750, 500 + d, 850}, rz = {500, 500 + d, 500};
  ElasticOptions o;
  o.order = 8, o.t_max = 0.45, o.f_dominant = f0, o.q_f_min = 3, o.q_f_max = 45, o.q_f_ref = f0;
  const Traces tr = run(m, o, Source::force_x, 500, 500, rx, rz, true);
  const Sls sls = make_sls(3, 3, 45);
  const double tp = sls.fit(qp), ts = sls.fit(qs);
  const double p_r = sls.relaxed_modulus(tp, rho, vp, f0), mu_r = sls.relaxed_modulus(ts, rho, vs, f0);
  auto cp = [&](double om) { return std::sqrt(p_r * sls.modulus(tp, om) / rho); };
  auto cs = [&](double om) { return std::sqrt(mu_r * sls.modulus(ts, om) / rho); };
  Table t{"Point force along x, Qp 40, Qs 25 (3 solids, 3-45 Hz, velocities at 15 Hz), order 8, dx 5 m, default dt, time dispersion "
          "removed; relative L2 misfit (%) against the viscoelastic 2D response, and the elastic response's (the attenuation's size)",
          {"receiver", "component", "misfit (%)", "elastic response's misfit (%)"},
          {}};
  const char* names[3] = {"250 m along the force", "250 m at 45 deg", "350 m along the force"};
  double worst = 0;
  for (int k = 0; k < 3; ++k) {
    const VelocityTraces a = viscoelastic_line_force(cp, cs, rho, true, rx[k] - 500, rz[k] - 500, ricker_source, tr.dt, tr.n, 4 * f0);
    const VelocityTraces e = elastic_line_force(vp, vs, rho, true, rx[k] - 500, rz[k] - 500, ricker_source, tr.dt, tr.n, 4 * f0);
    for (int c = 0; c < (k == 1 ? 2 : 1); ++c) {
      const double mis = misfit(c == 0 ? tr.vx[k] : tr.vz[k], c == 0 ? a.vx : a.vz);
      worst = std::max(worst, mis);
      t.rows.push_back({names[k], c == 0 ? "vx" : "vz", fmt::format("{:.3f}", 100 * mis),
                        fmt::format("{:.1f}", 100 * misfit(c == 0 ? tr.vx[k] : tr.vz[k], c == 0 ? e.vx : e.vz))});
    }
  }
  r.tables.push_back(t);
  r.figures.push_back({"worst misfit against the viscoelastic response", 100 * worst, 0, 0.5, Compare::at_most, "%"});
  r.figures.push_back({"Q(w) of the solids over 3-45 Hz: largest deviation from Qp = 40", 100 * sls.max_q_error(qp), 0, 10, Compare::at_most, "%"});
  r.figures.push_back({"Q(w) of the solids over 3-45 Hz: largest deviation from Qs = 25", 100 * sls.max_q_error(qs), 0, 15, Compare::at_most, "%"});
  r.notes.push_back("The reference has the solids' own Q(w), so the misfit measures the memory variables' time stepping and the space "
                    "scheme; the Q(w) rows measure how constant the three solids keep Q (their ripple over a 15x band).");
  return r;
}

// Garvin's problem: an explosion 200 m deep under a free surface, receivers on the surface out
// to 10 source depths, against the frequency-wavenumber reference (seismic/half_space.h). The
// model is 1400 m deep: at 700 m the bottom CPML's grazing returns reached the 2000 m receiver
// (its vz 0.48 % off, 0.25 % in the deeper model with the same scheme).
Result garvin() {
  Result r;
  const double dx = 5, h = 200;
  const std::vector<double> offsets = {250, 500, 1000, 2000};
  const ElasticModel m = homogeneous(-300, 2300, 1400, dx);
  std::vector<double> rx(offsets), rz(offsets.size(), 0.0);
  Table t{"Explosion 200 m deep under a free surface (Garvin 1956), dx 5 m, 15 Hz Ricker; relative L2 misfit (%) of the surface "
          "velocities against the frequency-wavenumber reference",
          {"order", "dt (ms)", "time dispersion", "component", "250 m", "500 m", "1000 m", "2000 m"},
          {}};
  for (int order : {4, 8})
    for (bool remove : {false, true}) {
      ElasticOptions o;
      o.order = order;
      o.t_max = 1.6;
      o.f_dominant = f0;
      o.free_surface = true;
      const Traces tr = run(m, o, Source::explosion, 0, h, rx, rz, remove);
      const std::vector<VelocityTraces> ref = garvin_line_explosion(vp, vs, rho, h, offsets, 0.0, ricker_source, tr.dt, tr.n, 5 * f0);
      double worst = 0;
      for (int c = 0; c < 2; ++c) {
        std::vector<std::string> row = {fmt::format("{}", order), fmt::format("{:.3f}", tr.dt * 1e3), remove ? "removed" : "raw", c ? "vz" : "vx"};
        for (std::size_t j = 0; j < offsets.size(); ++j) {
          const double e = misfit(c ? tr.vz[j] : tr.vx[j], c ? ref[j].vz : ref[j].vx);
          worst = std::max(worst, e);
          row.push_back(fmt::format("{:.3f}", 100 * e));
        }
        t.rows.push_back(row);
      }
      if (remove)
        r.figures.push_back({fmt::format("order {}, default dt, time dispersion removed: worst surface misfit to 10 source depths", order),
                             100 * worst, 0, 0.5, Compare::at_most, "%"});
    }
  r.tables.push_back(t);
  r.notes.push_back("Bound 0.5 %, the issue's target. The stress images above the surface are the cubics through the zero traction "
                    "and the three rows below (elastic_kernel.h); the antisymmetric images of Levander (1988) left the surface row's "
                    "d sxz / dz first-order accurate and these figures at 0.49-0.85 % (vx). The surface vz receivers use the "
                    "traction-free slope at the surface (0.21-0.42 % without it). The peers measured 1.1-18 % here.");
  return r;
}

// The CPML's reflection: a 20-cell layer 100 m from a source, receivers at the source's height
// whose boundary reflections hit at 0-60 deg, against the same run on a grid 1 km larger on
// every side (no reflection within the record).
Result cpml() {
  Result r;
  const double dx = 5, zs = 100;
  const std::vector<double> angles = {0, 15, 30, 45, 60};
  std::vector<double> rx, rz;
  for (double a : angles) rx.push_back(std::max(10.0, 2 * zs * std::tan(a * 3.14159265358979323846 / 180))), rz.push_back(zs);
  Table t{"CPML of 20 cells (R 1e-4), source 100 m from the top and bottom layers; the boundary wave at receivers 100 m from "
          "them, relative to the direct wave's peak particle velocity there; alpha profile linear (the default here) and constant "
          "(what the solver picks under a slow shear layer, ElasticOptions::cpml_alpha)",
          {"alpha", "incidence (deg)", "offset (m)", "vx reflected / direct", "vz reflected / direct"},
          {}};
  const ElasticModel small = homogeneous(-100, 450, 200, dx);
  const ElasticModel large = homogeneous(-1100, 1450, 2200, dx);
  ElasticOptions o;
  o.t_max = 0.4;
  o.f_dominant = f0;
  std::vector<double> rz_large(rz.size(), zs + 1000);
  const Traces b = run(large, o, Source::explosion, 0, zs + 1000, rx, rz_large, false);
  for (auto profile : {ElasticOptions::CpmlAlpha::linear, ElasticOptions::CpmlAlpha::constant}) {
    o.cpml_alpha = profile;
    const char* name = profile == ElasticOptions::CpmlAlpha::linear ? "linear" : "constant";
    const Traces a = run(small, o, Source::explosion, 0, zs, rx, rz, false);
    // Relative to the direct wave's peak particle velocity there (an explosion's vz vanishes at
    // the source's depth, so each component is measured against the larger of the two).
    double worst = 0;
    for (std::size_t j = 0; j < rx.size(); ++j) {
      std::vector<std::string> row = {name, fmt::format("{:g}", angles[j]), fmt::format("{:.0f}", rx[j])};
      double peak = 0;
      for (std::size_t n = 0; n < b.vx[j].size(); ++n) peak = std::max({peak, std::abs(b.vx[j][n]), std::abs(b.vz[j][n])});
      for (int c = 0; c < 2; ++c) {
        const std::vector<double>& u = c ? a.vz[j] : a.vx[j];
        const std::vector<double>& ref = c ? b.vz[j] : b.vx[j];
        double diff = 0;
        for (std::size_t n = 0; n < ref.size(); ++n) diff = std::max(diff, std::abs(u[n] - ref[n]));
        worst = std::max(worst, diff / peak);
        row.push_back(fmt::format("{:.2e}", diff / peak));
      }
      t.rows.push_back(row);
    }
    r.figures.push_back({fmt::format("alpha {}: largest boundary wave over the direct wave's peak, 0-60 deg incidence", name), 100 * worst, 0,
                         1.0, Compare::at_most, "%"});
  }
  r.tables.push_back(t);

  // A slow surface layer reaching the side layer under hard rock (vp_max / vs 12.5), where the
  // solver adds its sponge to the constant profile (ElasticOptions::cpml_sponge): a 20 m layer of
  // 1800 / 360 m/s over 4500 / 2600 m/s, free surface, an explosion 10 m deep 400 m from the
  // left layer, vz and vx at receivers 5 m deep in the layer 100-300 m from it over 2 s (the
  // surface waves reach the layer and return), against a grid 1 km wider on that side.
  {
    auto layered = [&](double x_min, double x_max) {
      ElasticModel m = homogeneous(x_min, x_max, 495, dx);
      for (int k = 0; k < 4; ++k)
        for (int i = 0; i < m.grid.nx; ++i) m.vp[m.grid.index(k, i)] = 1800, m.vs[m.grid.index(k, i)] = 360, m.rho[m.grid.index(k, i)] = 1900;
      for (int k = 4; k < m.grid.nz; ++k)
        for (int i = 0; i < m.grid.nx; ++i) m.vp[m.grid.index(k, i)] = 4500, m.vs[m.grid.index(k, i)] = 2600, m.rho[m.grid.index(k, i)] = 2500;
      return m;
    };
    ElasticOptions so;
    so.t_max = 2, so.f_dominant = f0, so.free_surface = true, so.dt = 0.5e-3;
    const std::vector<double> lx = {100, 200, 300}, lz(3, 5.0);
    Table ts{"Slow surface layer (vp 1800, vs 360 m/s, 20 m) over 4500 / 2600 m/s rock reaching the side layer, free surface: the "
             "boundary wave at receivers 5 m deep 100-300 m from the layer over 2 s, relative to the direct wave's peak; alpha "
             "constant (the solver's choice above vp_max / vs of 3 with a free surface) with and without the sponge",
             {"sponge (1/s)", "largest boundary wave / direct peak (%)"},
             {}};
    for (double gamma : {0.0, -1.0}) {
      // The reference with the same sponge: its right edge is the test grid's, and cancels.
      so.cpml_sponge = gamma;
      const Traces b = run(layered(-1000, 795), so, Source::explosion, 400, 10, lx, lz, false);
      const Traces a = run(layered(0, 795), so, Source::explosion, 400, 10, lx, lz, false);
      double peak = 0, diff = 0;
      for (std::size_t j = 0; j < lx.size(); ++j)
        for (int c = 0; c < 2; ++c) {
          const std::vector<double>& u = c ? a.vz[j] : a.vx[j];
          const std::vector<double>& ref = c ? b.vz[j] : b.vx[j];
          for (std::size_t n = 0; n < ref.size(); ++n) peak = std::max(peak, std::abs(ref[n])), diff = std::max(diff, std::abs(u[n] - ref[n]));
        }
      ts.rows.push_back({gamma == 0 ? "0" : fmt::format("{:.4g} (pi f_dominant)", 3.14159265358979323846 * f0), fmt::format("{:.3g}", 100 * diff / peak)});
      if (gamma < 0)
        r.figures.push_back({"slow surface layer, alpha constant with the sponge: largest boundary wave over the direct wave's peak", 100 * diff / peak,
                             0, 1.0, Compare::at_most, "%"});
    }
    r.tables.push_back(ts);
    r.notes.push_back("Without the sponge this layer grows a mode inside the side layer (in a trial run of 200,000 steps its energy was 1e31 times its early level after 12 s "
                      "at f_dominant 15 Hz, measured; the first seconds show none of it); the sponge's price is the boundary wave above, "
                      "against the constant profile alone.");
  }
  return r;
}

// Dispersion against points per wavelength per order (the derivative's wavenumber error,
// fd_coefficients.h (1), the axis direction; the leapfrog's time error is removed separately),
// and the spatial order measured by refinement at a fixed dt.
Result dispersion() {
  Result r;
  Table t{"Relative error of the staggered first derivative, e(kappa) at kappa = 2 pi / (points per wavelength), %",
          {"points per wavelength", "order 2", "order 4", "order 4 optimised", "order 6", "order 8", "order 8 optimised"},
          {}};
  for (double ppw : {3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 15.0, 20.0}) {
    const double kappa = 2 * 3.14159265358979323846 / ppw;
    std::vector<std::string> row = {fmt::format("{:g}", ppw)};
    for (auto [order, kind] : {std::pair{2, FdCoefficients::taylor}, {4, FdCoefficients::taylor}, {4, FdCoefficients::optimised},
                               {6, FdCoefficients::taylor}, {8, FdCoefficients::taylor}, {8, FdCoefficients::optimised}})
      row.push_back(fmt::format("{:.3g}", 100 * derivative_error(staggered_coefficients(order, kind), kappa)));
    t.rows.push_back(row);
  }
  r.tables.push_back(t);
  Table conv{"Spatial order by refinement: vz 250 m from a force at 45 deg, dx 10 / 5 / 2.5 m, dt 0.25 ms on all",
             {"order", "|u10 - u5| / |u5 - u2.5|", "measured order"},
             {}};
  for (int order : {2, 4}) {
    std::vector<std::vector<double>> vz;
    for (double dx : {10.0, 5.0, 2.5}) {
      const ElasticModel m = homogeneous(0, 1000, 1000, dx);
      ElasticOptions o;
      o.order = order, o.t_max = 0.45, o.dt = 0.25e-3, o.f_dominant = f0;
      const double d = 250 / std::sqrt(2.0);
      vz.push_back(run(m, o, Source::force_x, 500, 500, {500 + d}, {500 + d}, false).vz[0]);
    }
    double d1 = 0, d2 = 0;
    for (std::size_t k = 0; k < vz[0].size(); ++k) d1 += std::pow(vz[0][k] - vz[1][k], 2), d2 += std::pow(vz[1][k] - vz[2][k], 2);
    const double measured = 0.5 * std::log2(d1 / d2);
    conv.rows.push_back({fmt::format("{}", order), fmt::format("{:.3g}", std::sqrt(d1 / d2)), fmt::format("{:.2f}", measured)});
    // Within 0.5 of the order: the coarsest grid (4.3 points per S wavelength at 40 Hz) is not
    // quite asymptotic.
    r.figures.push_back({fmt::format("order {}: measured spatial order", order), measured, static_cast<double>(order), 0.5,
                         Compare::absolute, "1"});
  }
  r.tables.push_back(conv);
  return r;
}

}  // namespace

std::vector<validation::Case> elastic_validation_cases() {
  return {
      {"elastic.point_force", "a point force in a homogeneous medium against the analytic 2D Green's tensor, orders 2/4/8, "
                              "raw and with the time dispersion removed",
       point_force},
      {"elastic.garvin", "an explosion under a free surface (Garvin 1956) against a frequency-wavenumber reference, surface "
                         "receivers to 10 source depths",
       garvin},
      {"elastic.cpml", "the CPML's reflection over 0-60 deg incidence against a grid 1 km larger", cpml},
      {"elastic.attenuation", "a point force in a Qp 40, Qs 25 medium (standard linear solids) against the viscoelastic Green's tensor",
       attenuation},
      {"elastic.dispersion", "derivative error against points per wavelength per order; spatial order by refinement", dispersion},
  };
}

}  // namespace fourd::seismic
