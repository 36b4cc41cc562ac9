#include "geomech/failure.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"

namespace fourd::geomech {

void validate(const Strength& s, const char* who) {
  if (!(std::isfinite(s.cohesion) && s.cohesion >= 0))
    throw InputError(fmt::format("{}: cohesion = {:g} MPa: must be finite and >= 0", who, s.cohesion * 1e-6));
  if (!(std::isfinite(s.tensile_strength) && s.tensile_strength >= 0))
    throw InputError(fmt::format("{}: tensile_strength = {:g} MPa: must be finite and >= 0", who, s.tensile_strength * 1e-6));
  if (!(s.friction_angle >= 0 && s.friction_angle < 1.5707963267948966))
    throw InputError(fmt::format("{}: friction_angle = {:g} deg: must be in [0, 90) deg", who,
                                 s.friction_angle * 180 / 3.14159265358979323846));
}

PrincipalStress principal_stresses(double sxx, double szz, double sxz) {
  const double c = 0.5 * (sxx + szz), r = std::hypot(0.5 * (sxx - szz), sxz);
  double theta = 0.5 * std::atan2(2 * sxz, sxx - szz);
  if (theta <= -1.5707963267948966 + 1e-15) theta += 3.14159265358979323846;
  return {c + r, c - r, theta};
}

double failure_angle_tan(double friction_angle) { return std::tan(0.25 * 3.14159265358979323846 + 0.5 * friction_angle); }

double shear_margin(double s1, double s2, const Strength& s) {
  const double t = failure_angle_tan(s.friction_angle);
  return 2 * s.cohesion * t + s2 * t * t - s1;
}

double tensile_margin(double s2, const Strength& s) { return s2 + s.tensile_strength; }

const char* failure_mode_name(FailureMode m) {
  switch (m) {
    case FailureMode::intact: return "intact";
    case FailureMode::tensile: return "tensile";
    case FailureMode::shear: return "shear";
  }
  return "intact";
}

FailureMode failure_mode(const PrincipalStress& p, const Strength& s) {
  if (tensile_margin(p.s2, s) < 0) return FailureMode::tensile;
  if (shear_margin(p.s1, p.s2, s) < 0) return FailureMode::shear;
  return FailureMode::intact;
}

}  // namespace fourd::geomech
