// The particle DEM engine (`[geomech] engine = "particles"`): the section as a bonded hexagonal
// packing (thesis §2.4.1, the Table 2.1 model), depleted by forces on the reservoirs' boundary
// disks, relaxed statically per schedule step, and measured onto the reporting grid.
//
// The model:
//  - disks of one radius R in a hexagonal packing from the section's top-left corner (the top
//    row touching z = 0), rows R sqrt3 apart, filling the section but for less than a disk at
//    the right and the bottom;
//  - each disk takes the material at its centre (geomech/section_column.h classify); the
//    contact stiffnesses follow from the material's drained E, nu (plane strain: lambda, mu)
//    by the hexagonal packing's (3.15)-(3.17), lambda = f (kn - ks), mu = f (kn + ks),
//    f = sqrt3 / 4: kn = (lambda + mu) / (2 f), ks = (mu - lambda) / (2 f), which needs
//    lambda <= mu, nu <= 1/4 (the packing's limit Vp/Vs <= sqrt3); the disks' density is the
//    bulk density over (1 - the packing's porosity (3.19)). A contact between two materials
//    takes the harmonic means (particles.h);
//  - without strengths or faults every touching pair joined by an unbreakable contact bond
//    (linear elastic, stress-free); with faults (below) the unbonded packing settles under
//    gravity first (its effective weight: less the pore fluid's buoyancy) and is then so
//    joined; with strengths it settles first, then parallel
//    bonds are installed stress-free, the stiffness split half and half between contacts and
//    bonds, which break at a tensile strength and a shear strength (the cohesion) drawn per bond
//    between the materials' [low, high] ranges (seeded with geomech.seed);
//  - the sides are rollers (each row's end disks held in x), the bottom row is fixed (or a
//    roller, `bottom`), the top free;
//  - depletion (§2.4.1, after Gambolati et al. 2001): a pore-pressure change dp in a
//    compartment acts on the skeleton as the body force -alpha grad p, for a uniform dp the
//    traction alpha dp n on the compartment's outline, applied as forces on the disks at the
//    outline: each face between two neighbours whose cells hold different pressure changes
//    carries (alpha_i dp_i - alpha_j dp_j) l n_ij, half on each disk (particle_loading =
//    faces) or each disk its own pressure's share (inner: on the reservoir's boundary disks);
//  - per step the model relaxes from the previous one (density scaling, local damping 0.7) to
//    the unbalanced-force ratio relax.tolerance.
//  - faults (thesis §2.6): the disks within R sqrt3 / 2 of the polyline, with the fault's
//    friction and stiffness, unbonded while it slides (see the code);
//  - with strengths or sliding faults (path-dependent) each step's load in increments of at
//    most particle_load_increment, each relaxed.
// Without strengths or faults the DEM carries the change of effective stress from a
// stress-free start (a linear elastic model: the change does not depend on the initial state);
// with them the change is measured from the settled gravity state. The reported total stress is the
// geostatic state (geomech/geostatic.h, as the other engines') plus that change plus alpha dp;
// syy adds nu (change of sxx' + szz') + alpha dp (plane strain).
// Onto the reporting grid, per node, with the weight w(r) = (1 - r^2 / rho^2)^3 within rho =
// max(6 R, 1.5 max(dx, dz)) of the node, over the disks of the node's own region (its
// compartment, or the outside: the jump of strain and stress at a reservoir's outline is kept,
// as the mesh engine keeps it): displacement and strain from the weighted least-squares linear
// fit of the disks' displacements (value and gradient at the node; all disks where the region
// has fewer than 3 within reach); stress, (3.11) as a weighted volume average,
// sum_c w(r_c) F_c (x) l_c / sum_p w(r_p) V_p over the contacts' points and the disks' centres
// (V_p = 2 sqrt3 R^2 each: a window cut by the free surface or a side counts only the disks
// inside), a contact across the outline counted as half a contact with the force it stands for
// on the region's side (see ContactRecord). Surface subsidence at z = 0 and the
// compartments' compaction from the same fit over the disks of the compartment (a column's top
// and bottom inside it).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"
#include "geomech/engine.h"
#include "geomech/geostatic.h"
#include "geomech/packing.h"
#include "geomech/particles.h"
#include "geomech/particles_lab.h"
#include "geomech/particles_measure.h"
#include "geomech/section_column.h"

namespace fourd::geomech {

namespace {

constexpr double kSqrt3 = 1.7320508075688772;
constexpr double kPi = 3.14159265358979323846;
// The default load increment of sliding faults in unbreakable rock, Pa (engine.h
// particle_load_increment): particles.fault_fig_2_14's peak slip came out the same within 1 %
// with one relaxation per 20 MPa step and with 5 MPa increments (0.207 and 0.206 m; a trial
// with the disks' full weight, before the buoyancy).
constexpr double kFaultIncrement = 5e6;

double disk_radius(const GeomechInputs& in) {
  if (in.particle_radius > 0) return in.particle_radius;
  return std::sqrt(in.geometry.width * in.geometry.depth / (30000.0 * 2.0 * kSqrt3));
}

struct Stiffness {
  double kn, ks, density;
};

// A material's bond strength ranges for the particle engine: its bond micro-parameters when
// given (fourd calibrate), else its rock strengths as first guesses (tensile strength, cohesion).
struct BondRange {
  bool given = false;
  double tensile[2] = {0, 0}, shear[2] = {0, 0};
};
BondRange bond_range(const MechanicalMaterial& m) {
  BondRange b;
  if (m.bonds.given) {
    b.given = true;
    for (int i = 0; i < 2; ++i) b.tensile[i] = m.bonds.tensile[i], b.shear[i] = m.bonds.shear[i];
  } else if (m.strength.given) {
    b.given = true;
    for (int i = 0; i < 2; ++i) b.tensile[i] = m.strength.tensile[i], b.shear[i] = m.strength.cohesion[i];
  }
  return b;
}

Stiffness contact_stiffness(const MechanicalMaterial& m) {
  const particles::HexagonalStiffness k = particles::hexagonal_stiffness(m.E, m.nu, m.rho);  // (3.15)-(3.19), particles_lab.h
  return {k.kn, k.ks, k.density};
}

// Weighted fits around a point over a set of disks (binned).
struct Bins {
  double x0, z0, side;
  long nx, nz;
  std::vector<std::vector<std::uint32_t>> items;
  template <class F>
  void around(double x, double z, double reach, F f) const {
    const long i0 = std::max(0L, static_cast<long>(std::floor((x - reach - x0) / side)));
    const long i1 = std::min(nx - 1, static_cast<long>(std::floor((x + reach - x0) / side)));
    const long k0 = std::max(0L, static_cast<long>(std::floor((z - reach - z0) / side)));
    const long k1 = std::min(nz - 1, static_cast<long>(std::floor((z + reach - z0) / side)));
    for (long k = k0; k <= k1; ++k)
      for (long i = i0; i <= i1; ++i)
        for (std::uint32_t q : items[static_cast<std::size_t>(k * nx + i)]) f(q);
  }
};

Bins make_bins(const std::vector<double>& x, const std::vector<double>& z, double x0, double z0, double w, double d,
               double side) {
  Bins b{x0, z0, side, std::max(1L, static_cast<long>(w / side) + 1), std::max(1L, static_cast<long>(d / side) + 1), {}};
  b.items.assign(static_cast<std::size_t>(b.nx * b.nz), {});
  for (std::size_t p = 0; p < x.size(); ++p) {
    const long i = std::clamp(static_cast<long>(std::floor((x[p] - x0) / side)), 0L, b.nx - 1);
    const long k = std::clamp(static_cast<long>(std::floor((z[p] - z0) / side)), 0L, b.nz - 1);
    b.items[static_cast<std::size_t>(k * b.nx + i)].push_back(static_cast<std::uint32_t>(p));
  }
  return b;
}

double weight(double r2, double rho2) {
  if (r2 >= rho2) return 0.0;
  const double q = 1.0 - r2 / rho2;
  return q * q * q;
}

// Weighted least squares u = a + G (x - x_n): returns a (the value at the node) and G, per
// component; false when fewer than 3 disks or a degenerate set.
struct Fit {
  double ux, uz, gxx, gxz, gzx, gzz;  // G_ab = d u_a / d x_b
};
template <class Accept>
bool fit_at(const Bins& bins, const std::vector<double>& X, const std::vector<double>& Z, const std::vector<double>& UX,
            const std::vector<double>& UZ, double x, double z, double rho, Accept accept, Fit& out) {
  const double rho2 = rho * rho;
  double S[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, bx[3] = {0, 0, 0}, bz[3] = {0, 0, 0};
  long n = 0;
  bins.around(x, z, rho, [&](std::uint32_t p) {
    if (!accept(p)) return;
    const double dx = X[p] - x, dz = Z[p] - z, w = weight(dx * dx + dz * dz, rho2);
    if (w == 0) return;
    const double v[3] = {1.0, dx, dz};
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) S[a][b] += w * v[a] * v[b];
      bx[a] += w * v[a] * UX[p];
      bz[a] += w * v[a] * UZ[p];
    }
    ++n;
  });
  if (n < 3) return false;
  // Cramer's rule on the 3 x 3 normal equations
  auto det3 = [](const double M[3][3]) {
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
           M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  };
  const double D = det3(S);
  if (!(std::fabs(D) > 1e-12 * std::fabs(S[0][0] * S[1][1] * S[2][2]))) return false;
  auto solve = [&](const double b[3], double out3[3]) {
    for (int c = 0; c < 3; ++c) {
      double M[3][3];
      for (int a = 0; a < 3; ++a)
        for (int q = 0; q < 3; ++q) M[a][q] = q == c ? b[a] : S[a][q];
      out3[c] = det3(M) / D;
    }
  };
  double cx[3], cz[3];
  solve(bx, cx);
  solve(bz, cz);
  out = {cx[0], cz[0], cx[1], cx[2], cz[1], cz[2]};
  return true;
}

double distance_to_polyline(const std::vector<Point2>& line, double x, double z) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s + 1 < line.size(); ++s) {
    const double ax = line[s][0], az = line[s][1], bx = line[s + 1][0] - ax, bz = line[s + 1][1] - az;
    const double l2 = bx * bx + bz * bz;
    const double t = l2 > 0 ? std::clamp(((x - ax) * bx + (z - az) * bz) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(x - ax - t * bx, z - az - t * bz));
  }
  return best;
}

}  // namespace

void check_particles_inputs(const GeomechInputs& in) {
  for (const auto& m : in.materials) {
    if (!(m.E > 0) || !std::isfinite(m.E))
      throw InputError(fmt::format("materials.{}.E = {:g} Pa: Young's modulus must be finite and > 0", m.name, m.E));
    if (!(m.nu >= -1 && m.nu <= 0.25))
      throw InputError(fmt::format("materials.{}.nu = {:g}: the particles engine's hexagonal packing allows Poisson's ratio "
                                   "in (-1, 0.25] (ks >= 0: Vp/Vs <= sqrt 3, thesis ch. 3); use engine = \"mdem\" for a "
                                   "larger one",
                                   m.name, m.nu));
    if (!(m.biot > 0 && m.biot <= 1))
      throw InputError(fmt::format("materials.{}.biot = {:g}: must be in (0, 1]", m.name, m.biot));
    if (!(m.rho > 0)) throw InputError(fmt::format("materials.{}.rho = {:g} kg/m^3: must be > 0", m.name, m.rho));
  }
  if (in.particle_loading != "auto" && in.particle_loading != "faces" && in.particle_loading != "inner")
    throw InputError(fmt::format("geomech.particle_loading = \"{}\": allowed auto, faces, inner", in.particle_loading));
  if (!(in.particle_load_increment >= 0) || !std::isfinite(in.particle_load_increment))
    throw InputError(fmt::format("geomech.particle_load_increment = {:g} Pa: must be >= 0 and finite", in.particle_load_increment));
  if (in.faults.size() != in.geometry.faults.size())
    throw InputError(fmt::format("particles engine: {} fault properties for {} fault polylines", in.faults.size(),
                                 in.geometry.faults.size()));
  for (std::size_t f = 0; f < in.faults.size(); ++f) {
    const GeomechInputs::FaultProperties& fp = in.faults[f];
    if (in.geometry.faults[f].size() < 2)
      throw InputError(fmt::format("faults.{}.points: {} point(s): a fault needs at least 2", fp.name, in.geometry.faults[f].size()));
    if (!(fp.kn >= 0) || !std::isfinite(fp.kn))
      throw InputError(fmt::format("faults.{}.normal_stiffness = {:g} N/m: must be > 0 (0: the host's)", fp.name, fp.kn));
    if (fp.from_step < 1)
      throw InputError(fmt::format("faults.{}.from_step = {}: must be >= 1", fp.name, fp.from_step));
    if (fp.reduced_from_step != 0 &&
        (fp.reduced_from_step < fp.from_step || fp.reduced_from_step > static_cast<int>(in.dp.size())))
      throw InputError(fmt::format("faults.{}.reduced_from_step = {}: allowed from_step ({}) to the number of steps ({})",
                                   fp.name, fp.reduced_from_step, fp.from_step, in.dp.size()));
    if (!std::isfinite(fp.ks))
      throw InputError(fmt::format("faults.{}.shear_stiffness = {:g} N/m: must be >= 0", fp.name, fp.ks));
    if (!(fp.friction >= 0 && fp.friction < kPi / 2) || (fp.reduced_from_step > 0 && !(fp.reduced_friction >= 0 && fp.reduced_friction < kPi / 2)))
      throw InputError(fmt::format("faults.{}.friction_angle = {:g} rad (reduced {:g}): allowed [0, pi/2)", fp.name, fp.friction,
                                   fp.reduced_friction));
  }
  for (std::size_t k = 0; k < in.dp.size(); ++k) {
    if (in.dp[k].size() != in.geometry.reservoirs.size())
      throw InputError(fmt::format("particles engine: schedule step {} has {} dp values for {} compartments", k + 1,
                                   in.dp[k].size(), in.geometry.reservoirs.size()));
    for (double d : in.dp[k])
      if (!std::isfinite(d)) throw InputError(fmt::format("schedule[{}].dp = {:g}: must be finite", k, d));
  }
  validate(in.initial, in.geometry.depth);
  const double r = disk_radius(in);
  if (!(r > 0) || !std::isfinite(r))
    throw InputError(fmt::format("geomech.particle_radius = {:g} m: must be > 0", in.particle_radius));
  const double n = in.geometry.width * in.geometry.depth / (2 * kSqrt3 * r * r);
  if (n > 2e6)
    throw InputError(fmt::format("geomech.particle_radius = {:g} m gives about {:.3g} disks for the {:g} x {:g} m section: "
                                 "more than 2e6; use a larger radius",
                                 r, n, in.geometry.width, in.geometry.depth));
  if (r > 0.1 * std::min(in.geometry.width, in.geometry.depth))
    throw InputError(fmt::format("geomech.particle_radius = {:g} m: larger than a tenth of the section's smaller side ({:g} m)",
                                 r, std::min(in.geometry.width, in.geometry.depth)));
}

GeomechState run_particles_engine(const GeomechInputs& in, const Progress& progress) {
  using namespace particles;
  check_particles_inputs(in);
  const SectionGeometry& g = in.geometry;
  const double R = disk_radius(in);
  const std::size_t ncol = static_cast<std::size_t>(std::floor((g.width - R) / (2 * R)));
  const std::size_t nrow = static_cast<std::size_t>(std::floor((g.depth - 2 * R) / (R * kSqrt3))) + 1;
  const std::vector<Disk> disks = hexagonal_packing(ncol, nrow, R, 0, 0);  // the top row touches z = 0
  const std::size_t n = disks.size();
  const long total_ticks = static_cast<long>(in.dp.size()) + 2;
  long ticks = 0;
  auto tick = [&] {
    if (progress) progress(++ticks, total_ticks);
  };

  Model m;
  std::vector<std::uint16_t> mat_index(in.materials.size());
  bool failing = false;
  for (const auto& mm : in.materials) failing = failing || bond_range(mm).given;
  // With strengths the stiffness is split: half in the contact springs (which carry gravity),
  // half in parallel bonds installed stress-free after it (thesis §2.4.1; Potyondy & Cundall
  // 2004), so that the bonds' strengths are met by the changes, as the thesis's PFC2D model's.
  // The hexagonal lattice deforms affinely (no relative rotation): the bonds' moments do not
  // change its moduli, and contact plus bond give (3.15)-(3.17) of the full kn, ks.
  const double contact_share = failing ? 0.5 : 1.0;
  std::vector<Stiffness> stiffness;
  for (std::size_t q = 0; q < in.materials.size(); ++q) {
    const MechanicalMaterial& mm = in.materials[q];
    const Stiffness k = contact_stiffness(mm);
    stiffness.push_back(k);
    // contact friction: the material's contact_friction (fourd calibrate), else tan of its
    // friction angle (the mean of its range) as a first guess, 0.5 without a strength (a DEM's
    // contact friction is not the rock's; calibration relates them)
    const double mu = mm.bonds.friction >= 0 ? mm.bonds.friction
                      : mm.strength.given   ? std::tan(0.5 * (mm.strength.friction[0] + mm.strength.friction[1]))
                                            : 0.5;
    mat_index[q] = m.add_material({contact_share * k.kn, contact_share * std::max(0.0, k.ks), mu, k.density});
  }
  std::vector<int> compartment(n), material(n);
  for (std::size_t p = 0; p < n; ++p) {
    const PointClass c = classify(g, disks[p].x, disks[p].z);
    compartment[p] = c.compartment;
    material[p] = c.material;
  }
  // Faults (thesis §2.6, Table 2.3): the disks whose centres lie within R sqrt3 / 2 of the
  // polyline (half the spacing of the hexagonal lattice's lines: one line of disks for a fault
  // along one, at 0 or +-60 deg) take the fault's properties: their contacts' friction
  // tan(friction angle) (a contact takes the smaller of its two disks'), their stiffness the
  // fault's kn, ks (or the host's), unbonded while the fault slides.
  const double band = 0.5 * kSqrt3 * R * (1 + 1e-9);
  std::vector<int> fault_of(n, -1);
  for (std::size_t f = 0; f < g.faults.size(); ++f) {
    long count = 0;
    for (std::size_t p = 0; p < n; ++p)
      if (fault_of[p] < 0 && distance_to_polyline(g.faults[f], disks[p].x, disks[p].z) < band) {
        fault_of[p] = static_cast<int>(f);
        ++count;
      }
    if (count == 0)
      throw InputError(fmt::format("[[faults]] {}: no disk's centre lies within {:g} m of it (particle radius {:g} m): "
                                   "lengthen the fault or use smaller disks",
                                   in.faults[f].name, band, R));
  }
  // per fault and host material, the fault disks' material
  std::vector<std::vector<std::uint16_t>> fault_mat(g.faults.size(), std::vector<std::uint16_t>(in.materials.size()));
  auto fault_material = [&](std::size_t f, std::size_t q, double friction) {
    const GeomechInputs::FaultProperties& fp = in.faults[f];
    const Stiffness& k = stiffness[q];
    return DiskMaterial{fp.kn > 0 ? fp.kn : k.kn, fp.ks >= 0 ? fp.ks : std::max(0.0, k.ks), std::tan(friction), k.density};
  };
  for (std::size_t f = 0; f < g.faults.size(); ++f)
    for (std::size_t q = 0; q < in.materials.size(); ++q)
      fault_mat[f][q] = m.add_material(fault_material(f, q, in.faults[f].friction));
  for (std::size_t p = 0; p < n; ++p) {
    const std::size_t q = static_cast<std::size_t>(material[p]);
    m.add_disk(disks[p].x, disks[p].z, R, fault_of[p] >= 0 ? fault_mat[static_cast<std::size_t>(fault_of[p])][q] : mat_index[q]);
  }
  auto on_fault = [&](std::uint32_t i, std::uint32_t j) { return fault_of[i] >= 0 || fault_of[j] >= 0; };
  auto fault_of_pair = [&](std::uint32_t i, std::uint32_t j) { return fault_of[i] >= 0 ? fault_of[i] : fault_of[j]; };
  // A fault locked at the start (state locked, or sliding from a later step) is glued: its
  // disks' contacts get an unbreakable contact bond, removed when it starts to slide.
  auto locked_at = [&](std::size_t f, std::size_t step) {
    return !in.faults[f].sliding || static_cast<std::size_t>(in.faults[f].from_step) > step;
  };
  Options o;
  o.dt = 1;
  m.set_options(o);
  m.finish_setup();
  for (std::size_t p = 0; p < n; ++p) {
    const bool first = disks[p].column == 0, last = disks[p].column == static_cast<int>(ncol) - 1;
    if (first || last) m.fixity()[p] |= fix_x;
    if (disks[p].row == static_cast<int>(nrow) - 1)
      m.fixity()[p] |= in.bottom == Bottom::fixed ? (fix_x | fix_z) : fix_z;
  }
  BondType glue;  // unbreakable: the elastic model's bonds, and a locked fault's
  glue.kind = BondKind::contact;
  glue.normal_strength = glue.shear_strength = std::numeric_limits<double>::infinity();
  const std::uint16_t glue_type = m.add_bond_type(glue);
  const bool settled = failing || !g.faults.empty() || in.particle_gravity;
  std::vector<double> buoyancy(n, 0.0);  // N/m per disk, z down (settled runs)
  if (settled) {
    // a fault locked for good is glued from the start; one that slides (from step 1 or later)
    // slides under gravity too, so that step 0 is its equilibrium (the slip under gravity is not
    // reported) and a later start releases only the depletion's shear
    m.install_bonds(glue_type, 1e-9 * R, [&](std::uint32_t i, std::uint32_t j) {
      return on_fault(i, j) && !in.faults[static_cast<std::size_t>(fault_of_pair(i, j))].sliding;
    });
    // Gravity first, unbonded (but for locked faults), under the box's rollers (thesis §2.4.1: "after packing,
    // gravitational force is added under zero lateral strain ... finally, [the] bonds are
    // inserted"): the bonds' strengths then see the section's own stress.
    // The skeleton carries the effective stress (Terzaghi): each disk's weight less the pore
    // fluid's buoyancy, -dp/dz over its cell (2 sqrt3 R^2, whose bulk density the disk's mass
    // carries), from the initial pore-pressure profile; so the contacts' forces are the
    // effective stress's (what the friction of the rock's and a fault's contacts and a
    // velocity model from the contacts need), the fluid's share in the reported total stress.
    for (std::size_t p = 0; p < n; ++p) {
      const double zp = m.z()[p];
      const double dpdz = (in.initial.pore_pressure(zp + 0.5 * R) - in.initial.pore_pressure(std::max(0.0, zp - 0.5 * R))) /
                          (zp + 0.5 * R - std::max(0.0, zp - 0.5 * R));
      buoyancy[p] = -dpdz * 2 * kSqrt3 * R * R;
    }
    m.fz_external() = buoyancy;
    Options q = m.options();
    q.gravity_z = in.initial.gravity;
    m.set_options(q);
    try {
      settle_statically(m, in.relax.tolerance, in.relax.max_cycles);
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("particles engine: settling under gravity: {}: raise geomech.max_cycles or the tolerance",
                                       e.what()));
    }
    std::fill(m.vx().begin(), m.vx().end(), 0.0);
    std::fill(m.vz().begin(), m.vz().end(), 0.0);
    std::fill(m.w().begin(), m.w().end(), 0.0);
    // sliding faults that start later are glued in the settled state until from_step
    m.install_bonds(glue_type, 1e-9 * R, [&](std::uint32_t i, std::uint32_t j) {
      if (!on_fault(i, j)) return false;
      const auto& fp = in.faults[static_cast<std::size_t>(fault_of_pair(i, j))];
      return fp.sliding && fp.from_step > 1;
    });
  }
  if (settled && !failing) {
    // elastic rock beside the faults: every touching pair off a fault glued in the settled state
    m.install_bonds(glue_type, 1e-9 * R, [&](std::uint32_t i, std::uint32_t j) { return !on_fault(i, j); });
  } else if (failing) {
    // A parallel bond per pair of materials (radius R, area A = 2 R, the other half of the
    // pair's harmonic-mean kn and ks as kn_b A, ks_b A). Strengths per bond (Potyondy & Cundall
    // 2004 §2.3 draw them per bond; here uniform, as the mdem engine's per cluster): tensile
    // strength and shear strength (the cohesion) each drawn between its range's low and high
    // for each of the two disks' materials, the smaller kept; a material without a strength
    // does not break. Two draws per bond in the contact list's (i, j) order from a 64-bit
    // Mersenne twister seeded with geomech.seed: the same scene gives the same bonds.
    const double inf = std::numeric_limits<double>::infinity();
    const std::size_t nm = in.materials.size();
    auto harmonic = [](double a, double b) { return a > 0 && b > 0 ? 2 * a * b / (a + b) : 0.0; };
    for (std::size_t a = 0; a < nm; ++a)
      for (std::size_t b = 0; b < nm; ++b) {
        BondType t;
        t.kind = BondKind::parallel;
        t.radius_factor = 1;
        t.kn = 0.5 * harmonic(stiffness[a].kn, stiffness[b].kn) / (2 * R);
        t.ks = 0.5 * harmonic(std::max(0.0, stiffness[a].ks), std::max(0.0, stiffness[b].ks)) / (2 * R);
        t.tensile_strength = t.shear_strength_pb = inf;  // replaced per bond below
        const std::uint16_t type = m.add_bond_type(t);
        m.install_bonds(type, 1e-9 * R, [&](std::uint32_t i, std::uint32_t j) {
          return !on_fault(i, j) && static_cast<std::size_t>(material[i]) == a && static_cast<std::size_t>(material[j]) == b;
        });
      }
    std::mt19937_64 gen(in.seed);
    auto unit = [&gen] { return static_cast<double>(gen() >> 11) * (1.0 / 9007199254740992.0); };
    for (std::size_t k = 0; k < m.n_pairs(); ++k) {
      const Model::PairView v = m.pair(k);
      if (v.bond != BondKind::parallel) continue;
      const double ut = unit(), us = unit();
      auto draw = [](const double r[2], double u) { return r[0] + u * (r[1] - r[0]); };
      const BondRange si = bond_range(in.materials[static_cast<std::size_t>(material[v.i])]),
                      sj = bond_range(in.materials[static_cast<std::size_t>(material[v.j])]);
      const double tensile = std::min(si.given ? draw(si.tensile, ut) : inf, sj.given ? draw(sj.tensile, ut) : inf);
      const double shear = std::min(si.given ? draw(si.shear, us) : inf, sj.given ? draw(sj.shear, us) : inf);
      m.set_bond_strengths(k, tensile, shear);
    }
  } else {
    m.install_bonds(glue_type, 1e-9 * R);  // the elastic model, stress-free
  }
  // Depletion: each disk stands for its cell of the packing (2 R by R sqrt3, the hexagonal
  // Voronoi cell's area) and takes the pressure change of the compartment holding its centre,
  // as it takes the material there: the reservoir is the union of its disks' cells, with its
  // stiffness and its pressure change together. Across the face between two bonded neighbours
  // i, j the body force -grad(alpha p) is the force (alpha_i dp_i - alpha_j dp_j) l n_ij (l =
  // 2 R / sqrt3, n_ij toward j), half on each disk: a straight edge carries alpha dp per metre,
  // the loads sum to zero, and a layer of n rows compacts as a continuum n R sqrt3 thick (the
  // outline is followed to a cell: the thickness differs from the geometry's by up to R sqrt3 / 2
  // per edge). (Sharing the cells cut by the outline between the compartments' pressures, with
  // the material still the centre's, came out worse: 4.7 % against 3.9 % on a 200 m layer of
  // 20 m disks.)
  const double face = 2 * R / kSqrt3;
  // The face's loads on i and on j along n_ij, per unit alpha dp difference (see the header):
  // "faces" half each; "inner" each disk its own pressure's share, alpha dp_i l on i and
  // -alpha dp_j l on j (the thesis's forces on the reservoir's boundary particles).
  const bool inner = in.particle_loading == "inner" || (in.particle_loading == "auto" && failing);
  auto face_loads = [&](double adp_i, double adp_j) {
    if (inner) return std::array<double, 2>{adp_i * face, -adp_j * face};
    const double half = 0.5 * (adp_i - adp_j) * face;
    return std::array<double, 2>{half, half};
  };
  struct Face {
    std::uint32_t i, j;
    double nx, nz;
  };
  std::vector<Face> faces;
  for (std::size_t k = 0; k < m.n_pairs(); ++k) {
    const Model::PairView v = m.pair(k);
    if ((v.bond != BondKind::none || v.touching) && compartment[v.i] != compartment[v.j]) faces.push_back({v.i, v.j, v.nx, v.nz});
  }
  const std::vector<double> x_ref = m.x(), z_ref = m.z();
  std::vector<std::vector<double>> ux_steps{std::vector<double>(n, 0.0)}, uz_steps{std::vector<double>(n, 0.0)};
  tick();
  // The effective-stress change is measured from the contacts: per step, each contact's
  // force and branch at its contact point.
  // A contact across a compartment's outline carries a force between the two sides': with the
  // face's loads F_i on i and F_j on j (along n_ij), the force it stands for on i's side is
  // F - F_i, on j's F + F_j (the two half-springs of a load at the contact point; in 1D: the
  // full change inside, none outside, for either loading).
  struct ContactRecord {
    double x, z;
    std::array<double, 3> on_i, on_j;  // F (x) l, symmetric part (xx, zz, xz), for i's and j's region, N m / m
    int ci, cj;                        // the two disks' compartments
  };
  std::vector<std::vector<ContactRecord>> contact_steps;
  auto record_contacts = [&](const std::vector<double>& alpha_dp) {
    std::vector<ContactRecord> out;
    out.reserve(m.n_pairs());
    for (std::size_t k = 0; k < m.n_pairs(); ++k) {
      const Model::PairView v = m.pair(k);
      if (!v.touching) continue;
      const auto f = m.pair_force(k);
      const double lx = v.d * v.nx, lz = v.d * v.nz;
      const double ri = m.radius()[v.i] - 0.5 * (m.radius()[v.i] + m.radius()[v.j] - v.d);
      const auto [li, lj] = compartment[v.i] != compartment[v.j] ? face_loads(alpha_dp[v.i], alpha_dp[v.j])
                                                                 : std::array<double, 2>{0.0, 0.0};
      auto tensor = [&](double fx, double fz) {
        return std::array<double, 3>{fx * lx, fz * lz, 0.5 * (fx * lz + fz * lx)};
      };
      out.push_back({m.x()[v.i] + ri * v.nx, m.z()[v.i] + ri * v.nz, tensor(f[0] - li * v.nx, f[1] - li * v.nz),
                     tensor(f[0] + lj * v.nx, f[1] + lj * v.nz), compartment[v.i], compartment[v.j]});
    }
    return out;
  };
  // For ParaView (state.h ParticleData): the disks, and per step their displacements and contacts.
  ParticleData particle_data;
  particle_data.x = x_ref;
  particle_data.z = z_ref;
  particle_data.radius = m.radius();
  particle_data.material = material;
  particle_data.compartment = compartment;
  particle_data.fault = fault_of;
  auto record_particles = [&] {
    ParticleData::Step ps;
    ps.ux.resize(n);
    ps.uz.resize(n);
    for (std::size_t p = 0; p < n; ++p) {
      ps.ux[p] = m.x()[p] - x_ref[p];
      ps.uz[p] = m.z()[p] - z_ref[p];
    }
    for (std::size_t k = 0; k < m.n_pairs(); ++k) {
      const Model::PairView v = m.pair(k);
      if (!v.touching) continue;
      ps.i.push_back(v.i);
      ps.j.push_back(v.j);
      ps.fn.push_back(v.fn + v.fn_bond);
      ps.fs.push_back(v.fs + v.fs_bond);
      ps.bond.push_back(static_cast<std::uint8_t>(v.bond));
    }
    particle_data.steps.push_back(std::move(ps));
  };
  record_particles();
  // step 0: the settled state (stress-free without gravity); the changes are measured from it
  contact_steps.push_back(settled ? record_contacts(std::vector<double>(n, 0.0)) : std::vector<ContactRecord>{});
  std::vector<long> step_end_cycle{m.cycles_done()};
  // Quasi-static loading with strengths: each step's change of alpha dp in increments of at
  // most `increment` (engine.h particle_load_increment), each relaxed.
  bool sliding_faults = false;
  for (const auto& fp : in.faults) sliding_faults = sliding_faults || fp.sliding;
  const bool path_dependent = failing || sliding_faults;
  double increment = in.particle_load_increment;
  // The increments before a step's last are relaxed to an unbalanced-force ratio of 1e-4 (or
  // the step's tolerance if looser), the last to the step's: on the Table 2.1 model with 5 MPa
  // bonds (particles.cracks_figs_2_9_2_10) 1e-4 gave crack counts within 4 % of 1e-5's at a
  // third of the cycles; 1e-3 gave 15 % more cracks (the overshoot again).
  constexpr double kIntermediateTolerance = 1e-4;
  if (path_dependent && !(increment > 0)) {
    // half the smallest positive strength (a strength of 0 breaks its bonds at once), or
    // kFaultIncrement for sliding faults in unbreakable rock
    increment = std::numeric_limits<double>::infinity();
    for (const auto& mm : in.materials)
      if (const BondRange b = bond_range(mm); b.given)
        for (double low : {b.tensile[0], b.shear[0]})
          if (low > 0) increment = std::min(increment, 0.5 * low);
    if (!std::isfinite(increment)) increment = kFaultIncrement;
  }
  std::vector<double> alpha_dp_previous(n, 0.0);
  for (std::size_t k = 0; k < in.dp.size(); ++k) {
    std::vector<double> alpha_dp(n, 0.0);
    double change = 0;
    for (std::size_t p = 0; p < n; ++p) {
      const int c = compartment[p];
      const double d = c >= 0 ? in.dp[k][static_cast<std::size_t>(c)] : 0.0;
      alpha_dp[p] = in.materials[static_cast<std::size_t>(material[p])].biot * d;
      change = std::max(change, std::abs(alpha_dp[p] - alpha_dp_previous[p]));
    }
    // faults that start to slide at this step (1-based k + 1) lose their glue; triggers lower
    // the friction (thesis §2.6: slip triggered by reducing the fault's friction)
    for (std::size_t f = 0; f < g.faults.size(); ++f) {
      const GeomechInputs::FaultProperties& fp = in.faults[f];
      if (locked_at(f, k) && !locked_at(f, k + 1))
        m.remove_bonds([&](std::uint32_t i, std::uint32_t j) { return on_fault(i, j) && fault_of_pair(i, j) == static_cast<int>(f); });
      if (fp.sliding && fp.reduced_from_step == static_cast<int>(k + 1))
        for (std::size_t q = 0; q < in.materials.size(); ++q) m.set_material(fault_mat[f][q], fault_material(f, q, fp.reduced_friction));
    }
    const long n_sub =
        path_dependent && increment > 0 && std::isfinite(increment) ? std::max(1L, static_cast<long>(std::ceil(change / increment - 1e-9))) : 1;
    for (long sub = 1; sub <= n_sub; ++sub) {
      const double w = static_cast<double>(sub) / static_cast<double>(n_sub);
      std::fill(m.fx_external().begin(), m.fx_external().end(), 0.0);
      m.fz_external() = buoyancy;  // the settled state's, with gravity (zero without)
      for (const Face& f : faces) {
        const double ai = alpha_dp_previous[f.i] + w * (alpha_dp[f.i] - alpha_dp_previous[f.i]);
        const double aj = alpha_dp_previous[f.j] + w * (alpha_dp[f.j] - alpha_dp_previous[f.j]);
        const auto [li, lj] = face_loads(ai, aj);
        m.fx_external()[f.i] += li * f.nx;
        m.fz_external()[f.i] += li * f.nz;
        m.fx_external()[f.j] += lj * f.nx;
        m.fz_external()[f.j] += lj * f.nz;
      }
      try {
        const double tol = sub < n_sub ? std::max(in.relax.tolerance, kIntermediateTolerance) : in.relax.tolerance;
        settle_statically(m, tol, in.relax.max_cycles);
      } catch (const NumericalError& e) {
        throw NumericalError(fmt::format("particles engine: schedule step {}{}: {}: raise geomech.max_cycles or the tolerance",
                                         k + 1, n_sub > 1 ? fmt::format(", load increment {} of {}", sub, n_sub) : "",
                                         e.what()));
      }
    }
    alpha_dp_previous = alpha_dp;
    std::vector<double> ux(n), uz(n);
    for (std::size_t p = 0; p < n; ++p) {
      ux[p] = m.x()[p] - x_ref[p];
      uz[p] = m.z()[p] - z_ref[p];
    }
    ux_steps.push_back(std::move(ux));
    uz_steps.push_back(std::move(uz));
    contact_steps.push_back(record_contacts(alpha_dp));
    record_particles();
    step_end_cycle.push_back(m.cycles_done());
    tick();
  }

  // ---- Onto the reporting grid.
  const Grid2D& grid = in.grid;
  const double rho = std::max(6 * R, 1.5 * std::max(grid.dx, grid.dz));
  const Bins disk_bins = make_bins(x_ref, z_ref, 0, 0, g.width, g.depth, rho);
  const double v_disk = 2 * kSqrt3 * R * R;
  // the geostatic state per node (density and nu per node: the material at the node)
  Field density(grid, "kg/m^3");
  std::vector<int> node_material(grid.size()), node_compartment(grid.size());
  for (int kk = 0; kk < grid.nz; ++kk)
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t q = grid.index(kk, i);
      const PointClass c = classify(g, grid.x(i), grid.z(kk));
      node_material[q] = c.material;
      node_compartment[q] = c.compartment;
      density.data[q] = in.materials[static_cast<std::size_t>(c.material)].rho;
    }
  const MechanicalMaterial& m0 = in.materials.front();
  StepState initial = geostatic_state(density, m0.nu, m0.biot, in.initial);
  // per node nu and biot: the horizontal stress again with the node's own
  for (int kk = 0; kk < grid.nz; ++kk)
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t q = grid.index(kk, i);
      const MechanicalMaterial& mm = in.materials[static_cast<std::size_t>(node_material[q])];
      const double pp = initial.pp.data[q], sv_eff = initial.szz.data[q] - mm.biot * pp;
      const double sh = horizontal_effective_stress(in.initial, sv_eff, mm.nu, grid.z(kk)) + mm.biot * pp;
      initial.sxx.data[q] = sh;
      initial.syy.data[q] = sh;
    }
  // per node, the disks' weight sum (for the stress's volume) and the fits' disks
  std::vector<double> wsum(grid.size(), 0.0);
  const double rho2 = rho * rho;
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < grid.size(); ++q) {
    const double x = grid.x(static_cast<int>(q % static_cast<std::size_t>(grid.nx)));
    const double z = grid.z(static_cast<int>(q / static_cast<std::size_t>(grid.nx)));
    double s = 0;
    disk_bins.around(x, z, rho, [&](std::uint32_t p) {
      if (compartment[p] != node_compartment[q]) return;
      const double dx = x_ref[p] - x, dz = z_ref[p] - z;
      s += weight(dx * dx + dz * dz, rho2) * v_disk;
    });
    wsum[q] = s;
  }

  GeomechState st;
  st.grid = grid;
  st.region.resize(grid.size());
  for (std::size_t q = 0; q < grid.size(); ++q) st.region[q] = node_compartment[q] >= 0 ? kReservoir : kOutside;
  bool uniform_biot = true;
  for (const auto& mm : in.materials) uniform_biot = uniform_biot && mm.biot == m0.biot;
  st.biot = m0.biot;
  if (!uniform_biot) {
    st.biot_field = Field(grid, "1");
    for (std::size_t q = 0; q < grid.size(); ++q) st.biot_field.data[q] = in.materials[static_cast<std::size_t>(node_material[q])].biot;
  }
  auto all = [](std::uint32_t) { return true; };
  // (3.11) over the node's window and region: sum w F (x) l / sum w V_p (see the header)
  std::vector<Bins> contact_bins_of;
  for (const auto& C : contact_steps) {
    std::vector<double> cx, cz;
    for (const ContactRecord& c : C) {
      cx.push_back(c.x);
      cz.push_back(c.z);
    }
    contact_bins_of.push_back(make_bins(cx, cz, 0, 0, g.width, g.depth, rho));
  }
  auto node_stress = [&](const std::vector<ContactRecord>& C, const Bins& bins, std::size_t q) {
    std::array<double, 3> out{0, 0, 0};
    if (!(wsum[q] > 0)) return out;
    const double x = grid.x(static_cast<int>(q % static_cast<std::size_t>(grid.nx)));
    const double z = grid.z(static_cast<int>(q / static_cast<std::size_t>(grid.nx)));
    const int cn = node_compartment[q];
    bins.around(x, z, rho, [&](std::uint32_t e) {
      if (C[e].ci != cn && C[e].cj != cn) return;
      const double dx = C[e].x - x, dz = C[e].z - z, w = 0.5 * weight(dx * dx + dz * dz, rho2);
      for (int side = 0; side < 2; ++side) {
        if ((side == 0 ? C[e].ci : C[e].cj) != cn) continue;
        const std::array<double, 3>& t = side == 0 ? C[e].on_i : C[e].on_j;
        for (int a = 0; a < 3; ++a) out[a] += w * t[a];
      }
    });
    for (double& v : out) v /= wsum[q];
    return out;
  };
  // the settled state's (zero without gravity): the changes are measured from it
  std::vector<std::array<double, 3>> stress0(grid.size(), {0.0, 0.0, 0.0});
  if (settled)
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < grid.size(); ++q) stress0[q] = node_stress(contact_steps[0], contact_bins_of[0], q);
  // cracks: the broken bonds, each with the schedule step it broke in
  std::vector<Crack> all_cracks;
  for (const BrokenBond& b : m.broken_bonds()) {
    int step = 1;
    while (step + 1 < static_cast<int>(step_end_cycle.size()) && b.cycle > step_end_cycle[static_cast<std::size_t>(step)]) ++step;
    double angle = b.angle;  // the contact normal: the crack's normal, into (-pi/2, pi/2]
    if (angle > kPi / 2) angle -= kPi;
    if (angle <= -kPi / 2) angle += kPi;
    all_cracks.push_back({b.x, b.z, angle, b.mode, step, b.length, 0});
  }
  for (std::size_t k = 0; k < ux_steps.size(); ++k) {
    const auto &UX = ux_steps[k], &UZ = uz_steps[k];
    StepState s;
    s.dp = k == 0 || in.dp[k - 1].empty() ? 0.0 : in.dp[k - 1][0];
    if (k > 0 && k - 1 < in.sw.size()) s.sw = in.sw[k - 1];
    for (Field* f : {&s.ux, &s.uz}) *f = Field(grid, "m");
    for (Field* f : {&s.sxx, &s.szz, &s.sxz, &s.syy, &s.pp}) *f = Field(grid, "Pa");
    for (Field* f : {&s.exx, &s.ezz, &s.exz}) *f = Field(grid, "1");
    const Bins& contact_bins = contact_bins_of[k];
    const auto& C = contact_steps[k];
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < grid.size(); ++q) {
      const int kk = static_cast<int>(q / static_cast<std::size_t>(grid.nx)), i = static_cast<int>(q % static_cast<std::size_t>(grid.nx));
      const double x = grid.x(i), z = grid.z(kk);
      Fit f{};
      const int cn = node_compartment[q];
      auto same = [&](std::uint32_t p) { return compartment[p] == cn; };
      if (k > 0 && (fit_at(disk_bins, x_ref, z_ref, UX, UZ, x, z, rho, same, f) ||
                    fit_at(disk_bins, x_ref, z_ref, UX, UZ, x, z, rho, all, f))) {
        s.ux.data[q] = f.ux;
        s.uz.data[q] = f.uz;
        s.exx.data[q] = f.gxx;
        s.ezz.data[q] = f.gzz;
        s.exz.data[q] = 0.5 * (f.gxz + f.gzx);
      }
      std::array<double, 3> now = stress0[q];
      if (k > 0) now = node_stress(C, contact_bins, q);
      const double dsxx = now[0] - stress0[q][0], dszz = now[1] - stress0[q][1], dsxz = now[2] - stress0[q][2];
      const MechanicalMaterial& mm = in.materials[static_cast<std::size_t>(node_material[q])];
      const int comp = node_compartment[q];
      const double dp = k == 0 || comp < 0 ? 0.0 : in.dp[k - 1][static_cast<std::size_t>(comp)];
      s.sxx.data[q] = initial.sxx.data[q] + dsxx + mm.biot * dp;
      s.szz.data[q] = initial.szz.data[q] + dszz + mm.biot * dp;
      s.sxz.data[q] = initial.sxz.data[q] + dsxz;
      s.syy.data[q] = initial.syy.data[q] + mm.nu * (dsxx + dszz) + mm.biot * dp;
      s.pp.data[q] = initial.pp.data[q] + dp;
    }
    s.surface_uz = Profile{grid.x0, grid.dx, std::vector<double>(static_cast<std::size_t>(grid.nx), 0.0), "m"};
    s.compaction = Profile{grid.x0, grid.dx, std::vector<double>(static_cast<std::size_t>(grid.nx), NAN), "m"};
    s.reservoir_top_uz = s.compaction;
    for (int i = 0; i < grid.nx; ++i) {
      const double x = grid.x(i);
      Fit f{};
      if (k > 0 && fit_at(disk_bins, x_ref, z_ref, UX, UZ, x, 0.0, rho, all, f)) s.surface_uz.values[static_cast<std::size_t>(i)] = f.uz;
      double compaction = 0, top = 1e300;
      bool any = false;
      for (std::size_t c = 0; c < g.reservoirs.size(); ++c) {
        double t = 0, bt = 0;
        if (!vertical_extent(g.reservoirs[c], x, t, bt)) continue;
        auto inside = [&](std::uint32_t p) { return compartment[p] == static_cast<int>(c); };
        Fit ft{}, fb{};
        double ut = 0, ub = 0;
        if (k > 0) {
          if (!fit_at(disk_bins, x_ref, z_ref, UX, UZ, x, t, rho, inside, ft) ||
              !fit_at(disk_bins, x_ref, z_ref, UX, UZ, x, bt, rho, inside, fb))
            continue;
          ut = ft.uz;
          ub = fb.uz;
        }
        any = true;
        compaction += ut - ub;
        if (t < top) top = t, s.reservoir_top_uz.values[static_cast<std::size_t>(i)] = ut;
      }
      if (any) s.compaction.values[static_cast<std::size_t>(i)] = compaction;
    }
    if (failing) {
      std::vector<Crack> present;
      for (const Crack& c : all_cracks)
        if (c.step <= static_cast<int>(k)) present.push_back(c);
      for (const Crack& c : present)
        s.cracks.insert(s.cracks.end(), {c.x, c.z, c.angle, static_cast<double>(c.mode), static_cast<double>(c.step), c.length});
      s.crack_density = crack_density_on_grid(present, grid);
      s.crack_orientation = crack_orientation_on_grid(present, grid);
      s.crack_orientation_sin = crack_orientation_on_grid(present, grid, CrackMoment::sin2);
    }
    st.steps.push_back(std::move(s));
  }
  // Relative shear displacement along each fault (state.h FaultProfile; thesis Fig 2.14): at
  // points every disk diameter along the polyline, the mean displacement along t (the unit
  // vector from the fault's first point to its last) of the disks beside the fault band on its
  // + side (n = (-t_z, t_x) of the segment) less that on its - side: the two lattice lines next
  // to the band (band <= |distance| < band + 2 R sqrt3) within a disk diameter along the
  // fault; from the step-0 state. It includes the elastic shear of the band and of one lattice
  // line either side (a locked fault's RSD is that alone).
  const Bins side_bins = make_bins(x_ref, z_ref, 0, 0, g.width, g.depth, 4 * R);
  for (std::size_t f = 0; f < g.faults.size(); ++f) {
    const std::vector<Point2>& line = g.faults[f];
    const double Lx = line.back()[0] - line.front()[0], Lz = line.back()[1] - line.front()[1], L = std::hypot(Lx, Lz);
    const double tx = L > 0 ? Lx / L : 1.0, tz = L > 0 ? Lz / L : 0.0;
    FaultProfile prof;
    prof.name = in.faults[f].name;
    std::vector<std::vector<std::uint32_t>> plus, minus;
    for (std::size_t sgi = 0; sgi + 1 < line.size(); ++sgi) {
      const double ax = line[sgi][0], az = line[sgi][1], bx = line[sgi + 1][0] - ax, bz = line[sgi + 1][1] - az;
      const double len = std::hypot(bx, bz);
      if (!(len > 0)) continue;
      const double sx = bx / len, sz = bz / len, nx = -sz, nz = sx;
      const long pieces = std::max(1L, static_cast<long>(std::lround(len / (2 * R))));
      for (long q = 0; q < pieces; ++q) {
        const double a = (static_cast<double>(q) + 0.5) / static_cast<double>(pieces);
        const double px = ax + a * bx, pz = az + a * bz;
        std::vector<std::uint32_t> pl, mi;
        side_bins.around(px, pz, band + 2 * kSqrt3 * R + 2 * R, [&](std::uint32_t p) {
          if (fault_of[p] >= 0) return;
          const double dx = x_ref[p] - px, dz = z_ref[p] - pz;
          const double along = dx * sx + dz * sz, across = dx * nx + dz * nz;
          if (std::abs(along) > 2 * R || std::abs(across) < band || std::abs(across) >= band + 2 * kSqrt3 * R) return;
          // the side by the fault's n = (-t_z, t_x) (FaultProfile), also where a segment turns
          const bool plus_side = (across > 0) == (nx * -tz + nz * tx >= 0);
          (plus_side ? pl : mi).push_back(p);
        });
        if (pl.empty() || mi.empty()) continue;  // at the section's edge
        prof.x.push_back(px);
        prof.z.push_back(pz);
        plus.push_back(std::move(pl));
        minus.push_back(std::move(mi));
      }
    }
    for (std::size_t k = 0; k < ux_steps.size(); ++k) {
      std::vector<double> r(prof.x.size(), 0.0);
      for (std::size_t q = 0; q < prof.x.size(); ++q) {
        auto mean = [&](const std::vector<std::uint32_t>& set) {
          double sum = 0;
          for (std::uint32_t p : set) sum += ux_steps[k][p] * tx + uz_steps[k][p] * tz;
          return sum / static_cast<double>(set.size());
        };
        r[q] = mean(plus[q]) - mean(minus[q]);
      }
      prof.rsd.push_back(std::move(r));
    }
    st.faults.push_back(std::move(prof));
  }
  st.particles = std::move(particle_data);
  tick();
  return st;
}

}  // namespace fourd::geomech
