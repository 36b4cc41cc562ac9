#pragma once
// The geomech stage's contract with rockphys: the state of the section at every schedule
// step on the reporting grid. Any engine (analytic, DEM, ...) fills this; rockphys reads only
// this. Signs: CONVENTIONS.md (compression positive, extension-positive strain, z down).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/grid.h"
#include "geomech/mesh.h"

namespace fourd::geomech {

// Region of a reporting-grid node: outside the reservoir or inside it.
enum Region : std::uint8_t { kOutside = 0, kReservoir = 1 };

struct StepState {
  double dp = 0.0;  // pore-pressure change in the reservoir since step 0, Pa
  // Water saturation in the reservoir at this step (from the schedule); none: unchanged
  // since step 0. Carried for rockphys' fluid substitution; engines do not use it.
  std::optional<double> sw;
  Field ux, uz;     // displacement since step 0, m (z down positive)
  Field sxx, szz, sxz, syy;  // total stress, Pa, compression positive (syy: plane-strain out-of-plane)
  Field pp;                  // pore pressure, Pa
  Field exx, ezz, exz;       // strain since step 0, extension positive
  Profile surface_uz;        // uz at z = 0 along x, m
  // Crack density (1.88) per node from engines that crack (DEM clusters); empty (no data)
  // for engines that do not (the Geertsma engine): rockphys then sees no crack change.
  Field crack_density;
  // The particle engine's frame stiffness (3.14) about each node from its contacts with
  // Hertz-Mindlin stiffnesses per contact force (thesis §3.6, (3.49)-(3.52)): Voigt xx, xz,
  // zz, shear, Pa. Filled by apps (apps/particles_velocity.h) for rockphys's dem_contacts
  // stress model; empty otherwise.
  Field dem_c11, dem_c13, dem_c33, dem_c55;
  // Cracks present at this step (engines that crack), n x 6 row-major: x, z (m), the normal's
  // angle from the x axis (rad), mode (1 tensile, 2 shear), the step it formed, length (m).
  std::vector<double> cracks;
  // Per node with crack_density: the cracks' length^2-weighted <cos 2 theta> of their normals
  // (theta from the x axis): +1 all vertical cracks (normals along x), -1 all horizontal ones,
  // 0 isotropic or none. With crack_orientation_sin below rockphys splits the density into two
  // orthogonal sets along the crack tensor's principal axes.
  Field crack_orientation;
  // Beside it the cracks' <sin 2 theta> (theta toward +z, down): 0 for sets with normals along
  // x or z; with crack_orientation the principal directions of the crack tensor, whose tilt
  // rockphys turns into c15, c35 (velocity_builder.h).
  Field crack_orientation_sin;
  // Along x on the reporting grid's columns (NaN where a column misses every reservoir):
  // compaction = uz(top) - uz(bottom) of each compartment the column crosses, measured inside
  // it and summed (mesh engines; a column cut by a sliding fault does not count its slip), and
  // uz at the shallowest compartment's top, m.
  Profile compaction, reservoir_top_uz;
};

// Mesh-based engines (modified DEM) keep their own data beside the reporting grid
// (DESIGN.md "Output contract": /mesh/..., /step_<k>/node_ux, cluster_sxx, ...).
struct MeshStep {
  std::vector<double> node_ux, node_uz;                  // per node, m, since step 0 (z down)
  std::vector<double> cluster_sxx, cluster_szz, cluster_sxz;  // per triangle, Pa, compression positive
  std::vector<double> cluster_failure;  // per triangle: 0 intact, 1 failed in tension, 2 in shear (failing engines)
};

struct MeshData {
  TriMesh mesh;
  MeshQuality quality;
  std::vector<std::string> material_names;  // mesh.material indexes these
  std::vector<MeshStep> steps;              // steps[0]: the initial (equilibrated) state
  std::vector<std::string> log;             // solver lines for the report (one per solve)
  // Progressive failure per schedule step (failing engines): rounds, clusters failed in them,
  // relaxation cycles and seconds of the rounds, and the seconds of the step's first solve.
  struct FailureLog {
    int step = 0;
    std::size_t rounds = 0, tensile = 0, shear = 0, failed_total = 0;
    long cycles = 0;
    double seconds = 0, first_seconds = 0;
    std::size_t still_past = 0;  // clusters past their criterion when max_failure_rounds ran out (0: settled)
  };
  std::vector<FailureLog> failure;
};

// Relative shear displacement along a fault (thesis Figs 2.14, 5.13): at points every mesh
// size along its polyline, the slip across the fault's interface clusters (the + side's, n =
// (-t_z, t_x), and the - side's), along t, the unit vector from its first point toward its
// last: u+ - u- from the interface contacts' slip (their tangential relative displacement less
// its elastic part), m; per step (step 0 and a locked fault: 0).
struct FaultProfile {
  std::string name;
  std::vector<double> x, z;               // m, the sample points
  std::vector<std::vector<double>> rsd;   // [step][point], m
};

// The particle engine's disks and contacts per step, for ParaView (particles_step_<k>.vtp,
// contacts_step_<k>.vtp): the disks' positions at step 0 (the settled state), radii,
// materials (indices of the scene's materials), compartments (-1 outside) and faults (-1
// none); per step their displacements from step 0 and the touching or bonded contacts with the
// normal (compression +) and shear force of spring and bond together (N/m) and the intact
// bond's kind (0 none, 1 contact bond, 2 parallel bond).
struct ParticleData {
  std::vector<double> x, z, radius;
  std::vector<int> material, compartment, fault;
  struct Step {
    std::vector<double> ux, uz;
    std::vector<std::uint32_t> i, j;
    std::vector<double> fn, fs;
    std::vector<std::uint8_t> bond;
  };
  std::vector<Step> steps;
};

struct GeomechState {
  Grid2D grid;                       // reporting grid (depth)
  std::vector<std::uint8_t> region;  // Region per node, row-major like the fields
  double biot = 1.0;                 // Biot coefficient alpha used for effective stress
  Field biot_field;                  // per node when materials differ; empty: `biot` everywhere
  std::vector<StepState> steps;      // steps[0] is the initial state (zero change)
  std::optional<MeshData> mesh;      // mesh-based engines only
  std::vector<FaultProfile> faults;  // mesh-based engines with faults
  std::optional<ParticleData> particles;  // the particle engine only
};

}  // namespace fourd::geomech
