#pragma once
// Laboratory tests on the particle engine's bonded rock (thesis §3.5; Potyondy & Cundall 2004,
// §3): a Brazilian test (3.48) and biaxial tests at confinements, on samples of the engine's
// hexagonal packing with its bonds, for `fourd calibrate`.
//
// The rock is the particle engine's (particles_engine.cpp): disks of one radius R in a
// hexagonal packing, contact springs of half the packing's kn, ks (3.15)-(3.17) with friction,
// and a parallel bond (radius R, area 2 R per metre) at every contact carrying the other half,
// installed stress-free; each bond's tensile and shear strength drawn uniformly in [low, high]
// from a 64-bit Mersenne twister seeded with `seed`, two draws per bond in the contact list's
// order. Statics by density scaling (dt = 1, (1.30)) and local damping 0.7 (1.26).
//
// Loading, quasi-static: the sample is strained in increments (the disks moved affinely with
// the loading, so each increment starts near its equilibrium), each relaxed until the
// unbalanced-force ratio is below `tolerance` or `max_cycles_per_step` cycles have run (the
// cycles after a peak, when bonds break in a cascade, run to that limit). A test stops once its
// stress has fallen below `stop_fraction` of its peak or `failure_fraction` of its bonds are
// broken (or after `max_steps` increments); its strength is the peak up to there.
// Units SI, per metre of thickness (forces N/m); stress compression positive.
#include <cstdint>
#include <string>
#include <vector>

namespace fourd::geomech::particles {

// The hexagonal packing's contact stiffnesses for a material's drained plane-strain E (Pa), nu
// (in (-1, 0.25]: ks >= 0), and the disks' density for its bulk density rho (kg/m^3):
// (3.15)-(3.17) lambda = sqrt3/4 (kn - ks), mu = sqrt3/4 (kn + ks); density rho / (1 - (3.19)).
struct HexagonalStiffness {
  double kn, ks, density;  // N/m, N/m, kg/m^3
};
HexagonalStiffness hexagonal_stiffness(double E, double nu, double rho);

struct BondedRock {
  double kn = 0, ks = 0;        // N/m, the packing's (contact and bond together)
  double friction = 0.5;        // contact friction coefficient mu_f (1.9)
  double density = 2650;        // kg/m^3 of the disks (does not change a static answer)
  double tensile[2] = {0, 0};   // the bonds' tensile strength range, Pa (low <= high)
  double shear[2] = {0, 0};     // their shear strength range, Pa
  unsigned seed = 1;
};

struct LabOptions {
  double radius = 1;            // m (the results, in stress, do not depend on it)
  long columns = 20, rows = 46; // biaxial cell: disks per row, rows (made even)
  long brazilian_diameter = 40; // Brazilian disk: its diameter in disk diameters
  double strain_step = 0;       // axial strain per increment; 0: the bonds' tensile strain / 25
  double tolerance = 1e-4;      // unbalanced-force ratio that ends an increment's relaxation
  long max_cycles_per_step = 3000;
  long max_steps = 600;
  double stop_fraction = 0.7;
  // The sample has failed once this fraction of its bonds is broken: its strength is the peak
  // up to then. (A hexagonal lattice split by its broken horizontal bonds still carries load on
  // its inclined bonded contacts and re-stiffens: a second "peak" beyond it would be the
  // lattice's, not the rock's.)
  double failure_fraction = 0.1;
};

// One test's curve: per increment the axial strain (compression positive) and the axial stress
// (Pa; a Brazilian test's is the platens' force over pi R_s, so its peak is T of (3.48)), its
// peak, the bonds broken by mode, and the cycles run.
struct LabCurve {
  std::string test;             // "brazilian" or "biaxial"
  double confinement = 0;       // Pa (biaxial)
  std::vector<double> strain, stress;
  std::vector<long> broken;     // bonds broken by the end of each increment
  double peak = 0, peak_strain = 0;
  long tensile_breaks = 0, shear_breaks = 0, bonds = 0, disks = 0;
  long cycles = 0;
  std::vector<double> crack_x, crack_z;  // the broken bonds' contact points at the end, m (the
  std::vector<int> crack_mode;           // sample's centre at x = centre_x, z = centre_z), mode 1 / 2
  double centre_x = 0, centre_z = 0;
  bool stopped_after_peak = false;  // false: max_steps ran out first
  bool failed = false;              // stopped by failure_fraction
};

// A biaxial test (thesis Fig 3.20) on a periodic cell of the packing (columns x rows, rows
// made even so the lattice repeats; no platens or free sides: their boundary layers would
// soften the sample as 1 / width and the platens' contacts would concentrate the load): the
// cell is bonded stress-free, confined isotropically to `confinement` (Pa, >= 0; 0: the
// unconfined test, the UCS), then strained axially (z) in increments while its lateral stress
// is held at the confinement by affine strain steps of the cell (the error over the lattice's
// C11 with half the gain, every 25 cycles). Stress: the cell average (3.10)-(3.11); strain:
// the axial strain since the axial loading began.
LabCurve biaxial_strength_test(const BondedRock& rock, double confinement, const LabOptions& o);

// A Brazilian test (thesis Figs 3.18-3.19): a disk-shaped sample (the packing's disks within
// R_s - R of its centre, R_s = brazilian_diameter R) between two frictionless platens that
// close on it; T = F_p / (pi R_s) (3.48), F_p the peak platen force (N/m).
LabCurve brazilian_test(const BondedRock& rock, const LabOptions& o);

// The Mohr-Coulomb line through biaxial peaks, sigma_1 = UCS + q sigma_3, by least squares
// (q = (1 + sin phi) / (1 - sin phi), UCS = 2 S cos phi / (1 - sin phi), (4.14)-(4.15)): its
// cohesion S (Pa), friction angle phi (rad), intercept UCS (Pa), slope q, and the largest
// residual (Pa). At least two distinct confinements; q >= 1 (else phi is reported 0).
struct MohrCoulombFit {
  double cohesion = 0, friction_angle = 0, ucs = 0, slope = 1, worst_residual = 0;
};
MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& sigma3, const std::vector<double>& sigma1);

// Loose packings (thesis §3.4.2): their static E and nu do not follow the dense packings'
// relations, so they come from numerical tests and the logarithmic fit (3.47),
// nu = A ln(ks / kn) + B (the thesis: A = -0.172, B = 0.091 for its PFC2D sample). A random
// packing by radius expansion (random_packing.h; the thesis's Table 3.6 Pbrick: packed with
// friction 0.1 to z = 3.4) is bonded at every contact (unbreakable contact bonds) and its
// relaxed static stiffness measured (cell_relaxed_stiffness: the disks free to move
// non-affinely, which a dense packing's relations ignore) at kn fixed and each ks / kn; its
// plane-stress E and nu (2D uniaxial stress, the mean of the x and z directions:
// nu = C12 / C11, E = C22 - C12^2 / C11, and x for z). At a fixed ks / kn, E is proportional
// to kn (every force is). The target nu between two tested ratios' gives ks / kn (nu and E
// linear in ln(ks / kn) between them: the fit's residual over the whole range is larger), E
// there kn; the result is measured again. A nu beyond the tested ones clamps ks / kn.
struct LoosePackingOptions {
  long disks = 120;             // in the periodic cell
  double radius_ratio = 1.5;    // largest / smallest radius, uniform
  double packing_friction = 0.1;
  std::uint64_t seed = 1;
  std::vector<double> ratios{0.05, 0.1, 0.2, 0.4, 0.7, 1.0, 1.5, 2.0};  // ks / kn tested
  double tolerance = 1e-7;      // the relaxations' unbalanced-force ratio
};
struct LooseElasticPoint {
  double ks_kn, E, nu;          // -, Pa, -
};
struct LoosePackingCalibration {
  double porosity = 0, coordination = 0;
  long disks = 0, rattlers = 0;
  double kn_trial = 0;                  // N/m, of the tests at each ratio
  std::vector<LooseElasticPoint> points;
  double A = 0, B = 0, worst = 0;       // (3.47) and its largest residual
  double ks_kn = 0, kn = 0, ks = 0;     // for the target (ks / kn clamped to the tested range)
  bool clamped = false;                 // the target nu lies beyond the tested ratios' nu
  double E = 0, nu = 0;                 // measured with kn, ks
};
// E (Pa, > 0) and nu (plane stress, the thesis's -eps_x / eps_y) the targets.
LoosePackingCalibration calibrate_loose_packing(double E, double nu, const LoosePackingOptions& o);

}  // namespace fourd::geomech::particles
