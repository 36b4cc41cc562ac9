#include "seismic/shot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "seismic/acoustic_fd.h"
#include "seismic/time_dispersion.h"
#include "seismic/wavelet.h"

namespace fourd::seismic {

namespace {

constexpr double kPi = 3.14159265358979323846;

AcousticOptions acoustic_options(const ShotOptions& o) {
  AcousticOptions a;
  a.dt = o.solver.dt, a.t_max = o.solver.t_max, a.free_surface = o.solver.free_surface, a.n_pml = o.solver.n_pml;
  a.pml_reflection = o.solver.pml_reflection, a.f_dominant = o.solver.f_dominant, a.nan_check_interval = o.solver.nan_check_interval;
  return a;
}

template <class F>
void placed(const std::string& what, F&& add) {
  try {
    add();
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", what, e.what()));
  }
}

}  // namespace

Sampling wave_sampling(const ElasticModel& model, const ShotOptions& options, double f_max) {
  Sampling s;
  s.v_min = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < model.vp.size(); ++c)
    s.v_min = std::min<double>(s.v_min, model.vs[c] > 0 && !options.acoustic ? model.vs[c] : model.vp[c]);
  const int order = options.acoustic ? 4 : options.solver.order;
  const FdCoefficients kind = options.acoustic ? FdCoefficients::taylor : options.solver.coefficients;
  s.points_per_wavelength = s.v_min / f_max / model.grid.dx;
  s.needed = 2 * kPi / accurate_band(order, kind);
  return s;
}

double cpml_shear_ratio(const ElasticModel& model, const ShotOptions& options) {
  return options.acoustic ? 0.0 : cpml_shear_ratio(model, options.solver);
}

double default_shot_dt(const ElasticModel& model, const ShotOptions& options) {
  const double limit = options.acoustic ? max_stable_dt(AcousticModel{model.grid, model.vp, model.rho})
                                        : elastic_max_stable_dt(model, options.solver);
  return std::floor(0.9 * limit * 1e6) * 1e-6;
}

ShotRecord model_shot(const ElasticModel& model, const ShotOptions& options, const std::vector<ShotSource>& sources,
                      const std::vector<double>& receiver_x, const std::vector<double>& receiver_z, const ShotHook& hook) {
  if (sources.empty()) throw InputError("a shot needs at least one source");
  for (std::size_t j = 0; j < sources.size(); ++j)
    if ((sources[j].type == "acoustic") != options.acoustic)
      throw InputError(fmt::format("sources[{}]: type \"{}\" does not go with the {} solver ({})", j, sources[j].type,
                                   options.acoustic ? "acoustic" : "elastic",
                                   options.acoustic ? "type acoustic" : "explosive, force_x, force_z or moment"));
  ShotRecord out;
  out.dt = options.solver.dt > 0 ? options.solver.dt : default_shot_dt(model, options);
  const double dt = out.dt;
  const long n_steps = static_cast<long>(std::ceil(options.solver.t_max / dt - 1e-9));
  // The band the time-dispersion transforms keep: 4 f0 (|W(4 f0)| = 5e-6 of the Ricker's peak),
  // below where the leapfrog's frequency map turns over (0.9 / (pi dt)).
  double f_band = 0;
  for (const ShotSource& s : sources) f_band = std::max(f_band, 4 * s.f0);
  f_band = std::min(f_band, 0.9 / (kPi * dt));
  if (options.remove_time_dispersion) out.band = f_band;
  auto ricker_of = [](const ShotSource& s) { return [s](double t) { return s.amplitude * ricker(t - s.t0, s.f0); }; };
  // A source's time function: the Ricker, or its pre-distorted samples (t_offset: dt / 2 for the
  // acoustic solver, which evaluates sources at the half steps).
  auto wavelet_for = [&](const ShotSource& s, double t_offset) -> Wavelet {
    if (!options.remove_time_dispersion) return ricker_of(s);
    return sampled_wavelet(predistort_source(ricker_of(s), dt, static_cast<int>(n_steps) + 2, f_band, t_offset), dt, t_offset);
  };
  auto drive = [&](auto& solver, int check_interval, const ShotFields& fields) {
    run_steps(
        solver, check_interval, [&](long n, long total) {
          if (hook) hook(n, total, solver.time(), fields);
        },
        options.hook_every);
  };
  const Grid2D& g = model.grid;
  if (options.acoustic) {
    AcousticOptions o = acoustic_options(options);
    o.dt = dt;
    AcousticSolver solver(AcousticModel{g, model.vp, model.rho}, o);
    for (std::size_t j = 0; j < sources.size(); ++j) {
      const ShotSource& s = sources[j];
      // f = K q in (1/K) p_t = -div v + q delta: K at the source's nearest cell.
      const int i = std::clamp(static_cast<int>(std::lround((s.x - g.x0) / g.dx)), 0, g.nx - 1);
      const int k = std::clamp(static_cast<int>(std::lround((s.z - g.z0) / g.dz)), 0, g.nz - 1);
      const double K = static_cast<double>(model.rho[g.index(k, i)]) * model.vp[g.index(k, i)] * model.vp[g.index(k, i)];
      placed(fmt::format("sources[{}]", j),
             [&] { solver.add_point_source(s.x, s.z, [K, wv = wavelet_for(s, 0.5 * dt)](double t) { return K * wv(t); }); });
    }
    placed("receivers", [&] { solver.add_receivers(receiver_x, receiver_z); });
    out.n_steps = solver.n_steps();
    drive(solver, o.nan_check_interval, [&solver] { return std::vector<std::pair<std::string, Section>>{{"p", solver.pressure()}}; });
    out.n_samples = solver.recording().n_samples;
    out.traces.push_back({"p", solver.recording().samples});
  } else {
    ElasticOptions o = options.solver;
    o.dt = dt;
    ElasticSolver solver(model, o);
    for (std::size_t j = 0; j < sources.size(); ++j) {
      const ShotSource& s = sources[j];
      placed(fmt::format("sources[{}]", j), [&] {
        if (s.type == "force_x" || s.type == "force_z")
          solver.add_force(s.x, s.z, s.type == "force_x" ? ForceDirection::x : ForceDirection::z, wavelet_for(s, 0));
        else if (s.type == "explosive")
          solver.add_moment(s.x, s.z, 1, 1, 0, wavelet_for(s, 0));
        else if (s.type == "moment")
          solver.add_moment(s.x, s.z, s.mxx, s.mzz, s.mxz, wavelet_for(s, 0));
        else
          throw InputError(fmt::format("type \"{}\": must be explosive, force_x, force_z or moment", s.type));
      });
    }
    placed("receivers", [&] { solver.add_receivers(receiver_x, receiver_z); });
    out.n_steps = solver.n_steps();
    drive(solver, o.nan_check_interval,
          [&solver] { return std::vector<std::pair<std::string, Section>>{{"vz", solver.vz_field()}, {"p", solver.pressure()}}; });
    const ElasticRecording& rec = solver.recording();
    out.n_samples = rec.n_samples;
    out.traces.push_back({"vx", rec.vx});
    out.traces.push_back({"vz", rec.vz});
    out.traces.push_back({"p", rec.p});
  }
  // The traces' time dispersion removed (vx, vz recorded as means of the half steps around t).
  if (options.remove_time_dispersion) {
    const std::size_t nr = receiver_x.size();
    for (auto& [name, data] : out.traces) {
      const bool mean = name != "p";
#pragma omp parallel for schedule(dynamic)
      for (std::size_t j = 0; j < nr; ++j) {
        float* tr = data.data() + j * out.n_samples;
        const std::vector<double> u = remove_time_dispersion(tr, out.n_samples, dt, f_band, mean);
        for (int n = 0; n < out.n_samples; ++n) tr[n] = static_cast<float>(u[n]);
      }
    }
  }
  return out;
}

}  // namespace fourd::seismic
