#pragma once
// `fourd wave EXPERIMENT.toml --out DIR`: a standalone wave-modelling experiment, outside any
// scene: a medium (homogeneous, layered, or the vp/vs/rho of an HDF5 file such as rockphys.h5),
// a grid, a solver (elastic or acoustic), sources and receivers anywhere, a record length.
// Writes DIR/traces.h5 (/vx, /vz, /p as n_receivers x n_samples float32 with attributes dt, t0,
// units; /receiver_x, /receiver_z), one SEG-Y per component (traces_vz.sgy, ...), and with
// record.snapshot_interval /snapshots/<component>/<n> on the grid plus a snapshot PNG. Every key
// is declared in wave.cpp's schema (docs/wave.md is generated from it: `fourd wave --doc`).
//
// Source definitions (SI):
//   explosive: sigma = c : e - M0(t) I delta(x - xs), M0 = amplitude w(t) in N m/m;
//   force_x, force_z: rho u_tt = div sigma + F(t) e delta(x - xs), F = amplitude w(t) in N/m;
//   moment: sigma = c : e - M(t) delta(x - xs), M = (mxx, mzz, mxz) amplitude w(t), N m/m;
//   acoustic: (1/K) p_t = -div v + q(t) delta(x - xs), q = amplitude w(t) in m^2/s.
// Wavelet: Ricker w(t) = (1 - 2 a (t - t0)^2) exp(-a (t - t0)^2), a = (pi f0)^2, unit peak.
#include <iosfwd>
#include <string>
#include <vector>

#include "seismic/shot.h"

namespace fourd::apps {

// A source (seismic/shot.h: explosive | force_x | force_z | moment | acoustic).
using WaveSource = seismic::ShotSource;

struct WaveLayer {
  double base = 0;  // m, depth of the layer's base (the last reaches the grid's bottom)
  double vp = 0, vs = 0, rho = 0;
  double qp = 0, qs = 0;  // quality factors (infinite: none)
};

struct WaveExperiment {
  std::string path;
  // Medium: one of homogeneous (vp, vs, rho), layers, or a model file.
  double vp = 0, vs = 0, rho = 0;
  double qp = 0, qs = 0;  // the whole medium's quality factors (infinite: none)
  std::vector<WaveLayer> layers;
  std::string model_file;
  int model_step = 0;
  // Grid (the physical domain; absorbing layers are added outside it).
  double dx = 0, x_min = 0, x_max = 0, z_min = 0, z_max = 0;
  // Solver.
  std::string type = "elastic";
  int order = 4;
  std::string coefficients = "taylor";
  bool free_surface = false;
  int cpml_width = 20;
  double cpml_reflection = 1e-4;
  std::string cpml_alpha = "auto";  // auto | linear | constant
  double dt = 0;  // s; 0: 0.9 of the stable limit
  double accuracy = 0;  // relative misfit target (0: grid.dx and order given)
  bool remove_time_dispersion = true;  // FTDT of the sources, ITDT of the traces
  // Attenuation (any qp or qs given): standard linear solids (seismic/viscoelastic.h).
  bool attenuation = false;
  int sls_mechanisms = 3;
  double q_f_min = 0, q_f_max = 0, q_f_ref = 0;  // Hz; 0: from the first source's f0
  std::vector<WaveSource> sources;
  std::vector<double> receiver_x, receiver_z;
  double length = 0;               // s
  double snapshot_interval = 0;    // s; 0: none
};

// Reads and checks an experiment (every problem at once: InputError listing them, each as
// "FILE:LINE key = value: problem (allowed ...)").
WaveExperiment load_wave(const std::string& path);
// The experiment reference (Markdown) from the schema.
std::string wave_reference_markdown();
// Runs the experiment and writes DIR; prints what it did (solver, grid, dt and why, memory,
// time) to log. Returns 0.
int run_wave(const WaveExperiment& e, const std::string& out_dir, std::ostream& log);

}  // namespace fourd::apps
