#pragma once
// The particle DEM's velocity update (thesis §3.6): contacts of geomech's particle model by
// control volume, Hertz-Mindlin stiffnesses per contact force and (3.14) from rockphys, and its
// validation case (fourd validate particles.hertz_mindlin_3_49). apps joins the two modules.
#include <vector>

#include "core/validation.h"
#include "geomech/particles_measure.h"
#include "rockphys/dem_micromacro.h"

namespace fourd::apps {

// rockphys::dem_hertz_mindlin_velocities for each control volume (bulk density mass / area);
// a volume with no disk gives zeros. thickness as rockphys's (0: the sphere-equivalent slice).
std::vector<rockphys::DemVelocities> particle_velocities(const geomech::particles::ControlVolumes& volumes,
                                                         double grain_shear_modulus, double grain_poisson,
                                                         double thickness = 0);

validation::Result particles_hertz_mindlin_3_49();

}  // namespace fourd::apps
