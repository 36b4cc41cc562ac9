#pragma once
// Scene geometry to gridded properties: which material fills each cell centre (the sea above
// z = 0; below it layers, then polygon units, then the reservoir, later ones overriding),
// baseline Vp, Vs, rho, R.
#include <cstdint>
#include <string>
#include <vector>

#include "apps/scene.h"
#include "core/grid.h"
#include "rockphys/velocity_builder.h"

namespace fourd::apps {

struct MaterialMap {
  Grid2D grid;
  std::vector<const scene::Material*> material;  // per cell
  std::vector<std::uint8_t> reservoir;            // 1 inside the reservoir polygon
  const scene::Material* water = nullptr;         // the sea's material (cells above z = 0)
};

Grid2D reporting_grid(const scene::Scene& s);
// The seismic grid: square cells of seismic_grid.dx from the seabed z = 0 down to
// seismic_grid.depth, with water.cells more above it (z < 0) for the water column.
Grid2D seismic_grid(const scene::Scene& s);
MaterialMap map_materials(const scene::Scene& s, const Grid2D& grid);
Field density_field(const MaterialMap& m);
rockphys::BaseModel base_model(const MaterialMap& m);
// The rockphys description of a scene material; liquid for the sea above the seabed only (a
// scene material with vs = 0 is still a rock unit with its own stress model).
rockphys::UnitRockPhysics rock_physics(const scene::Material& mat, bool liquid = false);
// Top and bottom of the polygon along the vertical line at x (false when it misses).
bool polygon_vertical_extent(const std::vector<scene::Point>& poly, double x, double& top, double& bottom);

}  // namespace fourd::apps
