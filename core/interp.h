#pragma once
// Bilinear interpolation on a Grid2D node field, clamped at the edges.
// With a mask, only nodes whose mask equals `want` contribute (weights renormalised), so a
// field that jumps across a boundary (stress at a reservoir edge) is not smeared across it;
// when no neighbour qualifies the nearest qualifying node on the 6x6 stencil around the cell is used, and
// the plain interpolation otherwise.
#include <cstdint>
#include <vector>

#include "core/grid.h"

namespace fourd {

double interpolate(const Field& f, double x, double z);
// The four nodes (row-major indices into g) and bilinear weights interpolate() uses at (x, z).
struct Stencil {
  std::size_t node[4];
  double weight[4];
};
Stencil bilinear_stencil(const Grid2D& g, double x, double z);
double interpolate_masked(const Field& f, const std::vector<std::uint8_t>& mask,
                          std::uint8_t want, double x, double z);

}  // namespace fourd
