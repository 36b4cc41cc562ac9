#pragma once
// The particle DEM's velocity update (thesis §3.6): contacts of geomech's particle model by
// control volume, Hertz-Mindlin stiffnesses per contact force and (3.14) from rockphys, and its
// validation case (fourd validate particles.hertz_mindlin_3_49). apps joins the two modules.
#include <vector>

#include "core/validation.h"
#include "geomech/state.h"
#include "geomech/particles_measure.h"
#include "rockphys/dem_micromacro.h"

namespace fourd::apps {

// rockphys::dem_hertz_mindlin_velocities for each control volume (bulk density mass / area);
// a volume with no disk gives zeros. thickness as rockphys's (0: the sphere-equivalent slice).
std::vector<rockphys::DemVelocities> particle_velocities(const geomech::particles::ControlVolumes& volumes,
                                                         double grain_shear_modulus, double grain_poisson,
                                                         double thickness = 0);

// The dem_contacts stress model's input (thesis §3.6): per step and reporting node, the frame
// stiffness (3.14) of the particle engine's contacts (st.particles) in a square window about the
// node (side 2 max(3 R, dx, dz), the section's part of it), with Hertz-Mindlin stiffnesses per
// contact normal force (3.49)-(3.52), into st.steps[k].dem_c11 .. dem_c55 (Voigt xx, xz, zz,
// shear, Pa). A contact counts where the middle of its two disks' step-0 centres lies (material
// coordinates, as rockphys samples) and when both disks are in the node's region (reservoir or
// not); its normal and length are the deformed ones. Grain shear modulus and Poisson's ratio per
// disk material (index as the engine's: the scene's materials), taken from disk i's; a material
// whose shear modulus is 0 contributes no contact. The window's area is its part of the section;
// near the section's sides (the edge disks have fewer contacts) and a region's outline (the other
// region's contacts left out) C is below the interior's: rockphys uses only C(step) / C(step 0)
// of the same window. Throws InputError when st has no particles.
struct GrainElasticity {
  double shear_modulus = 0, poisson = 0;
};
void fill_dem_contact_stiffness(geomech::GeomechState& st, const std::vector<GrainElasticity>& grains);

validation::Result particles_hertz_mindlin_3_49();

}  // namespace fourd::apps
