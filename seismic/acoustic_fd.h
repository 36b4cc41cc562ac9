#pragma once
// 2D acoustic finite-difference modelling (solver: allocation, CFL, sources, receivers, driver
// loop). The stencils live in seismic/acoustic_kernel.h.
//
// Equations (first-order velocity-pressure form, variable density; Virieux 1986, Levander 1988):
//   dp/dt  = -K (dvx/dx + dvz/dz) + f(x, z, t),      K = rho vp^2          (1)
//   dvx/dt = -(1/rho) dp/dx,   dvz/dt = -(1/rho) dp/dz                      (2)
// p in Pa (compression positive), v in m/s, f the source term in Pa/s. With constant rho,
// (1)-(2) give p_tt - vp^2 lap p = df/dt, so a point source f = w(t) delta(x - xs) radiates
// p = G * dw/dt with the 2D Green's function G = H(vp t - r) / (2 pi vp sqrt(vp^2 t^2 - r^2)).
//
// Discretisation: staggered grid, p at cell centres (i, k), vx at (i + 1/2, k), vz at
// (i, k + 1/2); 4th-order staggered differences in space,
//   D f(i + 1/2) = [9/8 (f(i+1) - f(i)) - 1/24 (f(i+2) - f(i-1))] / dx             (3)
// (Levander 1988, Geophysics 53(11) 1425), leapfrog (2nd order) in time: v at t + dt/2,
// p at t. Buoyancy 1/rho is averaged arithmetically onto the velocity nodes.
// Stability (von Neumann, 2D, square cells): dt <= dx / (vmax sqrt(2) (9/8 + 1/24))     (4)
// Dispersion: relative phase-velocity error -(3/640) (k dx)^4 from space (axis direction) and
// +(omega dt)^2 / 24 from time; at 0.9 of (4) the time term dominates for k dx < 1.
//
// Absorbing boundaries: convolutional PML (CPML) with recursive convolution, kappa = 1,
// Roden & Gedney (2000), Microw. Opt. Tech. Lett. 27(5) 334; Komatitsch & Martin (2007),
// Geophysics 72(5) SM155 (memory-variable update and profiles as in their SEISMIC_CPML code):
//   d(s) = d0 (s/L)^2, d0 = -3 vmax ln(R) / (2 L),  alpha(s) = pi f_dominant (1 - s/L),
//   b = exp(-(d + alpha) dt),  a = d (b - 1) / (d + alpha),
//   psi^{n+1} = b psi^n + a (df/dx)^n,   df/dx -> df/dx + psi,
// s the depth into a layer of thickness L = n_pml dx, R the nominal reflection coefficient.
// The layers are added OUTSIDE the model (n_pml cells on each side, the model's edge values
// extended into them), so the model grid is all physical.
//
// Free surface (optional): p = 0 on the plane z_fs = grid.z0 - dz/2 (the top edge of the
// cell-centred model) by the image method (Levander 1988): p is mirrored
// antisymmetrically, p(z_fs - s) = -p(z_fs + s), vz symmetrically, about z_fs.
//
// Wavefields are float32; energies and norms are accumulated in double.
// Performance: the stencils (acoustic_kernel.cpp) run over contiguous rows without branches,
// OpenMP over rows, the CPML only on its strips; they flush subnormal floats to zero (the
// absorbing layers and the stencil's precursors would otherwise fill the grid with them, at
// ~100x the cost), and are built for AVX2 and baseline x86-64, picked at load time. Grids
// under kernel::min_cells_for_threads (400k) cells run on one thread (see acoustic_kernel.h).
// ~1.1-1.9 Gcell/s on 2 cores for 2000 x 600 models (bench/bench_acoustic.cpp).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/grid.h"

namespace fourd::seismic {

// A model on a cell-centred depth grid (grid.vertical == depth), row-major k * nx + i.
// vp in m/s, rho in kg/m^3. The FD needs square cells: grid.dx == grid.dz.
struct AcousticModel {
  Grid2D grid;
  std::vector<float> vp;
  std::vector<float> rho;
};

struct AcousticOptions {
  double dt = 0;             // s; 0: 0.9 of max_stable_dt(model)
  double t_max = 1.0;        // s, last recorded time (n_steps = ceil(t_max / dt))
  bool free_surface = false; // p = 0 at z = grid.z0 - dz/2; otherwise a CPML on top too
  int n_pml = 20;            // CPML thickness in cells on each absorbing side (0: p = 0 edges)
  double pml_reflection = 1e-4;  // nominal reflection coefficient R of the CPML, (0, 1)
  double f_dominant = 20;    // Hz, sets the CPML alpha (frequency shift), pi f_dominant
  int nan_check_interval = 50;   // steps between checks of the wavefield for NaN/Inf (>= 1)
};

// Largest stable time step (s) of this scheme for the model, eq. (4).
// Throws InputError for a model that fails validation (see AcousticSolver).
double max_stable_dt(const AcousticModel& model);

// Source time function, evaluated at the half steps t = (n + 1/2) dt.
using Wavelet = std::function<double(double t)>;
// Called from the driver loop after each advance, one step or two (never from inside the kernel).
using ProgressCallback = std::function<void(long step, long n_steps)>;

// The driver loop of a solver (AcousticSolver, ElasticSolver): steps to n_steps(), checks the
// wavefield every check_interval steps (at the first advance past it) and at the end, reports
// progress after each advance (one step or two); with stop_every > 0 it also stops at (and
// reports) every multiple of stop_every, by a single step where an advance would pass it.
template <class Solver>
void run_steps(Solver& solver, int check_interval, const ProgressCallback& progress, long stop_every = 0) {
  long checked = solver.step_index();
  while (solver.step_index() < solver.n_steps()) {
    if (stop_every > 0 && (solver.step_index() + 1) % stop_every == 0)
      solver.step();
    else
      solver.advance();  // one step, or two (temporal blocking)
    const long n = solver.step_index();
    if (n - checked >= check_interval || n == solver.n_steps()) solver.check_finite(), checked = n;
    if (progress) progress(n, solver.n_steps());
  }
}

// Pressure recorded every step at a set of receivers: trace-major, sample n at t = n dt
// (n = 0 .. n_steps, sample 0 is the initial state, zero).
struct Recording {
  double dt = 0;                 // s
  int n_samples = 0;
  std::vector<double> x, z;      // m, receiver positions
  std::vector<float> samples;    // Pa, [receiver * n_samples + n]
  const float* trace(int receiver) const { return samples.data() + static_cast<std::size_t>(receiver) * n_samples; }
};

class AcousticSolver {
 public:
  // Validates the model and options (InputError naming the value and the allowed range) and
  // throws NumericalError when options.dt exceeds max_stable_dt(model) (eq. 4); the message
  // names the dt asked, vmax, dx and the largest stable dt.
  AcousticSolver(const AcousticModel& model, const AcousticOptions& options);
  ~AcousticSolver();
  AcousticSolver(const AcousticSolver&) = delete;
  AcousticSolver& operator=(const AcousticSolver&) = delete;

  double dt() const { return dt_; }
  int n_steps() const { return n_steps_; }
  long step_index() const { return step_; }   // steps done so far
  double time() const { return step_ * dt_; } // s, time of the current pressure field

  // (a) Point source at (x, z) in m: f = wavelet(t) delta(x - xs) delta(z - zs) in (1), so
  // wavelet is in Pa m^2 / s. Spread bilinearly onto the four nearest cells (the adjoint of
  // the receivers' interpolation). (x, z) must lie within the model's cell centres.
  void add_point_source(double x, double z, Wavelet wavelet);
  // (b) Distributed source f = density(x, z) * wavelet(t) in (1); density on the model grid
  // (row-major, model.grid.size() values), in Pa / s per unit of the wavelet. Zero cells cost
  // nothing, and neither does a step at which the wavelet is exactly 0.
  // With SourceEdges::extend_sideways each row's first and last values are continued into the
  // left and right absorbing layers, as the model itself is, so a source that reaches the side
  // of the model (a reflector) does not end there: no diffraction from an artificial end.
  enum class SourceEdges { model_only, extend_sideways };
  void add_distributed_source(const std::vector<float>& density, Wavelet wavelet,
                              SourceEdges edges = SourceEdges::model_only);
  // (c) Receivers recording p every step, bilinearly interpolated from the cell centres; each
  // (x[j], z[j]) must lie within the model's cell centres. Returns the index of the first one.
  int add_receivers(const std::vector<double>& x, const std::vector<double>& z);

  // Advances one step (velocities to t + dt/2, pressure to t + dt) and records.
  void step();
  // Advances two steps in one sweep over the fields (kernel::update_fused_two, temporal
  // blocking), or one when only one is left: the same fields and recordings as step() twice,
  // bit for bit, in about half the memory traffic.
  void advance();
  // Steps up to n_steps, checks the pressure for NaN/Inf every nan_check_interval steps and at
  // the end (NumericalError naming step, time and cell, x and z in m), reports progress.
  void run(const ProgressCallback& progress = {});
  // Throws NumericalError if the pressure holds a NaN or Inf (what run() calls).
  void check_finite() const;

  const Recording& recording() const { return recording_; }
  // Pressure (Pa) on the model grid at time().
  Section pressure() const;
  // Acoustic energy per unit length in y (J/m) inside the model (absorbing layers excluded):
  // sum of [p^2 / (2K) + rho (vx^2 + vz^2) / 2] dx dz (p at t, v at t - dt/2).
  double energy() const;

 private:
  // After a step's (or a pair's second step's) sweep: its sources, the free-surface mirror,
  // the step count and the receivers.
  void finish_step();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double dt_ = 0;
  int n_steps_ = 0;
  long step_ = 0;
  Recording recording_;
};

}  // namespace fourd::seismic
