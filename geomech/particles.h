#pragma once
// Bonded-particle DEM of disks (thesis ch. 1, §1.2; the PFC2D contact and parallel-bond models,
// Itasca PFC2D manual; Potyondy & Cundall 2004, Int. J. Rock Mech. Min. Sci. 41, 1329-1364).
//
// Units: SI, 2D with unit thickness (1 m out of plane): masses kg/m, forces N/m (per metre of
// thickness, as PFC2D's), moments N m/m, energies J/m. Contact stiffnesses kn, ks are force
// per metre of thickness per metre of overlap, written N/m as the thesis and PFC2D do (Table
// 2.1: kn = 24 GN/m); parallel-bond stiffnesses Pa/m; parallel-bond strengths Pa. Axes x right, z down;
// rotations are about the out-of-plane axis with w x r = w (-r_z, r_x) (a positive w turns x
// towards z), so that a point at r from a centre moves at v + w (-r_z, r_x).
//
// The cycle (Fig 1.2), per time step dt:
//  1. every contact (a pair of disks within a skin of each other, or bonded) computes its forces
//     from the two disks' positions and half-step velocities:
//     - normal: overlap u_n = R_i + R_j - d (1.1), F_n = kn u_n (1.2) (compression positive;
//       the thesis writes F_n = -kn u_n with its gap sign); an unbonded contact carries no
//       tension (F_n = F_s = 0 once u_n <= 0);
//     - shear: the relative tangential velocity at the contact point (1.4)/(1.7),
//       v_s = (v_j - v_i) . t - w_i R_i' - w_j R_j', t = (-n_z, n_x), n = (x_j - x_i)/d,
//       R' the distance from a centre to the contact point (the middle of the overlap);
//       F_s += -ks v_s dt (1.3), (1.8); slip |F_s| <= mu F_n (1.9), capped to mu F_n sign(F_s)
//       (1.10);
//     - contact bond (§1.2.5): tension allowed and no slip while bonded; it breaks in tension
//       when -F_n >= the normal strength, in shear when |F_s| >= the shear strength (both N/m);
//     - parallel bond (Potyondy & Cundall 2004, §2.2 in 2D): a beam of radius
//       Rb = lambda min(R_i, R_j), area A = 2 Rb, inertia I = 2 Rb^3 / 3 (per metre), stiffness
//       kn_b, ks_b (Pa/m), in parallel with the contact; incremental forces
//       dFn_b = -kn_b A v_n dt, dFs_b = -ks_b A v_s dt, dM_b = -kn_b I (w_j - w_i) dt;
//       it breaks when the largest tensile stress -Fn_b/A + |M_b| Rb / I reaches sigma_c
//       (mode 1) or the shear stress |Fs_b| / A reaches tau_c (mode 2);
//     - viscous contact damping (1.22)-(1.24): F_n -= c_n v_n, F_s -= c_s v_s with
//       c = 2 beta sqrt(m_eff k), m_eff = m_i m_j / (m_i + m_j), beta the critical ratio;
//     the force on j is F = F_n n + F_s t (1.11), on i -F (1.12)-(1.13), with the moments
//     -R' F_s on both (1.14)-(1.15), plus the parallel bond's.
//  2. every disk sums its contacts' forces and moments (no atomics: each contact writes its own
//     result and a disk reads those of its contacts through a per-disk list, in a fixed order,
//     so every thread count gives the same bits), adds gravity, wall forces and its external
//     force, damps, and moves by central differences (1.16)-(1.21):
//     - local damping (1.26)-(1.27), F_d = -alpha |F| sign(v) per degree of freedom (rotation
//       too, as the thesis says);
//     - global viscous damping (1.25), F_d = -c v per unit mass: a = F/m - c v.
// Critical time step ((1.28)-(1.29), computed): the central-difference scheme is stable while
// dt < 2 / sqrt(lambda_max(M^-1 K)); the Gershgorin bound of each degree of freedom's row of
// M^-1/2 K M^-1/2 (translations and rotations, all the springs of the contacts within the skin,
// bonds and walls included) gives critical_timestep() = 2 / sqrt(max row sum) <= the true
// limit, equal to it for a disk on one spring. Density scaling (1.30) for statics: scale_masses(dt) sets every mass
// and inertia to dt^2 times its row's stiffness sum (m = k for dt = 1, (1.30)), so that each
// row of M^-1 K sums to 1/dt^2: omega_max dt <= 1, stable with a factor 2 of margin. Scaled masses change
// the dynamics, not the static answer; gravity and external forces keep the physical masses.
// Energy bookkeeping (track_energy): strain energy in the springs and bonds, kinetic energy at
// whole steps (the average of the half-step velocities), friction slip, damping (local,
// viscous), bond breakage (the bond's strain energy when it breaks) and the work of gravity,
// walls and external forces (powers at whole steps, integrated by the trapezoidal rule); their
// balance holds to the scheme's O(dt^2), except the contact dampers' (1.22)-(1.23) dissipation,
// which uses the half-step velocity the force is made from (O(dt)).
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fourd::geomech::particles {

// A disk material (a "ball" property in PFC terms). A contact's stiffness is the harmonic mean
// of its two disks' (two half-springs in series, each 2k: equal disks get the disk's value);
// its friction is the smaller of the two.
struct DiskMaterial {
  double kn = 0, ks = 0;  // N/m, kn > 0, ks >= 0
  double friction = 0.5;  // mu_f >= 0 (1.9)
  double density = 0;     // kg/m^3 of the disk (mass pi R^2 density per metre), > 0
};

enum class BondKind : std::uint8_t { none = 0, contact = 1, parallel = 2 };

// A bond between two disks (§1.2.5). It breaks when a force or stress reaches its strength
// (a strength of 0 breaks it in the first cycle). Contact bond: normal_strength, shear_strength
// (N/m) as force limits. Parallel bond: radius_factor lambda (> 0), kn, ks (Pa/m), tensile and shear
// strength (Pa).
struct BondType {
  BondKind kind = BondKind::none;
  double normal_strength = 0, shear_strength = 0;      // contact bond, N/m
  double radius_factor = 1, kn = 0, ks = 0;            // parallel bond, -, Pa/m, Pa/m
  double tensile_strength = 0, shear_strength_pb = 0;  // parallel bond, Pa
};

// An axis-aligned wall: the line x = position (normal x) or z = position (normal z); disks lie
// on its side `side` (+1: at larger coordinate). A disk touching it gets kn (R - distance) along
// its normal, frictionless. It moves at `velocity` (m/s), or, with a servo target, at
// velocity = -side G (sigma - target) toward the target stress (Pa, compression positive), the
// stress being the wall's force over `length` (m), with PFC's gain G = a L / (kn N_c dt)
// (servo_alpha a in (0, 1], N_c its contacts): a step changes the stress by at most a of the
// error.
struct Wall {
  enum class Axis : std::uint8_t { x, z } axis = Axis::z;
  double position = 0;
  int side = 1;
  double kn = 0;
  double velocity = 0;
  std::optional<double> servo_target;
  double servo_alpha = 0.5, length = 1;
  // Output of the last cycle: the force the disks put on the wall along its normal (N/m,
  // positive pushing it away from the disks), and its contacts.
  double force = 0;
  long n_contacts = 0;
};

// Degrees of freedom held fixed (velocity kept as set): bit flags.
enum : std::uint8_t { fix_x = 1, fix_z = 2, fix_rotation = 4 };

struct Energy {
  double strain = 0;              // contacts', bonds' and walls' springs, J/m
  double kinetic = 0;             // at the last whole step, J/m
  double friction = 0;            // dissipated by slip (accumulated)
  double local_damping = 0;       // dissipated by (1.26) (accumulated)
  double viscous_damping = 0;     // by (1.22)-(1.25) (accumulated)
  double breakage = 0;            // released by bonds that broke (accumulated)
  double external_work = 0;       // done by gravity, walls and external forces (accumulated)
  // strain + kinetic + dissipated + released - external work: constant to O(dt^2).
  double balance() const {
    return strain + kinetic + friction + local_damping + viscous_damping + breakage - external_work;
  }
};

// A bond that broke: where (the contact point), its normal angle (rad from x), the mode
// (1 tensile, 2 shear), the cycle, and the bond's width (m: 2 Rb, or the smaller diameter for
// a contact bond). The /step_<k>/cracks layout.
struct BrokenBond {
  double x, z, angle;
  int mode;
  long cycle;
  double length;
  std::uint32_t i, j;
};

// A periodic cell (PFC2D's "Pbrick" replicated, thesis §3.4.1): along x the model repeats
// with period `width` (m, 0: not periodic), along z with period `height`. A pair interacts
// through its nearest image (minimum image): the branch vector x_j - x_i is shifted by a whole
// number of periods, fixed at each list rebuild. Positions are never wrapped (a disk that
// leaves the cell keeps its coordinates; its images interact), so displacements stay
// continuous. A period must exceed twice the largest reach, 2 (2 R_max + skin), so that a pair
// has one nearest image; a sheared cell's width twice that times (1 + |shear| / height) (its
// cell lists are binned in the sheared coordinate). The origins x0, z0 (m) only place the cell grid. A sheared cell
// (Lees-Edwards: the cell vectors (width, 0) and (shear, height)) imposes a simple shear
// gamma = shear / height on a cell periodic in both directions: the image one period down sits
// `shear` m to the right.
struct Periodic {
  double x0 = 0, width = 0;
  double z0 = 0, height = 0;
  double shear = 0;  // m; needs width > 0 and height > 0, |shear| <= width / 2
};

struct Options {
  double dt = 0;                    // time step, s (> 0; see critical_timestep())
  double skin = 0;                  // neighbour-list skin, m (>= 0; 0: 0.1 of the smallest radius)
  double local_damping = 0;         // alpha in [0, 1) (1.26); 0.7 is the thesis's value
  double viscous_damping = 0;       // global c (1/s) of (1.25), >= 0
  double contact_damping = 0;       // critical ratio beta of (1.22)-(1.23), in [0, 1]
  double gravity_x = 0, gravity_z = 0;  // m/s^2 (z down: gravity_z = 9.81)
  bool track_energy = false;
};

// The model: disks as structure-of-arrays (positions float64), their contacts, walls, and the
// cycle. Not copyable cheaply (large); movable.
class Model {
 public:
  // Disks: add them, then call finish_setup() before cycling (it builds the contact list).
  // Returns the disk's index. radius > 0 (m), material an index into materials().
  std::uint32_t add_disk(double x, double z, double radius, std::uint16_t material);
  std::uint16_t add_material(const DiskMaterial& m);
  std::uint16_t add_bond_type(const BondType& b);
  std::size_t add_wall(const Wall& w);
  void set_options(const Options& o);
  const Options& options() const { return opt_; }
  // Periodic boundaries (see Periodic). May be changed after setup, e.g. to strain the cell
  // affinely (the caller maps the positions too): the contact list is rebuilt with its history.
  // Throws InputError for a negative period, or one too short for the disks (at the rebuild).
  void set_periodic(const Periodic& p);
  const Periodic& periodic() const { return periodic_; }
  // An affine strain step (extension positive): x += exx (x - x0) + gamma (z - z0),
  // z += ezz (z - z0), about the cell's origin (Periodic::x0, z0), the periodic cell with it. The
  // incremental springs (contact shear, parallel-bond forces) take the increment the step's
  // relative displacement gives them, as a move by velocities would; the contact normal force
  // follows from the new overlap. Walls stay. Small steps (|e| < 0.01); a shear needs both periods
  // or neither. The work of the step is not added to the energy bookkeeping.
  void strain_affinely(double exx, double ezz, double gamma);
  // A model of n_x by n_z copies of this periodic cell (periodic in x and z, set up; a sheared
  // cell's copies below carry its shear):
  // periodic with n_x width by n_z height, disks numbered copy by copy (copy (bx, bz) holds
  // disks (bz n_x + bx) N + p), the state (positions shifted by whole periods, velocities,
  // rotations) and every pair's history (shear spring, bond and its forces) copied, so that a
  // settled cell gives a settled replica: a prestressed packing stays at rest (thesis §3.4.1's
  // replicated Pbricks). Masses (scaled or physical), external forces, options, materials and
  // bond types as this model's; the last cycle's results (pair_force) are zero until it cycles.
  // Throws InputError if a bond of the cell is stretched beyond the skin (the replica would
  // lose it).
  Model replicate(long n_x, long n_z) const;

  // Builds the cell lists and the contact list; checks materials and options (InputError).
  void finish_setup();

  // Bonds every contact pair (i, j) that touches (overlap >= -tolerance, m) and for which
  // accept(i, j) is true (null: all), with bond type `type`. Forces of a new parallel bond
  // start at zero (installed in the current state, thesis §1.2.5). Returns the number bonded.
  template <class Accept>
  long install_bonds(std::uint16_t type, double tolerance, Accept accept);
  long install_bonds(std::uint16_t type, double tolerance = 1e-9);
  // Removes the intact bonds of the pairs (i, j) for which accept(i, j) is true, without
  // counting them as broken (e.g. a locked fault that starts to slide): the contact springs
  // stay, as unbonded contacts (no tension, friction slip). Returns the number removed. The
  // bonds' strain energy leaves the energy bookkeeping uncounted (call it between tracked runs).
  template <class Accept>
  long remove_bonds(Accept accept);
  // Sets pair k's bond strengths, replacing its type's (e.g. a draw per bond between a range's
  // low and high, Potyondy & Cundall 2004 §2.3): a contact bond's normal and shear strength
  // (N/m), a parallel bond's tensile and shear strength (Pa); >= 0. Throws InputError for a
  // pair without an intact bond or a negative strength.
  void set_bond_strengths(std::size_t k, double normal, double shear);
  // Pair k's bond strengths (as set_bond_strengths; 0 for a pair without an intact bond).
  std::array<double, 2> bond_strengths(std::size_t k) const {
    return pbond_[k] != 0 ? std::array<double, 2>{pstn_[k], psts_[k]} : std::array<double, 2>{0.0, 0.0};
  }

  // Advances n cycles. Throws NumericalError (cycle, disk, position, the largest stable dt)
  // when a disk's velocity becomes non-finite.
  void cycle(long n);

  // The critical time step of the current contact list (see the header comment), s: the
  // undamped limit (damping from the half-step velocity lowers it: omega dt < 2 (sqrt(1 +
  // beta^2) - beta) for contact dampers of critical ratio beta).
  double critical_timestep() const;
  // Density scaling (1.30) for statics: masses and inertias so that dt is stable with a factor
  // 2 of margin in frequency (undamped: contact dampers above a critical ratio of 0.75 need
  // omega dt < 2 (sqrt(1 + beta^2) - beta) < 1); gravity keeps the physical masses. Sets
  // options().dt = dt; the masses are scaled again at every rebuild of the contact list, as the
  // contacts change.
  void scale_masses(double dt);
  // Physical masses (density pi R^2, inertia m R^2 / 2 (1.18)) again.
  void physical_masses();
  // Multiplies every radius by factor (> 0; radius expansion, e.g. to pack a periodic cell),
  // with the physical masses and inertias that follow, and rebuilds the contact list.
  void scale_radii(double factor);

  std::size_t n_disks() const { return x_.size(); }
  std::size_t n_pairs() const { return pi_.size(); }
  long n_contacts() const;           // pairs in contact (overlap > 0) or bonded
  long n_bonds() const;              // intact bonds
  long cycles_done() const { return cycle_; }
  double time() const { return time_; }
  const Energy& energy() const { return energy_; }
  // Strain energy of the current state (also energy().strain after a tracked cycle), J/m.
  double strain_energy() const;
  const std::vector<BrokenBond>& broken_bonds() const { return broken_; }

  // Disk state (SoA), read and written by callers between cycles (e.g. to prescribe a
  // velocity with fix flags, or an external force).
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& z() const { return z_; }
  const std::vector<double>& vx() const { return vx_; }
  const std::vector<double>& vz() const { return vz_; }
  const std::vector<double>& w() const { return w_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const std::vector<std::uint8_t>& fixity() const { return fix_; }
  std::vector<double>& x() { return x_; }
  std::vector<double>& z() { return z_; }
  std::vector<double>& vx() { return vx_; }
  std::vector<double>& vz() { return vz_; }
  std::vector<double>& w() { return w_; }
  std::vector<double>& fx_external() { return fx_ext_; }
  std::vector<double>& fz_external() { return fz_ext_; }
  std::vector<std::uint8_t>& fixity() { return fix_; }
  const std::vector<double>& radius() const { return r_; }
  const std::vector<double>& mass() const { return m_; }
  const std::vector<double>& physical_mass() const { return m_phys_; }
  const std::vector<double>& rotation() const { return theta_; }  // accumulated, rad
  const std::vector<std::uint16_t>& material_of() const { return mat_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<DiskMaterial>& materials() const { return materials_; }
  // Unbalanced-force ratio of the last cycle: the sum over free degrees of freedom of |net
  // force| (contacts, walls, gravity, loads) over the sum of the contacts' and walls' force
  // magnitudes (|F_n| + |F_s| per contact): PFC's mean unbalanced over mean contact force,
  // up to the ratio of counts; 0 at equilibrium.
  double unbalanced_ratio() const { return unbalanced_; }
  // Sum of the contact forces on each disk at the last cycle (unbalanced force without
  // external loads and damping), N/m.
  const std::vector<double>& contact_fx() const { return fcx_; }
  const std::vector<double>& contact_fz() const { return fcz_; }

  // The contacts (pairs within the skin, or bonded), sorted by (i, j), i < j.
  struct PairView {
    std::uint32_t i, j;
    double nx, nz, d;   // unit normal from i to j (to j's nearest image when periodic), centre distance (m)
    double fn, fs;      // normal (compression +) and shear force of the contact spring, N/m
    double fn_bond, fs_bond, m_bond;  // parallel bond's, N/m and N m/m
    BondKind bond;      // intact bond kind (none once broken)
    bool touching;      // overlap > 0 or bonded
  };
  PairView pair(std::size_t k) const;
  // Total force of pair k on disk j (on i it is the negative), N/m: springs, bond and damping.
  std::array<double, 2> pair_force(std::size_t k) const { return {pfx_[k], pfz_[k]}; }
  // Replaces material m (e.g. a fault's friction lowered to trigger slip, thesis §2.6) and
  // refreshes the contacts' stiffness and friction. Bonds and forces are kept; the masses are
  // not recomputed from a new density.
  void set_material(std::uint16_t m, const DiskMaterial& material);

 private:
  template <bool Energy, bool IsPeriodic>
  void cycle_impl(long n);
  // Branch vector from i to j's interacting image for pair k, m.
  double branch_x(std::size_t k) const { return x_[pj_[k]] - x_[pi_[k]] + (pox_.empty() ? 0.0 : pox_[k]); }
  double branch_z(std::size_t k) const { return z_[pj_[k]] - z_[pi_[k]] + (poz_.empty() ? 0.0 : poz_[k]); }
  bool is_periodic() const { return periodic_.width > 0 || periodic_.height > 0; }
  void rebuild();
  void build_gather();
  void check_setup() const;
  void refresh_pair_parameters();
  // Gershgorin row sums of K (or of M^-1/2 K M^-1/2) per disk for x, z and rotation over the
  // free degrees of freedom; 0 for a held one (particles.cpp).
  void gershgorin_rows(bool mass_scaled, std::vector<double>& rx, std::vector<double>& rz,
                       std::vector<double>& rr) const;

  Options opt_;
  Periodic periodic_;
  std::vector<DiskMaterial> materials_;
  std::vector<BondType> bond_types_;
  std::vector<Wall> walls_;

  // disks
  std::vector<double> x_, z_, r_, vx_, vz_, w_, theta_, m_, inertia_, m_phys_;
  std::vector<double> fx_ext_, fz_ext_, fcx_, fcz_;
  std::vector<std::uint8_t> fix_;
  std::vector<std::uint16_t> mat_;
  std::vector<double> x_built_, z_built_;  // positions at the last list build

  // pairs (SoA, sorted by (i, j))
  std::vector<std::uint32_t> pi_, pj_;
  std::vector<double> pkn_, pks_, pmu_, pcn_, pcs_;  // stiffness, friction, damping coefficients
  std::vector<double> pfs_;                          // contact spring shear force
  std::vector<std::uint8_t> pbond_;                  // BondKind of the intact bond
  std::vector<std::uint16_t> ptype_;                 // its bond type
  // the intact bond's strengths: contact bond N/m (normal, shear), parallel bond Pa (tensile,
  // shear); the type's at installation, or set_bond_strengths()'s
  std::vector<double> pstn_, psts_;
  std::vector<double> pbn_, pbs_, pbm_;              // parallel bond force, shear, moment
  std::vector<double> pfx_, pfz_, pmi_, pmj_;        // results: force on j, moments on i and j
  std::vector<double> pox_, poz_;                    // periodic image shifts of x_j - x_i (empty if not periodic)
  // per disk: its pairs, as 2 * pair + (1 if the disk is the pair's j)
  std::vector<std::uint32_t> gather_start_, gather_;
  double cell_ = 0;
  bool built_ = false;

  long cycle_ = 0;
  double time_ = 0;
  double unbalanced_ = 0;
  double scaled_dt_ = 0;  // > 0: masses scaled for this step (rescaled at every list rebuild)
  static constexpr std::size_t kBlock = 512;  // pairs or disks per block of the ordered sums
  std::vector<double> pair_blocks_, disk_blocks_;
  Energy energy_;
  std::array<double, 3> power_{};  // local damping, viscous damping, loads at the last cycle, W/m
  bool power_started_ = false;
  std::vector<BrokenBond> broken_;
};

template <class Accept>
long Model::install_bonds(std::uint16_t type, double tolerance, Accept accept) {
  long n = 0;
  for (std::size_t k = 0; k < pi_.size(); ++k) {
    const std::uint32_t i = pi_[k], j = pj_[k];
    if (pbond_[k] != 0) continue;
    const double dx = branch_x(k), dz = branch_z(k);
    const double gap = std::sqrt(dx * dx + dz * dz) - r_[i] - r_[j];
    if (gap > tolerance || !accept(i, j)) continue;
    pbond_[k] = static_cast<std::uint8_t>(bond_types_.at(type).kind);
    ptype_[k] = type;
    const BondType& bt = bond_types_[type];
    pstn_[k] = bt.kind == BondKind::contact ? bt.normal_strength : bt.tensile_strength;
    psts_[k] = bt.kind == BondKind::contact ? bt.shear_strength : bt.shear_strength_pb;
    pbn_[k] = pbs_[k] = pbm_[k] = 0;
    ++n;
  }
  return n;
}

template <class Accept>
long Model::remove_bonds(Accept accept) {
  long n = 0;
  for (std::size_t k = 0; k < pi_.size(); ++k) {
    if (pbond_[k] == 0 || !accept(pi_[k], pj_[k])) continue;
    pbond_[k] = 0;
    pbn_[k] = pbs_[k] = pbm_[k] = 0;
    pstn_[k] = psts_[k] = 0;
    ++n;
  }
  return n;
}

}  // namespace fourd::geomech::particles
