#pragma once
// Random disk packings in a periodic cell by radius expansion (the PFC2D method, Itasca; thesis
// §3.4: the "Pbrick", a periodic cell replicated to build the model; Figs 3.11-3.12).
//
// Method: n disk centres uniform at random in the cell (seeded Mersenne twister, the same on
// every machine), radii uniform in [1, radius_ratio] times a scale giving a solid fraction of
// 0.7 (a dilute start: the overlaps of random placement are pushed apart by the contact law);
// then the radii grow by a common factor under a servo (every 100 cycles: 0.2 % while no contact
// carries force, then at most 0.01 % toward the target, shrinking above it), the cell relaxing by
// the DEM itself between (local damping 0.7, density scaling, friction `friction`), until the
// cell's mean stress (measure_cell_stress) is within 30 % of `stress` with the unbalanced-force
// ratio below 1e-4 (the stress only has to be small against kn). The friction during packing sets the
// coordination: frictionless packings jam near the isostatic z = 4 (minus rattlers), frictional
// ones looser and lower (thesis Table 3.6: z = 3.4).
// Units m, Pa; stiffnesses N/m as particles.h. The result's porosity and coordination (3.39)
// are measured, not imposed; rattlers are disks with no contact.
#include <cstdint>
#include <vector>

#include "geomech/packing.h"
#include "geomech/particles.h"

namespace fourd::geomech::particles {

struct RandomPackingSpec {
  double width = 0, height = 0;  // periodic cell, m (> 0)
  long n_disks = 0;              // >= 2
  double radius_ratio = 1.5;     // largest / smallest radius, >= 1 (uniform distribution)
  double kn = 1e9, ks = 0.5e9;   // contact stiffnesses while packing, N/m (kn > 0, ks >= 0)
  double friction = 0.5;         // while packing, >= 0
  double stress = 0;             // target mean stress, Pa (> 0); 0: 1e-4 kn (overlaps ~1e-4 of a radius)
  std::uint64_t seed = 1;
  long max_cycles = 2000000;     // safety limit on the DEM cycles
};

struct RandomPacking {
  std::vector<Disk> disks;  // centres wrapped into [0, width) x [0, height)
  double width = 0, height = 0;
  double porosity = 0, coordination = 0;  // 1 - sum pi R^2 / A; 2 N_c / N_p (touching pairs)
  double mean_radius = 0;
  double stress = 0;       // the reached mean stress, Pa
  long rattlers = 0;       // disks without contact
  long cycles = 0;         // DEM cycles used
};

// Throws InputError for a bad spec, NumericalError if the target is not reached in max_cycles.
RandomPacking random_packing(const RandomPackingSpec& spec);

// The cell replicated n_x times along x and n_z times along z (thesis §3.4.1: "all the Pbricks
// are identical replicas"), origin at (x0, z0). n_x, n_z >= 1.
std::vector<Disk> replicate(const RandomPacking& cell, long n_x, long n_z, double x0 = 0, double z0 = 0);

// A model of these disks, all of `material`, joined by unbreakable contact bonds at every pair
// whose gap is at most `tolerance` (m; 0: touching or overlapping), periodic as given; dt = 1
// until the caller sets it, undamped, at rest. The elastic assemblies of the thesis's ch. 3
// tests.
Model bonded_packing(const std::vector<Disk>& disks, const DiskMaterial& material, const Periodic& periodic = {},
                     double tolerance = 1e-9);

}  // namespace fourd::geomech::particles
