#include "rockphys/dem_micromacro.h"

#include "rockphys/granular.h"

#include <cmath>
#include <cstddef>
#include <string>

#include <fmt/format.h>

#include "core/error.h"
#include "rockphys/input_checks.h"

namespace fourd::rockphys {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kSqrt2 = std::sqrt(2.0);
const double kSqrt3 = std::sqrt(3.0);

// |I| = 1 is checked to this relative accuracy: loose enough for normals written with ~10
// digits, tight enough to catch an unnormalised branch vector.
constexpr double kUnitNormalTolerance = 1e-9;
// Vp/Vs = sqrt(3) exactly (ks = 0) must pass despite rounding in vp^2 - 3 vs^2.
constexpr double kRatioRoundoff = 1e-12;

using checks::fail;
using checks::require_non_negative;
using checks::require_positive;

void require_porosity(const char* where, double porosity) {
  if (!(porosity >= 0.0 && porosity < 1.0)) fail(where, "porosity", porosity, "in [0, 1)");
}

void require_stiffness(const char* where, double kn, double ks) {
  require_positive(where, "kn (N/m)", kn);
  require_non_negative(where, "ks (N/m)", ks);
}

// Isotropic 2D packing with C_1111 = f (3kn + ks), C_1122 = f (kn - ks), C_1212 = f (kn + ks)
// and rho = (1 - Phi) rho_s; E, nu plane stress as (3.22)-(3.23).
DemMacro isotropic_macro(double f, double kn, double ks, double rho) {
  DemMacro m{};
  m.lambda = f * (kn - ks);
  m.mu = f * (kn + ks);
  const double p_modulus = f * (3.0 * kn + ks);
  m.E = 4.0 * m.mu * (m.lambda + m.mu) / p_modulus;  // = 8 f kn (kn + ks)/(3kn + ks)
  m.nu = m.lambda / p_modulus;                        // = (kn - ks)/(3kn + ks)
  m.vp = std::sqrt(p_modulus / rho);
  m.vs = std::sqrt(m.mu / rho);
  return m;
}

// Modulus factor f (C_1212 = f (kn + ks)) and porosity of a packing.
struct PackingFactors {
  double f;
  double porosity;
};

PackingFactors packing_factors(const char* where, Packing p, double coordination, double porosity) {
  switch (p) {
    case Packing::hexagonal:
      return {kSqrt3 / 4.0, dem_hexagonal_porosity()};  // (3.15)-(3.17), (3.19)
    case Packing::square:
      return {0.5, dem_square_porosity()};  // (3.24)-(3.27)
    case Packing::random:
      require_positive(where, "coordination", coordination);
      require_porosity(where, porosity);
      return {(1.0 - porosity) * coordination / (4.0 * kPi), porosity};  // (3.40)-(3.42)
  }
  throw InputError(fmt::format("rockphys::{}: packing = {}: must be hexagonal, square or random", where,
                               static_cast<int>(p)));
}

}  // namespace

Tensor2D dem_stiffness_tensor(const std::vector<Contact>& contacts, double area) {
  constexpr const char* where = "dem_stiffness";
  require_positive(where, "area (m^2)", area);
  Tensor2D c{};
  for (std::size_t m = 0; m < contacts.size(); ++m) {
    const Contact& ct = contacts[m];
    const double norm = std::hypot(ct.nx, ct.nz);
    if (!(std::abs(norm - 1.0) <= kUnitNormalTolerance)) {
      throw InputError(fmt::format("rockphys::{}: contacts[{}] branch vector (nx, nz) = ({}, {}) has length {}: "
                                   "must be a unit vector (|I| = 1 within {})",
                                   where, m, ct.nx, ct.nz, norm, kUnitNormalTolerance));
    }
    const std::string label = fmt::format("contacts[{}]", m);
    if (!(ct.d > 0.0) || !std::isfinite(ct.d)) {
      throw InputError(fmt::format("rockphys::{}: {}.d = {}: branch length must be finite and > 0 (m)", where,
                                   label, ct.d));
    }
    if (!(ct.kn >= 0.0) || !std::isfinite(ct.kn)) {
      throw InputError(fmt::format("rockphys::{}: {}.kn = {}: must be finite and >= 0 (N/m)", where, label, ct.kn));
    }
    if (!(ct.ks >= 0.0) || !std::isfinite(ct.ks)) {
      throw InputError(fmt::format("rockphys::{}: {}.ks = {}: must be finite and >= 0 (N/m)", where, label, ct.ks));
    }
    const double dir[2] = {ct.nx, ct.nz};
    const double d2 = ct.d * ct.d;
    const double shear = ct.ks * d2 / 4.0;
    const double normal_minus_shear = (ct.kn - ct.ks) * d2;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k)
          for (int l = 0; l < 2; ++l) {
            const double delta_il = (i == l), delta_jl = (j == l), delta_ik = (i == k), delta_jk = (j == k);
            // (3.14)
            c[i][j][k][l] += shear * (dir[j] * dir[k] * delta_il + dir[i] * dir[k] * delta_jl +
                                      dir[j] * dir[l] * delta_ik + dir[i] * dir[l] * delta_jk) +
                             normal_minus_shear * dir[i] * dir[j] * dir[k] * dir[l];
          }
  }
  for (auto& a : c)
    for (auto& b : a)
      for (auto& e : b)
        for (auto& x : e) x /= area;
  return c;
}

Voigt3 dem_stiffness(const std::vector<Contact>& contacts, double area) {
  const Tensor2D c = dem_stiffness_tensor(contacts, area);
  static constexpr int kPair[3][2] = {{0, 0}, {1, 1}, {0, 1}};  // Voigt 0 = 11, 1 = 22, 2 = 12
  Voigt3 v{};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) v[a][b] = c[kPair[a][0]][kPair[a][1]][kPair[b][0]][kPair[b][1]];
  return v;
}

double voigt_component(const Voigt3& c, int i, int j, int k, int l) {
  for (int idx : {i, j, k, l}) {
    if (idx != 0 && idx != 1) {
      throw InputError(fmt::format("rockphys::voigt_component: index ({}, {}, {}, {}) contains {}: each index "
                                   "must be 0 (x) or 1 (z)",
                                   i, j, k, l, idx));
    }
  }
  const auto voigt = [](int p, int q) { return p == q ? p : 2; };
  return c[voigt(i, j)][voigt(k, l)];
}

double dem_hexagonal_porosity() { return 1.0 - kPi / (2.0 * kSqrt3); }  // (3.19)

double dem_square_porosity() { return 1.0 - kPi * (1.0 - 1.0 / kSqrt2); }  // (3.27)

DemMacro dem_hexagonal(double kn, double ks, double rho_s) {
  require_stiffness("dem_hexagonal", kn, ks);
  require_positive("dem_hexagonal", "rho_s (kg/m^3)", rho_s);
  return isotropic_macro(kSqrt3 / 4.0, kn, ks, (1.0 - dem_hexagonal_porosity()) * rho_s);  // (3.15)-(3.23)
}

DemMacro dem_square(double kn, double ks, double rho_s) {
  require_stiffness("dem_square", kn, ks);
  require_positive("dem_square", "rho_s (kg/m^3)", rho_s);
  return isotropic_macro(0.5, kn, ks, (1.0 - dem_square_porosity()) * rho_s);  // (3.24)-(3.31)
}

DemMacro dem_random(double kn, double ks, double rho_s, double coordination, double porosity) {
  constexpr const char* where = "dem_random";
  require_stiffness(where, kn, ks);
  require_positive(where, "rho_s (kg/m^3)", rho_s);
  const PackingFactors pf = packing_factors(where, Packing::random, coordination, porosity);
  return isotropic_macro(pf.f, kn, ks, (1.0 - porosity) * rho_s);  // (3.40)-(3.46)
}

CosseratMacro dem_cosserat(double kn, double ks, double rho_s, double coordination, double porosity,
                           bool rotation_fixed) {
  constexpr const char* where = "dem_cosserat";
  require_stiffness(where, kn, ks);
  require_positive(where, "rho_s (kg/m^3)", rho_s);
  const double f = packing_factors(where, Packing::random, coordination, porosity).f;
  const double rho = (1.0 - porosity) * rho_s;  // (3.18)
  CosseratMacro m{};
  m.beta = 2.0 * f * ks;  // (3.66)
  if (rotation_fixed) {
    m.lambda = f * (kn - ks);  // lambda^c, text before (3.69)
    m.mu = f * (kn + ks);      // mu^c
  } else {
    // (3.62) vs (3.64): lambda + 2 mu = f (3kn + ks), mu + beta = f (kn + ks),
    // lambda + mu - beta = 2 f kn (consistent with the other two).
    m.mu = f * (kn - ks);
    m.lambda = f * (kn + 3.0 * ks);
  }
  m.vp = std::sqrt((m.lambda + 2.0 * m.mu) / rho);  // (3.67), (3.70)
  m.vs = std::sqrt((m.mu + m.beta) / rho);          // (3.68), (3.69)
  return m;
}

ContactStiffness2 dem_inverse_from_E_nu(Packing p, double E, double nu, double coordination, double porosity) {
  constexpr const char* where = "dem_inverse_from_E_nu";
  require_positive(where, "E (Pa)", E);
  if (!(nu > -1.0)) fail(where, "nu", nu, "in (-1, 1/3] (plane stress)");
  if (!(nu <= 1.0 / 3.0)) {
    throw InputError(fmt::format(
        "rockphys::{}: nu = {}: a DEM packing has plane-stress Poisson's ratio nu = (kn - ks)/(3kn + ks) "
        "in (-1, 1/3]; nu > 1/3 needs ks < 0 (the limit Vp/Vs = sqrt(3)). Use nu <= 1/3, or for the static "
        "response of a loose packing the empirical relation (3.47)",
        where, nu));
  }
  const double f = packing_factors(where, p, coordination, porosity).f;
  const double kn = E / (4.0 * f * (1.0 - nu));  // inverse of E = 8 f kn (kn + ks)/(3kn + ks)
  const double ks = kn * (1.0 - 3.0 * nu) / (1.0 + nu);  // inverse of (3.23)
  return {kn, ks > 0.0 ? ks : 0.0};
}

ContactStiffness2 dem_inverse_from_velocities(Packing p, double vp, double vs, double rho_s, double coordination,
                                              double porosity) {
  constexpr const char* where = "dem_inverse_from_velocities";
  require_positive(where, "vp (m/s)", vp);
  require_positive(where, "vs (m/s)", vs);
  require_positive(where, "rho_s (kg/m^3)", rho_s);
  const double ratio = vp / vs;
  if (!(ratio > 1.0)) {
    throw InputError(fmt::format("rockphys::{}: vp/vs = {} (vp = {}, vs = {}): must be in (1, sqrt(3)] for a "
                                 "DEM packing (kn > 0)",
                                 where, ratio, vp, vs));
  }
  if (!(ratio <= kSqrt3 * (1.0 + kRatioRoundoff))) {
    throw InputError(fmt::format("rockphys::{}: vp/vs = {} (vp = {}, vs = {}): exceeds sqrt(3) = {}, the largest "
                                 "Vp/Vs of any DEM packing (it would need ks < 0); must be in (1, sqrt(3)]",
                                 where, ratio, vp, vs, kSqrt3));
  }
  const PackingFactors pf = packing_factors(where, p, coordination, porosity);
  // Velocity factor c = f/(1 - Phi): Vs^2 = c (kn + ks)/rho_s, Vp^2 = c (3kn + ks)/rho_s.
  const double c = pf.f / (1.0 - pf.porosity);
  const double kn = rho_s * (vp * vp - vs * vs) / (2.0 * c);
  const double ks = rho_s * (3.0 * vs * vs - vp * vp) / (2.0 * c);
  return {kn, ks > 0.0 ? ks : 0.0};  // ks may round to -1e-16 kn at vp/vs = sqrt(3)
}

DemVelocities dem_hertz_mindlin_velocities(const std::vector<ForceContact>& contacts, double area, double rho,
                                           double grain_shear_modulus, double grain_poisson, double thickness) {
  constexpr const char* where = "dem_hertz_mindlin_velocities";
  require_non_negative(where, "thickness (m)", thickness);
  require_positive(where, "area (m^2)", area);
  require_positive(where, "rho (kg/m^3)", rho);
  std::vector<Contact> springs;
  springs.reserve(contacts.size());
  DemVelocities out{};
  for (const ForceContact& f : contacts) {
    if (f.cracked) continue;
    const double t = thickness > 0 ? thickness : f.r1 + f.r2;
    const ContactStiffness k = hertz_mindlin_contact(grain_shear_modulus, grain_poisson, f.normal_force * t, f.r1, f.r2);
    if (k.kn == 0.0) continue;
    springs.push_back({f.nx, f.nz, f.d, k.kn / t, k.ks / t});
    ++out.active;
  }
  out.c = dem_stiffness(springs, area);
  out.vp_x = std::sqrt(out.c[0][0] / rho);
  out.vp_z = std::sqrt(out.c[1][1] / rho);
  out.vs = std::sqrt(out.c[2][2] / rho);
  return out;
}

}  // namespace fourd::rockphys
