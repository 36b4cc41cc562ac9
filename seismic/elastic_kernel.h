#pragma once
// Stencils of the 2D elastic velocity-stress staggered scheme (seismic/elastic_fd.h has the
// equations). Arrays and pointers only: no allocation policy, no I/O, no logs. The solver owns
// every array.
//
// Layout: computational grid of nx x nz cells (model plus absorbing layers), each field stored
// row-major with a halo of 4 cells on every side (the reach of the 8th-order stencil), rows
// padded to 64 bytes. Index (k, i), k in [-4, nz + 4), i in [-4, nx + 4).
// sxx, szz at the cell centre (i, k); vx at (i + 1/2, k); vz at (i, k + 1/2); sxz at
// (i + 1/2, k + 1/2). Coefficients fold dt / dx in:
//   bx = dt b / dx on the vx nodes, bz on the vz nodes (b = buoyancy),
//   c11, c13, c33 = dt C_ij / dx at the centres (isotropic: c11 = c33 = lambda + 2 mu,
//   c13 = lambda; on a free surface's row c11 holds dt (C11 - C13^2 / C33) / dx, from szz = 0),
//   mxz = dt C55 / dx on the sxz nodes (isotropic: mu).
#include <cstddef>
#include <functional>
#include <vector>

namespace fourd::seismic::elastic_kernel {

constexpr int max_half_order = 4;

struct Layout {
  static constexpr int halo = 4;
  int nx = 0, nz = 0;
  int stride = 0;
  Layout() = default;
  Layout(int nx_, int nz_) : nx(nx_), nz(nz_), stride(((nx_ + 2 * halo + 15) / 16) * 16) {}
  std::size_t size() const { return static_cast<std::size_t>(nz + 2 * halo) * stride; }
  std::size_t at(int k, int i) const {
    return static_cast<std::size_t>(k + halo) * stride + static_cast<std::size_t>(i + halo);
  }
};

struct Fields {
  float *vx = nullptr, *vz = nullptr, *sxx = nullptr, *szz = nullptr, *sxz = nullptr;
};
struct Coefficients {
  const float *bx = nullptr, *bz = nullptr, *c11 = nullptr, *c13 = nullptr, *c33 = nullptr, *mxz = nullptr;
};

// The derivative coefficients: c[0..n) of the scheme's order, and for a free surface the
// Taylor coefficients of every lower order (reduced[m - 1][0..m) for half order m).
struct Stencil {
  int n = 2;
  float c[max_half_order] = {};
  float reduced[max_half_order][max_half_order] = {};
};

// CPML memory variables and coefficients (acoustic_kernel.h's strip layout): x strips are
// columns [0, n_left) and [nx - n_right, nx) of all rows, z strips rows [0, n_top) and
// [nz - n_bottom, nz) of all columns. Coefficients at the integer and half nodes of each strip.
struct Cpml {
  int n_left = 0, n_right = 0, n_top = 0, n_bottom = 0;
  std::vector<float> ax_int, bx_int, ax_half, bx_half;
  std::vector<float> az_int, bz_int, az_half, bz_half;
  // x strips (nz rows x (n_left + n_right)): d/dx of sxx (half), sxz (int), vx (int), vz (half)
  std::vector<float> x_dsxx, x_dsxz, x_dvx, x_dvz;
  // z strips ((n_top + n_bottom) rows x nx): d/dz of sxz (int), szz (half), vz (int), vx (half)
  std::vector<float> z_dsxz, z_dszz, z_dvz, z_dvx;
};

// A sponge in the CPML's cells of slow shear (elastic_fd.h ElasticOptions::cpml_sponge): the
// fields at each listed index (ascending) multiplied by its factor exp(-gamma dt) < 1.
struct Sponge {
  std::vector<std::size_t> at;
  std::vector<float> factor;
};

bool use_threads(const Layout& layout);

// v(t + dt/2) from the stresses at t (with a free surface, their images above it), rows [0, nz).
void update_velocity(const Layout& layout, const Stencil& st, Fields f, Coefficients c, Cpml& cpml);
// Stresses at t + dt from v(t + dt/2), rows [0, nz); with a free surface row 0 is the surface
// (szz = 0, sxx from its c11) and the rows near it take reduced vertical orders.
void update_stress(const Layout& layout, const Stencil& st, Fields f, Coefficients c, Cpml& cpml, bool free_surface);
// The stress images above a free surface (after each stress update): szz(0) = 0, and each image
// row (szz rows -1 .. -4 at z = -k dz, sxz rows -1 .. -4 at -(k - 1/2) dz) is the cubic that
// vanishes at z = 0 (the traction-free surface) through the three rows below (szz rows 1-3,
// sxz rows 0-2), extrapolated. The antisymmetric images of Levander (1988), szz(-k) = -szz(k),
// sxz(-1 - k) = -sxz(k), assume the stresses' even z-derivatives vanish at the surface, which
// they do not in general: the surface row's
// d sxz / dz was then first-order accurate, and Garvin's surface vx 0.49-0.85 % off at
// dx 5 m (0.05-0.16 % with the cubic; docs/seismic.md).
void image_stresses(const Layout& layout, Fields f);
// Two steps in one sweep (temporal blocking; acoustic_kernel.h update_fused_two's scheme with
// the reach R = st.n rows of these stencils): per thread block the first step's velocity row j
// and stress row j - R, the second step's velocity row j - 2R and stress row j - 3R, then three
// barriers finish the blocks' edge bands in dependency order. Equal, bit for bit, to
//   for level 1, 2: update_velocity; after_velocity(level, k) for every row k;
//                   update_stress; after_stress(level, k) for every row k;
//                   level 1 with a free surface: image_stresses
// (the second step's images are the caller's, after it), each hook called once per row and
// level by the thread that updated the row, after its update and before any later update
// reads it (so calls for different rows run concurrently; a hook touches its own row only).
// Empty hooks are skipped.
struct StepHooks {
  std::function<void(int level, int k)> after_velocity, after_stress;
};
void update_two_steps(const Layout& layout, const Stencil& st, Fields f, Coefficients c, Cpml& cpml, bool free_surface,
                      const StepHooks& hooks);

// Multiplies a, b (and c, if not null) at the sponge's indices by its factors.
void damp(const Layout& layout, const Sponge& sponge, float* a, float* b, float* c);

}  // namespace fourd::seismic::elastic_kernel
