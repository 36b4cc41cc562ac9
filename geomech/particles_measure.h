#pragma once
// Measurements on a particle model (geomech/particles.h): stress in a measurement circle from
// the contact forces (thesis (3.10)-(3.11), in PFC2D's measurement-circle form), the best-fit
// strain of the disks in a circle, porosity and coordination number.
//
// Stress (compression positive, Pa): sigma = -(1 - n) / (sum_p A_p) sum_p sum_c r_pc (x) F_pc
// over the disks p whose centres lie in the circle, their contacts c (springs, bonds and
// dampers), r_pc from p's centre to the contact point and F_pc the force on p (PFC2D manual,
// "measurement circles"; the sum over disks counts each inner contact twice with half the
// branch each, which is (3.11)). A_p = pi R_p^2; n is the circle's porosity, so (1 - n) / sum A_p
// is the circle's area per disk. Wall contacts count as contacts at the wall's contact point.
// For the hexagonal packing this is (3.11) with V = 2 sqrt(3) R^2 per disk when the circle's
// porosity is the lattice's; a circle cuts the lattice unevenly, by up to ~1 % at 300 disks.
// Porosity: 1 - (area of the disks inside the circle, partial disks by their lens) / (pi rho^2).
// Coordination number: contacts (touching or bonded, walls' included) per disk, over the disks
// in the circle.
// Strain (extension positive, CONVENTIONS.md): the least-squares displacement gradient G of
// u = u0 + G (x - x_mean) over the disks in the circle, from their displacements since the
// reference positions; strain = (G + G^T) / 2, rotation (G_zx - G_xz) / 2 (rad, positive
// turning x toward z). Small strain; at least 3 disks not on a line.
#include <vector>

#include "geomech/particles.h"

namespace fourd::geomech::particles {

struct Circle {
  double x, z, radius;  // m
};

struct CircleStress {
  double sxx = 0, szz = 0, sxz = 0;  // Pa, compression positive
  double porosity = 0;
  double coordination = 0;
  long n_disks = 0;
};

// Throws InputError for a radius <= 0 or a circle with no disk centre inside.
CircleStress measure_stress(const Model& m, const Circle& c);

struct CircleStrain {
  double exx = 0, ezz = 0, exz = 0;  // extension positive
  double rotation = 0;               // rad
  long n_disks = 0;
};

// x_ref, z_ref: the disks' reference positions (as many as m.n_disks()). Throws InputError for
// a size mismatch or fewer than 3 disks (or disks on a line) in the circle.
CircleStrain measure_strain(const Model& m, const std::vector<double>& x_ref, const std::vector<double>& z_ref,
                            const Circle& c);

// Area of a disk of radius r at distance d from the centre of a circle of radius rho that lies
// inside the circle, m^2.
double disk_circle_overlap(double r, double d, double rho);

}  // namespace fourd::geomech::particles
