#include "geomech/packing.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"

namespace fourd::geomech::particles {

std::vector<Disk> hexagonal_packing(std::size_t n_columns, std::size_t n_rows, double r, double x0, double z0) {
  if (n_columns < 1 || n_rows < 1 || !(r > 0))
    throw InputError(fmt::format("hexagonal packing: {} x {} disks of radius {} m: need >= 1 x 1 and r > 0", n_columns,
                                 n_rows, r));
  std::vector<Disk> out;
  out.reserve(n_columns * n_rows);
  const double dz = r * std::sqrt(3.0);
  for (std::size_t j = 0; j < n_rows; ++j)
    for (std::size_t i = 0; i < n_columns; ++i)
      out.push_back({x0 + r + 2.0 * r * static_cast<double>(i) + (j % 2 ? r : 0.0), z0 + r + dz * static_cast<double>(j),
                     r, static_cast<int>(j), static_cast<int>(i), false});
  return out;
}

std::vector<Disk> square_centred_packing(std::size_t n_columns, std::size_t n_rows, double r, double x0, double z0) {
  if (n_columns < 2 || n_rows < 2 || !(r > 0))
    throw InputError(fmt::format("square packing: {} x {} disks of radius {} m: need >= 2 x 2 and r > 0", n_columns,
                                 n_rows, r));
  std::vector<Disk> out;
  const double rc = (std::sqrt(2.0) - 1.0) * r;
  for (std::size_t j = 0; j < n_rows; ++j) {
    for (std::size_t i = 0; i < n_columns; ++i)
      out.push_back({x0 + r + 2.0 * r * static_cast<double>(i), z0 + r + 2.0 * r * static_cast<double>(j), r,
                     static_cast<int>(j), static_cast<int>(i), false});
    if (j + 1 < n_rows)
      for (std::size_t i = 0; i + 1 < n_columns; ++i)
        out.push_back({x0 + 2.0 * r * static_cast<double>(i + 1), z0 + 2.0 * r * static_cast<double>(j + 1), rc,
                       static_cast<int>(j), static_cast<int>(i), true});
  }
  return out;
}

}  // namespace fourd::geomech::particles
