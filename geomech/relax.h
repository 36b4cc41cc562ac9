#pragma once
// The explicit modified-DEM cycle (thesis §4.2.1, Fig 4.3, with the particle-DEM cycle of
// §1.2.2): per cycle, (1) every cluster computes its three contact forces from the relative
// normal displacements of its elements, F = K U + F0 (4.2)-(4.3), and the resulting forces on
// its three corners, which it owns (Fig 4.4: each cluster has its own sub-edges); (2) every
// element (mesh node) sums the forces of the clusters around it, adds the external force, and
// moves by the central-difference scheme (1.16), (1.19), (1.21), with damping. F0 = A M^-T s0
// carries the problem's prestress (installed initial stress, pore-pressure term).
//
// Statics only: density scaling (1.30) replaces the physical masses by m_i = k_i / 3 for a time
// step of 1, where k_i is the Gershgorin bound sum_j |K_ij| of the node's stiffness row (the
// larger of its two dofs). Then every eigenfrequency of M^-1 K is below sqrt(3) and the
// central-difference step (stable for omega dt < 2) is stable with a margin; the time step is
// thus computed from stiffness and mass, not guessed. The physical critical step
// 2 / sqrt(max_i k_i / m_i) for the real lumped masses is reported too.
//
// Damping (how the cycle reaches the static answer):
//  - cundall: local non-viscous damping (1.26)-(1.27), F_d = -alpha |F| sign(v) per dof,
//    alpha = 0.7 by default (the thesis's value, §1.2.3);
//  - adaptive: viscous damping c = 2 omega_1 at the current estimate of the lowest
//    frequency, from the Rayleigh quotient of the displacement since the start
//    (Underwood 1983, "Dynamic relaxation", Computational Methods for Transient Analysis);
//  - fire: the FIRE inertial relaxation (Bitzek et al. 2006, PRL 97, 170201; the
//    semi-implicit "FIRE 2.0" variant of Guenole et al. 2020, Comput. Mater. Sci. 175),
//    in mass-weighted coordinates so that the heterogeneous scaled masses mix consistently.
// Convergence: the unbalanced-force ratio r = ||f_unbalanced(u)||_2 / ||f_unbalanced(0)||_2
// over the free dofs (the residual relative to the load that started the relaxation) falls
// below `tolerance`. A relaxation that reaches max_cycles first throws NumericalError with its
// residual history (unless throw_on_failure is false, for benchmarks).
//
// Threads: OpenMP. The cluster loop writes only its own six corner forces, and the node loop
// reads the corner forces of its clusters through a node -> (cluster, corner) list: no
// atomics, no races, and the same result for any thread count (sums in a fixed order).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "geomech/elastic_problem.h"

namespace fourd::geomech {

enum class Damping { cundall, adaptive, fire };
Damping parse_damping(const std::string& name);  // "cundall" | "adaptive" | "fire"
const char* damping_name(Damping d);

struct RelaxOptions {
  Damping damping = Damping::cundall;
  double alpha = 0.7;        // Cundall local damping factor, [0, 1)
  double tolerance = 1e-7;   // unbalanced-force ratio at convergence
  long max_cycles = 2'000'000;
  int history_every = 100;   // cycles between residual-history entries
  bool throw_on_failure = true;
  // FIRE parameters, dt in units of the scaled step (stability limit 2 / sqrt(3) = 1.15).
  // alpha_start 0.1 and a delay of 5 steps are Bitzek et al. 2006's values; FIRE 2.0's 0.25
  // and 20 (Guenole et al. 2020, Table 1) took 16 to 50 times more cycles on the Table 2.1
  // depletion (1e3 to 1e5 clusters; fourd_bench mdem, docs/geomech.md).
  double fire_alpha_start = 0.1, fire_dt_max = 1.0;
  int fire_n_delay = 5;
  // Optional observer, called every history_every cycles and at the end with the cycle, the
  // unbalanced-force ratio, the wall seconds since relax() began and the displacement (for
  // benchmarks of run time against error; its own time counts in those seconds).
  std::function<void(long cycle, double ratio, double seconds, const std::vector<double>& u)> monitor;
};

struct RelaxResult {
  std::vector<double> u;        // per dof, m
  long cycles = 0;
  double ratio = 0;             // final unbalanced-force ratio
  bool converged = false;
  double physical_dt = 0;       // s, critical step for the real masses (information)
  double seconds = 0;
  std::vector<std::pair<long, double>> history;  // (cycle, ratio)
  // At the constrained dofs, the sum of the internal (cluster) forces and external loads at the
  // final u, N/m: minus the reaction the support gives (0 at free dofs).
  std::vector<double> constrained_force;
};

// Failed clusters (thesis §4.2.3, Fig 4.3): a cluster that reached its failure criterion
// behaves as regular DEM. Each of its three contacts m (the mesh edge a -> b, unit vector n,
// shear direction t = (-n_z, n_x)) carries an effective normal force and a shear force:
//   U_n = n . (u_b - u_a),  U_s = t . (u_b - u_a)           (relative displacements)
//   F_n = fn_ref + kn (U_n - un_ref),  F_n <= 0                (tension positive; a contact in
//        tension has separated: F_n = 0, the gap open; it closes again in compression)
//   F_s = fs + ks (U_s - us),  |F_s| <= mu |F_n|               (incremental; Coulomb slip (1.9)-(1.10))
// (fs, us committed once per cycle). At failure fn_ref is the contact's effective force and
// un_ref, us its relative displacements then, fs = 0: the stress of a cluster in compression is
// continuous, only its stiffness changes (kn, ks) and shear force builds from there (the
// thesis's "a value for k_s will be introduced just after the cluster has failed"); a contact
// in tension opens at once (tensile failure releases the tension). The normal forces are not
// capped in compression, so a cluster failed in shear keeps a stress beyond Mohr-Coulomb and
// sheds only what its softer, frictional response lets go (the thesis's scheme; docs/geomech.md). In the step problem (which
// carries only changes since the initial state, elastic_problem.h) the contact pushes on its
// nodes with F_n - f_eff0 + f_pp along n and F_s along t, f_eff0 its initial effective force
// (the part the omitted gravity balanced) and f_pp the problem's pore-pressure prestress term.
// Per contact arrays index 3 e + m; per cluster arrays index e.
struct FailedContacts {
  std::vector<std::uint8_t> failed;       // per cluster
  std::vector<double> mu;                 // per cluster, tan(friction angle)
  std::vector<double> kn, ks;             // per contact, N/m
  std::vector<double> fn_ref, un_ref;     // per contact, N/m and m
  std::vector<double> fs, us;             // per contact: committed shear force and U_s
  std::vector<double> f_eff0;             // per contact, N/m (tension positive)
  // After relax: per contact 0 closed and sticking, 1 open (separated), 2 sliding; and the
  // effective normal and shear forces.
  std::vector<std::uint8_t> state;
  std::vector<double> fn, fs_now;
  // The problem's joints (split fault nodes, elastic_problem.h Joint), per joint j; empty: the
  // joints stay elastic (with the problem's joint_prestress, which the law below ignores: its
  // fn0, fs0 carry the initial forces). A joint with sliding[j] = 0 is elastic (a locked fault, tied by its
  // stiffness); with 1 it follows, on its effective forces (tension positive, N/m) (2: the same
  // without cap or opening, relax_stuck_first's first pass):
  //   F_n = fn0 + kn (n . w) + fp,   F_n <= 0 (else the fault has opened: F_n = F_s = 0),
  //   F_s = fs + ks (t . w - ws),    |F_s| <= mu |F_n|        (Coulomb slip, (1.9)-(1.10))
  // with fn0, fs0 its initial effective forces (the initial effective traction on the fault
  // times the joint's length), fp = alpha dp_f L the pore-pressure change's term (the fault's
  // pressure change dp_f: the mean of its walls'), fs, ws committed once per cycle. The nodes
  // take the change since the initial state, F_n - fn0 - fp along n and F_s - fs0 along t (a
  // total-force change, as the clusters' corner forces are). Slip, the tangential relative
  // displacement less its elastic part: t . w - (F_s - fs0) / ks.
  struct JointState {
    std::vector<std::uint8_t> sliding, state;  // state after relax: 0 sticking, 1 open, 2 sliding
    std::vector<double> mu, fn0, fs0, fp, fs, ws, fn_now, fs_now;
    void resize(std::size_t n_joints);
  } joints;
  void resize(std::size_t n_clusters);
  std::size_t n_failed() const;
};

class ExplicitSolver {
 public:
  // Builds the clusters (micro-stiffness per triangle from p.C), the node lists, the scaled
  // masses, and the real masses from rho (kg/m^3 per triangle; empty: physical_dt is 0).
  // Throws as validate(p) and make_cluster.
  ExplicitSolver(const ElasticProblem& p, const std::vector<double>& rho = {});

  // Relaxes the loads of q (same mesh, C, constraints and joints: only their count is checked,
  // the joints' geometry and stiffness are the constructor's; q.joint_prestress is q's) from
  // u_start (empty: zero; its constrained dofs are replaced by q.prescribed).
  RelaxResult relax(const ElasticProblem& q, const RelaxOptions& opt,
                    const std::vector<double>& u_start = {}, FailedContacts* failed = nullptr) const;

  // Per cluster the intact law's elastic contact forces K U at u (3 per cluster, tension
  // positive, N/m): the effective forces are f_eff0 + K U (the pore-pressure term is separate).
  std::vector<double> elastic_contact_forces(const std::vector<double>& u) const;
  // U_n and U_s of every contact at u (3 per cluster each), m.
  void contact_displacements(const std::vector<double>& u, std::vector<double>& un, std::vector<double>& us) const;
  const std::vector<Cluster>& clusters() const { return clusters_; }
  // The mesh nodes of cluster e (its corners, counter-clockwise).
  std::array<int, 3> nodes_of(std::size_t e) const { return {node_[3 * e], node_[3 * e + 1], node_[3 * e + 2]}; }
  // The prestress term's contact forces A M^-T s0 of q (3 per cluster), N/m.
  std::vector<double> prestress_forces(const ElasticProblem& q) const;

  std::size_t n_clusters() const { return node_.size() / 3; }
  const TriMesh& mesh() const { return *mesh_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<double>& scaled_mass() const { return mass_; }

 private:
  const TriMesh* mesh_;
  std::vector<std::uint8_t> constrained_;
  // Structure of arrays, per cluster e: corner nodes node_[3e..3e+2]; contact unit vectors
  // normal_[6e..6e+5] (l_m1, l_m2 for m = 0, 1, 2); symmetric K in k_[6e..6e+5]
  // (K00, K11, K22, K01, K02, K12); the corner-force pair of each element's ux/uz.
  std::vector<int> node_;
  std::vector<double> normal_, k_;
  std::vector<Cluster> clusters_;            // full clusters, for the prestress forces
  std::vector<int> node_start_, node_slots_;  // CSR: node i -> slots (6 e + 2 corner)
  std::vector<double> mass_;                 // per dof, scaled (dt = 1)
  std::vector<Joint> joints_;                // the problem's (split fault nodes)
  double physical_dt_ = 0;
};

// Relaxes q with fc's sliding joints first stuck, then sliding from that equilibrium. Frictional
// slip is path dependent, and a relaxation's pseudo-dynamics are not a physical path: relaxed
// with the law on from the start, joints open transiently, lose their shear memory and stop
// with a zig-zag of shear forces and spurious slip (tests/geomech/test_fault_joints.cpp measures
// it against the crack solution). The stuck pass holds the sliding joints elastic from their
// committed state, no cap and no opening (sliding[j] = 2 while it runs; a joint already open
// stays open while in tension); the second pass applies the law. (Lowering the cap in 10 stages
// instead of at once changed that test's slip errors by under 0.5 points and the §5.4 case's
// largest slips by 1-13 %, no closer to convergence: not kept.) Returns the second relaxation with the cycles and seconds
// of both.
RelaxResult relax_stuck_first(const ExplicitSolver& solver, const ElasticProblem& q, const RelaxOptions& opt,
                              const std::vector<double>& u_start, FailedContacts& fc);

}  // namespace fourd::geomech
