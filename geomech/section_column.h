#pragma once
// Point queries on a section's geometry (geomech/mesh.h SectionGeometry): which material and
// reservoir compartment hold a point (the override rule: layers, then units in order, then
// reservoirs in order), and the overburden stress at a point, integrated exactly through the
// piecewise-constant densities above it. Units: m, kg/m^3, m/s^2, Pa (compression positive).
#include <vector>

#include "geomech/mesh.h"

namespace fourd::geomech {

struct PointClass {
  int material = 0;
  int compartment = -1;  // reservoir index, -1 outside every reservoir
};

// O(horizons + polygon vertices). Points on an outline count as inside (Polygon::contains).
PointClass classify(const SectionGeometry& g, double x, double z);

// Depth of a horizon at x: piecewise linear, constant beyond its end points.
double horizon_depth_at(const std::vector<Point2>& horizon, double x);

// sigma_v(x, z) = gravity * integral_0^z rho(x, z') dz': the column at x is cut at every
// horizon and outline crossing above z, and each interval takes the density of the material
// at its midpoint (exact for the piecewise-constant density of the geometry).
// rho_of_material[m] for material index m.
double overburden_stress(const SectionGeometry& g, const std::vector<double>& rho_of_material,
                         double gravity, double x, double z);

// Top and bottom depth of the polygon along the vertical line at x (false when it misses).
bool vertical_extent(const Polygon& p, double x, double& top, double& bottom);

}  // namespace fourd::geomech
