#include "geomech/random_packing.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"
#include "geomech/particles.h"
#include "geomech/particles_measure.h"

namespace fourd::geomech::particles {

namespace {
constexpr double pi = 3.14159265358979323846;

void check(const RandomPackingSpec& s) {
  if (!(s.width > 0 && s.height > 0))
    throw InputError(fmt::format("random packing: cell {} x {} m: both sides must be > 0", s.width, s.height));
  if (s.n_disks < 2) throw InputError(fmt::format("random packing: n_disks = {}: must be >= 2", s.n_disks));
  if (!(s.radius_ratio >= 1)) throw InputError(fmt::format("random packing: radius_ratio = {}: must be >= 1", s.radius_ratio));
  if (!(s.kn > 0) || !(s.ks >= 0))
    throw InputError(fmt::format("random packing: kn = {} N/m must be > 0, ks = {} N/m >= 0", s.kn, s.ks));
  if (!(s.friction >= 0)) throw InputError(fmt::format("random packing: friction = {}: must be >= 0", s.friction));
  if (!(s.stress >= 0)) throw InputError(fmt::format("random packing: stress = {} Pa: must be >= 0", s.stress));
}
}  // namespace

RandomPacking random_packing(const RandomPackingSpec& spec) {
  check(spec);
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const auto n = static_cast<std::size_t>(spec.n_disks);
  std::vector<double> x(n), z(n), r(n);
  double area = 0;
  for (std::size_t p = 0; p < n; ++p) {
    x[p] = spec.width * U(rng);
    z[p] = spec.height * U(rng);
    r[p] = 1.0 + (spec.radius_ratio - 1.0) * U(rng);
    area += pi * r[p] * r[p];
  }
  const double scale = std::sqrt(0.7 * spec.width * spec.height / area);
  Model m;
  const auto mat = m.add_material({spec.kn, spec.ks, spec.friction, 1.0});
  for (std::size_t p = 0; p < n; ++p) m.add_disk(x[p], z[p], r[p] * scale, mat);
  Options o;
  o.dt = 1;
  o.local_damping = 0.7;
  m.set_options(o);
  m.set_periodic({0, spec.width, 0, spec.height});
  m.finish_setup();
  m.scale_masses(1.0);
  const double target = spec.stress > 0 ? spec.stress : 1e-4 * spec.kn;

  // A servo on the radii, every 100 cycles (PFC's isotropic radius-expansion servo): grow by
  // 0.2 % while no contact carries force, then by at most 0.01 % of the radius per step toward the
  // target (an overlap of 1e-4 of a radius is the target's order), shrinking when above it.
  // Accepted within 30 % of the target with the unbalanced-force ratio below 1e-4 (the stress
  // only has to be small against kn, and the packing jammed).
  long cycles = 0;
  double p = 0;
  for (;;) {
    m.cycle(100);
    cycles += 100;
    const CircleStress s = measure_cell_stress(m);
    p = 0.5 * (s.sxx + s.szz);
    if (std::fabs(p / target - 1.0) < 0.3 && m.unbalanced_ratio() < 1e-4) break;
    if (cycles > spec.max_cycles)
      throw NumericalError(fmt::format("random packing: mean stress {:.4g} Pa against the target {:.4g} Pa, unbalanced "
                                       "ratio {:.3g} after {} cycles: raise max_cycles or lower the target stress",
                                       p, target, m.unbalanced_ratio(), spec.max_cycles));
    const double step = p <= 0 ? 2e-3 : 1e-4 * std::clamp(1.0 - p / target, -1.0, 1.0);
    m.scale_radii(1.0 + step);
  }

  RandomPacking out;
  out.width = spec.width;
  out.height = spec.height;
  const CircleStress s = measure_cell_stress(m);
  out.porosity = s.porosity;
  out.coordination = s.coordination;
  out.stress = 0.5 * (s.sxx + s.szz);
  out.cycles = cycles;
  std::vector<int> contacts(n, 0);
  for (std::size_t k = 0; k < m.n_pairs(); ++k) {
    const Model::PairView v = m.pair(k);
    if (!v.touching) continue;
    ++contacts[v.i];
    ++contacts[v.j];
  }
  double rsum = 0;
  for (std::size_t p2 = 0; p2 < n; ++p2) {
    const double xw = m.x()[p2] - spec.width * std::floor(m.x()[p2] / spec.width);
    const double zw = m.z()[p2] - spec.height * std::floor(m.z()[p2] / spec.height);
    out.disks.push_back({xw, zw, m.radius()[p2], 0, 0, false});
    out.rattlers += contacts[p2] == 0 ? 1 : 0;
    rsum += m.radius()[p2];
  }
  out.mean_radius = rsum / static_cast<double>(n);
  return out;
}

Model bonded_packing(const std::vector<Disk>& disks, const DiskMaterial& material, const Periodic& periodic,
                     double tolerance) {
  Model m;
  const auto mat = m.add_material(material);
  BondType cb;
  cb.kind = BondKind::contact;
  cb.normal_strength = cb.shear_strength = std::numeric_limits<double>::infinity();
  const auto bond = m.add_bond_type(cb);
  for (const Disk& d : disks) m.add_disk(d.x, d.z, d.r, mat);
  Options o;
  o.dt = 1;
  m.set_options(o);
  m.set_periodic(periodic);
  m.finish_setup();
  m.install_bonds(bond, tolerance);
  return m;
}

std::vector<Disk> replicate(const RandomPacking& cell, long n_x, long n_z, double x0, double z0) {
  if (n_x < 1 || n_z < 1) throw InputError(fmt::format("replicate: {} x {} copies: both must be >= 1", n_x, n_z));
  std::vector<Disk> out;
  out.reserve(cell.disks.size() * static_cast<std::size_t>(n_x * n_z));
  for (long bz = 0; bz < n_z; ++bz)
    for (long bx = 0; bx < n_x; ++bx)
      for (const Disk& d : cell.disks)
        out.push_back({x0 + d.x + static_cast<double>(bx) * cell.width, z0 + d.z + static_cast<double>(bz) * cell.height,
                       d.r, static_cast<int>(bz), static_cast<int>(bx), false});
  return out;
}

}  // namespace fourd::geomech::particles
