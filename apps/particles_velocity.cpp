#include "apps/particles_velocity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

#include "geomech/packing.h"
#include "geomech/particles.h"
#include "geomech/random_packing.h"
#include "geomech/validation.h"
#include "rockphys/granular.h"

namespace fourd::apps {

using namespace geomech::particles;

std::vector<rockphys::DemVelocities> particle_velocities(const ControlVolumes& volumes, double grain_shear_modulus,
                                                         double grain_poisson, double thickness) {
  std::vector<rockphys::DemVelocities> out(volumes.contacts.size(), rockphys::DemVelocities{});
  const double area = volumes.dx * volumes.dz;
  for (std::size_t c = 0; c < volumes.contacts.size(); ++c) {
    if (!(volumes.mass[c] > 0)) continue;
    std::vector<rockphys::ForceContact> contacts;
    contacts.reserve(volumes.contacts[c].size());
    for (const VolumeContact& v : volumes.contacts[c])
      contacts.push_back({v.nx, v.nz, v.d, v.normal_force, v.r1, v.r2, v.cracked});
    out[c] = rockphys::dem_hertz_mindlin_velocities(contacts, area, volumes.mass[c] / area, grain_shear_modulus,
                                                    grain_poisson, thickness);
  }
  return out;
}

void fill_dem_contact_stiffness(geomech::GeomechState& st, const std::vector<GrainElasticity>& grains) {
  if (!st.particles) throw InputError("dem_contacts: the geomech state has no particles (engine = \"particles\")");
  const geomech::ParticleData& pd = *st.particles;
  const Grid2D& g = st.grid;
  double r_max = 0;
  for (double r : pd.radius) r_max = std::max(r_max, r);
  const double h = std::max({3 * r_max, g.dx, g.dz});
  double x_hi = 0, z_hi = 0;
  for (std::size_t p = 0; p < pd.x.size(); ++p) {
    x_hi = std::max(x_hi, pd.x[p] + pd.radius[p]);
    z_hi = std::max(z_hi, pd.z[p] + pd.radius[p]);
  }
  for (std::size_t k = 0; k < st.steps.size() && k < pd.steps.size(); ++k) {
    const geomech::ParticleData::Step& ps = pd.steps[k];
    // each contact to the nodes whose window holds its (step-0) middle
    std::vector<std::vector<std::uint32_t>> at_node(g.size());
    for (std::size_t c = 0; c < ps.i.size(); ++c) {
      const std::uint32_t i = ps.i[c], j = ps.j[c];
      const double mx = 0.5 * (pd.x[i] + pd.x[j]), mz = 0.5 * (pd.z[i] + pd.z[j]);
      const int i0 = std::max(0, static_cast<int>(std::ceil((mx - h - g.x0) / g.dx)));
      const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((mx + h - g.x0) / g.dx)));
      const int k0 = std::max(0, static_cast<int>(std::ceil((mz - h - g.z0) / g.dz)));
      const int k1 = std::min(g.nz - 1, static_cast<int>(std::floor((mz + h - g.z0) / g.dz)));
      for (int kk = k0; kk <= k1; ++kk)
        for (int ii = i0; ii <= i1; ++ii) at_node[g.index(kk, ii)].push_back(static_cast<std::uint32_t>(c));
    }
    geomech::StepState& s = st.steps[k];
    s.dem_c11 = s.dem_c13 = s.dem_c33 = s.dem_c55 = Field(g, "Pa", 0.0);
#pragma omp parallel for schedule(dynamic, 16)
    for (std::size_t q = 0; q < g.size(); ++q) {
      const bool reservoir = st.region[q] == geomech::kReservoir;
      std::vector<rockphys::ForceContact> contacts;
      std::size_t grain = 0;
      for (std::uint32_t c : at_node[q]) {
        const std::uint32_t i = ps.i[c], j = ps.j[c];
        if ((pd.compartment[i] >= 0) != reservoir || (pd.compartment[j] >= 0) != reservoir) continue;
        const std::size_t mat = static_cast<std::size_t>(pd.material[i]);
        if (mat >= grains.size() || !(grains[mat].shear_modulus > 0)) continue;
        grain = mat;
        const double dx = pd.x[j] + ps.ux[j] - pd.x[i] - ps.ux[i], dz = pd.z[j] + ps.uz[j] - pd.z[i] - ps.uz[i];
        const double d = std::hypot(dx, dz);
        contacts.push_back({dx / d, dz / d, d, ps.fn[c], pd.radius[i], pd.radius[j], false});
      }
      if (contacts.empty()) continue;
      const double x = g.x(static_cast<int>(q % static_cast<std::size_t>(g.nx)));
      const double z = g.z(static_cast<int>(q / static_cast<std::size_t>(g.nx)));
      const double area = (std::min(x + h, x_hi) - std::max(x - h, 0.0)) * (std::min(z + h, z_hi) - std::max(z - h, 0.0));
      if (!(area > 0)) continue;
      // the density does not enter C; 1 kg/m^3 only satisfies the velocities' check
      const rockphys::DemVelocities v = rockphys::dem_hertz_mindlin_velocities(
          contacts, area, 1.0, grains[grain].shear_modulus, grains[grain].poisson);
      s.dem_c11.data[q] = v.c[0][0];
      s.dem_c13.data[q] = v.c[0][1];
      s.dem_c33.data[q] = v.c[1][1];
      s.dem_c55.data[q] = v.c[2][2];
    }
  }
}

namespace {

constexpr double kPi = 3.14159265358979323846;
// Table 3.8's contact stiffnesses (the DEM that carries the load); quartz grains for the
// Hertz-Mindlin update (mu = 44 GPa, nu = 0.08: Mavko, Mukerji & Dvorkin, The Rock Physics
// Handbook, Table 7.1 / 4.1 quartz K 37 GPa, mu 44 GPa).
constexpr double kKn = 8.8e9, kKs = 4.4e9, kGrainMu = 44e9, kGrainNu = 0.08, kRhoS = 2650;

Model bonded_periodic(const std::vector<Disk>& disks, const Periodic& cell) {
  return bonded_packing(disks, {kKn, kKs, 0.5, kRhoS}, cell, 1e-9 * disks.front().r);
}

// Loads the periodic cell by affine steps toward (sxx, szz) (compression positive, Pa) with the
// given stiffness estimate for the step (Pa), settling after each, until within 0.1 %; hold_x:
// no strain along x (uniaxial strain; sxx is what it becomes).
void load_to(Model& m, double sxx, double szz, double stiffness, bool hold_x) {
  for (int it = 0; it < 20; ++it) {
    const CircleStress s = measure_cell_stress(m);
    const double ex = hold_x ? 0.0 : -(sxx - s.sxx) / stiffness, ez = -(szz - s.szz) / stiffness;
    if (std::fabs(szz - s.szz) < 1e-3 * szz && (hold_x || std::fabs(sxx - s.sxx) < 1e-3 * sxx) && it > 0) return;
    m.strain_affinely(std::clamp(ex, -5e-3, 5e-3), std::clamp(ez, -5e-3, 5e-3), 0.0);
    settle_statically(m, 1e-9);
  }
}

}  // namespace

// Thesis §3.6: the Hertz-Mindlin update (3.49)-(3.52) with (3.14) per control volume.
//  1. A periodic hexagonal cell (10 x 10 disks of radius 0.3 mm) compressed isotropically to
//     5, 10, 20 and 40 MPa by the DEM: every contact carries F = sigma d / sqrt3, so (3.49)-(3.52)
//     in (3.20)-(3.21) is the closed-form answer, and V ~ sigma^(1/6) exactly but for the
//     lattice's own strain (d and the density change by ~3e-3 from 5 to 40 MPa).
//  2. The Table 3.6 random cell, isotropic at 5 MPa, then strained along z with x held (a
//     uniaxial-strain test, as Fig 3.22's biaxial one loads z): the contacts aligned with the
//     load gain force, so Vp along z rises more than along x (stress-induced anisotropy).
validation::Result particles_hertz_mindlin_3_49() {
  using validation::Compare;
  validation::Result res;
  const double r = 0.3e-3;
  Model hex = bonded_periodic(hexagonal_packing(10, 10, r), {-r, 20 * r, -r, 10 * std::sqrt(3.0) * r});
  const double stiffness = std::sqrt(3.0) * kKn;  // C11 + C12 of (3.15)-(3.16): isotropic strain
  std::vector<double> sig, vp, vs;
  double worst_vp = 0, worst_vs = 0, literal_vp = 0, literal_a = 0, sphere_a = 0;
  validation::Table tab{"hexagonal cell: Hertz-Mindlin velocities against (3.20)-(3.21) with (3.49)-(3.52)",
                        {"sigma MPa", "F per contact N/m", "Vp m/s", "closed form", "Vs m/s", "closed form"},
                        {}};
  for (double target : {5e6, 10e6, 20e6, 40e6}) {
    load_to(hex, target, target, stiffness, false);
    const CircleStress s = measure_cell_stress(hex);
    const Periodic& p = hex.periodic();
    const ControlVolumes cv = control_volume_contacts(hex, p.x0, p.z0, p.width, p.height, 1, 1);
    const rockphys::DemVelocities v = particle_velocities(cv, kGrainMu, kGrainNu).front();
    // the closed form at the cell's state: F = sigma d / sqrt3 (sigma the mean of sxx, szz),
    // a disk's area share 2 sqrt3 R^2 scaled by the strain: rho = mass / area
    double d = 0;
    for (const auto& c : cv.contacts.front()) d += c.d;
    d /= static_cast<double>(cv.contacts.front().size());
    const double sigma = 0.5 * (s.sxx + s.szz), F = sigma * d / std::sqrt(3.0);
    // the sphere-equivalent slice t = 2 r: the sphere carries F t, the 2D stiffness is k / t
    const double t = 2 * r;
    rockphys::ContactStiffness k = rockphys::hertz_mindlin_contact(kGrainMu, kGrainNu, F * t, r, r);
    k.kn /= t;
    k.ks /= t;
    if (target == 5e6) {
      const rockphys::DemVelocities lit = particle_velocities(cv, kGrainMu, kGrainNu, 1.0).front();
      literal_vp = lit.vp_x;
      literal_a = std::cbrt(3 * F * r * (1 - kGrainNu) / (8 * kGrainMu)) / r;
      sphere_a = std::cbrt(3 * F * t * r * (1 - kGrainNu) / (8 * kGrainMu)) / r;
    }
    const double rho = cv.mass.front() / (p.width * p.height);
    // (3.20)-(3.21) are (3.14) with V = sqrt3/2 d^2 per disk: lambda + 2 mu = sqrt3/4 (3 kn + ks)
    const double vp_ref = std::sqrt(std::sqrt(3.0) / 4 * (3 * k.kn + k.ks) / rho);
    const double vs_ref = std::sqrt(std::sqrt(3.0) / 4 * (k.kn + k.ks) / rho);
    worst_vp = std::max(worst_vp, std::fabs(v.vp_x / vp_ref - 1));
    worst_vp = std::max(worst_vp, std::fabs(v.vp_z / vp_ref - 1));
    worst_vs = std::max(worst_vs, std::fabs(v.vs / vs_ref - 1));
    sig.push_back(sigma);
    vp.push_back(v.vp_x);
    vs.push_back(v.vs);
    tab.rows.push_back({fmt::format("{:.3f}", sigma / 1e6), fmt::format("{:.4g}", F), fmt::format("{:.2f}", v.vp_x),
                        fmt::format("{:.2f}", vp_ref), fmt::format("{:.2f}", v.vs), fmt::format("{:.2f}", vs_ref)});
  }
  // Tolerance: the cell settled to an unbalanced ratio of 1e-9, the contact forces equal to
  // ~1e-8, their cube roots to ~3e-9; what is left is the branch lengths' spread (d differs
  // between the contacts by the settling's residual): 1e-6.
  res.figures.push_back({"hexagonal: worst |Vp / closed form - 1| over 5-40 MPa (x and z)", worst_vp, 0.0, 1e-6,
                         Compare::at_most, "1"});
  res.figures.push_back({"hexagonal: worst |Vs / closed form - 1|", worst_vs, 0.0, 1e-6, Compare::at_most, "1"});
  const double n_vp = std::log(vp.back() / vp.front()) / std::log(sig.back() / sig.front());
  // 1/6 but for the lattice's own strain from 5 to 40 MPa, e = 35 MPa / (sqrt3 kn) = 2.3e-3 per
  // axis: d and so F / sigma fall by e (kn by e / 3), the density rises by 2 e, so ln Vp falls by
  // e / 6 + e = 2.7e-3 against the law, the exponent by 2.7e-3 / ln 8 = 1.3e-3: tolerance 2e-3.
  res.figures.push_back({"hexagonal: exponent of Vp in sigma (5 to 40 MPa)", n_vp, 1.0 / 6.0, 2e-3, Compare::absolute, "1"});
  res.tables.push_back(tab);
  res.notes.push_back(fmt::format("hexagonal at 5 MPa: a / R = {:.3f} with the sphere-equivalent slice (t = 2 R); the "
                                  "thesis's literal unit thickness (forces in N on 1 m disks) gives a / R = {:.2f}, "
                                  "beyond Hertz's half-space, and Vp = {:.1f} m/s against {:.0f}",
                                  sphere_a, literal_a, literal_vp, vp.front()));

  // 2. the random cell under uniaxial strain
  const RandomPacking cell = geomech::table_3_6_cell(120, 1);
  Model rnd = bonded_periodic(cell.disks, {0, cell.width, 0, cell.height});
  settle_statically(rnd, 1e-9);
  const double c_iso = 0.5 * (kKn + kKs);  // a rough secant stiffness for the steps
  load_to(rnd, 5e6, 5e6, c_iso, false);
  validation::Table t2{"random cell (Table 3.6 packing, Table 3.8 kn, ks): Hertz-Mindlin velocities under uniaxial strain",
                       {"sigma_zz MPa", "sigma_xx MPa", "Vp_z m/s", "Vp_x m/s", "Vs m/s", "active contacts"},
                       {}};
  validation::Plot plot{"hertz_mindlin_uniaxial", "Hertz-Mindlin update (3.49)-(3.52) on the random cell, uniaxial strain",
                        "sigma_zz (MPa)", "velocity (m/s)", {}};
  validation::Plot::Curve cz{"Vp along z (the load)", {}, {}}, cx{"Vp along x", {}, {}}, cs{"Vs", {}, {}};
  double ratio0 = 0, ratio1 = 0;
  for (double szz : {5e6, 10e6, 15e6, 20e6, 25e6, 30e6}) {
    load_to(rnd, 0, szz, c_iso, true);
    const CircleStress s = measure_cell_stress(rnd);
    const Periodic& p = rnd.periodic();
    const ControlVolumes cv = control_volume_contacts(rnd, p.x0, p.z0, p.width, p.height, 1, 1);
    const rockphys::DemVelocities v = particle_velocities(cv, kGrainMu, kGrainNu).front();
    if (ratio0 == 0) ratio0 = v.vp_z / v.vp_x;
    ratio1 = v.vp_z / v.vp_x;
    t2.rows.push_back({fmt::format("{:.2f}", s.szz / 1e6), fmt::format("{:.2f}", s.sxx / 1e6), fmt::format("{:.0f}", v.vp_z),
                       fmt::format("{:.0f}", v.vp_x), fmt::format("{:.0f}", v.vs), fmt::format("{}", v.active)});
    for (auto* c : {&cz, &cx, &cs}) c->x.push_back(s.szz / 1e6);
    cz.y.push_back(v.vp_z);
    cx.y.push_back(v.vp_x);
    cs.y.push_back(v.vs);
  }
  // Anisotropy from the load: Vp_z / Vp_x rises from the isotropic state (the cell's own
  // fabric sets its start) to 30 MPa axial, by at least 1 %.
  res.figures.push_back({"random cell: (Vp_z / Vp_x at 5 MPa isotropic) / (at 30 MPa axial), below 1", ratio0 / ratio1, 1.0,
                         0.99, Compare::at_most, "1"});
  res.tables.push_back(t2);
  plot.curves = {cz, cx, cs};
  res.plots.push_back(plot);
  res.notes.push_back(fmt::format("grains: mu {:.0f} GPa, nu {} (quartz); DEM kn {:.2g}, ks {:.2g} N/m; random cell {} disks, z {:.3f}",
                                  kGrainMu / 1e9, kGrainNu, kKn, kKs, cell.disks.size(), cell.coordination));
  return res;
}

}  // namespace fourd::apps
