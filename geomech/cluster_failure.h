#pragma once
// Progressive failure of the modified DEM's clusters (thesis §4.2.2-4.2.3, Figs 4.3 and 4.5):
// after a schedule step's load is relaxed, every intact cluster with a strength is checked
// against Mohr-Coulomb with the tension cut-off (failure.h) on its effective stress; those past
// it fail in rounds, and the model is relaxed again after each round (the stress a failed
// cluster sheds moves to its neighbours, which may fail in turn), until no intact cluster is
// past its criterion.
//
// Rule for how many fail per round: each cluster past its criterion has an excess, the
// violated margin (tensile s2 + T, or shear 2 S tan(beta) + s2 tan^2(beta) - s1, Pa, negative)
// over its stress scale |s1| + 2 S tan(beta) + T; a round fails every cluster whose excess is
// at least `round_fraction` of the round's largest (0.5 by default: the most overstressed half
// of the range first, so the load they shed is seen before the less overstressed are judged;
// 1 fails only the worst, 0 all at once); with round_radius > 0 the largest within that many
// cluster sizes instead (fronts far apart then advance in the same round). The rounds relax to
// round_tolerance_factor x the tolerance; each time they settle there, one relaxation to the
// tolerance itself checks again (so a step takes up to 2 max_rounds + 1 relaxations). At most
// `max_rounds` failing rounds per step; a step that
// still has clusters past their criterion then says so (a runaway: the model does not find a
// stable failed state under this load).
//
// A failing cluster becomes DEM contacts (relax.h FailedContacts): kn = K_mm, the intact
// micro-stiffness's diagonal for its contact (the same normal stiffness a single contact has
// in the intact cluster at fixed neighbours), ks = ks_kn_ratio kn (the thesis's input ratio r),
// mu = tan(friction angle), forces continuous at failure.
//
// Cracks: a failed cluster's contact that has separated (mode 1, tensile) or slides at its
// friction limit (mode 2, shear) is a crack (the thesis: "if a cluster fails and a gap exists
// on an edge inside it, this edge will be declared as a crack"; each failed cluster has 0-3).
// It lies on the cluster's share of the contact's facet: perpendicular to the mesh edge a-b
// (its normal along the edge, the opening direction), from the edge's midpoint toward the
// cluster's interior, of length h = 2 A / (3 d) (the centroid's distance to the edge; the
// Voronoi facet's half for an equilateral triangle); its position is that segment's midpoint.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/grid.h"
#include "geomech/failure.h"
#include "geomech/relax.h"

namespace fourd::geomech {

struct Crack {
  double x, z;     // m, the crack segment's midpoint
  double angle;    // rad, of the crack's normal from the x axis, in (-pi/2, pi/2]
  int mode;        // 1 tensile, 2 shear
  int step;        // schedule step where it formed (1-based)
  double length;   // m
  std::uint64_t edge = 0;  // the mesh edge (its sorted node pair), shared by the two clusters' shares
};

struct FailureOptions {
  double round_fraction = 0.5;
  int max_rounds = 1000;
  // The reach of the rule, in cluster sizes (a cluster's mean edge length): a cluster past its
  // criterion is judged against the largest excess within round_radius of its own size (0: the
  // whole model, the round's largest).
  double round_radius = 0;
  // Rounds relax to round_tolerance_factor x the relaxation's tolerance; once no cluster is past
  // its criterion there, one relaxation to the tolerance itself and the check again (rounds go on
  // if it finds more). 1: every round to the tolerance.
  double round_tolerance_factor = 10;
};

struct FailureRound {
  std::size_t tensile = 0, shear = 0;  // clusters failed in this round
  long cycles = 0;                     // relaxation afterwards
  double seconds = 0;
};

struct StepFailure {
  std::vector<FailureRound> rounds;  // with the confirming relaxations (nothing failed in them)
  std::size_t failing_rounds() const {
    std::size_t n = 0;
    for (const FailureRound& r : rounds) n += r.tensile + r.shear > 0;
    return n;
  }
  std::size_t still_past = 0;  // clusters past their criterion when the rounds ran out (0: settled)
};

// Effective stress per cluster at u, compression positive (xx, zz, xz), Pa: intact clusters
// from f_eff0 + K U, failed ones from their contacts' normal and shear forces,
// sigma' = -(1/A) sum_m d_m sym(n (F_n n + F_s t)).
std::vector<Voigt3> effective_cluster_stresses(const ExplicitSolver& solver, const FailedContacts& fc,
                                               const std::vector<double>& f_eff0, const std::vector<double>& u);

// Fails the clusters of one schedule step (1-based `step`) in rounds, relaxing q after each,
// updating u and fc; mode[e] (0 intact, 1 tensile, 2 shear) and failed_step[e] record how and
// when each cluster failed. strength[e] and can_fail[e] per cluster; ks_kn per cluster.
// Throws as relax().
StepFailure fail_progressively(const ExplicitSolver& solver, const ElasticProblem& q, const RelaxOptions& relax,
                               const FailureOptions& opt, const std::vector<Strength>& strength,
                               const std::vector<std::uint8_t>& can_fail, const std::vector<double>& ks_kn,
                               const std::vector<double>& f_eff0, int step, std::vector<double>& u, FailedContacts& fc,
                               std::vector<std::uint8_t>& mode, std::vector<int>& failed_step);

// Switches intact cluster e to DEM contacts at u with its forces continuous: contact m's
// intact effective force F'_m = f_eff0 + (K U)_m along its edge n_m becomes its normal force
// F_n = F'_m (F_s = 0), with U_n, U_s there as the references; kn = K_mm, ks = ks_kn kn,
// mu = tan(friction). The cluster's stress is then unchanged while no contact is past its limit.
// (Faults are not interface clusters but joints between split nodes: fault_joints.h.)
void switch_to_contacts(const ExplicitSolver& solver, std::size_t e, double friction, double ks_kn,
                        const std::vector<double>& f_eff0, const std::vector<double>& u, FailedContacts& fc);

// The cracks of the failed clusters' contacts now (state open or sliding), in cluster and contact order; crack_step[j] per contact (0: not yet a crack) is updated to `step` for new ones,
// which keeps each crack's first step.
std::vector<Crack> current_cracks(const ExplicitSolver& solver, const TriMesh& mesh, const FailedContacts& fc, int step,
                                  std::vector<int>& crack_step);

// The cracks of one mesh edge (its two clusters' shares) as one: summed length, mean position
// (a crack with edge 0 is left alone).
std::vector<Crack> merge_crack_shares(const std::vector<Crack>& cracks);

// Crack density on a grid. The cracks on one mesh edge (its two clusters' shares of the facet)
// are one crack of their summed length L, at their mean position; per node, the cracks whose
// position lies in the node's cell (dx x dz around it) give epsilon = sum L^2 / (8 A_cell):
// each trace of length L taken as the section through a penny crack of radius a = L / 2 (the
// trace a diameter), whose number per volume is the number per area over its mean caliper
// diameter 2a (stereology: N_V = N_A / D, DeHoff & Rhines 1968), so epsilon = N_V a^3 =
// sum a^2 / (2 A_cell), the (1.88) density of pennies. A convention to calibrate (as the
// thesis says of its crack-to-velocity step): taking the trace as a random chord (mean pi a / 2)
// would give 1.6 times more, plane-strain ribbons sum L^2 / (4 A).
Field crack_density_on_grid(const std::vector<Crack>& cracks, const Grid2D& grid);
// Per node the L^2-weighted <cos 2 theta> (or <sin 2 theta>) of the (merged) cracks in its cell
// (0 where none). With the density they give the 2D crack tensor's principal directions:
// <n n> = [[1 + <cos 2 theta>, <sin 2 theta>], [<sin 2 theta>, 1 - <cos 2 theta>]] / 2.
enum class CrackMoment { cos2, sin2 };
Field crack_orientation_on_grid(const std::vector<Crack>& cracks, const Grid2D& grid, CrackMoment moment = CrackMoment::cos2);

// Per-cluster strengths, uniform draws between [low, high] of the materials' ranges from a
// 64-bit Mersenne twister seeded with `seed`, three per cluster in cluster order (cohesion,
// friction, tensile), mapped to [0, 1) by the top 53 bits (portable).
struct StrengthRange {
  bool given = false;
  double cohesion[2] = {0, 0}, friction[2] = {0, 0}, tensile[2] = {0, 0};
};
std::vector<Strength> draw_strengths(const std::vector<int>& material_of_cluster, const std::vector<StrengthRange>& ranges,
                                     unsigned seed);

}  // namespace fourd::geomech
