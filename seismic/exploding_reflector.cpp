#include "seismic/exploding_reflector.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "seismic/acoustic_fd.h"
#include "seismic/resample.h"
#include "seismic/wavelet.h"

namespace fourd::seismic {

namespace {

// Constant density of the modelling medium; its value drops out of the pressure equation.
constexpr float modelling_density = 1000.0f;
// Highest frequency kept, in units of f_peak (Ricker spectrum 3e-3 of its peak there).
constexpr double passband_over_peak = 3.0;

void validate(const Grid2D& grid, const std::vector<double>& vp, const std::vector<double>& rho,
              const ZeroOffsetSurvey& s) {
  if (grid.vertical != VerticalAxis::depth)
    throw InputError("exploding_reflector: the model grid must be a depth grid");
  if (vp.size() != grid.size() || rho.size() != grid.size())
    throw InputError(fmt::format("exploding_reflector: vp has {} and rho {} values, the {} x {} "
                                 "grid needs {}", vp.size(), rho.size(), grid.nx, grid.nz,
                                 grid.size()));
  for (std::size_t c = 0; c < vp.size(); ++c)
    if (!(std::isfinite(vp[c]) && vp[c] > 0 && std::isfinite(rho[c]) && rho[c] > 0))
      throw InputError(fmt::format("exploding_reflector: vp = {} m/s, rho = {} kg/m^3 at x = {} "
                                   "m, z = {} m: both must be finite and > 0", vp[c], rho[c],
                                   grid.x(static_cast<int>(c % grid.nx)),
                                   grid.z(static_cast<int>(c / grid.nx))));
  if (!(s.f_peak > 0) || !std::isfinite(s.f_peak))
    throw InputError(fmt::format("exploding_reflector: f_peak = {} Hz must be > 0", s.f_peak));
  if (!(s.record_length > 0) || !std::isfinite(s.record_length))
    throw InputError(fmt::format("exploding_reflector: record_length = {} s must be > 0",
                                 s.record_length));
  const double si_max = 0.9 * 0.5 / (passband_over_peak * s.f_peak);
  if (!(s.sample_interval > 0) || !(s.sample_interval < si_max))
    throw InputError(fmt::format(
        "exploding_reflector: sample_interval = {} s does not sample the {} Hz Ricker wavelet "
        "(content up to {} Hz must lie below 0.9 of the Nyquist frequency): use a "
        "sample_interval below {:.6g} s", s.sample_interval, s.f_peak,
        passband_over_peak * s.f_peak, si_max));
  const double ratio = s.trace_spacing / grid.dx;
  if (!(ratio >= 1.0 - 1e-9) || std::abs(ratio - std::round(ratio)) > 1e-6 * ratio)
    throw InputError(fmt::format(
        "exploding_reflector: trace_spacing = {} m must be a whole multiple of the grid's "
        "dx = {} m (traces sit on grid columns); use e.g. {} m",
        s.trace_spacing, grid.dx, std::max(1.0, std::round(ratio)) * grid.dx));
}

}  // namespace

double exploding_reflector_dt(const Grid2D& grid, const std::vector<double>& vp,
                             const ZeroOffsetSurvey& survey) {
  AcousticModel model;
  model.grid = grid;
  model.vp.resize(grid.size());
  model.rho.assign(grid.size(), 1.0f);
  for (std::size_t c = 0; c < grid.size(); ++c) model.vp[c] = static_cast<float>(0.5 * vp[c]);
  return std::min(0.9 * max_stable_dt(model), survey.sample_interval);
}

Section exploding_reflector(const Grid2D& grid, const std::vector<double>& vp,
                           const std::vector<double>& rho, const ZeroOffsetSurvey& survey,
                           std::function<void(long, long)> progress) {
  validate(grid, vp, rho, survey);

  // Half-velocity, constant-density modelling medium.
  AcousticModel model;
  model.grid = grid;
  model.vp.resize(grid.size());
  model.rho.assign(grid.size(), modelling_density);
  for (std::size_t c = 0; c < grid.size(); ++c) model.vp[c] = static_cast<float>(0.5 * vp[c]);

  // Source density 2 c r delta(z - z_interface), the delta split over the two adjacent rows
  // (1/(2 dz) each), c the half velocity of the row that receives it.
  std::vector<float> density(grid.size(), 0.0f);
  for (int k = 0; k + 1 < grid.nz; ++k) {
    if (grid.z0 + (k + 0.5) * grid.dz <= survey.mute_depth) continue;
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t above = grid.index(k, i), below = grid.index(k + 1, i);
      const double i_above = rho[above] * vp[above], i_below = rho[below] * vp[below];
      const double r = (i_below - i_above) / (i_below + i_above);
      if (r == 0.0) continue;
      density[above] += static_cast<float>(model.vp[above] * r / grid.dz);
      density[below] += static_cast<float>(model.vp[below] * r / grid.dz);
    }
  }

  const double delay = ricker_delay(survey.f_peak);
  const int n_out = static_cast<int>(std::lround(survey.record_length / survey.sample_interval)) + 1;
  const double t_out_max = (n_out - 1) * survey.sample_interval;

  AcousticOptions options;
  options.free_surface = survey.free_surface;
  options.f_dominant = survey.f_peak;
  // A given fd_dt (the same for base and monitor, so that the leapfrog phase error cancels in
  // time shifts) is used as is; AcousticSolver rejects it when it violates the CFL limit.
  options.dt = survey.fd_dt > 0 ? survey.fd_dt : std::min(0.9 * max_stable_dt(model), survey.sample_interval);
  ResampleSpec spec;
  spec.dt_in = options.dt;
  spec.t0_in = 0.0;
  spec.dt_out = survey.sample_interval;
  spec.f_pass = passband_over_peak * survey.f_peak;
  const Resampler resampler(spec);
  // The last output sample needs FD input up to its time + delay + the kernel's half length.
  options.t_max = t_out_max + delay + resampler.half_length() + options.dt;

  AcousticSolver solver(model, options);
  const double f_peak = survey.f_peak;
  // Reflectors continue into the side absorbing layers (as the model does): no diffractions
  // from their artificial ends at the sides of the model.
  solver.add_distributed_source(
      density, [f_peak](double t) { return delayed_ricker(t, f_peak); },
      AcousticSolver::SourceEdges::extend_sideways);

  const int step = static_cast<int>(std::lround(survey.trace_spacing / grid.dx));
  std::vector<double> rx, rz;
  std::vector<int> columns;
  for (int i = 0; i < grid.nx; i += step) {
    columns.push_back(i);
    rx.push_back(grid.x(i));
    rz.push_back(grid.z0);
  }
  solver.add_receivers(rx, rz);
  solver.run(progress);

  Grid2D tg;
  tg.vertical = VerticalAxis::time;
  tg.nx = static_cast<int>(columns.size());
  tg.nz = n_out;
  tg.x0 = grid.x0;
  tg.dx = survey.trace_spacing;
  tg.z0 = 0.0;
  tg.dz = survey.sample_interval;
  Section section(tg, "1");
  const Recording& rec = solver.recording();
  std::vector<double> t_fd(n_out);
  for (int j = 0; j < tg.nx; ++j) {
    // Two-way time of the half cell between the grid top and the receiver row, true velocity.
    const double half_cell = grid.dz / vp[grid.index(0, columns[j])];
    for (int n = 0; n < n_out; ++n) t_fd[n] = n * survey.sample_interval + delay - half_cell;
    const std::vector<double> trace = resampler(rec.trace(j), rec.n_samples, t_fd);
    for (int n = 0; n < n_out; ++n) section(n, j) = static_cast<float>(trace[n]);
  }
  return section;
}

}  // namespace fourd::seismic
