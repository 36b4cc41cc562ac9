#include "seismic/elastic_kernel.h"

#include <algorithm>
#include <array>

#include "seismic/acoustic_kernel.h"
#include "seismic/flush_subnormals.h"


namespace fourd::seismic::elastic_kernel {

bool use_threads(const Layout& layout) {
  return static_cast<long>(layout.nx) * layout.nz >= kernel::min_cells_for_threads;
}

namespace {

// Staggered differences of half order N (coefficients c, unscaled: the 1/dx is in the
// coefficient arrays). Along x, at unit stride; along z, at stride s.
//   plus:  the value at i + 1/2 from the integer nodes: sum c_m (f[i + m] - f[i - m + 1])
//   minus: the value at i from the half nodes (f[i] at i + 1/2): sum c_m (f[i + m - 1] - f[i - m])
template <int N>
inline float plus(const float* __restrict f, int i, long s, const float* c) {
  float d = 0;
  for (int m = 1; m <= N; ++m) d += c[m - 1] * (f[i + m * s] - f[i - (m - 1) * s]);
  return d;
}
template <int N>
inline float minus(const float* __restrict f, int i, long s, const float* c) {
  float d = 0;
  for (int m = 1; m <= N; ++m) d += c[m - 1] * (f[i + (m - 1) * s] - f[i - m * s]);
  return d;
}

inline int strip_column(const Cpml& cp, int nx, int j) { return j < cp.n_left ? j : nx - cp.n_right + (j - cp.n_left); }
inline int strip_row(const Cpml& cp, int nz, int k) {
  if (k >= 0 && k < cp.n_top) return k;
  if (k >= nz - cp.n_bottom && k < nz) return cp.n_top + (k - (nz - cp.n_bottom));
  return -1;
}

// Velocities of row k.
template <int N>
FOURD_KERNEL_CLONES void velocity_row(const Layout& L, int k, const float* c_in, Fields f, Coefficients co, Cpml& cp) {
  // The coefficients as locals: no store in the loops can alias them (otherwise the compiler
  // reloads them per cell and, with two output rows, gives up vectorising).
  float c[N];
  for (int m = 0; m < N; ++m) c[m] = c_in[m];
  const int nx = L.nx;
  const long s = L.stride;
  const std::size_t r = L.at(k, 0);
  float* __restrict vx = f.vx + r;
  float* __restrict vz = f.vz + r;
  const float* __restrict sxx = f.sxx + r;
  const float* __restrict szz = f.szz + r;
  const float* __restrict sxz = f.sxz + r;
  const float* __restrict bx = co.bx + r;
  const float* __restrict bz = co.bz + r;
  // One output row per loop: GCC vectorises these, not the fused loop with two stores.
  for (int i = 0; i < nx; ++i) vx[i] += bx[i] * (plus<N>(sxx, i, 1, c) + minus<N>(sxz, i, s, c));
  for (int i = 0; i < nx; ++i) vz[i] += bz[i] * (minus<N>(sxz, i, 1, c) + plus<N>(szz, i, s, c));
  const int nsx = cp.n_left + cp.n_right;
  if (nsx > 0) {
    float* __restrict p1 = cp.x_dsxx.data() + static_cast<std::size_t>(k) * nsx;
    float* __restrict p2 = cp.x_dsxz.data() + static_cast<std::size_t>(k) * nsx;
    for (int j = 0; j < nsx; ++j) {
      const int i = strip_column(cp, nx, j);
      p1[j] = cp.bx_half[j] * p1[j] + cp.ax_half[j] * plus<N>(sxx, i, 1, c);
      p2[j] = cp.bx_int[j] * p2[j] + cp.ax_int[j] * minus<N>(sxz, i, 1, c);
      vx[i] += bx[i] * p1[j];
      vz[i] += bz[i] * p2[j];
    }
  }
  const int sr = strip_row(cp, L.nz, k);
  if (sr >= 0) {
    float* __restrict p1 = cp.z_dsxz.data() + static_cast<std::size_t>(sr) * nx;
    float* __restrict p2 = cp.z_dszz.data() + static_cast<std::size_t>(sr) * nx;
    const float a1 = cp.az_int[sr], b1 = cp.bz_int[sr], a2 = cp.az_half[sr], b2 = cp.bz_half[sr];
    for (int i = 0; i < nx; ++i) {
      p1[i] = b1 * p1[i] + a1 * minus<N>(sxz, i, s, c);
      p2[i] = b2 * p2[i] + a2 * plus<N>(szz, i, s, c);
      vx[i] += bx[i] * p1[i];
      vz[i] += bz[i] * p2[i];
    }
  }
}

// Normal stresses of row k with vertical half order NZ (cz its coefficients; NZ = 0: the free
// surface's row, szz = 0 and sxx from the surface's c11).
template <int N, int NZ>
FOURD_KERNEL_CLONES void normal_row(const Layout& L, int k, const float* c_in, const float* cz_in, Fields f, Coefficients co, Cpml& cp) {
  float c[N], cz[NZ > 0 ? NZ : 1] = {};
  for (int m = 0; m < N; ++m) c[m] = c_in[m];
  for (int m = 0; m < NZ; ++m) cz[m] = cz_in[m];
  const int nx = L.nx;
  const long s = L.stride;
  const std::size_t r = L.at(k, 0);
  const float* __restrict vx = f.vx + r;
  const float* __restrict vz = f.vz + r;
  float* __restrict sxx = f.sxx + r;
  float* __restrict szz = f.szz + r;
  const float* __restrict c11 = co.c11 + r;
  const float* __restrict c13 = co.c13 + r;
  const float* __restrict c33 = co.c33 + r;
  if constexpr (NZ == 0) {
    for (int i = 0; i < nx; ++i) sxx[i] += c11[i] * minus<N>(vx, i, 1, c), szz[i] = 0.0f;
  } else {
    for (int i = 0; i < nx; ++i) sxx[i] += c11[i] * minus<N>(vx, i, 1, c) + c13[i] * minus<NZ>(vz, i, s, cz);
    for (int i = 0; i < nx; ++i) szz[i] += c13[i] * minus<N>(vx, i, 1, c) + c33[i] * minus<NZ>(vz, i, s, cz);
  }
  const int nsx = cp.n_left + cp.n_right;
  if (nsx > 0) {
    float* __restrict p = cp.x_dvx.data() + static_cast<std::size_t>(k) * nsx;
    for (int j = 0; j < nsx; ++j) {
      const int i = strip_column(cp, nx, j);
      p[j] = cp.bx_int[j] * p[j] + cp.ax_int[j] * minus<N>(vx, i, 1, c);
      sxx[i] += c11[i] * p[j];
      if constexpr (NZ > 0) szz[i] += c13[i] * p[j];
    }
  }
  const int sr = strip_row(cp, L.nz, k);
  if (NZ > 0 && sr >= 0) {
    float* __restrict p = cp.z_dvz.data() + static_cast<std::size_t>(sr) * nx;
    const float a = cp.az_int[sr], b = cp.bz_int[sr];
    for (int i = 0; i < nx; ++i) {
      p[i] = b * p[i] + a * minus<NZ>(vz, i, s, cz);
      sxx[i] += c13[i] * p[i];
      szz[i] += c33[i] * p[i];
    }
  }
}

// Shear stress of row k (at k + 1/2) with vertical half order NZ.
template <int N, int NZ>
FOURD_KERNEL_CLONES void shear_row(const Layout& L, int k, const float* c_in, const float* cz_in, Fields f, Coefficients co, Cpml& cp) {
  float c[N], cz[NZ];
  for (int m = 0; m < N; ++m) c[m] = c_in[m];
  for (int m = 0; m < NZ; ++m) cz[m] = cz_in[m];
  const int nx = L.nx;
  const long s = L.stride;
  const std::size_t r = L.at(k, 0);
  const float* __restrict vx = f.vx + r;
  const float* __restrict vz = f.vz + r;
  float* __restrict sxz = f.sxz + r;
  const float* __restrict mu = co.mxz + r;
  for (int i = 0; i < nx; ++i) sxz[i] += mu[i] * (plus<NZ>(vx, i, s, cz) + plus<N>(vz, i, 1, c));
  const int nsx = cp.n_left + cp.n_right;
  if (nsx > 0) {
    float* __restrict p = cp.x_dvz.data() + static_cast<std::size_t>(k) * nsx;
    for (int j = 0; j < nsx; ++j) {
      const int i = strip_column(cp, nx, j);
      p[j] = cp.bx_half[j] * p[j] + cp.ax_half[j] * plus<N>(vz, i, 1, c);
      sxz[i] += mu[i] * p[j];
    }
  }
  const int sr = strip_row(cp, L.nz, k);
  if (sr >= 0) {
    float* __restrict p = cp.z_dvx.data() + static_cast<std::size_t>(sr) * nx;
    const float a = cp.az_half[sr], b = cp.bz_half[sr];
    for (int i = 0; i < nx; ++i) {
      p[i] = b * p[i] + a * plus<NZ>(vx, i, s, cz);
      sxz[i] += mu[i] * p[i];
    }
  }
}

template <int N>
void velocity_rows(const Layout& L, const Stencil& st, Fields f, Coefficients co, Cpml& cp) {
#pragma omp parallel if (use_threads(L))
  {
    const FlushSubnormals flush;
#pragma omp for schedule(static)
    for (int k = 0; k < L.nz; ++k) velocity_row<N>(L, k, st.c, f, co, cp);
  }
}

template <int N>
void stress_row(const Layout& L, const Stencil& st, int k, Fields f, Coefficients co, Cpml& cp, bool free_surface) {
  // Vertical orders that fit below a free surface: the normal stresses of row k reach vz rows
  // down to k - NZ (NZ <= k), the shear stress of row k (at k + 1/2) vx rows down to
  // k + 1 - NZ (NZ <= k + 1).
  const int nz_normal = free_surface ? std::min(N, k) : N;
  const int nz_shear = free_surface ? std::min(N, k + 1) : N;
  const float* cn = nz_normal == N ? st.c : st.reduced[std::max(nz_normal, 1) - 1];
  const float* cs = nz_shear == N ? st.c : st.reduced[std::max(nz_shear, 1) - 1];
  switch (nz_normal) {
    case 0: normal_row<N, 0>(L, k, st.c, cn, f, co, cp); break;
    case 1: normal_row<N, 1>(L, k, st.c, cn, f, co, cp); break;
    case 2: normal_row<N, 2>(L, k, st.c, cn, f, co, cp); break;
    case 3: normal_row<N, 3>(L, k, st.c, cn, f, co, cp); break;
    default: normal_row<N, 4>(L, k, st.c, cn, f, co, cp); break;
  }
  switch (nz_shear) {
    case 1: shear_row<N, 1>(L, k, st.c, cs, f, co, cp); break;
    case 2: shear_row<N, 2>(L, k, st.c, cs, f, co, cp); break;
    case 3: shear_row<N, 3>(L, k, st.c, cs, f, co, cp); break;
    default: shear_row<N, 4>(L, k, st.c, cs, f, co, cp); break;
  }
}

template <int N>
void stress_rows(const Layout& L, const Stencil& st, Fields f, Coefficients co, Cpml& cp, bool free_surface) {
#pragma omp parallel if (use_threads(L))
  {
    const FlushSubnormals flush;
#pragma omp for schedule(static)
    for (int k = 0; k < L.nz; ++k) stress_row<N>(L, st, k, f, co, cp, free_surface);
  }
}

// The two-step sweep of half order N (elastic_kernel.h update_two_steps). With reach R = N:
// velocity row k reads stress rows k - R .. k + R and stress row k velocity rows k - R .. k + R.
// Per block [k0, k1): (A) the wavefront over the first step's velocities on every row and its
// stresses on [k0 + R, k1 - R - 1], the second step's velocities on [k0 + 2R, k1 - 2R - 1] and
// stresses on [k0 + 3R, k1 - 3R - 1]; (B) the first step's edge stresses (R rows at each edge),
// then the images; (C) the second step's edge velocities (2R rows at each edge) and its
// stresses on [k0 + R, k0 + 3R - 1] and [k1 - 3R, k1 - R - 1]; (D) its edge stresses.
template <int N>
void two_step_rows(const Layout& L, const Stencil& st, Fields f, Coefficients co, Cpml& cp, bool free_surface, const StepHooks& h) {
  constexpr int R = N, min_rows = 6 * R + 2;
  const int nz = L.nz;
#pragma omp parallel if (use_threads(L))
  {
    const FlushSubnormals flush;
    const auto [k0, k1] = kernel::thread_block(nz, min_rows);
    const bool mine = k1 > k0, banded = k1 - k0 >= min_rows;
    auto velocity = [&](int level, int k) {
      velocity_row<N>(L, k, st.c, f, co, cp);
      if (h.after_velocity) h.after_velocity(level, k);
    };
    auto stress = [&](int level, int k) {
      stress_row<N>(L, st, k, f, co, cp, free_surface);
      if (h.after_stress) h.after_stress(level, k);
    };
    auto rows = [&](int level, bool of_velocity, int lo, int hi) {  // rows [lo, hi] of the block
      for (int k = std::max(lo, k0); k <= std::min(hi, k1 - 1); ++k) of_velocity ? velocity(level, k) : stress(level, k);
    };
    auto rest = [&](int level, bool of_velocity, int lo, int hi) {  // the block's rows outside [lo, hi] (all if empty)
      if (lo > hi) return rows(level, of_velocity, k0, k1 - 1);
      rows(level, of_velocity, k0, lo - 1);
      rows(level, of_velocity, hi + 1, k1 - 1);
    };
    // The rows each step's updates do in the interior sweep (A); a thin block alone does only
    // the first step's velocities and stresses there, in two passes.
    const int s1_lo = k0 + R, s1_hi = k1 - R - 1;
    // Under a free surface the first step's images come from its stress rows 0-3 after (B):
    // the second step's stresses leave those rows to (C).
    const int s2_first = k0 == 0 && free_surface ? std::max(3 * R, 4) : k0 + 3 * R;
    const int v2_lo = banded ? k0 + 2 * R : k1, v2_hi = k1 - 2 * R - 1, s2_lo = banded ? s2_first : k1, s2_hi = k1 - 3 * R - 1;
    if (mine) {
      if (banded) {
        for (int j = k0; j < k1 + 3 * R; ++j) {
          if (j < k1) velocity(1, j);
          if (j - R >= s1_lo && j - R <= s1_hi) stress(1, j - R);
          if (j - 2 * R >= v2_lo && j - 2 * R <= v2_hi) velocity(2, j - 2 * R);
          if (j - 3 * R >= s2_lo && j - 3 * R <= s2_hi) stress(2, j - 3 * R);
        }
      } else {
        rows(1, true, k0, k1 - 1);
        rows(1, false, s1_lo, s1_hi);
      }
    }
#pragma omp barrier
    if (mine) {  // (B), then the first step's images (rows 0-3 are block 0's, all done now)
      rest(1, false, s1_lo, s1_hi);
      if (k0 == 0 && free_surface) image_stresses(L, f);
    }
#pragma omp barrier
    if (mine) {  // (C): the stresses of [s1_lo, s1_hi] that (A) left
      rest(2, true, v2_lo, v2_hi);
      if (banded) {
        rows(2, false, s1_lo, s2_lo - 1);
        rows(2, false, s2_hi + 1, s1_hi);
      } else {
        rows(2, false, s1_lo, s1_hi);
      }
    }
#pragma omp barrier
    if (mine) rest(2, false, s1_lo, s1_hi);  // (D)
  }
}

}  // namespace

void update_two_steps(const Layout& L, const Stencil& st, Fields f, Coefficients co, Cpml& cp, bool free_surface, const StepHooks& hooks) {
  switch (st.n) {
    case 1: two_step_rows<1>(L, st, f, co, cp, free_surface, hooks); break;
    case 2: two_step_rows<2>(L, st, f, co, cp, free_surface, hooks); break;
    case 3: two_step_rows<3>(L, st, f, co, cp, free_surface, hooks); break;
    default: two_step_rows<4>(L, st, f, co, cp, free_surface, hooks); break;
  }
}

void update_velocity(const Layout& L, const Stencil& st, Fields f, Coefficients co, Cpml& cp) {
  switch (st.n) {
    case 1: velocity_rows<1>(L, st, f, co, cp); break;
    case 2: velocity_rows<2>(L, st, f, co, cp); break;
    case 3: velocity_rows<3>(L, st, f, co, cp); break;
    default: velocity_rows<4>(L, st, f, co, cp); break;
  }
}

void update_stress(const Layout& L, const Stencil& st, Fields f, Coefficients co, Cpml& cp, bool free_surface) {
  switch (st.n) {
    case 1: stress_rows<1>(L, st, f, co, cp, free_surface); break;
    case 2: stress_rows<2>(L, st, f, co, cp, free_surface); break;
    case 3: stress_rows<3>(L, st, f, co, cp, free_surface); break;
    default: stress_rows<4>(L, st, f, co, cp, free_surface); break;
  }
}

namespace {

// Image-row weights: the value at u (in cells from the surface, u < 0 above it) of the cubic
// that is 0 at u = 0 and takes the values of the three rows at nodes[0..3), by Lagrange.
std::array<double, 3> image_weights(const double (&nodes)[3], double u) {
  std::array<double, 3> w{};
  for (int m = 0; m < 3; ++m) {
    double l = u / nodes[m];
    for (int j = 0; j < 3; ++j)
      if (j != m) l *= (u - nodes[j]) / (nodes[m] - nodes[j]);
    w[m] = l;
  }
  return w;
}

struct ImageWeights {
  std::array<std::array<double, 3>, Layout::halo> szz, sxz;  // image row k = 1 .. halo
  ImageWeights() {
    const double normal_rows[3] = {1, 2, 3}, shear_rows[3] = {0.5, 1.5, 2.5};  // z / dz of szz rows 1-3, sxz rows 0-2
    for (int k = 1; k <= Layout::halo; ++k) {
      szz[k - 1] = image_weights(normal_rows, -static_cast<double>(k));
      sxz[k - 1] = image_weights(shear_rows, -(k - 0.5));
    }
  }
};

}  // namespace

void image_stresses(const Layout& L, Fields f) {
  static const ImageWeights iw;
  float* szz0 = f.szz + L.at(0, 0);
  for (int i = -Layout::halo; i < L.nx + Layout::halo; ++i) szz0[i] = 0.0f;
  const float* __restrict n1 = f.szz + L.at(1, 0);
  const float* __restrict n2 = f.szz + L.at(2, 0);
  const float* __restrict n3 = f.szz + L.at(3, 0);
  const float* __restrict s0 = f.sxz + L.at(0, 0);
  const float* __restrict s1 = f.sxz + L.at(1, 0);
  const float* __restrict s2 = f.sxz + L.at(2, 0);
  for (int k = 1; k <= Layout::halo; ++k) {
    float* __restrict up = f.szz + L.at(-k, 0);
    float* __restrict sup = f.sxz + L.at(-k, 0);
    const float a0 = static_cast<float>(iw.szz[k - 1][0]), a1 = static_cast<float>(iw.szz[k - 1][1]), a2 = static_cast<float>(iw.szz[k - 1][2]);
    const float b0 = static_cast<float>(iw.sxz[k - 1][0]), b1 = static_cast<float>(iw.sxz[k - 1][1]), b2 = static_cast<float>(iw.sxz[k - 1][2]);
    for (int i = -Layout::halo; i < L.nx + Layout::halo; ++i) {
      up[i] = a0 * n1[i] + a1 * n2[i] + a2 * n3[i];
      sup[i] = b0 * s0[i] + b1 * s1[i] + b2 * s2[i];
    }
  }
}

void damp(const Layout& L, const Sponge& sp, float* a, float* b, float* c) {
  const long n = static_cast<long>(sp.at.size());
  const std::size_t* __restrict at = sp.at.data();
  const float* __restrict w = sp.factor.data();
#pragma omp parallel if (use_threads(L))
  {
    const FlushSubnormals flush;
#pragma omp for schedule(static)
    for (long j = 0; j < n; ++j) {
      a[at[j]] *= w[j], b[at[j]] *= w[j];
      if (c) c[at[j]] *= w[j];
    }
  }
}

}  // namespace fourd::seismic::elastic_kernel
