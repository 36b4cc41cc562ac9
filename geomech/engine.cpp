#include "geomech/engine.h"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include <cmath>
#include <map>

#include "core/error.h"
#include "geomech/geertsma.h"
#include "geomech/geertsma3d.h"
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
      {"geertsma3d", {run_geertsma3d_engine, check_geertsma3d_inputs}},
      {"mdem", {run_mdem_engine, check_mdem_inputs}},
      {"particles", {run_particles_engine, check_particles_inputs}},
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

namespace {

// The disc of a geertsma3d reservoir: its rectangle in the section through the axis.
DiscReservoir disc_of(const Polygon& p, double& xc) {
  double x0 = 1e300, x1 = -1e300, z0 = 1e300, z1 = -1e300;
  for (const auto& v : p.vertices) x0 = std::min(x0, v[0]), x1 = std::max(x1, v[0]), z0 = std::min(z0, v[1]), z1 = std::max(z1, v[1]);
  bool rectangle = p.vertices.size() == 4;
  for (const auto& v : p.vertices)
    rectangle = rectangle && (v[0] == x0 || v[0] == x1) && (v[1] == z0 || v[1] == z1);
  if (!rectangle)
    throw InputError("geomech.engine = \"geertsma3d\": the reservoir must be a rectangle (x_left, x_right, top, bottom), "
                     "the section through the axis of a disc of radius (x_right - x_left) / 2");
  xc = 0.5 * (x0 + x1);
  return DiscReservoir{0.5 * (x1 - x0), z0, z1};
}

}  // namespace

void check_geertsma3d_inputs(const GeomechInputs& in) {
  try {
    check_geertsma_inputs(in);
  } catch (const InputError& e) {
    std::string m = e.what();
    const std::string from = "\"geertsma\"", to = "\"geertsma3d\"";
    for (std::size_t at = m.find(from); at != std::string::npos; at = m.find(from, at + to.size())) m.replace(at, from.size(), to);
    throw InputError(m);
  }
  double xc = 0;
  disc_of(in.geometry.reservoirs[0], xc);
}

GeomechState run_geertsma3d_engine(const GeomechInputs& in, const Progress& progress) {
  check_geertsma3d_inputs(in);
  const MechanicalMaterial& mat = in.materials.at(in.geometry.layer_material.at(0));  // all alike
  const Grid2D& grid = in.grid;
  double xc = 0;
  const DiscReservoir disc = disc_of(in.geometry.reservoirs[0], xc);
  const Geertsma3D g(mat.E, mat.nu, mat.biot, disc);
  Field density(grid, "kg/m^3");
  for (int k = 0; k < grid.nz; ++k)
    for (int i = 0; i < grid.nx; ++i) density(k, i) = in.materials.at(classify(in.geometry, grid.x(i), grid.z(k)).material).rho;
  GeomechState state;
  state.grid = grid;
  state.biot = mat.biot;
  std::vector<double> dps;
  for (const auto& step : in.dp) dps.push_back(step.at(0));
  state.steps.reserve(dps.size() + 1);
  state.steps.push_back(geostatic_state(density, mat.nu, mat.biot, in.initial));
  const StepState& base = state.steps[0];
  // Unit response (dp = 1 Pa) per node; the section is through the axis, so x - xc is the
  // signed radius: u_x = sign u_r, sigma_xz = sign sigma_rz, sigma_yy the hoop stress.
  const std::size_t n = grid.size();
  std::vector<Disc3DResponse> unit(n);
  state.region.assign(n, kOutside);
  std::atomic<long> rows_done{0};
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < grid.nz; ++k) {
    for (int i = 0; i < grid.nx; ++i) {
      const double dx = grid.x(i) - xc;
      unit[grid.index(k, i)] = g.at(std::abs(dx), grid.z(k), 1.0);
      const bool inside = std::abs(dx) <= disc.radius && grid.z(k) >= disc.top && grid.z(k) <= disc.base;
      state.region[grid.index(k, i)] = inside ? kReservoir : kOutside;
    }
    const long done = ++rows_done;
    if (progress && omp_get_thread_num() == 0) progress(done, grid.nz);
  }
  if (progress) progress(grid.nz, grid.nz);
  std::vector<double> surface(grid.nx), top(grid.nx, NAN), comp(grid.nx, NAN);
  for (int i = 0; i < grid.nx; ++i) {
    double ur = 0, uz = 0;
    const double r = std::abs(grid.x(i) - xc);
    g.displacement(r, 0.0, 1.0, ur, uz);
    surface[i] = uz;
    if (r <= disc.radius) {
      double ut = 0, ub = 0;
      g.displacement(r, disc.top, 1.0, ur, ut);
      g.displacement(r, disc.base, 1.0, ur, ub);
      top[i] = ut;
      comp[i] = ut - ub;
    }
  }
  for (std::size_t k = 0; k <= dps.size(); ++k) {
    const double dp = k == 0 ? 0.0 : dps[k - 1];
    StepState s = base;
    if (k > 0) {
      s.dp = dp;
      if (k - 1 < in.sw.size()) s.sw = in.sw[k - 1];
      for (int kk = 0; kk < grid.nz; ++kk)
        for (int i = 0; i < grid.nx; ++i) {
          const std::size_t idx = grid.index(kk, i);
          const double sign = grid.x(i) >= xc ? 1.0 : -1.0;
          const Disc3DResponse& u = unit[idx];
          s.ux.data[idx] = dp * sign * u.ur;
          s.uz.data[idx] = dp * u.uz;
          s.exx.data[idx] = dp * u.err;
          s.ezz.data[idx] = dp * u.ezz;
          s.exz.data[idx] = dp * sign * u.erz;
          s.sxx.data[idx] += dp * u.srr;
          s.szz.data[idx] += dp * u.szz;
          s.sxz.data[idx] += dp * sign * u.srz;
          s.syy.data[idx] += dp * u.stt;
          if (state.region[idx] == kReservoir) s.pp.data[idx] += dp;
        }
      for (int i = 0; i < grid.nx; ++i) s.surface_uz.values[i] = dp * surface[i];
    }
    s.compaction = Profile{grid.x0, grid.dx, std::vector<double>(grid.nx, NAN), "m"};
    s.reservoir_top_uz = s.compaction;
    for (int i = 0; i < grid.nx; ++i)
      if (std::isfinite(comp[i])) s.compaction.values[i] = dp * comp[i], s.reservoir_top_uz.values[i] = dp * top[i];
    if (k == 0) state.steps[0] = std::move(s);
    else state.steps.push_back(std::move(s));
  }
  return state;
}

}  // namespace fourd::geomech
