#include "seismic/acoustic_fd.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "seismic/acoustic_kernel.h"
#include "seismic/cpml.h"
#include "seismic/flush_subnormals.h"

namespace fourd::seismic {

namespace {

// Stencil sum |9/8| + |-1/24| of eq. (3); eq. (4) is dt <= dx / (vmax sqrt(2) stencil_sum).
constexpr double stencil_sum = 9.0 / 8.0 + 1.0 / 24.0;

void validate_model(const AcousticModel& model) {
  const Grid2D& g = model.grid;
  if (g.vertical != VerticalAxis::depth)
    throw InputError("AcousticModel: grid.vertical is time; the acoustic FD needs a depth grid "
                     "(z in m)");
  if (g.nx < 4 || g.nz < 4)
    throw InputError(fmt::format("AcousticModel: grid is {} x {} cells; the 4th-order stencil "
                                 "needs at least 4 x 4", g.nx, g.nz));
  if (!(g.dx > 0) || !(g.dz > 0) || std::abs(g.dx - g.dz) > 1e-9 * g.dx)
    throw InputError(fmt::format("AcousticModel: dx = {} m and dz = {} m: the acoustic FD needs "
                                 "square cells, dx == dz > 0; resample the model", g.dx, g.dz));
  const std::size_t n = g.size();
  if (model.vp.size() != n || model.rho.size() != n)
    throw InputError(fmt::format("AcousticModel: vp has {} and rho {} values, the {} x {} grid "
                                 "needs {}", model.vp.size(), model.rho.size(), g.nx, g.nz, n));
  for (std::size_t c = 0; c < n; ++c) {
    const float v = model.vp[c], r = model.rho[c];
    if (!(std::isfinite(v) && v > 0) || !(std::isfinite(r) && r > 0))
      throw InputError(fmt::format("AcousticModel: vp = {} m/s, rho = {} kg/m^3 at x = {} m, "
                                   "z = {} m: both must be finite and > 0", v, r,
                                   g.x(static_cast<int>(c % g.nx)),
                                   g.z(static_cast<int>(c / g.nx))));
  }
}

void validate_options(const AcousticOptions& o) {
  if (!(o.dt >= 0) || !std::isfinite(o.dt))
    throw InputError(fmt::format("AcousticOptions: dt = {} s must be >= 0 (0: 0.9 of the "
                                 "largest stable)", o.dt));
  if (!(o.t_max > 0) || !std::isfinite(o.t_max))
    throw InputError(fmt::format("AcousticOptions: t_max = {} s must be > 0", o.t_max));
  if (o.n_pml < 0 || o.n_pml > 1000)
    throw InputError(fmt::format("AcousticOptions: n_pml = {} must be in [0, 1000]", o.n_pml));
  if (!(o.pml_reflection > 0 && o.pml_reflection < 1))
    throw InputError(fmt::format("AcousticOptions: pml_reflection = {} must be in (0, 1)",
                                 o.pml_reflection));
  if (!(o.f_dominant > 0) || !std::isfinite(o.f_dominant))
    throw InputError(fmt::format("AcousticOptions: f_dominant = {} Hz must be > 0",
                                 o.f_dominant));
  if (o.nan_check_interval < 1)
    throw InputError(fmt::format("AcousticOptions: nan_check_interval = {} must be >= 1",
                                 o.nan_check_interval));
}

float max_velocity(const AcousticModel& model) {
  return *std::max_element(model.vp.begin(), model.vp.end());
}

}  // namespace

double max_stable_dt(const AcousticModel& model) {
  validate_model(model);
  return model.grid.dx / (max_velocity(model) * std::sqrt(2.0) * stencil_sum);
}

struct AcousticSolver::Impl {
  Grid2D grid;  // the model grid
  AcousticOptions options;
  double dt_stable = 0;  // eq. (4), for messages
  int n_pml = 0, n_top = 0;  // absorbing cells left/right/bottom, and on top
  kernel::Layout layout;
  std::vector<float> p, vx, vz, cbx, cbz, ck;
  kernel::Cpml cpml;
  std::vector<float> kappa_model, rho_model;  // K and rho on the model grid, for energy()

  struct SourceTerm {
    std::vector<std::size_t> cells;  // layout indices
    std::vector<float> weights;      // density (Pa/s per unit wavelet), dt folded in
    Wavelet wavelet;
  };
  std::vector<SourceTerm> sources;

  struct Receiver {
    std::size_t cell[4];
    float weight[4];
  };
  std::vector<Receiver> receivers;

  // For two steps per sweep (advance): the sources' cells and the receivers' cells by row, in
  // their original order within a row (so each cell sums its terms as step() does), rebuilt
  // when sources or receivers are added; the first step's wavelet values, and the receivers'
  // cell values of the first step.
  struct ByRow {
    std::vector<std::size_t> start;  // nz + 1
    std::vector<std::size_t> index;  // (term << 32 | cell) for sources, receiver * 4 + corner for receivers
  };
  bool rows_stale = true, rows_inside = true;
  ByRow source_rows, receiver_rows;
  std::vector<double> wavelet_now;
  std::vector<float> receiver_cells;
  void build_rows();
  void after_first(int k);

  // Computational (padded) indices of model cell (k, i).
  int column(int i) const { return i + n_pml; }
  int row(int k) const { return k + n_top; }

  // Bilinear stencil at (x, z) in m: 4 layout indices and weights. InputError outside the
  // model's cell centres.
  void bilinear(double x, double z, const char* what, std::size_t cells[4],
                float weights[4]) const {
    const double fx = (x - grid.x0) / grid.dx, fz = (z - grid.z0) / grid.dz;
    const double eps = 1e-9;
    if (!(fx >= -eps && fx <= grid.nx - 1 + eps && fz >= -eps && fz <= grid.nz - 1 + eps))
      throw InputError(fmt::format(
          "AcousticSolver: {} at x = {} m, z = {} m lies outside the model's cell centres, "
          "x in [{}, {}] m, z in [{}, {}] m", what, x, z, grid.x0, grid.x(grid.nx - 1), grid.z0,
          grid.z(grid.nz - 1)));
    const int i0 = std::clamp(static_cast<int>(std::floor(fx)), 0, grid.nx - 2);
    const int k0 = std::clamp(static_cast<int>(std::floor(fz)), 0, grid.nz - 2);
    const double wx = std::clamp(fx - i0, 0.0, 1.0), wz = std::clamp(fz - k0, 0.0, 1.0);
    cells[0] = layout.at(row(k0), column(i0));
    cells[1] = layout.at(row(k0), column(i0 + 1));
    cells[2] = layout.at(row(k0 + 1), column(i0));
    cells[3] = layout.at(row(k0 + 1), column(i0 + 1));
    weights[0] = static_cast<float>((1 - wx) * (1 - wz));
    weights[1] = static_cast<float>(wx * (1 - wz));
    weights[2] = static_cast<float>((1 - wx) * wz);
    weights[3] = static_cast<float>(wx * wz);
  }
};

AcousticSolver::AcousticSolver(const AcousticModel& model, const AcousticOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validate_model(model);
  validate_options(options);
  const Grid2D& g = model.grid;
  const double vmax = max_velocity(model);
  const double dt_stable = max_stable_dt(model);
  if (options.dt > dt_stable)
    throw NumericalError(fmt::format(
        "AcousticSolver: dt = {:.6g} s violates the CFL limit of the 4th-order staggered scheme "
        "for vmax = {:.6g} m/s and dx = {:.6g} m: the largest stable dt is {:.6g} s "
        "(dx / (vmax sqrt(2) (9/8 + 1/24))); use dt <= {:.6g} s, or dt = 0 for 0.9 of it",
        options.dt, vmax, g.dx, dt_stable, dt_stable));
  dt_ = options.dt > 0 ? options.dt : 0.9 * dt_stable;
  n_steps_ = static_cast<int>(std::ceil(options.t_max / dt_ - 1e-9));

  Impl& s = *impl_;
  s.grid = g;
  s.options = options;
  s.dt_stable = dt_stable;
  s.n_pml = options.n_pml;
  s.n_top = options.free_surface ? 0 : options.n_pml;
  const int nx = g.nx + 2 * s.n_pml;
  const int nz = g.nz + s.n_top + s.n_pml;
  s.layout = kernel::Layout(nx, nz);
  const std::size_t size = s.layout.size();
  s.p.assign(size, 0.0f);
  s.vx.assign(size, 0.0f);
  s.vz.assign(size, 0.0f);
  s.cbx.assign(size, 0.0f);
  s.cbz.assign(size, 0.0f);
  s.ck.assign(size, 0.0f);

  // Model values extended into the absorbing layers (and one halo row above a free surface).
  auto model_index = [&](int k, int i) {
    const int mk = std::clamp(k - s.n_top, 0, g.nz - 1);
    const int mi = std::clamp(i - s.n_pml, 0, g.nx - 1);
    return g.index(mk, mi);
  };
  const double dt_dx = dt_ / g.dx;
  for (int k = -1; k < nz; ++k) {
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = model_index(k, i);
      const double b = 1.0 / model.rho[c];
      const double b_right = 1.0 / model.rho[model_index(k, i + 1)];
      const double b_below = 1.0 / model.rho[model_index(k + 1, i)];
      const double vp = model.vp[c];
      const std::size_t at = s.layout.at(k, i);
      s.cbz[at] = static_cast<float>(dt_dx * 0.5 * (b + b_below));
      if (k < 0) continue;
      s.cbx[at] = static_cast<float>(dt_dx * 0.5 * (b + b_right));
      s.ck[at] = static_cast<float>(dt_dx * model.rho[c] * vp * vp);
    }
  }
  s.kappa_model.resize(g.size());
  s.rho_model.assign(model.rho.begin(), model.rho.end());
  for (std::size_t c = 0; c < g.size(); ++c)
    s.kappa_model[c] = model.rho[c] * model.vp[c] * model.vp[c];

  // CPML profiles, positions in cell units of the computational grid (half nodes at +1/2).
  kernel::Cpml& cp = s.cpml;
  cp.n_left = cp.n_right = cp.n_bottom = s.n_pml;
  cp.n_top = s.n_top;
  if (s.n_pml > 0) {
    // With a free surface nothing is above the model: the z strips see no top layer (n_top 0).
    CpmlStrips x = cpml_strips(cp.n_left, cp.n_right, nx, s.n_pml, g.nx, s.n_pml, g.dx, vmax, options.pml_reflection,
                               options.f_dominant, dt_);
    CpmlStrips z = cpml_strips(cp.n_top, cp.n_bottom, nz, s.n_top, g.nz, s.n_pml, g.dx, vmax, options.pml_reflection,
                               options.f_dominant, dt_);
    cp.ax_int = std::move(x.a_int), cp.bx_int = std::move(x.b_int), cp.ax_half = std::move(x.a_half), cp.bx_half = std::move(x.b_half);
    cp.az_int = std::move(z.a_int), cp.bz_int = std::move(z.b_int), cp.az_half = std::move(z.a_half), cp.bz_half = std::move(z.b_half);
    const std::size_t n_strip_x = cp.n_left + cp.n_right, n_strip_z = cp.n_top + cp.n_bottom;
    cp.psi_dpdx.assign(static_cast<std::size_t>(nz) * n_strip_x, 0.0f);
    cp.psi_dvxdx.assign(static_cast<std::size_t>(nz) * n_strip_x, 0.0f);
    cp.psi_dpdz.assign(n_strip_z * nx, 0.0f);
    cp.psi_dvzdz.assign(n_strip_z * nx, 0.0f);
  }

  recording_.dt = dt_;
  recording_.n_samples = n_steps_ + 1;
}

AcousticSolver::~AcousticSolver() = default;

void AcousticSolver::add_point_source(double x, double z, Wavelet wavelet) {
  Impl& s = *impl_;
  Impl::SourceTerm term;
  std::size_t cells[4];
  float weights[4];
  s.bilinear(x, z, "point source", cells, weights);
  const double scale = dt_ / (s.grid.dx * s.grid.dz);  // delta(x) delta(z) -> 1 / (dx dz)
  for (int c = 0; c < 4; ++c) {
    if (weights[c] == 0.0f) continue;
    term.cells.push_back(cells[c]);
    term.weights.push_back(static_cast<float>(weights[c] * scale));
  }
  term.wavelet = std::move(wavelet);
  s.sources.push_back(std::move(term));
  s.rows_stale = true;
}

void AcousticSolver::add_distributed_source(const std::vector<float>& density, Wavelet wavelet,
                                            SourceEdges edges) {
  Impl& s = *impl_;
  if (density.size() != s.grid.size())
    throw InputError(fmt::format("AcousticSolver: distributed source has {} values, the {} x {} "
                                 "model grid needs {}", density.size(), s.grid.nx, s.grid.nz,
                                 s.grid.size()));
  Impl::SourceTerm term;
  for (int k = 0; k < s.grid.nz; ++k)
    for (int i = 0; i < s.grid.nx; ++i) {
      const float v = density[s.grid.index(k, i)];
      if (!std::isfinite(v))
        throw InputError(fmt::format("AcousticSolver: distributed source = {} at x = {} m, "
                                     "z = {} m must be finite", v, s.grid.x(i), s.grid.z(k)));
      if (v == 0.0f) continue;
      const bool extend = edges == SourceEdges::extend_sideways;
      const int i_begin = extend && i == 0 ? -s.n_pml : i;
      const int i_end = extend && i == s.grid.nx - 1 ? i + s.n_pml : i;
      for (int ie = i_begin; ie <= i_end; ++ie) {
        term.cells.push_back(s.layout.at(s.row(k), s.column(ie)));
        term.weights.push_back(static_cast<float>(v * dt_));
      }
    }
  term.wavelet = std::move(wavelet);
  s.sources.push_back(std::move(term));
  s.rows_stale = true;
}

int AcousticSolver::add_receivers(const std::vector<double>& x, const std::vector<double>& z) {
  Impl& s = *impl_;
  if (x.size() != z.size())
    throw InputError(fmt::format("AcousticSolver: {} receiver x but {} z positions", x.size(),
                                 z.size()));
  const int first = static_cast<int>(s.receivers.size());
  for (std::size_t j = 0; j < x.size(); ++j) {
    Impl::Receiver r;
    s.bilinear(x[j], z[j], "receiver", r.cell, r.weight);
    s.receivers.push_back(r);
    s.rows_stale = true;
    recording_.x.push_back(x[j]);
    recording_.z.push_back(z[j]);
  }
  // Samples already taken (receivers added after stepping) stay zero for the new ones.
  recording_.samples.resize(s.receivers.size() * static_cast<std::size_t>(recording_.n_samples),
                            0.0f);
  return first;
}

void AcousticSolver::Impl::build_rows() {
  const int nz = layout.nz;
  rows_inside = true;
  auto row_of = [&](std::size_t cell) { return static_cast<int>(cell / static_cast<std::size_t>(layout.stride)) - kernel::Layout::halo; };
  auto build = [&](ByRow& by, const std::vector<std::pair<int, std::size_t>>& entries) {
    by.start.assign(static_cast<std::size_t>(nz) + 1, 0);
    for (const auto& [k, e] : entries) ++by.start[static_cast<std::size_t>(k) + 1];
    for (int k = 0; k < nz; ++k) by.start[k + 1] += by.start[k];
    by.index.assign(entries.size(), 0);
    std::vector<std::size_t> fill(by.start.begin(), by.start.end() - 1);
    for (const auto& [k, e] : entries) by.index[fill[k]++] = e;
  };
  std::vector<std::pair<int, std::size_t>> e;
  for (std::size_t t = 0; t < sources.size(); ++t)
    for (std::size_t c = 0; c < sources[t].cells.size(); ++c) {
      const int k = row_of(sources[t].cells[c]);
      rows_inside = rows_inside && k >= 0 && k < nz && c < (std::size_t{1} << 32);
      if (k >= 0 && k < nz) e.push_back({k, t << 32 | c});
    }
  build(source_rows, e);
  e.clear();
  for (std::size_t r = 0; r < receivers.size(); ++r)
    for (int c = 0; c < 4; ++c) {
      const int k = row_of(receivers[r].cell[c]);
      rows_inside = rows_inside && k >= 0 && k < nz;
      if (k >= 0 && k < nz) e.push_back({k, r * 4 + static_cast<std::size_t>(c)});
    }
  build(receiver_rows, e);
  wavelet_now.assign(sources.size(), 0.0f);
  receiver_cells.assign(receivers.size() * 4, 0.0f);
  rows_stale = false;
}

// Row k's pressure at the first step of a pair is done: its sources added (as step() adds them,
// term by term), then its receiver cells read.
void AcousticSolver::Impl::after_first(int k) {
  float* pp = p.data();
  for (std::size_t q = source_rows.start[k]; q < source_rows.start[k + 1]; ++q) {
    const std::size_t t = source_rows.index[q] >> 32, c = source_rows.index[q] & 0xffffffffu;
    if (wavelet_now[t] != 0.0) pp[sources[t].cells[c]] += static_cast<float>(wavelet_now[t]) * sources[t].weights[c];
  }
  for (std::size_t q = receiver_rows.start[k]; q < receiver_rows.start[k + 1]; ++q) {
    const std::size_t r = receiver_rows.index[q] / 4, c = receiver_rows.index[q] % 4;
    receiver_cells[receiver_rows.index[q]] = pp[receivers[r].cell[c]];
  }
}

void AcousticSolver::advance() {
  Impl& s = *impl_;
  const FlushSubnormals flush;  // the sources and samples on this thread as in the kernels' threads (either path)
  if (s.rows_stale) s.build_rows();
  if (n_steps_ - step_ < 2 || !s.rows_inside) return step();
  const bool free_surface = s.options.free_surface;
  // The first step's wavelet values: p(t + dt) += dt f(t + dt/2), as step().
  for (std::size_t t = 0; t < s.sources.size(); ++t) s.wavelet_now[t] = s.sources[t].wavelet((step_ + 0.5) * dt_);
  kernel::update_fused_two(s.layout, s.p.data(), s.vx.data(), s.vz.data(), s.cbx.data(), s.cbz.data(), s.ck.data(), s.cpml, free_surface,
                           [&s](int k) { s.after_first(k); });
  ++step_;
  const int n = recording_.n_samples;
  if (step_ < n)
    for (std::size_t r = 0; r < s.receivers.size(); ++r) {
      double v = 0;
      for (int c = 0; c < 4; ++c) v += static_cast<double>(s.receivers[r].weight[c]) * s.receiver_cells[r * 4 + c];
      recording_.samples[r * n + step_] = static_cast<float>(v);
    }
  finish_step();  // the second step's sources, mirror and receivers
}

void AcousticSolver::step() {
  Impl& s = *impl_;
  const FlushSubnormals flush;  // the sources and samples on this thread as in the kernels' threads (either path)
  // v(t + dt/2), its free-surface mirror and p(t + dt) in one sweep (acoustic_kernel.h).
  kernel::update_fused(s.layout, s.p.data(), s.vx.data(), s.vz.data(), s.cbx.data(), s.cbz.data(), s.ck.data(), s.cpml, s.options.free_surface);
  finish_step();
}

void AcousticSolver::finish_step() {
  Impl& s = *impl_;
  // Sources enter (1) centred at the half step: p(t + dt) += dt f(t + dt/2).
  const double t_half = (step_ + 0.5) * dt_;
  for (const auto& term : s.sources) {
    const double w = term.wavelet(t_half);
    if (w == 0.0) continue;
    const float wf = static_cast<float>(w);
    float* p = s.p.data();
    const std::size_t n = term.cells.size();
    for (std::size_t c = 0; c < n; ++c) p[term.cells[c]] += wf * term.weights[c];
  }
  if (s.options.free_surface) kernel::mirror_pressure_free_surface(s.layout, s.p.data());
  ++step_;
  if (step_ < recording_.n_samples) {
    const float* p = s.p.data();
    for (std::size_t r = 0; r < s.receivers.size(); ++r) {
      const auto& rc = s.receivers[r];
      double v = 0;
      for (int c = 0; c < 4; ++c) v += static_cast<double>(rc.weight[c]) * p[rc.cell[c]];
      recording_.samples[r * recording_.n_samples + step_] = static_cast<float>(v);
    }
  }
}

void AcousticSolver::check_finite() const {
  const Impl& s = *impl_;
  const float* p = s.p.data();
  const std::size_t n = s.p.size();
  // 0 * x is NaN exactly when x is NaN or Inf; the sum vectorises, unlike a branch per cell.
  float probe = 0.0f;
#pragma omp parallel for reduction(+ : probe) schedule(static) if (kernel::use_threads(s.layout))
  for (std::size_t c = 0; c < n; ++c) probe += 0.0f * p[c];
  if (std::isfinite(probe)) return;
  const auto bad = std::find_if(s.p.begin(), s.p.end(), [](float v) { return !std::isfinite(v); });
  const std::size_t at = static_cast<std::size_t>(bad - s.p.begin());
  const int k = static_cast<int>(at / s.layout.stride) - kernel::Layout::halo - s.n_top;
  const int i = static_cast<int>(at % s.layout.stride) - kernel::Layout::halo - s.n_pml;
  const bool inside = k >= 0 && k < s.grid.nz && i >= 0 && i < s.grid.nx;
  throw NumericalError(fmt::format(
      "AcousticSolver: pressure is {} at step {} of {} (t = {:.6g} s) in the cell at x = {:.6g} m, "
      "z = {:.6g} m ({}): the run is unstable or fed bad values; use a smaller dt (now {:.6g} s, "
      "largest stable {:.6g} s), and check the model (vp, rho) and the source wavelets for "
      "NaN/Inf or extreme values",
      std::isnan(*bad) ? "NaN" : "Inf", step_, n_steps_, time(), s.grid.x(i), s.grid.z(k),
      inside ? "inside the model" : "in the absorbing layer", dt_, s.dt_stable));
}

void AcousticSolver::run(const ProgressCallback& progress) { run_steps(*this, impl_->options.nan_check_interval, progress); }

Section AcousticSolver::pressure() const {
  const Impl& s = *impl_;
  Section out(s.grid, "Pa");
  for (int k = 0; k < s.grid.nz; ++k)
    for (int i = 0; i < s.grid.nx; ++i) out(k, i) = s.p[s.layout.at(s.row(k), s.column(i))];
  return out;
}

double AcousticSolver::energy() const {
  const Impl& s = *impl_;
  double e = 0;
  for (int k = 0; k < s.grid.nz; ++k)
    for (int i = 0; i < s.grid.nx; ++i) {
      const std::size_t m = s.grid.index(k, i);
      const std::size_t at = s.layout.at(s.row(k), s.column(i));
      const double p = s.p[at], vx = s.vx[at], vz = s.vz[at];
      e += p * p / (2.0 * s.kappa_model[m]) + 0.5 * s.rho_model[m] * (vx * vx + vz * vz);
    }
  return e * s.grid.dx * s.grid.dz;
}

}  // namespace fourd::seismic
