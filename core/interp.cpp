#include "core/interp.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fourd {
namespace {

struct Cell {
  int i0, k0;
  double fx, fz;
};

Cell locate(const Grid2D& g, double x, double z) {
  double u = (x - g.x0) / g.dx;
  double w = (z - g.z0) / g.dz;
  u = std::clamp(u, 0.0, static_cast<double>(g.nx - 1));
  w = std::clamp(w, 0.0, static_cast<double>(g.nz - 1));
  Cell c;
  c.i0 = std::min(static_cast<int>(u), std::max(g.nx - 2, 0));
  c.k0 = std::min(static_cast<int>(w), std::max(g.nz - 2, 0));
  c.fx = g.nx > 1 ? u - c.i0 : 0.0;
  c.fz = g.nz > 1 ? w - c.k0 : 0.0;
  return c;
}

}  // namespace

Stencil bilinear_stencil(const Grid2D& g, double x, double z) {
  const Cell c = locate(g, x, z);
  const int i1 = std::min(c.i0 + 1, g.nx - 1), k1 = std::min(c.k0 + 1, g.nz - 1);
  return {{g.index(c.k0, c.i0), g.index(c.k0, i1), g.index(k1, c.i0), g.index(k1, i1)},
          {(1 - c.fz) * (1 - c.fx), (1 - c.fz) * c.fx, c.fz * (1 - c.fx), c.fz * c.fx}};
}

double interpolate(const Field& f, double x, double z) {
  const Grid2D& g = f.grid;
  const Cell c = locate(g, x, z);
  const int i1 = std::min(c.i0 + 1, g.nx - 1), k1 = std::min(c.k0 + 1, g.nz - 1);
  return (1 - c.fz) * ((1 - c.fx) * f(c.k0, c.i0) + c.fx * f(c.k0, i1)) +
         c.fz * ((1 - c.fx) * f(k1, c.i0) + c.fx * f(k1, i1));
}

double interpolate_masked(const Field& f, const std::vector<std::uint8_t>& mask,
                          std::uint8_t want, double x, double z) {
  const Grid2D& g = f.grid;
  const Cell c = locate(g, x, z);
  const int i1 = std::min(c.i0 + 1, g.nx - 1), k1 = std::min(c.k0 + 1, g.nz - 1);
  const int ks[2] = {c.k0, k1}, is[2] = {c.i0, i1};
  const double wk[2] = {1 - c.fz, c.fz}, wi[2] = {1 - c.fx, c.fx};
  double sum = 0, wsum = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      if (mask[g.index(ks[a], is[b])] != want) continue;
      const double w = wk[a] * wi[b] + 1e-12;
      sum += w * f(ks[a], is[b]);
      wsum += w;
    }
  if (wsum > 0) return sum / wsum;
  double best = std::numeric_limits<double>::max(), value = 0;
  bool found = false;
  for (int k = c.k0 - 2; k <= c.k0 + 3; ++k)
    for (int i = c.i0 - 2; i <= c.i0 + 3; ++i) {
      if (k < 0 || i < 0 || k >= g.nz || i >= g.nx || mask[g.index(k, i)] != want) continue;
      const double d = std::hypot(g.x(i) - x, g.z(k) - z);
      if (d < best) { best = d; value = f(k, i); found = true; }
    }
  return found ? value : interpolate(f, x, z);
}

}  // namespace fourd
