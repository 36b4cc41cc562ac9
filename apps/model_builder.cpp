#include "apps/model_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "apps/geomech_inputs.h"
#include "geomech/polygon.h"

namespace fourd::apps {


bool polygon_vertical_extent(const std::vector<scene::Point>& poly, double x, double& top, double& bottom) {
  top = std::numeric_limits<double>::infinity();
  bottom = -top;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double xi = poly[i][0], zi = poly[i][1], xj = poly[j][0], zj = poly[j][1];
    if ((xi <= x && x <= xj) || (xj <= x && x <= xi)) {
      if (xi == xj) {
        top = std::min({top, zi, zj});
        bottom = std::max({bottom, zi, zj});
      } else {
        const double z = zi + (x - xi) * (zj - zi) / (xj - xi);
        top = std::min(top, z);
        bottom = std::max(bottom, z);
      }
    }
  }
  return bottom > top;
}

Grid2D reporting_grid(const scene::Scene& s) {
  Grid2D g;
  g.nx = std::max(2, static_cast<int>(std::lround(s.width / s.grid_dx)));
  g.nz = std::max(2, static_cast<int>(std::lround(s.depth / s.grid_dz)));
  g.dx = s.width / g.nx;
  g.dz = s.depth / g.nz;
  g.x0 = 0.5 * g.dx;
  g.z0 = 0.5 * g.dz;
  return g;
}

Grid2D seismic_grid(const scene::Scene& s) {
  Grid2D g;
  g.dx = g.dz = s.seismic_grid.dx;
  g.nx = std::max(2, static_cast<int>(std::lround(s.width / g.dx)));
  g.nz = std::max(2, static_cast<int>(std::lround(s.seismic_grid.depth / g.dz))) + s.water.cells;
  g.x0 = 0.5 * g.dx;
  g.z0 = 0.5 * g.dz - s.water.cells * g.dz;  // the water column's cells above the seabed z = 0
  return g;
}

MaterialMap map_materials(const scene::Scene& s, const Grid2D& grid) {
  MaterialMap m;
  m.grid = grid;
  m.water = &s.water_material;
  m.material.assign(grid.size(), nullptr);
  m.reservoir.assign(grid.size(), 0);
  // The geomech engine's inside test (the boundary counts as inside), so the reservoir cells
  // of the seismic grid and the reservoir nodes of the geomech state agree. Later
  // compartments override earlier ones, as in the engines.
  std::vector<geomech::Polygon> reservoir_polygons;
  std::vector<const scene::Material*> reservoir_materials;
  for (const auto& r : s.reservoirs) {
    reservoir_polygons.push_back(to_polygon(r.polygon));
    reservoir_materials.push_back(&s.materials.at(r.material));
  }
  std::vector<geomech::Polygon> unit_polygons;
  for (const auto& u : s.units) unit_polygons.push_back(to_polygon(u.polygon));
#pragma omp parallel for
  for (int i = 0; i < grid.nx; ++i) {
    const double x = grid.x(i);
    std::vector<double> bases;
    for (const auto& l : s.layers) bases.push_back(scene::horizon_depth(l.base, x));
    for (int k = 0; k < grid.nz; ++k) {
      const double z = grid.z(k);
      if (z < 0) {  // above the seabed: the sea
        m.material[grid.index(k, i)] = &s.water_material;
        continue;
      }
      std::size_t layer = 0;
      while (layer + 1 < s.layers.size() && z > bases[layer]) ++layer;
      const scene::Material* mat = &s.materials.at(s.layers[layer].material);
      for (std::size_t u = 0; u < s.units.size(); ++u)
        if (unit_polygons[u].contains(x, z)) mat = &s.materials.at(s.units[u].material);
      const std::size_t n = grid.index(k, i);
      for (std::size_t r = 0; r < reservoir_polygons.size(); ++r)
        if (reservoir_polygons[r].contains(x, z)) {
          mat = reservoir_materials[r];
          m.reservoir[n] = 1;
        }
      m.material[n] = mat;
    }
  }
  return m;
}

Field density_field(const MaterialMap& m) {
  Field f(m.grid, "kg/m^3");
  for (std::size_t n = 0; n < f.data.size(); ++n) f.data[n] = m.material[n]->rho;
  return f;
}

rockphys::BaseModel base_model(const MaterialMap& m) {
  rockphys::BaseModel b;
  b.grid = m.grid;
  b.vp = Field(m.grid, "m/s");
  b.vs = Field(m.grid, "m/s");
  b.rho = Field(m.grid, "kg/m^3");
  b.unit.assign(m.material.size(), 0);
  std::map<const scene::Material*, std::uint16_t> index;
  for (std::size_t n = 0; n < m.material.size(); ++n) {
    const scene::Material* mat = m.material[n];
    auto it = index.find(mat);
    if (it == index.end()) {
      it = index.emplace(mat, static_cast<std::uint16_t>(b.units.size())).first;
      b.units.push_back(rock_physics(*mat, mat == m.water));
    }
    b.unit[n] = it->second;
    b.vp.data[n] = mat->vp;
    b.vs.data[n] = mat->vs;
    b.rho.data[n] = mat->rho;
  }
  b.reservoir = m.reservoir;
  return b;
}

rockphys::UnitRockPhysics rock_physics(const scene::Material& mat, bool liquid) {
  using rockphys::FluidKind;
  using rockphys::StressModel;
  rockphys::UnitRockPhysics u;
  u.name = mat.name;
  u.stress = mat.stress_model == "hertz_mindlin" ? StressModel::hertz_mindlin
             : mat.stress_model == "macbeth"     ? StressModel::macbeth
             : mat.stress_model == "r_factor"    ? StressModel::r_factor
             : mat.stress_model == "none"        ? StressModel::none
             : mat.stress_model == "walton_anisotropic" ? StressModel::walton_anisotropic
             : mat.stress_model == "dem_contacts" ? StressModel::dem_contacts
                                                 : StressModel::automatic;
  u.r_factor = mat.r_factor;
  u.macbeth_E = mat.macbeth_E;
  u.macbeth_P = mat.macbeth_P;
  u.porosity = mat.porosity;
  u.K_min = mat.K_min;
  u.fluid.kind = mat.fluid == "brine" ? FluidKind::brine
                 : mat.fluid == "oil" ? FluidKind::oil
                 : mat.fluid == "gas" ? FluidKind::gas
                                      : FluidKind::none;
  u.fluid.temperature = mat.temperature;
  u.fluid.salinity = mat.salinity;
  u.fluid.oil_rho0 = mat.oil_rho0;
  u.fluid.gor = mat.gor;
  u.fluid.gas_gravity = mat.gas_gravity;
  u.fluid.sw = mat.fluid == "brine" ? 1.0 : mat.sw;
  u.fluid.mixing = mat.fluid_mixing == "brie" ? rockphys::FluidMixing::brie : rockphys::FluidMixing::wood;
  u.fluid.brie_exponent = mat.brie_exponent;
  u.crack = mat.crack_model == "budiansky_oconnell" ? rockphys::CrackModel::budiansky_oconnell
            : mat.crack_model == "hudson"           ? rockphys::CrackModel::hudson
            : mat.crack_model == "linear_slip"      ? rockphys::CrackModel::linear_slip
                                                    : rockphys::CrackModel::none;
  u.crack_aspect_ratio = mat.crack_aspect_ratio;
  u.crack_window = mat.crack_window;
  u.G_min = mat.G_min;
  u.coordination = mat.coordination;
  u.walton_rough = mat.walton_limit != "smooth";
  u.liquid = liquid;
  u.crack_normal_vertical = mat.crack_normal != "x1";
  u.crack_normal_from_engine = mat.crack_normal == "cracks";
  return u;
}

}  // namespace fourd::apps
