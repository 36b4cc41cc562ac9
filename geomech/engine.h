#pragma once
// The geomech stage's engines behind one interface (DESIGN.md "Adding an engine"): the
// section's geometry, its materials' mechanical properties and the production schedule in,
// a GeomechState out. apps/ parses the scene into GeomechInputs and writes the state; it does
// not know which engine filled it. Engines are registered by name.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/grid.h"
#include "geomech/geostatic.h"
#include "geomech/mesh.h"
#include "geomech/cluster_failure.h"
#include "geomech/relax.h"
#include "geomech/state.h"

namespace fourd::geomech {

struct MechanicalMaterial {
  std::string name;
  double E = 0, nu = 0;  // drained Young's modulus (Pa) and Poisson's ratio, plane strain
  double biot = 1.0;     // Biot coefficient alpha, (0, 1]
  double rho = 0;        // bulk density, kg/m^3 (loads the geostatic stress)
  // Strength for the failing engines (cluster_failure.h): [low, high] ranges drawn per cluster;
  // not given: the material does not fail. ks_kn_ratio: a failed cluster's ks / kn.
  StrengthRange strength;
  double ks_kn_ratio = 0.5;
  // The particle engine's bond micro-parameters (fourd calibrate): [low, high] of the parallel
  // bonds' tensile and shear strength (Pa) when given, and the contact friction coefficient
  // when >= 0. Not given: the engine takes strength's tensile and cohesion ranges and tan of its
  // mean friction angle as first guesses.
  struct ParticleBonds {
    bool given = false;
    double tensile[2] = {0, 0}, shear[2] = {0, 0};
    double friction = -1;
  } bonds;
};

enum class StaticSolver { explicit_dem, fem };
enum class ExplicitStart { fem, previous };

struct GeomechInputs {
  Grid2D grid;                                // reporting grid (depth, cell-centred)
  SectionGeometry geometry;                   // materials index `materials`
  std::vector<MechanicalMaterial> materials;
  std::vector<std::string> compartment_names; // one per geometry.reservoirs entry
  // dp[k][c]: pore-pressure change of compartment c at schedule step k + 1, Pa, cumulative
  // since step 0 (< 0 depletion).
  std::vector<std::vector<double>> dp;
  std::vector<std::optional<double>> sw;      // per schedule step (carried to rockphys)
  InitialStress initial;
  // Modified DEM only:
  Bottom bottom = Bottom::fixed;              // sides are rollers, the top is free
  // Optional: both displacement components prescribed on the sides and the bottom instead of
  // rollers and `bottom`, as a function of the schedule step k (1-based) and the boundary
  // node's (x, z), m (z down). Used to embed the box in a known far field, e.g. the analytic
  // half-plane's (validation: then only the discretisation differs). Step 0 gets zero.
  std::function<std::array<double, 2>(std::size_t step, double x, double z)> boundary_displacement;
  MeshOptions mesh;
  StaticSolver solver = StaticSolver::explicit_dem;
  RelaxOptions relax;
  // Explicit solver only: start each step's relaxation from the FEM solution on the same mesh
  // (fem; the intact model is then already in equilibrium, and the cycle only confirms it),
  // or from the previous step's answer (previous; the relaxation does all the work).
  ExplicitStart explicit_start = ExplicitStart::fem;
  // Faults (geometry.faults holds their polylines, in this order): friction (rad), sliding or
  // locked, the schedule step (1-based) from which a sliding one slides, and optionally a
  // trigger: from reduced_from_step (>= from_step; 0: none) its friction is reduced_friction
  // (thesis §2.6: slip triggered by reducing the fault's friction). A sliding fault's nodes are
  // split and joined by joints (fault_joints.h).
  struct FaultProperties {
    std::string name;
    double friction = 0.5235987755982988;
    bool sliding = true;
    int from_step = 1;
    double reduced_friction = 0;
    int reduced_from_step = 0;
    // Particle engine only: the fault disks' contact stiffnesses, N/m (thesis Table 2.3: 1 and
    // 0.5 GN/m); kn 0 and ks < 0: the host rock's (its E, nu by (3.15)-(3.17)).
    double kn = 0, ks = -1;
  };
  std::vector<FaultProperties> faults;
  // Progressive failure (materials with a strength): the rounds rule and the draws' seed.
  FailureOptions failure;
  unsigned seed = 1;
  // Particle DEM engine only (particles_engine.cpp): the disks' radius, m (0: the radius that
  // fills the section with about 30,000 disks, the Table 2.1 model's count). The relaxation
  // uses relax.tolerance and relax.max_cycles.
  double particle_radius = 0;
  // How the depletion's forces sit on the disks at an outline (particles_engine.cpp): "faces"
  // (half on each side of a face: a reservoir compacts as the union of its disks' cells),
  // "inner" (on the reservoir's boundary disks, thesis §2.4.1: the rock outside carries no
  // share of the outline's load, a reservoir compacts as if a row of cells thinner), "auto"
  // (faces without strengths, inner with them).
  std::string particle_loading = "auto";
  // With strengths or sliding faults: the largest change of alpha dp (Pa) one relaxation takes; a schedule step's
  // change is applied in equal increments no larger, each relaxed (quasi-static loading: a
  // bonded packing loaded at once overshoots its static state and breaks bonds the static
  // path would not). 0: half the smallest strength (the low ends of the materials' tensile and
  // cohesion ranges; 5 MPa for sliding faults in unbreakable rock). Without strengths or
  // sliding faults a step is one relaxation (the model is linear).
  double particle_load_increment = 0;
  // Settle the packing under gravity first even without strengths or faults (then the contacts
  // carry the gravity state, which rockphys's dem_contacts stress model needs; the linear
  // model's change is the same).
  bool particle_gravity = false;
};

using Progress = std::function<void(long, long)>;
using EngineFn = std::function<GeomechState(const GeomechInputs&, const Progress&)>;

// Names of the registered engines ("geertsma", "geertsma3d", "mdem").
std::vector<std::string> engine_names();
// Runs the engine `name`. Throws InputError for an unknown name (listing the known ones) or
// inputs the engine cannot take (e.g. Geertsma with materials that differ mechanically).
GeomechState run_engine(const std::string& name, const GeomechInputs& in, const Progress& progress = {});

// The checks `name` makes of its inputs before it computes anything (material ranges, the
// geometry: simple polygons, compartments that do not overlap, horizons that do not cross;
// Geertsma: one homogeneous medium and one reservoir), for `fourd scene check`. Throws
// InputError as run_engine would.
void check_engine_inputs(const std::string& name, const GeomechInputs& in);

// The engines (also reachable by name).
GeomechState run_geertsma_engine(const GeomechInputs& in, const Progress& progress);
GeomechState run_mdem_engine(const GeomechInputs& in, const Progress& progress);
// The bonded-particle DEM (geomech/particles.h) of the section, depleted by forces on the
// reservoirs' boundary disks (thesis §2.4.1); particles_engine.cpp.
GeomechState run_particles_engine(const GeomechInputs& in, const Progress& progress);
void check_particles_inputs(const GeomechInputs& in);
// Geertsma's 3D disc (geomech/geertsma3d.h) on the section through its axis: one homogeneous
// medium, one rectangular reservoir read as a disc of radius (x_right - x_left) / 2 centred on
// the rectangle's middle; outputs as the 2D engine's (ux radial, syy the hoop stress).
GeomechState run_geertsma3d_engine(const GeomechInputs& in, const Progress& progress);
void check_geertsma3d_inputs(const GeomechInputs& in);
void check_geertsma_inputs(const GeomechInputs& in);
// Estimated peak memory of the mdem engine for these inputs, bytes (measured per-triangle
// footprints of the FEM and the explicit solver; mdem_engine.cpp).
double mdem_memory_bytes(const GeomechInputs& in);
void check_mdem_inputs(const GeomechInputs& in);

}  // namespace fourd::geomech
