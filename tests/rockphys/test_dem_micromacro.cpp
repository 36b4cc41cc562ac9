#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/error.h"
#include "rockphys/dem_micromacro.h"
#include "rockphys/granular.h"
#include "tests/support/tolerances.h"

using namespace fourd;
using namespace fourd::rockphys;
using Catch::Matchers::Contains;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double GPa = 1e9;
constexpr double kDeg = kPi / 180.0;

// The thesis tables print 4 significant digits and truncate the last one (7477.7 -> 7477,
// 0.142857 -> 0.1428): a table value matches when within one unit of its last printed digit.
constexpr double kVelocityTableDigit = 1.0;  // m/s
constexpr double kModulusTableDigit = 0.1 * GPa;
constexpr double kPoissonTableDigit = 1e-4;

// Sums over a few contacts of products of cos/sin: a few ulps of the largest term.
constexpr double kSumRoundoff = 1e-12;

// Table 3.1-3.5 contact properties.
constexpr double kKn = 8.8e10;   // N/m
constexpr double kKs = 4.4e10;   // N/m
constexpr double kRhoS = 2630;   // kg/m^3

Contact contact_at(double angle, double d, double kn, double ks) {
  return {std::cos(angle), std::sin(angle), d, kn, ks};
}

std::vector<Contact> rotated(std::vector<Contact> contacts, double alpha) {
  for (auto& c : contacts) {
    const double x = c.nx, z = c.nz;
    c.nx = std::cos(alpha) * x - std::sin(alpha) * z;
    c.nz = std::sin(alpha) * x + std::cos(alpha) * z;
  }
  return contacts;
}

// Thesis section 3.3.1: one triangle of three discs of diameter d; each contact is shared by
// two triangles, so half of kn, ks; V = triangle area sqrt3/4 d^2.
std::vector<Contact> hexagonal_cluster(double d, double kn, double ks) {
  std::vector<Contact> c;
  for (double deg : {0.0, 60.0, 120.0}) c.push_back(contact_at(deg * kDeg, d, kn / 2, ks / 2));
  return c;
}
double hexagonal_area(double d) { return std::sqrt(3.0) / 4.0 * d * d; }

// Thesis section 3.3.2: square of side L with four corner discs of diameter L (4 side
// contacts shared with the neighbour square, half stiffness, branch L) and one centre disc of
// diameter (sqrt2 - 1) L (4 diagonal contacts inside the cluster, full stiffness, branch
// (L + (sqrt2 - 1) L)/2 = L/sqrt2). V = L^2.
std::vector<Contact> square_cluster(double side, double kn, double ks) {
  std::vector<Contact> c;
  for (double deg : {0.0, 90.0, 180.0, 270.0}) c.push_back(contact_at(deg * kDeg, side, kn / 2, ks / 2));
  for (double deg : {45.0, 135.0, 225.0, 315.0}) c.push_back(contact_at(deg * kDeg, side / std::sqrt(2.0), kn, ks));
  return c;
}

void check_isotropic(const Voigt3& c, double p_modulus, double lambda, double mu) {
  const double scale = p_modulus;
  CHECK(c[0][0] == Approx(p_modulus).epsilon(kSumRoundoff));
  CHECK(c[1][1] == Approx(p_modulus).epsilon(kSumRoundoff));
  CHECK(c[0][1] == Approx(lambda).margin(kSumRoundoff * scale));
  CHECK(c[1][0] == Approx(lambda).margin(kSumRoundoff * scale));
  CHECK(c[2][2] == Approx(mu).epsilon(kSumRoundoff));
  CHECK(c[0][2] == Approx(0).margin(kSumRoundoff * scale));
  CHECK(c[1][2] == Approx(0).margin(kSumRoundoff * scale));
  CHECK(c[2][0] == Approx(0).margin(kSumRoundoff * scale));
  CHECK(c[2][1] == Approx(0).margin(kSumRoundoff * scale));
}

// Independent check of (3.69): with particle rotation fixed, the contact shear sees the whole
// displacement gradient, F_j = d [(kn - ks) I_j I_k I_l + ks delta_jk I_l] u_k,l, and the
// (unsymmetrised) stress sigma_ij = (1/V) sum d I_i F_j gives the acoustic tensor
// Gamma_jk = sum_il A_ijkl n_i n_l with A_ijkl = (1/V) sum d^2 I_i [(kn - ks) I_j I_k I_l +
// ks delta_jk I_l]. Returns Gamma for propagation direction n.
std::array<std::array<double, 2>, 2> rotation_fixed_acoustic_tensor(const std::vector<Contact>& contacts,
                                                                   double area, double n_x, double n_z) {
  const double n[2] = {n_x, n_z};
  std::array<std::array<double, 2>, 2> g{};
  for (const auto& c : contacts) {
    const double I[2] = {c.nx, c.nz};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k)
          for (int l = 0; l < 2; ++l)
            g[j][k] += c.d * c.d * I[i] * ((c.kn - c.ks) * I[j] * I[k] * I[l] + c.ks * (j == k) * I[l]) * n[i] *
                       n[l] / area;
  }
  return g;
}
}  // namespace

TEST_CASE("(3.14) on the hexagonal triangle reproduces (3.15)-(3.17) at any orientation", "[rockphys][dem]") {
  const double f = std::sqrt(3.0) / 4.0;
  for (double d : {1e-3, 20.0}) {  // the result is independent of disc size
    for (double alpha_deg : {0.0, 7.0, 33.0, 90.0, 151.0}) {
      const auto c = dem_stiffness(rotated(hexagonal_cluster(d, kKn, kKs), alpha_deg * kDeg), hexagonal_area(d));
      check_isotropic(c, f * (3 * kKn + kKs), f * (kKn - kKs), f * (kKn + kKs));
    }
  }
  // Also with ks > kn (negative lambda) and ks = 0.
  check_isotropic(dem_stiffness(hexagonal_cluster(1.0, 1e9, 3e9), hexagonal_area(1.0)), f * 6e9, f * -2e9, f * 4e9);
  check_isotropic(dem_stiffness(hexagonal_cluster(1.0, 1e9, 0.0), hexagonal_area(1.0)), f * 3e9, f * 1e9, f * 1e9);
}

TEST_CASE("(3.14) on the square cluster with centre disc reproduces (3.24)-(3.26) at any orientation",
          "[rockphys][dem]") {
  for (double side : {1e-3, 5.0}) {
    for (double alpha_deg : {0.0, 10.0, 45.0, 77.0}) {
      const auto c = dem_stiffness(rotated(square_cluster(side, kKn, kKs), alpha_deg * kDeg), side * side);
      check_isotropic(c, 0.5 * (3 * kKn + kKs), 0.5 * (kKn - kKs), 0.5 * (kKn + kKs));
    }
  }
}

TEST_CASE("the simple square packing without centre disc is anisotropic with nu = 0", "[rockphys][dem]") {
  // Thesis section 3.3.2: only the 4 shared side contacts. C_1111 = kn, C_1122 = 0, C_1212 = ks/2.
  std::vector<Contact> c;
  for (double deg : {0.0, 90.0, 180.0, 270.0}) c.push_back(contact_at(deg * kDeg, 1.0, kKn / 2, kKs / 2));
  const auto v = dem_stiffness(c, 1.0);
  CHECK(v[0][0] == Approx(kKn).epsilon(kSumRoundoff));
  CHECK(v[0][1] == Approx(0).margin(kSumRoundoff * kKn));
  CHECK(v[2][2] == Approx(kKs / 2).epsilon(kSumRoundoff));
  CHECK(v[0][0] - v[0][1] != Approx(2 * v[2][2]));  // not isotropic: C11 - C12 != 2 C66
}

TEST_CASE("(3.14) transforms as a fourth-order tensor when an anisotropic cluster is rotated",
          "[rockphys][dem]") {
  const std::vector<Contact> cluster = {contact_at(10 * kDeg, 1.0, 3e9, 1e9), contact_at(80 * kDeg, 0.7, 1e9, 2e9),
                                        contact_at(200 * kDeg, 1.3, 5e9, 0.5e9)};
  const double alpha = 27 * kDeg;
  const auto c0 = dem_stiffness_tensor(cluster, 2.0);
  const auto c1 = dem_stiffness_tensor(rotated(cluster, alpha), 2.0);
  const double R[2][2] = {{std::cos(alpha), -std::sin(alpha)}, {std::sin(alpha), std::cos(alpha)}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l) {
          double expected = 0;
          for (int p = 0; p < 2; ++p)
            for (int q = 0; q < 2; ++q)
              for (int r = 0; r < 2; ++r)
                for (int s = 0; s < 2; ++s) expected += R[i][p] * R[j][q] * R[k][r] * R[l][s] * c0[p][q][r][s];
          CHECK(c1[i][j][k][l] == Approx(expected).margin(kSumRoundoff * 1e10));
          // major and minor symmetries
          CHECK(c0[i][j][k][l] == Approx(c0[k][l][i][j]).margin(kSumRoundoff * 1e10));
          CHECK(c0[i][j][k][l] == Approx(c0[j][i][k][l]).margin(kSumRoundoff * 1e10));
        }
  const auto v = dem_stiffness(cluster, 2.0);
  CHECK(voigt_component(v, 0, 1, 0, 1) == c0[0][1][0][1]);
  CHECK(voigt_component(v, 1, 0, 0, 0) == Approx(c0[1][0][0][0]).epsilon(kSumRoundoff));  // minor symmetry up to roundoff
  CHECK(voigt_component(v, 1, 1, 1, 0) == Approx(c0[1][1][1][0]).epsilon(kSumRoundoff));
  CHECK_THROWS_WITH(voigt_component(v, 0, 2, 0, 0), Contains("contains 2") && Contains("0 (x) or 1 (z)"));
}

TEST_CASE("(3.14) with uniformly spread contact normals reproduces the random packing (3.40)-(3.42)",
          "[rockphys][dem]") {
  // N_c = z N_p / 2 contacts of branch d_av in V = N_p pi d_av^2 / (4 (1 - Phi)) (3.39); evenly
  // spaced angles make the sums (3.35)-(3.38) exact.
  const double z = 3.4, porosity = 0.18, d_av = 0.6e-3;
  const int n_particles = 200;
  const int n_contacts = static_cast<int>(z * n_particles / 2);  // 340
  std::vector<Contact> c;
  for (int m = 0; m < n_contacts; ++m) c.push_back(contact_at((m + 0.3) * 2 * kPi / n_contacts, d_av, 30e9, 15e9));
  const double area = n_particles * kPi * d_av * d_av / (4 * (1 - porosity));
  const auto macro = dem_random(30e9, 15e9, kRhoS, z, porosity);
  const double f = (1 - porosity) * z / (4 * kPi);
  check_isotropic(dem_stiffness(c, area), macro.lambda + 2 * macro.mu, macro.lambda, macro.mu);
  CHECK(macro.mu == Approx(f * 45e9).epsilon(test::kRoundoff));
}

TEST_CASE("Table 3.1: hexagonal kn = 8.8e10, ks = 4.4e10, rho_s = 2630 gives Vp = 7477, Vs = 4895 m/s",
          "[rockphys][dem]") {
  // By hand (3.20): Vp = sqrt(3 * 3.08e11 / (2 pi 2630)) = 7477.7; (3.21) Vs = 4895.3.
  const auto m = dem_hexagonal(kKn, kKs, kRhoS);
  CHECK(m.vp == Approx(7477).margin(kVelocityTableDigit));
  CHECK(m.vs == Approx(4895).margin(kVelocityTableDigit));
  CHECK(m.vp == Approx(std::sqrt(3 / (2 * kPi * kRhoS) * (3 * kKn + kKs))).epsilon(test::kRoundoff));
  CHECK(dem_hexagonal_porosity() == Approx(0.0931).margin(1e-4));
}

TEST_CASE("Table 3.2: hexagonal kn = 8.8e10, ks = 4.4e10 gives E = 130.6 GPa, nu = 0.1428 (plane stress)",
          "[rockphys][dem]") {
  // Table 3.2 uses the Table 3.1 stiffnesses. (3.22): E = 2 sqrt3 8.8e10 * 1.32/3.08 = 130.65 GPa;
  // (3.23): nu = 4.4/30.8 = 1/7 = 0.142857.
  const auto m = dem_hexagonal(kKn, kKs, kRhoS);
  CHECK(m.E == Approx(130.6 * GPa).margin(kModulusTableDigit));
  CHECK(m.nu == Approx(0.1428).margin(kPoissonTableDigit));
  CHECK(m.nu == Approx(1.0 / 7.0).epsilon(test::kRoundoff));
  CHECK(m.E == Approx(2 * std::sqrt(3.0) * kKn * (kKn + kKs) / (3 * kKn + kKs)).epsilon(test::kRoundoff));
  // E, nu are the plane-stress (2D) constants of lambda, mu: E = 4 mu (lambda + mu)/(lambda + 2 mu).
  CHECK(m.E == Approx(4 * m.mu * (m.lambda + m.mu) / (m.lambda + 2 * m.mu)).epsilon(test::kRoundoff));
}

TEST_CASE("Table 3.4: square kn = 8.8e10, ks = 4.4e10, rho_s = 2630 gives Vp = 7977, Vs = 5222 m/s",
          "[rockphys][dem]") {
  // (3.28): Vp = sqrt(3.08e11 / (pi (2 - sqrt2) 2630)) = 7977.2; corrected (3.29): Vs = 5222.3.
  const auto m = dem_square(kKn, kKs, kRhoS);
  CHECK(m.vp == Approx(7977).margin(kVelocityTableDigit));
  CHECK(m.vs == Approx(5222).margin(kVelocityTableDigit));
  CHECK(dem_square_porosity() == Approx(0.0798).margin(1e-4));
}

TEST_CASE("(3.29) as printed, with 2 (2 - sqrt2) for pi (2 - sqrt2), contradicts Table 3.4", "[rockphys][dem]") {
  const double printed = std::sqrt((kKn + kKs) / (2 * (2 - std::sqrt(2.0)) * kRhoS));
  CHECK(printed == Approx(6545).margin(1.0));
  CHECK(std::abs(printed - 5222) > 1000);
  CHECK(dem_square(kKn, kKs, kRhoS).vs == Approx(std::sqrt((kKn + kKs) / (kPi * (2 - std::sqrt(2.0)) * kRhoS)))
                                              .epsilon(test::kRoundoff));
}

TEST_CASE("Table 3.5: square kn = 8.8e10, ks = 4.4e10 gives E = 150.8 GPa, nu = 0.1428", "[rockphys][dem]") {
  // (3.30): E = 4 * 8.8e10 * 1.32/3.08 = 150.86 GPa; (3.31) nu = 1/7.
  const auto m = dem_square(kKn, kKs, kRhoS);
  CHECK(m.E == Approx(150.8 * GPa).margin(kModulusTableDigit));
  CHECK(m.nu == Approx(0.1428).margin(kPoissonTableDigit));
  CHECK(m.E == Approx(4 * kKn * (kKn + kKs) / (3 * kKn + kKs)).epsilon(test::kRoundoff));
}

TEST_CASE("Table 3.6: random kn = 30e9, ks = 15e9, z = 3.4, rho_s = 2630 gives Vp = 3286, Vs = 2151 m/s",
          "[rockphys][dem]") {
  // (3.43): Vp = sqrt(3.4 * 1.05e11 / (4 pi 2630)) = 3286.6; (3.44): Vs = 2151.6. The
  // velocities do not depend on porosity (it cancels between (3.40) and (3.18)).
  for (double porosity : {0.0, 0.16, 0.3}) {
    const auto m = dem_random(30e9, 15e9, kRhoS, 3.4, porosity);
    CHECK(m.vp == Approx(3286).margin(kVelocityTableDigit));
    CHECK(m.vs == Approx(2151).margin(kVelocityTableDigit));
    CHECK(m.nu == Approx((1 - 0.5) / (3 + 0.5)).epsilon(test::kRoundoff));  // (3.46)
  }
}

TEST_CASE("random packing with z = 6 is the hexagonal one; z = 4/(2 - sqrt2) (3.45) is the square one",
          "[rockphys][dem]") {
  const auto hex = dem_hexagonal(kKn, kKs, kRhoS);
  const auto r6 = dem_random(kKn, kKs, kRhoS, 6.0, dem_hexagonal_porosity());
  const auto sq = dem_square(kKn, kKs, kRhoS);
  const auto rsq = dem_random(kKn, kKs, kRhoS, 4 / (2 - std::sqrt(2.0)), dem_square_porosity());
  for (auto [a, b] : {std::pair{hex, r6}, std::pair{sq, rsq}}) {
    CHECK(a.lambda == Approx(b.lambda).epsilon(test::kRoundoff));
    CHECK(a.mu == Approx(b.mu).epsilon(test::kRoundoff));
    CHECK(a.E == Approx(b.E).epsilon(test::kRoundoff));
    CHECK(a.nu == Approx(b.nu).epsilon(test::kRoundoff));
    CHECK(a.vp == Approx(b.vp).epsilon(test::kRoundoff));
    CHECK(a.vs == Approx(b.vs).epsilon(test::kRoundoff));
  }
}

TEST_CASE("every packing keeps Vp/Vs in (1, sqrt3] and plane-stress nu in (-1, 1/3]", "[rockphys][dem]") {
  for (double ratio : {0.0, 0.1, 0.5, 1.0, 3.0, 100.0}) {
    const auto m = dem_random(1e9, ratio * 1e9, 2000, 4.0, 0.2);
    CHECK(m.vp / m.vs <= std::sqrt(3.0) * (1 + test::kRoundoff));
    CHECK(m.vp / m.vs > 1.0);
    CHECK(m.nu <= 1.0 / 3.0 + test::kRoundoff);
    CHECK(m.nu > -1.0);
  }
  CHECK(dem_hexagonal(1e9, 0, 2000).vp / dem_hexagonal(1e9, 0, 2000).vs == Approx(std::sqrt(3.0)));
  CHECK(dem_hexagonal(1e9, 0, 2000).nu == Approx(1.0 / 3.0));
}

TEST_CASE("Cosserat with free rotation gives the classical speeds (3.67)-(3.68) and beta = 2 f ks (3.66)",
          "[rockphys][dem]") {
  const double z = 3.4, porosity = 0.2, f = (1 - porosity) * z / (4 * kPi);
  const auto cos = dem_cosserat(30e9, 15e9, kRhoS, z, porosity, false);
  const auto cl = dem_random(30e9, 15e9, kRhoS, z, porosity);
  CHECK(cos.beta == Approx(f * 30e9).epsilon(test::kRoundoff));
  CHECK(cos.vp == Approx(cl.vp).epsilon(test::kRoundoff));
  CHECK(cos.vs == Approx(cl.vs).epsilon(test::kRoundoff));
  // (3.62) vs (3.64): the grad-div coefficient lambda + mu - beta is 2 f kn.
  CHECK(cos.lambda + cos.mu - cos.beta == Approx(2 * f * 30e9).epsilon(test::kRoundoff));
  CHECK(cos.mu + cos.beta == Approx(cl.mu).epsilon(test::kRoundoff));
  CHECK(cos.vp == Approx(3286).margin(kVelocityTableDigit));  // Table 3.6
}

TEST_CASE("Cosserat with fixed rotation gives Vs^2 = z (kn + 3ks)/(4 pi rho_s) (3.69), faster than Vp for ks = 3kn",
          "[rockphys][dem]") {
  const double z = 4.0, porosity = 0.15, f = (1 - porosity) * z / (4 * kPi), rho = (1 - porosity) * kRhoS;
  const auto fixed = dem_cosserat(30e9, 15e9, kRhoS, z, porosity, true);
  CHECK(fixed.lambda == Approx(f * 15e9).epsilon(test::kRoundoff));
  CHECK(fixed.mu == Approx(f * 45e9).epsilon(test::kRoundoff));
  CHECK(fixed.beta == Approx(f * 30e9).epsilon(test::kRoundoff));
  CHECK(fixed.vs == Approx(std::sqrt(z / (4 * kPi * kRhoS) * (30e9 + 45e9))).epsilon(test::kRoundoff));
  CHECK(fixed.vp == Approx(std::sqrt(z / (4 * kPi * kRhoS) * (90e9 + 15e9))).epsilon(test::kRoundoff));

  // Independent derivation from the contacts (see rotation_fixed_acoustic_tensor): Gamma/rho
  // has eigenvalues Vp^2 (along n) and Vs^2 (across n) for any n.
  const int n_particles = 100, n_contacts = static_cast<int>(z * n_particles / 2);
  const double d_av = 1e-3, area = n_particles * kPi * d_av * d_av / (4 * (1 - porosity));
  std::vector<Contact> c;
  for (int m = 0; m < n_contacts; ++m) c.push_back(contact_at(m * 2 * kPi / n_contacts, d_av, 30e9, 15e9));
  for (double dir_deg : {0.0, 25.0, 90.0}) {
    const double nx = std::cos(dir_deg * kDeg), nz = std::sin(dir_deg * kDeg);
    const auto g = rotation_fixed_acoustic_tensor(c, area, nx, nz);
    const double along = nx * (g[0][0] * nx + g[0][1] * nz) + nz * (g[1][0] * nx + g[1][1] * nz);
    const double across = nz * (g[0][0] * nz - g[0][1] * nx) - nx * (g[1][0] * nz - g[1][1] * nx);
    CHECK(std::sqrt(along / rho) == Approx(fixed.vp).epsilon(kSumRoundoff));
    CHECK(std::sqrt(across / rho) == Approx(fixed.vs).epsilon(kSumRoundoff));
  }

  // Thesis Figure 3.23: ks = 3 kn with rotation fixed makes the S wave faster than the P wave.
  const auto fig = dem_cosserat(1e9, 3e9, kRhoS, z, porosity, true);
  CHECK(fig.vs > fig.vp);
  CHECK(fig.vs / fig.vp == Approx(std::sqrt(10.0 / 6.0)).epsilon(test::kRoundoff));
  const auto free_rot = dem_cosserat(1e9, 3e9, kRhoS, z, porosity, false);
  CHECK(free_rot.vs < free_rot.vp);
}

TEST_CASE("inverse from E and nu round-trips for every packing", "[rockphys][dem]") {
  for (double ks : {0.0, 1e9, 4.4e10, 2e11}) {
    const auto hex = dem_hexagonal(kKn, ks, kRhoS);
    const auto k1 = dem_inverse_from_E_nu(Packing::hexagonal, hex.E, hex.nu);
    CHECK(k1.kn == Approx(kKn).epsilon(test::kRoundoff));
    CHECK(k1.ks == Approx(ks).margin(test::kRoundoff * kKn));
    const auto sq = dem_square(kKn, ks, kRhoS);
    const auto k2 = dem_inverse_from_E_nu(Packing::square, sq.E, sq.nu);
    CHECK(k2.kn == Approx(kKn).epsilon(test::kRoundoff));
    CHECK(k2.ks == Approx(ks).margin(test::kRoundoff * kKn));
    const auto rnd = dem_random(kKn, ks, kRhoS, 3.4, 0.2);
    const auto k3 = dem_inverse_from_E_nu(Packing::random, rnd.E, rnd.nu, 3.4, 0.2);
    CHECK(k3.kn == Approx(kKn).epsilon(test::kRoundoff));
    CHECK(k3.ks == Approx(ks).margin(test::kRoundoff * kKn));
  }
  // Table 3.2 inverted: E = 130.6 GPa, nu = 0.1428 -> kn, ks near 8.8e10, 4.4e10 (table rounding).
  const auto t = dem_inverse_from_E_nu(Packing::hexagonal, 130.6 * GPa, 0.1428);
  CHECK(t.kn == Approx(kKn).epsilon(1e-3));
  CHECK(t.ks == Approx(kKs).epsilon(2e-3));
}

TEST_CASE("inverse from velocities round-trips for every packing", "[rockphys][dem]") {
  for (double ks : {0.0, 1e9, 4.4e10, 2e11}) {
    const auto hex = dem_hexagonal(kKn, ks, kRhoS);
    const auto k1 = dem_inverse_from_velocities(Packing::hexagonal, hex.vp, hex.vs, kRhoS);
    CHECK(k1.kn == Approx(kKn).epsilon(test::kRoundoff));
    CHECK(k1.ks == Approx(ks).margin(test::kRoundoff * kKn));
    const auto sq = dem_square(kKn, ks, kRhoS);
    const auto k2 = dem_inverse_from_velocities(Packing::square, sq.vp, sq.vs, kRhoS);
    CHECK(k2.kn == Approx(kKn).epsilon(test::kRoundoff));
    CHECK(k2.ks == Approx(ks).margin(test::kRoundoff * kKn));
    const auto rnd = dem_random(kKn, ks, kRhoS, 3.4, 0.2);
    const auto k3 = dem_inverse_from_velocities(Packing::random, rnd.vp, rnd.vs, kRhoS, 3.4, 0.2);
    CHECK(k3.kn == Approx(kKn).epsilon(test::kRoundoff));
    CHECK(k3.ks == Approx(ks).margin(test::kRoundoff * kKn));
  }
  // Table 3.6 inverted: 3286, 2151 m/s, z = 3.4 -> near 30e9, 15e9 N/m (table truncation).
  const auto t = dem_inverse_from_velocities(Packing::random, 3286, 2151, kRhoS, 3.4, 0.2);
  CHECK(t.kn == Approx(30e9).epsilon(2e-3));
  CHECK(t.ks == Approx(15e9).epsilon(5e-3));
  // Vp/Vs = sqrt(3) exactly is the ks = 0 limit and is allowed.
  const auto edge = dem_inverse_from_velocities(Packing::hexagonal, std::sqrt(3.0) * 2000, 2000, kRhoS);
  CHECK(edge.ks == Approx(0).margin(test::kRoundoff * edge.kn));
  CHECK(edge.kn > 0);
}

TEST_CASE("a Vp/Vs beyond sqrt(3) or a nu above 1/3 is refused, naming the value", "[rockphys][dem]") {
  CHECK_THROWS_AS(dem_inverse_from_velocities(Packing::hexagonal, 3500, 1500, kRhoS), InputError);
  CHECK_THROWS_WITH(dem_inverse_from_velocities(Packing::hexagonal, 3500, 1500, kRhoS),
                    Contains("vp/vs = 2.333") && Contains("exceeds sqrt(3)") && Contains("(1, sqrt(3)]"));
  CHECK_THROWS_WITH(dem_inverse_from_velocities(Packing::random, 1500, 1500, kRhoS, 4, 0.2),
                    Contains("vp/vs = 1") && Contains("(1, sqrt(3)]"));
  CHECK_THROWS_WITH(dem_inverse_from_E_nu(Packing::square, 10 * GPa, 0.4),
                    Contains("nu = 0.4") && Contains("(-1, 1/3]") && Contains("sqrt(3)"));
  CHECK_THROWS_WITH(dem_inverse_from_E_nu(Packing::square, 10 * GPa, -1.0), Contains("nu = -1"));
  CHECK_THROWS_WITH(dem_inverse_from_E_nu(Packing::random, 10 * GPa, 0.2, 4, 1.0),
                    Contains("porosity = 1") && Contains("[0, 1)"));
  CHECK_THROWS_WITH(dem_inverse_from_velocities(Packing::random, 3000, 2000, kRhoS, 0.0, 0.2),
                    Contains("coordination = 0"));
}

TEST_CASE("bad contacts, areas and stiffnesses are refused, naming the input", "[rockphys][dem]") {
  CHECK_THROWS_WITH(dem_stiffness({{1.0, 1.0, 1.0, 1e9, 1e9}}, 1.0),
                    Contains("contacts[0]") && Contains("unit vector"));
  CHECK_THROWS_WITH(dem_stiffness({{1.0, 0.0, 1.0, 1e9, 1e9}, {0.0, 1.0, -2.0, 1e9, 1e9}}, 1.0),
                    Contains("contacts[1].d = -2"));
  CHECK_THROWS_WITH(dem_stiffness({{1.0, 0.0, 1.0, -1e9, 1e9}}, 1.0), Contains("contacts[0].kn = -1"));
  CHECK_THROWS_WITH(dem_stiffness({{1.0, 0.0, 1.0, 1e9, 1e9}}, 0.0), Contains("area (m^2) = 0"));
  CHECK_THROWS_WITH(dem_hexagonal(0.0, 1e9, kRhoS), Contains("kn (N/m) = 0") && Contains("> 0"));
  CHECK_THROWS_WITH(dem_square(1e9, -1.0, kRhoS), Contains("ks (N/m) = -1") && Contains(">= 0"));
  CHECK_THROWS_WITH(dem_random(1e9, 1e9, -5.0, 4, 0.1), Contains("rho_s (kg/m^3) = -5"));
  CHECK_THROWS_WITH(dem_cosserat(1e9, 1e9, kRhoS, 4, -0.1, false), Contains("porosity = -0.1"));
  // Cracked contacts (kn = ks = 0, thesis section 3.6) are allowed and contribute nothing.
  const auto v = dem_stiffness({{1.0, 0.0, 1.0, 0.0, 0.0}}, 1.0);
  CHECK(v[0][0] == 0.0);
  CHECK(dem_stiffness({}, 1.0)[2][2] == 0.0);
}

TEST_CASE("the Hertz-Mindlin update (3.49)-(3.52) drops open and cracked contacts and scales as F^(1/3) t^(-2/3)",
          "[rockphys][dem]") {
  using namespace fourd::rockphys;
  const double G = 44e9, nu = 0.08, r = 0.3e-3;
  // three contacts of a hexagonal disk (0, 60, 120 degrees), one disk's area, F per metre
  const double F = 2000.0, area = 2 * std::sqrt(3.0) * r * r, rho = 2400;
  std::vector<ForceContact> c;
  for (double deg : {0.0, 60.0, 120.0}) {
    const double a = deg * 3.14159265358979323846 / 180;
    c.push_back({std::cos(a), std::sin(a), 2 * r, F, r, r, false});
  }
  const DemVelocities v = dem_hertz_mindlin_velocities(c, area, rho, G, nu);
  CHECK(v.active == 3);
  // the closed form: (3.20)-(3.21)'s moduli with kn, ks of granular.h's (3.49)-(3.52) at F t,
  // divided by t = 2 r
  ContactStiffness k = hertz_mindlin_contact(G, nu, F * 2 * r, r, r);
  const double kn = k.kn / (2 * r), ks = k.ks / (2 * r);
  CHECK(v.vp_x == Approx(std::sqrt(std::sqrt(3.0) / 4 * (3 * kn + ks) / rho)).epsilon(1e-12));
  CHECK(v.vp_z == Approx(v.vp_x).epsilon(1e-12));
  CHECK(v.vs == Approx(std::sqrt(std::sqrt(3.0) / 4 * (kn + ks) / rho)).epsilon(1e-12));
  // the thesis's literal unit thickness: stiffness ratio (t1 / t2)^(-2/3), velocity its root
  const DemVelocities lit = dem_hertz_mindlin_velocities(c, area, rho, G, nu, 1.0);
  CHECK(lit.vp_x / v.vp_x == Approx(std::pow(1.0 / (2 * r), -1.0 / 3.0)).epsilon(1e-12));
  // doubling every force: V x 2^(1/6)
  auto c2 = c;
  for (auto& x : c2) x.normal_force *= 2;
  CHECK(dem_hertz_mindlin_velocities(c2, area, rho, G, nu).vp_x / v.vp_x == Approx(std::pow(2.0, 1.0 / 6.0)).epsilon(1e-12));
  // a contact in tension and a cracked one carry nothing: C from the one left
  c[1].normal_force = -5.0;
  c[2].cracked = true;
  const DemVelocities one = dem_hertz_mindlin_velocities(c, area, rho, G, nu);
  CHECK(one.active == 1);
  CHECK(one.c[0][0] == Approx(kn * 4 * r * r / area).epsilon(1e-12));  // (3.14): d^2 (ks n1^2 + (kn - ks) n1^4) / V
  CHECK(one.c[1][1] == Approx(0.0).margin(1e-20));
  CHECK_THROWS_WITH(dem_hertz_mindlin_velocities(c, area, -1.0, G, nu), Catch::Contains("rho (kg/m^3) = -1"));
  CHECK_THROWS_WITH(dem_hertz_mindlin_velocities(c, area, rho, G, nu, -2.0), Catch::Contains("thickness (m) = -2"));
}
