#pragma once
// One modelled shot: point sources with Ricker time functions fired into an ElasticModel by the
// elastic solver (seismic/elastic_fd.h) or the acoustic one (seismic/acoustic_fd.h), traces
// recorded at receivers anywhere, the leapfrog's time dispersion removed (Koene et al. 2018;
// seismic/time_dispersion.h). `fourd wave` runs one of these; the pipeline's shots survey one per
// shot and model (apps/pipeline.cpp).
//
// Source definitions (SI), w(t) the Ricker (1 - 2 a (t - t0)^2) exp(-a (t - t0)^2), a = (pi f0)^2:
//   explosive: sigma = c : e - M0(t) I delta(x - xs), M0 = amplitude w(t) in N m/m;
//   force_x, force_z: rho u_tt = div sigma + F(t) e delta(x - xs), F = amplitude w(t) in N/m;
//   moment: sigma = c : e - M(t) delta(x - xs), M = (mxx, mzz, mxz) amplitude w(t), N m/m;
//   acoustic: (1/K) p_t = -div v + q(t) delta(x - xs), q = amplitude w(t) in m^2/s, K the bulk
//   modulus of the cell nearest the source (the acoustic solver's source term is K q).
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/grid.h"
#include "seismic/elastic_fd.h"

namespace fourd::seismic {

struct ShotSource {
  std::string type;          // explosive | force_x | force_z | moment | acoustic
  double x = 0, z = 0;       // m
  double f0 = 0, t0 = 0;     // Hz, s
  double amplitude = 1;      // N m/m, N/m or m^2/s by type
  double mxx = 0, mzz = 0, mxz = 0;
};

struct ShotOptions {
  bool acoustic = false;     // the acoustic solver (vp, rho; 4th order): acoustic sources only
  // The elastic solver's options; the acoustic solver takes dt, t_max, free_surface, n_pml,
  // pml_reflection, f_dominant and nan_check_interval from them. dt = 0: 0.9 of the stable
  // limit, rounded down to whole microseconds (SEG-Y).
  ElasticOptions solver;
  bool remove_time_dispersion = true;
  // The solvers advance two steps per sweep where they can; the hook then sees every other
  // step. hook_every > 0: it sees every multiple of hook_every (snapshots), the solver taking
  // a single step to reach one.
  long hook_every = 0;
};

// The traces of one shot, each component n_receivers x n_samples (sample n at t = n dt):
// elastic "vx", "vz" (m/s), "p" (Pa); acoustic "p".
struct ShotRecord {
  double dt = 0;
  long n_steps = 0;
  int n_samples = 0;
  double band = 0;           // Hz, the top of the time-dispersion transforms' band (0: kept)
  std::vector<std::pair<std::string, std::vector<float>>> traces;
};

// Called after every advance (one step or two; every multiple of ShotOptions::hook_every among
// them) with the step, the total and a function that returns the current wavefields (elastic:
// "vz" at its nodes and "p"; acoustic: "p"), for snapshots.
using ShotFields = std::function<std::vector<std::pair<std::string, Section>>()>;
using ShotHook = std::function<void(long step, long n_steps, double t, const ShotFields& fields)>;

// Runs the shot. InputError for a source or receiver outside the model (prefixed "sources[j]: "
// or "receivers: "), a source type the solver does not take, or a bad model; NumericalError
// for a dt above the stable limit or a blow-up (the solvers' messages).
ShotRecord model_shot(const ElasticModel& model, const ShotOptions& options, const std::vector<ShotSource>& sources,
                      const std::vector<double>& receiver_x, const std::vector<double>& receiver_z, const ShotHook& hook = {});

// Sampling of the slowest wave (vs where the rock carries shear and the solver is elastic, vp
// in fluids and for the acoustic solver) at f_max: points per wavelength v_min / (f_max dx),
// with v_min; and the points the scheme needs for 0.1 % derivative error (fd_coefficients.h).
struct Sampling {
  double points_per_wavelength = 0, v_min = 0, needed = 0;
};
Sampling wave_sampling(const ElasticModel& model, const ShotOptions& options, double f_max);

// vp_max / vs_min over the cells touching the absorbing edges (the sides, the bottom, and the
// top without a free surface), vs > 0 only; 0 for the acoustic solver or without CPML
// (elastic_fd.h's for the elastic one). Above 5 (3 with a free surface: elastic_fd.h
// cpml_constant_alpha_above) the elastic solver keeps the CPML's frequency shift constant and
// adds a sponge in the layers' slow-shear cells (a slow shear layer under fast rock; stable to
// 33 measured, docs/seismic.md).
double cpml_shear_ratio(const ElasticModel& model, const ShotOptions& options);

// The time step model_shot uses when options.solver.dt = 0.
double default_shot_dt(const ElasticModel& model, const ShotOptions& options);

}  // namespace fourd::seismic
