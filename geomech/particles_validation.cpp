// Validation cases of the particle DEM (geomech/particles.h), registered in
// geomech::validation_cases() (fourd validate particles.).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "geomech/packing.h"
#include "geomech/particles.h"
#include "geomech/particles_measure.h"
#include "geomech/validation.h"

namespace fourd::geomech {

namespace {

// Thesis §1.2.3, Fig 1.4: disks of radius 1 m touching on the x axis, B fixed, kn = 1e9 N/m,
// ks = 0, F_x = 1e6 N/m on A; density 1000 kg/m^3 (not given: it sets only the time scale),
// dt = half the critical step. Returns u_x(A) per cycle.
std::vector<double> fig_1_4_history(double alpha, long cycles) {
  using namespace particles;
  Model m;
  const auto mat = m.add_material({1e9, 0.0, 0.5, 1000.0});
  m.add_disk(0, 0, 1, mat);
  m.add_disk(2, 0, 1, mat);
  Options o;
  o.dt = 1;
  o.local_damping = alpha;
  m.set_options(o);
  m.finish_setup();
  m.fixity()[1] = fix_x | fix_z | fix_rotation;
  m.fx_external()[0] = 1e6;
  o.dt = 0.5 * m.critical_timestep();
  m.set_options(o);
  std::vector<double> u;
  u.reserve(static_cast<std::size_t>(cycles));
  for (long c = 0; c < cycles; ++c) {
    m.cycle(1);
    u.push_back(m.x()[0]);
  }
  return u;
}

long settling_cycles(const std::vector<double>& u, double target, double band) {
  long last = 0;
  for (std::size_t c = 0; c < u.size(); ++c)
    if (std::fabs(u[c] - target) > band) last = static_cast<long>(c) + 1;
  return last;
}

}  // namespace

validation::Result particles_damping_fig_1_4() {
  using validation::Compare;
  validation::Result res;
  const double u_static = 1e6 / 1e9;
  const long cycles = 2000;
  const auto u0 = fig_1_4_history(0.0, cycles), u4 = fig_1_4_history(0.4, cycles), u7 = fig_1_4_history(0.7, cycles);
  res.figures.push_back({"alpha 0.7: u_x after 2000 cycles", u7.back(), u_static, 1e-9, Compare::relative, "m"});
  res.figures.push_back({"alpha 0.4: u_x after 2000 cycles", u4.back(), u_static, 1e-9, Compare::relative, "m"});
  const long s4 = settling_cycles(u4, u_static, 0.01 * u_static), s7 = settling_cycles(u7, u_static, 0.01 * u_static);
  // alpha 0.7 settles (within 1 % for good) no later than alpha 0.4: the thesis's reason for 0.7.
  res.figures.push_back({"cycles to settle within 1 %: alpha 0.7, at most those of alpha 0.4", static_cast<double>(s7), 0.0,
                         static_cast<double>(s4), Compare::at_most, "cycles"});
  // Undamped the oscillation never decays: it swings between 0 and 2 u over the last periods.
  const double hi = *std::max_element(u0.end() - 60, u0.end()), lo = *std::min_element(u0.end() - 60, u0.end());
  res.figures.push_back({"alpha 0: swing (max - min) over the last 60 cycles", hi - lo, 2.0 * u_static, 0.05,
                         Compare::relative, "m"});
  validation::Table t{"u_x of disk A (m) against cycles (omega dt = 1)", {"cycle", "alpha 0", "alpha 0.4", "alpha 0.7"}, {}};
  for (long c : {1L, 2L, 3L, 5L, 10L, 20L, 40L, 80L, 160L, 2000L}) {
    const std::size_t k = static_cast<std::size_t>(c - 1);
    t.rows.push_back({fmt::format("{}", c), fmt::format("{:.6e}", u0[k]), fmt::format("{:.6e}", u4[k]),
                      fmt::format("{:.6e}", u7[k])});
  }
  res.tables.push_back(t);
  res.notes.push_back(fmt::format("settling within 1 %: alpha 0.4 after {} cycles, alpha 0.7 after {}", s4, s7));
  return res;
}

}  // namespace fourd::geomech

namespace fourd::geomech {

namespace {

struct BiaxialOutcome {
  double E = 0, nu = 0;                 // plane stress, from the circle's stress and strain
  double E_wall = 0, nu_wall = 0;       // from the wall's stress and the circle's strain
  double E_error = 0, nu_error = 0;     // standard errors of E and nu over the circles
  double sigma_wall = 0, sigma_circle = 0;
  double sxx_circle = 0;
  long cycles = 0, disks_in_circle = 0;
  double unbalanced = 0;
};

// An unconfined (plane-stress) biaxial test on a bonded sample (thesis §3.3.1.2.1, §3.3.2.2):
// frictionless rigid floor, a servo-controlled top wall at the axial stress `sigma` (Pa), free
// sides; unbreakable contact bonds (the thesis's "high contact bond strength"); statics by
// density scaling (dt = 1) and local damping 0.7 until the unbalanced-force ratio is below
// 1e-7 and the wall within 1e-6 of its target. E and nu from the stress (3.11) and the best-fit
// strain in circles around its centre, by the plane-stress compliance (sigma_xx need not
// vanish exactly there).
BiaxialOutcome biaxial(const std::vector<particles::Disk>& disks, double width, double height, double kn, double ks,
                       double sigma) {
  using namespace particles;
  Model m;
  const auto mat = m.add_material({kn, ks, 0.5, 2630.0});
  BondType cb;
  cb.kind = BondKind::contact;
  cb.normal_strength = cb.shear_strength = 1e300;
  const auto bond = m.add_bond_type(cb);
  for (const Disk& d : disks) m.add_disk(d.x, d.z, d.r, mat);
  Wall floor, top;
  floor.axis = top.axis = Wall::Axis::z;
  floor.kn = top.kn = kn;
  floor.position = height;
  floor.side = -1;
  top.position = 0;
  top.side = 1;
  top.servo_target = sigma;
  top.length = width;
  top.servo_alpha = 0.2;
  m.add_wall(floor);
  m.add_wall(top);
  Options o;
  o.dt = 1;
  o.local_damping = 0.7;
  m.set_options(o);
  m.finish_setup();
  m.install_bonds(bond);
  m.scale_masses(1.0);
  const std::vector<double> x_ref = m.x(), z_ref = m.z();
  BiaxialOutcome out;
  for (long c = 0; c < 400'000; c += 500) {
    m.cycle(500);
    out.cycles = c + 500;
    const double s_wall = m.walls()[1].force / width;
    if (m.unbalanced_ratio() < 1e-7 && std::fabs(s_wall - sigma) < 1e-6 * sigma) break;
  }
  out.unbalanced = m.unbalanced_ratio();
  out.sigma_wall = m.walls()[1].force / width;
  // Five concentric measurement circles (0.2 to 0.4 of the smaller side): a circle samples a
  // lattice's disks and contacts unevenly near its rim (for two disk sizes by up to +-0.3 %
  // here), so E and nu are their mean, with the standard error of that mean.
  std::vector<double> Es, nus;
  CircleStress s;
  for (double f : {0.2, 0.25, 0.3, 0.35, 0.4}) {
    const Circle circle{0.5 * width, 0.5 * height, f * std::min(width, height)};
    s = measure_stress(m, circle);
    const CircleStrain e = measure_strain(m, x_ref, z_ref, circle);
    // Plane-stress compliance, strains compression positive.
    const double szz = s.szz, sxx = s.sxx, ezz = -e.ezz, exx = -e.exx;
    const double E = (szz * szz - sxx * sxx) / (szz * ezz - sxx * exx);
    Es.push_back(E);
    nus.push_back((sxx - E * exx) / szz);
    if (f == 0.3) {
      // The whole sample: the wall's load over the fitted strain (free sides: uniaxial stress on
      // average).
      out.E_wall = out.sigma_wall / ezz;
      out.nu_wall = -exx / ezz;
      out.sigma_circle = s.szz;
      out.sxx_circle = s.sxx;
      out.disks_in_circle = e.n_disks;
    }
  }
  auto mean_and_error = [](const std::vector<double>& v, double& mean, double& error) {
    mean = 0;
    for (double a : v) mean += a;
    mean /= static_cast<double>(v.size());
    double var = 0;
    for (double a : v) var += (a - mean) * (a - mean);
    error = std::sqrt(var / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  };
  mean_and_error(Es, out.E, out.E_error);
  mean_and_error(nus, out.nu, out.nu_error);
  return out;
}

void biaxial_figures(validation::Result& res, const BiaxialOutcome& b, double E_ref, double nu_ref, const char* eqs) {
  using validation::Compare;
  // Tolerance: the lattice's interior deforms affinely (every disk is a centre of symmetry), so
  // the analytic relations hold there exactly; what is left is the geometric nonlinearity of the
  // finite strain (~1e-4 at 10 MPa), the relaxation residual, and the circles' sampling: 1e-3
  // or three standard errors of the mean over the circles, whichever is larger.
  const double tol_E = std::max(1e-3, 3 * b.E_error / b.E), tol_nu = std::max(1e-3, 3 * b.nu_error / b.nu);
  res.figures.push_back({fmt::format("E (plane stress) in the interior against {}", eqs), b.E / 1e9, E_ref / 1e9, tol_E,
                         Compare::relative, "GPa"});
  res.figures.push_back({fmt::format("nu (plane stress) in the interior against {}", eqs), b.nu, nu_ref, tol_nu,
                         Compare::relative, "1"});
  res.notes.push_back(fmt::format("over five circles: E standard error {:.2g} %, nu {:.2g} %", 100 * b.E_error / b.E,
                                  100 * b.nu_error / b.nu));
  res.notes.push_back(fmt::format("{} cycles, unbalanced-force ratio {:.2g}, {} disks in the circle; there sigma_zz = {:.4g} MPa "
                                  "against the wall's {:.4g} MPa and sigma_xx = {:.3g} MPa (the free edges' boundary layer)",
                                  b.cycles, b.unbalanced, b.disks_in_circle, b.sigma_circle / 1e6, b.sigma_wall / 1e6,
                                  b.sxx_circle / 1e6));
  res.notes.push_back(fmt::format("the whole sample (wall load over the fitted strain): E = {:.4g} GPa, nu = {:.4g}", b.E_wall / 1e9,
                                  b.nu_wall));
}

}  // namespace

// Table 3.2: hexagonal packing, kn = 8.8e10 N/m, ks = 4.4e10 N/m: E = 130.6 GPa, nu = 0.1428
// by (3.22)-(3.23); the thesis's PFC2D biaxial test gave 130.3 GPa and 0.1426. A 60 x 35 disk
// sample (the thesis: 60 x 30 mm of 1 mm disks).
validation::Result particles_biaxial_hexagonal() {
  using validation::Compare;
  const double kn = 8.8e10, ks = 4.4e10, r = 0.5e-3;
  auto run = [&](std::size_t ncol, std::size_t nrow) {
    return biaxial(particles::hexagonal_packing(ncol, nrow, r), 2.0 * ncol * r, 2 * r + (nrow - 1) * r * std::sqrt(3.0), kn, ks,
                   10e6);
  };
  const BiaxialOutcome b = run(60, 35), fine = run(120, 70);
  // (3.22)-(3.23), written out here: geomech does not depend on rockphys (DESIGN.md), whose
  // dem_hexagonal() gives the same.
  const double E_ref = 2.0 * std::sqrt(3.0) * kn * (kn + ks) / (3 * kn + ks), nu_ref = (kn - ks) / (3 * kn + ks);
  validation::Result res;
  biaxial_figures(res, b, E_ref, nu_ref, "(3.22)-(3.23)");
  // The whole sample is softer than its interior by a boundary layer along the free edges and
  // the walls a few disks wide: its share falls as 1 / size. Measured order of the sample's
  // E and nu errors from 60 x 35 to 120 x 70 disks: 1 within 0.3.
  const double eE = std::fabs(b.E_wall / E_ref - 1), eE2 = std::fabs(fine.E_wall / E_ref - 1);
  const double en = std::fabs(b.nu_wall / nu_ref - 1), en2 = std::fabs(fine.nu_wall / nu_ref - 1);
  res.figures.push_back({"order of the whole sample's E error in its size (60 -> 120 disks wide)", std::log2(eE / eE2), 1.0, 0.3,
                         Compare::absolute, "1"});
  res.figures.push_back({"order of the whole sample's nu error in its size", std::log2(en / en2), 1.0, 0.3, Compare::absolute, "1"});
  res.notes.push_back(fmt::format("whole sample E error {:.3g} % at 60 x 35 disks, {:.3g} % at 120 x 70; nu {:.3g} %, {:.3g} %",
                                  100 * (b.E_wall / E_ref - 1), 100 * (fine.E_wall / E_ref - 1), 100 * (b.nu_wall / nu_ref - 1),
                                  100 * (fine.nu_wall / nu_ref - 1)));
  res.notes.push_back("thesis Table 3.2: analytical 130.6 GPa, 0.1428; PFC2D biaxial 130.3 GPa, 0.1426");
  return res;
}

// Table 3.5: the square packing with centre disks (Fig 3.10b), the same kn, ks: E = 150.8 GPa,
// nu = 0.1428 by (3.30)-(3.31); PFC2D 150.3 GPa and 0.1425. 60 x 30 squares.
validation::Result particles_biaxial_square() {
  const double kn = 8.8e10, ks = 4.4e10, r = 0.5e-3;
  const auto disks = particles::square_centred_packing(61, 31, r);
  const double width = 122 * r, height = 62 * r;
  const BiaxialOutcome b = biaxial(disks, width, height, kn, ks, 10e6);
  const double E_ref = 4.0 * kn * (kn + ks) / (3 * kn + ks), nu_ref = (kn - ks) / (3 * kn + ks);  // (3.30)-(3.31)
  validation::Result res;
  biaxial_figures(res, b, E_ref, nu_ref, "(3.30)-(3.31)");
  res.notes.push_back("thesis Table 3.5: analytical 150.8 GPa, 0.1428; PFC2D biaxial 150.3 GPa, 0.1425");
  return res;
}

}  // namespace fourd::geomech
