#pragma once
// Rock failure criteria of the modified DEM (thesis §4.2.2, Fig 4.5): Mohr-Coulomb in shear
// with a tension cut-off, on an in-plane stress state. Shared by the cluster engine and the
// analytic regime functions (geomech/regime.h).
//
// Signs and units (CONVENTIONS.md): effective stresses, compression positive, Pa; angles in
// radians. The in-plane principal stresses (the thesis's (4.16)-(4.17), whose printed square
// root lacks the factor 4 on the shear term: the correct form is used)
//   s1,2 = (sxx + szz) / 2 +- sqrt(((sxx - szz) / 2)^2 + sxz^2),   s1 >= s2,
// and s1's direction from the x axis, theta = atan2(2 sxz, sxx - szz) / 2.
// Mohr-Coulomb (4.14)-(4.15), |tau| = S + N tan(phi) on the plane at beta = pi/4 + phi/2 from
// s2's direction (4.20), written in principal stresses as (5.4):
//   s1 = 2 S tan(beta) + s2 tan^2(beta)   at failure,
// so the shear margin f = 2 S tan(beta) + s2 tan^2(beta) - s1 (5.5) is negative past failure.
// Tension cut-off (4.21): failure when s2 < -T; the tensile margin s2 + T is negative past it.
// Validity: isotropic strength; the intermediate (out-of-plane) stress plays no part (the
// thesis's 2D criterion).
namespace fourd::geomech {

struct Strength {
  double cohesion = 0;          // S, Pa, >= 0
  double friction_angle = 0;    // phi, rad, in [0, pi/2)
  double tensile_strength = 0;  // T, Pa, >= 0
};
// InputError naming `who`, the value and the allowed range.
void validate(const Strength& s, const char* who);

struct PrincipalStress {
  double s1, s2;  // Pa, s1 >= s2, compression positive
  double theta;   // rad, direction of s1 from the x axis, in (-pi/2, pi/2]
};
PrincipalStress principal_stresses(double sxx, double szz, double sxz);

// tan(beta) of (4.20), beta = pi/4 + phi/2.
double failure_angle_tan(double friction_angle);
// f of (5.5) on the principal stresses: 2 S tan(beta) + s2 tan^2(beta) - s1 (< 0: shear failure).
double shear_margin(double s1, double s2, const Strength& s);
// s2 + T (< 0: tensile failure, (4.21)).
double tensile_margin(double s2, const Strength& s);

enum class FailureMode { intact, tensile, shear };
const char* failure_mode_name(FailureMode m);
// Tensile takes precedence where both margins are negative (the cut-off bounds the envelope).
FailureMode failure_mode(const PrincipalStress& p, const Strength& s);

}  // namespace fourd::geomech
