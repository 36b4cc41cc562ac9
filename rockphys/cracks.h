#pragma once
// Effective elastic moduli of cracked rock: isotropic (randomly oriented cracks) and
// transversely isotropic (one set of aligned penny-shaped cracks).
//
// Sources:
//   Thesis (1.86)-(1.90): dilute Budiansky-O'Connell moduli; (1.88) crack density;
//          (1.91)-(1.95): anisotropic form C*_ij = C_ij (1 - Q_ij zeta).
//   Budiansky & O'Connell (1976), IJSS 12, 81; O'Connell & Budiansky (1974), JGR 79, 5412:
//          self-consistent moduli, dry and fluid-saturated; Mavko, Mukerji & Dvorkin,
//          The Rock Physics Handbook, 2nd ed. (RPH) §4.9.
//   Hudson (1980), Math. Proc. Camb. Phil. Soc. 88, 371; Hudson (1981), GJRAS 64, 133:
//          first-order corrections for aligned penny-shaped cracks; RPH §4.10.
//
// Units: SI. Moduli in Pa; crack density, aspect ratio, Poisson's ratio dimensionless;
// lengths in m, areas in m^2, volumes in m^3.
// Stiffness matrices in Voigt order 11 22 33 23 13 12 with C44 = mu (not 2 mu), i.e. the
// matrix maps engineering strains (gamma_23 = 2 eps_23, ...) to stresses.
//
// Common validity checks (fourd::InputError naming the input, its value and the range):
//   K0 > 0 and G0 > 0 (finite), equivalently the mineral Poisson's ratio
//   nu0 = (3 K0 - 2 G0) / (2 (3 K0 + G0)) in (-1, 0.5); crack density >= 0;
//   aspect ratio in (0, 1]; inclusion / fluid moduli >= 0.
#include <vector>

#include <Eigen/Core>

namespace fourd::rockphys {

// Isotropic moduli of a cracked rock (Pa) and its Poisson's ratio (dimensionless).
struct CrackedModuli {
  double K;
  double G;
  double nu;
};

// Crack density, thesis (1.88): zeta = (2 n / pi) <A^2 / P>, n = N / V cracks per unit volume,
// evaluated as zeta = (2 / (pi V)) sum_i A_i^2 / P_i for planar cracks of area A_i (m^2) and
// perimeter P_i (m) in a volume V (m^3). Dimensionless. For a penny of radius a
// (A = pi a^2, P = 2 pi a) each crack contributes a^3 / V, the penny form below.
// Requires areas.size() == perimeters.size(), A_i > 0, P_i > 0 with P_i^2 >= 4 pi A_i
// (isoperimetric inequality: no planar crack encloses more area than a circle), V > 0.
// An empty list gives 0.
double crack_density_from_cracks(const std::vector<double>& areas, const std::vector<double>& perimeters,
                                 double volume);

// Penny-shaped crack density e = N a^3 / V (Budiansky & O'Connell 1976; RPH §4.9), the
// special case of (1.88). n_cracks >= 0, radius a > 0 (m), volume V > 0 (m^3).
double crack_density_penny(int n_cracks, double radius, double volume);

enum class CrackForm { dilute, self_consistent };

// Dry, randomly oriented penny-shaped cracks in an isotropic mineral (K0, G0 in Pa).
//  dilute (thesis (1.86)-(1.90), non-interacting cracks):
//    K* = K0 (1 - Q1 e), G* = G0 (1 - Q2 e),
//    Q1 = 16/9 (1 - nu0^2) / (1 - 2 nu0), Q2 = 32/45 (1 - nu0)(5 - nu0) / (2 - nu0).
//    Valid while both moduli stay positive: e <= min(1/Q1, 1/Q2); beyond, InputError naming
//    that limit. Any nu0 in (-1, 0.5).
//  self_consistent (Budiansky & O'Connell 1976; RPH §4.9): nu* solves
//    e = 45/16 (nu0 - nu*)(2 - nu*) / ((1 - nu*^2)(10 nu0 - 3 nu0 nu* - nu*)),
//    K*/K0 = 1 - 16/9 (1 - nu*^2)/(1 - 2 nu*) e, G*/G0 = 1 - 32/45 (1 - nu*)(5 - nu*)/(2 - nu*) e.
//    nu* falls from nu0 (e = 0) to 0 at e = 9/16, where K* = G* = 0; e > 9/16 is an InputError
//    naming the limit 9/16. Requires nu0 in (0, 0.5): for nu0 <= 0 the relation above does not
//    reach nu* = 0 and the 9/16 limit does not hold (InputError).
// Returns K*, G* (Pa) and nu* (dimensionless).
CrackedModuli budiansky_oconnell_dry(double K0, double G0, double crack_density, CrackForm form);

// Fluid-saturated, randomly oriented penny cracks, self-consistent (O'Connell & Budiansky 1974;
// RPH §4.9). Form used here (nu* and K* are the effective moduli throughout):
//    e = 45/16 (nu0 - nu*)(2 - nu*) / ((1 - nu*^2) [D (1 + 3 nu0)(2 - nu*) - 2 (1 - 2 nu0)]),
//    K*/K0 = 1 - 16/9 (1 - nu*^2)/(1 - 2 nu*) D e,
//    G*/G0 = 1 - 32/45 (1 - nu*) [D + 3/(2 - nu*)] e,
//    D = [1 + 4/(3 pi) (1 - nu*^2)/(1 - 2 nu*) omega K0/K*]^-1,  omega = K_fl / (alpha K0).
// D is the fraction of the dry crack-opening compliance left when the fluid (K_fl) resists the
// opening of a crack of aspect ratio alpha in the effective medium; D = 1 is dry, D -> 0 is
// unrelaxed incompressible fill. Eliminating K* with the K* equation gives, for each nu*,
//    e D^2 - (e + c + 3 omega/(4 pi)) D + c = 0,  c = 9/16 (1 - 2 nu*)/(1 - nu*^2),
// whose root in [0, 1] is taken; nu* then solves the e equation (bisection).
// (Some implementations put (1 - nu0^2) in c; that differs from this form by O(e^2) in D,
// about 1e-5 relative in K* at e = 0.1.) K_fl = 0 gives D = 1 and the dry self-consistent
// result. K_fl >= 0 (Pa), aspect_ratio in (0, 1], nu0 in (0, 0.5); e must leave K*, G* > 0,
// else InputError naming the crack density. Returns K*, G* (Pa) and nu*.
CrackedModuli budiansky_oconnell_saturated(double K0, double G0, double crack_density, double K_fl,
                                           double aspect_ratio);

// 6x6 stiffness, Voigt order 11 22 33 23 13 12, C44 = mu (Pa).
using Stiffness = Eigen::Matrix<double, 6, 6>;

// Crack-plane normal: x3 gives VTI (horizontal cracks), x1 gives HTI (vertical cracks).
enum class CrackNormal { x1, x3 };

// The stiffness of a material turned by phi (rad) about x2 in the x1-x3 plane, its axis x1 going
// to (cos phi, 0, sin phi) (toward +x3, down): c'_ijkl = a_ip a_jq a_kr a_ls c_pqrs with
// a = [[cos, 0, -sin], [0, 1, 0], [sin, 0, cos]], by the Bond matrix M (Auld 1973, Acoustic
// Fields and Waves in Solids, vol. 1 §3; Mavko et al., The Rock Physics Handbook §1.4):
// C' = M C M^T. A VTI or HTI stiffness turned by phi gains C15, C35 (the x-z plane's tilt
// couplings) and C46. The compliance (engineering shear strain) turns as S' = N S N^T,
// N = M^-T, so that rotated_compliance(C^-1) = rotated(C)^-1.
Stiffness rotated_xz(const Stiffness& C, double phi);
Stiffness rotated_xz_compliance(const Stiffness& S, double phi);

// Isotropic stiffness: C11 = K + 4G/3, C12 = K - 2G/3, C44 = G (Pa). K > 0, G > 0.
Stiffness isotropic_stiffness(double K, double G);

// Hudson (1980, 1981) first-order effective stiffness, RPH §4.10, for one set of aligned
// penny-shaped cracks of density e = N a^3 / V and aspect ratio alpha filled with a weak
// inclusion (K_incl, G_incl, Pa; 0, 0 for dry cracks), normal along x3:
//    C = C0 + C1, lambda = K0 - 2 G0/3, mu = G0,
//    C1_11 = C1_22 = C1_12 = -lambda^2/mu e U3,  C1_13 = C1_23 = -lambda (lambda + 2 mu)/mu e U3,
//    C1_33 = -(lambda + 2 mu)^2/mu e U3,  C1_44 = C1_55 = -mu e U1,  C1_66 = 0,
//    U1 = 16 (lambda + 2 mu) / (3 (3 lambda + 4 mu)) / (1 + M),
//    U3 = 4 (lambda + 2 mu) / (3 (lambda + mu)) / (1 + kappa),
//    M = 4 G_incl (lambda + 2 mu) / (pi alpha mu (3 lambda + 4 mu)),
//    kappa = (K_incl + 4 G_incl/3)(lambda + 2 mu) / (pi alpha mu (lambda + mu)).
// Normal x1: the same tensor with axes 1 and 3 exchanged (C11 <-> C33, C44 <-> C66, ...).
// Validity: e << 1 (Hudson suggests e < ~0.1) and alpha << 1 (thin cracks, "weak"
// inclusions); the first-order stiffness must stay positive definite, else InputError naming
// the crack density. aspect_ratio in (0, 1]; K_incl, G_incl >= 0. Returns Pa.
Stiffness hudson_first_order(double K0, double G0, double crack_density, double aspect_ratio, double K_incl,
                             double G_incl, CrackNormal normal);

// Dry penny cracks as linear-slip interfaces (Schoenberg & Douma 1988, Geophys. Prosp. 36 571;
// Schoenberg & Sayers 1995, Geophysics 60(1) 204): the sets' compliances add to the isotropic
// rock's, S = S0 + sum_sets Delta S, C = S^-1. A set of density e with normal n has normal and
// tangential excess compliances (engineering shear strain, Voigt 11 22 33 23 13 12)
//   Z_N = e U3 / mu,  Z_T = e U1 / mu,   U1 = 16 P / (3 (3 lambda + 4 mu)), U3 = 4 P / (3 (lambda + mu)),
// Hudson's dry U1, U3 (P = lambda + 2 mu), so that to first order in e, C = C0 - C0 Delta S C0 is
// hudson_first_order; unlike it, C stays positive definite at every density (the cracks do not
// interact: Kachanov 1992's non-interaction approximation). Two sets: normals x1 (density e_x1,
// vertical cracks in the x-z plane: HTI) and x3 (e_x3, horizontal: VTI); each e >= 0. Pa.
Stiffness linear_slip_dry(double K0, double G0, double e_x1, double e_x3);
// The two sets' excess compliance Delta S alone (1/Pa; linear_slip_dry's C = (S0 + Delta S)^-1).
Stiffness linear_slip_excess_compliance(double K0, double G0, double e_x1, double e_x3);

// Thesis (1.91)-(1.95), one crack set (N = 1) normal to the given axis, as printed:
//    C*_ij = C0_ij (1 - Q_ij zeta),  Q11 = Q22 = nu^2/(1 - 2 nu),  Q12 = nu (1 - nu)/(1 - 2 nu),
//    Q13 = Q23 = Q33 = (1 - nu)^2/(1 - 2 nu),  Q44 = (1 - nu)/(2 - nu).
// The thesis lists no Q55, Q66: here Q55 = Q44 (transverse isotropy about the normal) and
// Q66 = 0, the only value consistent with the printed Q11, Q12, since C11 Q11 = C12 Q12 keeps
// C66 = (C11 - C12)/2. Well defined, but its normalisation differs from Hudson's: each printed
// Q_ij is exactly 3/16 of Hudson's dry first-order relative correction, so
//    thesis_aligned_cracks(zeta) == hudson_first_order(e = 3 zeta / 16, dry)
// (identity tested). With zeta from (1.88) (= N a^3/V for pennies, the same as Hudson's e) the
// printed form therefore weakens the rock 16/3 times less than Hudson (1981) / RPH §4.10; the
// factor 16/3 appears to be missing from the printed (1.92)-(1.95). Prefer hudson_first_order.
// Validity as hudson_first_order; nu0 in (-1, 0.5), zeta >= 0, result positive definite. Pa.
Stiffness thesis_aligned_cracks(double K0, double G0, double crack_density, CrackNormal normal);

}  // namespace fourd::rockphys
