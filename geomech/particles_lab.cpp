// Laboratory tests on the particle engine's bonded rock: see particles_lab.h.
#include "geomech/particles_lab.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <fmt/format.h>

#include "core/error.h"
#include "geomech/packing.h"
#include "geomech/particles.h"
#include "geomech/particles_measure.h"
#include "geomech/random_packing.h"

namespace fourd::geomech::particles {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt3 = 1.7320508075688772;

void check(const BondedRock& r, const LabOptions& o) {
  if (!(r.kn > 0) || !(r.ks >= 0) || !(r.friction >= 0) || !(r.density > 0))
    throw InputError(fmt::format("particle lab: kn = {:g} N/m, ks = {:g} N/m, friction {:g}, density {:g}: need kn > 0, ks >= 0, "
                                 "friction >= 0, density > 0",
                                 r.kn, r.ks, r.friction, r.density));
  if (!(r.tensile[0] > 0 && r.tensile[1] >= r.tensile[0] && r.shear[0] > 0 && r.shear[1] >= r.shear[0]))
    throw InputError(fmt::format("particle lab: bond strengths tensile [{:g}, {:g}] Pa, shear [{:g}, {:g}] Pa: need 0 < low <= high",
                                 r.tensile[0], r.tensile[1], r.shear[0], r.shear[1]));
  auto bad = [](const char* what, double v, const char* allowed) {
    throw InputError(fmt::format("particle lab: {} = {:g}: allowed {}", what, v, allowed));
  };
  if (!(o.radius > 0)) bad("radius", o.radius, "> 0 m");
  if (o.columns < 4) bad("columns", static_cast<double>(o.columns), ">= 4");
  if (o.rows < 4) bad("rows", static_cast<double>(o.rows), ">= 4");
  if (o.brazilian_diameter < 6) bad("brazilian_diameter", static_cast<double>(o.brazilian_diameter), ">= 6 disk diameters");
  if (!(o.strain_step >= 0)) bad("strain_step", o.strain_step, ">= 0 (0: the default)");
  if (!(o.tolerance > 0)) bad("tolerance", o.tolerance, "> 0");
  if (o.max_cycles_per_step < 10) bad("max_cycles_per_step", static_cast<double>(o.max_cycles_per_step), ">= 10");
  if (o.max_steps < 2) bad("max_steps", static_cast<double>(o.max_steps), ">= 2");
  if (!(o.stop_fraction > 0 && o.stop_fraction < 1)) bad("stop_fraction", o.stop_fraction, "in (0, 1)");
  if (!(o.failure_fraction > 0 && o.failure_fraction <= 1)) bad("failure_fraction", o.failure_fraction, "in (0, 1]");
}

// The engine's bonded rock on `disks` (all of radius R) with the walls given; set up, bonded,
// strengths drawn, masses scaled for dt = 1.
Model bonded_model(const BondedRock& rock, const std::vector<Disk>& disks, double R, const std::vector<Wall>& walls,
                   const Periodic& periodic = {}) {
  Model m;
  const std::uint16_t mat = m.add_material({0.5 * rock.kn, 0.5 * rock.ks, rock.friction, rock.density});
  BondType b;
  b.kind = BondKind::parallel;
  b.radius_factor = 1;
  b.kn = 0.5 * rock.kn / (2 * R);
  b.ks = 0.5 * rock.ks / (2 * R);
  b.tensile_strength = b.shear_strength_pb = std::numeric_limits<double>::infinity();
  const std::uint16_t type = m.add_bond_type(b);
  for (const Disk& d : disks) m.add_disk(d.x, d.z, d.r, mat);
  for (const Wall& w : walls) m.add_wall(w);
  Options opt;
  opt.dt = 1;
  opt.local_damping = 0.7;
  m.set_options(opt);
  if (periodic.width > 0) m.set_periodic(periodic);
  m.finish_setup();
  m.install_bonds(type, 1e-9 * R);
  std::mt19937_64 gen(rock.seed);
  auto unit = [&gen] { return static_cast<double>(gen() >> 11) * (1.0 / 9007199254740992.0); };
  for (std::size_t k = 0; k < m.n_pairs(); ++k) {
    if (m.pair(k).bond != BondKind::parallel) continue;
    const double ut = unit(), us = unit();
    m.set_bond_strengths(k, rock.tensile[0] + ut * (rock.tensile[1] - rock.tensile[0]),
                         rock.shear[0] + us * (rock.shear[1] - rock.shear[0]));
  }
  m.scale_masses(1.0);
  return m;
}

// Relaxes until the unbalanced-force ratio is below tol (and done() holds) or max cycles ran.
template <class Done>
long relax(Model& m, double tol, long max_cycles, Done done) {
  long c = 0;
  while (c < max_cycles) {
    m.cycle(25);
    c += 25;
    if (m.unbalanced_ratio() < tol && done()) break;
  }
  return c;
}

void count_breaks(const Model& m, LabCurve& out) {
  out.tensile_breaks = out.shear_breaks = 0;
  out.crack_x.clear(), out.crack_z.clear(), out.crack_mode.clear();
  for (const BrokenBond& b : m.broken_bonds()) {
    (b.mode == 1 ? out.tensile_breaks : out.shear_breaks) += 1;
    out.crack_x.push_back(b.x), out.crack_z.push_back(b.z), out.crack_mode.push_back(b.mode);
  }
}

double default_step(const BondedRock& rock, const LabOptions& o) {
  // the strain at which a bond along the load reaches its mean tensile strength: stretch
  // sigma_c / kn_b over the spacing 2 R, kn_b 2 R = kn / 2
  return o.strain_step > 0 ? o.strain_step : 0.5 * (rock.tensile[0] + rock.tensile[1]) / (0.5 * rock.kn) / 25;
}

// Records an increment; true once the test has fallen below stop_fraction of its peak.
bool record(LabCurve& out, double strain, double stress, const LabOptions& o) {
  out.strain.push_back(strain);
  out.stress.push_back(stress);
  out.broken.push_back(out.tensile_breaks + out.shear_breaks);
  if (stress > out.peak) {
    out.peak = stress;
    out.peak_strain = strain;
  }
  const long broken = out.tensile_breaks + out.shear_breaks;
  if (static_cast<double>(broken) > o.failure_fraction * static_cast<double>(out.bonds)) {
    out.failed = true;
    return true;
  }
  return out.peak > 0 && stress < o.stop_fraction * out.peak && broken > 0;
}

}  // namespace

HexagonalStiffness hexagonal_stiffness(double E, double nu, double rho) {
  if (!(E > 0) || !(nu > -1 && nu <= 0.25) || !(rho > 0))
    throw InputError(fmt::format("hexagonal packing stiffness: E = {:g} Pa, nu = {:g}, rho = {:g} kg/m^3: need E > 0, nu in (-1, "
                                 "0.25] (ks >= 0; the packing's Vp/Vs <= sqrt3), rho > 0",
                                 E, nu, rho));
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  const double f = kSqrt3 / 4;
  const double porosity = 1 - kPi / (2 * kSqrt3);  // (3.19)
  return {(lambda + mu) / (2 * f), (mu - lambda) / (2 * f), rho / (1 - porosity)};
}

LabCurve biaxial_strength_test(const BondedRock& rock, double confinement, const LabOptions& o) {
  check(rock, o);
  if (!(confinement >= 0)) throw InputError(fmt::format("biaxial test: confinement {:g} Pa: must be >= 0", confinement));
  const double R = o.radius;
  const long rows = o.rows + (o.rows % 2);  // even: the lattice repeats in z
  const std::vector<Disk> disks = hexagonal_packing(static_cast<std::size_t>(o.columns), static_cast<std::size_t>(rows), R, 0, 0);
  Model m = bonded_model(rock, disks, R, {}, Periodic{0, 2 * R * static_cast<double>(o.columns), 0, kSqrt3 * R * static_cast<double>(rows), 0});
  LabCurve out;
  out.test = "biaxial";
  out.confinement = confinement;
  out.centre_x = R * static_cast<double>(o.columns), out.centre_z = 0.5 * kSqrt3 * R * static_cast<double>(rows);
  out.disks = static_cast<long>(m.n_disks());
  out.bonds = m.n_bonds();
  // stress control by affine strain steps of the cell: the error over the lattice's C11
  // (3.15)-(3.17) with half the gain, every 25 cycles
  const double c11 = kSqrt3 / 4 * (3 * rock.kn + rock.ks);
  const double de = default_step(rock, o);
  auto servo = [&](bool axial_too) {
    const CircleStress st = measure_cell_stress(m);
    const double ex = std::clamp(0.5 * (st.sxx - confinement) / c11, -0.2 * de, 0.2 * de);
    const double ez = axial_too ? std::clamp(0.5 * (st.szz - confinement) / c11, -0.2 * de, 0.2 * de) : 0.0;
    m.strain_affinely(ex, ez, 0);
    return st;
  };
  auto settled = [&](const CircleStress& st, bool axial_too, double scale) {
    return m.unbalanced_ratio() < o.tolerance && std::fabs(st.sxx - confinement) <= 1e-3 * scale &&
           (!axial_too || std::fabs(st.szz - confinement) <= 1e-3 * scale);
  };
  if (confinement > 0) {
    // isotropic confinement first
    for (long c = 0; c < 400000; c += 25) {
      m.cycle(25);
      out.cycles += 25;
      const CircleStress st = servo(true);
      if (settled(st, true, confinement)) break;
    }
  }
  double strain = 0;
  for (long s = 0; s < o.max_steps; ++s) {
    // the axial strain step; the servo then brings the sides back to the confinement
    m.strain_affinely(0, -de, 0);
    strain += de;
    CircleStress st;
    for (long c = 0; c < o.max_cycles_per_step; c += 25) {
      m.cycle(25);
      out.cycles += 25;
      st = servo(false);
      if (settled(st, false, std::max(confinement, std::fabs(st.szz)))) break;
    }
    count_breaks(m, out);
    if (record(out, strain, st.szz, o)) {
      out.stopped_after_peak = true;
      break;
    }
  }
  return out;
}

LabCurve brazilian_test(const BondedRock& rock, const LabOptions& o) {
  check(rock, o);
  const double R = o.radius, Rs = static_cast<double>(o.brazilian_diameter) * R;
  const std::size_t cols = static_cast<std::size_t>(o.brazilian_diameter) + 2;
  const std::size_t rows = static_cast<std::size_t>(std::ceil(2 * Rs / (kSqrt3 * R))) + 3;
  const std::vector<Disk> all = hexagonal_packing(cols, rows, R, 0, 0);
  // the centre on a disk of the middle row, so the sample is symmetric about both axes
  const std::size_t mid_row = rows / 2;
  double cx = 0, cz = 0;
  for (const Disk& d : all)
    if (static_cast<std::size_t>(d.row) == mid_row && static_cast<std::size_t>(d.column) == cols / 2) cx = d.x, cz = d.z;
  std::vector<Disk> disks;
  for (const Disk& d : all)
    if (std::hypot(d.x - cx, d.z - cz) <= Rs - R + 1e-9 * R) disks.push_back(d);
  double z_lo = 1e300, z_hi = -1e300;
  for (const Disk& d : disks) z_lo = std::min(z_lo, d.z - d.r), z_hi = std::max(z_hi, d.z + d.r);
  std::vector<Wall> walls(2);
  for (Wall& w : walls) w.kn = rock.kn, w.axis = Wall::Axis::z, w.length = 2 * Rs;
  walls[0].position = z_lo, walls[0].side = 1;
  walls[1].position = z_hi, walls[1].side = -1;
  Model m = bonded_model(rock, disks, R, walls);
  Periodic origin;  // not periodic: only the origin about which strain_affinely scales
  origin.x0 = cx, origin.z0 = cz;
  m.set_periodic(origin);
  LabCurve out;
  out.test = "brazilian";
  out.centre_x = cx, out.centre_z = cz;
  out.disks = static_cast<long>(m.n_disks());
  out.bonds = m.n_bonds();
  const double de = default_step(rock, o);
  const double gap0 = z_hi - z_lo;
  for (long s = 0; s < o.max_steps; ++s) {
    // both platens close by de R_s, the disks with them (about the centre)
    const double gap = m.walls()[1].position - m.walls()[0].position;
    const double e = 2 * de * Rs / gap;
    m.strain_affinely(0, -e, 0);
    m.walls()[0].position += 0.5 * e * gap;
    m.walls()[1].position -= 0.5 * e * gap;
    out.cycles += relax(m, o.tolerance, o.max_cycles_per_step, [] { return true; });
    count_breaks(m, out);
    const double force = 0.5 * (m.walls()[0].force + m.walls()[1].force);
    const double strain = (gap0 - (m.walls()[1].position - m.walls()[0].position)) / gap0;
    if (record(out, strain, force / (kPi * Rs), o)) {  // (3.48)
      out.stopped_after_peak = true;
      break;
    }
  }
  return out;
}

MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& s3, const std::vector<double>& s1) {
  const std::size_t n = s3.size();
  if (n != s1.size() || n < 2) throw InputError("Mohr-Coulomb fit: needs sigma_3 and sigma_1 of at least two tests, as many of each");
  double m3 = 0, m1 = 0;
  for (std::size_t k = 0; k < n; ++k) m3 += s3[k], m1 += s1[k];
  m3 /= static_cast<double>(n), m1 /= static_cast<double>(n);
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k) sxx += (s3[k] - m3) * (s3[k] - m3), sxy += (s3[k] - m3) * (s1[k] - m1);
  if (!(sxx > 0)) throw InputError("Mohr-Coulomb fit: the tests' confinements must differ");
  MohrCoulombFit f;
  f.slope = sxy / sxx;
  f.ucs = m1 - f.slope * m3;
  for (std::size_t k = 0; k < n; ++k) f.worst_residual = std::max(f.worst_residual, std::fabs(s1[k] - f.ucs - f.slope * s3[k]));
  const double q = std::max(1.0, f.slope);
  const double sin_phi = (q - 1) / (q + 1);
  f.friction_angle = std::asin(sin_phi);
  f.cohesion = f.ucs * (1 - sin_phi) / (2 * std::cos(f.friction_angle));
  return f;
}

namespace {

LooseElasticPoint loose_point(const RandomPacking& cell, double kn, double ks, double tolerance) {
  const Model m = bonded_packing(cell.disks, {kn, ks, 0.5, 2650.0}, {0, cell.width, 0, cell.height}, 0.0);
  const RelaxedStiffness r = cell_relaxed_stiffness(m, 1e-4, tolerance);
  const double c11 = r.c[0][0], c22 = r.c[1][1], c12 = 0.5 * (r.c[0][1] + r.c[1][0]);
  return {ks / kn, 0.5 * (c22 - c12 * c12 / c11 + c11 - c12 * c12 / c22), 0.5 * (c12 / c11 + c12 / c22)};
}

}  // namespace

LoosePackingCalibration calibrate_loose_packing(double E, double nu, const LoosePackingOptions& o) {
  if (!(E > 0) || !(nu > -1 && nu < 1))
    throw InputError(fmt::format("loose packing calibration: E = {:g} Pa, nu = {:g}: need E > 0, nu in (-1, 1)", E, nu));
  if (o.ratios.size() < 2) throw InputError("loose packing calibration: at least two ks / kn ratios to fit (3.47)");
  for (double r : o.ratios)
    if (!(r > 0 && r <= 10)) throw InputError(fmt::format("loose packing calibration: ks / kn = {:g}: allowed (0, 10]", r));
  RandomPackingSpec spec;
  spec.n_disks = o.disks;
  spec.width = spec.height = std::sqrt(static_cast<double>(o.disks) / 120.0);  // m; E does not depend on the size
  spec.radius_ratio = o.radius_ratio;
  spec.friction = o.packing_friction;
  spec.kn = 1e10;
  spec.ks = 0.5e10;
  spec.seed = o.seed;
  const RandomPacking cell = random_packing(spec);
  LoosePackingCalibration out;
  out.porosity = cell.porosity, out.coordination = cell.coordination;
  out.disks = static_cast<long>(cell.disks.size()), out.rattlers = cell.rattlers;
  out.kn_trial = 1e10;
  for (double r : o.ratios) out.points.push_back(loose_point(cell, out.kn_trial, r * out.kn_trial, o.tolerance));
  // (3.47) by least squares in ln(ks / kn)
  double mx = 0, my = 0;
  for (const auto& p : out.points) mx += std::log(p.ks_kn), my += p.nu;
  mx /= static_cast<double>(out.points.size()), my /= static_cast<double>(out.points.size());
  double sxx = 0, sxy = 0;
  for (const auto& p : out.points) sxx += (std::log(p.ks_kn) - mx) * (std::log(p.ks_kn) - mx), sxy += (std::log(p.ks_kn) - mx) * (p.nu - my);
  if (!(sxx > 0)) throw InputError("loose packing calibration: the ks / kn ratios must differ");
  out.A = sxy / sxx;
  out.B = my - out.A * mx;
  for (const auto& p : out.points) out.worst = std::max(out.worst, std::fabs(p.nu - out.A * std::log(p.ks_kn) - out.B));
  if (out.A == 0) throw NumericalError("loose packing calibration: nu does not change with ks / kn (A = 0): (3.47) cannot be inverted");
  // the target's ks / kn: the fit's, refined between the two tested ratios whose nu brackets the
  // target (nu and E linear in ln(ks / kn) there; the fit's residual is up to a few 1e-2 over the
  // whole range); clamped to the tested range
  std::vector<LooseElasticPoint> sorted = out.points;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.ks_kn < b.ks_kn; });
  double r = std::exp((nu - out.B) / out.A);
  std::size_t k = 0;
  bool bracketed = false;
  for (std::size_t q = 0; q + 1 < sorted.size(); ++q)
    if ((sorted[q].nu - nu) * (sorted[q + 1].nu - nu) <= 0) {
      k = q, bracketed = true;
      break;
    }
  if (bracketed) {
    const double f = (nu - sorted[k].nu) / (sorted[k + 1].nu - sorted[k].nu);
    r = std::exp((1 - f) * std::log(sorted[k].ks_kn) + f * std::log(sorted[k + 1].ks_kn));
  } else {
    out.clamped = true;
    r = std::clamp(r, sorted.front().ks_kn, sorted.back().ks_kn);
    k = r <= sorted.front().ks_kn ? 0 : sorted.size() - 2;
  }
  out.ks_kn = r;
  const double t = (std::log(r) - std::log(sorted[k].ks_kn)) / (std::log(sorted[k + 1].ks_kn) - std::log(sorted[k].ks_kn));
  const double e_per_kn = ((1 - t) * sorted[k].E + t * sorted[k + 1].E) / out.kn_trial;
  out.kn = E / e_per_kn;
  out.ks = r * out.kn;
  const LooseElasticPoint check = loose_point(cell, out.kn, out.ks, o.tolerance);
  out.E = check.E, out.nu = check.nu;
  return out;
}

}  // namespace fourd::geomech::particles
