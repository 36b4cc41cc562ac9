#pragma once
// The elastic FD solver's validation cases (seismic/elastic_validation.cpp), part of
// seismic::validation_cases():
//   elastic.point_force  a point force against the analytic 2D Green's tensor (seismic/green.h)
//   elastic.garvin       an explosion under a free surface against Garvin's solution (half_space.h)
//   elastic.cpml         the CPML's reflection, 0-60 deg, against a grid 1 km larger
//   elastic.attenuation  a point force in a Qp 40, Qs 25 medium against the viscoelastic Green's tensor
//   elastic.dispersion   derivative error per points per wavelength; the spatial order measured
#include <vector>

#include "core/validation.h"

namespace fourd::seismic {

std::vector<validation::Case> elastic_validation_cases();

}  // namespace fourd::seismic
