#pragma once
// Regular disk packings for the particle DEM (thesis ch. 2-3): the hexagonal packing of equal
// disks (Fig 3.6, porosity (3.19); the Table 2.1 model) and the square packing with a small disk
// in each square's centre (Fig 3.10b, porosity (3.27)). Positions in m, x right, z down; the
// packing fills [x0, x0 + width) x [z0, z0 + height) from its top-left corner, row by row (so
// disks are numbered in row-major order: neighbours in memory are neighbours in space).
#include <cstddef>
#include <vector>

namespace fourd::geomech::particles {

struct Disk {
  double x, z, r;
  int row, column;  // lattice indices (centre disks of the square packing: row, column of the square)
  bool centre = false;
};

// n_columns disks of radius r per row, n_rows rows; odd rows shifted by r to the right; rows
// r sqrt(3) apart. Every disk touches its six neighbours. n_columns, n_rows >= 1, r > 0.
std::vector<Disk> hexagonal_packing(std::size_t n_columns, std::size_t n_rows, double r, double x0 = 0,
                                    double z0 = 0);

// n_columns x n_rows disks of radius r on a square lattice of spacing 2 r, and a disk of radius
// (sqrt(2) - 1) r at the centre of each of the (n_columns - 1) (n_rows - 1) squares, touching
// its four corners. n_columns, n_rows >= 2, r > 0.
std::vector<Disk> square_centred_packing(std::size_t n_columns, std::size_t n_rows, double r, double x0 = 0,
                                         double z0 = 0);

}  // namespace fourd::geomech::particles
