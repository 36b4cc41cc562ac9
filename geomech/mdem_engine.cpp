// The modified-DEM engine, part 1 (thesis ch. 4): the section meshed into clusters
// (geomech/mesh.h, cluster.h), an equilibrated geostatic initial state, and the response to
// the pore-pressure change of each compartment and schedule step through Biot's effective
// stress, solved by the explicit DEM cycle (relax.h) or the sparse FEM reference (fem.h) on
// the same mesh, sampled onto the reporting grid for the contract (state.h).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unistd.h>
#include <memory>

#include "core/error.h"
#include "geomech/cluster.h"
#include "geomech/elastic_problem.h"
#include "geomech/fault_joints.h"
#include "geomech/engine.h"
#include "geomech/fem.h"
#include "geomech/mesh_sampler.h"
#include "geomech/relax.h"
#include "geomech/section_column.h"

namespace fourd::geomech {

namespace {

// The prescribed boundary displacement of schedule step k (1-based) at the constrained dofs.
std::vector<double> boundary_values(const GeomechInputs& in, const TriMesh& mesh,
                                    const std::vector<std::uint8_t>& constrained, std::size_t k) {
  std::vector<double> u(constrained.size(), 0.0);
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    if (!constrained[2 * i] && !constrained[2 * i + 1]) continue;
    const std::array<double, 2> v = in.boundary_displacement(k, mesh.nodes[i][0], mesh.nodes[i][1]);
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]))
      throw InputError(fmt::format("mdem engine: the prescribed boundary displacement at ({:g}, {:g}) m, step {}, "
                                   "is not finite", mesh.nodes[i][0], mesh.nodes[i][1], k));
    u[2 * i] = v[0];
    u[2 * i + 1] = v[1];
  }
  return u;
}

// One static solve behind either solver. The explicit one starts from the FEM solution on the
// same mesh (ExplicitStart::fem) or from the previous step's answer.
class StaticSolve {
 public:
  StaticSolve(const ElasticProblem& p, const std::vector<double>& rho, const GeomechInputs& in) : in_(in) {
    if (in.solver == StaticSolver::fem || in.explicit_start == ExplicitStart::fem) fem_ = std::make_unique<FemSolver>(p);
    if (in.solver == StaticSolver::explicit_dem) explicit_ = std::make_unique<ExplicitSolver>(p, rho);
  }
  std::vector<double> solve(const ElasticProblem& q, const std::string& what, const std::vector<double>& previous,
                            std::vector<std::string>& log) {
    std::vector<double> start = previous;
    std::string started = previous.empty() ? "rest" : "the previous step";
    if (fem_) {
      std::vector<double> u = fem_->solve(q);
      const FemTimings& t = fem_->timings();
      log.push_back(fmt::format("{}: FEM ({}), {} free dofs, factorise {:.3g} s, solve {:.3g} s", what, t.backend,
                                t.n_free_dofs, t.factorize_s, t.solve_s));
      if (!explicit_) return u;
      start = std::move(u);
      started = "the FEM solution";
    }
    try {
      RelaxResult r = explicit_->relax(q, in_.relax, start);
      log.push_back(fmt::format("{}: explicit DEM cycle from {}, {} damping, {} cycles to unbalanced-force ratio {:.2e} "
                                "(tolerance {:.1e}), {:.3g} s; physical critical step {:.3g} s (scaled step 1)",
                                what, started, damping_name(in_.relax.damping), r.cycles, r.ratio, in_.relax.tolerance,
                                r.seconds, r.physical_dt));
      return std::move(r.u);
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("mdem engine, {}: {}", what, e.what()));
    }
  }
  const ExplicitSolver* explicit_solver() const { return explicit_.get(); }

 private:
  const GeomechInputs& in_;
  std::unique_ptr<FemSolver> fem_;
  std::unique_ptr<ExplicitSolver> explicit_;
};

}  // namespace

double mdem_memory_bytes(const GeomechInputs& in) {
  // Measured peak resident memory (fourd_bench problem, 1.14e6 triangles): 2385 MB with the
  // FEM (CHOLMOD factor, its fill growing as n log n), 950 MB for the explicit solver alone,
  // i.e. about 2.1 and 0.83 kB per triangle; per schedule step the engine keeps about 60 B per
  // triangle (nodal displacements, cluster stresses) and 14 doubles per reporting-grid node.
  const double n_tri = estimate_triangles(in.geometry, in.mesh);
  const bool fem = in.solver == StaticSolver::fem || in.explicit_start == ExplicitStart::fem;
  const double steps = static_cast<double>(in.dp.size() + 1);
  const double per_triangle = (fem ? 2.1e3 * std::max(1.0, 1.0 + 0.1 * std::log10(n_tri / 1.14e6)) : 0.83e3) + 60.0 * steps;
  return n_tri * per_triangle + 14.0 * 8.0 * static_cast<double>(in.grid.size()) * steps;
}

void check_mdem_inputs(const GeomechInputs& in) {
  const std::size_t n_mat = in.materials.size();
  for (const auto& m : in.materials) {
    if (!(m.E > 0) || !std::isfinite(m.E))
      throw InputError(fmt::format("materials.{}.E = {:g} Pa: Young's modulus must be finite and > 0", m.name, m.E));
    if (!(m.nu > -1 && m.nu < 0.5))
      throw InputError(fmt::format("materials.{}.nu = {:g}: Poisson's ratio must be in (-1, 0.5)", m.name, m.nu));
    if (!(m.biot > 0 && m.biot <= 1))
      throw InputError(fmt::format("materials.{}.biot = {:g}: must be in (0, 1]", m.name, m.biot));
    if (!(m.rho > 0)) throw InputError(fmt::format("materials.{}.rho = {:g} kg/m^3: must be > 0", m.name, m.rho));
  }
  for (std::size_t fi = 0; fi < in.faults.size(); ++fi) {
    const auto& f = in.faults[fi];
    const double half_pi = 1.5707963267948966;
    if (!(f.friction >= 0 && f.friction < half_pi))
      throw InputError(fmt::format("faults[{}].friction_angle = {:g} deg: allowed [0, 90) deg", fi, f.friction * 90 / half_pi));
    if (f.reduced_from_step == 0) continue;
    if (!(f.reduced_friction >= 0 && f.reduced_friction < half_pi))
      throw InputError(fmt::format("faults[{}].reduced_friction_angle = {:g} deg: allowed [0, 90) deg", fi, f.reduced_friction * 90 / half_pi));
    if (f.reduced_from_step < f.from_step || f.reduced_from_step > static_cast<int>(in.dp.size()))
      throw InputError(fmt::format("faults[{}].reduced_from_step = {}: allowed from_step ({}) to the number of schedule steps ({})", fi,
                                   f.reduced_from_step, f.from_step, in.dp.size()));
  }
  // Two sliding faults that meet (one ending on the other, as the mesh allows) have no rule for
  // their junction's split nodes: refused.
  const auto& polylines = in.geometry.faults;
  const double touch_tol = 1e-6 * std::max(in.geometry.width, in.geometry.depth);
  for (std::size_t f1 = 0; f1 < in.faults.size() && f1 < polylines.size(); ++f1)
    for (std::size_t f2 = 0; f2 < in.faults.size() && f2 < polylines.size(); ++f2) {
      if (f1 == f2 || !in.faults[f1].sliding || !in.faults[f2].sliding) continue;
      for (const Point2& p : {polylines[f1].front(), polylines[f1].back()})
        for (std::size_t i = 0; i + 1 < polylines[f2].size(); ++i) {
          const Point2 &a = polylines[f2][i], &b = polylines[f2][i + 1];
          const double lx = b[0] - a[0], lz = b[1] - a[1], l2 = lx * lx + lz * lz;
          const double s = l2 > 0 ? std::clamp(((p[0] - a[0]) * lx + (p[1] - a[1]) * lz) / l2, 0.0, 1.0) : 0.0;
          if (std::hypot(p[0] - a[0] - s * lx, p[1] - a[1] - s * lz) <= touch_tol)
            throw InputError(fmt::format("faults[{}] ends on faults[{}] at ({:g}, {:g}) m: two sliding faults may not meet (their "
                                         "junction has no rule); set state = \"locked\" on one", f1, f2, p[0], p[1]));
        }
    }
  auto check_index = [&](const std::vector<int>& v, const char* what) {
    for (int i : v)
      if (i < 0 || static_cast<std::size_t>(i) >= n_mat)
        throw InputError(fmt::format("mdem engine: {} material index {} outside the {} materials", what, i, n_mat));
  };
  check_index(in.geometry.layer_material, "layer");
  check_index(in.geometry.unit_material, "unit");
  check_index(in.geometry.reservoir_material, "reservoir");
  for (std::size_t k = 0; k < in.dp.size(); ++k) {
    if (in.dp[k].size() != in.geometry.reservoirs.size())
      throw InputError(fmt::format("mdem engine: schedule step {} has {} dp values for {} compartments", k + 1,
                                   in.dp[k].size(), in.geometry.reservoirs.size()));
    for (double d : in.dp[k])
      if (!std::isfinite(d)) throw InputError(fmt::format("schedule[{}].dp = {:g}: must be finite", k, d));
  }
  validate(in.initial, in.geometry.depth);
  validate(in.geometry, in.mesh);
  const double n_tri = estimate_triangles(in.geometry, in.mesh);
  const bool fem = in.solver == StaticSolver::fem || in.explicit_start == ExplicitStart::fem;
  const double need = mdem_memory_bytes(in);
  const double have = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (have > 0 && need > 0.8 * have)
    throw InputError(fmt::format(
        "mdem engine: the mesh (about {:.3g} triangles for mesh.size_reservoir = {:g} m, size_background = {:g} m, "
        "growth = {:g}) needs about {:.1f} GB with the {} solver, more than 80 % of this machine's {:.1f} GB: use "
        "coarser sizes (memory scales as 1 / size^2){}",
        n_tri, in.mesh.size_reservoir, in.mesh.size_background, in.mesh.growth, need / 1e9,
        fem ? "FEM" : "explicit", have / 1e9,
        fem ? ", or solver = \"explicit\" with explicit_start = \"previous\" (about 0.4 of the memory)" : ""));
}

GeomechState run_mdem_engine(const GeomechInputs& in, const Progress& progress) {
  check_mdem_inputs(in);
  const SectionGeometry& g = in.geometry;
  MeshData md;
  md.mesh = mesh_section(g, in.mesh);
  if (in.faults.size() != g.faults.size())
    throw InputError(fmt::format("mdem engine: {} fault polylines but {} fault property sets", g.faults.size(), in.faults.size()));
  // Sliding faults: their nodes split and joined by joints (fault_joints.h), in fault order;
  // joint j's triangles around it (both sides), and the mean of a per-triangle value over them.
  std::vector<FaultSplit> splits(g.faults.size());
  std::vector<std::size_t> joint_begin(g.faults.size() + 1, 0);
  std::vector<const std::vector<std::size_t>*> around_joint;
  for (std::size_t fi = 0; fi < g.faults.size(); ++fi) {
    if (in.faults[fi].sliding) splits[fi] = split_fault_nodes(md.mesh, g.faults[fi], 1e-6 * in.mesh.size_reservoir);
    joint_begin[fi + 1] = joint_begin[fi] + splits[fi].joints.size();
  }
  for (const FaultSplit& sp : splits)
    for (const auto& tris : sp.triangles) around_joint.push_back(&tris);
  auto mean_around = [&](std::size_t j, auto&& value_of_triangle) {
    const std::vector<std::size_t>& tris = *around_joint[j];  // never empty (split_fault_nodes)
    auto sum = value_of_triangle(tris.front());  // (Eigen's default constructor leaves it unset)
    for (std::size_t q = 1; q < tris.size(); ++q) sum += value_of_triangle(tris[q]);
    return decltype(sum)(sum / static_cast<double>(tris.size()));  // evaluated (no Eigen expression of a local)
  };
  const TriMesh& mesh = md.mesh;
  md.quality = mesh_quality(mesh);
  for (const auto& m : in.materials) md.material_names.push_back(m.name);
  const std::size_t nt = mesh.triangles.size(), nn = mesh.nodes.size();
  const long total = static_cast<long>(in.dp.size()) + 2;  // initial state, steps, sampling
  long done = 0;
  auto tick = [&] {
    if (progress) progress(++done, total);
  };

  // Per-triangle material properties.
  std::vector<PlaneStiffness> stiff(in.materials.size());
  for (std::size_t m = 0; m < in.materials.size(); ++m) stiff[m] = isotropic_plane_strain(in.materials[m].E, in.materials[m].nu);
  std::vector<double> rho_of_material, rho(nt), biot(nt);
  for (const auto& m : in.materials) rho_of_material.push_back(m.rho);
  ElasticProblem p;
  p.mesh = &mesh;
  p.C.resize(nt);
  for (std::size_t e = 0; e < nt; ++e) {
    const int m = mesh.material[e];
    p.C[e] = stiff[m].C;
    rho[e] = in.materials[m].rho;
    biot[e] = in.materials[m].biot;
  }
  const bool far_field = static_cast<bool>(in.boundary_displacement);
  p.constrained = box_constraints(mesh, g.width, g.depth, in.bottom, far_field);
  // Joint stiffness: kn = ks = 10 E per metre of fault (E the mean of the triangles around the
  // node): a traction stiffness of 10 E / h for joints h apart, so that a joint while it sticks
  // adds a tenth of one cluster row's compliance (a locked stretch of fault is nearly continuous).
  for (const FaultSplit& sp : splits)
    for (Joint jt : sp.joints) {
      jt.kn = jt.ks = 10.0 * mean_around(p.joints.size(), [&](std::size_t e) { return in.materials[mesh.material[e]].E; });
      p.joints.push_back(jt);
    }
  bool failing = false;
  for (const auto& m : in.materials) failing = failing || m.strength.given;
  for (const auto& f : in.faults) failing = failing || f.sliding;
  if (failing && in.solver == StaticSolver::fem)
    throw InputError("mdem engine: materials with a strength (cohesion, friction_angle) fail only in the explicit DEM cycle: "
                     "set geomech.solver = \"explicit\" (the FEM reference is linear elastic)");
  StaticSolve solver(p, rho, in);

  // ---- Initial state: geostatic stress installed per cluster, then brought to equilibrium.
  // sigma_v = integral of rho g above the centroid (exact through the layers), pp hydrostatic,
  // sigma_h = sigma'_h + alpha pp, sigma'_h = k0 (sigma_v - alpha pp) with k0 from the scene or
  // nu / (1 - nu) of the cluster's material (uniaxial strain), or the scene's sh_eff profile. On flat layers this field is already in equilibrium
  // with the lumped gravity load; elsewhere the unbalanced force is relaxed (its displacement
  // is not reported: displacements count from step 0).
  std::vector<Voigt3> s_geo(nt);          // tension positive
  std::vector<double> syy0(nt), pp0_tri(nt);
  for (std::size_t e = 0; e < nt; ++e) {
    const Point2 c = mesh.centroid(e);
    const MechanicalMaterial& mat = in.materials[mesh.material[e]];
    const double sv = overburden_stress(g, rho_of_material, in.initial.gravity, c[0], c[1]);
    const double pp = in.initial.pore_pressure(c[1]);
    if (sv - mat.biot * pp < 0)
      throw InputError(fmt::format("the initial pore pressure {:.4g} MPa at z = {:g} m exceeds the overburden {:.4g} MPa (over "
                                   "biot = {:g}): the rock would float; lower pp_gradient or the pp_profile there", pp * 1e-6,
                                   c[1], sv * 1e-6, mat.biot));
    const double sh = horizontal_effective_stress(in.initial, sv - mat.biot * pp, mat.nu, c[1]) + mat.biot * pp;
    s_geo[e] = Voigt3(-sh, -sv, 0.0);
    syy0[e] = sh;
    pp0_tri[e] = pp;
  }
  ElasticProblem p0 = p;
  p0.prestress = s_geo;
  // The joints carry the installed stress's traction across the split faults (the mean of the
  // triangles around each node).
  for (std::size_t j = 0; j < p.joints.size(); ++j)
    p0.joint_prestress.push_back(p.joints[j].traction_force(mean_around(j, [&](std::size_t e) -> Voigt3 { return s_geo[e]; })));
  p0.force = gravity_load(mesh, rho, in.initial.gravity);
  double f_norm = 0;
  for (double f : p0.force) f_norm += f * f;
  const std::vector<double> unbalanced0 = unbalanced_force(p0, std::vector<double>(2 * nn, 0.0));
  double r_norm = 0;
  for (double f : unbalanced0) r_norm += f * f;
  const double imbalance = std::sqrt(r_norm / f_norm);
  std::vector<Voigt3> sigma0 = s_geo;  // tension positive, equilibrated
  std::vector<double> uc;               // the initial equilibrium's displacement (not reported)
  if (imbalance > 1e-12) {
    uc = solver.solve(p0, "initial equilibrium", {}, md.log);
    const std::vector<Voigt3> eps_c = triangle_strains(mesh, uc);
    for (std::size_t e = 0; e < nt; ++e) {
      sigma0[e] += p.C[e] * eps_c[e];
      syy0[e] -= stiff[mesh.material[e]].c_yy * eps_c[e];
    }
  }
  md.log.insert(md.log.begin(), fmt::format(
      "initial state: geostatic stress installed in {} clusters; unbalanced force {:.2e} of the weight{}", nt,
      imbalance, imbalance > 1e-12 ? ", relaxed to equilibrium" : " (in equilibrium as installed)"));
  tick();

  // ---- Failure (cluster_failure.h): strengths drawn per cluster, the initial effective
  // contact forces, and the failed clusters' contacts.
  std::vector<Strength> strength;
  std::vector<std::uint8_t> can_fail(nt, 0), fail_mode(nt, 0);
  std::vector<double> ks_kn(nt, 0.5), f_eff0;
  std::vector<int> failed_step(nt, 0), crack_step;
  FailedContacts fc;
  const ExplicitSolver* ex = solver.explicit_solver();
  std::vector<std::vector<Voigt3>> eff_steps;       // effective stress per cluster per step (compression +)
  std::vector<std::vector<Crack>> crack_steps{{}};  // cracks present at each step
  std::vector<std::vector<double>> mode_steps{std::vector<double>(nt, 0.0)};
  if (failing) {
    std::vector<StrengthRange> ranges;
    for (const auto& m : in.materials) {
      ranges.push_back(m.strength);
      if (m.strength.given) {
        const Strength lo{m.strength.cohesion[0], m.strength.friction[0], m.strength.tensile[0]};
        const Strength hi{m.strength.cohesion[1], m.strength.friction[1], m.strength.tensile[1]};
        validate(lo, ("materials." + m.name).c_str());
        validate(hi, ("materials." + m.name).c_str());
      }
    }
    strength = draw_strengths(mesh.material, ranges, in.seed);
    f_eff0.resize(3 * nt);
    for (std::size_t e = 0; e < nt; ++e) {
      const int m = mesh.material[e];
      can_fail[e] = in.materials[m].strength.given ? 1 : 0;
      ks_kn[e] = in.materials[m].ks_kn_ratio;
      const Eigen::Vector3d F = contact_forces(ex->clusters()[e], sigma0[e] + Voigt3(biot[e] * pp0_tri[e], biot[e] * pp0_tri[e], 0.0));
      for (int c = 0; c < 3; ++c) f_eff0[3 * e + c] = F(c);
    }
    fc.resize(nt);
    eff_steps.push_back(effective_cluster_stresses(*ex, fc, f_eff0, std::vector<double>(2 * nn, 0.0)));
  }
  // Joints' initial effective forces: the total force each carries after the initial
  // equilibrium (its prestress, the installed traction, plus kn, ks times its displacement
  // then) plus alpha p0 L along n (effective = total + alpha p, tension positive), with p0 the
  // mean initial pore pressure of the triangles around the node.
  const std::size_t nj = p.joints.size();
  if (nj > 0) {
    fc.joints.resize(nj);
    for (std::size_t j = 0; j < nj; ++j) {
      const Joint& jt = p.joints[j];
      const double a_p0 = mean_around(j, [&](std::size_t e) { return biot[e] * pp0_tri[e]; });
      const auto [wn, ws] = uc.empty() ? std::array<double, 2>{0.0, 0.0} : jt.relative(uc);
      fc.joints.fn0[j] = p0.joint_prestress[j][0] + jt.kn * wn + a_p0 * jt.length;
      fc.joints.fs0[j] = p0.joint_prestress[j][1] + jt.ks * ws;
      fc.joints.fs[j] = fc.joints.fs0[j];
    }
    for (std::size_t fi = 0; fi < g.faults.size(); ++fi)
      if (in.faults[fi].sliding)
        md.log.push_back(fmt::format("fault {}: {} split nodes joined by joints (kn = ks = 10 E per metre), sliding from step {} at "
                                     "friction {:.3g} deg{}", in.faults[fi].name, splits[fi].joints.size(), in.faults[fi].from_step,
                                     in.faults[fi].friction * 180 / 3.14159265358979323846,
                                     in.faults[fi].reduced_from_step > 0
                                         ? fmt::format(", {:.3g} deg from step {}", in.faults[fi].reduced_friction * 180 / 3.14159265358979323846,
                                                       in.faults[fi].reduced_from_step)
                                         : ""));
  }
  // Per joint its slip t . w - (F_s - fs0) / ks after each step (0 while locked).
  std::vector<std::vector<double>> joint_slip_steps{std::vector<double>(nj, 0.0)};

  // ---- Production steps: the pore-pressure term -alpha dp (1, 1, 0) in each compartment.
  std::vector<std::vector<double>> u_steps{std::vector<double>(2 * nn, 0.0)};
  for (std::size_t k = 0; k < in.dp.size(); ++k) {
    ElasticProblem q = p;
    q.prestress.assign(nt, Voigt3::Zero());
    bool any = false;
    if (far_field) {
      q.prescribed = boundary_values(in, mesh, p.constrained, k + 1);
      for (double v : q.prescribed) any = any || v != 0.0;
    }
    for (std::size_t e = 0; e < nt; ++e) {
      const int c = mesh.compartment[e];
      if (c < 0) continue;
      const double s = -biot[e] * in.dp[k][c];
      q.prestress[e] = Voigt3(s, s, 0.0);
      any = any || s != 0.0;
    }
    // Sliding faults start to slide at their step (forces continuous: the joint's shear force so
    // far is elastic), and their friction drops at the trigger step; the fault's pore-pressure
    // change is the mean of its walls' (alpha dp per triangle around the node).
    bool any_sliding = false;
    for (std::size_t fi = 0; fi < g.faults.size(); ++fi) {
      if (!in.faults[fi].sliding) continue;
      const int step = static_cast<int>(k + 1);
      for (std::size_t j = joint_begin[fi]; j < joint_begin[fi + 1]; ++j) {
        const Joint& jt = p.joints[j];
        fc.joints.fp[j] = jt.length * mean_around(j, [&](std::size_t e) {
          const int c = mesh.compartment[e];
          return c >= 0 ? biot[e] * in.dp[k][c] : 0.0;
        });
        if (step == in.faults[fi].from_step) {
          const double ws = jt.relative(u_steps.back())[1];
          fc.joints.sliding[j] = 1;
          fc.joints.mu[j] = std::tan(in.faults[fi].friction);
          fc.joints.ws[j] = ws;
          fc.joints.fs[j] = fc.joints.fs0[j] + jt.ks * ws;
        }
        if (in.faults[fi].reduced_from_step > 0 && step == in.faults[fi].reduced_from_step)
          fc.joints.mu[j] = std::tan(in.faults[fi].reduced_friction);
        any_sliding = any_sliding || fc.joints.sliding[j];
      }
    }
    const auto t_step = std::chrono::steady_clock::now();
    if (!any && !failing) {
      u_steps.push_back(std::vector<double>(2 * nn, 0.0));
    } else if (failing && (fc.n_failed() > 0 || any_sliding)) {
      // Failed clusters are not linear: the explicit cycle from the previous step's answer.
      RelaxResult r;
      try {
        r = any_sliding ? relax_stuck_first(*ex, q, in.relax, u_steps.back(), fc) : ex->relax(q, in.relax, u_steps.back(), &fc);
      } catch (const NumericalError& e) {
        throw NumericalError(fmt::format("mdem engine, step {} (with {} failed clusters): {}", k + 1, fc.n_failed(), e.what()));
      }
      md.log.push_back(fmt::format("step {}: explicit DEM cycle with {} failed clusters{} from the previous step, {} cycles to "
                                   "unbalanced-force ratio {:.2e}, {:.3g} s", k + 1, fc.n_failed(), any_sliding ? " and sliding faults" : "",
                                   r.cycles, r.ratio, r.seconds));
      u_steps.push_back(r.u);
    } else {
      u_steps.push_back(solver.solve(q, fmt::format("step {}", k + 1), u_steps.back(), md.log));
    }
    const double first_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_step).count();
    if (failing) {
      StepFailure sf;
      try {
        sf = fail_progressively(*ex, q, in.relax, in.failure, strength, can_fail, ks_kn, f_eff0, static_cast<int>(k + 1),
                                u_steps.back(), fc, fail_mode, failed_step);
      } catch (const NumericalError& e) {
        throw NumericalError(fmt::format("mdem engine, step {}, failure rounds: {}", k + 1, e.what()));
      }
      std::size_t nt_tensile = 0, nt_shear = 0;
      long cycles = 0;
      double seconds = 0;
      for (const auto& r : sf.rounds) nt_tensile += r.tensile, nt_shear += r.shear, cycles += r.cycles, seconds += r.seconds;
      crack_steps.push_back(current_cracks(*ex, mesh, fc, static_cast<int>(k + 1), crack_step));
      std::size_t n_open = 0;
      for (const Crack& c : crack_steps.back()) n_open += c.mode == 1;
      md.log.push_back(fmt::format(
          "step {}: failure in {} rounds (rule: excess >= {:g} of the {}): {} clusters failed in tension, {} in "
          "shear ({} failed in all); {} cycles, {:.3g} s; cracks {} ({} tensile, {} shear){}",
          k + 1, sf.failing_rounds(), in.failure.round_fraction,
          in.failure.round_radius > 0 ? fmt::format("largest within {:g} cluster sizes", in.failure.round_radius) : "round's largest", nt_tensile, nt_shear, fc.n_failed(), cycles, seconds,
          crack_steps.back().size(), n_open, crack_steps.back().size() - n_open,
          sf.still_past ? fmt::format("; {} clusters still past their criterion after max_failure_rounds = {}: no stable "
                                      "failed state found (raise max_failure_rounds, or the load collapses the model)",
                                      sf.still_past, in.failure.max_rounds)
                        : ""));
      md.failure.push_back({static_cast<int>(k + 1), sf.failing_rounds(), nt_tensile, nt_shear, fc.n_failed(), cycles, seconds,
                            first_seconds, sf.still_past});
      eff_steps.push_back(effective_cluster_stresses(*ex, fc, f_eff0, u_steps.back()));
      {
        std::vector<double> slip(nj, 0.0);
        for (std::size_t j = 0; j < nj; ++j) {
          if (!fc.joints.sliding[j]) continue;
          slip[j] = p.joints[j].relative(u_steps.back())[1] - (fc.joints.fs_now[j] - fc.joints.fs0[j]) / p.joints[j].ks;
        }
        joint_slip_steps.push_back(std::move(slip));
      }
      std::vector<double> modes(nt);
      for (std::size_t e = 0; e < nt; ++e) modes[e] = fail_mode[e];
      mode_steps.push_back(std::move(modes));
    }
    tick();
  }

  // ---- Per step: cluster stresses (compression positive) and the reporting grid.
  const MeshSampler sampler(mesh);
  const Grid2D& grid = in.grid;
  std::vector<MeshSampler::Location> loc(grid.size());
  std::vector<int> region_compartment(grid.size(), -1);
  for (int kk = 0; kk < grid.nz; ++kk)
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t n = grid.index(kk, i);
      loc[n] = sampler.locate(grid.x(i), grid.z(kk));
      if (loc[n].triangle < 0)
        throw NumericalError(fmt::format("mdem engine: reporting-grid node ({:g}, {:g}) m lies outside the mesh",
                                         grid.x(i), grid.z(kk)));
      region_compartment[n] = classify(g, grid.x(i), grid.z(kk)).compartment;
    }
  std::vector<MeshSampler::Location> surface(grid.nx);
  for (int i = 0; i < grid.nx; ++i) surface[i] = sampler.locate(grid.x(i), 0.0);
  // RSD along each fault (state.h FaultProfile): a sliding fault's at its joints (the split
  // nodes, every mesh edge along it), the slip of the + side relative to the - side along t; a
  // locked fault's (zero) every size_reservoir along its polyline.
  std::vector<FaultProfile> profiles(g.faults.size());
  for (std::size_t fi = 0; fi < g.faults.size(); ++fi) {
    profiles[fi].name = in.faults[fi].name;
    if (in.faults[fi].sliding) {
      for (const Joint& jt : splits[fi].joints) {
        profiles[fi].x.push_back(mesh.nodes[jt.a][0]);
        profiles[fi].z.push_back(mesh.nodes[jt.a][1]);
      }
      continue;
    }
    const auto& f = g.faults[fi];
    for (std::size_t i = 0; i + 1 < f.size(); ++i) {
      const double ax = f[i][0], az = f[i][1], bx = f[i + 1][0], bz = f[i + 1][1];
      const int pieces = std::max(1, static_cast<int>(std::ceil(std::hypot(bx - ax, bz - az) / in.mesh.size_reservoir)));
      for (int q = 0; q < pieces; ++q) {
        profiles[fi].x.push_back(ax + (bx - ax) * (q + 0.5) / pieces);
        profiles[fi].z.push_back(az + (bz - az) * (q + 0.5) / pieces);
      }
    }
  }

  GeomechState st;
  st.grid = grid;
  st.region.resize(grid.size());
  for (std::size_t n = 0; n < grid.size(); ++n) st.region[n] = region_compartment[n] >= 0 ? kReservoir : kOutside;
  bool uniform_biot = true;
  for (const auto& m : in.materials) uniform_biot = uniform_biot && m.biot == in.materials.front().biot;
  st.biot = in.materials.front().biot;
  if (!uniform_biot) {
    st.biot_field = Field(grid, "1");
    for (std::size_t n = 0; n < grid.size(); ++n) st.biot_field.data[n] = biot[loc[n].triangle];
  }
  // Per column, each compartment it crosses: its top and bottom, interpolated in the triangle a
  // millionth of its thickness inside it (a compartment's top may lie on a sliding fault, whose
  // other side has slipped), so that compaction sums each compartment's own (state.h).
  struct ColumnSpan {
    double top;
    MeshSampler::Location lt, lb;
  };
  std::vector<std::vector<ColumnSpan>> spans(grid.nx);
  for (int i = 0; i < grid.nx; ++i)
    for (std::size_t c = 0; c < g.reservoirs.size(); ++c) {
      double t = 0, b = 0;
      if (!vertical_extent(g.reservoirs[c], grid.x(i), t, b)) continue;
      // The triangle just inside, then the exact point's weights in it (on its edge).
      const double eps = 1e-6 * (b - t);
      auto inside = [&](double z, double z_in) {
        const MeshSampler::Location loc = sampler.locate(grid.x(i), z_in);
        return loc.triangle < 0 ? loc : sampler.at(loc.triangle, grid.x(i), z);
      };
      ColumnSpan sp{t, inside(t, t + eps), inside(b, b - eps)};
      if (sp.lt.triangle < 0 || sp.lb.triangle < 0) continue;
      spans[i].push_back(sp);
    }

  for (std::size_t k = 0; k < u_steps.size(); ++k) {
    const std::vector<double>& u = u_steps[k];
    const double dp_any = k == 0 || in.dp[k - 1].empty() ? 0.0 : in.dp[k - 1][0];
    std::vector<double> ux(nn), uz(nn);
    for (std::size_t i = 0; i < nn; ++i) {
      ux[i] = u[2 * i];
      uz[i] = u[2 * i + 1];
    }
    const std::vector<Voigt3> eps = triangle_strains(mesh, u);
    std::vector<double> sxx(nt), szz(nt), sxz(nt), syy(nt), exx(nt), ezz(nt), exz(nt);
    for (std::size_t e = 0; e < nt; ++e) {
      const int c = mesh.compartment[e];
      const double dp = k == 0 || c < 0 ? 0.0 : in.dp[k - 1][c];
      // Total stress, tension positive: sigma0 + C eps - alpha dp (1, 1, 0); then compression
      // positive. With failure: the effective stress (from the contacts where failed) minus
      // alpha (p0 + dp).
      const Voigt3 s = failing ? Voigt3(-eff_steps[k][e] - Voigt3(biot[e] * (pp0_tri[e] + dp), biot[e] * (pp0_tri[e] + dp), 0.0))
                               : Voigt3(sigma0[e] + p.C[e] * eps[e] - Voigt3(biot[e] * dp, biot[e] * dp, 0.0));
      sxx[e] = -s(0);
      szz[e] = -s(1);
      sxz[e] = -s(2);
      syy[e] = syy0[e] - stiff[mesh.material[e]].c_yy * eps[e] + biot[e] * dp;
      exx[e] = eps[e](0);
      ezz[e] = eps[e](1);
      exz[e] = 0.5 * eps[e](2);  // tensor shear, as the contract
    }
    StepState s;
    s.dp = dp_any;
    if (k > 0 && k - 1 < in.sw.size()) s.sw = in.sw[k - 1];
    for (Field* f : {&s.ux, &s.uz}) *f = Field(grid, "m");
    for (Field* f : {&s.sxx, &s.szz, &s.sxz, &s.syy, &s.pp}) *f = Field(grid, "Pa");
    for (Field* f : {&s.exx, &s.ezz, &s.exz}) *f = Field(grid, "1");
#pragma omp parallel for schedule(static)
    for (std::size_t n = 0; n < grid.size(); ++n) {
      const MeshSampler::Location& l = loc[n];
      s.ux.data[n] = sampler.nodal(l, ux);
      s.uz.data[n] = sampler.nodal(l, uz);
      s.sxx.data[n] = sampler.recovered(l, sxx);
      s.szz.data[n] = sampler.recovered(l, szz);
      s.sxz.data[n] = sampler.recovered(l, sxz);
      s.syy.data[n] = sampler.recovered(l, syy);
      s.exx.data[n] = sampler.recovered(l, exx);
      s.ezz.data[n] = sampler.recovered(l, ezz);
      s.exz.data[n] = sampler.recovered(l, exz);
      const int kk = static_cast<int>(n / grid.nx);
      const int c = region_compartment[n];
      s.pp.data[n] = in.initial.pore_pressure(grid.z(kk)) + (k == 0 || c < 0 ? 0.0 : in.dp[k - 1][c]);
    }
    s.surface_uz = Profile{grid.x0, grid.dx, std::vector<double>(grid.nx, 0.0), "m"};
    s.compaction = Profile{grid.x0, grid.dx, std::vector<double>(grid.nx, NAN), "m"};
    s.reservoir_top_uz = s.compaction;
    for (int i = 0; i < grid.nx; ++i) {
      if (surface[i].triangle >= 0) s.surface_uz.values[i] = sampler.nodal(surface[i], uz);
      if (spans[i].empty()) continue;
      double compaction = 0, top = 1e300;
      for (const ColumnSpan& sp : spans[i]) {
        const double ut = sampler.nodal(sp.lt, uz);
        compaction += ut - sampler.nodal(sp.lb, uz);
        if (sp.top < top) top = sp.top, s.reservoir_top_uz.values[i] = ut;
      }
      s.compaction.values[i] = compaction;
    }
    if (failing) {
      for (const Crack& c : crack_steps[k])
        s.cracks.insert(s.cracks.end(), {c.x, c.z, c.angle, static_cast<double>(c.mode), static_cast<double>(c.step), c.length});
      s.crack_density = crack_density_on_grid(crack_steps[k], grid);
      s.crack_orientation = crack_orientation_on_grid(crack_steps[k], grid);
      s.crack_orientation_sin = crack_orientation_on_grid(crack_steps[k], grid, CrackMoment::sin2);
    }
    for (std::size_t fi = 0; fi < g.faults.size(); ++fi) {
      std::vector<double> r(profiles[fi].x.size(), 0.0);
      if (in.faults[fi].sliding && k < joint_slip_steps.size())
        for (std::size_t q = 0; q < r.size(); ++q) r[q] = joint_slip_steps[k][joint_begin[fi] + q];
      profiles[fi].rsd.push_back(std::move(r));
    }
    st.steps.push_back(std::move(s));
    md.steps.push_back(MeshStep{std::move(ux), std::move(uz), std::move(sxx), std::move(szz), std::move(sxz),
                                failing ? mode_steps[k] : std::vector<double>{}});
  }
  st.mesh = std::move(md);
  st.faults = std::move(profiles);
  tick();
  return st;
}

}  // namespace fourd::geomech
