#pragma once
// Velocity-model builder: from a geomech state (any engine) and the baseline model on the
// seismic grid to Vp, Vs, rho for the base and every monitor step.
//
// Base (step 0) is the scene's baseline exactly. A monitor lives on the deformed geometry:
// the material at base position X is found at X + u(X), so the value in seismic cell y is that
// of the material point X solving X + u(X) = y (fixed-point iteration; |grad u| << 1), i.e.
// layer thickness changes (1.101) reach the seismic. Baseline values at X are interpolated
// bilinearly in log(V) and log(rho), which moves a reflector's reflectivity centroid by
// exactly the sub-cell displacement.
//
// Each unit (material) chooses its stress model; the models give relative changes, so the
// baseline is reproduced exactly and only physics changes it:
//   hertz_mindlin  K, mu ~ (sigma'_m)^(1/3)                        (1.97)-(1.98)
//   macbeth        M ~ 1 / (1 + E exp(-sigma'_m / P))              MacBeth (2004)
//   r_factor       V = V0 (1 - R eps_zz)                           (1.102)
//   walton_anisotropic  the frame stiffness of a random sphere pack under the strain
//                  eps0 + d eps (Walton 1987, rockphys/walton_anisotropic.h): eps0 is the pack's
//                  hydrostatic strain at the initial sigma'_m, d eps the engine's strain change
//                  (compression positive; horizontal = the mean of eps_xx and the plane-strain
//                  eps_yy = 0, Walton's VTI form); each of C11, C13, C33, C55 of the baseline
//                  scales by its ratio C(eps0 + d eps) / C(eps0), so the cell becomes VTI.
//   dem_contacts   the particle engine's own contacts (thesis §3.6): the frame stiffness (3.14)
//                  of the contacts about the point with Hertz-Mindlin stiffnesses per contact
//                  force (3.49)-(3.52), geomech's StepState dem_c11 .. dem_c55 (filled by apps);
//                  each of C11, C13, C33, C55 of the baseline scales by its ratio to step 0's,
//                  so the cell becomes VTI (dry: no fluid substitution)
//   none           no stress dependence
//   automatic      hertz_mindlin inside the reservoir, r_factor outside
// Without a fluid, the stress factor f applies to the moduli at fixed density: V = V0 sqrt(f).
// With a fluid (brine, oil or gas, Batzle & Wang 1992) the baseline is split into a dry frame
// by the inverse of Gassmann (1.99) with the fluid at the initial pore pressure; the frame's
// K and mu take the stress factor, the fluid takes the monitor pore pressure, and Gassmann
// saturates it again: K_sat = G(K_dry0 f_K, K_min, K_fl(p), phi), mu = mu0 f_mu,
// rho = rho0 + phi (rho_fl(p, sw) - rho_fl(p0, sw0)), sw from the schedule in the reservoir.
// Everywhere, rho is divided by (1 + eps_xx + eps_zz) (mass conservation, plane strain).
// Cracks (when the engine reports a crack density e, per node): budiansky_oconnell scales the
// cell's K and mu by K_BO(e) / K_BO(e0) and mu_BO(e) / mu_BO(e0) (self-consistent, dry;
// (1.86)-(1.90), Budiansky & O'Connell 1976); hudson adds Hudson's first-order change
// C(e) - C(e0) to the isotropic stiffness (Hudson 1981, aligned penny cracks, dry), making the
// cell VTI or HTI (or, with the engine's orientation, both sets); linear_slip adds the sets'
// compliances instead, S = S(K, mu) + dS(e) - dS(e0) (cracks.h linear_slip_dry: Hudson to first
// order, positive definite at any density). e0 is the crack density of step 0, so the baseline
// is kept.
// Liquid cells (vs = 0: the sea above the seabed) keep their baseline and move with the
// displacement interpolated to them (clamped at the reporting grid's top row: the seabed's), so
// the water column thickens by the seabed's subsidence. A monitor cell whose interpolation
// stencil at X mixes liquid and rock nodes (the seabed moved by a fraction w of a cell) is the
// rock evaluated on its rock nodes alone (its unit that of the heaviest rock node) mixed with
// the liquid by the liquid nodes' weight w: slowness and density by volume, so the cell's
// vertical traveltime and mass are exact and the water's thickening, 2 u (1 / v_w - 1 / v_rock)
// in two-way time, reaches every deeper event (the logarithmic mixing above would keep 0.86 of
// it for sea water over a 2 km/s shale), vs linearly ((1 - w) vs_rock: a liquid has none);
// anisotropic C11 and C13 keep the rock's ratios to C33.
// sigma'_m = (sxx + szz + syy) / 3 - alpha pp is the 3D mean effective stress of the
// plane-strain state. Stress, strain and pore pressure are interpolated from the reporting
// grid using only nodes of the same region (reservoir or not), so the jump at the reservoir
// edge is kept.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/grid.h"
#include "geomech/state.h"

namespace fourd::rockphys {

enum class StressModel { automatic, hertz_mindlin, macbeth, r_factor, walton_anisotropic, dem_contacts, none };
enum class FluidKind { none, brine, oil, gas };
enum class CrackModel { none, budiansky_oconnell, hudson, linear_slip };

// The pore fluid: brine alone (kind brine), or brine at water saturation sw mixed with oil or
// gas (kind oil / gas; sw = 0: hydrocarbon only). Mixing: Wood (uniform saturation), or Brie
// et al. (1995) patchy mixing for gas, K = (K_brine - K_gas) sw^e + K_gas.
enum class FluidMixing { wood, brie };

struct FluidSpec {
  FluidKind kind = FluidKind::none;
  double sw = 0.0;              // initial water saturation (oil / gas)
  FluidMixing mixing = FluidMixing::wood;
  double brie_exponent = 3.0;
  double temperature = 333.15;  // K
  double salinity = 0.0;        // brine: NaCl mass fraction
  double oil_rho0 = 850.0;      // oil: kg/m^3 at 15.6 degC, 1 atm
  std::optional<double> gor;    // oil: gas-oil ratio, L/L (live oil when set)
  double gas_gravity = 0.6;     // gas, live oil
};

// The rock description of one unit (material).
struct UnitRockPhysics {
  std::string name;
  StressModel stress = StressModel::automatic;
  double r_factor = 5.0;   // R of (1.102)
  double macbeth_E = 0.0;  // E_m of MacBeth (2004), dimensionless
  double macbeth_P = 0.0;  // P_m, Pa
  double porosity = 0.0;   // for fluid substitution
  double K_min = 0.0;      // mineral bulk modulus, Pa, for fluid substitution
  FluidSpec fluid;
  // walton_anisotropic: grain shear modulus (K_min above), coordination number, contact limit.
  double G_min = 0.0;
  double coordination = 9.0;
  bool walton_rough = true;
  CrackModel crack = CrackModel::none;
  double crack_aspect_ratio = 1e-3;  // Hudson
  bool crack_normal_vertical = true; // Hudson: normal x3 (horizontal cracks, VTI) or x1 (HTI)
  // Hudson or linear slip with the engine's orientation (crack_normal = "cracks"): the density
  // split into two orthogonal sets along the principal axes of the node's crack tensor, from its
  // <cos 2 theta> c and <sin 2 theta> s: the axes at phi = atan(s / c) / 2 from x and z, the
  // sets' densities e (1 +- sqrt(c^2 + s^2)) / 2 (s = 0: an x1 set of vertical cracks, fraction
  // (1 + c) / 2, and an x3 set), their corrections added (Hudson 1981: dilute sets superpose) in
  // the sets' frame and turned by phi (c15, c35 in ElasticModel).
  bool crack_normal_from_engine = false;
  // The engine's crack density (and the orientation's product with it) averaged over a square of
  // this side (m) about the point, over the reporting nodes of the point's region: a
  // representative area of several cracks for the effective-medium model. 0: interpolated as
  // every field (per reporting cell).
  double crack_window = 0.0;
  // A liquid (vs = 0, the sea above the seabed): no stress model, no strain; it only moves.
  bool liquid = false;
};

struct BaseModel {
  Grid2D grid;                          // seismic grid (depth, square cells)
  Field vp, vs, rho;                    // baseline, m/s, kg/m^3
  std::vector<std::uint16_t> unit;      // index into units, per cell
  std::vector<UnitRockPhysics> units;
  std::vector<std::uint8_t> reservoir;  // 1 inside the reservoir
};

struct ElasticModel {
  Field vp, vs, rho;
  // Anisotropic stiffness in the x-z plane (Voigt 11, 13, 33, 55 of the 6x6, Pa), filled only
  // when a unit uses Hudson cracks; then vp = sqrt(C33 / rho), vs = sqrt(C55 / rho) are the
  // vertical velocities.
  Field c11, c13, c33, c55;
  // The tilt couplings C15, C35 (Pa), filled when a unit takes the cracks' orientation from the
  // engine (crack_normal = "cracks") with Hudson or linear-slip cracks: the two sets lie along
  // the crack tensor's principal axes (crack_sets in velocity_builder.cpp), which tilt where the
  // cracks' <sin 2 theta> is not 0, and their stiffness is turned by that angle
  // (rockphys/cracks.h rotated_xz). 0 where the axes are x and z.
  Field c15, c35;
};

// steps[k] for each geomech step k (steps[0] = base). Throws InputError where the mean
// effective stress is not compressive for a stress model that needs it, or where a unit's
// baseline is not a Gassmann-consistent saturated rock for its fluid, K_min and porosity.
std::vector<ElasticModel> build_velocity_models(const BaseModel& base,
                                                const geomech::GeomechState& state,
                                                const std::function<void(long, long)>& progress = {});

// Mean effective stress (3D mean of the plane-strain state) at reporting node n of step s, Pa.
double mean_effective_stress(const geomech::StepState& s, double biot, std::size_t n);

}  // namespace fourd::rockphys
