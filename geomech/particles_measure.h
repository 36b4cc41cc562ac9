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
#include <array>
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

// Average stress of a periodic cell (both periods set, Model::set_periodic): thesis (3.10)-(3.11)
// over the whole cell, sigma = (1 / A) sum_c sym(F_c (x) l_c) (compression positive, Pa), F_c
// the force of contact c on its disk j (springs, bonds, dampers), l_c the branch vector from i
// to j's image, A = width x height; porosity 1 - sum pi R^2 / A (the disks tile the cell once);
// coordination z = 2 N_c / N_p over the touching or bonded pairs (all disks counted, rattlers
// too, as (3.39)). Throws InputError when the model is not periodic in both directions.
CircleStress measure_cell_stress(const Model& m);

// Thesis (3.14) for the contacts of a periodic cell (touching or bonded pairs, each once, branch
// to the nearest image, the contact's kn and ks): the affine stiffness of the cell, Pa, in
// rockphys's Voigt form (voigt[0][0] = C11, [1][1] = C22, [0][2] = C16 ...). Same precondition.
std::array<std::array<double, 3>, 3> cell_affine_stiffness(const Model& m);

// The relaxed (static) stiffness of a periodic cell: for each of the strains xx, zz and the
// simple shear xz (engineering gamma = 2 e_xz, by shearing the cell, Lees-Edwards), a copy of
// the model is strained affinely by `strain` (Model::strain_affinely), relaxed with density scaling
// and local damping 0.7 until the unbalanced-force ratio is below `tolerance`, and the change of
// measure_cell_stress over the strain is one column of C (Voigt, Pa; sigma compression positive
// against a compressive strain: C is the usual positive stiffness). The disks are free to move
// non-affinely, so for contact springs (unbonded or contact-bonded) C is at most the affine
// (3.14) one in the energy sense (cell_affine_stiffness counts no parallel bond). The model should be
// bonded (or prestressed) and settled. Throws NumericalError if a relaxation does not reach the
// tolerance in max_cycles.
struct RelaxedStiffness {
  std::array<std::array<double, 3>, 3> c{};
  long cycles = 0;
  double unbalanced = 0;  // the largest final ratio of the three
};
RelaxedStiffness cell_relaxed_stiffness(const Model& m, double strain = 1e-4, double tolerance = 1e-7,
                                        long max_cycles = 2000000);

// Settles a model statically: density scaling (dt = 1), local damping 0.7, cycles of 500 until
// the unbalanced-force ratio is below tolerance (> 0); returns the cycles. Leaves the scaled
// masses and the damping set (physical_masses() and set_options() restore them). Throws
// NumericalError if max_cycles pass first.
long settle_statically(Model& m, double tolerance, long max_cycles = 2000000);

// Contacts by control volume (thesis §3.6: the model divided into control volumes, e.g. the
// reporting grid's cells or Pbricks): a grid of n_x by n_z rectangles from (x0, z0), sides dx,
// dz (m); a contact belongs to the rectangle holding its contact point (wrapped into the cell
// along a periodic axis); contacts outside the grid are left out. Each carries its unit branch
// (i to j), branch length d (m), normal force (contact spring plus parallel bond, N/m,
// compression positive), the two radii (m) and whether its pair's bond broke (a crack). Per
// rectangle also the mass of the disks whose centres lie in it (kg/m; the bulk density is
// mass / (dx dz)). Only touching or bonded pairs count.
struct VolumeContact {
  double nx, nz, d;
  double normal_force;
  double r1, r2;
  bool cracked;
};
struct ControlVolumes {
  double x0 = 0, z0 = 0, dx = 0, dz = 0;
  long n_x = 0, n_z = 0;
  std::vector<std::vector<VolumeContact>> contacts;  // per rectangle, row-major (z outer)
  std::vector<double> mass;                          // kg/m per rectangle
};
// Throws InputError for n_x, n_z < 1 or dx, dz <= 0.
ControlVolumes control_volume_contacts(const Model& m, double x0, double z0, double dx, double dz, long n_x, long n_z);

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
