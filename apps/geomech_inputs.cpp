#include "apps/geomech_inputs.h"

#include <map>

#include "apps/model_builder.h"

namespace fourd::apps {

geomech::Polygon to_polygon(const std::vector<scene::Point>& pts) {
  geomech::Polygon p;
  for (const auto& v : pts) p.vertices.push_back({v[0], v[1]});
  return p;
}

geomech::GeomechInputs engine_inputs(const scene::Scene& s) {
  geomech::GeomechInputs in;
  in.grid = reporting_grid(s);
  std::map<std::string, int> index;
  for (const auto& [name, m] : s.materials) {
    index[name] = static_cast<int>(in.materials.size());
    geomech::MechanicalMaterial mm{name, m.E.value_or(s.geomech.E), m.nu.value_or(s.geomech.nu), m.biot.value_or(s.geomech.biot), m.rho, {}, m.ks_kn_ratio};
    if (m.cohesion) {
      mm.strength.given = true;
      for (int i = 0; i < 2; ++i) {
        mm.strength.cohesion[i] = (*m.cohesion)[i];
        mm.strength.friction[i] = (*m.friction_angle)[i];
        mm.strength.tensile[i] = m.tensile_strength ? (*m.tensile_strength)[i] : 0.0;
      }
    }
    if (m.bond_tensile_strength) {
      mm.bonds.given = true;
      for (int i = 0; i < 2; ++i) {
        mm.bonds.tensile[i] = (*m.bond_tensile_strength)[i];
        mm.bonds.shear[i] = (*m.bond_shear_strength)[i];
      }
    }
    if (m.contact_friction) mm.bonds.friction = *m.contact_friction;
    in.materials.push_back(mm);
  }
  geomech::SectionGeometry& g = in.geometry;
  g.width = s.width;
  g.depth = s.depth;
  for (std::size_t l = 0; l < s.layers.size(); ++l) {
    g.layer_material.push_back(index.at(s.layers[l].material));
    if (l + 1 == s.layers.size()) break;  // the last layer's base is the section bottom
    std::vector<geomech::Point2> h;
    for (const auto& p : s.layers[l].base) h.push_back({p[0], p[1]});
    g.horizons.push_back(h);
  }
  for (const auto& u : s.units) {
    g.units.push_back(to_polygon(u.polygon));
    g.unit_material.push_back(index.at(u.material));
  }
  for (const auto& r : s.reservoirs) {
    g.reservoirs.push_back(to_polygon(r.polygon));
    g.reservoir_material.push_back(index.at(r.material));
    in.compartment_names.push_back(r.name);
  }
  for (const auto& f : s.faults) {
    std::vector<geomech::Point2> line;
    for (const auto& p : f.points) line.push_back({p[0], p[1]});
    g.faults.push_back(line);
    in.faults.push_back({f.name, f.friction_angle, f.sliding, f.from_step, f.reduced_friction_angle, f.reduced_from_step,
                         f.normal_stiffness, f.shear_stiffness});
  }
  for (const auto& st : s.schedule) {
    in.dp.push_back(st.dp_by_compartment);
    in.sw.push_back(st.sw);
  }
  in.initial.pp_gradient = s.geomech.pp_gradient;
  for (const auto& q : s.geomech.pp_profile) in.initial.pp_profile.push_back({q[0], q[1]});
  in.initial.k0 = s.geomech.k0;
  if (s.geomech.sh_eff)
    in.initial.sh_eff = geomech::LinearStressProfile{s.geomech.stress_reference_depth, *s.geomech.sh_eff,
                                                     s.geomech.sh_eff_gradient};
  in.bottom = s.geomech.bottom == "roller" ? geomech::Bottom::roller : geomech::Bottom::fixed;
  in.solver = s.geomech.solver == "fem" ? geomech::StaticSolver::fem : geomech::StaticSolver::explicit_dem;
  in.relax.damping = geomech::parse_damping(s.geomech.damping);
  in.explicit_start = s.geomech.explicit_start == "previous" ? geomech::ExplicitStart::previous : geomech::ExplicitStart::fem;
  in.relax.alpha = s.geomech.damping_alpha;
  in.relax.tolerance = s.geomech.tolerance;
  in.relax.max_cycles = static_cast<long>(s.geomech.max_cycles);
  in.failure.round_fraction = s.geomech.failure_round_fraction;
  in.failure.max_rounds = s.geomech.max_failure_rounds;
  in.failure.round_radius = s.geomech.failure_round_radius;
  in.failure.round_tolerance_factor = s.geomech.failure_round_tolerance;
  in.seed = s.geomech.seed;
  in.particle_radius = s.geomech.particle_radius;
  in.particle_loading = s.geomech.particle_loading;
  in.particle_load_increment = s.geomech.particle_load_increment;
  for (const auto& [name, m] : s.materials) in.particle_gravity = in.particle_gravity || m.stress_model == "dem_contacts";
  in.mesh.size_background = s.mesh.size_background;
  in.mesh.size_reservoir = s.mesh.size_reservoir;
  in.mesh.growth = s.mesh.growth;
  in.mesh.min_angle_deg = s.mesh.min_angle;
  in.mesh.max_triangles = static_cast<std::size_t>(s.mesh.max_triangles);
  return in;
}

}  // namespace fourd::apps
