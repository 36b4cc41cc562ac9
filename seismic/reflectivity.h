#pragma once
// Plane-wave PP reflection coefficient at a welded interface between two isotropic elastic
// half-spaces, for the AVO fast path: the exact (Zoeppritz) coefficient and two linearised
// forms of it.
//
// Geometry and signs (CONVENTIONS.md "Seismics"): z down; `upper` is the incidence side;
// theta is the P incidence angle from the vertical, in RADIANS (the scene/command-line edge
// converts from degrees). The reflection coefficient is the ratio of reflected to incident
// P displacement amplitude with each P displacement measured along its own direction of
// propagation (Aki & Richards 2002 Fig. 5.5 polarisations), so at normal incidence
// R = (I2 - I1) / (I2 + I1), I = rho vp: positive for an impedance increase downward.
//
// Units: vp, vs in m/s, rho in kg/m^3 (any consistent units work: only ratios and products
// enter). All functions are pure kernels: no I/O, no logging.
//
// Sources
//  [AR]  Aki, K. & Richards, P. G. (2002), Quantitative Seismology, 2nd ed., §5.2: the
//        scattering-matrix boundary conditions (displacement and traction continuity) and the
//        explicit PP coefficient with the auxiliary a, b, c, d, E, F, G, H, D; and
//        eq. (5.44), the linearised (weak-contrast) PP coefficient (equation number as usually
//        cited for the 1980 edition; not checked against the book here).
//  [RPH] Mavko, Mukerji & Dvorkin (2009), The Rock Physics Handbook, 2nd ed., ch. 3 (AVO):
//        the same explicit Zoeppritz form, the Aki-Richards and the Shuey forms.
//  [Sh]  Shuey, R. T. (1985), A simplification of the Zoeppritz equations, Geophysics 50,
//        609-614: R(theta) ~ R0 + G sin^2 theta (+ a tan^2 - sin^2 term dropped here).
#include <complex>

namespace fourd::seismic {

// One elastic half-space. vp, vs in m/s, rho in kg/m^3. All three must be finite and > 0:
// fluids (vs = 0) are NOT handled (the explicit Zoeppritz form divides by vs) and are
// rejected with fourd::InputError. vp^2 > 4/3 vs^2 (positive bulk modulus) is not checked.
struct Layer {
  double vp, vs, rho;
};

// Exact PP reflection coefficient (Zoeppritz equations), explicit form [AR] §5.2 / [RPH]:
//   p = sin(theta) / vp1 (horizontal slowness, s/m), vertical slownesses
//   eta_v = sqrt(1/v^2 - p^2) for v in {vp1, vs1, vp2, vs2} (eta_v = cos(angle)/v),
//   a = rho2 (1 - 2 vs2^2 p^2) - rho1 (1 - 2 vs1^2 p^2)
//   b = rho2 (1 - 2 vs2^2 p^2) + 2 rho1 vs1^2 p^2
//   c = rho1 (1 - 2 vs1^2 p^2) + 2 rho2 vs2^2 p^2
//   d = 2 (rho2 vs2^2 - rho1 vs1^2)
//   E = b eta_p1 + c eta_p2,          F = b eta_s1 + c eta_s2
//   G = a - d eta_p1 eta_s2,          H = a - d eta_p2 eta_s1,        D = E F + G H p^2
//   Rpp = [(b eta_p1 - c eta_p2) F - (a + d eta_p1 eta_s2) H p^2] / D.
// Past a critical angle (vp2 > vp1 and/or vs2 > vp1) eta of that wave is imaginary and Rpp is
// complex. Branch: with the time dependence exp(-i omega t) of [AR], each vertical slowness is
// taken with Im(eta) >= 0 (Re(eta) >= 0 when real), so every transmitted wave decays with depth
// below and every reflected wave decays upward above the interface (no energy from infinity).
// Rpp -> -1 at grazing incidence. Valid for all theta in [0, pi/2); throws fourd::InputError
// for theta outside that range or a bad layer.
std::complex<double> zoeppritz_pp(const Layer& upper, const Layer& lower, double theta);

// All four coefficients for a P wave incident from above, from a direct 4x4 solve of the
// boundary conditions (continuity of u_x, u_z, tau_xz, tau_zz at z = 0, [AR] §5.2), an
// independent route to the same Rpp as zoeppritz_pp. Amplitudes are displacement ratios;
// P polarised along its slowness, S polarised along (eta_s, -p) rotated with it (so the signs
// of Rps and Tps are this convention's). energy_* are the vertical energy-flux fractions
// rho v^2 Re(eta) |A|^2 / (rho1 vp1^2 eta_p1) ([AR] §5.2); they sum to 1 for a lossless
// interface at every angle, with evanescent waves (Im eta > 0, Re eta = 0) carrying none.
struct PIncidence {
  std::complex<double> Rpp, Rps, Tpp, Tps;
  double energy_rpp, energy_rps, energy_tpp, energy_tps;
};
PIncidence zoeppritz_p_incidence(const Layer& upper, const Layer& lower, double theta);

// PP reflection coefficient of a liquid (upper, vs = 0: the sea) over an elastic solid (lower,
// vs >= 0), incidence from the liquid, exact: Brekhovskikh (1980), Waves in Layered Media,
// 2nd ed., §4.4 (the liquid-solid boundary: continuity of u_z and tau_zz, tau_xz = 0):
//   R = (Z2 cos^2 2g + Zs sin^2 2g - Z1) / (Z2 cos^2 2g + Zs sin^2 2g + Z1),
// Z1 = rho1 / eta_p1, Z2 = rho2 / eta_p2, Zs = rho2 / eta_s2 the normal impedances (eta as for
// zoeppritz_pp, p = sin(theta) / vp1), g the shear refraction angle: cos 2g = 1 - 2 vs2^2 p^2,
// sin^2 2g = 4 vs2^2 p^2 (1 - vs2^2 p^2). The pressure ratio, which for P waves in one liquid
// is the displacement ratio of zoeppritz_pp's convention: (I2 - I1) / (I2 + I1) at normal
// incidence, the vs1 -> 0 limit of zoeppritz_pp at every angle (tested), complex past a
// critical angle. lower.vs = 0 gives the liquid-liquid coefficient. Throws
// fourd::InputError for upper.vs != 0, bad theta or layers.
std::complex<double> liquid_solid_pp(const Layer& upper, const Layer& lower, double theta);

// Aki-Richards (1980) linearised PP coefficient, [AR] eq. (5.44), the "average angle" variant:
//   R = 1/2 (1 - 4 vs^2 p^2) drho/rho + dvp / (2 cos^2(th) vp) - 4 vs^2 p^2 dvs/vs,
// with p = sin(theta)/vp1 the exact ray parameter, th = (theta + theta_t)/2 the mean of the
// incidence and P-transmission angles (sin theta_t = vp2 p), d* = lower - upper and vp, vs,
// rho (unsubscripted) the arithmetic means of the two layers. First order in the contrasts:
// it differs from zoeppritz_pp by O(contrast^2) below the critical angle. Throws
// fourd::InputError past the P critical angle (vp2 p >= 1, no real theta_t), where the
// linearisation has no meaning (use zoeppritz_pp), and for bad theta or layers.
double aki_richards_pp(const Layer& upper, const Layer& lower, double theta);

// Shuey (1985) two-term form R(theta) = R0 + G sin^2 theta, with intercept and gradient
// written in velocities and density as the small-angle expansion of Aki-Richards in
// sin^2(theta) ([Sh] with A0 R0 + d(sigma)/(1-sigma)^2 rewritten; [RPH] ch. 3):
//   R0 = 1/2 (dvp/vp + drho/rho),
//   G  = 1/2 dvp/vp - 2 (vs/vp)^2 (drho/rho + 2 dvs/vs)        (means as in aki_richards_pp).
// R0 equals aki_richards_pp at theta = 0 exactly and the exact normal-incidence coefficient
// (I2 - I1)/(I2 + I1) to O(contrast^3). The form is meant for theta below ~30 degrees (the
// dropped term, 1/2 dvp/vp (tan^2 - sin^2), grows as theta^4); it is evaluated for any theta
// in [0, pi/2) without a critical-angle check. Rpp is R0 + G sin^2(theta) at the given theta.
struct Shuey {
  double R0, G, Rpp;
};
Shuey shuey2(const Layer& upper, const Layer& lower, double theta);

}  // namespace fourd::seismic
