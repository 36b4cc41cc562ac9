// PP reflectivity: exact Zoeppritz, Aki-Richards and Shuey. Formulas and sources in
// reflectivity.h; symbols follow Aki & Richards (p, eta, a..H, D).
#include "seismic/reflectivity.h"

#include <Eigen/Dense>
#include <cmath>
#include <fmt/format.h>
#include <string>
#include <utility>

#include "core/error.h"

namespace fourd::seismic {
namespace {

using cplx = std::complex<double>;
constexpr double pi = 3.14159265358979323846;

void check_positive(const char* function, const char* side, const char* key, const char* what,
                    double value) {
  if (!(std::isfinite(value) && value > 0))
    throw InputError(fmt::format("{}: {}.{} = {}: {} must be finite and > 0{}", function, side,
                                 key, value, what,
                                 std::string(key) == "vs"
                                     ? " (fluids, vs = 0, are not supported)"
                                     : ""));
}

void check_inputs(const char* function, const Layer& upper, const Layer& lower, double theta) {
  for (const auto& [side, layer] : {std::pair{"upper", &upper}, std::pair{"lower", &lower}}) {
    check_positive(function, side, "vp", "P-wave velocity (m/s)", layer->vp);
    check_positive(function, side, "vs", "S-wave velocity (m/s)", layer->vs);
    check_positive(function, side, "rho", "density (kg/m^3)", layer->rho);
  }
  if (!(std::isfinite(theta) && theta >= 0 && theta < pi / 2))
    throw InputError(fmt::format(
        "{}: theta = {} rad ({} deg): incidence angle must be in [0, pi/2) rad, i.e. "
        "[0, 90) deg",
        function, theta, theta * 180 / pi));
}

// Vertical slowness sqrt(1/v^2 - p^2), s/m, on the branch Im >= 0 (decaying away from the
// interface for exp(-i omega t)); the argument is built with a +0 imaginary part so the
// principal square root of a negative real gives +i |.|.
cplx vertical_slowness(double v, double p) {
  const cplx s = std::sqrt(cplx(1.0 / (v * v) - p * p, 0.0));
  return s.imag() < 0 ? -s : s;
}

// Field vector (u_x, u_z, tau_xz, tau_zz) / (i omega) of a plane wave of unit amplitude with
// slowness (p, q) in a medium (vp, vs, rho), P (along the slowness) or S (along (q, -p)).
Eigen::Vector4cd wave_field(const Layer& m, double p, cplx q, bool is_p) {
  const double mu = m.rho * m.vs * m.vs;
  const double lambda = m.rho * m.vp * m.vp - 2 * mu;
  const cplx ux = is_p ? m.vp * p : m.vs * q;
  const cplx uz = is_p ? m.vp * q : -m.vs * p;
  Eigen::Vector4cd f;
  f << ux, uz, mu * (q * ux + p * uz), lambda * (p * ux + q * uz) + 2 * mu * q * uz;
  return f;
}

}  // namespace

cplx zoeppritz_pp(const Layer& upper, const Layer& lower, double theta) {
  check_inputs("zoeppritz_pp", upper, lower, theta);
  const double rho1 = upper.rho, rho2 = lower.rho;
  const double vs1 = upper.vs, vs2 = lower.vs;
  const double p = std::sin(theta) / upper.vp;
  const double p2 = p * p;
  const cplx eta_p1 = vertical_slowness(upper.vp, p), eta_s1 = vertical_slowness(vs1, p);
  const cplx eta_p2 = vertical_slowness(lower.vp, p), eta_s2 = vertical_slowness(vs2, p);

  const double a = rho2 * (1 - 2 * vs2 * vs2 * p2) - rho1 * (1 - 2 * vs1 * vs1 * p2);
  const double b = rho2 * (1 - 2 * vs2 * vs2 * p2) + 2 * rho1 * vs1 * vs1 * p2;
  const double c = rho1 * (1 - 2 * vs1 * vs1 * p2) + 2 * rho2 * vs2 * vs2 * p2;
  const double d = 2 * (rho2 * vs2 * vs2 - rho1 * vs1 * vs1);
  const cplx E = b * eta_p1 + c * eta_p2;
  const cplx F = b * eta_s1 + c * eta_s2;
  const cplx G = a - d * eta_p1 * eta_s2;
  const cplx H = a - d * eta_p2 * eta_s1;
  const cplx D = E * F + G * H * p2;
  return ((b * eta_p1 - c * eta_p2) * F - (a + d * eta_p1 * eta_s2) * H * p2) / D;
}

PIncidence zoeppritz_p_incidence(const Layer& upper, const Layer& lower, double theta) {
  check_inputs("zoeppritz_p_incidence", upper, lower, theta);
  const double p = std::sin(theta) / upper.vp;
  const cplx eta_p1 = vertical_slowness(upper.vp, p), eta_s1 = vertical_slowness(upper.vs, p);
  const cplx eta_p2 = vertical_slowness(lower.vp, p), eta_s2 = vertical_slowness(lower.vs, p);

  // incident + Rpp P1up + Rps S1up = Tpp P2down + Tps S2down at z = 0 (upgoing: q = -eta).
  Eigen::Matrix4cd m;
  m.col(0) = wave_field(upper, p, -eta_p1, true);
  m.col(1) = wave_field(upper, p, -eta_s1, false);
  m.col(2) = -wave_field(lower, p, eta_p2, true);
  m.col(3) = -wave_field(lower, p, eta_s2, false);
  const Eigen::Vector4cd rhs = -wave_field(upper, p, eta_p1, true);
  const Eigen::Vector4cd x = m.fullPivLu().solve(rhs);

  // Vertical energy flux of a unit-amplitude wave, up to a common factor: rho v^2 Re(eta).
  const double flux_in = upper.rho * upper.vp * upper.vp * eta_p1.real();
  auto fraction = [&](const Layer& l, double v, cplx eta, cplx amplitude) {
    return l.rho * v * v * eta.real() * std::norm(amplitude) / flux_in;
  };
  return {x(0),
          x(1),
          x(2),
          x(3),
          fraction(upper, upper.vp, eta_p1, x(0)),
          fraction(upper, upper.vs, eta_s1, x(1)),
          fraction(lower, lower.vp, eta_p2, x(2)),
          fraction(lower, lower.vs, eta_s2, x(3))};
}

double aki_richards_pp(const Layer& upper, const Layer& lower, double theta) {
  check_inputs("aki_richards_pp", upper, lower, theta);
  const double p = std::sin(theta) / upper.vp;
  const double sin_t = lower.vp * p;  // sine of the P transmission angle
  if (sin_t >= 1)
    throw InputError(fmt::format(
        "aki_richards_pp: theta = {} rad ({} deg) is at or past the P critical angle "
        "asin(vp1/vp2) = {} rad ({} deg) for upper.vp = {}, lower.vp = {} m/s: the "
        "linearisation needs a real transmission angle, theta in [0, {}) rad; use "
        "zoeppritz_pp there",
        theta, theta * 180 / pi, std::asin(upper.vp / lower.vp),
        std::asin(upper.vp / lower.vp) * 180 / pi, upper.vp, lower.vp,
        std::asin(upper.vp / lower.vp)));
  const double theta_mean = 0.5 * (theta + std::asin(sin_t));
  const double vp = 0.5 * (upper.vp + lower.vp), vs = 0.5 * (upper.vs + lower.vs);
  const double rho = 0.5 * (upper.rho + lower.rho);
  const double dvp = lower.vp - upper.vp, dvs = lower.vs - upper.vs;
  const double drho = lower.rho - upper.rho;
  const double vs2p2 = vs * vs * p * p;
  const double cos_mean = std::cos(theta_mean);
  return 0.5 * (1 - 4 * vs2p2) * drho / rho + dvp / (2 * cos_mean * cos_mean * vp) -
         4 * vs2p2 * dvs / vs;
}

Shuey shuey2(const Layer& upper, const Layer& lower, double theta) {
  check_inputs("shuey2", upper, lower, theta);
  const double vp = 0.5 * (upper.vp + lower.vp), vs = 0.5 * (upper.vs + lower.vs);
  const double rho = 0.5 * (upper.rho + lower.rho);
  const double rvp = (lower.vp - upper.vp) / vp, rvs = (lower.vs - upper.vs) / vs;
  const double rrho = (lower.rho - upper.rho) / rho;
  const double k = (vs / vp) * (vs / vp);
  const double R0 = 0.5 * (rvp + rrho);
  const double G = 0.5 * rvp - 2 * k * (rrho + 2 * rvs);
  const double s = std::sin(theta);
  return {R0, G, R0 + G * s * s};
}

cplx liquid_solid_pp(const Layer& upper, const Layer& lower, double theta) {
  const char* fn = "liquid_solid_pp";
  if (upper.vs != 0) throw InputError(fmt::format("{}: upper.vs = {}: the upper medium must be a liquid (vs = 0)", fn, upper.vs));
  check_positive(fn, "upper", "vp", "P-wave velocity (m/s)", upper.vp);
  check_positive(fn, "upper", "rho", "density (kg/m^3)", upper.rho);
  check_positive(fn, "lower", "vp", "P-wave velocity (m/s)", lower.vp);
  check_positive(fn, "lower", "rho", "density (kg/m^3)", lower.rho);
  if (!(std::isfinite(lower.vs) && lower.vs >= 0))
    throw InputError(fmt::format("{}: lower.vs = {}: S-wave velocity (m/s) must be finite and >= 0", fn, lower.vs));
  if (!(std::isfinite(theta) && theta >= 0 && theta < pi / 2))
    throw InputError(fmt::format("{}: theta = {} rad: incidence angle must be in [0, pi/2) rad", fn, theta));
  const double p = std::sin(theta) / upper.vp;
  const cplx z1 = upper.rho / vertical_slowness(upper.vp, p);
  const cplx z2 = lower.rho / vertical_slowness(lower.vp, p);
  const double b2p2 = lower.vs * lower.vs * p * p;
  const double cos2g = 1 - 2 * b2p2, sin2g_sq = 4 * b2p2 * (1 - b2p2);
  cplx zsum = z2 * cos2g * cos2g;
  if (lower.vs > 0) zsum += lower.rho / vertical_slowness(lower.vs, p) * sin2g_sq;
  return (zsum - z1) / (zsum + z1);
}

}  // namespace fourd::seismic
