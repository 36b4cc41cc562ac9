#pragma once
// Stencils of the 2D acoustic staggered-grid scheme (seismic/acoustic_fd.h has the equations,
// eqs. (1)-(4) there). Arrays and pointers only: no allocation policy, no I/O, no logs
// (STYLE.md "Kernels, solvers and drivers apart"). The solver owns every array.
//
// Layout: computational grid of nx x nz cells (model plus absorbing layers), each field stored
// row-major with a halo of 2 cells on every side (the reach of the 4th-order stencil), so the
// interior loops have no branches. Index (k, i) with k in [-2, nz + 2), i in [-2, nx + 2).
// p(k, i) at the cell centre, vx(k, i) at (i + 1/2, k), vz(k, i) at (i, k + 1/2).
// The coefficient arrays have the same layout and fold dt / dx in:
//   cbx = dt b_x / dx,  cbz = dt b_z / dx  (b = 1/rho on the velocity nodes),  ck = dt K / dx.
#include <cstddef>
#include <functional>
#include <vector>

namespace fourd::seismic::kernel {

// 4th-order staggered coefficients, eq. (3) of acoustic_fd.h.
constexpr float c1 = 9.0f / 8.0f;
constexpr float c2 = -1.0f / 24.0f;

struct Layout {
  static constexpr int halo = 2;
  int nx = 0, nz = 0;
  int stride = 0;  // floats per row, nx + 2 halo rounded up to 16 (64-byte rows)
  Layout() = default;
  Layout(int nx_, int nz_) : nx(nx_), nz(nz_), stride(((nx_ + 2 * halo + 15) / 16) * 16) {}
  std::size_t size() const { return static_cast<std::size_t>(nz + 2 * halo) * stride; }
  std::size_t at(int k, int i) const {
    return static_cast<std::size_t>(k + halo) * stride + static_cast<std::size_t>(i + halo);
  }
};

// CPML state (Komatitsch & Martin 2007; formulas in acoustic_fd.h). Strips:
//   x: columns [0, n_left) and [nx - n_right, nx), all rows; strip column j in
//      [0, n_left + n_right) maps to i = j (j < n_left) or nx - n_right + (j - n_left).
//   z: rows [0, n_top) and [nz - n_bottom, nz), all columns; strip row r likewise.
// Coefficients a, b per strip column (x) or strip row (z), at the integer nodes (used for the
// divergence of v in the p update) and the half nodes (used for grad p in the v update).
// Memory variables psi per strip cell: x ones [k * (n_left + n_right) + j], z ones [r * nx + i].
struct Cpml {
  int n_left = 0, n_right = 0, n_top = 0, n_bottom = 0;
  std::vector<float> ax_int, bx_int, ax_half, bx_half;  // n_left + n_right
  std::vector<float> az_int, bz_int, az_half, bz_half;  // n_top + n_bottom
  std::vector<float> psi_dpdx, psi_dvxdx;               // nz * (n_left + n_right)
  std::vector<float> psi_dpdz, psi_dvzdz;               // (n_top + n_bottom) * nx
};

// Grids with fewer computational cells than this run the updates on one thread: a step then
// takes under ~0.3 ms, and the two fork/join barriers per step, which stall for a scheduler
// time slice whenever another process holds a core (measured: 30x slower on a loaded 2-core
// machine), cost more than a second thread gains.
constexpr long min_cells_for_threads = 400000;
inline bool use_threads(const Layout& layout) {
  return static_cast<long>(layout.nx) * layout.nz >= min_cells_for_threads;
}

// Inside a parallel region: this thread's rows [k0, k1) of nz (contiguous, equal shares); with
// blocks under min_rows rows (which could not keep their edge rows apart) thread 0 takes every
// row, the others none. The fused and two-step sweeps of both solvers split rows so.
struct Block {
  int k0, k1;
};
Block thread_block(int nz, int min_rows);

// v(t + dt/2) = v(t - dt/2) - dt b grad p(t), with CPML corrections, rows k in [k_begin, nz)
// for vz (k_begin = -1 with a free surface: vz on the surface itself) and [0, nz) for vx.
// OpenMP over rows.
void update_velocity(const Layout& layout, const float* p, float* vx, float* vz,
                     const float* cbx, const float* cbz, Cpml& cpml, int k_begin);

// p(t + dt) = p(t) - dt K div v(t + dt/2), with CPML corrections, rows [0, nz). OpenMP over rows.
void update_pressure(const Layout& layout, float* p, const float* vx, const float* vz,
                     const float* ck, Cpml& cpml);

// One step's velocity and pressure updates fused into one sweep over the rows (the results of
// update_velocity, the free surface's velocity mirror, then update_pressure, bit for bit):
// each thread's block of rows updates its velocity rows and, one row behind, the pressure rows
// whose velocities all lie in the block, while those rows are still in cache; after a barrier
// the block's first two and last pressure rows, which need the neighbouring blocks' new
// velocities or are read (old) by them. Moves about 36 bytes per cell-update instead of the two
// sweeps' 48.
void update_fused(const Layout& layout, float* p, float* vx, float* vz, const float* cbx, const float* cbz, const float* ck, Cpml& cpml,
                  bool free_surface);

// Two steps in one sweep (temporal blocking, a wavefront two levels deep): the results of
// update_fused twice, bit for bit, with `after_first(k)` called once for every row k in
// [0, nz) right after its pressure at the first step is computed and before any of the second
// step's updates read it (the caller adds the first step's sources there and samples its
// receivers; the thread that computed the row calls it, so calls for different rows may run
// concurrently), and the first step's free-surface pressure mirror done here after rows 0 and 1
// have had theirs. Each thread's block of rows runs the wavefront (velocity row j, pressure row
// j - 1, second-step velocity row j - 3, pressure row j - 4) over its interior; three barriers
// then finish the rows near the blocks' edges in dependency order. The fields stream once per
// two steps while the five rows between the fronts stay in cache: measured 1.9x the fused
// sweep's rate on one thread at 2000^2 and 4000^2 without CPML (docs/seismic.md).
void update_fused_two(const Layout& layout, float* p, float* vx, float* vz, const float* cbx, const float* cbz, const float* ck, Cpml& cpml,
                      bool free_surface, const std::function<void(int)>& after_first);

// Image-method free surface on the row k = -1/2 (acoustic_fd.h): p(-1) = -p(0),
// p(-2) = -p(1) after the pressure update; vz(-2) = vz(0) (vz(k) sits at k + 1/2) after the
// velocity update.
void mirror_pressure_free_surface(const Layout& layout, float* p);
void mirror_velocity_free_surface(const Layout& layout, float* vz);

}  // namespace fourd::seismic::kernel
