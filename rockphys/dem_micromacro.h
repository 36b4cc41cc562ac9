#pragma once
// DEM micro-macro relations: macroscopic 2D elastic constants and wave speeds of a bonded
// disc packing from its contact stiffnesses kn, ks, and the inverse. Source: the thesis,
// chapter 3, eqs. (3.14)-(3.46) (classical continuum) and (3.62)-(3.70) (Cosserat continuum).
//
// Units (SI, CONVENTIONS.md): the model is 2D with unit thickness (1 m out of plane).
//  - kn, ks: contact normal and shear stiffness, N/m (force per unit displacement, per unit
//    thickness of the 2D model, as PFC2D reports them). Then C = kn d^2 / V has N/m * m^2 / m^2
//    = N/m per metre of thickness = Pa, so every modulus below is in Pa for unit thickness.
//  - d: branch length (centre-to-centre distance of the two discs of a contact), m.
//  - area V: area of the cluster (m^2); volume = V * 1 m.
//  - rho_s: density of the disc material, kg/m^3; bulk density rho = (1 - Phi) rho_s (3.18).
//  - velocities m/s; porosity Phi and coordination number z dimensionless.
// Axes: x to the right, z downward (CONVENTIONS.md); the thesis's index 1 is x, 2 is z.
// Validity: linear elastic bonded contacts, small strain. The closed forms for the hexagonal,
// square and random packings are dynamic moduli; for dense (hexagonal, square) packings the
// static moduli agree (Tables 3.2, 3.5), for a loose random packing they do not (thesis
// section 3.4.2: static nu follows the empirical (3.47) instead).
// Every packing gives nu = (kn - ks)/(3 kn + ks) in (-1, 1/3] (plane stress) and
// Vp/Vs = sqrt((3 kn + ks)/(kn + ks)) in (1, sqrt(3)]: Vp/Vs > sqrt(3) needs ks < 0.
// Bad input throws fourd::InputError naming the input, its value and the allowed range.
//
// Misprints found in the thesis (checked against dimensions, (3.14) and the tables):
//  - (3.29): printed V_s = sqrt((kn + ks) / (2 (2 - sqrt 2) rho_s)); the factor 2 must be pi:
//    V_s = sqrt((kn + ks) / (pi (2 - sqrt 2) rho_s)), which follows from (3.26), (3.27) and
//    reproduces Table 3.4 (Vs = 5222 m/s; the printed form gives 6545 m/s).
//  - (3.32)-(3.34): the prefactor 1/(2V) is inconsistent with (3.14) (1/V) and with
//    z = 2 Nc/Np; with 1/(2V) the results would be half of (3.40)-(3.42). (3.40)-(3.42) are
//    the correct ones (they reduce to (3.15)-(3.17) for z = 6 and reproduce Table 3.6).
//  - Tables 3.1-3.6 truncate rather than round the last digit (Vp hex 7477.7 -> 7477,
//    nu 0.142857 -> 0.1428, E square 150.857 GPa -> 150.8).
#include <array>
#include <vector>

namespace fourd::rockphys {

// One contact of a cluster: unit branch vector I = (nx, nz) (direction from one disc centre
// to the other, |I| = 1), branch length d (m, > 0), stiffnesses kn, ks (N/m, >= 0; a
// cracked or tensile contact has kn = ks = 0, thesis section 3.6). For a contact shared with
// a neighbouring cluster pass half of kn and ks (thesis section 3.3.1).
struct Contact {
  double nx, nz;
  double d;
  double kn, ks;
};

// 2D stiffness in Voigt form. Convention: row/column 0 <-> (11) = xx, 1 <-> (22) = zz,
// 2 <-> (12) = xz; entries are the tensor components, e.g. voigt[0][2] = C_1112,
// voigt[2][2] = C_1212, so sigma = voigt * (eps_11, eps_22, 2 eps_12) (engineering shear).
using Voigt3 = std::array<std::array<double, 3>, 3>;

// Full tensor C_ijkl, indices 0 (x, thesis 1) and 1 (z, thesis 2).
using Tensor2D = std::array<std::array<std::array<std::array<double, 2>, 2>, 2>, 2>;

// Thesis (3.14): C_ijkl = (1/V) sum_m [ ks d^2/4 (I_j I_k delta_il + I_i I_k delta_jl
//   + I_j I_l delta_ik + I_i I_l delta_jk) + (kn - ks) d^2 I_i I_j I_k I_l ]
// for the contacts of a cluster of area V (m^2, > 0, unit thickness). Returns Pa.
// The result has the major and minor symmetries. An empty contact list gives zero.
Tensor2D dem_stiffness_tensor(const std::vector<Contact>& contacts, double area);

// (3.14) in the Voigt form above (same contract as dem_stiffness_tensor).
Voigt3 dem_stiffness(const std::vector<Contact>& contacts, double area);

// Full-index accessor into a Voigt3 (indices 0 or 1 each, e.g. (0,1,0,1) -> C_1212).
// Throws InputError for an index outside {0, 1}.
double voigt_component(const Voigt3& c, int i, int j, int k, int l);

// Macroscopic isotropic constants of a packing: lambda, mu (2D Lame constants, Pa), E (Pa) and
// nu (-) for plane stress, i.e. the 2D Young's modulus and Poisson's ratio of a biaxial test
// with free lateral stress, E = 4 mu (lambda + mu)/(lambda + 2 mu), nu = lambda/(lambda + 2 mu)
// (as (3.22)-(3.23) are derived), and vp = sqrt((lambda + 2 mu)/rho), vs = sqrt(mu/rho) (m/s).
struct DemMacro {
  double lambda, mu, E, nu, vp, vs;
};

// Porosity of the hexagonal packing, (3.19): 1 - pi/(2 sqrt 3) = 0.0931.
double dem_hexagonal_porosity();
// Porosity of the square packing with centre disc, (3.27): 1 - pi (1 - 1/sqrt 2) = 0.0798.
double dem_square_porosity();

// Hexagonal packing of equal discs, (3.15)-(3.17), (3.20)-(3.23):
// lambda + 2 mu = sqrt3/4 (3kn + ks), lambda = sqrt3/4 (kn - ks), mu = sqrt3/4 (kn + ks),
// E = 2 sqrt3 kn (kn + ks)/(3kn + ks), nu = (kn - ks)/(3kn + ks),
// Vp^2 = 3 (3kn + ks)/(2 pi rho_s), Vs^2 = 3 (kn + ks)/(2 pi rho_s).
// kn > 0, ks >= 0 (N/m), rho_s > 0 (kg/m^3). Independent of disc size.
DemMacro dem_hexagonal(double kn, double ks, double rho_s);

// Square packing with a small disc at each square's centre, (3.24)-(3.31), porosity (3.27):
// lambda + 2 mu = (3kn + ks)/2, lambda = (kn - ks)/2, mu = (kn + ks)/2,
// E = 4 kn (kn + ks)/(3kn + ks) (3.30), nu (3.31) as hexagonal,
// Vp^2 = (3kn + ks)/(pi (2 - sqrt2) rho_s) (3.28), Vs^2 = (kn + ks)/(pi (2 - sqrt2) rho_s)
// ((3.29) corrected, see the misprints above). kn > 0, ks >= 0 (N/m), rho_s > 0 (kg/m^3).
DemMacro dem_square(double kn, double ks, double rho_s);

// Random (loose) packing with uniformly distributed contact normals, (3.40)-(3.44), (3.46):
// with f = (1 - Phi) z/(4 pi): lambda + 2 mu = f (3kn + ks), lambda = f (kn - ks),
// mu = f (kn + ks); Vp^2 = z (3kn + ks)/(4 pi rho_s), Vs^2 = z (kn + ks)/(4 pi rho_s);
// nu = (1 - ks/kn)/(3 + ks/kn) (3.46); E = 8 f kn (kn + ks)/(3kn + ks) (plane stress, from
// (3.40)-(3.42) as (3.22) is from (3.15)-(3.16); not printed in the thesis).
// z = 6 with Phi = dem_hexagonal_porosity() gives dem_hexagonal exactly; the square packing
// is z = 4/(2 - sqrt 2) (3.45) with Phi = dem_square_porosity().
// kn > 0, ks >= 0 (N/m), rho_s > 0 (kg/m^3), coordination z > 0 (contacts per particle),
// porosity in [0, 1). Dynamic moduli only for a loose packing (section 3.4.2).
DemMacro dem_random(double kn, double ks, double rho_s, double coordination, double porosity);

// Cosserat (micropolar) constants of the random packing, (3.62)-(3.70), Mindlin's 2D wave
// equations (3.64)-(3.65), f = (1 - Phi) z/(4 pi), rho = (1 - Phi) rho_s:
//  - rotation free (rotation_fixed = false), matching (3.62)-(3.63) to (3.64)-(3.65):
//    beta = 2 f ks (3.66), lambda + 2 mu = f (3kn + ks), mu + beta = f (kn + ks), hence
//    mu = f (kn - ks) (may be negative for ks > kn; only mu + beta is a shear stiffness),
//    lambda = f (kn + 3 ks); vp = sqrt((lambda + 2 mu)/rho) (3.67), vs = sqrt((mu + beta)/rho)
//    (3.68), the same speeds as (3.43)-(3.44).
//  - rotation fixed (theta = 0): lambda = f (kn - ks), mu = f (kn + ks), beta = 2 f ks (3.66),
//    vs = sqrt((mu + beta)/rho) = sqrt(z (kn + 3ks)/(4 pi rho_s)) (3.69),
//    vp = sqrt((lambda + 2 mu)/rho) = sqrt(z (3kn + ks)/(4 pi rho_s)) (3.70);
//    vs > vp when ks > kn (thesis Figure 3.23).
// Inputs and ranges as dem_random.
struct CosseratMacro {
  double lambda, mu, beta, vp, vs;
};
CosseratMacro dem_cosserat(double kn, double ks, double rho_s, double coordination, double porosity,
                           bool rotation_fixed);

enum class Packing { hexagonal, square, random };

// Contact stiffnesses kn, ks (N/m).
struct ContactStiffness2 {
  double kn, ks;
};

// Inverse of the plane-stress E, nu relations ((3.22)-(3.23), (3.30)-(3.31), random as
// dem_random): ks/kn = (1 - 3 nu)/(1 + nu), kn = E/(4 f (1 - nu)) with f = sqrt3/4 (hexagonal),
// 1/2 (square), (1 - Phi) z/(4 pi) (random). E > 0 (Pa); nu in (-1, 1/3] (nu > 1/3 would need
// ks < 0: the limit Vp/Vs = sqrt(3) of every DEM packing). coordination (> 0) and porosity
// ([0, 1)) are used for Packing::random only and ignored otherwise.
ContactStiffness2 dem_inverse_from_E_nu(Packing p, double E, double nu, double coordination = 6,
                                        double porosity = 0);

// Inverse of the velocity relations ((3.20)-(3.21), (3.28)-(3.29), (3.43)-(3.44)) with
// Vs^2 = c (kn + ks)/rho_s, c = 3/(2 pi), 1/(pi (2 - sqrt2)), z/(4 pi):
// kn = rho_s (vp^2 - vs^2)/(2c), ks = rho_s (3 vs^2 - vp^2)/(2c).
// vp, vs > 0 (m/s) with 1 < vp/vs <= sqrt(3) (a DEM packing cannot exceed sqrt(3): ks >= 0),
// rho_s > 0 (kg/m^3); coordination, porosity as in dem_inverse_from_E_nu (the velocities do
// not depend on porosity, but it is still checked for Packing::random).
ContactStiffness2 dem_inverse_from_velocities(Packing p, double vp, double vs, double rho_s,
                                              double coordination = 6, double porosity = 0);

// The velocity update of thesis §3.6: per control volume (a Pbrick, a reporting cell) every
// contact's stiffness from its current normal force by Hertz-Mindlin, (3.49)-(3.52)
// (rockphys/granular.h hertz_mindlin_contact); kn = ks = 0 for a contact in tension (F_n <= 0)
// or cracked (a broken bond); then (3.14) over the control volume's contacts gives C and, with
// the volume's bulk density, the velocities.
// The 2D model's forces are per metre of thickness, Hertz's are those on a sphere. A 2D contact
// is taken as a sphere contact across a slice of thickness t: F = F_2D t on the spheres, and
// the 2D stiffnesses are the sphere's over t. thickness = 0 (the default) uses t = R1 + R2, the
// pair's mean diameter: each disk stands for a sphere of its radius, which keeps the contact
// radius a small against R (a / R ~ 0.05 at 5 MPa for quartz; Hertz's half-space) and gives a
// pack's moduli of the 3D Hertz-Mindlin size. thickness = 1 m is the thesis's literal use of
// PFC2D's forces (N on disks 1 m thick): at millimetre grains a / R reaches ~0.5 and the moduli
// come out ~100 times softer. Either way kn, ks ~ F_n^(1/3): under a load that scales every
// contact force alike, C ~ sigma^(1/3) and V ~ sigma^(1/6) ((1.97)-(1.98)).
// Units: F_n N/m (per metre of thickness), radii and t m, kn, ks N/m per metre as particles.h.
// A contact of a control volume with its current state: unit branch (nx, nz), branch length d
// (m), normal force (N per metre, compression positive), the two radii (m), and whether it is
// cracked (its bond broke).
struct ForceContact {
  double nx, nz, d;
  double normal_force;
  double r1, r2;
  bool cracked = false;
};

struct DemVelocities {
  Voigt3 c{};             // (3.14), Pa
  double vp_x, vp_z, vs;  // sqrt(C11 / rho), sqrt(C22 / rho), sqrt(C66 / rho), m/s
  long active = 0;        // contacts in compression and not cracked
};

// Hertz-Mindlin stiffnesses per contact, (3.14) over the area (m^2, > 0), velocities for the
// bulk density rho (kg/m^3, > 0). Inputs as hertz_mindlin_contact and dem_stiffness.
// grain_shear_modulus > 0 (Pa), grain_poisson in (-1, 0.5), thickness >= 0 (m, see above).
DemVelocities dem_hertz_mindlin_velocities(const std::vector<ForceContact>& contacts, double area, double rho,
                                           double grain_shear_modulus, double grain_poisson, double thickness = 0);

}  // namespace fourd::rockphys
