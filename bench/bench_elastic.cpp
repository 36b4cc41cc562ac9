// Throughput of the 2D elastic FD solver (seismic/elastic_fd.h) for orders 2, 4, 8 at 1 and 2
// threads on grids of 500^2 to 4000^2 cells, beside the memory-bandwidth bound of the same
// thread count.
//
// The solver advances two steps per sweep (elastic_kernel::update_two_steps) in the
// isotropic and VTI runs, one step per pass with attenuation or tilt. Bytes per cell update
// assumed for the bound are the one-step passes' (float32, each array streamed once per pass,
// stencil neighbours served from cache), so that the two-step sweep can reach twice the bound:
//   velocity pass: read sxx, szz, sxz, bx, bz, vx, vz (28 B), write vx, vz (8 B)           = 36 B
//   stress pass: read vx, vz, sxx, szz, sxz, l2m, lam, mxz (32 B), write sxx, szz, sxz (12 B) = 44 B
//   total 80 B per cell and step (the CPML strips add a few % on the small grids).
// Variants at 2000^2, order 4: attenuation (3 standard linear solids: the stresses copied, 3
// rates' coefficients, 9 memory variables read and written, the stresses again: about 150 B more
// per cell update, 230 B) and TTI (the stresses copied, the rates recovered and written, the
// couplings' 4 coefficients, the stresses again: about 130 B more, 210 B).
// The working set is 10 float arrays: 40 B per cell, 10 MB at 500^2 (partly in the last-level
// cache), 640 MB at 4000^2. Cells are the computational cells (model plus the 20-cell CPML on
// every side). A homogeneous rock (vp 3000, vs 1732 m/s) with an explosion in the middle.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "bench/bench.h"
#include "seismic/elastic_fd.h"
#include "seismic/elastic_kernel.h"
#include "seismic/fd_coefficients.h"
#include "seismic/wavelet.h"

namespace fourd::bench {

namespace {

constexpr double bytes_per_cell_update = 80.0;

// The kernel alone (no CPML, no free surface) on n x n cells: the solver's two sweeps per step
// (update_velocity, update_stress) or two steps per sweep (update_two_steps, temporal blocking,
// 40 B per cell update); Mcell/s, the best of 3.
double kernel_rate(int n, int order, int steps, int threads, bool two_steps) {
  namespace ek = seismic::elastic_kernel;
  omp_set_num_threads(threads);
  const ek::Layout L(n, n);
  std::vector<float> vx(L.size(), 0.0f), vz(L.size(), 0.0f), sxx(L.size(), 0.0f), szz(L.size(), 0.0f), sxz(L.size(), 0.0f);
  const std::vector<float> bx(L.size(), 1e-3f), bz(L.size(), 1e-3f), c11(L.size(), 1e-3f), c13(L.size(), 1e-3f), c33(L.size(), 1e-3f),
      mxz(L.size(), 1e-3f);
  sxx[L.at(n / 2, n / 2)] = 1.0f;
  ek::Stencil st;
  const std::vector<double> c = seismic::staggered_coefficients(order, seismic::FdCoefficients::taylor);
  st.n = static_cast<int>(c.size());
  for (int m = 0; m < st.n; ++m) st.c[m] = static_cast<float>(c[m]);
  ek::Cpml cp;
  const ek::Fields f{vx.data(), vz.data(), sxx.data(), szz.data(), sxz.data()};
  const ek::Coefficients co{bx.data(), bz.data(), c11.data(), c13.data(), c33.data(), mxz.data()};
  const ek::StepHooks none;
  auto two = [&] {
    if (two_steps) return ek::update_two_steps(L, st, f, co, cp, false, none);
    for (int q = 0; q < 2; ++q) ek::update_velocity(L, st, f, co, cp), ek::update_stress(L, st, f, co, cp, false);
  };
  two();
  double best = 0;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < steps; s += 2) two();
    best = std::max(best, static_cast<double>(n) * n * steps / seconds_since(t0) / 1e6);
  }
  return best;
}

}  // namespace

int run_elastic(const std::string& csv_path) {
  const int max_threads = omp_get_max_threads();
  fmt::print("fourd_bench: 2D elastic FD (velocity-stress), float32, {} B per cell update assumed\n", bytes_per_cell_update);
  std::vector<int> thread_counts;
  const std::vector<double> bandwidth = bandwidth_per_thread_count(bytes_per_cell_update, thread_counts);
  fmt::print("{:>6} {:>11} {:>10} {:>8} {:>6} {:>9} {:>10} {:>12} {:>8}\n", "order", "model grid", "cells", "threads", "steps", "seconds",
             "Mcell/s", "bound Mcell/s", "of bound");
  std::vector<std::string> rows;
  for (int n : {500, 1000, 2000, 4000})
    for (int order : {2, 4, 8})
      for (std::size_t ti = 0; ti < thread_counts.size(); ++ti) {
        const int threads = thread_counts[ti];
        omp_set_num_threads(threads);
        seismic::ElasticModel m;
        m.grid.nx = m.grid.nz = n;
        m.grid.dx = m.grid.dz = 5.0;
        m.vp.assign(m.grid.size(), 3000.0f), m.vs.assign(m.grid.size(), 1732.0f), m.rho.assign(m.grid.size(), 2000.0f);
        seismic::ElasticOptions o;
        o.order = order;
        o.t_max = 100.0;
        seismic::ElasticSolver s(m, o);
        s.add_moment(m.grid.x(n / 2), m.grid.z(n / 2), 1, 1, 0, [](double t) { return seismic::delayed_ricker(t, 15.0); });
        const long cells = static_cast<long>(n + 2 * o.n_pml) * (n + 2 * o.n_pml);
        const int steps = 2 * static_cast<int>(std::max(5L, 500000000L / cells / (order == 8 ? 2 : 1) / (threads == 1 ? 2 : 1)));
        while (s.step_index() < 6) s.advance();  // warm-up: page faults, clone resolution
        const auto t0 = std::chrono::steady_clock::now();
        while (s.step_index() < 6 + steps) s.advance();  // two steps per sweep (elastic_fd.h)
        const double seconds = seconds_since(t0);
        s.check_finite();
        const int used = cells >= 400000 ? threads : 1;  // elastic_kernel's threshold (acoustic_kernel.h)
        const double rate = static_cast<double>(cells) * steps / seconds / 1e6, bound = bandwidth[ti] / bytes_per_cell_update / 1e6;
        fmt::print("{:>6} {:>11} {:>10} {:>8} {:>6} {:>9.3f} {:>10.0f} {:>12.0f} {:>7.0f}%\n", order, fmt::format("{}x{}", n, n), cells, used,
                   steps, seconds, rate, bound, 100 * rate / bound);
        rows.push_back(fmt::format("{},{},{},{},{},{:.6f},{:.1f},{:.2f},{},{:.1f}", order, n, cells, used, steps, seconds, rate,
                                   bandwidth[ti] / 1e9, bytes_per_cell_update, bound));
      }
  for (std::string& r : rows) r += ",isotropic";
  // The options' cost: attenuation and tilt at 2000^2, order 4.
  fmt::print("\n{:>22} {:>11} {:>8} {:>6} {:>9} {:>10} {:>8} {:>12} {:>8}\n", "variant (order 4)", "model grid", "threads", "steps", "seconds",
             "Mcell/s", "B/cell", "bound Mcell/s", "of bound");
  for (const char* variant : {"isotropic", "attenuation (3 SLS)", "TTI (30 deg)"})
    for (std::size_t ti = 0; ti < thread_counts.size(); ++ti) {
      const int threads = thread_counts[ti], n = 2000;
      omp_set_num_threads(threads);
      seismic::ElasticModel m;
      m.grid.nx = m.grid.nz = n;
      m.grid.dx = m.grid.dz = 5.0;
      const std::size_t size = m.grid.size();
      m.vp.assign(size, 3000.0f), m.vs.assign(size, 1732.0f), m.rho.assign(size, 2000.0f);
      const std::string v = variant;
      double bytes = bytes_per_cell_update;
      if (v.rfind("attenuation", 0) == 0) m.qp.assign(size, 50.0f), m.qs.assign(size, 30.0f), bytes += 150;
      if (v.rfind("TTI", 0) == 0) {
        // epsilon 0.2, delta 0.1 around vp0 3000, vs0 1732 m/s, rotated by 30 deg (the test's construction, rounded).
        m.c11.assign(size, 2.366e10f), m.c13.assign(size, 7.23e9f), m.c33.assign(size, 1.928e10f), m.c55.assign(size, 6.72e9f);
        m.c15.assign(size, 1.6e9f), m.c35.assign(size, 1.1e9f);
        bytes += 130;
      }
      seismic::ElasticOptions o;
      o.order = 4, o.t_max = 100.0;
      seismic::ElasticSolver s(m, o);
      s.add_moment(m.grid.x(n / 2), m.grid.z(n / 2), 1, 1, 0, [](double t) { return seismic::delayed_ricker(t, 15.0); });
      const long cells = static_cast<long>(n + 2 * o.n_pml) * (n + 2 * o.n_pml);
      const int steps = threads == 1 ? 60 : 100;
      while (s.step_index() < 6) s.advance();  // single steps with attenuation or tilt
      const auto t0 = std::chrono::steady_clock::now();
      while (s.step_index() < 6 + steps) s.advance();
      const double seconds = seconds_since(t0);
      s.check_finite();
      const double rate = static_cast<double>(cells) * steps / seconds / 1e6, bound = bandwidth[ti] / bytes / 1e6;
      fmt::print("{:>22} {:>11} {:>8} {:>6} {:>9.3f} {:>10.0f} {:>8.0f} {:>12.0f} {:>7.0f}%\n", variant, fmt::format("{}x{}", n, n), threads, steps,
                 seconds, rate, bytes, bound, 100 * rate / bound);
      if (v != "isotropic")
        rows.push_back(fmt::format("4,{},{},{},{},{:.6f},{:.1f},{:.2f},{},{:.1f},{}", n, cells, threads, steps, seconds, rate, bandwidth[ti] / 1e9,
                                   bytes, bound, v));
    }
  // Temporal blocking, the kernel alone (what the solver's advance() uses above).
  fmt::print("\nkernel alone, best of 3: two sweeps per step ({} B per cell update) against two steps per sweep ({} B)\n", bytes_per_cell_update,
             bytes_per_cell_update / 2);
  fmt::print("{:>6} {:>11} {:>8} {:>14} {:>9} {:>14} {:>9} {:>9}\n", "order", "grid", "threads", "2 sweeps Mc/s", "of bound", "2 steps Mc/s",
             "of bound", "speed-up");
  for (int n : {2000, 4000})
    for (int order : {4, 8})
      for (std::size_t ti = 0; ti < thread_counts.size(); ++ti) {
        const int steps = n == 2000 ? 40 : 10;
        const double sweeps = kernel_rate(n, order, steps, thread_counts[ti], false), blocked = kernel_rate(n, order, steps, thread_counts[ti], true);
        const double bound = bandwidth[ti] / bytes_per_cell_update / 1e6;
        fmt::print("{:>6} {:>11} {:>8} {:>14.0f} {:>8.0f}% {:>14.0f} {:>8.0f}% {:>8.2f}x\n", order, fmt::format("{}x{}", n, n), thread_counts[ti],
                   sweeps, 100 * sweeps / bound, blocked, 50 * blocked / bound, blocked / sweeps);
        const long cells = static_cast<long>(n) * n;
        rows.push_back(fmt::format("{},{},{},{},{},,{:.1f},{:.2f},{},{:.1f},kernel_two_sweeps", order, n, cells, thread_counts[ti], steps, sweeps,
                                   bandwidth[ti] / 1e9, bytes_per_cell_update, bound));
        rows.push_back(fmt::format("{},{},{},{},{},,{:.1f},{:.2f},{},{:.1f},kernel_two_steps", order, n, cells, thread_counts[ti], steps, blocked,
                                   bandwidth[ti] / 1e9, bytes_per_cell_update / 2, 2 * bound));
      }
  omp_set_num_threads(max_threads);
  fmt::print("(a rate above the bound means part of the working set stays in cache; grids under 400k cells run on one thread)\n");
  write_csv(csv_path, "order,n,cells,threads,steps,seconds,mcells_per_s,bandwidth_gb_s,bytes_per_cell_update,bound_mcells_per_s,variant", rows);
  return 0;
}

}  // namespace fourd::bench
