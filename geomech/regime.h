#pragma once
// Analytic failure regimes of a reservoir under a uniform pore-pressure change (thesis §5.2-5.3,
// Figs 5.1, 5.2, 5.5, 5.8), from the stress path coefficients gamma of an ellipsoidal
// reservoir (rudnicki.h: the spheroid (1.82)-(1.83), 3D; or the plane-strain elliptic
// cylinder, the 2D section's inclusion).
//
// The effective stresses after a change dP (5.1), with Biot's alpha (sigma' = sigma - alpha p;
// the thesis writes alpha = 1):
//   sigma'_i = sigma'_i,ini + (gamma_i - alpha) dP,   i = h (horizontal), v (vertical),
// compression positive, Pa; dP > 0 injection. Then
//  - tensile (5.2)-(5.3), injection: sigma'_i reaches -T when sigma'_i,ini / dP = (alpha -
//    gamma_i) - T / dP; the envelope f_i = (sigma'_i,ini + T) / dP - (alpha - gamma_i) (with
//    T = 0 and alpha = 1, (5.3)) is negative where it fails: f_h < 0 opens vertical fractures
//    (the horizontal stress goes tensile), f_v < 0 horizontal ones. Defined for dP > 0 only.
//  - shear (5.5)-(5.7): Mohr-Coulomb on the final stresses, f = 2 S tan(beta) + s3 tan^2(beta)
//    - s1, s1 = max(sigma'_v, sigma'_h), s3 the other (the thesis writes sigma'_v > sigma'_h,
//    (5.5), and with sigma'_v,ini = sigma'_h,ini / K0 (5.6) obtains (5.7); the two agree
//    where sigma'_v > sigma'_h, tested), negative past failure, in Pa.
// e = thickness / length of the reservoir. The stresses are those of the reservoir's
// interior (uniform inside an ellipsoidal inclusion), for a reservoir elastically like its
// surroundings, in an infinite medium (no free surface): a screening tool, not the engine.
#include <functional>

#include "geomech/failure.h"

namespace fourd::geomech {

enum class InclusionShape { spheroid, elliptic_cylinder };
const char* inclusion_shape_name(InclusionShape s);

struct RegimeInputs {
  double nu = 0.25, biot = 1.0;
  double sh0 = 0, sv0 = 0;   // initial effective stresses, Pa (compression positive)
  double dp = 0;             // pore-pressure change, Pa (> 0 injection)
  Strength strength;         // S, phi, T
  InclusionShape shape = InclusionShape::spheroid;
};

double regime_gamma_h(const RegimeInputs& in, double e);
double regime_gamma_v(const RegimeInputs& in, double e);

struct RegimeState {
  double gamma_h, gamma_v;
  double sh, sv;          // final effective stresses, Pa
  double f_h, f_v;        // tensile envelopes (5.3) (dimensionless; NaN unless dp > 0)
  double f_shear;         // (5.5) on the final stresses, Pa
  FailureMode mode;       // what the final stresses do (tensile first, as failure_mode)
};
// Throws InputError (naming the value and range) for bad nu, biot, e or strength.
RegimeState regime_at(const RegimeInputs& in, double e);

// (5.7) exactly as printed: 2 S tan(beta) + dP (tan^2(beta) (gamma_h - 1) - (gamma_v - 1)) +
// sigma'_h,ini (tan^2(beta) - 1 / K0), K0 = sigma'_h,ini / sigma'_v,ini. Equals f_shear where
// the final sigma'_v >= sigma'_h and alpha = 1 (the thesis's).
double thesis_shear_envelope(const RegimeInputs& in, double e);

// The aspect ratios in [e_lo, e_hi] where f(e) changes sign (scanned on 400 log-spaced points,
// each root refined by bisection to 1e-10 relative), in increasing order.
std::vector<double> critical_aspect_ratios(const std::function<double(double)>& f, double e_lo = 1e-3,
                                           double e_hi = 10.0);

}  // namespace fourd::geomech
