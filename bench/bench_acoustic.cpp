// Throughput of the 2D acoustic FD solver (seismic/acoustic_fd.h) against the machine's
// memory-bandwidth limit.
//
// Bytes per cell update assumed for the bound (float32, stencil neighbours served from cache).
// The solver advances two steps per sweep (acoustic_kernel.h update_fused_two), streaming each
// array once per two steps: 36 B / 2 = 18 B per cell update. The fused sweep of one step
// (update_fused, measured beside it) streams each array once per step:
//   read p, vx, vz, cbx, cbz, ck (24 B), write p, vx, vz (12 B)          = 36 B
// (the two-sweep layout before it: velocity pass read p, vx, vz, cbx, cbz, write vx, vz = 28 B;
// pressure pass read p, vx, vz, ck, write p = 20 B; 48 B). The CPML strips
// add a few % on these grids. Written arrays are also read, so write-allocate adds no traffic. The bandwidth is measured
// with bench.h's STREAM-like triad (3 x 64 MiB of doubles, best of 5) at the same thread count
// as the run it bounds. The working set is 6 float arrays, 24 B per cell: 3.6 MB at 500 x 300
// (in the last-level cache), 96 MB at 2000 x 2000, 384 MB at 4000 x 4000.
// Cells are the computational cells (model plus absorbing layers). The model is a vertical
// velocity gradient, vp = 750 + 0.5 k m/s with k the row (0.1 m/s per metre at dz = 5 m), with
// a point source, receivers every 5th cell on top.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <vector>

#include "bench/bench.h"
#include "core/error.h"
#include "seismic/acoustic_fd.h"
#include "seismic/acoustic_kernel.h"
#include "seismic/wavelet.h"

namespace fourd::bench {

namespace {

constexpr double bytes_per_cell_update = 18.0;  // the solver: two steps per sweep
constexpr double bytes_fused = 36.0;
constexpr double bytes_two_sweeps = 48.0;

struct Case {
  int nx, nz, steps;
};

struct Result {
  Case grid;
  long cells;
  int threads;
  double seconds, mcells_per_s;
};

Result run_case(const Case& c, int threads_asked) {
  omp_set_num_threads(threads_asked);
  seismic::AcousticModel model;
  model.grid.nx = c.nx;
  model.grid.nz = c.nz;
  model.grid.dx = model.grid.dz = 5.0;
  model.grid.x0 = model.grid.z0 = 2.5;
  model.vp.resize(model.grid.size());
  model.rho.resize(model.grid.size());
  for (int k = 0; k < c.nz; ++k)
    for (int i = 0; i < c.nx; ++i) {  // a gradient, as an exploding-reflector model has
      model.vp[model.grid.index(k, i)] = static_cast<float>(750.0 + 0.5 * k);
      model.rho[model.grid.index(k, i)] = 1000.0f;
    }
  seismic::AcousticOptions options;
  options.t_max = 10.0;  // longer than the steps run here
  seismic::AcousticSolver solver(model, options);
  solver.add_point_source(model.grid.x(c.nx / 2), model.grid.z(c.nz / 4),
                          [](double t) { return seismic::delayed_ricker(t, 20.0); });
  std::vector<double> rx, rz;
  for (int i = 0; i < c.nx; i += 5) {
    rx.push_back(model.grid.x(i));
    rz.push_back(model.grid.z0);
  }
  solver.add_receivers(rx, rz);
  for (int s = 0; s < 10; s += 2) solver.advance();  // warm-up: page faults, clone resolution
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < c.steps; s += 2) solver.advance();  // two steps each (c.steps even)
  const double seconds = seconds_since(t0);
  solver.check_finite();
  const long cells = static_cast<long>(c.nx + 2 * options.n_pml) * (c.nz + 2 * options.n_pml);
  const int threads = cells >= seismic::kernel::min_cells_for_threads ? threads_asked : 1;
  return {c, cells, threads, seconds, static_cast<double>(cells) * c.steps / seconds / 1e6};
}

// The kernel alone on a layout of nx x nz cells (no CPML): two sweeps, fused, or two steps per
// sweep (Mcell/s, the best of 3 runs).
enum class Kernel { two_sweeps, fused, two_steps };
double kernel_rate(int nx, int nz, int steps, int threads, Kernel kind) {
  omp_set_num_threads(threads);
  const seismic::kernel::Layout L(nx, nz);
  std::vector<float> p(L.size(), 0.0f), vx(L.size(), 0.0f), vz(L.size(), 0.0f), cbx(L.size(), 1e-3f), cbz(L.size(), 1e-3f),
      ck(L.size(), 1e-3f);
  p[L.at(nz / 2, nx / 2)] = 1.0f;
  seismic::kernel::Cpml cp;
  const std::function<void(int)> nothing = [](int) {};
  auto two = [&] {  // two steps
    if (kind == Kernel::two_steps) {
      seismic::kernel::update_fused_two(L, p.data(), vx.data(), vz.data(), cbx.data(), cbz.data(), ck.data(), cp, false, nothing);
      return;
    }
    for (int q = 0; q < 2; ++q)
      if (kind == Kernel::fused)
        seismic::kernel::update_fused(L, p.data(), vx.data(), vz.data(), cbx.data(), cbz.data(), ck.data(), cp, false);
      else {
        seismic::kernel::update_velocity(L, p.data(), vx.data(), vz.data(), cbx.data(), cbz.data(), cp, 0);
        seismic::kernel::update_pressure(L, p.data(), vx.data(), vz.data(), ck.data(), cp);
      }
  };
  for (int s = 0; s < 6; s += 2) two();
  double best = 0;  // best of 3 (this shared machine's runs vary by up to 30 %)
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < steps; s += 2) two();
    best = std::max(best, static_cast<double>(nx) * nz * steps / seconds_since(t0) / 1e6);
  }
  return best;
}

}  // namespace

int run_acoustic(const std::string& csv_path) {
  const int max_threads = omp_get_max_threads();
  fmt::print("fourd_bench: 2D acoustic FD, 4th order in space, float32, two steps per sweep, {} B per cell update assumed\n", bytes_per_cell_update);
  std::vector<int> thread_counts;
  const std::vector<double> bandwidth = bandwidth_per_thread_count(bytes_per_cell_update, thread_counts);
  fmt::print("{:>12} {:>10} {:>8} {:>6} {:>9} {:>10} {:>14} {:>8}\n", "model grid", "cells",
             "threads", "steps", "seconds", "Mcell/s", "limit Mcell/s", "of limit");
  const std::vector<Case> cases = {{500, 300, 2000}, {2000, 600, 600}, {2000, 2000, 200}, {4000, 4000, 50}};
  std::vector<std::string> rows;
  for (const Case& c : cases)
    for (std::size_t ti = 0; ti < thread_counts.size(); ++ti) {
      const Result r = run_case(c, thread_counts[ti]);
      const double limit = bandwidth[ti] / bytes_per_cell_update / 1e6;
      fmt::print("{:>12} {:>10} {:>8} {:>6} {:>9.3f} {:>10.0f} {:>14.0f} {:>7.0f}%\n",
                 fmt::format("{}x{}", c.nx, c.nz), r.cells, r.threads, c.steps, r.seconds,
                 r.mcells_per_s, limit, 100.0 * r.mcells_per_s / limit);
      rows.push_back(fmt::format("{},{},{},{},{},{:.6f},{:.1f},{:.2f},{},{:.1f}", r.grid.nx, r.grid.nz, r.cells, r.threads,
                                 r.grid.steps, r.seconds, r.mcells_per_s, bandwidth[ti] / 1e9, bytes_per_cell_update, limit));
    }
  omp_set_num_threads(max_threads);
  fmt::print("(cells include the 20-cell CPML on every side; grids under {} cells run on one "
             "thread (acoustic_kernel.h); a rate above the limit means part of the working set "
             "stays in cache)\n", seismic::kernel::min_cells_for_threads);
  // The three layouts side by side (the kernel alone, no CPML), each against its own bound.
  fmt::print("\nkernel alone, best of 3: two sweeps per step ({} B per cell update), one fused sweep per step ({} B), one sweep per "
             "two steps ({} B, the solver's)\n", bytes_two_sweeps, bytes_fused, bytes_per_cell_update);
  fmt::print("{:>12} {:>8} {:>12} {:>9} {:>12} {:>9} {:>12} {:>9} {:>14}\n", "grid", "threads", "2-sweep Mc/s", "of limit", "fused Mc/s",
             "of limit", "2-step Mc/s", "of limit", "2-step / fused");
  for (const Case& c : {Case{2000, 2000, 200}, Case{4000, 4000, 50}})
    for (std::size_t ti = 0; ti < thread_counts.size(); ++ti) {
      const double sweeps = kernel_rate(c.nx, c.nz, c.steps, thread_counts[ti], Kernel::two_sweeps);
      const double fused = kernel_rate(c.nx, c.nz, c.steps, thread_counts[ti], Kernel::fused);
      const double blocked = kernel_rate(c.nx, c.nz, c.steps, thread_counts[ti], Kernel::two_steps);
      const double lim2 = bandwidth[ti] / bytes_two_sweeps / 1e6, limf = bandwidth[ti] / bytes_fused / 1e6,
                   limb = bandwidth[ti] / bytes_per_cell_update / 1e6;
      fmt::print("{:>12} {:>8} {:>12.0f} {:>8.0f}% {:>12.0f} {:>8.0f}% {:>12.0f} {:>8.0f}% {:>13.2f}x\n", fmt::format("{}x{}", c.nx, c.nz),
                 thread_counts[ti], sweeps, 100 * sweeps / lim2, fused, 100 * fused / limf, blocked, 100 * blocked / limb, blocked / fused);
      const long cells = static_cast<long>(c.nx) * c.nz;
      rows.push_back(fmt::format("{},{},{},{},{},,{:.1f},{:.2f},{},{:.1f},two_sweeps", c.nx, c.nz, cells, thread_counts[ti], c.steps, sweeps,
                                 bandwidth[ti] / 1e9, bytes_two_sweeps, lim2));
      rows.push_back(fmt::format("{},{},{},{},{},,{:.1f},{:.2f},{},{:.1f},fused_kernel", c.nx, c.nz, cells, thread_counts[ti], c.steps, fused,
                                 bandwidth[ti] / 1e9, bytes_fused, limf));
      rows.push_back(fmt::format("{},{},{},{},{},,{:.1f},{:.2f},{},{:.1f},two_step_kernel", c.nx, c.nz, cells, thread_counts[ti], c.steps,
                                 blocked, bandwidth[ti] / 1e9, bytes_per_cell_update, limb));
    }
  omp_set_num_threads(max_threads);
  for (std::string& r : rows)
    if (std::count(r.begin(), r.end(), ',') == 9) r += ",solver";
  write_csv(csv_path,
            "nx,nz,cells,threads,steps,seconds,mcells_per_s,bandwidth_gb_s,bytes_per_cell_update,limit_mcells_per_s,what", rows);
  return 0;
}

}  // namespace fourd::bench
