#include "geomech/particles.h"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/error.h"
#include "core/flush_subnormals.h"

namespace fourd::geomech::particles {

namespace {

constexpr double pi = 3.14159265358979323846;

double harmonic_mean(double a, double b) { return (a > 0 && b > 0) ? 2.0 * a * b / (a + b) : 0.0; }

double sign_of(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

}  // namespace

std::uint32_t Model::add_disk(double x, double z, double radius, std::uint16_t material) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw InputError(fmt::format("particle {}: radius = {} m: must be > 0", x_.size(), radius));
  if (!std::isfinite(x) || !std::isfinite(z))
    throw InputError(fmt::format("particle {}: position ({}, {}) m is not finite", x_.size(), x, z));
  if (material >= materials_.size())
    throw InputError(fmt::format("particle {}: material {} does not exist ({} defined)", x_.size(), material,
                                 materials_.size()));
  const DiskMaterial& mat = materials_[material];
  const double m = mat.density * pi * radius * radius;
  for (auto* v : {&x_, &z_, &r_}) v->push_back(0);
  x_.back() = x;
  z_.back() = z;
  r_.back() = radius;
  for (auto* v : {&vx_, &vz_, &w_, &theta_, &fx_ext_, &fz_ext_, &fcx_, &fcz_}) v->push_back(0.0);
  m_phys_.push_back(m);
  m_.push_back(m);
  inertia_.push_back(0.5 * m * radius * radius);  // (1.18)
  fix_.push_back(0);
  mat_.push_back(material);
  built_ = false;
  return static_cast<std::uint32_t>(x_.size() - 1);
}

std::uint16_t Model::add_material(const DiskMaterial& m) {
  if (!(m.kn > 0)) throw InputError(fmt::format("particle material {}: kn = {} N/m: must be > 0", materials_.size(), m.kn));
  if (!(m.ks >= 0)) throw InputError(fmt::format("particle material {}: ks = {} N/m: must be >= 0", materials_.size(), m.ks));
  if (!(m.friction >= 0))
    throw InputError(fmt::format("particle material {}: friction = {}: must be >= 0", materials_.size(), m.friction));
  if (!(m.density > 0))
    throw InputError(fmt::format("particle material {}: density = {} kg/m^3: must be > 0", materials_.size(), m.density));
  materials_.push_back(m);
  return static_cast<std::uint16_t>(materials_.size() - 1);
}

std::uint16_t Model::add_bond_type(const BondType& b) {
  const std::size_t n = bond_types_.size();
  if (b.kind == BondKind::contact && !(b.normal_strength >= 0 && b.shear_strength >= 0))
    throw InputError(fmt::format("bond type {}: contact-bond strengths ({}, {}) N/m: must be >= 0", n,
                                 b.normal_strength, b.shear_strength));
  if (b.kind == BondKind::parallel) {
    if (!(b.radius_factor > 0))
      throw InputError(fmt::format("bond type {}: parallel-bond radius factor {}: must be > 0", n, b.radius_factor));
    if (!(b.kn >= 0 && b.ks >= 0))
      throw InputError(fmt::format("bond type {}: parallel-bond stiffness ({}, {}) Pa/m: must be >= 0", n, b.kn, b.ks));
    if (!(b.tensile_strength >= 0 && b.shear_strength_pb >= 0))
      throw InputError(fmt::format("bond type {}: parallel-bond strengths ({}, {}) Pa: must be >= 0", n,
                                   b.tensile_strength, b.shear_strength_pb));
  }
  bond_types_.push_back(b);
  return static_cast<std::uint16_t>(n);
}

std::size_t Model::add_wall(const Wall& w) {
  if (!(w.kn > 0)) throw InputError(fmt::format("wall {}: kn = {} N/m: must be > 0", walls_.size(), w.kn));
  if (w.side != 1 && w.side != -1) throw InputError(fmt::format("wall {}: side = {}: must be +1 or -1", walls_.size(), w.side));
  if (w.servo_target && !(w.servo_alpha > 0 && w.servo_alpha <= 1 && w.length > 0))
    throw InputError(fmt::format("wall {}: servo alpha {} must be in (0, 1] and length {} m > 0", walls_.size(),
                                 w.servo_alpha, w.length));
  walls_.push_back(w);
  return walls_.size() - 1;
}

void Model::set_options(const Options& o) {
  if (!(o.dt > 0) || !std::isfinite(o.dt)) throw InputError(fmt::format("particles: dt = {} s: must be > 0", o.dt));
  if (!(o.skin >= 0)) throw InputError(fmt::format("particles: skin = {} m: must be >= 0", o.skin));
  if (!(o.local_damping >= 0 && o.local_damping < 1))
    throw InputError(fmt::format("particles: local damping alpha = {}: must be in [0, 1)", o.local_damping));
  if (!(o.viscous_damping >= 0))
    throw InputError(fmt::format("particles: viscous damping c = {} 1/s: must be >= 0", o.viscous_damping));
  if (!(o.contact_damping >= 0 && o.contact_damping <= 1))
    throw InputError(fmt::format("particles: contact damping ratio = {}: must be in [0, 1]", o.contact_damping));
  const bool rebuild_needed = built_ && o.skin != opt_.skin;
  const bool damping_changed = o.contact_damping != opt_.contact_damping;
  opt_ = o;
  if (rebuild_needed) rebuild();
  else if (built_ && damping_changed) refresh_pair_parameters();
}

void Model::set_periodic(const Periodic& p) {
  if (!std::isfinite(p.shear) || (p.shear != 0 && !(p.width > 0 && p.height > 0 && std::fabs(p.shear) <= 0.5 * p.width)))
    throw InputError(fmt::format("particles: periodic shear = {} m needs a cell periodic in x and z with |shear| <= width / "
                                 "2 (width {} m, height {} m)",
                                 p.shear, p.width, p.height));
  if (!(p.width >= 0) || !(p.height >= 0) || !std::isfinite(p.width) || !std::isfinite(p.height) ||
      !std::isfinite(p.x0) || !std::isfinite(p.z0) || !std::isfinite(p.shear))
    throw InputError(fmt::format("particles: periodic cell width = {} m, height = {} m: must be finite and >= 0 (0: not "
                                 "periodic)",
                                 p.width, p.height));
  periodic_ = p;
  if (built_) rebuild();
}

void Model::strain_affinely(double exx, double ezz, double gamma) {
  if (!(std::fabs(exx) < 0.01 && std::fabs(ezz) < 0.01 && std::fabs(gamma) < 0.01))
    throw InputError(fmt::format("particles: affine strain step ({}, {}, {}): each must be below 0.01", exx, ezz, gamma));
  if (!built_) throw InputError("particles: finish_setup() before strain_affinely()");
  const bool px = periodic_.width > 0, pz = periodic_.height > 0;
  if (gamma != 0 && px != pz)
    throw InputError("particles: a shear step (gamma != 0) on a model periodic along one axis only: a sheared cell needs "
                     "both periods (Lees-Edwards)");
  Periodic p = periodic_;
  p.width *= 1 + exx;
  p.shear = p.shear * (1 + exx) + gamma * p.height;
  p.height *= 1 + ezz;
  if (px && pz && std::fabs(p.shear) > 0.5 * p.width) p.shear -= p.width * std::nearbyint(p.shear / p.width);
  if (!px || !pz) p.shear = 0;
  for (std::size_t k = 0; k < pi_.size(); ++k) {
    const double lx = branch_x(k), lz = branch_z(k), d = std::sqrt(lx * lx + lz * lz);
    const double nx = lx / d, nz = lz / d;
    const double dux = exx * lx + gamma * lz, duz = ezz * lz;
    const double dn = dux * nx + duz * nz, ds = -dux * nz + duz * nx;
    pfs_[k] -= pks_[k] * ds;  // as (1.3) with v_s dt = ds
    if (pbond_[k] == static_cast<std::uint8_t>(BondKind::parallel)) {
      const BondType& bt = bond_types_[ptype_[k]];
      const double A = 2.0 * bt.radius_factor * std::min(r_[pi_[k]], r_[pj_[k]]);
      pbn_[k] -= bt.kn * A * dn;
      pbs_[k] -= bt.ks * A * ds;
    }
  }
  const double x0 = periodic_.x0, z0 = periodic_.z0;
  for (std::size_t p = 0; p < x_.size(); ++p) {
    x_[p] += exx * (x_[p] - x0) + gamma * (z_[p] - z0);
    z_[p] += ezz * (z_[p] - z0);
  }
  periodic_ = p;
  rebuild();
}

Model Model::replicate(long n_x, long n_z) const {
  if (!(periodic_.width > 0 && periodic_.height > 0) || !built_)
    throw InputError("particles: replicate() needs a set-up cell periodic in x and z");
  if (n_x < 1 || n_z < 1) throw InputError(fmt::format("particles: replicate {} x {}: both must be >= 1", n_x, n_z));
  Model out;
  out.materials_ = materials_;
  out.bond_types_ = bond_types_;
  out.opt_ = opt_;
  const std::size_t n = x_.size();
  for (long bz = 0; bz < n_z; ++bz)
    for (long bx = 0; bx < n_x; ++bx)
      for (std::size_t p = 0; p < n; ++p) {
        // copy (bx, bz) is the cell's image bx widths right and bz heights down (each carrying the shear)
        const std::uint32_t q = out.add_disk(x_[p] + static_cast<double>(bx) * periodic_.width +
                                                 static_cast<double>(bz) * periodic_.shear,
                                             z_[p] + static_cast<double>(bz) * periodic_.height, r_[p], mat_[p]);
        out.vx_[q] = vx_[p];
        out.vz_[q] = vz_[p];
        out.w_[q] = w_[p];
        out.theta_[q] = theta_[p];
        out.fix_[q] = fix_[p];
        out.m_[q] = m_[p];
        out.inertia_[q] = inertia_[p];
        out.fx_ext_[q] = fx_ext_[p];
        out.fz_ext_[q] = fz_ext_[p];
      }
  out.scaled_dt_ = scaled_dt_;
  Periodic pr = periodic_;
  pr.width *= static_cast<double>(n_x);
  pr.height *= static_cast<double>(n_z);
  pr.shear *= static_cast<double>(n_z);
  if (std::fabs(pr.shear) > 0.5 * pr.width) pr.shear -= pr.width * std::nearbyint(pr.shear / pr.width);
  out.periodic_ = pr;
  out.finish_setup();
  // Each replica pair (I, J) is the cell's pair of (I mod N, J mod N); swapped, the normal and
  // the tangent both turn over: shear forces keep their sign, the bond moment changes it.
  auto find = [&](std::uint32_t a, std::uint32_t b) -> std::size_t {
    const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | b;
    std::size_t lo = 0, hi = pi_.size();
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      const std::uint64_t k = (static_cast<std::uint64_t>(pi_[mid]) << 32) | pj_[mid];
      if (k < key) lo = mid + 1;
      else hi = mid;
    }
    return lo < pi_.size() && pi_[lo] == a && pj_[lo] == b ? lo : pi_.size();
  };
  for (std::size_t k = 0; k < out.pi_.size(); ++k) {
    const std::uint32_t a = out.pi_[k] % n, b = out.pj_[k] % n;
    const bool swapped = a > b;
    const std::size_t c = swapped ? find(b, a) : find(a, b);
    if (c == pi_.size()) continue;
    out.pfs_[k] = pfs_[c];
    out.pbond_[k] = pbond_[c];
    out.ptype_[k] = ptype_[c];
    out.pstn_[k] = pstn_[c];
    out.psts_[k] = psts_[c];
    out.pbn_[k] = pbn_[c];
    out.pbs_[k] = pbs_[c];
    out.pbm_[k] = swapped ? -pbm_[c] : pbm_[c];
  }
  // A bond stretched beyond the skin stays listed in the cell but is not found by distance in
  // the replica: refused rather than lost.
  const long copies = n_x * n_z;
  if (out.n_bonds() != copies * n_bonds())
    throw InputError(fmt::format("particles: replicate(): the replica holds {} bonds, {} x {} expected: a bond of the cell is "
                                 "stretched beyond the neighbour-list skin; enlarge the skin (Options::skin) first",
                                 out.n_bonds(), copies, n_bonds()));
  return out;
}

void Model::set_material(std::uint16_t m, const DiskMaterial& material) {
  if (m >= materials_.size()) throw InputError(fmt::format("particle material {} does not exist", m));
  if (!(material.kn > 0) || !(material.ks >= 0) || !(material.friction >= 0) || !(material.density > 0))
    throw InputError(fmt::format("particle material {}: kn {} N/m > 0, ks {} N/m >= 0, friction {} >= 0, density {} "
                                 "kg/m^3 > 0 required",
                                 m, material.kn, material.ks, material.friction, material.density));
  materials_[m] = material;
  if (built_) refresh_pair_parameters();
}

void Model::check_setup() const {
  if (x_.empty()) throw InputError("particles: the model has no disks");
  if (!(opt_.dt > 0)) throw InputError("particles: set_options() with dt > 0 before finish_setup()");
}

void Model::finish_setup() {
  check_setup();
  x_built_ = x_;
  z_built_ = z_;
  rebuild();
}

long Model::install_bonds(std::uint16_t type, double tolerance) {
  return install_bonds(type, tolerance, [](std::uint32_t, std::uint32_t) { return true; });
}

void Model::set_bond_strengths(std::size_t k, double normal, double shear) {
  if (k >= pi_.size() || pbond_[k] == 0)
    throw InputError(fmt::format("particles: set_bond_strengths: pair {} has no intact bond", k));
  if (!(normal >= 0 && shear >= 0))
    throw InputError(fmt::format("particles: bond strengths ({:g}, {:g}) of pair {}: must be >= 0", normal, shear, k));
  pstn_[k] = normal;
  psts_[k] = shear;
}

// The contact list: every pair closer than R_i + R_j + skin by cell lists (cell side
// 2 R_max + skin, so candidates lie in the 3 x 3 cells around a disk), plus every bonded pair,
// with the history (shear force, bond state and forces) of pairs already listed carried over.
void Model::rebuild() {
  const std::size_t n = x_.size();
  const double r_min = *std::min_element(r_.begin(), r_.end());
  const double r_max = *std::max_element(r_.begin(), r_.end());
  const double skin = opt_.skin > 0 ? opt_.skin : 0.1 * r_min;
  cell_ = 2.0 * r_max + skin;
  // Per axis: origin, number of cells, cell side, period (0: not periodic).
  struct Axis {
    double origin, side, period;
    long cells;
  };
  // A sheared cell is binned in the sheared coordinate xi = x - gamma (z - z0), periodic in xi;
  // two disks within a reach D differ by at most D (1 + |gamma|) in xi.
  const double gamma = periodic_.height > 0 ? periodic_.shear / periodic_.height : 0.0;
  auto make_axis = [&](const std::vector<double>& c, double p0, double period, double stretch, const char* name) {
    if (period > 0) {
      if (period < 2.0 * cell_ * stretch)
        throw InputError(fmt::format("particles: periodic {} = {} m is shorter than twice the largest reach 2 (2 R_max + "
                                     "skin) = {} m: use a larger cell or smaller disks",
                                     name, period, 2.0 * cell_ * stretch));
      const long cells = std::max<long>(1, static_cast<long>(period / (cell_ * stretch)));
      return Axis{p0, period / static_cast<double>(cells), period, cells};
    }
    const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
    return Axis{*lo, cell_, 0.0, std::max<long>(1, static_cast<long>((*hi - *lo) / cell_) + 1)};
  };
  std::vector<double> xi;
  if (gamma != 0) {
    xi.resize(n);
    for (std::size_t p = 0; p < n; ++p) xi[p] = x_[p] - gamma * (z_[p] - periodic_.z0);
  }
  const std::vector<double>& xb = gamma != 0 ? xi : x_;
  const Axis ax = make_axis(xb, periodic_.x0, periodic_.width, 1.0 + std::fabs(gamma), "width");
  const Axis az = make_axis(z_, periodic_.z0, periodic_.height, 1.0, "height");
  const long nxc = ax.cells, nzc = az.cells;
  if (static_cast<double>(nxc) * static_cast<double>(nzc) > 4.0 * static_cast<double>(n) + 1e6)
    throw NumericalError(fmt::format("particles: the model spans {} x {} cells of {:.4g} m for {} disks: a disk has "
                                     "flown far away (at cycle {}); reduce dt or check the loads",
                                     nxc, nzc, cell_, n, cycle_));
  auto cell_index = [](const Axis& a, double c) {
    const long q = static_cast<long>(std::floor((c - a.origin) / a.side));
    if (a.period > 0) return ((q % a.cells) + a.cells) % a.cells;
    return std::min(a.cells - 1, std::max(0L, q));
  };
  // The nearest image's shift (ox, oz) of a branch (dx, dz): n periods in z (carrying n shears
  // in x), then m in x.
  auto image_shift = [&](double dx, double dz) {
    double ox = 0, oz = 0;
    if (az.period > 0) {
      const double nz_ = -std::nearbyint(dz / az.period);
      oz = nz_ * az.period;
      ox = nz_ * periodic_.shear;
    }
    if (ax.period > 0) ox += -ax.period * std::nearbyint((dx + ox) / ax.period);
    return std::array<double, 2>{ox, oz};
  };
  std::vector<long> cell_of(n);
  std::vector<std::uint32_t> cell_start(static_cast<std::size_t>(nxc * nzc) + 1, 0), order(n);
  for (std::size_t p = 0; p < n; ++p) {
    cell_of[p] = cell_index(az, z_[p]) * nxc + cell_index(ax, xb[p]);
    ++cell_start[static_cast<std::size_t>(cell_of[p]) + 1];
  }
  std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t p = 0; p < n; ++p) order[fill[static_cast<std::size_t>(cell_of[p])]++] = static_cast<std::uint32_t>(p);
  }
  // A periodic axis of fewer than 3 cells visits a cell twice: partners are made unique.
  const bool repeats = (ax.period > 0 && nxc < 3) || (az.period > 0 && nzc < 3);

  // New candidate pairs, per disk i its partners j > i, sorted.
  const int n_threads = omp_get_max_threads();
  std::vector<std::vector<std::uint64_t>> found(static_cast<std::size_t>(n_threads));
#pragma omp parallel num_threads(n_threads)
  {
    std::vector<std::uint64_t>& mine = found[static_cast<std::size_t>(omp_get_thread_num())];
    std::vector<std::uint32_t> partners;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      partners.clear();
      const long cx = cell_of[i] % nxc, cz = cell_of[i] / nxc;
      for (long dz = -1; dz <= 1; ++dz) {
        long qz = cz + dz;
        if (az.period > 0) qz = (qz + nzc) % nzc;
        else if (qz < 0 || qz >= nzc) continue;
        for (long dx = -1; dx <= 1; ++dx) {
          long qx = cx + dx;
          if (ax.period > 0) qx = (qx + nxc) % nxc;
          else if (qx < 0 || qx >= nxc) continue;
          const std::size_t c = static_cast<std::size_t>(qz * nxc + qx);
          for (std::uint32_t s = cell_start[c]; s < cell_start[c + 1]; ++s) {
            const std::uint32_t j = order[s];
            if (j <= i) continue;
            double ddx = x_[j] - x_[i], ddz = z_[j] - z_[i];
            const auto o = image_shift(ddx, ddz);
            ddx += o[0];
            ddz += o[1];
            const double reach = r_[i] + r_[j] + skin;
            if (ddx * ddx + ddz * ddz < reach * reach) partners.push_back(j);
          }
        }
      }
      std::sort(partners.begin(), partners.end());
      if (repeats) partners.erase(std::unique(partners.begin(), partners.end()), partners.end());
      for (std::uint32_t j : partners) mine.push_back((static_cast<std::uint64_t>(i) << 32) | j);
    }
  }
  // Static schedule: threads hold ascending ranges of i, so the concatenation is sorted.
  std::vector<std::uint64_t> fresh;
  for (auto& f : found) fresh.insert(fresh.end(), f.begin(), f.end());

  // Merge with the old list (sorted the same way): carry history, keep bonded pairs.
  const std::size_t n_old = pi_.size();
  std::vector<std::uint32_t> ni, nj;
  std::vector<std::uint8_t> nbond;
  std::vector<std::uint16_t> ntype;
  std::vector<double> nfs, nbn, nbs, nbm, nfx, nfz, nmi, nmj, nstn, nsts;
  const std::size_t cap = fresh.size() + n_old;
  for (auto* v : {&nfs, &nbn, &nbs, &nbm, &nfx, &nfz, &nmi, &nmj, &nstn, &nsts}) v->reserve(cap);
  const bool have_results = pfx_.size() == n_old;
  ni.reserve(cap);
  nj.reserve(cap);
  nbond.reserve(cap);
  ntype.reserve(cap);
  auto push = [&](std::uint64_t key, std::size_t old) {
    ni.push_back(static_cast<std::uint32_t>(key >> 32));
    nj.push_back(static_cast<std::uint32_t>(key & 0xffffffffu));
    const bool has = old < n_old;
    nfs.push_back(has ? pfs_[old] : 0.0);
    nbond.push_back(has ? pbond_[old] : 0);
    ntype.push_back(has ? ptype_[old] : 0);
    nstn.push_back(has ? pstn_[old] : 0.0);
    nsts.push_back(has ? psts_[old] : 0.0);
    nbn.push_back(has ? pbn_[old] : 0.0);
    nbs.push_back(has ? pbs_[old] : 0.0);
    nbm.push_back(has ? pbm_[old] : 0.0);
    // The last cycle's results too (pair_force(), measure_stress() read them); a new pair had
    // no force: it was beyond the skin.
    const bool res = has && have_results;
    nfx.push_back(res ? pfx_[old] : 0.0);
    nfz.push_back(res ? pfz_[old] : 0.0);
    nmi.push_back(res ? pmi_[old] : 0.0);
    nmj.push_back(res ? pmj_[old] : 0.0);
  };
  std::size_t a = 0, b = 0;
  auto old_key = [&](std::size_t k) { return (static_cast<std::uint64_t>(pi_[k]) << 32) | pj_[k]; };
  while (a < fresh.size() || b < n_old) {
    if (b >= n_old || (a < fresh.size() && fresh[a] < old_key(b))) {
      push(fresh[a++], n_old);
    } else if (a >= fresh.size() || old_key(b) < fresh[a]) {
      if (pbond_[b] != 0) push(old_key(b), b);  // a bonded pair stretched beyond the skin stays
      ++b;
    } else {
      push(fresh[a++], b++);
    }
  }
  pi_ = std::move(ni);
  pj_ = std::move(nj);
  pfs_ = std::move(nfs);
  pbond_ = std::move(nbond);
  ptype_ = std::move(ntype);
  pstn_ = std::move(nstn);
  psts_ = std::move(nsts);
  pbn_ = std::move(nbn);
  pbs_ = std::move(nbs);
  pbm_ = std::move(nbm);
  pfx_ = std::move(nfx);
  pfz_ = std::move(nfz);
  pmi_ = std::move(nmi);
  pmj_ = std::move(nmj);
  if (is_periodic()) {
    pox_.resize(pi_.size());
    poz_.resize(pi_.size());
    for (std::size_t k = 0; k < pi_.size(); ++k) {
      const auto o = image_shift(x_[pj_[k]] - x_[pi_[k]], z_[pj_[k]] - z_[pi_[k]]);
      pox_[k] = o[0];
      poz_[k] = o[1];
    }
  } else {
    pox_.clear();
    poz_.clear();
  }
  refresh_pair_parameters();
  if (scaled_dt_ > 0) scale_masses(scaled_dt_);  // new contacts, new scaled masses (as PFC)
  build_gather();
  x_built_ = x_;
  z_built_ = z_;
  built_ = true;
}

void Model::refresh_pair_parameters() {
  const std::size_t np = pi_.size();
  for (auto* v : {&pkn_, &pks_, &pmu_, &pcn_, &pcs_}) v->resize(np);
  const double beta = opt_.contact_damping;
  for (std::size_t k = 0; k < np; ++k) {
    const DiskMaterial& a = materials_[mat_[pi_[k]]];
    const DiskMaterial& b = materials_[mat_[pj_[k]]];
    pkn_[k] = harmonic_mean(a.kn, b.kn);
    pks_[k] = harmonic_mean(a.ks, b.ks);
    pmu_[k] = std::min(a.friction, b.friction);
    // A disk held in both translations is an infinite mass for the damper.
    const bool held_i = (fix_[pi_[k]] & (fix_x | fix_z)) == (fix_x | fix_z), held_j = (fix_[pj_[k]] & (fix_x | fix_z)) == (fix_x | fix_z);
    const double mi = m_[pi_[k]], mj = m_[pj_[k]];
    const double m_eff = held_i ? mj : held_j ? mi : mi * mj / (mi + mj);
    pcn_[k] = 2.0 * beta * std::sqrt(m_eff * pkn_[k]);
    pcs_[k] = 2.0 * beta * std::sqrt(m_eff * pks_[k]);
  }
}

void Model::build_gather() {
  const std::size_t n = x_.size(), np = pi_.size();
  gather_start_.assign(n + 1, 0);
  for (std::size_t k = 0; k < np; ++k) {
    ++gather_start_[pi_[k] + 1];
    ++gather_start_[pj_[k] + 1];
  }
  std::partial_sum(gather_start_.begin(), gather_start_.end(), gather_start_.begin());
  gather_.resize(2 * np);
  std::vector<std::uint32_t> fill(gather_start_.begin(), gather_start_.end() - 1);
  for (std::size_t k = 0; k < np; ++k) {
    gather_[fill[pi_[k]]++] = static_cast<std::uint32_t>(2 * k);
    gather_[fill[pj_[k]]++] = static_cast<std::uint32_t>(2 * k + 1);
  }
}

// Gershgorin row sums of K over the free degrees of freedom, per disk and dof (x, z, rotation).
// Per contact K = Kn g_n g_n^T + Ks g_s g_s^T + Kb g_b g_b^T over the six degrees of freedom
// (u_i, theta_i, u_j, theta_j), Kn, Ks with the parallel bond's kn_b A, ks_b A and Kb = kn_b I;
// row a gets Kn |g_n,a| sum |g_n| + Ks |g_s,a| sum |g_s| + Kb |g_b,a| sum |g_b| over the free
// ones (an upper bound of sum_b |K_ab|). mass_scaled: the rows of M^-1/2 K M^-1/2 instead (g
// scaled by 1 / sqrt(mass)), which compare a rotation's inertia with a translation's mass like
// with like, so that their bound does not degrade with the disk size. Walls add kn (/ m).
void Model::gershgorin_rows(bool mass_scaled, std::vector<double>& rx, std::vector<double>& rz,
                            std::vector<double>& rr) const {
  const std::size_t n = x_.size();
  rx.assign(n, 0.0);
  rz.assign(n, 0.0);
  rr.assign(n, 0.0);
  for (std::size_t k = 0; k < pi_.size(); ++k) {
    const std::uint32_t i = pi_[k], j = pj_[k];
    const double dx = branch_x(k), dz = branch_z(k), d = std::sqrt(dx * dx + dz * dz);
    const double nx = dx / d, nz = dz / d, tx = -nz, tz = nx;
    double Kn = pkn_[k], Ks = pks_[k], Kb = 0;
    if (pbond_[k] == static_cast<std::uint8_t>(BondKind::parallel)) {
      const BondType& bt = bond_types_[ptype_[k]];
      const double rb = bt.radius_factor * std::min(r_[i], r_[j]);
      Kn += bt.kn * 2.0 * rb;
      Ks += bt.ks * 2.0 * rb;
      Kb = bt.kn * 2.0 * rb * rb * rb / 3.0;
    }
    // dofs: 0 u_ix, 1 u_iz, 2 theta_i, 3 u_jx, 4 u_jz, 5 theta_j
    const double si = mass_scaled ? 1.0 / std::sqrt(m_[i]) : 1.0, sj = mass_scaled ? 1.0 / std::sqrt(m_[j]) : 1.0;
    const double qi = mass_scaled ? 1.0 / std::sqrt(inertia_[i]) : 1.0, qj = mass_scaled ? 1.0 / std::sqrt(inertia_[j]) : 1.0;
    const bool free_[6] = {!(fix_[i] & fix_x), !(fix_[i] & fix_z), !(fix_[i] & fix_rotation),
                           !(fix_[j] & fix_x), !(fix_[j] & fix_z), !(fix_[j] & fix_rotation)};
    const double gn[6] = {-nx * si, -nz * si, 0.0, nx * sj, nz * sj, 0.0};
    const double gs[6] = {-tx * si, -tz * si, -r_[i] * qi, tx * sj, tz * sj, -r_[j] * qj};
    const double gb[6] = {0.0, 0.0, -qi, 0.0, 0.0, qj};
    double Sn = 0, Ss = 0, Sb = 0;
    for (int a = 0; a < 6; ++a)
      if (free_[a]) {
        Sn += std::fabs(gn[a]);
        Ss += std::fabs(gs[a]);
        Sb += std::fabs(gb[a]);
      }
    double row[6];
    for (int a = 0; a < 6; ++a)
      row[a] = free_[a] ? Kn * std::fabs(gn[a]) * Sn + Ks * std::fabs(gs[a]) * Ss + Kb * std::fabs(gb[a]) * Sb : 0.0;
    rx[i] += row[0];
    rz[i] += row[1];
    rr[i] += row[2];
    rx[j] += row[3];
    rz[j] += row[4];
    rr[j] += row[5];
  }
  for (const Wall& wall : walls_)
    for (std::size_t p = 0; p < n; ++p) {
      const double c = wall.axis == Wall::Axis::x ? x_[p] : z_[p];
      if (wall.side * (c - wall.position) < r_[p] + cell_)
        (wall.axis == Wall::Axis::x ? rx : rz)[p] += mass_scaled ? wall.kn / m_[p] : wall.kn;
    }
  for (std::size_t p = 0; p < n; ++p) {
    if (fix_[p] & fix_x) rx[p] = 0;
    if (fix_[p] & fix_z) rz[p] = 0;
    if (fix_[p] & fix_rotation) rr[p] = 0;
  }
}

double Model::critical_timestep() const {
  const std::size_t n = x_.size();
  std::vector<double> rx, rz, rr;
  gershgorin_rows(true, rx, rz, rr);
  double lambda = 0;  // held degrees of freedom have zero rows
  for (std::size_t p = 0; p < n; ++p) lambda = std::max({lambda, rx[p], rz[p], rr[p]});
  return lambda > 0 ? 2.0 / std::sqrt(lambda) : std::numeric_limits<double>::infinity();
}

void Model::scale_masses(double dt) {
  if (!(dt > 0)) throw InputError(fmt::format("particles: density scaling needs dt > 0, got {}", dt));
  if (pi_.empty() && !built_) throw InputError("particles: finish_setup() before scale_masses()");
  std::vector<double> kx, kz, kr;
  gershgorin_rows(false, kx, kz, kr);
  for (std::size_t p = 0; p < x_.size(); ++p) {
    const double kt = std::max(kx[p], kz[p]);  // one mass for both translations
    if (kt > 0) m_[p] = kt * dt * dt;
    if (kr[p] > 0) inertia_[p] = kr[p] * dt * dt;
  }
  opt_.dt = dt;
  scaled_dt_ = dt;
  refresh_pair_parameters();
}

void Model::physical_masses() {
  scaled_dt_ = 0;
  for (std::size_t p = 0; p < x_.size(); ++p) {
    m_[p] = m_phys_[p];
    inertia_[p] = 0.5 * m_phys_[p] * r_[p] * r_[p];
  }
  if (built_) refresh_pair_parameters();
}

void Model::scale_radii(double factor) {
  if (!(factor > 0) || !std::isfinite(factor))
    throw InputError(fmt::format("particles: radius factor = {}: must be > 0", factor));
  for (std::size_t p = 0; p < x_.size(); ++p) {
    r_[p] *= factor;
    m_phys_[p] = materials_[mat_[p]].density * pi * r_[p] * r_[p];
    if (scaled_dt_ == 0) {
      m_[p] = m_phys_[p];
      inertia_[p] = 0.5 * m_phys_[p] * r_[p] * r_[p];
    }
  }
  if (built_) rebuild();
}

long Model::n_contacts() const {
  long n = 0;
  for (std::size_t k = 0; k < pi_.size(); ++k) n += pair(k).touching ? 1 : 0;
  return n;
}

long Model::n_bonds() const {
  long n = 0;
  for (std::uint8_t b : pbond_) n += b != 0 ? 1 : 0;
  return n;
}

Model::PairView Model::pair(std::size_t k) const {
  const std::uint32_t i = pi_[k], j = pj_[k];
  const double dx = branch_x(k), dz = branch_z(k), d = std::sqrt(dx * dx + dz * dz);
  const double un = r_[i] + r_[j] - d;
  PairView v{};
  v.i = i;
  v.j = j;
  v.nx = dx / d;
  v.nz = dz / d;
  v.d = d;
  v.bond = static_cast<BondKind>(pbond_[k]);
  v.touching = un > 0 || pbond_[k] != 0;
  const bool spring = un > 0 || pbond_[k] == static_cast<std::uint8_t>(BondKind::contact);
  v.fn = spring ? pkn_[k] * un : 0.0;
  v.fs = spring ? pfs_[k] : 0.0;
  v.fn_bond = pbn_[k];
  v.fs_bond = pbs_[k];
  v.m_bond = pbm_[k];
  return v;
}

double Model::strain_energy() const {
  double e = 0;
  for (std::size_t k = 0; k < pi_.size(); ++k) {
    const PairView v = pair(k);
    if (v.fn != 0) e += v.fn * v.fn / (2.0 * pkn_[k]);
    if (v.fs != 0 && pks_[k] > 0) e += v.fs * v.fs / (2.0 * pks_[k]);
    if (v.bond == BondKind::parallel) {
      const BondType& bt = bond_types_[ptype_[k]];
      const double rb = bt.radius_factor * std::min(r_[v.i], r_[v.j]);
      const double A = 2.0 * rb, I = 2.0 * rb * rb * rb / 3.0;
      if (bt.kn > 0) e += v.fn_bond * v.fn_bond / (2.0 * bt.kn * A) + v.m_bond * v.m_bond / (2.0 * bt.kn * I);
      if (bt.ks > 0) e += v.fs_bond * v.fs_bond / (2.0 * bt.ks * A);
    }
  }
  for (const Wall& wall : walls_) {
    for (std::size_t p = 0; p < x_.size(); ++p) {
      const double c = wall.axis == Wall::Axis::x ? x_[p] : z_[p];
      const double ov = r_[p] - wall.side * (c - wall.position);
      if (ov > 0) e += 0.5 * wall.kn * ov * ov;
    }
  }
  return e;
}

void Model::cycle(long n) {
  if (!built_) throw InputError("particles: finish_setup() before cycle()");
  if (n <= 0) return;
  const std::size_t n_broken = broken_.size();
  const bool periodic = is_periodic();
  if (opt_.track_energy) periodic ? cycle_impl<true, true>(n) : cycle_impl<true, false>(n);
  else periodic ? cycle_impl<false, true>(n) : cycle_impl<false, false>(n);
  std::sort(broken_.begin() + static_cast<long>(n_broken), broken_.end(), [](const BrokenBond& a, const BrokenBond& b) {
    return a.cycle != b.cycle ? a.cycle < b.cycle : (a.i != b.i ? a.i < b.i : a.j < b.j);
  });
}

template <bool Track, bool IsPeriodic>
void Model::cycle_impl(long n_cycles) {
  const double dt = opt_.dt;
  const double alpha = opt_.local_damping, c_visc = opt_.viscous_damping;
  const double gx = opt_.gravity_x, gz = opt_.gravity_z;
  const double skin = opt_.skin > 0 ? opt_.skin : 0.1 * *std::min_element(r_.begin(), r_.end());
  const double half_skin2 = 0.25 * skin * skin;
  constexpr std::uint8_t contact_bond = static_cast<std::uint8_t>(BondKind::contact);
  constexpr std::uint8_t parallel_bond = static_cast<std::uint8_t>(BondKind::parallel);
  const std::size_t n_walls = walls_.size();

  // Shared between the threads of the region; reset by one thread per cycle.
  double e_strain = 0, e_kin = 0, d_fric = 0, d_local = 0, d_visc = 0, d_visc_contacts = 0, e_break = 0, w_ext = 0;
  double max_move2 = 0;
  long bad_disk = -1;
  std::string failure;
  pair_blocks_.resize((pi_.size() + kBlock - 1) / kBlock);
  disk_blocks_.resize((x_.size() + kBlock - 1) / kBlock * (2 + 2 * n_walls));

#pragma omp parallel
  {
  const FlushSubnormals flush_subnormals;  // precursors ahead of a wave decay to subnormals
  for (long c = 0; c < n_cycles; ++c) {
    const std::size_t np = pi_.size(), n = x_.size();
    const std::uint32_t* PI = pi_.data();
    const std::uint32_t* PJ = pj_.data();
    const double *X = x_.data(), *Z = z_.data(), *R = r_.data(), *VX = vx_.data(), *VZ = vz_.data(), *W = w_.data();
    double *FS = pfs_.data(), *BN = pbn_.data(), *BS = pbs_.data(), *BM = pbm_.data();
    const double *STN = pstn_.data(), *STS = psts_.data();
    double *FX = pfx_.data(), *FZ = pfz_.data(), *MI = pmi_.data(), *MJ = pmj_.data();
    const double *OX = pox_.data(), *OZ = poz_.data();
    std::uint8_t* BOND = pbond_.data();

    // Sums that steer the run (the unbalanced-force ratio, the walls' forces for the servo) are
    // taken per fixed block and added in block order by one thread: the same bits on any thread
    // count. The energies (reported only) are plain reductions.
    const std::size_t n_pair_blocks = (np + kBlock - 1) / kBlock, n_disk_blocks = (n + kBlock - 1) / kBlock;
#pragma omp for schedule(static) reduction(+ : e_strain, d_fric, d_visc_contacts, e_break)
    for (std::size_t blk = 0; blk < n_pair_blocks; ++blk) {
    double block_contact_sum = 0;
    const std::size_t k_end = std::min(np, (blk + 1) * kBlock);
    for (std::size_t k = blk * kBlock; k < k_end; ++k) {
      const std::uint32_t i = PI[k], j = PJ[k];
      double dx = X[j] - X[i], dz = Z[j] - Z[i];
      if constexpr (IsPeriodic) {
        dx += OX[k];
        dz += OZ[k];
      }
      const double d = std::sqrt(dx * dx + dz * dz);
      const double un = R[i] + R[j] - d;
      const std::uint8_t bond = BOND[k];
      if (un <= 0 && bond == 0) {
        FS[k] = 0;
        FX[k] = FZ[k] = MI[k] = MJ[k] = 0;
        continue;
      }
      const double inv = 1.0 / d, nx = dx * inv, nz = dz * inv, tx = -nz, tz = nx;
      const double ri = R[i] - 0.5 * un, rj = R[j] - 0.5 * un;  // centres to the contact point
      const double dvx = VX[j] - VX[i], dvz = VZ[j] - VZ[i];
      const double vn = dvx * nx + dvz * nz;
      const double vs = dvx * tx + dvz * tz - W[i] * ri - W[j] * rj;
      const double kn = pkn_[k], ks = pks_[k];
      double fn = 0, fs = 0;
      const bool spring = un > 0 || bond == contact_bond;
      if (spring) {
        fn = kn * un;
        const double fs_old = FS[k];
        fs = fs_old - ks * vs * dt;
        if (bond == contact_bond) {
          const bool tension = -fn >= STN[k], shear = !tension && std::fabs(fs) >= STS[k];
          if (tension || shear) {
            BOND[k] = 0;
            const double e0 = fn * fn / (2.0 * kn) + (ks > 0 ? fs * fs / (2.0 * ks) : 0.0);
            if (un <= 0) {
              fn = fs = 0;
            } else if (std::fabs(fs) > pmu_[k] * fn) {
              fs = pmu_[k] * fn * sign_of(fs);
            }
            if (Track) e_break += e0 - (fn * fn / (2.0 * kn) + (ks > 0 ? fs * fs / (2.0 * ks) : 0.0));
#pragma omp critical(fourd_particles_broken)
            broken_.push_back({X[i] + ri * nx, Z[i] + ri * nz, std::atan2(nz, nx), tension ? 1 : 2, cycle_ + 1,
                               2.0 * std::min(R[i], R[j]), i, j});
          }
        } else {
          const double cap = pmu_[k] * fn;
          if (std::fabs(fs) > cap) {
            const double fs_new = cap * sign_of(fs);
            if (Track && ks > 0)
              d_fric += -vs * dt * 0.5 * (fs_old + fs_new) - (fs_new * fs_new - fs_old * fs_old) / (2.0 * ks);
            fs = fs_new;
          }
        }
      }
      FS[k] = fs;
      double bn = 0, bs = 0, bm = 0;
      if (BOND[k] == parallel_bond) {
        const BondType& bt = bond_types_[ptype_[k]];
        const double rb = bt.radius_factor * std::min(R[i], R[j]);
        const double A = 2.0 * rb, I = 2.0 * rb * rb * rb / 3.0;
        bn = BN[k] - bt.kn * A * vn * dt;
        bs = BS[k] - bt.ks * A * vs * dt;
        bm = BM[k] - bt.kn * I * (W[j] - W[i]) * dt;
        const double sigma = -bn / A + std::fabs(bm) * rb / I, tau = std::fabs(bs) / A;
        const bool tension = sigma >= STN[k], shear = !tension && tau >= STS[k];
        if (tension || shear) {
          if (Track)
            e_break += (bt.kn > 0 ? bn * bn / (2.0 * bt.kn * A) + bm * bm / (2.0 * bt.kn * I) : 0.0) +
                       (bt.ks > 0 ? bs * bs / (2.0 * bt.ks * A) : 0.0);
          BOND[k] = 0;
          bn = bs = bm = 0;
#pragma omp critical(fourd_particles_broken)
          broken_.push_back({X[i] + ri * nx, Z[i] + ri * nz, std::atan2(nz, nx), tension ? 1 : 2, cycle_ + 1, 2.0 * rb,
                             i, j});
        } else if (Track) {
          e_strain += (bt.kn > 0 ? bn * bn / (2.0 * bt.kn * A) + bm * bm / (2.0 * bt.kn * I) : 0.0) +
                      (bt.ks > 0 ? bs * bs / (2.0 * bt.ks * A) : 0.0);
        }
        BN[k] = bn;
        BS[k] = bs;
        BM[k] = bm;
      }
      if (Track) e_strain += (fn != 0 ? fn * fn / (2.0 * kn) : 0.0) + (fs != 0 && ks > 0 ? fs * fs / (2.0 * ks) : 0.0);
      double f_normal = fn + bn, f_shear = fs + bs;
      if (pcn_[k] > 0 || pcs_[k] > 0) {
        const double dn = pcn_[k] * vn, ds = pcs_[k] * vs;
        f_normal -= dn;
        f_shear -= ds;
        if (Track) d_visc_contacts += (dn * vn + ds * vs) * dt;
      }
      block_contact_sum += std::fabs(f_normal) + std::fabs(f_shear);
      FX[k] = f_normal * nx + f_shear * tx;
      FZ[k] = f_normal * nz + f_shear * tz;
      MI[k] = -ri * f_shear - bm;
      MJ[k] = -rj * f_shear + bm;
    }
    pair_blocks_[blk] = block_contact_sum;
    }

#pragma omp for schedule(static) reduction(+ : e_strain, e_kin, d_local, d_visc, w_ext) reduction(max : max_move2)
    for (std::size_t blk = 0; blk < n_disk_blocks; ++blk) {
    // per block: unbalanced sum, wall-force sum, then per wall its force and contacts
    double* sums = &disk_blocks_[blk * (2 + 2 * n_walls)];
    for (std::size_t q = 0; q < 2 + 2 * n_walls; ++q) sums[q] = 0;
    const std::size_t p_end = std::min(n, (blk + 1) * kBlock);
    for (std::size_t p = blk * kBlock; p < p_end; ++p) {
      double fx = 0, fz = 0, mo = 0;
      for (std::uint32_t s = gather_start_[p]; s < gather_start_[p + 1]; ++s) {
        const std::uint32_t e = gather_[s], k = e >> 1;
        if (e & 1u) {
          fx += FX[k];
          fz += FZ[k];
          mo += MJ[k];
        } else {
          fx -= FX[k];
          fz -= FZ[k];
          mo += MI[k];
        }
      }
      fcx_[p] = fx;
      fcz_[p] = fz;
      // Loads: gravity on the physical mass and the external force; walls (springs).
      const double lx = m_phys_[p] * gx + fx_ext_[p], lz = m_phys_[p] * gz + fz_ext_[p];
      double wx = 0, wz = 0;
      for (std::size_t q = 0; q < n_walls; ++q) {
        const Wall& wall = walls_[q];
        const double coord = wall.axis == Wall::Axis::x ? x_[p] : z_[p];
        const double ov = r_[p] - wall.side * (coord - wall.position);
        if (ov > 0) {
          const double f = wall.kn * ov;
          (wall.axis == Wall::Axis::x ? wx : wz) += wall.side * f;
          sums[2 + 2 * q] += f;
          sums[3 + 2 * q] += 1;
          if (Track) e_strain += 0.5 * f * ov;
        }
      }
      const double m = m_[p], I = inertia_[p];
      const double vx0 = vx_[p], vz0 = vz_[p], w0 = w_[p];
      const std::uint8_t fixed = fix_[p];
      const double ftx = fx + wx + lx, ftz = fz + wz + lz;
      double vx1 = vx0, vz1 = vz0, w1 = w0;
      double localx = 0, localz = 0, localr = 0;  // (1.26)
      if (!(fixed & fix_x)) sums[0] += std::fabs(ftx);
      if (!(fixed & fix_z)) sums[0] += std::fabs(ftz);
      sums[1] += std::fabs(wx) + std::fabs(wz);
      if (!(fixed & fix_x)) {
        localx = -alpha * std::fabs(ftx) * sign_of(vx0);
        vx1 = vx0 + ((ftx + localx) / m - c_visc * vx0) * dt;
      }
      if (!(fixed & fix_z)) {
        localz = -alpha * std::fabs(ftz) * sign_of(vz0);
        vz1 = vz0 + ((ftz + localz) / m - c_visc * vz0) * dt;
      }
      if (!(fixed & fix_rotation)) {
        localr = -alpha * std::fabs(mo) * sign_of(w0);
        w1 = w0 + ((mo + localr) / I - c_visc * w0) * dt;
      }
      if (!std::isfinite(vx1) || !std::isfinite(vz1) || !std::isfinite(w1)) {
#pragma omp atomic write
        bad_disk = static_cast<long>(p);
      }
      vx_[p] = vx1;
      vz_[p] = vz1;
      w_[p] = w1;
      x_[p] += vx1 * dt;
      z_[p] += vz1 * dt;
      theta_[p] += w1 * dt;
      const double ex = x_[p] - x_built_[p], ez = z_[p] - z_built_[p];
      max_move2 = std::max(max_move2, ex * ex + ez * ez);
      if (Track) {
        // Whole-step velocities (the average of the two half steps) for the kinetic energy and
        // the power of the forces: m (v1 - v0) / dt = F exactly, so K changes by F . v_avg dt.
        const double ax = 0.5 * (vx0 + vx1), az = 0.5 * (vz0 + vz1), ar = 0.5 * (w0 + w1);
        e_kin += 0.5 * m * (ax * ax + az * az) + 0.5 * I * ar * ar;
        d_local += -(localx * ax + localz * az + localr * ar) * dt;
        if (c_visc > 0)
          d_visc += c_visc * ((fixed & fix_x ? 0.0 : m * vx0 * ax) + (fixed & fix_z ? 0.0 : m * vz0 * az) +
                              (fixed & fix_rotation ? 0.0 : I * w0 * ar)) * dt;
        // Work of the loads; a held degree of freedom moving at its set velocity takes the work
        // of its support: minus the power of the springs on it.
        w_ext += ((fixed & fix_x) ? -(fx + wx) * ax : lx * ax) + ((fixed & fix_z) ? -(fz + wz) * az : lz * az) +
                 ((fixed & fix_rotation) ? -mo * ar : 0.0);
      }
    }
    }

#pragma omp single
    {
      if (bad_disk >= 0) {
        // Leave the loop: every thread reads the flag after the single's barrier.
      } else {
        double net_sum = 0, contact_sum = 0;
        for (std::size_t blk = 0; blk < n_pair_blocks; ++blk) contact_sum += pair_blocks_[blk];
        for (std::size_t q = 0; q < n_walls; ++q) walls_[q].force = walls_[q].n_contacts = 0;
        for (std::size_t blk = 0; blk < n_disk_blocks; ++blk) {
          const double* sums = &disk_blocks_[blk * (2 + 2 * n_walls)];
          net_sum += sums[0];
          contact_sum += sums[1];
          for (std::size_t q = 0; q < n_walls; ++q) {
            walls_[q].force += sums[2 + 2 * q];
            walls_[q].n_contacts += static_cast<long>(sums[3 + 2 * q]);
          }
        }
        unbalanced_ = contact_sum > 0 ? net_sum / contact_sum : (net_sum > 0 ? 1.0 : 0.0);
        for (std::size_t q = 0; q < n_walls; ++q) {
          Wall& wall = walls_[q];
          const double v_before = wall.velocity;
          if (wall.servo_target) {
            const double sigma = wall.force / wall.length;
            const double gain = wall.servo_alpha * wall.length / (wall.kn * std::max<long>(1, wall.n_contacts) * dt);
            wall.velocity = -wall.side * gain * (sigma - *wall.servo_target);
          }
          // A moving wall does work f v dt on the disks (positive when it moves into them), at
          // the whole step's velocity (the mean of the half steps' around it).
          if (Track) w_ext += wall.force * wall.side * 0.5 * (v_before + wall.velocity);  // a power, as the loads'
          wall.position += wall.velocity * dt;
        }
        if (Track) {
          energy_.strain = e_strain;
          energy_.kinetic = e_kin;
          energy_.friction += d_fric;
          energy_.breakage += e_break;
          // The powers of the loads and of the damping at whole steps, integrated by the
          // trapezoidal rule (a plain sum would be ahead by half a step: an O(dt) error).
          const std::array<double, 3> power{d_local / dt, d_visc / dt, w_ext};
          energy_.viscous_damping += d_visc_contacts;
          if (power_started_) {
            energy_.local_damping += 0.5 * (power_[0] + power[0]) * dt;
            energy_.viscous_damping += 0.5 * (power_[1] + power[1]) * dt;
            energy_.external_work += 0.5 * (power_[2] + power[2]) * dt;
          }
          power_ = power;
          power_started_ = true;
          e_strain = e_kin = d_fric = d_local = d_visc = d_visc_contacts = e_break = w_ext = 0;
        }
        ++cycle_;
        time_ += dt;
        if (max_move2 > half_skin2) {
          // An exception must not leave the parallel region: keep it for after.
          try {
            rebuild();
            pair_blocks_.resize((pi_.size() + kBlock - 1) / kBlock);
          } catch (const std::exception& e) {
            failure = e.what();
            bad_disk = static_cast<long>(x_.size());
          }
        }
        max_move2 = 0;
      }
    }
    if (bad_disk >= 0) break;
  }
  }
  if (!failure.empty()) throw NumericalError(failure);
  if (bad_disk >= 0) {
    const std::size_t p = static_cast<std::size_t>(bad_disk);
    throw NumericalError(fmt::format(
        "particles: disk {} at ({:.6g}, {:.6g}) m has a non-finite velocity at cycle {} (dt = {:.4g} s; the largest stable "
        "step of the current contacts is {:.4g} s): reduce dt, or use density scaling for statics",
        p, x_[p], z_[p], cycle_ + 1, dt, critical_timestep()));
  }
}

template void Model::cycle_impl<true, false>(long);
template void Model::cycle_impl<false, false>(long);
template void Model::cycle_impl<true, true>(long);
template void Model::cycle_impl<false, true>(long);

}  // namespace fourd::geomech::particles
