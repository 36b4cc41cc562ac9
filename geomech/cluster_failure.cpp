#include "geomech/cluster_failure.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <cmath>
#include <random>
#include <unordered_map>

#include "core/error.h"

namespace fourd::geomech {
namespace {

constexpr double kPi = 3.14159265358979323846;

// sigma' (tension positive) of a failed cluster from its contacts.
Voigt3 failed_stress(const Cluster& c, const FailedContacts& fc, std::size_t e) {
  Voigt3 s = Voigt3::Zero();
  for (int m = 0; m < 3; ++m) {
    const std::size_t j = 3 * e + m;
    const double fx = c.normal[m](0), fz = c.normal[m](1);
    const double Fx = fc.fn[j] * fx - fc.fs_now[j] * fz, Fz = fc.fn[j] * fz + fc.fs_now[j] * fx;
    const double nx = c.normal[m](0), nz = c.normal[m](1);
    s(0) += c.length[m] * nx * Fx;
    s(1) += c.length[m] * nz * Fz;
    s(2) += c.length[m] * 0.5 * (nx * Fz + nz * Fx);
  }
  return s / c.area;
}

// Per cluster with excess > 0 the largest excess of the clusters with excess > 0 whose
// centroids lie within radius x its own size (mean edge length) of its centroid (itself
// included); 0 elsewhere. A uniform grid of cells as large as the median reach (at least 1/4096
// of the clusters' extent), each search spanning ceil(reach / cell) cells each way.
std::vector<double> local_worst(const TriMesh& mesh, const std::vector<Cluster>& cl, const std::vector<double>& excess,
                                double radius) {
  const std::size_t nt = cl.size();
  std::vector<std::size_t> past;
  std::vector<double> reach(nt, 0.0);
  double x0 = 1e300, z0 = 1e300, x1 = -1e300, z1 = -1e300;
  std::vector<Point2> c(nt);
  std::vector<double> reaches;
  for (std::size_t e = 0; e < nt; ++e) {
    if (!(excess[e] > 0)) continue;
    past.push_back(e);
    c[e] = mesh.centroid(e);
    reach[e] = radius * (cl[e].length[0] + cl[e].length[1] + cl[e].length[2]) / 3;
    reaches.push_back(reach[e]);
    x0 = std::min(x0, c[e][0]), z0 = std::min(z0, c[e][1]), x1 = std::max(x1, c[e][0]), z1 = std::max(z1, c[e][1]);
  }
  std::vector<double> out(nt, 0.0);
  if (past.empty()) return out;
  std::nth_element(reaches.begin(), reaches.begin() + reaches.size() / 2, reaches.end());
  const double cell = std::max({reaches[reaches.size() / 2], (x1 - x0) / 4096, (z1 - z0) / 4096, 1e-9});
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  auto key = [&](long i, long k) { return (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(k); };
  auto index = [&](double v, double v0) { return static_cast<long>(std::floor((v - v0) / cell)); };
  for (std::size_t e : past) cells[key(index(c[e][0], x0), index(c[e][1], z0))].push_back(e);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t n = 0; n < past.size(); ++n) {
    const std::size_t e = past[n];
    const long i = index(c[e][0], x0), k = index(c[e][1], z0);
    const double r2 = reach[e] * reach[e];
    const long span = std::min(4096L, static_cast<long>(std::ceil(reach[e] / cell)));
    double m = excess[e];
    for (long di = -span; di <= span; ++di)
      for (long dk = -span; dk <= span; ++dk) {
        if (i + di < 0 || k + dk < 0) continue;
        const auto it = cells.find(key(i + di, k + dk));
        if (it == cells.end()) continue;
        for (std::size_t j : it->second) {
          const double dx = c[j][0] - c[e][0], dz = c[j][1] - c[e][1];
          if (dx * dx + dz * dz <= r2) m = std::max(m, excess[j]);
        }
      }
    out[e] = m;
  }
  return out;
}

double unit_draw(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0); }

}  // namespace

std::vector<Voigt3> effective_cluster_stresses(const ExplicitSolver& solver, const FailedContacts& fc,
                                               const std::vector<double>& f_eff0, const std::vector<double>& u) {
  const std::vector<Cluster>& cl = solver.clusters();
  const std::vector<double> KU = solver.elastic_contact_forces(u);
  std::vector<Voigt3> out(cl.size());
#pragma omp parallel for schedule(static)
  for (std::size_t e = 0; e < cl.size(); ++e) {
    if (!fc.failed.empty() && fc.failed[e]) {
      out[e] = -failed_stress(cl[e], fc, e);
      continue;
    }
    const Eigen::Vector3d F(f_eff0[3 * e] + KU[3 * e], f_eff0[3 * e + 1] + KU[3 * e + 1], f_eff0[3 * e + 2] + KU[3 * e + 2]);
    out[e] = -cluster_stress(cl[e], F);
  }
  return out;
}

StepFailure fail_progressively(const ExplicitSolver& solver, const ElasticProblem& q, const RelaxOptions& relax,
                               const FailureOptions& opt, const std::vector<Strength>& strength,
                               const std::vector<std::uint8_t>& can_fail, const std::vector<double>& ks_kn,
                               const std::vector<double>& f_eff0, int step, std::vector<double>& u, FailedContacts& fc,
                               std::vector<std::uint8_t>& mode, std::vector<int>& failed_step) {
  if (!(opt.round_fraction >= 0 && opt.round_fraction <= 1) || opt.max_rounds < 1 || !(opt.round_radius >= 0) ||
      !(opt.round_tolerance_factor >= 1))
    throw InputError(fmt::format("failure: round_fraction = {:g} (in [0, 1]), max_rounds = {} (>= 1), round_radius = {:g} "
                                 "(>= 0) and round_tolerance_factor = {:g} (>= 1)",
                                 opt.round_fraction, opt.max_rounds, opt.round_radius, opt.round_tolerance_factor));
  StepFailure out;
  RelaxOptions loose = relax;
  loose.tolerance = relax.tolerance * opt.round_tolerance_factor;
  bool tight = true;  // u is at the tolerance itself (the caller's relaxation)
  bool sliding_joints = false;
  for (auto s : fc.joints.sliding) sliding_joints = sliding_joints || s;
  auto relax_now = [&](const RelaxOptions& o, FailureRound fr) {
    const RelaxResult r = sliding_joints ? relax_stuck_first(solver, q, o, u, fc) : solver.relax(q, o, u, &fc);
    u = r.u;
    fr.cycles = r.cycles;
    fr.seconds = r.seconds;
    out.rounds.push_back(fr);
  };
  const std::vector<Cluster>& cl = solver.clusters();
  const std::size_t nt = cl.size();
  for (int round = 0;;) {
    const std::vector<Voigt3> s = effective_cluster_stresses(solver, fc, f_eff0, u);
    std::vector<double> excess(nt, 0.0);
    std::vector<std::uint8_t> how(nt, 0);
    double worst = 0;
    std::size_t past = 0;
    for (std::size_t e = 0; e < nt; ++e) {
      if (!can_fail[e] || fc.failed[e]) continue;
      const PrincipalStress p = principal_stresses(s[e](0), s[e](1), s[e](2));
      const Strength& st = strength[e];
      const double t = failure_angle_tan(st.friction_angle);
      const double scale = std::abs(p.s1) + 2 * st.cohesion * t + st.tensile_strength + 1.0;  // + 1 Pa: never 0
      const double tm = tensile_margin(p.s2, st), sm = shear_margin(p.s1, p.s2, st);
      if (tm < 0) {
        excess[e] = -tm / scale, how[e] = 1;
      } else if (sm < 0) {
        excess[e] = -sm / scale, how[e] = 2;
      } else {
        continue;
      }
      ++past;
      worst = std::max(worst, excess[e]);
    }
    if (!tight && (past == 0 || round == opt.max_rounds)) {  // settled, or out of rounds: judge at the tolerance itself
      relax_now(relax, FailureRound{});
      tight = true;
      continue;
    }
    if (past == 0) return out;
    if (round == opt.max_rounds) {
      out.still_past = past;
      return out;
    }
    const std::vector<double> ref = opt.round_radius > 0 ? local_worst(solver.mesh(), cl, excess, opt.round_radius)
                                                         : std::vector<double>(nt, worst);
    FailureRound fr;
    for (std::size_t e = 0; e < nt; ++e) {
      if (how[e] == 0 || excess[e] < opt.round_fraction * ref[e]) continue;
      switch_to_contacts(solver, e, strength[e].friction_angle, ks_kn[e], f_eff0, u, fc);
      mode[e] = how[e];
      failed_step[e] = step;
      (how[e] == 1 ? fr.tensile : fr.shear) += 1;
    }
    ++round;
    relax_now(loose, fr);
    tight = opt.round_tolerance_factor == 1;
  }
}

void switch_to_contacts(const ExplicitSolver& solver, std::size_t e, double friction, double ks_kn,
                        const std::vector<double>& f_eff0, const std::vector<double>& u, FailedContacts& fc) {
  const Cluster& c = solver.clusters()[e];
  const auto& t = solver.nodes_of(e);
  Eigen::Vector3d U;
  for (int m = 0; m < 3; ++m) {
    const int a = t[(m + 1) % 3], b = t[(m + 2) % 3];
    U(m) = c.normal[m](0) * (u[2 * b] - u[2 * a]) + c.normal[m](1) * (u[2 * b + 1] - u[2 * a + 1]);
  }
  const Eigen::Vector3d KU = c.K * U;
  fc.failed[e] = 1;
  fc.mu[e] = std::tan(friction);
  for (int m = 0; m < 3; ++m) {
    const std::size_t j = 3 * e + m;
    const int a = t[(m + 1) % 3], b = t[(m + 2) % 3];
    const Eigen::Vector2d d(u[2 * b] - u[2 * a], u[2 * b + 1] - u[2 * a + 1]);
    const Eigen::Vector2d& n = c.normal[m];
    const Eigen::Vector2d tt(-n(1), n(0));
    const double F = f_eff0[j] + KU(m);
    fc.kn[j] = c.K(m, m);
    fc.ks[j] = ks_kn * fc.kn[j];
    fc.fn_ref[j] = F;
    fc.fs[j] = 0.0;
    fc.un_ref[j] = n.dot(d);
    fc.us[j] = tt.dot(d);
    fc.f_eff0[j] = f_eff0[j];
    fc.fn[j] = std::min(0.0, fc.fn_ref[j]);
    fc.fs_now[j] = 0.0;
  }
}

std::vector<Crack> current_cracks(const ExplicitSolver& solver, const TriMesh& mesh, const FailedContacts& fc, int step,
                                  std::vector<int>& crack_step) {
  const std::vector<Cluster>& cl = solver.clusters();
  if (crack_step.size() != 3 * cl.size()) crack_step.assign(3 * cl.size(), 0);
  std::vector<Crack> out;
  for (std::size_t e = 0; e < cl.size(); ++e) {
    if (!fc.failed[e]) continue;
    const auto& t = mesh.triangles[e];
    const Point2 c = mesh.centroid(e);
    for (int m = 0; m < 3; ++m) {
      const std::size_t j = 3 * e + m;
      if (fc.state[j] == 0) continue;
      if (crack_step[j] == 0) crack_step[j] = step;
      const Point2& a = mesh.nodes[t[(m + 1) % 3]];
      const Point2& b = mesh.nodes[t[(m + 2) % 3]];
      const double mx = 0.5 * (a[0] + b[0]), mz = 0.5 * (a[1] + b[1]);
      const double nx = cl[e].normal[m](0), nz = cl[e].normal[m](1);
      // The inward normal of the edge (towards the centroid), perpendicular to n.
      double wx = -nz, wz = nx;
      if (wx * (c[0] - mx) + wz * (c[1] - mz) < 0) wx = -wx, wz = -wz;
      const double h = 2 * cl[e].area / (3 * cl[e].length[m]);
      double angle = std::atan2(nz, nx);
      if (angle > 0.5 * kPi) angle -= kPi;
      if (angle <= -0.5 * kPi) angle += kPi;
      const std::uint64_t lo = static_cast<std::uint64_t>(std::min(t[(m + 1) % 3], t[(m + 2) % 3]));
      const std::uint64_t hi = static_cast<std::uint64_t>(std::max(t[(m + 1) % 3], t[(m + 2) % 3]));
      out.push_back({mx + 0.5 * h * wx, mz + 0.5 * h * wz, angle, fc.state[j] == 1 ? 1 : 2, crack_step[j], h, (lo << 32) | hi});
    }
  }
  return out;
}

std::vector<Crack> merge_crack_shares(const std::vector<Crack>& cracks) {
  std::map<std::uint64_t, std::pair<Crack, int>> by_edge;
  std::vector<Crack> out;
  for (const Crack& c : cracks) {
    if (c.edge == 0) {
      out.push_back(c);
      continue;
    }
    auto [it, fresh] = by_edge.try_emplace(c.edge, c, 1);
    if (fresh) continue;
    Crack& m = it->second.first;
    const int n = ++it->second.second;
    m.x += (c.x - m.x) / n;
    m.z += (c.z - m.z) / n;
    m.length += c.length;
  }
  for (const auto& [e, cn] : by_edge) out.push_back(cn.first);
  return out;
}

Field crack_density_on_grid(const std::vector<Crack>& cracks_in, const Grid2D& grid) {
  const std::vector<Crack> cracks = merge_crack_shares(cracks_in);
  Field f(grid, "1", 0.0);
  const double area = grid.dx * grid.dz;
  for (const Crack& c : cracks) {
    const int i = static_cast<int>(std::lround((c.x - grid.x0) / grid.dx));
    const int k = static_cast<int>(std::lround((c.z - grid.z0) / grid.dz));
    if (i < 0 || k < 0 || i >= grid.nx || k >= grid.nz) continue;
    f(k, i) += c.length * c.length / (8 * area);
  }
  return f;
}

Field crack_orientation_on_grid(const std::vector<Crack>& cracks_in, const Grid2D& grid, CrackMoment moment) {
  const std::vector<Crack> cracks = merge_crack_shares(cracks_in);
  Field num(grid, "1", 0.0), den(grid, "1", 0.0);
  for (const Crack& c : cracks) {
    const int i = static_cast<int>(std::lround((c.x - grid.x0) / grid.dx));
    const int k = static_cast<int>(std::lround((c.z - grid.z0) / grid.dz));
    if (i < 0 || k < 0 || i >= grid.nx || k >= grid.nz) continue;
    num(k, i) += c.length * c.length * (moment == CrackMoment::cos2 ? std::cos(2 * c.angle) : std::sin(2 * c.angle));
    den(k, i) += c.length * c.length;
  }
  for (std::size_t n = 0; n < num.data.size(); ++n) num.data[n] = den.data[n] > 0 ? num.data[n] / den.data[n] : 0.0;
  return num;
}

std::vector<Strength> draw_strengths(const std::vector<int>& material_of_cluster, const std::vector<StrengthRange>& ranges,
                                     unsigned seed) {
  std::mt19937_64 g(seed);
  std::vector<Strength> out(material_of_cluster.size());
  for (std::size_t e = 0; e < out.size(); ++e) {
    const double u1 = unit_draw(g), u2 = unit_draw(g), u3 = unit_draw(g);
    const StrengthRange& r = ranges.at(static_cast<std::size_t>(material_of_cluster[e]));
    if (!r.given) continue;
    out[e].cohesion = r.cohesion[0] + u1 * (r.cohesion[1] - r.cohesion[0]);
    out[e].friction_angle = r.friction[0] + u2 * (r.friction[1] - r.friction[0]);
    out[e].tensile_strength = r.tensile[0] + u3 * (r.tensile[1] - r.tensile[0]);
  }
  return out;
}

}  // namespace fourd::geomech
