#include "geomech/regime.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "geomech/rudnicki.h"

namespace fourd::geomech {

const char* inclusion_shape_name(InclusionShape s) {
  return s == InclusionShape::spheroid ? "spheroid (3D, Rudnicki 1999)" : "elliptic cylinder (plane strain)";
}

double regime_gamma_h(const RegimeInputs& in, double e) {
  return in.shape == InclusionShape::spheroid ? rudnicki_gamma_h(in.nu, e, in.biot)
                                              : plane_strain_ellipse_gamma_h(in.nu, e, in.biot);
}

double regime_gamma_v(const RegimeInputs& in, double e) {
  return in.shape == InclusionShape::spheroid ? rudnicki_gamma_v(in.nu, e, in.biot)
                                              : plane_strain_ellipse_gamma_v(in.nu, e, in.biot);
}

RegimeState regime_at(const RegimeInputs& in, double e) {
  validate(in.strength, "regime");
  if (!(in.biot > 0 && in.biot <= 1))
    throw InputError(fmt::format("regime: biot = {:g}: must be in (0, 1]", in.biot));
  if (!std::isfinite(in.sh0) || !std::isfinite(in.sv0) || !std::isfinite(in.dp))
    throw InputError(fmt::format("regime: sigma'_h,ini = {:g}, sigma'_v,ini = {:g} and dP = {:g} Pa must be finite", in.sh0,
                                 in.sv0, in.dp));
  RegimeState r{};
  r.gamma_h = regime_gamma_h(in, e);
  r.gamma_v = regime_gamma_v(in, e);
  // (5.1) with Biot's alpha: sigma' = sigma - alpha p, so d sigma' = (gamma - alpha) dP (the
  // thesis writes alpha = 1).
  const double a = in.biot;
  r.sh = in.sh0 + (r.gamma_h - a) * in.dp;
  r.sv = in.sv0 + (r.gamma_v - a) * in.dp;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double T = in.strength.tensile_strength;
  r.f_h = in.dp > 0 ? (in.sh0 + T) / in.dp - (a - r.gamma_h) : nan;  // (5.3), T and alpha added
  r.f_v = in.dp > 0 ? (in.sv0 + T) / in.dp - (a - r.gamma_v) : nan;
  const double s1 = std::max(r.sh, r.sv), s3 = std::min(r.sh, r.sv);
  r.f_shear = shear_margin(s1, s3, in.strength);  // (5.5)
  r.mode = failure_mode({s1, s3, 0.0}, in.strength);
  return r;
}

double thesis_shear_envelope(const RegimeInputs& in, double e) {
  const double t = failure_angle_tan(in.strength.friction_angle), t2 = t * t;
  const double gh = regime_gamma_h(in, e), gv = regime_gamma_v(in, e);
  const double k0 = in.sh0 / in.sv0;
  return 2 * in.strength.cohesion * t + in.dp * (t2 * (gh - 1) - (gv - 1)) + in.sh0 * (t2 - 1 / k0);  // (5.7)
}

std::vector<double> critical_aspect_ratios(const std::function<double(double)>& f, double e_lo, double e_hi) {
  if (!(e_lo > 0 && e_hi > e_lo))
    throw InputError(fmt::format("critical_aspect_ratios: the range [{:g}, {:g}] must have 0 < e_lo < e_hi", e_lo, e_hi));
  constexpr int n = 400;
  std::vector<double> roots;
  double a = e_lo, fa = f(a);
  for (int i = 1; i <= n; ++i) {
    const double b = e_lo * std::pow(e_hi / e_lo, static_cast<double>(i) / n), fb = f(b);
    if (std::isfinite(fa) && std::isfinite(fb) && (fa < 0) != (fb < 0)) {
      double lo = a, hi = b, flo = fa;
      while (hi - lo > 1e-10 * hi) {
        const double m = 0.5 * (lo + hi), fm = f(m);
        if ((fm < 0) == (flo < 0)) lo = m, flo = fm;
        else hi = m;
      }
      roots.push_back(0.5 * (lo + hi));
    }
    a = b, fa = fb;
  }
  return roots;
}

}  // namespace fourd::geomech
