#include "seismic/acoustic_kernel.h"

#include "seismic/flush_subnormals.h"


#ifdef _OPENMP
#include <omp.h>
#endif

namespace fourd::seismic::kernel {

namespace {

// x index of strip column j.
inline int strip_column(const Cpml& cpml, int nx, int j) {
  return j < cpml.n_left ? j : nx - cpml.n_right + (j - cpml.n_left);
}

// Strip row r for computational row k, or -1 outside the z strips.
inline int strip_row(const Cpml& cpml, int nz, int k) {
  if (k >= 0 && k < cpml.n_top) return k;
  if (k >= nz - cpml.n_bottom && k < nz) return cpml.n_top + (k - (nz - cpml.n_bottom));
  return -1;
}

// v update of row k (vz for k >= k_begin, vx only for k >= 0), CPML strips included.
FOURD_KERNEL_CLONES
void velocity_row(const Layout& layout, int k, const float* p, float* vx, float* vz,
                  const float* cbx, const float* cbz, Cpml& cpml) {
  const int nx = layout.nx;
  const int nz = layout.nz;
  const int n_strip_x = cpml.n_left + cpml.n_right;
  const float* __restrict p0 = p + layout.at(k, 0);
  const float* __restrict pm1 = p + layout.at(k - 1, 0);
  const float* __restrict pp1 = p + layout.at(k + 1, 0);
  const float* __restrict pp2 = p + layout.at(k + 2, 0);
  float* __restrict vzr = vz + layout.at(k, 0);
  const float* __restrict cbzr = cbz + layout.at(k, 0);
  for (int i = 0; i < nx; ++i)
    vzr[i] -= cbzr[i] * (c1 * (pp1[i] - p0[i]) + c2 * (pp2[i] - pm1[i]));
  const int r = strip_row(cpml, nz, k);
  if (r >= 0) {
    const float a = cpml.az_half[r], b = cpml.bz_half[r];
    float* __restrict psi = cpml.psi_dpdz.data() + static_cast<std::size_t>(r) * nx;
    for (int i = 0; i < nx; ++i) {
      psi[i] = b * psi[i] + a * (c1 * (pp1[i] - p0[i]) + c2 * (pp2[i] - pm1[i]));
      vzr[i] -= cbzr[i] * psi[i];
    }
  }
  if (k < 0) return;  // free surface: only vz lives on the surface row
  float* __restrict vxr = vx + layout.at(k, 0);
  const float* __restrict cbxr = cbx + layout.at(k, 0);
  for (int i = 0; i < nx; ++i)
    vxr[i] -= cbxr[i] * (c1 * (p0[i + 1] - p0[i]) + c2 * (p0[i + 2] - p0[i - 1]));
  float* __restrict psi = cpml.psi_dpdx.data() + static_cast<std::size_t>(k) * n_strip_x;
  for (int j = 0; j < n_strip_x; ++j) {
    const int i = strip_column(cpml, nx, j);
    psi[j] = cpml.bx_half[j] * psi[j] +
             cpml.ax_half[j] * (c1 * (p0[i + 1] - p0[i]) + c2 * (p0[i + 2] - p0[i - 1]));
    vxr[i] -= cbxr[i] * psi[j];
  }
}

// p update of row k, CPML strips included.
FOURD_KERNEL_CLONES
void pressure_row(const Layout& layout, int k, float* p, const float* vx, const float* vz,
                  const float* ck, Cpml& cpml) {
  const int nx = layout.nx;
  const int nz = layout.nz;
  const int n_strip_x = cpml.n_left + cpml.n_right;
  float* __restrict pr = p + layout.at(k, 0);
  const float* __restrict vxr = vx + layout.at(k, 0);
  const float* __restrict vz0 = vz + layout.at(k, 0);
  const float* __restrict vzm1 = vz + layout.at(k - 1, 0);
  const float* __restrict vzm2 = vz + layout.at(k - 2, 0);
  const float* __restrict vzp1 = vz + layout.at(k + 1, 0);
  const float* __restrict ckr = ck + layout.at(k, 0);
  for (int i = 0; i < nx; ++i) {
    const float dvx = c1 * (vxr[i] - vxr[i - 1]) + c2 * (vxr[i + 1] - vxr[i - 2]);
    const float dvz = c1 * (vz0[i] - vzm1[i]) + c2 * (vzp1[i] - vzm2[i]);
    pr[i] -= ckr[i] * (dvx + dvz);
  }
  float* __restrict psix = cpml.psi_dvxdx.data() + static_cast<std::size_t>(k) * n_strip_x;
  for (int j = 0; j < n_strip_x; ++j) {
    const int i = strip_column(cpml, nx, j);
    psix[j] = cpml.bx_int[j] * psix[j] +
              cpml.ax_int[j] * (c1 * (vxr[i] - vxr[i - 1]) + c2 * (vxr[i + 1] - vxr[i - 2]));
    pr[i] -= ckr[i] * psix[j];
  }
  const int r = strip_row(cpml, nz, k);
  if (r >= 0) {
    const float a = cpml.az_int[r], b = cpml.bz_int[r];
    float* __restrict psi = cpml.psi_dvzdz.data() + static_cast<std::size_t>(r) * nx;
    for (int i = 0; i < nx; ++i) {
      psi[i] = b * psi[i] + a * (c1 * (vz0[i] - vzm1[i]) + c2 * (vzp1[i] - vzm2[i]));
      pr[i] -= ckr[i] * psi[i];
    }
  }
}

}  // namespace

void update_velocity(const Layout& layout, const float* p, float* vx, float* vz,
                     const float* cbx, const float* cbz, Cpml& cpml, int k_begin) {
#pragma omp parallel if (use_threads(layout))
  {
    const FlushSubnormals flush;
#pragma omp for schedule(static)
    for (int k = k_begin; k < layout.nz; ++k) velocity_row(layout, k, p, vx, vz, cbx, cbz, cpml);
  }
}

void update_pressure(const Layout& layout, float* p, const float* vx, const float* vz,
                     const float* ck, Cpml& cpml) {
#pragma omp parallel if (use_threads(layout))
  {
    const FlushSubnormals flush;
#pragma omp for schedule(static)
    for (int k = 0; k < layout.nz; ++k) pressure_row(layout, k, p, vx, vz, ck, cpml);
  }
}

void update_fused(const Layout& layout, float* p, float* vx, float* vz, const float* cbx, const float* cbz, const float* ck, Cpml& cpml,
                  bool free_surface) {
  const int nz = layout.nz;
  const int k_begin = free_surface ? -1 : 0;
#pragma omp parallel if (use_threads(layout))
  {
    const FlushSubnormals flush;
    const auto [k0, k1] = thread_block(nz, 4);  // blocks of 4 rows keep their boundary rows apart
    // Phase 1: the velocity rows and the pressure rows that need no other block's velocities
    // or old pressures, the pressure row m one row behind the velocity row m + 1 (so no
    // velocity row still to come reads it).
    if (k1 > k0) {
      for (int j = (k0 == 0 ? k_begin : k0); j < k1; ++j) {
        velocity_row(layout, j, p, vx, vz, cbx, cbz, cpml);
        if (j == 0 && free_surface) mirror_velocity_free_surface(layout, vz);
        const int m = j - 1;
        if (m >= k0 + 2 && m <= k1 - 2) pressure_row(layout, m, p, vx, vz, ck, cpml);
      }
    }
#pragma omp barrier
    // Phase 2: the block's first two and last pressure rows, whose velocities (or old
    // pressures, read by the neighbouring block's velocity rows) cross the block's edges.
    const int edge[3] = {k0, k0 + 1, k1 - 1};
    for (int e = 0; e < 3; ++e) {
      const int m = edge[e];
      if (m < k0 || m >= k1 || (e == 1 && m == edge[0]) || (e == 2 && (m == edge[0] || m == edge[1]))) continue;
      pressure_row(layout, m, p, vx, vz, ck, cpml);
    }
  }
}

void update_fused_two(const Layout& layout, float* p, float* vx, float* vz, const float* cbx, const float* cbz, const float* ck, Cpml& cpml,
                      bool free_surface, const std::function<void(int)>& after_first) {
  // Dependencies (velocity row k reads pressure rows k - 1 .. k + 2, pressure row k velocity
  // rows k - 2 .. k + 1; every update is in place, so a row's old value must outlive its
  // readers). Per block [k0, k1), the interior wavefront does the first step's velocities on
  // every row and its pressures on [k0 + 2, k1 - 2], the second step's velocities on
  // [k0 + 3, k1 - 4] and pressures on [k0 + 5, k1 - 5]; then, each after a barrier: (B) the
  // first step's edge pressure rows k0, k0 + 1, k1 - 1; (C) the second step's edge velocity rows
  // (k0 .. k0 + 2 and k1 - 3 .. k1 - 1) and the pressure rows k0 + 2 .. k0 + 4, k1 - 4 .. k1 - 2;
  // (D) the second step's edge pressure rows k0, k0 + 1, k1 - 1.
  const int nz = layout.nz;
  const int k_begin = free_surface ? -1 : 0;
  constexpr int min_rows = 12;  // the interior and its edge bands apart
#pragma omp parallel if (use_threads(layout))
  {
    const FlushSubnormals flush;
    const auto [k0, k1] = thread_block(nz, min_rows);
    const bool mine = k1 > k0;
    const int top = k0 == 0 ? k_begin : k0;  // the first velocity row (the surface's vz row -1)
    auto velocity = [&](int k) {
      velocity_row(layout, k, p, vx, vz, cbx, cbz, cpml);
      if (k == 0 && free_surface) mirror_velocity_free_surface(layout, vz);
    };
    auto first_pressure = [&](int k) {
      pressure_row(layout, k, p, vx, vz, ck, cpml);
      after_first(k);
    };
    auto in = [](int k, int lo, int hi) { return k >= lo && k <= hi; };
    // The edge rows of a block (k0, k0 + 1, k1 - 1), each once.
    auto edges = [&](const auto& f) {
      const int e[3] = {k0, k0 + 1, k1 - 1};
      for (int q = 0; q < 3; ++q)
        if (e[q] >= k0 && e[q] < k1 && (q == 0 || e[q] != e[q - 1]) && !(q == 2 && e[2] == e[0])) f(e[q]);
    };
    if (mine) {
      if (k1 - k0 >= min_rows) {
        for (int j = top; j < k1 + 4; ++j) {
          if (j < k1) velocity(j);
          if (in(j - 1, k0 + 2, k1 - 2)) first_pressure(j - 1);
          if (in(j - 3, k0 + 3, k1 - 4)) velocity(j - 3);
          if (in(j - 4, k0 + 5, k1 - 5)) pressure_row(layout, j - 4, p, vx, vz, ck, cpml);
        }
      } else {  // too few rows for the bands (a small grid on one block): the steps one by one
        for (int j = top; j < k1; ++j) velocity(j);
        for (int j = k0 + 2; j <= k1 - 2; ++j) first_pressure(j);
      }
    }
#pragma omp barrier
    if (mine) {
      edges(first_pressure);
      if (k0 == 0 && free_surface) mirror_pressure_free_surface(layout, p);
    }
#pragma omp barrier
    if (mine) {
      if (k1 - k0 >= min_rows) {
        for (int k = top; k <= k0 + 2; ++k) velocity(k);
        for (int k = k1 - 3; k < k1; ++k) velocity(k);
        for (int k = k0 + 2; k <= k0 + 4; ++k) pressure_row(layout, k, p, vx, vz, ck, cpml);
        for (int k = k1 - 4; k <= k1 - 2; ++k) pressure_row(layout, k, p, vx, vz, ck, cpml);
      } else {
        for (int k = top; k < k1; ++k) velocity(k);
        for (int k = k0 + 2; k <= k1 - 2; ++k) pressure_row(layout, k, p, vx, vz, ck, cpml);
      }
    }
#pragma omp barrier
    if (mine) edges([&](int k) { pressure_row(layout, k, p, vx, vz, ck, cpml); });
  }
}

Block thread_block(int nz, int min_rows) {
#ifdef _OPENMP
  const int n_blocks = omp_get_num_threads(), b = omp_get_thread_num();
#else
  const int n_blocks = 1, b = 0;
#endif
  if (nz < min_rows * n_blocks) return b == 0 ? Block{0, nz} : Block{nz, nz};
  return {static_cast<int>(static_cast<long>(nz) * b / n_blocks), static_cast<int>(static_cast<long>(nz) * (b + 1) / n_blocks)};
}

void mirror_pressure_free_surface(const Layout& layout, float* p) {
  float* __restrict g1 = p + layout.at(-1, 0);
  float* __restrict g2 = p + layout.at(-2, 0);
  const float* __restrict p0 = p + layout.at(0, 0);
  const float* __restrict p1 = p + layout.at(1, 0);
  for (int i = -Layout::halo; i < layout.nx + Layout::halo; ++i) {
    g1[i] = -p0[i];
    g2[i] = -p1[i];
  }
}

void mirror_velocity_free_surface(const Layout& layout, float* vz) {
  float* __restrict g2 = vz + layout.at(-2, 0);
  const float* __restrict v0 = vz + layout.at(0, 0);
  for (int i = -Layout::halo; i < layout.nx + Layout::halo; ++i) g2[i] = v0[i];
}

}  // namespace fourd::seismic::kernel
