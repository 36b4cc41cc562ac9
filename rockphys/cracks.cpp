#include "rockphys/cracks.h"

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include "core/error.h"

namespace fourd::rockphys {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Budiansky & O'Connell (1976): the dry self-consistent nu* reaches 0 at e = 9/16.
constexpr double kSelfConsistentDryLimit = 9.0 / 16.0;
// Bisection stops when the nu* bracket is this narrow (a few ulp of nu ~ 0.1-0.5).
constexpr double kNuBracketWidth = 1e-15;
constexpr int kMaxBisections = 200;
// Grid used to bracket the saturated nu* root before bisection (the residual is smooth in
// nu*; the step only has to be finer than the distance between distinct roots).
constexpr int kSaturatedScanSteps = 4000;

void require(bool ok, const char* where, const char* name, double value, const char* range) {
  if (!ok) throw InputError(fmt::format("rockphys::{}: {} = {}: must be {}", where, name, value, range));
}

double poisson_ratio(double K, double G) { return (3.0 * K - 2.0 * G) / (2.0 * (3.0 * K + G)); }

// K0 > 0 and G0 > 0 is the same as nu0 in (-1, 0.5) for a stable isotropic solid; the message
// names both moduli and the implied Poisson's ratio.
double check_mineral(const char* where, double K0, double G0) {
  if (!(std::isfinite(K0) && std::isfinite(G0) && K0 > 0.0 && G0 > 0.0)) {
    throw InputError(fmt::format("rockphys::{}: K0 = {}, G0 = {} (nu0 = {}): moduli must be finite and > 0, "
                                 "i.e. Poisson's ratio nu0 must be in (-1, 0.5)",
                                 where, K0, G0, poisson_ratio(K0, G0)));
  }
  return poisson_ratio(K0, G0);
}

void check_crack_density(const char* where, double crack_density) {
  require(std::isfinite(crack_density) && crack_density >= 0.0, where, "crack_density", crack_density,
          "finite and >= 0");
}

void check_aspect_ratio(const char* where, double aspect_ratio) {
  require(std::isfinite(aspect_ratio) && aspect_ratio > 0.0 && aspect_ratio <= 1.0, where, "aspect_ratio",
          aspect_ratio, "in (0, 1] (penny-shaped cracks are thin: aspect ratio << 1)");
}

// Bisection for a sign change of f on [lo, hi] (f(lo) f(hi) <= 0 on entry).
template <class F>
double bisect(F f, double lo, double hi) {
  double f_lo = f(lo);
  for (int i = 0; i < kMaxBisections && hi - lo > kNuBracketWidth; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if (f_mid == 0.0) return mid;
    if ((f_mid < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// Budiansky & O'Connell (1976) moduli ratios at effective nu* and saturation parameter D
// (D = 1 dry); RPH §4.9.
double bo_bulk_ratio(double nu_star, double D, double e) {
  return 1.0 - 16.0 / 9.0 * (1.0 - nu_star * nu_star) / (1.0 - 2.0 * nu_star) * D * e;
}
double bo_shear_ratio(double nu_star, double D, double e) {
  return 1.0 - 32.0 / 45.0 * (1.0 - nu_star) * (D + 3.0 / (2.0 - nu_star)) * e;
}

// Saturation parameter D(nu*) for the saturated self-consistent model: root in [0, 1] of
// e D^2 - (e + c + 3 omega/(4 pi)) D + c = 0, c = 9/16 (1 - 2 nu*)/(1 - nu*^2), written as
// 2c / (b + sqrt(b^2 - 4 e c)) (no cancellation, finite at e = 0). The quadratic is positive
// at D = 0 (c) and <= 0 at D = 1 (-3 omega/(4 pi)), so this smaller root lies in [0, 1];
// b^2 - 4 e c >= (e - c)^2 >= 0.
double saturation_parameter(double nu_star, double e, double omega) {
  const double c = 9.0 / 16.0 * (1.0 - 2.0 * nu_star) / (1.0 - nu_star * nu_star);
  const double b = e + c + 3.0 * omega / (4.0 * kPi);
  const double discriminant = std::max(b * b - 4.0 * e * c, 0.0);
  return 2.0 * c / (b + std::sqrt(discriminant));
}

// Exchange axes 1 and 3 (0-based 0 and 2): the map of Voigt indices 11 22 33 23 13 12 is
// 33 22 11 21 31 32, i.e. (0 1 2 3 4 5) -> (2 1 0 5 4 3).
Stiffness swap_axes_1_3(const Stiffness& C) {
  constexpr std::array<int, 6> p = {2, 1, 0, 5, 4, 3};
  Stiffness out;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) out(i, j) = C(p[i], p[j]);
  return out;
}

void check_positive_definite(const char* where, const Stiffness& C, double crack_density) {
  Eigen::LLT<Stiffness> llt(C);
  if (llt.info() != Eigen::Success || !C.allFinite()) {
    throw InputError(fmt::format("rockphys::{}: crack_density = {}: the first-order stiffness is not positive "
                                 "definite (C33 = {} Pa, C44 = {} Pa); the first-order theory needs "
                                 "crack_density << 1 (about 0.1 at most)",
                                 where, crack_density, C(2, 2), C(3, 3)));
  }
}

}  // namespace

double crack_density_from_cracks(const std::vector<double>& areas, const std::vector<double>& perimeters,
                                 double volume) {
  constexpr const char* where = "crack_density_from_cracks";
  if (areas.size() != perimeters.size()) {
    throw InputError(fmt::format("rockphys::{}: {} areas but {} perimeters: must be one perimeter per crack", where,
                                 areas.size(), perimeters.size()));
  }
  require(std::isfinite(volume) && volume > 0.0, where, "volume", volume, "finite and > 0 (m^3)");
  double sum = 0.0;
  for (std::size_t i = 0; i < areas.size(); ++i) {
    const double A = areas[i], P = perimeters[i];
    if (!(std::isfinite(A) && A > 0.0)) {
      throw InputError(fmt::format("rockphys::{}: areas[{}] = {}: must be finite and > 0 (m^2)", where, i, A));
    }
    if (!(std::isfinite(P) && P > 0.0)) {
      throw InputError(fmt::format("rockphys::{}: perimeters[{}] = {}: must be finite and > 0 (m)", where, i, P));
    }
    // Isoperimetric inequality, with round-off slack for a circle's own P = 2 sqrt(pi A).
    if (P * P < 4.0 * kPi * A * (1.0 - 1e-12)) {
      throw InputError(fmt::format("rockphys::{}: perimeters[{}] = {}: must be >= 2 sqrt(pi A) = {} for area {} "
                                   "(no planar crack encloses more area than a circle)",
                                   where, i, P, 2.0 * std::sqrt(kPi * A), A));
    }
    sum += A * A / P;
  }
  // (1.88): zeta = (2 n / pi) <A^2/P> with n = N / V and <.> the mean over the N cracks.
  return 2.0 / (kPi * volume) * sum;
}

double crack_density_penny(int n_cracks, double radius, double volume) {
  constexpr const char* where = "crack_density_penny";
  if (n_cracks < 0) {
    throw InputError(fmt::format("rockphys::{}: n_cracks = {}: must be >= 0", where, n_cracks));
  }
  require(std::isfinite(radius) && radius > 0.0, where, "radius", radius, "finite and > 0 (m)");
  require(std::isfinite(volume) && volume > 0.0, where, "volume", volume, "finite and > 0 (m^3)");
  return n_cracks * radius * radius * radius / volume;
}

CrackedModuli budiansky_oconnell_dry(double K0, double G0, double crack_density, CrackForm form) {
  constexpr const char* where = "budiansky_oconnell_dry";
  const double nu0 = check_mineral(where, K0, G0);
  check_crack_density(where, crack_density);
  const double e = crack_density;

  if (form == CrackForm::dilute) {
    // Thesis (1.89), (1.90).
    const double Q1 = 16.0 / 9.0 * (1.0 - nu0 * nu0) / (1.0 - 2.0 * nu0);
    const double Q2 = 32.0 / 45.0 * (1.0 - nu0) * (5.0 - nu0) / (2.0 - nu0);
    const double limit = 1.0 / std::max(Q1, Q2);
    if (e > limit) {
      throw InputError(fmt::format("rockphys::{}: crack_density = {}: must be <= {} = 1/max(Q1, Q2) for nu0 = {} "
                                   "(the dilute moduli (1.86), (1.87) turn negative beyond)",
                                   where, e, limit, nu0));
    }
    // Thesis (1.86), (1.87).
    const double K = K0 * (1.0 - Q1 * e);
    const double G = G0 * (1.0 - Q2 * e);
    return {K, G, e == 0.0 ? nu0 : poisson_ratio(K, G)};
  }

  if (!(nu0 > 0.0)) {
    throw InputError(fmt::format("rockphys::{}: nu0 = {} (K0 = {}, G0 = {}): the self-consistent form needs "
                                 "nu0 in (0, 0.5); use CrackForm::dilute for nu0 <= 0",
                                 where, nu0, K0, G0));
  }
  if (e > kSelfConsistentDryLimit) {
    throw InputError(fmt::format("rockphys::{}: crack_density = {}: must be <= 9/16 = 0.5625, the self-consistent "
                                 "limit where nu* = 0 and K* = G* = 0 (Budiansky & O'Connell 1976)",
                                 where, e));
  }
  if (e == 0.0) return {K0, G0, nu0};
  // e = 45/16 (nu0 - nu*)(2 - nu*) / ((1 - nu*^2)(10 nu0 - 3 nu0 nu* - nu*)), multiplied out:
  // residual(nu0) = -e (1 - nu0^2) nu0 (9 - 3 nu0) < 0 and residual(0) = nu0 (45/8 - 10 e) >= 0
  // for e <= 9/16, so the root lies in [0, nu0].
  const auto residual = [&](double nu_star) {
    return 45.0 / 16.0 * (nu0 - nu_star) * (2.0 - nu_star) -
           e * (1.0 - nu_star * nu_star) * (10.0 * nu0 - 3.0 * nu0 * nu_star - nu_star);
  };
  const double nu_star = e == kSelfConsistentDryLimit ? 0.0 : bisect(residual, 0.0, nu0);
  const double K = std::max(K0 * bo_bulk_ratio(nu_star, 1.0, e), 0.0);
  const double G = std::max(G0 * bo_shear_ratio(nu_star, 1.0, e), 0.0);
  return {K, G, nu_star};
}

CrackedModuli budiansky_oconnell_saturated(double K0, double G0, double crack_density, double K_fl,
                                           double aspect_ratio) {
  constexpr const char* where = "budiansky_oconnell_saturated";
  const double nu0 = check_mineral(where, K0, G0);
  check_crack_density(where, crack_density);
  require(std::isfinite(K_fl) && K_fl >= 0.0, where, "K_fl", K_fl, "finite and >= 0 (Pa)");
  check_aspect_ratio(where, aspect_ratio);
  if (!(nu0 > 0.0)) {
    throw InputError(fmt::format("rockphys::{}: nu0 = {} (K0 = {}, G0 = {}): the self-consistent form needs "
                                 "nu0 in (0, 0.5)",
                                 where, nu0, K0, G0));
  }
  const double e = crack_density;
  if (e == 0.0) return {K0, G0, nu0};
  const double omega = K_fl / (aspect_ratio * K0);

  // e equation multiplied out (continuous in nu*, no pole).
  const auto residual = [&](double nu_star) {
    const double D = saturation_parameter(nu_star, e, omega);
    return 45.0 / 16.0 * (nu0 - nu_star) * (2.0 - nu_star) -
           e * (1.0 - nu_star * nu_star) * (D * (1.0 + 3.0 * nu0) * (2.0 - nu_star) - 2.0 * (1.0 - 2.0 * nu0));
  };
  // The root moves continuously away from nu0 as e grows: down when the cracks are dry-like
  // (residual(nu0) < 0), up towards 0.5 when the fluid stiffens them (residual(nu0) > 0).
  // Scan from nu0 in that direction for the first sign change, then bisect.
  const double r0 = residual(nu0);
  double nu_star = nu0;
  bool found = r0 == 0.0;
  if (!found) {
    constexpr double kNuMax = 0.5 - 1e-12, kNuMin = -1.0 + 1e-12;
    const double end = r0 < 0.0 ? kNuMin : kNuMax;
    const double step = (end - nu0) / kSaturatedScanSteps;
    double prev_nu = nu0, prev_r = r0;
    for (int i = 1; i <= kSaturatedScanSteps && !found; ++i) {
      const double nu = nu0 + i * step;
      const double r = residual(nu);
      if ((r < 0.0) != (prev_r < 0.0) || r == 0.0) {
        nu_star = bisect(residual, std::min(prev_nu, nu), std::max(prev_nu, nu));
        found = true;
      }
      prev_nu = nu;
      prev_r = r;
    }
  }
  const double D = saturation_parameter(nu_star, e, omega);
  const double K = K0 * bo_bulk_ratio(nu_star, D, e);
  const double G = G0 * bo_shear_ratio(nu_star, D, e);
  if (!found || !(K > 0.0) || !(G > 0.0)) {
    throw InputError(fmt::format("rockphys::{}: crack_density = {}: too large for the saturated self-consistent "
                                 "model with K_fl = {} Pa, aspect_ratio = {} (no nu* in (-1, 0.5) with K*, G* > 0; "
                                 "the dry limit is 9/16)",
                                 where, e, K_fl, aspect_ratio));
  }
  return {K, G, nu_star};
}

namespace {

// The Bond stress-transformation matrix of the rotation a (Voigt 11 22 33 23 13 12).
Stiffness bond_matrix(const Eigen::Matrix3d& a) {
  Stiffness M;
  const int p[3] = {1, 2, 0}, q[3] = {2, 0, 1};  // the shear rows 4, 5, 6 pair (2,3), (3,1), (1,2)
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) M(i, j) = a(i, j) * a(i, j);
    for (int j = 0; j < 3; ++j) M(i, 3 + j) = 2 * a(i, p[j]) * a(i, q[j]);
  }
  for (int r = 0; r < 3; ++r) {
    const int i = p[r], k = q[r];
    for (int j = 0; j < 3; ++j) M(3 + r, j) = a(i, j) * a(k, j);
    for (int j = 0; j < 3; ++j) M(3 + r, 3 + j) = a(i, p[j]) * a(k, q[j]) + a(i, q[j]) * a(k, p[j]);
  }
  return M;
}

Eigen::Matrix3d rotation_xz(double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  Eigen::Matrix3d a;
  a << c, 0, -s, 0, 1, 0, s, 0, c;
  return a;
}

}  // namespace

Stiffness rotated_xz(const Stiffness& C, double phi) {
  const Stiffness M = bond_matrix(rotation_xz(phi));
  return M * C * M.transpose();
}

Stiffness rotated_xz_compliance(const Stiffness& S, double phi) {
  const Stiffness N = bond_matrix(rotation_xz(phi)).inverse().transpose();
  return N * S * N.transpose();
}

Stiffness isotropic_stiffness(double K, double G) {
  if (!(std::isfinite(K) && std::isfinite(G) && K > 0.0 && G > 0.0)) {
    throw InputError(fmt::format("rockphys::isotropic_stiffness: K = {}, G = {} (nu = {}): moduli must be finite "
                                 "and > 0, i.e. Poisson's ratio must be in (-1, 0.5)",
                                 K, G, poisson_ratio(K, G)));
  }
  const double lambda = K - 2.0 / 3.0 * G;
  Stiffness C = Stiffness::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C(i, j) = lambda + (i == j ? 2.0 * G : 0.0);
  for (int i = 3; i < 6; ++i) C(i, i) = G;
  return C;
}

Stiffness hudson_first_order(double K0, double G0, double crack_density, double aspect_ratio, double K_incl,
                             double G_incl, CrackNormal normal) {
  constexpr const char* where = "hudson_first_order";
  check_mineral(where, K0, G0);
  check_crack_density(where, crack_density);
  check_aspect_ratio(where, aspect_ratio);
  require(std::isfinite(K_incl) && K_incl >= 0.0, where, "K_incl", K_incl, "finite and >= 0 (Pa)");
  require(std::isfinite(G_incl) && G_incl >= 0.0, where, "G_incl", G_incl, "finite and >= 0 (Pa)");

  const double lambda = K0 - 2.0 / 3.0 * G0, mu = G0, e = crack_density;
  const double P = lambda + 2.0 * mu;  // P-wave modulus of the mineral
  // RPH §4.10 (Hudson 1981): weak-inclusion parameters M (shear) and kappa (normal).
  const double M = 4.0 * G_incl * P / (kPi * aspect_ratio * mu * (3.0 * lambda + 4.0 * mu));
  const double kappa = (K_incl + 4.0 / 3.0 * G_incl) * P / (kPi * aspect_ratio * mu * (lambda + mu));
  const double U1 = 16.0 * P / (3.0 * (3.0 * lambda + 4.0 * mu)) / (1.0 + M);
  const double U3 = 4.0 * P / (3.0 * (lambda + mu)) / (1.0 + kappa);

  Stiffness C = isotropic_stiffness(K0, G0);
  // First-order corrections, crack normal along x3.
  const double dC11 = -lambda * lambda / mu * e * U3;
  const double dC13 = -lambda * P / mu * e * U3;
  const double dC33 = -P * P / mu * e * U3;
  const double dC44 = -mu * e * U1;
  C(0, 0) += dC11;
  C(1, 1) += dC11;
  C(0, 1) += dC11;
  C(1, 0) += dC11;
  C(0, 2) += dC13;
  C(2, 0) += dC13;
  C(1, 2) += dC13;
  C(2, 1) += dC13;
  C(2, 2) += dC33;
  C(3, 3) += dC44;
  C(4, 4) += dC44;
  // C66 unchanged: no first-order correction for shear in the crack plane.
  if (normal == CrackNormal::x1) C = swap_axes_1_3(C);
  check_positive_definite(where, C, crack_density);
  return C;
}

Stiffness linear_slip_excess_compliance(double K0, double G0, double e_x1, double e_x3) {
  constexpr const char* where = "linear_slip_dry";
  check_mineral(where, K0, G0);
  check_crack_density(where, e_x1);
  check_crack_density(where, e_x3);
  const double lambda = K0 - 2.0 / 3.0 * G0, mu = G0, P = lambda + 2.0 * mu;
  const double U1 = 16.0 * P / (3.0 * (3.0 * lambda + 4.0 * mu)), U3 = 4.0 * P / (3.0 * (lambda + mu));
  Stiffness dS = Stiffness::Zero();
  // Normal x3: Z_N on 33, Z_T on 44 (23) and 55 (13). Normal x1: Z_N on 11, Z_T on 55 (13) and 66 (12).
  dS(2, 2) += e_x3 * U3 / mu, dS(3, 3) += e_x3 * U1 / mu, dS(4, 4) += e_x3 * U1 / mu;
  dS(0, 0) += e_x1 * U3 / mu, dS(4, 4) += e_x1 * U1 / mu, dS(5, 5) += e_x1 * U1 / mu;
  return dS;
}

Stiffness linear_slip_dry(double K0, double G0, double e_x1, double e_x3) {
  constexpr const char* where = "linear_slip_dry";
  const Stiffness S = Stiffness(isotropic_stiffness(K0, G0).inverse()) + linear_slip_excess_compliance(K0, G0, e_x1, e_x3);
  const Stiffness Ci = S.inverse();
  const Stiffness C = 0.5 * (Ci + Ci.transpose());  // exactly symmetric (the inverse's rounding is not)
  check_positive_definite(where, C, e_x1 + e_x3);
  return C;
}

Stiffness thesis_aligned_cracks(double K0, double G0, double crack_density, CrackNormal normal) {
  constexpr const char* where = "thesis_aligned_cracks";
  const double nu = check_mineral(where, K0, G0);
  check_crack_density(where, crack_density);
  const double z = crack_density;
  // Thesis (1.92)-(1.95); Q55 = Q44, Q66 = 0 (see header).
  const double Q11 = nu * nu / (1.0 - 2.0 * nu);
  const double Q12 = nu * (1.0 - nu) / (1.0 - 2.0 * nu);
  const double Q13 = (1.0 - nu) * (1.0 - nu) / (1.0 - 2.0 * nu);
  const double Q44 = (1.0 - nu) / (2.0 - nu);
  Eigen::Matrix<double, 6, 6> Q = Eigen::Matrix<double, 6, 6>::Zero();
  Q(0, 0) = Q(1, 1) = Q11;
  Q(0, 1) = Q(1, 0) = Q12;
  Q(0, 2) = Q(2, 0) = Q(1, 2) = Q(2, 1) = Q(2, 2) = Q13;
  Q(3, 3) = Q(4, 4) = Q44;
  const Stiffness C0 = isotropic_stiffness(K0, G0);
  // (1.91) with N = 1, no summation over i, j: element-wise product.
  Stiffness C = C0.array() * (1.0 - Q.array() * z);
  if (normal == CrackNormal::x1) C = swap_axes_1_3(C);
  check_positive_definite(where, C, crack_density);
  return C;
}

}  // namespace fourd::rockphys
