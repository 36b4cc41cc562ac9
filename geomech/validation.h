#pragma once
// The geomech module's validation cases (core/validation.h), run by `fourd validate` and by
// the tests; figures and commands quoted in docs/validation.md.
//   regime.thesis_ch5        thesis §5.2-5.3: the analytic failure regimes against its numbers
//   mdem.explicit_vs_fem     thesis §4.3: explicit DEM cycle against the FEM on the same mesh
//   mdem.geertsma_far_field  FEM and explicit against Geertsma with its displacement on the
//                            sides and the bottom; convergence order with mesh size
//   mdem.box_size            the ordinary boundaries' (roller sides, fixed bottom) deficit
//                            against the half-plane, as the box grows
//   mdem.uniaxial            a laterally confined layer compacts by c_m alpha dP h
//   mdem.layered             soft overburden over a stiff reservoir: FEM and explicit agree;
//                            the difference from the homogeneous answer
#include <vector>

#include "core/validation.h"
#include "geomech/engine.h"
#include "geomech/particles.h"
#include "geomech/random_packing.h"

namespace fourd::geomech {

std::vector<validation::Case> validation_cases();

// The particle DEM's cases (geomech/particles_validation.cpp).
// Thesis §1.2.3, Fig 1.4: disks A and B of radius 1 m touching on the x axis, B held,
// kn = 1e9 N/m, ks = 0, F_x = 1e6 N/m on A toward B (u_x = F / kn = 1e-3 m at rest), local
// damping alpha, density 1000 kg/m^3 (not given: it sets only the time scale), dt = dt_fraction
// of the critical step. A is disk 0.
particles::Model fig_1_4_particles(double alpha, double dt_fraction);
validation::Result particles_damping_fig_1_4();
validation::Result particles_biaxial_hexagonal();
validation::Result particles_biaxial_square();
validation::Result particles_waves_hexagonal();
validation::Result particles_waves_square();
// The Table 3.6 periodic cell (Pbrick) of n_disks random disks (geomech/random_packing.h).
particles::RandomPacking table_3_6_cell(long n_disks, std::uint64_t seed);
validation::Result particles_isotropy_fig_3_12();
validation::Result particles_waves_random();
validation::Result particles_cosserat_3_69();
validation::Result particles_loose_packing_3_47();
validation::Result flow_bar_4_33();
validation::Result flow_line_source();
// The thesis's Table 2.1 particle model (§2.4.1): 31,250 disks of radius 20 m in a hexagonal
// packing (250 x 125 rows, 10 km x 4.3 km), kn = 24 GN/m, ks = 12 GN/m, friction 0.5, density
// 2650 kg/m^3 (not in Table 2.1), rigid walls on the sides and the floor, gravity, local damping
// 0.7, dt half the critical step with the physical masses; with parallel_bonds, bonds of 5 MPa
// tensile and shear strength with the contact's modulus (kn_b = kn / (4 R): Potyondy & Cundall
// 2004's E_c = E_b) at every contact. Used by fourd_bench dem and particles.gravity_table_2_1.
particles::Model table_2_1_particles(bool parallel_bonds);
validation::Result particles_gravity_table_2_1();

// The thesis §4.3 setting (Fig 4.8) the cases use: a 2000 m x 200 m reservoir at 2500 m,
// E = 10 GPa, nu = 0.25, depleted by 2 MPa, in a 12 km x 5 km section; 500 m / 50 m elements,
// growth 1.3; a 49 x 20 reporting grid (the middle column at x = 6 km).
GeomechInputs section_4_3_inputs();

// The thesis §5.2.1 setting with failure (fourd validate mdem.injection_fractures): an
// elliptical reservoir 2000 m x 200 m at 1500 m in an 8 km x 3 km section, E 10 GPa, nu 0.3,
// sigma'_v 12 and sigma'_h 4.5 MPa at its centre (sigma'_h +3 kPa/m with depth), T = 0 in the
// reservoir; one schedule step per dp (Pa, cumulative), cluster sizes in and away from it (m).
GeomechInputs section_5_2_1_inputs(const std::vector<double>& dp, double h_reservoir, double h_background);

}  // namespace fourd::geomech
