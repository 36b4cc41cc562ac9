#include "geomech/particles_measure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace fourd::geomech::particles {

namespace {
constexpr double pi = 3.14159265358979323846;

bool inside(const Circle& c, double x, double z) {
  const double dx = x - c.x, dz = z - c.z;
  return dx * dx + dz * dz < c.radius * c.radius;
}
}  // namespace

namespace {
// x - sin x without cancellation at small x.
double x_minus_sin(double x) {
  if (std::fabs(x) < 0.1) {
    const double x2 = x * x;
    return x * x2 * (1.0 / 6 - x2 * (1.0 / 120 - x2 / 5040));
  }
  return x - std::sin(x);
}
// Area of the part of a circle of radius R beyond a chord at signed distance h from its centre,
// given R - h (passed factorised by the caller, so that a thin segment keeps its digits):
// R^2 (2a - sin 2a) / 2 with a = atan2(sqrt(R^2 - h^2), h).
double segment(double R, double h, double R_minus_h) {
  const double s = std::sqrt(std::max(0.0, R_minus_h * (R + h)));
  const double a = std::atan2(s, h);
  return 0.5 * R * R * x_minus_sin(2 * a);
}
}  // namespace

// The lens is the circle's segment beyond the common chord plus the disk's segment beyond it;
// the chord lies at h1 = (d^2 + rho^2 - r^2) / (2 d) from the circle's centre and h2 = d - h1 from
// the disk's, with rho - h1 = (r - d + rho)(r + d - rho) / (2 d) and r - h2 = (rho - d + r)(rho + d - r) / (2 d).
double disk_circle_overlap(double r, double d, double rho) {
  if (d >= rho + r) return 0.0;
  if (d <= rho - r) return pi * r * r;
  if (d <= r - rho) return pi * rho * rho;
  const double h1 = (d * d + rho * rho - r * r) / (2 * d), h2 = d - h1;
  const double rho_minus_h1 = (r - d + rho) * (r + d - rho) / (2 * d);
  const double r_minus_h2 = (rho - d + r) * (rho + d - r) / (2 * d);
  return segment(rho, h1, rho_minus_h1) + segment(r, h2, r_minus_h2);
}

CircleStress measure_stress(const Model& m, const Circle& c) {
  if (!(c.radius > 0)) throw InputError(fmt::format("measurement circle: radius = {} m: must be > 0", c.radius));
  const std::size_t n = m.n_disks();
  const auto &x = m.x(), &z = m.z(), &r = m.radius();
  std::vector<char> in(n, 0);
  double disk_area = 0, solid = 0;
  long n_in = 0;
  for (std::size_t p = 0; p < n; ++p) {
    solid += disk_circle_overlap(r[p], std::hypot(x[p] - c.x, z[p] - c.z), c.radius);
    if (inside(c, x[p], z[p])) {
      in[p] = 1;
      ++n_in;
      disk_area += pi * r[p] * r[p];
    }
  }
  if (n_in == 0)
    throw InputError(fmt::format("measurement circle at ({}, {}) m, radius {} m holds no disk centre", c.x, c.z, c.radius));
  // sum_p sum_c r_pc (x) F_pc (tension-positive sign before the minus below)
  double s[2][2] = {{0, 0}, {0, 0}};
  long contacts = 0;
  for (std::size_t k = 0; k < m.n_pairs(); ++k) {
    const Model::PairView v = m.pair(k);
    if (!v.touching || !(in[v.i] || in[v.j])) continue;
    const auto f = m.pair_force(k);  // on j
    const double un = r[v.i] + r[v.j] - v.d;
    if (in[v.i]) {  // r from i to the contact point, force on i = -f
      const double ri = r[v.i] - 0.5 * un;
      const double rx = ri * v.nx, rz = ri * v.nz;
      s[0][0] -= rx * f[0];
      s[0][1] -= rx * f[1];
      s[1][0] -= rz * f[0];
      s[1][1] -= rz * f[1];
      ++contacts;
    }
    if (in[v.j]) {  // r from j to the contact point = -(R_j') n, force on j = f
      const double rj = r[v.j] - 0.5 * un;
      const double rx = -rj * v.nx, rz = -rj * v.nz;
      s[0][0] += rx * f[0];
      s[0][1] += rx * f[1];
      s[1][0] += rz * f[0];
      s[1][1] += rz * f[1];
      ++contacts;
    }
  }
  for (const Wall& w : m.walls()) {
    for (std::size_t p = 0; p < n; ++p) {
      if (!in[p]) continue;
      const double coord = w.axis == Wall::Axis::x ? x[p] : z[p];
      const double ov = r[p] - w.side * (coord - w.position);
      if (ov <= 0) continue;
      const double f = w.kn * ov * w.side;              // on the disk, along the wall's axis
      const double arm = -w.side * (r[p] - 0.5 * ov);  // centre to the contact point along the axis
      if (w.axis == Wall::Axis::x) s[0][0] += arm * f;
      else s[1][1] += arm * f;
      ++contacts;
    }
  }
  const double area = pi * c.radius * c.radius;
  const double porosity = 1.0 - solid / area;
  const double scale = -(1.0 - porosity) / disk_area;  // compression positive
  CircleStress out;
  out.sxx = scale * s[0][0];
  out.szz = scale * s[1][1];
  out.sxz = scale * 0.5 * (s[0][1] + s[1][0]);
  out.porosity = porosity;
  out.coordination = static_cast<double>(contacts) / static_cast<double>(n_in);
  out.n_disks = n_in;
  return out;
}

namespace {
double cell_area(const Model& m, const char* what) {
  const Periodic& p = m.periodic();
  if (!(p.width > 0 && p.height > 0))
    throw InputError(fmt::format("{}: the model must be periodic in x and z (width {} m, height {} m)", what, p.width,
                                 p.height));
  return p.width * p.height;
}
}  // namespace

CircleStress measure_cell_stress(const Model& m) {
  const double area = cell_area(m, "measure_cell_stress");
  double s[2][2] = {{0, 0}, {0, 0}};
  long contacts = 0;
  for (std::size_t k = 0; k < m.n_pairs(); ++k) {
    const Model::PairView v = m.pair(k);
    if (!v.touching) continue;
    const auto f = m.pair_force(k);
    const double lx = v.d * v.nx, lz = v.d * v.nz;
    s[0][0] += f[0] * lx;
    s[0][1] += f[0] * lz;
    s[1][0] += f[1] * lx;
    s[1][1] += f[1] * lz;
    ++contacts;
  }
  double solid = 0;
  for (double r : m.radius()) solid += pi * r * r;
  CircleStress out;
  out.sxx = s[0][0] / area;
  out.szz = s[1][1] / area;
  out.sxz = 0.5 * (s[0][1] + s[1][0]) / area;
  out.porosity = 1.0 - solid / area;
  out.coordination = 2.0 * static_cast<double>(contacts) / static_cast<double>(m.n_disks());
  out.n_disks = static_cast<long>(m.n_disks());
  return out;
}

// (3.14) written out per Voigt entry for a unit branch I = (n1, n2) of length d:
// C1111 = d^2 (ks n1^2 + (kn - ks) n1^4), C2222 likewise with n2, C1122 = (kn - ks) d^2 n1^2 n2^2,
// C1212 = d^2 (ks / 4 + (kn - ks) n1^2 n2^2), C1112 = d^2 n1 n2 (ks / 2 + (kn - ks) n1^2),
// C2212 = d^2 n1 n2 (ks / 2 + (kn - ks) n2^2). (geomech does not depend on rockphys, whose
// dem_stiffness is the general tensor form; the test compares the two.)
std::array<std::array<double, 3>, 3> cell_affine_stiffness(const Model& m) {
  const double area = cell_area(m, "cell_affine_stiffness");
  std::array<std::array<double, 3>, 3> c{};
  for (std::size_t k = 0; k < m.n_pairs(); ++k) {
    const Model::PairView v = m.pair(k);
    if (!v.touching) continue;
    const DiskMaterial& a = m.materials()[m.material_of()[v.i]];
    const DiskMaterial& b = m.materials()[m.material_of()[v.j]];
    const double kn = 2 * a.kn * b.kn / (a.kn + b.kn), ks = (a.ks > 0 && b.ks > 0) ? 2 * a.ks * b.ks / (a.ks + b.ks) : 0.0;
    const double d2 = v.d * v.d / area, n1 = v.nx, n2 = v.nz, q = kn - ks;
    c[0][0] += d2 * (ks * n1 * n1 + q * n1 * n1 * n1 * n1);
    c[1][1] += d2 * (ks * n2 * n2 + q * n2 * n2 * n2 * n2);
    c[0][1] += d2 * q * n1 * n1 * n2 * n2;
    c[2][2] += d2 * (0.25 * ks + q * n1 * n1 * n2 * n2);
    c[0][2] += d2 * n1 * n2 * (0.5 * ks + q * n1 * n1);
    c[1][2] += d2 * n1 * n2 * (0.5 * ks + q * n2 * n2);
  }
  c[1][0] = c[0][1];
  c[2][0] = c[0][2];
  c[2][1] = c[1][2];
  return c;
}

RelaxedStiffness cell_relaxed_stiffness(const Model& m, double strain, double tolerance, long max_cycles) {
  cell_area(m, "cell_relaxed_stiffness");
  if (!(strain > 0 && strain < 0.01)) throw InputError(fmt::format("cell_relaxed_stiffness: strain = {}: must be in (0, 0.01)", strain));
  RelaxedStiffness out;
  // A stress-free cell (no prestress: every force below 1e-6 of what the strain will bring)
  // has an undefined unbalanced-force ratio: it is taken as settled.
  const double scale = strain * std::max(cell_affine_stiffness(m)[0][0], cell_affine_stiffness(m)[1][1]);
  auto relax = [&](Model& c) {
    Options o = c.options();
    o.local_damping = 0.7;
    o.viscous_damping = 0;
    c.set_options(o);
    c.scale_masses(1.0);
    long done = 0;
    do {
      c.cycle(200);
      done += 200;
      const CircleStress st = measure_cell_stress(c);
      if (std::max({std::fabs(st.sxx), std::fabs(st.szz), std::fabs(st.sxz)}) < 1e-6 * scale) break;
      if (done > max_cycles)
        throw NumericalError(fmt::format("cell_relaxed_stiffness: unbalanced-force ratio {:.3g} after {} cycles, tolerance "
                                         "{:.3g}: raise max_cycles or the tolerance",
                                         c.unbalanced_ratio(), done, tolerance));
    } while (c.unbalanced_ratio() > tolerance);
    out.cycles += done;
    return measure_cell_stress(c);
  };
  Model base = m;
  const CircleStress s0 = relax(base);
  out.unbalanced = base.unbalanced_ratio();
  for (int mode = 0; mode < 3; ++mode) {
    Model c = base;
    c.strain_affinely(mode == 0 ? strain : 0.0, mode == 1 ? strain : 0.0, mode == 2 ? strain : 0.0);
    const CircleStress s1 = relax(c);
    out.unbalanced = std::max(out.unbalanced, c.unbalanced_ratio());
    // compression-positive stress falls by C strain under an extension
    out.c[0][mode] = -(s1.sxx - s0.sxx) / strain;
    out.c[1][mode] = -(s1.szz - s0.szz) / strain;
    out.c[2][mode] = -(s1.sxz - s0.sxz) / strain;
  }
  return out;
}

long settle_statically(Model& m, double tolerance, long max_cycles) {
  if (!(tolerance > 0)) throw InputError(fmt::format("settle_statically: tolerance = {}: must be > 0", tolerance));
  Options o = m.options();
  o.local_damping = 0.7;
  m.set_options(o);
  m.scale_masses(1.0);
  long done = 0;
  while (!(done > 0 && m.unbalanced_ratio() < tolerance)) {
    if (done >= max_cycles)
      throw NumericalError(fmt::format("settle_statically: unbalanced-force ratio {:.3g} after {} cycles, tolerance {:.3g}",
                                       m.unbalanced_ratio(), done, tolerance));
    m.cycle(500);
    done += 500;
  }
  return done;
}

ControlVolumes control_volume_contacts(const Model& m, double x0, double z0, double dx, double dz, long n_x, long n_z) {
  if (n_x < 1 || n_z < 1 || !(dx > 0) || !(dz > 0))
    throw InputError(fmt::format("control volumes: {} x {} rectangles of {} x {} m: counts must be >= 1 and sides > 0",
                                 n_x, n_z, dx, dz));
  ControlVolumes out;
  out.x0 = x0;
  out.z0 = z0;
  out.dx = dx;
  out.dz = dz;
  out.n_x = n_x;
  out.n_z = n_z;
  const std::size_t cells = static_cast<std::size_t>(n_x * n_z);
  out.contacts.assign(cells, {});
  out.mass.assign(cells, 0.0);
  const Periodic& per = m.periodic();
  // into the cell: z by whole heights (each carrying the shear in x), then x by widths
  auto index = [&](double x, double z) -> long {
    if (per.height > 0) {
      const double q = std::floor((z - per.z0) / per.height);
      z -= q * per.height;
      x -= q * per.shear;
    }
    if (per.width > 0) x -= per.width * std::floor((x - per.x0) / per.width);
    const double fx = std::floor((x - x0) / dx), fz = std::floor((z - z0) / dz);
    if (fx < 0 || fz < 0 || fx >= static_cast<double>(n_x) || fz >= static_cast<double>(n_z)) return -1;
    return static_cast<long>(fz) * n_x + static_cast<long>(fx);
  };
  const auto &X = m.x(), &Z = m.z(), &R = m.radius();
  for (std::size_t p = 0; p < m.n_disks(); ++p) {
    const long c = index(X[p], Z[p]);
    if (c >= 0) out.mass[static_cast<std::size_t>(c)] += m.physical_mass()[p];
  }
  std::vector<std::uint64_t> broken;
  for (const BrokenBond& b : m.broken_bonds()) broken.push_back((static_cast<std::uint64_t>(b.i) << 32) | b.j);
  std::sort(broken.begin(), broken.end());
  for (std::size_t k = 0; k < m.n_pairs(); ++k) {
    const Model::PairView v = m.pair(k);
    if (!v.touching) continue;
    const double un = R[v.i] + R[v.j] - v.d, ri = R[v.i] - 0.5 * un;
    const long c = index(X[v.i] + ri * v.nx, Z[v.i] + ri * v.nz);
    if (c < 0) continue;
    const bool cracked = std::binary_search(broken.begin(), broken.end(), (static_cast<std::uint64_t>(v.i) << 32) | v.j);
    out.contacts[static_cast<std::size_t>(c)].push_back({v.nx, v.nz, v.d, v.fn + v.fn_bond, R[v.i], R[v.j], cracked});
  }
  return out;
}

CircleStrain measure_strain(const Model& m, const std::vector<double>& x_ref, const std::vector<double>& z_ref,
                            const Circle& c) {
  const std::size_t n = m.n_disks();
  if (x_ref.size() != n || z_ref.size() != n)
    throw InputError(fmt::format("measure_strain: {} and {} reference positions for {} disks", x_ref.size(), z_ref.size(), n));
  // Least squares in the reference configuration: u = u0 + G (X - X_mean).
  double sx = 0, sz = 0, ux = 0, uz = 0;
  long k = 0;
  for (std::size_t p = 0; p < n; ++p) {
    if (!inside(c, x_ref[p], z_ref[p])) continue;
    sx += x_ref[p];
    sz += z_ref[p];
    ux += m.x()[p] - x_ref[p];
    uz += m.z()[p] - z_ref[p];
    ++k;
  }
  if (k < 3) throw InputError(fmt::format("measure_strain: {} disks in the circle; need at least 3", k));
  sx /= k;
  sz /= k;
  ux /= k;
  uz /= k;
  double axx = 0, axz = 0, azz = 0, bxx = 0, bxz = 0, bzx = 0, bzz = 0;
  for (std::size_t p = 0; p < n; ++p) {
    if (!inside(c, x_ref[p], z_ref[p])) continue;
    const double X = x_ref[p] - sx, Z = z_ref[p] - sz;
    const double U = m.x()[p] - x_ref[p] - ux, W = m.z()[p] - z_ref[p] - uz;
    axx += X * X;
    axz += X * Z;
    azz += Z * Z;
    bxx += U * X;
    bxz += U * Z;
    bzx += W * X;
    bzz += W * Z;
  }
  const double det = axx * azz - axz * axz;
  if (!(det > 1e-12 * (axx * azz)))
    throw InputError("measure_strain: the disks in the circle lie on a line; enlarge the circle");
  // G = B A^-1, A = [[axx, axz], [axz, azz]], B = [[bxx, bxz], [bzx, bzz]]
  const double ixx = azz / det, ixz = -axz / det, izz = axx / det;
  const double gxx = bxx * ixx + bxz * ixz, gxz = bxx * ixz + bxz * izz;
  const double gzx = bzx * ixx + bzz * ixz, gzz = bzx * ixz + bzz * izz;
  CircleStrain out;
  out.exx = gxx;
  out.ezz = gzz;
  out.exz = 0.5 * (gxz + gzx);
  out.rotation = 0.5 * (gzx - gxz);
  out.n_disks = k;
  return out;
}

}  // namespace fourd::geomech::particles
