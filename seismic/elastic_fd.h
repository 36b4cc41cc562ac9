#pragma once
// 2D elastic finite-difference modelling, isotropic or VTI (P-SV, plane strain): the solver (allocation,
// effective media, CFL, sources, receivers, driver loop). The stencils live in
// seismic/elastic_kernel.h; the derivative coefficients in seismic/fd_coefficients.h.
//
// Equations (first-order velocity-stress form; Virieux 1986, Geophysics 51(4) 889):
//   rho dvx/dt = dsxx/dx + dsxz/dz + fx,     rho dvz/dt = dsxz/dx + dszz/dz + fz        (1)
//   dsxx/dt = (lambda + 2 mu) dvx/dx + lambda dvz/dz - dMxx/dt delta(x - xs)          (2)
//   dszz/dt = lambda dvx/dx + (lambda + 2 mu) dvz/dz - dMzz/dt delta(x - xs)
//   dsxz/dt = mu (dvx/dz + dvz/dx) - dMxz/dt delta(x - xs)
// v in m/s, stresses in Pa (tension positive, CONVENTIONS.md), z down, vz positive down.
// Sources: a point force F(t) in N/m along x or z (fx = F delta(x - xs)); a moment tensor
// M(t) = (Mxx, Mzz, Mxz) in N m/m entering the stresses as sigma = c : e - M delta(x - xs);
// an explosion is Mxx = Mzz = M0 (compressional first motion for M0 > 0).
// Pressure p = -(sxx + szz) / 2 (the in-plane mean stress, Pa; in a fluid p itself).
//
// Discretisation: staggered grid (Virieux 1986; Levander 1988): sxx, szz, lambda, mu, rho at
// the cell centres (i, k) of the model grid; vx at (i + 1/2, k); vz at (i, k + 1/2); sxz at
// (i + 1/2, k + 1/2). Spatial order 2, 4, 6 or 8 with Taylor or dispersion-optimised
// coefficients (fd_coefficients.h), leapfrog in time: v at t + dt/2, stresses at t.
// Effective media at the staggered nodes: buoyancy 1/rho averaged arithmetically onto the
// velocity nodes (mean of the two cells'); mu on the sxz nodes the harmonic mean of the four
// cells' (0 when any is 0: a fluid-solid contact carries no shear), as Graves (1996), BSSA
// 86(4) 1091, eqs. (13)-(14).
// Stability: dt <= dx / (vp_max sqrt(2) sum |c_m|) (fd_coefficients.h (2)); the default dt is
// 0.9 of it.
//
// Absorbing boundaries: CPML (Komatitsch & Martin 2007, Geophysics 72(5) SM155; kappa = 1;
// profiles as the acoustic solver's, seismic/acoustic_fd.h) on every side but a free surface,
// OUTSIDE the model (n_pml cells, the model's edge values extended into them). The frequency
// shift alpha falls linearly to 0 across the layer, or stays constant where a slow shear layer
// reaches it under fast rock (ElasticOptions::cpml_alpha; measured: the linear profile grows
// an unstable mode for vp_max / vs_edge of 6 and more, the constant one is stable to 8.3 and 6
// (3000 over 360, 6000 over 1000 m/s) in 20 s runs, not at 12.5 and 16.7, which the sponge in
// the layers' slow-shear cells (ElasticOptions::cpml_sponge) holds, to 33 measured).
//
// Free surface (optional) on the plane z = grid.z0 (the first row of cell centres): szz = 0
// there, and the stress rows above it are images: the cubics through the zero traction at the
// surface and the three rows below, extrapolated (elastic_kernel.h image_stresses; Levander
// 1988's antisymmetric images, szz(-k) = -szz(k), left the surface row's d sxz / dz first-order
// accurate); on the surface sxx follows from szz = 0,
//   dsxx/dt = 4 mu (lambda + mu) / (lambda + 2 mu) dvx/dx;
// the vertical derivatives of the velocities, which would reach above the surface, use the
// highest staggered order that fits below it (2nd order half a cell down, 4th 1.5 cells down,
// ...; Graves 1996 uses 2nd order next to the surface). With mu = 0 there it is p = 0.
// Sources and receivers within 3 rows of the surface interpolate in z by cubic Lagrange
// weights on the component's rows at and below it; a vz receiver above the first vz row (less
// than dz/2 down) takes the cubic through the three vz rows below whose slope at the surface is
// the traction-free one, dvz/dz = -(c13 / c33) dvx/dx, from the surface row's vx. The image rows
// hold no field.
//
// Attenuation (optional; Robertsson, Blanch & Symes 1994; the tau-method of Blanch et al. 1995,
// seismic/viscoelastic.h): the stencils above carry the unrelaxed moduli P_U = P_R (1 + L tau_p),
// mu_U = mu_R (1 + L tau_s); after each stress update the strain rates are recovered from the
// elastic increments (dsxx + dszz = 2 dt (P_U - mu_U) div v, dsxx - dszz = 2 dt mu_U (dvx/dx -
// dvz/dz), dsxz = dt mu_U (dvx/dz + dvz/dx): the same stencils, CPML corrections and reduced
// orders near a free surface), the memory variables r_l of each mechanism advance by
// Crank-Nicolson, r_l' = [(1 - dt / 2 ts_l) r_l - (dt / ts_l) S_l] / (1 + dt / 2 ts_l), and the
// stresses gain dt (r_l + r_l') / 2. The free surface's own normal stresses stay elastic. The CFL uses
// the unrelaxed (fastest) P velocity.
//
// Tilted media (TTI: c15, c35): the stencils above carry c11, c13, c33, c55; after each stress
// update the strain rates are recovered from its elastic increments (vx_x, vz_z at the centres
// from dsxx, dszz by the inverse of [[c11, c13], [c13, c33]]; the shear rate at the sxz nodes
// from dsxz / c55), averaged onto the other staggered positions (the four nearest), and the
// coupling terms added: sxx += dt c15 <gamma_t>, szz += dt c35 <gamma_t>, sxz += dt (c15 <vx_x> +
// c35 <vz_z>) with c15, c35 at the sxz nodes the mean of the four cells' (Igel, Mora & Riollet
// 1995 interpolate likewise). The CFL takes the fastest qP over every direction of the tilted
// Christoffel matrix.
//
// Wavefields are float32; energies are accumulated in double.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/grid.h"
#include "seismic/acoustic_fd.h"
#include "seismic/fd_coefficients.h"

namespace fourd::seismic {

// A model on a cell-centred depth grid (row-major k * nx + i), square cells. vp, vs in m/s
// (vs = 0: fluid), rho in kg/m^3. Requires vp > 0, rho > 0 and vs >= 0 with vp / vs >=
// sqrt(4/3): the bulk modulus K = rho (vp^2 - 4/3 vs^2) >= 0 (lambda = rho (vp^2 - 2 vs^2) may
// be negative).
// Optional VTI stiffness (vertical symmetry axis, the x-z plane's c11, c13, c33, c55 in Pa, as
// rockphys.h5 writes them for an anisotropic unit): given, all four on every cell, they replace
// the isotropic stiffness from vp, vs (which then only label the model); they must be positive
// definite (c11, c33, c55 > 0, c11 c33 > c13^2) or a fluid's (c11 = c13 = c33, c55 = 0).
//   sxx_t = c11 vx_x + c13 vz_z,  szz_t = c13 vx_x + c33 vz_z,  sxz_t = c55 (vx_z + vz_x).
// The CFL uses the fastest qP phase velocity over all directions.
// Optional attenuation (isotropic models only): qp, qs per cell (> 0; infinite: none), by
// generalised standard linear solids (seismic/viscoelastic.h, ElasticOptions's band); vp and vs
// are then the phase velocities at ElasticOptions::q_f_ref, and qs is unused where vs = 0.
// Optional tilt (TTI, with c11, c13, c33, c55): c15, c35 (Pa), the couplings of the normal
// stresses to the shear strain and back, sxx_t += c15 (vx_z + vz_x), szz_t += c35 (...),
// sxz_t += c15 vx_x + c35 vz_z; the 3 x 3 [[c11, c13, c15], [c13, c33, c35], [c15, c35, c55]]
// positive definite. With a free surface the top 5 rows must be untilted (refused otherwise).
struct ElasticModel {
  Grid2D grid;
  std::vector<float> vp, vs, rho;
  std::vector<float> c11, c13, c33, c55;
  std::vector<float> qp, qs;
  std::vector<float> c15, c35;
};

struct ElasticOptions {
  double dt = 0;               // s; 0: 0.9 of elastic_max_stable_dt
  double t_max = 1.0;          // s, last recorded time
  int order = 4;               // spatial order: 2, 4, 6 or 8
  FdCoefficients coefficients = FdCoefficients::taylor;
  bool free_surface = false;   // traction-free at z = grid.z0; otherwise a CPML on top too
  int n_pml = 20;              // CPML cells on each absorbing side (0: rigid edges)
  double pml_reflection = 1e-4;
  double f_dominant = 20;      // Hz, the CPML's frequency shift pi f_dominant
  // The CPML's frequency shift profile (seismic/cpml.h): linear (falling to 0 at the outer
  // edge), constant, or automatic: constant where vp_max / vs_min over the cells at the
  // absorbing edges exceeds cpml_constant_alpha_above (a slow shear layer under fast rock),
  // linear otherwise.
  enum class CpmlAlpha { automatic, linear, constant };
  CpmlAlpha cpml_alpha = CpmlAlpha::automatic;
  // A sponge in the absorbing layers' cells of slow shear (vp_max / vs of the cell above
  // cpml_constant_alpha_above): velocities and stresses multiplied each step by exp(-gamma dt),
  // gamma = cpml_sponge (s_x^4 + s_z^4), s the normalised depth into the layer (so cpml_sponge
  // is the rate at its outer edge, 1/s). The same factor on both halves of the scheme damps
  // without changing the impedance at normal incidence (rho -> rho (1 + i gamma / w),
  // M -> M / (1 + i gamma / w)). It removes the slowly growing modes that the constant profile
  // alone leaves above vp_max / vs of about 10. Measured in trial runs (the suite's check is
  // tests/seismic/test_elastic_fd.cpp "water over a soft..."): a 20 m layer of 1800 / 360 m/s over
  // 4500 / 2600 m/s rock under a free surface grew 10^5-fold in 12 s at f_dominant 30 Hz and
  // 10^31-fold at 15 Hz without it; with it bounded over 120 s, also for 1800 / 225 m/s
  // (ratio 20) and 1500 / 150 m/s over 5000 m/s rock (33), and half the sponge still held at
  // 20. -1: pi f_dominant (the frequency shift's value) whenever the profile is constant, none
  // with the linear one (where it does not help); 0: none.
  double cpml_sponge = -1;
  int nan_check_interval = 50; // steps between NaN/Inf checks (>= 1)
  // Attenuation (with model.qp, qs): relaxation mechanisms and the band where Q is constant
  // (0: f_dominant / 5 to 3 f_dominant, the Ricker's band), and the frequency at which vp, vs
  // are the phase velocities (0: f_dominant).
  int sls_mechanisms = 3;
  double q_f_min = 0, q_f_max = 0, q_f_ref = 0;
};

// vp_max / vs_min over the cells touching the absorbing edges (the sides, the bottom, and the
// top without a free surface), vs > 0 only; 0 without CPML or shear there.
double cpml_shear_ratio(const ElasticModel& model, const ElasticOptions& options);
// The ratio above which the automatic profile keeps alpha constant: 5, or 3 with a free surface
// (a surface layer's Rayleigh waves run along the surface into the side layers: measured, a
// layer of vp 2000, vs 1100 over 4000 / 2300 m/s rock, ratio 3.6, grew without bound within
// 30,000 steps with the linear profile and decayed with the constant one; 3.1 and 2.8 were
// stable over 80,000 steps).
double cpml_constant_alpha_above(const ElasticOptions& options);

// Largest stable dt (s) for the model and options (order and coefficients).
double elastic_max_stable_dt(const ElasticModel& model, const ElasticOptions& options);

// Components recorded at each receiver every step, sample n at t = n dt (n = 0 .. n_steps):
// vx and vz (m/s; the mean of the two half steps around t), p (Pa, -(sxx + szz) / 2 at t).
struct ElasticRecording {
  double dt = 0;
  int n_samples = 0;
  std::vector<double> x, z;            // m
  std::vector<float> vx, vz, p;        // [receiver * n_samples + n]
};

enum class ForceDirection { x, z };

class ElasticSolver {
 public:
  // Validates (InputError naming the value and the allowed range) and throws NumericalError
  // for a dt above the stable limit, naming it, the cell and the velocity that set it.
  ElasticSolver(const ElasticModel& model, const ElasticOptions& options);
  ~ElasticSolver();
  ElasticSolver(const ElasticSolver&) = delete;
  ElasticSolver& operator=(const ElasticSolver&) = delete;

  double dt() const { return dt_; }
  int n_steps() const { return n_steps_; }
  long step_index() const { return step_; }
  double time() const { return step_ * dt_; }

  // Point force F(t) (N/m) at (x, z) along x or z, spread onto that component's nodes by the
  // Kaiser-windowed sinc (Hicks 2002; 8 x 8 nodes). InputError outside the model.
  void add_force(double x, double z, ForceDirection direction, Wavelet force);
  // Moment tensor source (N m/m per unit of the wavelet): M(t) = (mxx, mzz, mxz) m(t), spread
  // onto the stress nodes likewise. An explosion: mxx = mzz = 1.
  void add_moment(double x, double z, double mxx, double mzz, double mxz, Wavelet moment);
  // Receivers of vx, vz and p, interpolated (the same sinc) from each component's own nodes.
  // Returns the first index.
  int add_receivers(const std::vector<double>& x, const std::vector<double>& z);

  void step();
  // Two steps in one sweep (elastic_kernel::update_two_steps, temporal blocking) when two or
  // more are left, the model has neither attenuation nor tilt (their full-grid passes between
  // the updates) and no source or receiver stencil reaches a halo row (n_pml under 4), else one
  // step: the same fields and recordings as step() twice, bit for bit.
  // run_steps' unit of work (acoustic_fd.h).
  void advance();
  void run(const ProgressCallback& progress = {});
  void check_finite() const;

  const ElasticRecording& recording() const { return recording_; }
  // Elastic energy per unit length (J/m) inside the model: kinetic rho |v|^2 / 2 plus strain
  // energy (plane strain, from the stresses by the compliance), v at t - dt/2.
  double energy() const;
  // vz (m/s) at the model's vz nodes (i, k + 1/2), at t - dt/2; and p (Pa) at the centres.
  Section vz_field() const;
  Section pressure() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double dt_ = 0;
  int n_steps_ = 0;
  long step_ = 0;
  ElasticRecording recording_;
};

}  // namespace fourd::seismic
