#include "geomech/engine.h"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "core/error.h"
#include "geomech/geertsma.h"
#include "geomech/geertsma_driver.h"
#include "geomech/section_column.h"

namespace fourd::geomech {

namespace {

struct Engine {
  EngineFn run;
  std::function<void(const GeomechInputs&)> check;
};

const std::map<std::string, Engine>& registry() {
  static const std::map<std::string, Engine> engines{
      {"geertsma", {run_geertsma_engine, check_geertsma_inputs}},
      {"mdem", {run_mdem_engine, check_mdem_inputs}},
  };
  return engines;
}

const Engine& find_engine(const std::string& name) {
  auto it = registry().find(name);
  if (it == registry().end()) {
    std::string known;
    for (const auto& n : engine_names()) known += (known.empty() ? "" : "|") + n;
    throw InputError(fmt::format("geomech engine \"{}\": unknown (known: {})", name, known));
  }
  return it->second;
}

}  // namespace

std::vector<std::string> engine_names() {
  std::vector<std::string> names;
  for (const auto& [name, fn] : registry()) names.push_back(name);
  return names;
}

GeomechState run_engine(const std::string& name, const GeomechInputs& in, const Progress& progress) {
  return find_engine(name).run(in, progress);
}

void check_engine_inputs(const std::string& name, const GeomechInputs& in) { find_engine(name).check(in); }

void check_geertsma_inputs(const GeomechInputs& in) {
  // Homogeneous half-plane: every material the geometry uses must share E, nu and biot.
  std::vector<int> used = in.geometry.layer_material;
  used.insert(used.end(), in.geometry.unit_material.begin(), in.geometry.unit_material.end());
  used.insert(used.end(), in.geometry.reservoir_material.begin(), in.geometry.reservoir_material.end());
  const MechanicalMaterial& first = in.materials.at(used.front());
  for (int m : used) {
    const MechanicalMaterial& o = in.materials.at(m);
    if (o.E != first.E || o.nu != first.nu || o.biot != first.biot)
      throw InputError(fmt::format(
          "geomech.engine = \"geertsma\": materials {} (E = {:g} GPa, nu = {:g}, biot = {:g}) and {} (E = {:g} GPa, "
          "nu = {:g}, biot = {:g}) differ mechanically, but the Geertsma engine is a homogeneous half-plane; use "
          "engine = \"mdem\" for layered stiffness, or give both the same E, nu and biot",
          first.name, first.E * 1e-9, first.nu, first.biot, o.name, o.E * 1e-9, o.nu, o.biot));
  }
  if (in.geometry.reservoirs.size() != 1)
    throw InputError(fmt::format("geomech.engine = \"geertsma\": {} reservoir compartments; the Geertsma engine "
                                 "takes one reservoir (use engine = \"mdem\" for several compartments)",
                                 in.geometry.reservoirs.size()));
  validate(ElasticHalfPlane{first.E, first.nu, first.biot});
  validate(in.initial, in.geometry.depth);
  validate(in.geometry, MeshOptions{});  // the outlines; the mesh options are mdem's (defaults here)
}

GeomechState run_geertsma_engine(const GeomechInputs& in, const Progress& progress) {
  check_geertsma_inputs(in);
  const MechanicalMaterial& first = in.materials.at(in.geometry.layer_material.at(0));  // all alike
  const Grid2D& grid = in.grid;
  Field density(grid, "kg/m^3");
  for (int k = 0; k < grid.nz; ++k)
    for (int i = 0; i < grid.nx; ++i)
      density(k, i) = in.materials.at(classify(in.geometry, grid.x(i), grid.z(k)).material).rho;
  const ElasticHalfPlane medium{first.E, first.nu, first.biot};
  const Polygon& poly = in.geometry.reservoirs[0];
  std::vector<double> dps;
  for (const auto& step : in.dp) dps.push_back(step.at(0));
  GeomechState st = run_geertsma(grid, density, medium, poly, dps, in.initial, progress);
  for (std::size_t k = 1; k < st.steps.size() && k - 1 < in.sw.size(); ++k) st.steps[k].sw = in.sw[k - 1];
  // Compaction and top-of-reservoir displacement along x, evaluated by the engine on the
  // reservoir outline itself (u is continuous there).
  const GeertsmaEngine engine(medium, poly);
  for (std::size_t k = 0; k < st.steps.size(); ++k) {
    st.steps[k].compaction = Profile{grid.x0, grid.dx, std::vector<double>(grid.nx, NAN), "m"};
    st.steps[k].reservoir_top_uz = st.steps[k].compaction;
  }
  for (int i = 0; i < grid.nx; ++i) {
    double top = 0, bottom = 0;
    if (!vertical_extent(poly, grid.x(i), top, bottom)) continue;
    const double ut = engine.at(grid.x(i), top, 1.0).uz, ub = engine.at(grid.x(i), bottom, 1.0).uz;
    for (std::size_t k = 0; k < st.steps.size(); ++k) {
      const double dp = k == 0 ? 0.0 : dps[k - 1];
      st.steps[k].compaction.values[i] = (ut - ub) * dp;
      st.steps[k].reservoir_top_uz.values[i] = ut * dp;
    }
  }
  return st;
}

}  // namespace fourd::geomech
