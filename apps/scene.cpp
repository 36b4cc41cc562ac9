#include "apps/scene.h"

#include <fmt/format.h>

#include <filesystem>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <toml++/toml.h>

#include "apps/estimate.h"
#include "apps/model_builder.h"
#include "apps/shots.h"
#include "apps/geomech_inputs.h"
#include "apps/schema.h"
#include "core/error.h"
#include "core/units.h"
#include "rockphys/batzle_wang.h"
#include "geomech/geostatic.h"
#include "geomech/mesh.h"
#include "geomech/section_column.h"

namespace fourd::scene {
namespace {

using schema::D;
using schema::KeySpec;
using schema::kInf;
using schema::line_of;
using schema::line_of_table;
using schema::node_text;
using schema::range_text;
using schema::Type;
using schema::Value;
using schema::Values;

const KeySpec kSchema[] = {
    {"section", "width", Type::quantity, D::length, nullptr, 0, kInf, true, true, "", "Width of the 2D cross-section (x from 0 to width)."},
    {"section", "depth", Type::quantity, D::length, nullptr, 0, kInf, true, true, "", "Depth of the section (z from 0, the free surface, down to depth)."},
    {"grid", "dx", Type::quantity, D::length, "50 m", 0, kInf, true, true, "", "Reporting-grid spacing in x (geomech output, cell-centred)."},
    {"grid", "dz", Type::quantity, D::length, "25 m", 0, kInf, true, true, "", "Reporting-grid spacing in z."},
    {"materials.*", "vp", Type::quantity, D::velocity, nullptr, 0, 20000, true, false, "", "Baseline P-wave velocity (rocks and fluids: below 20 km/s)."},
    {"materials.*", "vs", Type::quantity, D::velocity, nullptr, 0, 20000, false, false, "", "Baseline S-wave velocity (below vp / sqrt(4/3) so that K > 0)."},
    {"materials.*", "rho", Type::quantity, D::density, nullptr, 0, 25000, true, false, "", "Baseline bulk density (also loads the geostatic stress; below 25000 kg/m^3, beyond any rock)."},
    {"materials.*", "r_factor", Type::quantity, D::dimensionless, "5", 0, 100, false, false, "", "Hatchell-Bourne R: dV/V = -R eps_zz (1.102), for stress_model r_factor (auto: outside the reservoir)."},
    {"materials.*", "stress_model", Type::string, D::dimensionless, "auto", 0, 0, false, false, "auto|hertz_mindlin|macbeth|r_factor|walton_anisotropic|dem_contacts|none", "Stress dependence: auto = hertz_mindlin in the reservoir and r_factor outside; hertz_mindlin: K, mu ~ sigma'_m^(1/3) (1.97)-(1.98); macbeth: M ~ 1 / (1 + E exp(-sigma'_m / P)) (MacBeth 2004); r_factor: V (1 - R eps_zz); walton_anisotropic: VTI frame stiffness of a sphere pack under the strain change (Walton 1987; needs K_min, G_min, porosity); dem_contacts: engine = particles only, the DEM's own contacts with Hertz-Mindlin stiffnesses per contact force and (3.14) about the point (thesis §3.6; needs K_min, G_min of the grains; VTI, dry); none."},
    {"materials.*", "G_min", Type::quantity, D::pressure, "", 0, kInf, true, true, "", "Grain shear modulus (walton_anisotropic, dem_contacts)."},
    {"materials.*", "coordination", Type::quantity, D::dimensionless, "9", 0, 20, true, false, "", "Coordination number of the sphere pack (walton_anisotropic)."},
    {"materials.*", "walton_limit", Type::string, D::dimensionless, "rough", 0, 0, false, false, "rough|smooth", "Walton contact limit: rough (no slip) or smooth (frictionless)."},
    {"materials.*", "macbeth_E", Type::quantity, D::dimensionless, "", 0, 1000, false, false, "", "MacBeth (2004) stress sensitivity E_m (required for stress_model = macbeth)."},
    {"materials.*", "macbeth_P", Type::quantity, D::pressure, "", 0, kInf, true, true, "", "MacBeth (2004) characteristic pressure P_m (required for stress_model = macbeth)."},
    {"materials.*", "fluid", Type::string, D::dimensionless, "none", 0, 0, false, false, "none|brine|oil|gas", "Pore fluid for Gassmann substitution with Batzle-Wang properties at the pore pressure of each step; none: the stress factor acts on the velocities at fixed density."},
    {"materials.*", "porosity", Type::quantity, D::dimensionless, "", 0, 1, true, true, "", "Porosity (required with a fluid)."},
    {"materials.*", "K_min", Type::quantity, D::pressure, "", 0, kInf, true, true, "", "Mineral bulk modulus (required with a fluid)."},
    {"materials.*", "temperature", Type::quantity, D::temperature, "60 degC", 273.15, 473.15, false, false, "", "Temperature of the pore fluid (kelvin when bare)."},
    {"materials.*", "salinity", Type::quantity, D::dimensionless, "0.035", 0, 0.35, false, true, "", "Brine NaCl mass fraction."},
    {"materials.*", "oil_rho0", Type::quantity, D::density, "850 kg/m^3", 500, 1000, false, false, "", "Oil density at 15.6 degC and 1 atm."},
    {"materials.*", "gor", Type::quantity, D::dimensionless, "", 0, kInf, false, true, "", "Gas-oil ratio, L/L (live oil when given)."},
    {"materials.*", "sw", Type::quantity, D::dimensionless, "0", 0, 1, false, false, "", "Initial water saturation with an oil or gas fluid (brine mixed with the hydrocarbon)."},
    {"materials.*", "fluid_mixing", Type::string, D::dimensionless, "wood", 0, 0, false, false, "wood|brie", "Brine-hydrocarbon mixing: wood (uniform saturation) or brie (patchy, gas only; Brie et al. 1995)."},
    {"materials.*", "brie_exponent", Type::quantity, D::dimensionless, "3", 1, 40, false, false, "", "Brie exponent e: K = (K_brine - K_gas) sw^e + K_gas."},
    {"materials.*", "crack_model", Type::string, D::dimensionless, "none", 0, 0, false, false, "none|budiansky_oconnell|hudson|linear_slip", "Crack effect for engines that report a crack density (1.88): budiansky_oconnell (isotropic, self-consistent, dry), hudson (aligned penny cracks, first order: VTI or HTI stiffness, c11 c13 c33 c55 in rockphys.h5, or TTI with c15 c35 too where crack_normal = \"cracks\" sets tilt; densities up to about 0.1) or linear_slip (the same cracks as compliances added to the rock's, Schoenberg & Douma 1988: Hudson to first order, valid at any density). The Geertsma engine reports none."},
    {"materials.*", "crack_window", Type::quantity, D::length, "0 m", 0, kInf, false, false, "", "Crack models with an engine's crack density: the side of the square representative area the density (and its orientation) is averaged over before the crack model takes it, over the nodes of the same region (reservoir or not). 0: per reporting cell, the fractures copied as they are (the thesis's §5.5); an effective-medium model wants an area of several crack lengths, below the seismic wavelength (docs/geomech.md \"Progressive failure\")."},
    {"materials.*", "crack_aspect_ratio", Type::quantity, D::dimensionless, "0.001", 0, 1, true, false, "", "Crack aspect ratio for hudson."},
    {"materials.*", "crack_normal", Type::string, D::dimensionless, "x3", 0, 0, false, false, "x1|x3|cracks", "Crack normal for hudson and linear_slip: x3 = horizontal cracks (VTI), x1 = vertical cracks (HTI), cracks = from the engine's cracks per node (mdem with a strength): the density split into two orthogonal sets along the principal axes of the cracks' tensor (<cos 2 theta>, <sin 2 theta>), tilted where those axes are (c15, c35 in rockphys.h5: TTI)."},
    {"materials.*", "qp", Type::quantity, D::dimensionless, "", 0, kInf, true, false, "", "P-wave quality factor: attenuation by standard linear solids in the shots survey's elastic solver (docs/seismic.md \"Attenuation\"; constant over f_peak / 5 to 3 f_peak, vp the phase velocity at f_peak); absent: none. The zero-offset sections and angle stacks are not attenuated."},
    {"materials.*", "qs", Type::quantity, D::dimensionless, "", 0, kInf, true, false, "", "S-wave quality factor (as qp)."},
    {"materials.*", "gas_gravity", Type::quantity, D::dimensionless, "0.6", 0.55, 1.8, false, false, "", "Gas gravity (air = 1), for gas and live oil."},
    {"materials.*", "E", Type::quantity, D::pressure, "", 0, kInf, true, true, "", "Drained (static) Young's modulus for geomechanics; default [geomech].E."},
    {"materials.*", "nu", Type::quantity, D::dimensionless, "", -1, 0.5, true, true, "", "Drained Poisson's ratio for geomechanics; default [geomech].nu."},
    {"materials.*", "static_moduli", Type::string, D::dimensionless, "", 0, 0, false, false, "given|horsrud", "Where the drained (static) E comes from: given (E here or [geomech].E) or horsrud (Horsrud 2001, North Sea shales: E = 0.076 Vp^3.23, E in GPa, Vp in km/s; nu then from nu here, [geomech].nu, or the dynamic Vp/Vs). Default: [geomech].static_moduli."},
    {"materials.*", "biot", Type::quantity, D::dimensionless, "", 0, 1, true, false, "", "Biot coefficient alpha; default [geomech].biot."},
    {"materials.*", "cohesion", Type::quantities, D::pressure, "", 0, kInf, false, true, "", "Shear strength S of the Mohr-Coulomb criterion |tau| = S + N tan(phi) (4.14), or [low, high]: per cluster a seeded uniform draw between them (geomech.seed). With friction_angle; for the failure engines and `fourd regime`."},
    {"materials.*", "friction_angle", Type::quantities, D::angle, "", 0, 1.5707963267948966, false, true, "", "Friction angle phi of Mohr-Coulomb (4.15), mu_f = tan(phi), or [low, high] drawn per cluster; needed with cohesion."},
    {"materials.*", "tensile_strength", Type::quantities, D::pressure, "", 0, kInf, false, true, "", "Tensile strength T of the tension cut-off, failure where the least principal effective stress < -T (4.21), or [low, high] drawn per cluster; default 0 with cohesion."},
    {"materials.*", "bond_tensile_strength", Type::quantities, D::pressure, "", 0, kInf, false, true, "", "engine = particles: the parallel bonds' tensile strength sigma_c (Potyondy & Cundall 2004), or [low, high] drawn per bond (geomech.seed); with bond_shear_strength. `fourd calibrate` finds it from the rock's tensile_strength, cohesion and friction_angle; absent: tensile_strength is taken as a first guess."},
    {"materials.*", "bond_shear_strength", Type::quantities, D::pressure, "", 0, kInf, false, true, "", "engine = particles: the parallel bonds' shear strength tau_c, or [low, high] drawn per bond; with bond_tensile_strength (`fourd calibrate`; absent: cohesion as a first guess)."},
    {"materials.*", "contact_friction", Type::quantity, D::dimensionless, "", 0, 10, false, false, "", "engine = particles: the disks' contact friction coefficient mu_f (1.9) (`fourd calibrate`; absent: tan(friction_angle), or 0.5 without a strength)."},
    {"materials.*", "ks_kn_ratio", Type::quantity, D::dimensionless, "0.5", 0, 1, false, false, "", "A failed cluster's contact shear stiffness over its normal stiffness, r = ks / kn (thesis §4.2.1; kn is the intact micro-stiffness's diagonal); mdem with a strength."},
    {"layers[]", "material", Type::string, D::dimensionless, nullptr, 0, 0, false, false, "", "Name of a [materials.NAME] table."},
    {"layers[]", "base", Type::horizon, D::length, "", 0, kInf, true, false, "", "Base of the layer: a depth, or [[x, z], ...] points of a piecewise-linear horizon. Omitted only for the last layer (= section depth)."},
    {"units[]", "material", Type::string, D::dimensionless, nullptr, 0, 0, false, false, "", "Material of a polygon unit; units override layers, later units override earlier ones."},
    {"units[]", "polygon", Type::points, D::length, nullptr, 0, kInf, false, false, "", "Vertices [[x, z], ...] of the unit (at least 3)."},
    {"reservoir", "name", Type::string, D::dimensionless, "", 0, 0, false, false, "", "Name of the compartment (default reservoir_<i>). [[reservoirs]] entries take the keys of [reservoir], one compartment each."},
    {"reservoir", "material", Type::string, D::dimensionless, nullptr, 0, 0, false, false, "", "Material of the reservoir (it overrides layers and units)."},
    {"reservoir", "shape", Type::string, D::dimensionless, "", 0, 0, false, false, "polygon|rectangle|ellipse", "Geometry form; default: from the keys given (polygon, or x_left/x_right/top/bottom)."},
    {"faults[]", "name", Type::string, D::dimensionless, nullptr, 0, 0, false, false, "", "A fault's name (geomech.h5 /faults/<name>)."},
    {"faults[]", "points", Type::points, D::length, nullptr, 0, kInf, false, false, "", "The fault's polyline [[x, z], ...] (at least 2 points, inside the section; faults must not cross each other), meshed as mesh edges (engine = mdem); particles: the disks whose centres lie within R sqrt3 / 2 of it (one lattice line, thesis §2.6) are the fault's."},
    {"faults[]", "friction_angle", Type::quantity, D::angle, "30 deg", 0, 1.5707963267948966, false, true, "", "Friction angle of the fault's interface contacts (Coulomb, no cohesion)."},
    {"faults[]", "state", Type::string, D::dimensionless, "sliding", 0, 0, false, false, "sliding|locked", "sliding: the fault's nodes are split and joined by interface contacts with the fault's normal (thesis Fig 4.6, a smooth joint) that slide by Coulomb friction on the fault's effective traction from from_step (before it they stick, elastically); locked: the fault is only mesh edges (the rock continuous). particles: sliding = the band's contacts unbonded, sliding by Coulomb friction from from_step (glued before it); locked = glued by unbreakable bonds (a band of the fault's stiffness)."},
    {"faults[]", "from_step", Type::quantity, D::dimensionless, "1", 1, 100000, false, false, "", "The schedule step (1-based) from which a sliding fault slides (before it: locked, as in the initial state)."},
    {"faults[]", "reduced_friction_angle", Type::quantity, D::angle, "", 0, 1.5707963267948966, false, true, "", "Triggered slip (thesis §2.6): from reduced_from_step the sliding fault's friction angle drops to this value (needs reduced_from_step)."},
    {"faults[]", "reduced_from_step", Type::quantity, D::dimensionless, "", 1, 100000, false, false, "", "The schedule step (1-based, >= from_step, at most the number of steps) from which reduced_friction_angle applies."},
    {"faults[]", "normal_stiffness", Type::quantity, D::contact_stiffness, "", 0, kInf, true, false, "", "particles: the fault disks' contact normal stiffness kn (thesis Table 2.3: 1 GN/m; default the host rock's, from its E and nu). Not used by mdem."},
    {"faults[]", "shear_stiffness", Type::quantity, D::contact_stiffness, "", 0, kInf, false, false, "", "particles: the fault disks' contact shear stiffness ks (Table 2.3: 0.5 GN/m; default the host rock's). Not used by mdem."},
    {"reservoir", "polygon", Type::points, D::length, "", 0, kInf, false, false, "", "Vertices [[x, z], ...] of the reservoir; or give the rectangle or ellipse keys instead."},
    {"reservoir", "centre", Type::pair, D::length, "", 0, kInf, false, false, "", "Ellipse form: centre [x, z]."},
    {"reservoir", "semi_axes", Type::pair, D::length, "", 0, kInf, true, false, "", "Ellipse form: semi-axes [a_x, a_z] (> 0); meshed as a polygon whose chords deviate by at most 1 % of the smaller semi-axis."},
    {"reservoir", "x_left", Type::quantity, D::length, "", 0, kInf, false, false, "", "Rectangle form: left edge."},
    {"reservoir", "x_right", Type::quantity, D::length, "", 0, kInf, false, false, "", "Rectangle form: right edge."},
    {"reservoir", "top", Type::quantity, D::length, "", 0, kInf, true, false, "", "Rectangle form: top depth (> 0)."},
    {"reservoir", "bottom", Type::quantity, D::length, "", 0, kInf, true, false, "", "Rectangle form: bottom depth."},
    {"geomech", "engine", Type::string, D::dimensionless, "geertsma", 0, 0, false, false, "geertsma|geertsma3d|mdem|particles", "Geomechanics engine: geertsma = analytic 2D nucleus of strain in a homogeneous half-plane, (1.70)-(1.79) (a reservoir infinitely long out of the plane); geertsma3d = Geertsma's (1973) 3D nucleus of strain for a disc-shaped reservoir (the rectangular reservoir read as the section through the disc's axis), reported on that section; mdem = modified DEM on a meshed section (thesis ch. 4): layered stiffness, several compartments, finite box; particles = bonded-particle DEM (thesis ch. 2-3): a hexagonal packing of disks depleted by forces on the reservoirs' boundary disks; with strengths or faults settled under gravity first, then parallel bonds that break; faults as lines of disks with their own friction and stiffness (thesis §2.6)."},
    {"geomech", "particle_loading", Type::string, D::dimensionless, "auto", 0, 0, false, false, "auto|faces|inner", "particles: where the depletion's forces sit at a reservoir's outline: faces = half on each disk of a face between the reservoir's cells and the rock's (the reservoir compacts as the union of its disks' cells; the rock's outer row carries half the outline's load, up to alpha dp / 2 of spurious tension on its bonds); inner = on the reservoir's boundary disks (thesis §2.4.1: the rock's bonds see the right change; the reservoir compacts as if a row of cells thinner); auto = faces without strengths, inner with them (docs/geomech.md)."},
    {"geomech", "particle_radius", Type::quantity, D::length, "", 0, kInf, true, false, "", "particles: the disks' radius (default: the radius that fills the section with about 30,000 disks, the thesis's Table 2.1 model: 20 m for 10 x 4.3 km)."},
    {"geomech", "particle_load_increment", Type::quantity, D::pressure, "", 0, kInf, true, false, "", "particles with strengths or sliding faults: the largest change of alpha dp one relaxation takes; a schedule step's change is applied in equal increments no larger, each relaxed to equilibrium (quasi-static loading: a bonded packing loaded at once overshoots its static state and breaks bonds the static path would not). Default: half the smallest positive strength (the low ends of the materials' bond_tensile_strength and bond_shear_strength, or without them of their tensile_strength and cohesion); 5 MPa for sliding faults in unbreakable rock."},
    {"geomech", "E", Type::quantity, D::pressure, "", 0, kInf, true, true, "", "Drained Young's modulus of materials that give none (required unless every material has E)."},
    {"geomech", "nu", Type::quantity, D::dimensionless, "", -1, 0.5, true, true, "", "Drained Poisson's ratio of materials that give none (required unless every material has nu)."},
    {"geomech", "static_moduli", Type::string, D::dimensionless, "given", 0, 0, false, false, "given|horsrud", "Default of materials.*.static_moduli: given (E, nu from the materials or here) or horsrud (E from Vp, Horsrud 2001)."},
    {"geomech", "biot", Type::quantity, D::dimensionless, "1", 0, 1, true, false, "", "Biot coefficient alpha of materials that give none: sigma' = sigma - alpha p."},
    {"geomech", "k0", Type::quantity, D::dimensionless, "", 0, 5, true, false, "", "Initial effective stress ratio sigma'_h / sigma'_v (default nu / (1 - nu), uniaxial strain)."},
    {"geomech", "sh_eff", Type::quantity, D::pressure, "", 0, kInf, false, false, "", "Initial horizontal effective stress sigma'_h at stress_reference_depth (instead of k0; e.g. from leak-off tests): sigma'_h(z) = sh_eff + sh_eff_gradient (z - stress_reference_depth), >= 0 over the section. The vertical stress always comes from the densities (equilibrium)."},
    {"geomech", "sh_eff_gradient", Type::quantity, D::pressure_gradient, "0 kPa/m", -kInf, kInf, false, false, "", "Depth gradient of sh_eff."},
    {"geomech", "stress_reference_depth", Type::quantity, D::length, "", 0, kInf, false, false, "", "Depth at which sh_eff is given (required with sh_eff)."},
    {"geomech", "pp_profile_depths", Type::quantities, D::length, "", 0, kInf, false, true, "", "An initial pore-pressure profile (overpressure): the depths, increasing, of the points whose pressures pp_profile_values gives; pp is linear between them and follows pp_gradient above the first and below the last. With sigma_v from the densities it sets sigma'_v = sigma_v - biot pp."},
    {"geomech", "pp_profile_values", Type::quantities, D::pressure, "", 0, kInf, false, true, "", "The pore pressures at pp_profile_depths (one each)."},
    {"geomech", "pp_gradient", Type::quantity, D::pressure_gradient, "9.81 kPa/m", 0, kInf, false, true, "", "Initial pore-pressure gradient (pore pressure = gradient * z, or below pp_profile's last point its continuation)."},
    {"geomech", "bottom", Type::string, D::dimensionless, "fixed", 0, 0, false, false, "fixed|roller", "mdem and particles: bottom boundary, fixed (ux = uz = 0) or roller (uz = 0); the sides are rollers (ux = 0), the top is free."},
    {"geomech", "solver", Type::string, D::dimensionless, "explicit", 0, 0, false, false, "explicit|fem", "mdem: static solver, the explicit DEM cycle (1.16)-(1.21) or the sparse FEM reference on the same mesh."},
    {"geomech", "explicit_start", Type::string, D::dimensionless, "fem", 0, 0, false, false, "fem|previous", "mdem explicit: start each step's relaxation from the FEM solution on the same mesh (fem: an intact model is then already in equilibrium and the cycle confirms it) or from the previous step's answer (previous: the cycle does all the work)."},
    {"geomech", "seed", Type::quantity, D::dimensionless, "1", 0, 2147483647, false, false, "", "Seed of the per-cluster uniform draws of strengths given as [low, high] ranges (the same seed, the same draws)."},
    {"geomech", "failure_round_fraction", Type::quantity, D::dimensionless, "0.5", 0, 1, false, false, "", "mdem with strengths: each failure round fails the clusters whose excess over their criterion is at least this fraction of the round's largest (1: only the worst; 0: all at once), then relaxes (docs/geomech.md \"Progressive failure\")."},
    {"geomech", "failure_round_radius", Type::quantity, D::dimensionless, "0", 0, 1e6, false, false, "", "mdem with strengths: the reach of failure_round_fraction's rule in cluster sizes (mean edge lengths): a cluster is judged against the largest excess within this many of its own sizes, so failure fronts farther apart advance in the same round (0: against the whole model's largest; docs/geomech.md \"Performance of progressive failure\")."},
    {"geomech", "failure_round_tolerance", Type::quantity, D::dimensionless, "10", 1, 1000, false, false, "", "mdem with strengths: failure rounds relax to this multiple of tolerance; once no cluster is past its criterion there, one relaxation to tolerance itself checks again (1: every round to tolerance)."},
    {"geomech", "max_failure_rounds", Type::quantity, D::dimensionless, "1000", 1, 100000, false, false, "", "mdem with strengths: failure rounds per schedule step at most (a step still failing then is reported)."},
    {"geomech", "damping", Type::string, D::dimensionless, "cundall", 0, 0, false, false, "cundall|adaptive|fire", "mdem explicit: Cundall local damping (1.26), adaptive viscous damping (Underwood 1983) or FIRE (Bitzek et al. 2006; the fastest from rest, docs/geomech.md \"Performance\")."},
    {"geomech", "damping_alpha", Type::quantity, D::dimensionless, "0.7", 0, 1, false, true, "", "mdem explicit: Cundall damping factor alpha (1.26)."},
    {"geomech", "tolerance", Type::quantity, D::dimensionless, "1e-7", 0, 0.01, true, false, "", "mdem explicit and particles: convergence when the unbalanced-force ratio (residual over the load) is below this."},
    {"geomech", "max_cycles", Type::quantity, D::dimensionless, "2e6", 1, 1e9, false, false, "", "mdem explicit and particles: cycles before a relaxation that has not converged stops with its residual history."},
    {"mesh", "size_background", Type::quantity, D::length, "200 m", 0, kInf, true, true, "", "mdem: element size far from the reservoirs."},
    {"mesh", "size_reservoir", Type::quantity, D::length, "50 m", 0, kInf, true, true, "", "mdem: element size in the reservoirs (at most size_background)."},
    {"mesh", "growth", Type::quantity, D::dimensionless, "1.2", 1, 3, false, false, "", "mdem: size growth between neighbouring elements away from the reservoirs: h(d) = size_reservoir + (growth - 1) d."},
    {"mesh", "min_angle", Type::quantity, D::dimensionless, "10", 0, 60, true, true, "", "mdem: quality threshold, degrees: a mesh whose smallest angle is below it is refused."},
    {"mesh", "max_triangles", Type::quantity, D::dimensionless, "5e6", 1, 1e8, false, false, "", "mdem: a mesh estimated to need more triangles is refused before meshing (memory)."},
    {"schedule[]", "name", Type::string, D::dimensionless, "", 0, 0, false, false, "", "Label of the monitor step (default monitor_<k>)."},
    {"schedule[]", "dp", Type::quantities, D::pressure, nullptr, -200e6, 200e6, false, false, "", "Reservoir pore-pressure change since the base survey (< 0 depletion, > 0 injection): one value for every compartment, or a list with one per [[reservoirs]] compartment in order."},
    {"schedule[]", "sw", Type::quantity, D::dimensionless, "", 0, 1, false, false, "", "Reservoir water saturation at this step (the reservoir material needs fluid = oil or gas); default: unchanged."},
    {"seismic_grid", "dx", Type::quantity, D::length, "5 m", 0, kInf, true, true, "", "Spacing of the square cells of the velocity model and the FD solver."},
    {"seismic_grid", "depth", Type::quantity, D::length, "", 0, kInf, true, false, "", "Depth of the velocity model (default: section depth)."},
    {"survey", "type", Type::string, D::dimensionless, "zero_offset", 0, 0, false, false, "zero_offset|shots", "zero_offset: the zero-offset section (by survey.method) that the time shifts are measured on; shots: that section and prestack shot gathers of every model besides it (seismic.h5 /step_<k>/shots, SEG-Y shots_<component>_step_<k>.sgy; docs/seismic.md \"Shot gathers\")."},
    {"survey", "f_peak", Type::quantity, D::frequency, "20 Hz", 0, 200, true, false, "", "Peak frequency of the Ricker wavelet."},
    {"survey", "trace_spacing", Type::quantity, D::length, "25 m", 0, kInf, true, true, "", "Distance between traces (a multiple of seismic_grid.dx)."},
    {"survey", "record_length", Type::quantity, D::time, "3 s", 0, 30, true, false, "", "Record length (two-way time)."},
    {"survey", "sample_interval", Type::quantity, D::time, "4 ms", 0, 0.1, true, false, "", "Output sample interval (below 0.15 / f_peak)."},
    {"survey", "method", Type::string, D::dimensionless, "auto", 0, 0, false, false, "auto|fd|convolution", "How sections are modelled: fd = acoustic FD exploding reflector (waveforms: diffractions, multiples, the free surface); convolution = the wavelet convolved with the models' reflectivity along vertical rays, in each model's own time (the fast path, docs/seismic.md); auto = convolution unless the scene needs waveforms (free_surface)."},
    {"survey", "reflectivity", Type::string, D::dimensionless, "zoeppritz", 0, 0, false, false, "zoeppritz|aki_richards|shuey", "convolution: the PP reflection coefficient, exact (Zoeppritz) or linearised (Aki-Richards, Shuey two-term)."},
    {"survey", "angles", Type::quantities, D::angle, "", 0, 1.3962634015954636, false, true, "", "Incidence angles of angle-stack sections (besides zero offset), e.g. [10, 20, 30] degrees, modelled by convolution whatever the method (prestack gathers by the elastic solver: type = \"shots\"); seismic.h5 /step_<k>/angle_<deg>; with them the AVO of avo_horizon (attributes.h5 /step_<k>/avo)."},
    {"survey", "avo_horizon", Type::string, D::dimensionless, "reservoir_top", 0, 0, false, false, "", "With angles: the interface whose AVO intercept and gradient (1.103) are fitted per trace: reservoir_top, reservoir_base or layer_<n>_base (n from 1)."},
    {"survey", "datum", Type::string, D::dimensionless, "sea_level", 0, 0, false, false, "sea_level|ground|fixed", "Where the receivers are as the ground moves: sea_level (marine: receivers at the sea surface, [water] depth above the seabed z = 0; the water thickens by the seabed's subsidence), ground (land: the receivers move with the surface, the ground's own displacement leaves the times) or fixed (receivers fixed at z = 0 in space, the rock at the surface filling the subsidence). t = 0 is the sea surface with a water column (water.depth > 0), else the seabed or the ground (docs/seismic.md \"The datum\")."},
    {"survey", "free_surface", Type::boolean, D::dimensionless, "false", 0, 0, false, false, "", "Free surface (p = 0) at the top of the seismic models instead of an absorbing top: z = 0, or the sea surface with a water column."},
    {"survey", "shot_first", Type::quantity, D::length, "", -kInf, kInf, false, false, "", "shots: x of the first shot (the section's x, 0 at its left edge)."},
    {"survey", "shot_last", Type::quantity, D::length, "", -kInf, kInf, false, false, "", "shots: x of the last shot (default shot_first): shots every shot_spacing from shot_first up to it."},
    {"survey", "shot_spacing", Type::quantity, D::length, "100 m", 0, kInf, true, true, "", "shots: distance between shots."},
    {"survey", "shot_depth", Type::quantity, D::length, "10 m", 0, kInf, false, true, "", "shots: source depth below the models' top (the sea surface with a water column, else z = 0)."},
    {"survey", "receiver_spacing", Type::quantity, D::length, "25 m", 0, kInf, true, true, "", "shots: distance between receivers of a shot (anywhere: interpolated)."},
    {"survey", "offset_min", Type::quantity, D::length, "0 m", -kInf, kInf, false, false, "", "shots: the spread's first signed offset, receiver x - shot x (negative: receivers on the shot's left; a split spread is offset_min = -offset_max)."},
    {"survey", "offset_max", Type::quantity, D::length, "2 km", -kInf, kInf, false, false, "", "shots: the spread's last signed offset (receivers every receiver_spacing from offset_min up to it)."},
    {"survey", "receiver_depth", Type::quantity, D::length, "10 m", 0, kInf, false, true, "", "shots: receiver depth below the models' top (as shot_depth)."},
    {"survey", "solver", Type::string, D::dimensionless, "auto", 0, 0, false, false, "auto|elastic|acoustic", "shots: the wave solver: elastic (P-SV velocity-stress, seismic/elastic_fd.h: converted waves, the AVO of the shear contrast, VTI from an anisotropic unit's c_ij), acoustic (vp, rho only) or auto: elastic when the models carry shear, acoustic otherwise; the run says which and why."},
    {"survey", "order", Type::quantity, D::dimensionless, "4", 2, 8, false, false, "", "shots: spatial order of the elastic solver, 2, 4, 6 or 8 (the acoustic one is 4th order)."},
    {"survey", "source", Type::string, D::dimensionless, "explosive", 0, 0, false, false, "explosive|force_z", "shots: the elastic solver's source, an explosion (moment M0 = w(t), N m/m) or a vertical force (F = w(t), N/m), w the unit-peak Ricker at f_peak centred at 1.5 / f_peak; the acoustic solver's is a volume source q = w(t) in m^2/s."},
    {"survey", "aperture_margin", Type::quantity, D::length, "1 km", 0, kInf, false, true, "", "shots: each shot is modelled on the models' window from its leftmost to its rightmost source or receiver widened by this on each side (clipped to the section), with absorbing layers outside it: scattering from farther out is left out."},
    {"water", "depth", Type::quantity, D::length, "0 m", 0, 11000, false, false, "", "Water depth above the seabed (z = 0), m (datum = sea_level). > 0: the seismic models gain the water column above the seabed (a whole number of seismic_grid.dx cells, rounded, with a warning when it is not), t = 0 is the sea surface, the seabed subsides into the water and its reflection is modelled; 0: t = 0 is the seabed and the water filling the subsidence is a static per trace."},
    {"water", "velocity", Type::quantity, D::velocity, "", 0, kInf, true, true, "", "Sound speed of the sea water; default Batzle & Wang (1992) brine at temperature, salinity and the column's mid-depth pressure (1468 m/s at 5 degC, 3.5 %, shallow water)."},
    {"water", "density", Type::quantity, D::density, "", 0, 25000, true, false, "", "Density of the sea water; default Batzle & Wang (1992) brine as for velocity (1028 kg/m^3 at 5 degC, 3.5 %)."},
    {"water", "temperature", Type::quantity, D::temperature, "5 degC", 273.15, 313.15, false, false, "", "Water temperature for Batzle-Wang (the North Sea's bottom water: 5-8 degC)."},
    {"water", "salinity", Type::quantity, D::dimensionless, "0.035", 0, 0.1, false, false, "", "Water NaCl mass fraction for Batzle-Wang (sea water: 0.035)."},
    {"water", "seabed_reflection", Type::boolean, D::dimensionless, "true", 0, 0, false, false, "", "water.depth > 0: model the seabed's reflection (FD and convolution); false mutes the interfaces from the sea surface to one cell below the deepest seabed of any step (a cell-sized window: rock reflectors there are muted too)."},
    {"timeshift", "method", Type::string, D::dimensionless, "dw", 0, 0, false, false, "dw|xcorr", "Time-shift estimator: dw = dynamic warping (Hale 2013; smooth in time with bounded strain, cannot skip a cycle), xcorr = windowed normalised cross-correlation (Hann window per sample). `fourd timeshift --method` picks the same."},
    {"timeshift", "window", Type::quantity, D::time, "100 ms", 0, kInf, true, true, "", "Cross-correlation window length (xcorr), and the Hann window of the quality (the local correlation of base and aligned monitor) for both methods."},
    {"timeshift", "max_shift", Type::quantity, D::time, "20 ms", 0, kInf, true, true, "", "Largest time shift searched (at least two samples; xcorr: below half the window)."},
    {"timeshift", "min_correlation", Type::quantity, D::dimensionless, "0.9", -1, 1, false, true, "", "xcorr: windows whose peak normalised correlation is lower are unreliable and filled by interpolation along the trace."},
    {"timeshift", "max_strain", Type::quantity, D::dimensionless, "0.25", 0, 1, true, false, "", "dw: largest time strain |d(dt)/dt| the warping path may have."},
    {"timeshift", "smoothing", Type::quantity, D::time, "100 ms", 0, kInf, false, true, "", "dw: half-width of the triangle window that smooths the alignment errors along time (averages noise; gives sub-sample shifts)."},
    {"timeshift", "lateral_smoothing", Type::quantity, D::dimensionless, "3", 0, 1000, false, false, "", "dw: half-width, in traces (an integer), of the triangle window that averages alignment errors across neighbouring traces."},
    {"timeshift", "min_quality", Type::quantity, D::dimensionless, "0.5", -1, 1, false, true, "", "Estimates whose quality (correlation of base and aligned monitor) is lower are undetermined and interpolated in time between the determined ones, as are silent windows, the flanks of events and the quiet between them (docs/seismic.md)."},
    {"timeshift", "strain_smoothing", Type::quantity, D::time, "20 ms", 0, kInf, false, true, "", "Half-width of the triangle smoothing of dt before the time strain d(dt)/dt is differenced."},
    {"compare", "field", Type::string, D::dimensionless, nullptr, 0, 0, false, false, "", "A field section to compare the synthetic with (fourd compare): a SEG-Y file, an HDF5 file (with dataset) or a picture (with the png_ keys); relative to the scene's folder."},
    {"compare", "what", Type::string, D::dimensionless, "timeshift", 0, 0, false, false, "timeshift|timestrain|monitor|difference", "The synthetic compared: the last step's measured time shift or time strain, its monitor section, or monitor minus base."},
    {"compare", "dataset", Type::string, D::dimensionless, "/step_1/timeshift", 0, 0, false, false, "", "HDF5 dataset of the field (an .h5 field)."},
    {"compare", "field_scale", Type::quantity, D::dimensionless, "1", -kInf, kInf, false, false, "", "Multiplies the field's values into the synthetic's units (e.g. 1e-3 for a field time shift in ms)."},
    {"compare", "align", Type::boolean, D::dimensionless, "false", 0, 0, false, false, "", "Bulk alignment: a constant time shift (and max_trace_lag traces) of the synthetic for the best correlation."},
    {"compare", "max_time_shift", Type::quantity, D::time, "50 ms", 0, kInf, false, false, "", "Largest bulk time shift."},
    {"compare", "max_trace_lag", Type::quantity, D::dimensionless, "0", 0, 1000, false, false, "", "Largest bulk lateral shift, traces (an integer)."},
    {"compare", "t_min", Type::quantity, D::time, "", -kInf, kInf, false, false, "", "Window compared: earliest time (default: all)."},
    {"compare", "t_max", Type::quantity, D::time, "", -kInf, kInf, false, false, "", "Window compared: latest time."},
    {"compare", "x_min", Type::quantity, D::length, "", -kInf, kInf, false, false, "", "Window compared: leftmost x."},
    {"compare", "x_max", Type::quantity, D::length, "", -kInf, kInf, false, false, "", "Window compared: rightmost x."},
    {"compare", "png_box", Type::quantities, D::dimensionless, "", 0, 1e6, false, false, "", "Picture field: the data area in pixels, [left, top, right, bottom]."},
    {"compare", "png_colorbar", Type::quantities, D::dimensionless, "", 0, 1e6, false, false, "", "Picture field: the colour bar in pixels, [left, top, right, bottom]."},
    {"compare", "png_range", Type::quantities, D::dimensionless, "", -kInf, kInf, false, false, "", "Picture field: [value at the bar's bottom or left end, value at its top or right end], in the picture's units (then field_scale)."},
    {"compare", "png_x_left", Type::quantity, D::length, "", -kInf, kInf, false, false, "", "Picture field: x of the data area's left edge."},
    {"compare", "png_x_right", Type::quantity, D::length, "", -kInf, kInf, false, false, "", "Picture field: x of its right edge."},
    {"compare", "png_top", Type::quantity, D::time, "", -kInf, kInf, false, false, "", "Picture field: time of its top edge."},
    {"compare", "png_bottom", Type::quantity, D::time, "", -kInf, kInf, false, false, "", "Picture field: time of its bottom edge."},
    {"outputs", "seismic", Type::boolean, D::dimensionless, "true", 0, 0, false, false, "", "Model base and monitor zero-offset sections."},
    {"outputs", "timeshift", Type::boolean, D::dimensionless, "true", 0, 0, false, false, "", "Compute 4D attributes (time shift); needs seismic."},
    {"outputs", "segy", Type::boolean, D::dimensionless, "true", 0, 0, false, false, "", "Write every section as SEG-Y rev 1."},
    {"outputs", "png", Type::boolean, D::dimensionless, "true", 0, 0, false, false, "", "Render PNG pictures."},
    {"outputs", "report", Type::boolean, D::dimensionless, "true", 0, 0, false, false, "", "Write report.html (needs png)."},
};

const char* kTables[] = {"section", "grid", "materials", "layers", "units", "faults", "reservoir", "reservoirs",
                         "geomech", "mesh", "schedule", "seismic_grid", "survey", "water", "timeshift", "compare", "outputs"};

using Reader = schema::Reader;

// Keys that moved: survey.water_* went to [water].
std::string moved_key_hint(const Reader& r, const std::string& table, const std::string& key) {
  if (table == "survey" && key.rfind("water_", 0) == 0 && r.find("water", key.substr(6)))
    return fmt::format("moved to [water] {} (the water column's table)", key.substr(6));
  return "";
}
Reader scene_reader(const std::string& file) { return Reader(file, std::begin(kSchema), std::end(kSchema), moved_key_hint); }

double horizon_depth_impl(const std::vector<Point>& h, double x) { return geomech::horizon_depth_at(h, x); }

double polygon_area(const std::vector<Point>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point& u = p[i];
    const Point& w = p[(i + 1) % p.size()];
    a += u[0] * w[1] - w[0] * u[1];
  }
  return 0.5 * a;
}

// Checks between keys of a scene whose keys are each valid: the reporting grid, the seismic
// model and the survey against the reservoirs, the time-shift window against the record.
void cross_checks(const Scene& sc, Reader& r) {
  struct Extent {
    double x0, x1, z0, z1;
  };
  // Grid sizes: at most 1e7 cells along an axis (beyond it the counts overflow and nothing
  // would fit in memory anyway; the memory estimate refuses long before).
  const double model_depth0 = sc.seismic_grid.depth > 0 ? sc.seismic_grid.depth : sc.depth;
  for (const auto& [key, n] : std::vector<std::pair<const char*, double>>{
           {"grid.dx", sc.width / sc.grid_dx}, {"grid.dz", sc.depth / sc.grid_dz},
           {"seismic_grid.dx", std::max(sc.width, model_depth0) / sc.seismic_grid.dx}})
    if (!(n <= 1e7)) {
      r.problem(r.line(key), key, fmt::format("gives {:.3g} cells along the section: at most 1e7", n));
      return;
    }
  std::vector<Extent> ext;
  for (const auto& res : sc.reservoirs) {
    Extent e{kInf, -kInf, kInf, -kInf};
    for (const Point& p : res.polygon) {
      e.x0 = std::min(e.x0, p[0]);
      e.x1 = std::max(e.x1, p[0]);
      e.z0 = std::min(e.z0, p[1]);
      e.z1 = std::max(e.z1, p[1]);
    }
    ext.push_back(e);
  }
  // Reporting grid: each compartment spans at least two columns and two rows, so that it
  // has nodes inside and its compaction profile has points.
  for (std::size_t i = 0; i < ext.size(); ++i) {
    const std::string name = sc.reservoirs[i].name;
    if (sc.grid_dx > 0.5 * (ext[i].x1 - ext[i].x0))
      r.problem(r.line("grid.dx"), "grid.dx", fmt::format("= {:g} m: reservoir {} is {:g} m wide; the reporting grid needs dx <= {:g} m "
                                          "(two columns across it)", sc.grid_dx, name, ext[i].x1 - ext[i].x0,
                                          0.5 * (ext[i].x1 - ext[i].x0)));
    if (sc.grid_dz > 0.5 * (ext[i].z1 - ext[i].z0))
      r.problem(r.line("grid.dz"), "grid.dz", fmt::format("= {:g} m: reservoir {} is {:g} m thick; the reporting grid needs dz <= {:g} m "
                                          "(two rows through it)", sc.grid_dz, name, ext[i].z1 - ext[i].z0,
                                          0.5 * (ext[i].z1 - ext[i].z0)));
  }
  if (!sc.outputs.seismic) return;
  const Survey& sv = sc.survey;
  const double model_depth = sc.seismic_grid.depth > 0 ? sc.seismic_grid.depth : sc.depth;
  double deepest = 0, narrowest = kInf;
  std::size_t i_deep = 0, i_narrow = 0;
  for (std::size_t i = 0; i < ext.size(); ++i) {
    if (ext[i].z1 > deepest) deepest = ext[i].z1, i_deep = i;
    if (ext[i].x1 - ext[i].x0 < narrowest) narrowest = ext[i].x1 - ext[i].x0, i_narrow = i;
  }
  if (!ext.empty() && model_depth < deepest)
    r.problem(r.line("seismic_grid.depth"), "seismic_grid.depth",
              fmt::format("= {:g} m: the velocity model stops above the base of reservoir {} at {:g} m; use at least "
                          "{:g} m", model_depth, sc.reservoirs[i_deep].name, deepest, deepest));
  if (sv.trace_spacing > 0.25 * sc.width)
    r.problem(r.line("survey.trace_spacing"), "survey.trace_spacing", fmt::format("= {:g} m: must be at most width / 4 = {:g} m (four traces "
                                                     "across the section)", sv.trace_spacing, 0.25 * sc.width));
  else if (!ext.empty() && sv.trace_spacing > 0.5 * narrowest)
    r.problem(r.line("survey.trace_spacing"), "survey.trace_spacing",
              fmt::format("= {:g} m: reservoir {} is {:g} m wide; at most {:g} m puts two traces over it",
                          sv.trace_spacing, sc.reservoirs[i_narrow].name, narrowest, 0.5 * narrowest));
  if (sv.type == "shots") {
    // Every receiver of every shot inside the section, the depths inside the models (below the
    // models' top: the sea surface with a water column).
    // The solvers take sources and receivers on the models' cell centres (apps/model_builder.h
    // seismic_grid): x in [dx/2, (nx - 1/2) dx], depths below the top in [dx/2, (nz - 1/2) dx].
    const Shots& sh = sv.shots;
    const Grid2D sg = apps::seismic_grid(sc);
    const double x_lo = sg.x0 - 1e-9, x_hi = sg.x(sg.nx - 1) + 1e-9;
    const std::vector<double> xs = sh.shot_x(), h = sh.offsets();
    if (!xs.empty() && !h.empty()) {
      const double lo = std::min(xs.front(), xs.front() + h.front()), hi = std::max(xs.back(), xs.back() + h.back());
      if (lo < x_lo || hi > x_hi)
        r.problem(r.line(lo < x_lo ? "survey.shot_first" : "survey.shot_last"), lo < x_lo ? "survey.shot_first" : "survey.shot_last",
                  fmt::format("= {:g} m: with offsets [{:g}, {:g}] m the spread reaches x = {:g} m, outside the models' cell centres "
                              "[{:g}, {:g}] m (the section [0, {:g}] m)",
                              lo < x_lo ? sh.first : xs.back(), sh.offset_min, sh.offset_max, lo < x_lo ? lo : hi, sg.x0, sg.x(sg.nx - 1),
                              sc.width));
    }
    // Attenuation is isotropic: not with the anisotropic units' c_ij.
    bool q = false, aniso = false;
    std::string aniso_name;
    for (const auto& [name, m] : sc.materials) {
      q = q || std::isfinite(m.qp) || std::isfinite(m.qs);
      if (m.crack_model == "hudson" || m.crack_model == "linear_slip" || m.stress_model == "walton_anisotropic" ||
          m.stress_model == "dem_contacts")
        aniso = true, aniso_name = name;
    }
    if (q && aniso)
      r.problem(r.line("survey.type"), "survey.type",
                fmt::format("= \"shots\" with qp or qs and the anisotropic material {}: the elastic solver attenuates isotropic media only; "
                            "drop the Q or the anisotropy", aniso_name));
    const double top_depth = sg.nz * sg.dz;
    for (const char* key : {"shot_depth", "receiver_depth"}) {
      const double d = std::string(key) == "shot_depth" ? sh.depth : sh.receiver_depth;
      if (d > top_depth - 0.5 * sc.seismic_grid.dx + 1e-9 || d < 0.5 * sc.seismic_grid.dx - 1e-9)
        r.problem(r.line(std::string("survey.") + key), std::string("survey.") + key,
                  fmt::format("= {:g} m: must lie on the models' cell centres, {:g} to {:g} m below their top (half a seismic cell "
                              "inside)", d, 0.5 * sc.seismic_grid.dx, top_depth - 0.5 * sc.seismic_grid.dx));
    }
  }
  const double n_samples = sv.record_length / sv.sample_interval;
  if (n_samples < 16)
    r.problem(r.line("survey.record_length"), "survey.record_length",
              fmt::format("= {:g} s with sample_interval = {:g} s gives {:.0f} samples: need at least 16", sv.record_length,
                          sv.sample_interval, std::floor(n_samples)));
  // Two-way vertical time to the deepest reservoir's base above its centre, plus the wavelet
  // (a Ricker of peak f lasts about 1.5 / f on each side of its peak).
  if (!ext.empty() && sv.f_peak > 0) {
    const double xc = 0.5 * (ext[i_deep].x0 + ext[i_deep].x1);
    const geomech::GeomechInputs in = apps::engine_inputs(sc);
    double twt = 0;
    const int n = 2000;
    const double dz = deepest / n;
    for (int k = 0; k < n; ++k) {
      const int m = geomech::classify(in.geometry, xc, (k + 0.5) * dz).material;
      twt += 2 * dz / sc.materials.at(in.materials.at(m).name).vp;
    }
    const double needed = twt + 1.5 / sv.f_peak;
    if (sv.record_length < needed)
      r.problem(r.line("survey.record_length"), "survey.record_length",
                fmt::format("= {:g} s ends before the reflection from the base of reservoir {} (two-way time {:.3g} s "
                            "at x = {:g} m, plus 1.5 / f_peak for the wavelet): use at least {:.3g} s",
                            sv.record_length, sc.reservoirs[i_deep].name, twt, xc, needed));
  }
  if (!sc.outputs.timeshift) return;
  const Timeshift& ts = sc.timeshift;
  if (ts.window > sv.record_length)
    r.problem(r.line("timeshift.window"), "timeshift.window", fmt::format("= {:g} s: longer than survey.record_length = {:g} s", ts.window,
                                                 sv.record_length));
  if (ts.window < 4 * sv.sample_interval)
    r.problem(r.line("timeshift.window"), "timeshift.window", fmt::format("= {:g} s: needs at least 4 samples of {:g} s", ts.window,
                                                 sv.sample_interval));
  if (std::lround(ts.max_shift / sv.sample_interval) < 2)
    r.problem(r.line("timeshift.max_shift"), "timeshift.max_shift",
              fmt::format("= {:g} s: must be at least two samples of {:g} s (>= {:g} s)", ts.max_shift, sv.sample_interval,
                          2 * sv.sample_interval));
  if (ts.method == "xcorr" && !(ts.max_shift < 0.5 * ts.window))
    r.problem(r.line("timeshift.max_shift"), "timeshift.max_shift",
              fmt::format("= {:g} s: must be below half the correlation window ({:g} s); a lag that large correlates "
                          "a window with a different part of the trace", ts.max_shift, 0.5 * ts.window));
  if (ts.method == "dw" && !(ts.max_shift < 0.5 * sv.record_length))
    r.problem(r.line("timeshift.max_shift"), "timeshift.max_shift",
              fmt::format("= {:g} s: must be below half the record length ({:g} s)", ts.max_shift, 0.5 * sv.record_length));
  if (ts.smoothing > sv.record_length)
    r.problem(r.line("timeshift.smoothing"), "timeshift.smoothing",
              fmt::format("= {:g} s: longer than survey.record_length = {:g} s", ts.smoothing, sv.record_length));
  if (ts.strain_smoothing > sv.record_length)
    r.problem(r.line("timeshift.strain_smoothing"), "timeshift.strain_smoothing",
              fmt::format("= {:g} s: longer than survey.record_length = {:g} s", ts.strain_smoothing, sv.record_length));
}

Scene parse(const std::string& path, Reader& r, const std::string* text = nullptr) {
  Scene sc;
  sc.path = path;
  const std::optional<toml::table> parsed = schema::parse_toml(path, r, text, "scene");
  if (!parsed) return sc;
  const toml::table& root = *parsed;
  schema::check_tables(root, r, std::vector<std::string>(std::begin(kTables), std::end(kTables)));

  auto table_of = [&](const std::string& name, bool required) -> const toml::table* {
    const toml::node* n = root.get(name);
    if (!n) {
      if (required) r.problem(0, "[" + name + "]", "is missing: the scene needs this table");
      return nullptr;
    }
    if (!n->is_table()) {
      r.problem(line_of(*n), name, "must be a table [" + name + "]");
      return nullptr;
    }
    return n->as_table();
  };
  auto values = [&](const std::string& name, bool required) {
    static const toml::table empty;
    const toml::table* t = table_of(name, required);
    if (!t && required) {
      // The missing table is reported; its keys take their defaults (so that later checks
      // read values, not absent entries) without a "missing" line per key.
      const std::size_t n = r.problems().size();
      Values v = r.read(empty, name, name, 0);
      r.problems().resize(n);
      return v;
    }
    return r.read(t ? *t : empty, name, name, t ? line_of(*t) : 0);
  };
  auto num = [](const Values& v, const char* k, double fallback = 0.0) {
    auto it = v.find(k);
    return it == v.end() ? fallback : it->second.num;
  };
  auto has = [](const Values& v, const char* k) { return v.count(k) > 0; };

  const Values section = values("section", true);
  sc.width = num(section, "width");
  sc.depth = num(section, "depth");
  const Values grid = values("grid", false);
  sc.grid_dx = num(grid, "dx");
  sc.grid_dz = num(grid, "dz");

  // materials
  if (const toml::table* mats = table_of("materials", true)) {
    for (auto&& [k, node] : *mats) {
      const std::string name(k.str());
      if (!node.is_table()) {
        r.problem(line_of(node), "materials." + name, "must be a table [materials." + name + "]");
        continue;
      }
      const Values v = r.read(*node.as_table(), "materials.*", "materials." + name, line_of(node));
      Material m;
      m.name = name;
      m.vp = num(v, "vp");
      m.vs = num(v, "vs");
      m.rho = num(v, "rho");
      m.r_factor = num(v, "r_factor", 5.0);
      m.stress_model = v.count("stress_model") ? v.at("stress_model").text : "auto";
      m.fluid = v.count("fluid") ? v.at("fluid").text : "none";
      m.macbeth_E = num(v, "macbeth_E");
      m.macbeth_P = num(v, "macbeth_P");
      m.porosity = num(v, "porosity");
      m.K_min = num(v, "K_min");
      m.temperature = num(v, "temperature", 333.15);
      m.salinity = num(v, "salinity", 0.035);
      m.oil_rho0 = num(v, "oil_rho0", 850.0);
      if (has(v, "gor")) m.gor = num(v, "gor");
      m.gas_gravity = num(v, "gas_gravity", 0.6);
      m.sw = num(v, "sw", 0.0);
      m.fluid_mixing = v.count("fluid_mixing") ? v.at("fluid_mixing").text : "wood";
      m.brie_exponent = num(v, "brie_exponent", 3.0);
      m.G_min = num(v, "G_min");
      m.coordination = num(v, "coordination", 9.0);
      m.walton_limit = v.count("walton_limit") ? v.at("walton_limit").text : "rough";
      if (m.stress_model == "walton_anisotropic" && (!has(v, "K_min") || !has(v, "G_min") || !has(v, "porosity")))
        r.problem(line_of(node), "materials." + name + ".stress_model",
                  "= \"walton_anisotropic\": needs K_min, G_min and porosity (the grains and the pack)");
      if (m.stress_model == "dem_contacts" && (!has(v, "K_min") || !has(v, "G_min")))
        r.problem(line_of(node), "materials." + name + ".stress_model",
                  "= \"dem_contacts\": needs K_min and G_min (the grains' Hertz-Mindlin contacts, (3.49)-(3.52))");
      if (m.stress_model == "dem_contacts" && m.fluid != "none")
        r.problem(line_of(node), "materials." + name + ".fluid",
                  fmt::format("= \"{}\": fluid substitution of the DEM contacts' anisotropic frame (dem_contacts) is not supported; use fluid = \"none\"", m.fluid));
      if (m.stress_model == "dem_contacts" && m.crack_model != "none")
        r.problem(line_of(node), "materials." + name + ".crack_model",
                  fmt::format("= \"{}\": cracks on the DEM contacts' frame (dem_contacts) are not supported: broken bonds already soften it", m.crack_model));
      if (m.stress_model == "walton_anisotropic" && m.fluid != "none")
        r.problem(line_of(node), "materials." + name + ".fluid",
                  fmt::format("= \"{}\": fluid substitution of an anisotropic (walton_anisotropic) frame is not supported; use fluid = \"none\"", m.fluid));
      m.crack_model = v.count("crack_model") ? v.at("crack_model").text : "none";
      if (m.crack_model != "none" && m.fluid != "none")
        r.problem(line_of(node), "materials." + name + ".crack_model",
                  fmt::format("= \"{}\" with fluid = \"{}\": the crack models are dry (fluid-filled cracks barely soften K); "
                              "use fluid = \"none\" with cracks", m.crack_model, m.fluid));
      if (m.stress_model == "walton_anisotropic" && m.crack_model != "none")
        r.problem(line_of(node), "materials." + name + ".crack_model",
                  fmt::format("= \"{}\": cracks on an anisotropic (walton_anisotropic) frame are not supported", m.crack_model));
      m.crack_aspect_ratio = num(v, "crack_aspect_ratio", 1e-3);
      m.crack_window = num(v, "crack_window", 0.0);
      m.crack_normal = v.count("crack_normal") ? v.at("crack_normal").text : "x3";
      if (has(v, "qp")) m.qp = num(v, "qp");
      if (has(v, "qs")) m.qs = num(v, "qs");
      if (has(v, "E")) m.E = num(v, "E");
      if (has(v, "nu")) m.nu = num(v, "nu");
      if (has(v, "static_moduli")) m.static_moduli = v.at("static_moduli").text;
      if (m.static_moduli == "horsrud" && m.E)
        r.problem(v.at("E").line, "materials." + name + ".E", "given with static_moduli = \"horsrud\": give one or the other");
      if (has(v, "biot")) m.biot = num(v, "biot");
      // Strengths: one value, or a [low, high] range drawn per cluster.
      auto strength = [&](const char* key) -> std::optional<std::array<double, 2>> {
        if (!has(v, key)) return std::nullopt;
        const auto& pts = v.at(key).points;
        if (pts.size() > 2 || (pts.size() == 2 && pts[1][0] < pts[0][0])) {
          r.problem(v.at(key).line, "materials." + name + "." + key,
                    fmt::format("has {} values: give one, or [low, high] with low <= high", pts.size()));
          return std::nullopt;
        }
        return std::array<double, 2>{pts.front()[0], pts.back()[0]};
      };
      m.ks_kn_ratio = num(v, "ks_kn_ratio", 0.5);
      m.cohesion = strength("cohesion");
      m.friction_angle = strength("friction_angle");
      m.tensile_strength = strength("tensile_strength");
      if (m.cohesion.has_value() != m.friction_angle.has_value())
        r.problem(line_of(node), "materials." + name + (m.cohesion ? ".cohesion" : ".friction_angle"),
                  "is given without " + std::string(m.cohesion ? "friction_angle" : "cohesion") +
                      ": Mohr-Coulomb needs both (tensile_strength is optional, default 0)");
      m.bond_tensile_strength = strength("bond_tensile_strength");
      m.bond_shear_strength = strength("bond_shear_strength");
      if (has(v, "contact_friction")) m.contact_friction = num(v, "contact_friction", 0.0);
      if (m.bond_tensile_strength.has_value() != m.bond_shear_strength.has_value())
        r.problem(line_of(node), "materials." + name + (m.bond_tensile_strength ? ".bond_tensile_strength" : ".bond_shear_strength"),
                  "is given without " + std::string(m.bond_tensile_strength ? "bond_shear_strength" : "bond_tensile_strength") +
                      ": a parallel bond needs both (fourd calibrate writes the two)");
      if (m.tensile_strength && !m.cohesion)
        r.problem(line_of(node), "materials." + name + ".tensile_strength",
                  "is given without cohesion and friction_angle: the tension cut-off bounds a Mohr-Coulomb envelope");
      if (m.fluid_mixing == "brie" && m.fluid != "gas")
        r.problem(line_of(node), "materials." + name + ".fluid_mixing", "= \"brie\": Brie mixing is for gas (fluid = \"gas\")");
      const int line = line_of(node);
      if (m.stress_model == "macbeth" && (!has(v, "macbeth_E") || !has(v, "macbeth_P")))
        r.problem(line, "materials." + name + ".stress_model",
                  "= \"macbeth\": needs macbeth_E and macbeth_P (MacBeth 2004 parameters)");
      if (m.fluid != "none" && (!has(v, "porosity") || !has(v, "K_min")))
        r.problem(line, "materials." + name + ".fluid",
                  fmt::format("= \"{}\": fluid substitution needs porosity and K_min", m.fluid));
      if (has(v, "vp") && has(v, "vs") && !(m.vs < m.vp / std::sqrt(4.0 / 3.0))) {
        r.problem(v.at("vs").line, "materials." + name + ".vs",
                  fmt::format("= {:g} m/s: must be below vp / sqrt(4/3) = {:g} m/s (bulk modulus > 0)",
                              m.vs, m.vp / std::sqrt(4.0 / 3.0)));
      }
      sc.materials[name] = m;
    }
    if (mats->empty()) r.problem(line_of(*mats), "[materials]", "is empty: define at least one [materials.NAME]");
  }
  auto check_material = [&](const Value& v, const std::string& key) {
    if (v.text.empty() || sc.materials.count(v.text)) return;
    std::string names;
    for (const auto& [n, m] : sc.materials) names += (names.empty() ? "" : ", ") + n;
    r.problem(v.line, key, fmt::format("= \"{}\": no such material (defined: {})", v.text, names));
  };
  auto check_inside = [&](const std::vector<Point>& pts, const std::string& key, int line) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Point& p = pts[i];
      if (p[0] < 0 || p[0] > sc.width || p[1] < 0 || p[1] > sc.depth) {
        r.problem(line, fmt::format("{}[{}]", key, i),
                  fmt::format("= [{:g}, {:g}] m: must lie inside the section, x in [0, {:g}] m, z in [0, {:g}] m",
                              p[0], p[1], sc.width, sc.depth));
      }
    }
  };

  // layers
  const toml::node* layers_node = root.get("layers");
  if (!layers_node || !layers_node->is_array_of_tables()) {
    r.problem(layers_node ? line_of(*layers_node) : 0, "[[layers]]",
              "is missing: the scene needs at least one [[layers]] table");
  } else {
    const toml::array& arr = *layers_node->as_array();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string prefix = fmt::format("layers[{}]", i);
      const Values v = r.read(*arr[i].as_table(), "layers[]", prefix, line_of(arr[i]));
      Layer l;
      if (has(v, "material")) {
        l.material = v.at("material").text;
        check_material(v.at("material"), prefix + ".material");
      }
      if (has(v, "base")) {
        l.base = v.at("base").points;
        check_inside(l.base, prefix + ".base", v.at("base").line);
        for (std::size_t j = 1; j < l.base.size(); ++j) {
          if (!(l.base[j][0] > l.base[j - 1][0])) {
            r.problem(v.at("base").line, prefix + ".base",
                      "points must have increasing x");
            break;
          }
        }
        if (l.base.empty()) r.problem(v.at("base").line, prefix + ".base", "= []: needs at least one point");
      } else if (i + 1 < arr.size() && !arr[i].as_table()->get("base")) {  // (a bad base is reported already)
        r.problem(line_of(arr[i]), prefix + ".base", "is missing: only the last layer may omit its base");
      } else {
        l.base = {{0.0, sc.depth}};
      }
      sc.layers.push_back(l);
    }
    // horizons must not cross, and the last must reach the section depth
    for (std::size_t i = 1; i < sc.layers.size(); ++i) {
      if (sc.layers[i].base.empty() || sc.layers[i - 1].base.empty()) continue;
      for (int s = 0; s <= 100; ++s) {
        const double x = sc.width * s / 100.0;
        if (horizon_depth_impl(sc.layers[i].base, x) < horizon_depth_impl(sc.layers[i - 1].base, x) - 1e-9) {
          r.problem(line_of(arr[i]), fmt::format("layers[{}].base", i),
                    fmt::format("at x = {:g} m is above the base of layers[{}]: layers go top down and must not cross", x, i - 1));
          break;
        }
      }
    }
    if (!sc.layers.empty() && !sc.layers.back().base.empty()) {
      for (int s = 0; s <= 100; ++s) {
        const double x = sc.width * s / 100.0;
        if (horizon_depth_impl(sc.layers.back().base, x) < sc.depth - 1e-6) {
          r.problem(line_of(arr[arr.size() - 1]), fmt::format("layers[{}].base", arr.size() - 1),
                    fmt::format("at x = {:g} m is above the section depth {:g} m: the last layer must reach the bottom (omit its base)", x, sc.depth));
          break;
        }
      }
    }
  }

  // An optional array of tables [[name]]: each entry read against the schema's "name[]" keys.
  auto each_entry = [&](const char* name, auto&& parse) {
    const toml::node* node = root.get(name);
    if (!node) return;
    if (!node->is_array_of_tables()) {
      r.problem(line_of(*node), name, fmt::format("must be an array of tables [[{}]]", name));
      return;
    }
    const toml::array& arr = *node->as_array();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string prefix = fmt::format("{}[{}]", name, i);
      parse(r.read(*arr[i].as_table(), std::string(name) + "[]", prefix, line_of(arr[i])), prefix, line_of(arr[i]));
    }
  };

  // units
  each_entry("units", [&](const Values& v, const std::string& prefix, int) {
    PolygonUnit u;
    if (has(v, "material")) {
      u.material = v.at("material").text;
      check_material(v.at("material"), prefix + ".material");
    }
    if (has(v, "polygon")) {
      u.polygon = v.at("polygon").points;
      check_inside(u.polygon, prefix + ".polygon", v.at("polygon").line);
      if (u.polygon.size() < 3)
        r.problem(v.at("polygon").line, prefix + ".polygon",
                  fmt::format("has {} vertices: a polygon needs at least 3", u.polygon.size()));
    }
    sc.units.push_back(u);
  });

  // faults
  each_entry("faults", [&](const Values& v, const std::string& prefix, int entry_line) {
    Fault f;
    if (has(v, "name")) f.name = v.at("name").text;
    if (has(v, "points")) {
      f.points = v.at("points").points;
      check_inside(f.points, prefix + ".points", v.at("points").line);
      if (f.points.size() < 2)
        r.problem(v.at("points").line, prefix + ".points", fmt::format("has {} point(s): a fault needs at least 2", f.points.size()));
    }
    f.friction_angle = num(v, "friction_angle");
    f.sliding = v.at("state").text == "sliding";
    f.from_step = static_cast<int>(num(v, "from_step"));
    if (has(v, "normal_stiffness")) f.normal_stiffness = num(v, "normal_stiffness");
    if (has(v, "shear_stiffness")) f.shear_stiffness = num(v, "shear_stiffness");
    if (has(v, "reduced_friction_angle") != has(v, "reduced_from_step")) {
      r.problem(entry_line, prefix + (has(v, "reduced_friction_angle") ? ".reduced_from_step" : ".reduced_friction_angle"),
                "is missing: a friction trigger needs both reduced_friction_angle and reduced_from_step");
    } else if (has(v, "reduced_friction_angle")) {
      f.reduced_friction_angle = num(v, "reduced_friction_angle");
      f.reduced_from_step = static_cast<int>(num(v, "reduced_from_step"));
      if (!f.sliding)
        r.problem(v.at("reduced_from_step").line, prefix + ".reduced_from_step", "is given for a locked fault: set state = \"sliding\"");
      else if (f.reduced_from_step < f.from_step)
        r.problem(v.at("reduced_from_step").line, prefix + ".reduced_from_step",
                  fmt::format("= {}: before from_step = {} the fault does not slide; allowed: from_step to the last step", f.reduced_from_step,
                              f.from_step));
    }
    for (const Fault& g : sc.faults)
      if (g.name == f.name) r.problem(entry_line, prefix + ".name", fmt::format("= \"{}\": two faults have this name", f.name));
    sc.faults.push_back(f);
  });

  // reservoir compartments: [reservoir] or [[reservoirs]] (each entry takes [reservoir]'s keys)
  auto parse_reservoir = [&](const toml::table& t, const std::string& prefix, std::size_t index) {
    Reservoir res;
    const Values v = r.read(t, "reservoir", prefix, line_of(t));
    res.name = has(v, "name") ? v.at("name").text : fmt::format("reservoir_{}", index);
    if (has(v, "material")) {
      res.material = v.at("material").text;
      check_material(v.at("material"), prefix + ".material");
    }
    const bool rect = has(v, "x_left") || has(v, "x_right") || has(v, "top") || has(v, "bottom");
    const bool ellipse = has(v, "centre") || has(v, "semi_axes");
    const int forms = int(has(v, "polygon")) + int(rect) + int(ellipse);
    std::string shape = has(v, "shape") ? v.at("shape").text : has(v, "polygon") ? "polygon" : rect ? "rectangle" : ellipse ? "ellipse" : "";
    if (forms > 1) {
      r.problem(line_of(t), "[" + prefix + "]", "gives keys of more than one form (polygon, rectangle x_left/x_right/top/bottom, ellipse centre/semi_axes): use one");
    } else if (shape == "polygon") {
      if (!has(v, "polygon")) {
        r.problem(line_of(t), prefix + ".polygon", "is missing: shape = \"polygon\" needs polygon = [[x, z], ...]");
      } else {
        res.polygon = v.at("polygon").points;
        if (res.polygon.size() < 3)
          r.problem(v.at("polygon").line, prefix + ".polygon",
                    fmt::format("has {} vertices: a polygon needs at least 3", res.polygon.size()));
      }
    } else if (shape == "rectangle") {
      bool complete = true;
      for (const char* k : {"x_left", "x_right", "top", "bottom"}) {
        if (!has(v, k)) {
          r.problem(line_of(t), prefix + "." + k, "is missing: the rectangle form needs x_left, x_right, top, bottom");
          complete = false;
        }
      }
      if (complete) {
        const double xl = num(v, "x_left"), xr = num(v, "x_right"), top = num(v, "top"), bot = num(v, "bottom");
        if (!(xr > xl)) r.problem(v.at("x_right").line, prefix + ".x_right", fmt::format("= {:g} m: must exceed x_left = {:g} m", xr, xl));
        if (!(bot > top)) r.problem(v.at("bottom").line, prefix + ".bottom", fmt::format("= {:g} m: must be deeper than top = {:g} m", bot, top));
        res.polygon = {{xl, top}, {xr, top}, {xr, bot}, {xl, bot}};
      }
    } else if (shape == "ellipse") {
      if (!has(v, "centre") || !has(v, "semi_axes")) {
        r.problem(line_of(t), prefix + (has(v, "centre") ? ".semi_axes" : ".centre"), "is missing: the ellipse form needs centre and semi_axes");
      } else {
        const Point c = v.at("centre").points[0], a = v.at("semi_axes").points[0];
        const geomech::Polygon e = geomech::ellipse_polygon({c[0], c[1]}, a[0], a[1], 0.01 * std::min(a[0], a[1]));
        for (const auto& q : e.vertices) res.polygon.push_back({q[0], q[1]});
      }
    } else {
      r.problem(line_of(t), "[" + prefix + "]", "has no geometry: give polygon = [[x, z], ...], or x_left, x_right, top, bottom, or centre and semi_axes");
    }
    if (!res.polygon.empty()) {
      check_inside(res.polygon, prefix + ".polygon", line_of(t));
      for (const Point& q : res.polygon) {
        if (!(q[1] > 0)) {
          r.problem(line_of(t), prefix, fmt::format("vertex z = {:g} m: the reservoir must lie below the free surface (z > 0)", q[1]));
          break;
        }
      }
      if (res.polygon.size() >= 3 && std::abs(polygon_area(res.polygon)) <= 0)
        r.problem(line_of(t), prefix + ".polygon", "has zero area");
    }
    return res;
  };
  {
    const toml::node* single = root.get("reservoir");
    const toml::node* many = root.get("reservoirs");
    if (single && many) {
      r.problem(line_of(*many), "[[reservoirs]]", "and [reservoir] both given: use [reservoir] for one compartment or [[reservoirs]] for several");
    } else if (many) {
      if (!many->is_array_of_tables() || many->as_array()->empty()) {
        r.problem(line_of(*many), "reservoirs", "must be an array of tables [[reservoirs]]");
      } else {
        const toml::array& arr = *many->as_array();
        for (std::size_t i = 0; i < arr.size(); ++i)
          sc.reservoirs.push_back(parse_reservoir(*arr[i].as_table(), fmt::format("reservoirs[{}]", i), i));
      }
    } else if (const toml::table* t = table_of("reservoir", true)) {
      sc.reservoirs.push_back(parse_reservoir(*t, "reservoir", 0));
    }
    for (std::size_t i = 0; i < sc.reservoirs.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (sc.reservoirs[i].name == sc.reservoirs[j].name)
          r.problem(0, fmt::format("reservoirs[{}].name", i), fmt::format("= \"{}\": repeats reservoirs[{}].name; names must differ", sc.reservoirs[i].name, j));
    if (!sc.reservoirs.empty()) sc.reservoir = sc.reservoirs.front();
  }

  // geomech
  {
    const Values v = values("geomech", true);
    sc.geomech.engine = has(v, "engine") ? v.at("engine").text : "geertsma";
    sc.geomech.E = num(v, "E");
    sc.geomech.nu = num(v, "nu");
    sc.geomech.biot = num(v, "biot", 1.0);
    if (has(v, "k0")) sc.geomech.k0 = num(v, "k0");
    if (has(v, "sh_eff")) {
      sc.geomech.sh_eff = num(v, "sh_eff");
      sc.geomech.sh_eff_gradient = num(v, "sh_eff_gradient");
      sc.geomech.stress_reference_depth = num(v, "stress_reference_depth");
      const int line = v.at("sh_eff").line;
      if (has(v, "k0"))
        r.problem(line, "geomech.sh_eff", "and geomech.k0 both given: the initial horizontal stress comes from one of them");
      if (!has(v, "stress_reference_depth"))
        r.problem(line, "geomech.stress_reference_depth", "is missing: sh_eff needs the depth at which it is given");
      else if (sc.depth > 0) {
        const geomech::LinearStressProfile p{sc.geomech.stress_reference_depth, *sc.geomech.sh_eff, sc.geomech.sh_eff_gradient};
        for (double z : {0.0, sc.depth})
          if (p.at(z) < 0) {
            r.problem(line, "geomech.sh_eff",
                      fmt::format("= {:g} MPa at {:g} m with sh_eff_gradient {:g} kPa/m gives sigma'_h = {:g} MPa (tension) at "
                                  "z = {:g} m: it must be >= 0 from 0 to the section depth {:g} m",
                                  p.at_reference * 1e-6, p.reference_depth, p.gradient * 1e-3, p.at(z) * 1e-6, z, sc.depth));
            break;
          }
      }
    } else {
      if (const toml::table* gt0 = root.get("geomech") ? root.get("geomech")->as_table() : nullptr)
        for (const char* key : {"sh_eff_gradient", "stress_reference_depth"})
          if (gt0->get(key))
            r.problem(line_of(*gt0->get(key)), std::string("geomech.") + key, "is given without geomech.sh_eff");
    }
    sc.geomech.pp_gradient = num(v, "pp_gradient");
    if (has(v, "pp_profile_depths") || has(v, "pp_profile_values")) {
      std::vector<double> zs, ps;
      if (has(v, "pp_profile_depths"))
        for (const Point& q : v.at("pp_profile_depths").points) zs.push_back(q[0]);
      if (has(v, "pp_profile_values"))
        for (const Point& q : v.at("pp_profile_values").points) ps.push_back(q[0]);
      const int line = v.count("pp_profile_depths") ? v.at("pp_profile_depths").line : v.at("pp_profile_values").line;
      if (zs.size() != ps.size())
        r.problem(line, "geomech.pp_profile_depths", fmt::format("has {} depths and pp_profile_values {} pressures: give one "
                                                                 "pressure per depth", zs.size(), ps.size()));
      for (std::size_t k = 1; k < zs.size(); ++k)
        if (!(zs[k] > zs[k - 1]))
          r.problem(line, "geomech.pp_profile_depths", fmt::format("[{}] = {:g} m: the depths must increase", k, zs[k]));
      for (std::size_t k = 0; k < std::min(zs.size(), ps.size()); ++k) sc.geomech.pp_profile.push_back({zs[k], ps[k]});
    }
    sc.geomech.bottom = v.at("bottom").text;
    sc.geomech.solver = v.at("solver").text;
    for (const auto& [name, m] : sc.materials)
      if (m.stress_model == "dem_contacts" && sc.geomech.engine != "particles")
        r.problem(has(v, "engine") ? v.at("engine").line : 0, "geomech.engine",
                  fmt::format("= \"{}\": materials.{}.stress_model = \"dem_contacts\" needs engine = \"particles\" (its contacts)",
                              sc.geomech.engine, name));
    if (!sc.faults.empty() && sc.geomech.engine != "mdem" && sc.geomech.engine != "particles")
      r.problem(has(v, "engine") ? v.at("engine").line : 0, "geomech.engine",
                fmt::format("= \"{}\" with [[faults]]: faults need the modified DEM (engine = \"mdem\") or the particles",
                            sc.geomech.engine));
    bool sliding = false;
    for (const Fault& f : sc.faults) sliding = sliding || f.sliding;
    if (sliding && sc.geomech.engine == "mdem" && sc.geomech.solver == "fem")
      r.problem(v.at("solver").line, "geomech.solver", "= \"fem\" with a sliding fault: sliding needs the explicit DEM cycle (solver = \"explicit\")");
    sc.geomech.damping = v.at("damping").text;
    sc.geomech.seed = static_cast<unsigned>(num(v, "seed"));
    sc.geomech.failure_round_fraction = num(v, "failure_round_fraction");
    sc.geomech.max_failure_rounds = static_cast<int>(num(v, "max_failure_rounds"));
    sc.geomech.failure_round_radius = num(v, "failure_round_radius");
    sc.geomech.failure_round_tolerance = num(v, "failure_round_tolerance");
    if (num(v, "seed") != std::floor(num(v, "seed")))
      r.problem(v.at("seed").line, "geomech.seed", fmt::format("= {:g}: must be a whole number", num(v, "seed")));
    sc.geomech.explicit_start = v.at("explicit_start").text;
    sc.geomech.damping_alpha = num(v, "damping_alpha");
    sc.geomech.tolerance = num(v, "tolerance");
    sc.geomech.max_cycles = num(v, "max_cycles");
    if (has(v, "particle_radius")) sc.geomech.particle_radius = num(v, "particle_radius");
    if (has(v, "particle_load_increment")) sc.geomech.particle_load_increment = num(v, "particle_load_increment");
    sc.geomech.particle_loading = v.at("particle_loading").text;
    // Static moduli: each material's source (given, or Horsrud 2001 from its Vp).
    sc.geomech.static_moduli = v.at("static_moduli").text;
    const toml::table* gt = table_of("geomech", false);
    const bool geo_E = gt && gt->get("E"), geo_nu = gt && gt->get("nu");
    if (sc.geomech.static_moduli == "horsrud" && geo_E)
      r.problem(v.at("static_moduli").line, "geomech.static_moduli",
                "= \"horsrud\" with geomech.E given: the default E comes from one or the other");
    for (auto& [n, m] : sc.materials) {
      if (m.static_moduli.empty()) m.static_moduli = m.E ? "given" : sc.geomech.static_moduli;
      if (m.static_moduli != "horsrud") {
        m.E_source = m.E ? "material" : "[geomech]";
        m.nu_source = m.nu ? "material" : "[geomech]";
        continue;
      }
      m.E = horsrud_E(m.vp);
      m.E_source = fmt::format("Horsrud (2001) from Vp = {:g} m/s", m.vp);
      if (m.nu) {
        m.nu_source = "material";
      } else if (geo_nu) {
        m.nu_source = "[geomech]";
      } else if (m.vs > 0) {
        m.nu = dynamic_poisson(m.vp, m.vs);
        m.nu_source = "dynamic, from Vp / Vs";
      } else {
        r.problem(v.at("static_moduli").line, "materials." + n + ".nu",
                  "is missing: static_moduli = \"horsrud\" takes nu from the dynamic Vp / Vs, but vs = 0 (a fluid); give nu");
      }
    }
    // Every material needs E and nu, its own, derived or [geomech]'s.
    for (const char* key : {"E", "nu"}) {
      if (std::string(key) == "E" ? geo_E : geo_nu) continue;  // given (a bad value is reported by its own check)
      std::string lacking;
      for (const auto& [n, m] : sc.materials)
        if (!(std::string(key) == "E" ? m.E : m.nu)) lacking += (lacking.empty() ? "" : ", ") + n;
      if (!lacking.empty())
        r.problem(line_of_table(root, "geomech"), std::string("geomech.") + key,
                  fmt::format("is missing: materials {} give no {}; set it there or here (or static_moduli = \"horsrud\")",
                              lacking, key));
    }
  }
  {
    const Values v = values("mesh", false);
    sc.mesh.size_background = num(v, "size_background");
    sc.mesh.size_reservoir = num(v, "size_reservoir");
    sc.mesh.growth = num(v, "growth");
    sc.mesh.min_angle = num(v, "min_angle");
    sc.mesh.max_triangles = num(v, "max_triangles");
    if (sc.mesh.size_reservoir > sc.mesh.size_background)
      r.problem(v.count("size_reservoir") ? v.at("size_reservoir").line : 0, "mesh.size_reservoir",
                fmt::format("= {:g} m: must be at most mesh.size_background = {:g} m", sc.mesh.size_reservoir, sc.mesh.size_background));
  }

  // schedule
  const toml::node* sched = root.get("schedule");
  if (!sched || !sched->is_array_of_tables() || sched->as_array()->empty()) {
    r.problem(sched ? line_of(*sched) : 0, "[[schedule]]",
              "is missing: the scene needs at least one [[schedule]] step with dp");
  } else {
    const toml::array& arr = *sched->as_array();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string prefix = fmt::format("schedule[{}]", i);
      const Values v = r.read(*arr[i].as_table(), "schedule[]", prefix, line_of(arr[i]));
      Step s;
      s.name = has(v, "name") ? v.at("name").text : fmt::format("monitor_{}", i + 1);
      s.dp = num(v, "dp");
      if (has(v, "dp")) {
        for (const Point& q : v.at("dp").points) s.dp_by_compartment.push_back(q[0]);
        if (s.dp_by_compartment.size() == 1) s.dp_by_compartment.assign(std::max<std::size_t>(1, sc.reservoirs.size()), s.dp);
        else if (s.dp_by_compartment.size() != sc.reservoirs.size())
          r.problem(v.at("dp").line, prefix + ".dp",
                    fmt::format("has {} values for {} reservoir compartments: give one value, or one per [[reservoirs]] entry",
                                s.dp_by_compartment.size(), sc.reservoirs.size()));
      }
      if (has(v, "sw")) {
        s.sw = num(v, "sw");
        auto res = sc.materials.find(sc.reservoir.material);
        if (res != sc.materials.end() && res->second.fluid != "oil" && res->second.fluid != "gas")
          r.problem(v.at("sw").line, prefix + ".sw",
                    fmt::format("= {:g}: a saturation change needs the reservoir material ({}) to have fluid = \"oil\" or \"gas\"",
                                *s.sw, sc.reservoir.material));
      }
      sc.schedule.push_back(s);
    }
  }

  // seismic grid, survey, timeshift, outputs
  {
    const Values v = values("seismic_grid", false);
    sc.seismic_grid.dx = num(v, "dx");
    sc.seismic_grid.depth = has(v, "depth") ? num(v, "depth") : sc.depth;
    if (has(v, "depth") && sc.depth > 0 && sc.seismic_grid.depth > sc.depth)
      r.problem(v.at("depth").line, "seismic_grid.depth",
                fmt::format("= {:g} m: must be at most the section depth {:g} m", sc.seismic_grid.depth, sc.depth));
  }
  {
    const Values v = values("water", false);
    Water& w = sc.water;
    w.depth = num(v, "depth");
    w.temperature = num(v, "temperature");
    w.salinity = num(v, "salinity");
    w.seabed_reflection = v.at("seabed_reflection").flag;
    // Batzle-Wang at the column's mid-depth pressure (the velocity changes by ~1.6 m/s per MPa).
    const double p_mid = 0.101325e6 + 1025.0 * 9.81 * 0.5 * w.depth;
    const rockphys::FluidProperties bw = rockphys::batzle_wang_brine(w.temperature, p_mid, w.salinity);
    w.velocity = has(v, "velocity") ? num(v, "velocity") : bw.vp;
    w.density = has(v, "density") ? num(v, "density") : bw.rho;
    w.source = has(v, "velocity") && has(v, "density")
                   ? "given"
                   : fmt::format("{}Batzle & Wang (1992) brine at {:g} degC, salinity {:g}, {:.2g} MPa",
                                 has(v, "velocity") ? "velocity given, density " : has(v, "density") ? "density given, velocity " : "",
                                 w.temperature - 273.15, w.salinity, p_mid * 1e-6);
    if (sc.seismic_grid.dx > 0) {
      w.cells = static_cast<int>(std::lround(w.depth / sc.seismic_grid.dx));
      if (w.depth > 0 && w.cells == 0)
        r.problem(v.at("depth").line, "water.depth",
                  fmt::format("= {:g} m: must be 0 or at least half a seismic cell (seismic_grid.dx = {:g} m)", w.depth,
                              sc.seismic_grid.dx));
    }
    Material& m = sc.water_material;
    m.name = "water";
    m.vp = w.velocity;
    m.vs = 0;
    m.rho = w.density;
    m.stress_model = "none";
    m.r_factor = 0;
  }
  {
    const Values v = values("survey", false);
    sc.survey.type = v.at("type").text;
    {
      auto given = [](const Values& vals, const char* k) { return vals.count(k) > 0 && vals.at(k).present; };
      Shots& sh = sc.survey.shots;
      sh.first = num(v, "shot_first");
      sh.last = given(v, "shot_last") ? num(v, "shot_last") : sh.first;
      sh.spacing = num(v, "shot_spacing");
      sh.depth = num(v, "shot_depth");
      sh.receiver_spacing = num(v, "receiver_spacing");
      sh.offset_min = num(v, "offset_min");
      sh.offset_max = num(v, "offset_max");
      sh.receiver_depth = num(v, "receiver_depth");
      sh.solver = v.at("solver").text;
      sh.order = static_cast<int>(num(v, "order"));
      sh.source = v.at("source").text;
      sh.aperture_margin = num(v, "aperture_margin");
      const bool shots = sc.survey.type == "shots";
      static const char* const shot_keys[] = {"shot_first", "shot_last", "shot_spacing", "shot_depth", "receiver_spacing", "offset_min",
                                              "offset_max", "receiver_depth", "solver", "order", "source", "aperture_margin"};
      if (!shots)
        for (const char* k : shot_keys)
          if (given(v, k))
            r.problem(v.at(k).line, std::string("survey.") + k, fmt::format("is for type = \"shots\" (type is \"{}\")", sc.survey.type));
      if (shots) {
        if (!given(v, "shot_first")) r.problem(v.at("type").line, "survey.shot_first", "is missing: type = \"shots\" needs the first shot's x");
        if (sh.last < sh.first)
          r.problem(v.at("shot_last").line, "survey.shot_last", fmt::format("= {:g} m: must be at least shot_first = {:g} m", sh.last, sh.first));
        if (!(sh.offset_max >= sh.offset_min))
          r.problem(v.at("offset_max").line, "survey.offset_max", fmt::format("= {:g} m: must be at least offset_min = {:g} m", sh.offset_max, sh.offset_min));
        if ((sh.order != 2 && sh.order != 4 && sh.order != 6 && sh.order != 8) || num(v, "order") != sh.order)
          r.problem(v.at("order").line, "survey.order", fmt::format("= {:g}: must be 2, 4, 6 or 8", num(v, "order")));
        if (sh.solver == "acoustic" && given(v, "order") && sh.order != 4)
          r.problem(v.at("order").line, "survey.order", fmt::format("= {}: the acoustic solver is 4th order only", sh.order));
        const bool acoustic = !apps::shots_elastic(sc);  // the solver survey.solver picks
        if (acoustic && given(v, "source"))
          r.problem(v.at("source").line, "survey.source",
                    fmt::format("is for the elastic solver, and the survey runs the acoustic one ({}; it fires a volume source)",
                                sh.solver == "acoustic" ? "solver = \"acoustic\"" : "no material carries shear"));
        const double n_shots = std::floor((sh.last - sh.first) / sh.spacing + 1e-9) + 1;
        if (n_shots > 10000)
          r.problem(v.at("shot_spacing").line, "survey.shot_spacing", fmt::format("= {:g} m gives {:g} shots: at most 10000", sh.spacing, n_shots));
        const double n_rec = std::floor((sh.offset_max - sh.offset_min) / sh.receiver_spacing + 1e-9) + 1;
        if (n_rec > 100000)
          r.problem(v.at("receiver_spacing").line, "survey.receiver_spacing", fmt::format("= {:g} m gives {:g} receivers per shot: at most 100000", sh.receiver_spacing, n_rec));
      }
    }
    sc.survey.f_peak = num(v, "f_peak");
    sc.survey.trace_spacing = num(v, "trace_spacing");
    sc.survey.record_length = num(v, "record_length");
    sc.survey.sample_interval = num(v, "sample_interval");
    sc.survey.free_surface = v.at("free_surface").flag;
    sc.survey.method = v.at("method").text;
    sc.survey.datum = v.at("datum").text;
    if (sc.water.cells > 0 && sc.survey.datum != "sea_level")
      r.problem(v.at("datum").line, "survey.datum",
                fmt::format("= \"{}\" with water.depth = {:g} m: a water column is marine; use datum = \"sea_level\" or "
                            "water.depth = 0", sc.survey.datum, sc.water.depth));
    sc.survey.reflectivity = v.at("reflectivity").text;
    if (has(v, "angles"))
      for (const Point& q : v.at("angles").points) sc.survey.angles.push_back(q[0]);
    if (sc.survey.method == "convolution" && sc.survey.free_surface)
      r.problem(v.at("method").line, "survey.method", "= convolution: cannot model a free surface (its ghost and multiples need waveforms): use fd");
    sc.survey.avo_horizon = v.at("avo_horizon").text;
    {
      const std::string& h = sc.survey.avo_horizon;
      bool ok = h == "reservoir_top" || h == "reservoir_base";
      if (!ok && h.rfind("layer_", 0) == 0 && h.size() > 11 && h.compare(h.size() - 5, 5, "_base") == 0) {
        const std::string num = h.substr(6, h.size() - 11);
        ok = !num.empty() && std::all_of(num.begin(), num.end(), [](unsigned char ch) { return std::isdigit(ch); }) &&
             std::stoi(num) >= 1;
        if (ok) sc.survey.avo_layer = std::stoi(num);
      }
      if (!ok)
        r.problem(v.count("avo_horizon") ? v.at("avo_horizon").line : 0, "survey.avo_horizon",
                  fmt::format("= \"{}\": must be reservoir_top, reservoir_base or layer_<n>_base", h));
      else if (sc.survey.avo_layer >= static_cast<int>(sc.layers.size()))
        r.problem(v.at("avo_horizon").line, "survey.avo_horizon",
                  fmt::format("= \"{}\": the scene's layers with a base horizon are 1 to {} (the last reaches the "
                              "section's bottom)", h, static_cast<int>(sc.layers.size()) - 1));
    }
    const double ratio = sc.survey.trace_spacing / sc.seismic_grid.dx;
    if (sc.seismic_grid.dx > 0 && std::abs(ratio - std::round(ratio)) > 1e-6) {
      r.problem(v.at("trace_spacing").line, "survey.trace_spacing",
                fmt::format("= {:g} m: must be a multiple of seismic_grid.dx = {:g} m", sc.survey.trace_spacing, sc.seismic_grid.dx));
    }
    // 3 f_peak (where the Ricker spectrum is 3e-3 of its peak) below 0.9 of Nyquist.
    if (sc.survey.f_peak > 0 && !(sc.survey.sample_interval < 0.15 / sc.survey.f_peak)) {
      r.problem(v.at("sample_interval").line, "survey.sample_interval",
                fmt::format("= {:g} s: must be below 0.15 / f_peak = {:g} s so the wavelet is sampled",
                            sc.survey.sample_interval, 0.15 / sc.survey.f_peak));
    }
    // FD spatial sampling: at least 3 cells per wavelength at 2 f_peak, half velocity (ER).
    double vmin = survey_method(sc) == "fd" ? kInf : 0.0;
    for (const auto& [n, m] : sc.materials) vmin = std::min(vmin, m.vp);
    if (sc.water.cells > 0) vmin = std::min(vmin, sc.water.velocity);
    if (std::isfinite(vmin) && vmin > 0 && sc.survey.f_peak > 0) {
      const double dx_max = 0.5 * vmin / (2.0 * sc.survey.f_peak) / 3.0;
      if (sc.seismic_grid.dx > dx_max)
        r.problem(v.at("f_peak").line, "survey.f_peak",
                  fmt::format("= {:g} Hz with seismic_grid.dx = {:g} m: the slowest material ({:g} m/s) gets "
                              "fewer than 3 cells per wavelength at 2 f_peak; use dx <= {:.3g} m or a lower f_peak",
                              sc.survey.f_peak, sc.seismic_grid.dx, vmin, dx_max));
    }
  }
  {
    const Values v = values("timeshift", false);
    sc.timeshift.window = num(v, "window");
    sc.timeshift.max_shift = num(v, "max_shift");
    sc.timeshift.min_correlation = num(v, "min_correlation");
    sc.timeshift.method = v.at("method").text;
    sc.timeshift.max_strain = num(v, "max_strain");
    sc.timeshift.smoothing = num(v, "smoothing");
    sc.timeshift.strain_smoothing = num(v, "strain_smoothing");
    sc.timeshift.min_quality = num(v, "min_quality");
    const double lateral = num(v, "lateral_smoothing");
    if (lateral != std::floor(lateral))
      r.problem(v.at("lateral_smoothing").line, "timeshift.lateral_smoothing",
                fmt::format("= {:g}: a number of traces, must be a whole number", lateral));
    sc.timeshift.lateral_smoothing = static_cast<int>(lateral);
  }
  {
    const Values v = values("outputs", false);
    sc.outputs.seismic = v.at("seismic").flag;
    sc.outputs.timeshift = v.at("timeshift").flag;
    sc.outputs.segy = v.at("segy").flag;
    sc.outputs.png = v.at("png").flag;
    sc.outputs.report = v.at("report").flag;
    if (sc.outputs.timeshift && !sc.outputs.seismic)
      r.problem(v.count("timeshift") ? v.at("timeshift").line : 0, "outputs.timeshift",
                "= true: needs outputs.seismic = true");
    if (sc.outputs.report && !sc.outputs.png)
      r.problem(v.at("report").line, "outputs.report", "= true: needs outputs.png = true");
  }
  if (table_of("compare", false)) {
    const Values v = values("compare", false);
    Compare cp;
    if (has(v, "field")) {
      cp.field = v.at("field").text;
      if (!cp.field.empty() && std::filesystem::path(cp.field).is_relative())
        cp.field = (std::filesystem::path(path).parent_path() / cp.field).string();
      if (!std::filesystem::exists(cp.field))
        r.problem(v.at("field").line, "compare.field", fmt::format("= \"{}\": no such file ({})", v.at("field").text, cp.field));
    }
    cp.what = v.at("what").text;
    cp.dataset = v.at("dataset").text;
    cp.field_scale = num(v, "field_scale");
    cp.align = v.at("align").flag;
    cp.max_time_shift = num(v, "max_time_shift");
    const double lag = num(v, "max_trace_lag");
    if (lag != std::floor(lag))
      r.problem(v.at("max_trace_lag").line, "compare.max_trace_lag", fmt::format("= {:g}: a number of traces, must be a whole number", lag));
    cp.max_trace_lag = static_cast<int>(lag);
    for (const char* k : {"t_min", "t_max", "x_min", "x_max", "png_x_left", "png_x_right", "png_top", "png_bottom"})
      if (has(v, k)) cp.numbers[k] = num(v, k);
    auto list = [&](const char* k, std::size_t n, std::vector<double>& out) {
      if (!has(v, k)) return;
      for (const Point& q : v.at(k).points) out.push_back(q[0]);
      if (out.size() != n)
        r.problem(v.at(k).line, std::string("compare.") + k, fmt::format("has {} values: needs {}", out.size(), n));
    };
    list("png_box", 4, cp.png_box);
    list("png_colorbar", 4, cp.png_colorbar);
    list("png_range", 2, cp.png_range);
    const bool any_png = !cp.png_box.empty() || !cp.png_colorbar.empty() || !cp.png_range.empty() || cp.numbers.count("png_x_left");
    const bool all_png = !cp.png_box.empty() && !cp.png_colorbar.empty() && !cp.png_range.empty() && cp.numbers.count("png_x_left") &&
                         cp.numbers.count("png_x_right") && cp.numbers.count("png_top") && cp.numbers.count("png_bottom");
    if (any_png && !all_png)
      r.problem(line_of(*table_of("compare", false)), "compare",
                "a picture field needs all of png_box, png_colorbar, png_range, png_x_left, png_x_right, png_top, png_bottom");
    if (!sc.outputs.timeshift && (cp.what == "timeshift" || cp.what == "timestrain"))
      r.problem(line_of(*table_of("compare", false)), "compare.what", fmt::format("= {}: needs outputs.timeshift = true", cp.what));
    sc.compare = cp;
  }
  if (sc.width > 0 && sc.grid_dx > sc.width / 4)
    r.problem(0, "grid.dx", fmt::format("= {:g} m: must be at most width / 4 = {:g} m", sc.grid_dx, sc.width / 4));
  if (sc.depth > 0 && sc.grid_dz > sc.depth / 4)
    r.problem(0, "grid.dz", fmt::format("= {:g} m: must be at most depth / 4 = {:g} m", sc.grid_dz, sc.depth / 4));
  if (r.problems().empty()) cross_checks(sc, r);
  // What the engine would refuse before computing (crossing or overlapping outlines, units
  // that intersect themselves, Geertsma with differing materials), once the scene parses.
  if (r.problems().empty()) {
    try {
      geomech::check_engine_inputs(sc.geomech.engine, apps::engine_inputs(sc));
    } catch (const InputError& e) {
      r.problem(line_of_table(root, "geomech"), "", e.what());
    }
    if (r.problems().empty())
      if (const std::string p = apps::memory_problem(apps::estimate_run(sc), apps::physical_memory_bytes()); !p.empty())
        r.problem(0, "", p);
  }
  return sc;
}

std::string points_text(const std::vector<Point>& pts) {
  std::string s;
  for (const Point& p : pts) s += fmt::format("({:.17g},{:.17g})", p[0], p[1]);
  return s;
}

}  // namespace

double horizon_depth(const std::vector<Point>& horizon, double x) { return horizon_depth_impl(horizon, x); }

namespace {
// first, first + step, ... up to last (inclusive within 1e-9 of a step); empty for step <= 0.
std::vector<double> regular_sequence(double first, double last, double step) {
  std::vector<double> v;
  if (!(step > 0)) return v;
  const long n = static_cast<long>(std::floor((last - first) / step + 1e-9)) + 1;
  for (long i = 0; i < n; ++i) v.push_back(first + i * step);
  return v;
}
}  // namespace

std::vector<double> Shots::shot_x() const { return regular_sequence(first, last, spacing); }
std::vector<double> Shots::offsets() const { return regular_sequence(offset_min, offset_max, receiver_spacing); }

std::vector<std::string> check(const std::string& path) {
  Reader r = scene_reader(path);
  parse(path, r);
  return r.problems();
}

std::vector<std::string> check_text(const std::string& text, const std::string& name) {
  Reader r = scene_reader(name);
  parse(name, r, &text);
  return r.problems();
}

Scene load(const std::string& path) {
  Reader r = scene_reader(path);
  Scene s = parse(path, r);
  if (!r.problems().empty()) {
    std::string msg = fmt::format("{} problem{} in the scene:", r.problems().size(),
                                  r.problems().size() == 1 ? "" : "s");
    for (const auto& p : r.problems()) msg += "\n  " + p;
    throw InputError(msg);
  }
  return s;
}

std::string reference_markdown() {
  std::string out =
      "# Scene reference\n\n"
      "A scene is a TOML file. Values with a unit are strings such as `\"30 GPa\"`, `\"20 m\"`,\n"
      "`\"-10 MPa\"`, `\"4 ms\"`; a bare number is SI. Unknown keys and tables are errors.\n"
      "`fourd scene check FILE` lists every problem at once. This page is generated by\n"
      "`fourd scene doc` from the schema in `apps/scene.cpp`.\n\n"
      "Units accepted per dimension:\n\n";
  for (D d : {D::length, D::time, D::frequency, D::pressure, D::density, D::velocity, D::pressure_gradient, D::contact_stiffness})
    out += fmt::format("- {} (SI {}): {}\n", dimension_name(d), si_unit(d), accepted_units(d));
  out += schema::markdown_tables(std::begin(kSchema), std::end(kSchema));
  out +=
      "\n## Cross-checks\n\n"
      "- materials named by layers, units and the reservoir must exist; `vs < vp / sqrt(4/3)`.\n"
      "- layers go top down, their bases must not cross, the last one reaches the section depth.\n"
      "- every polygon vertex lies inside the section; the reservoir lies below z = 0.\n"
      "- one of `[reservoir]` or `[[reservoirs]]`; each compartment in one form (polygon, rectangle, ellipse);\n"
      "  `schedule[].dp` is one value or one per compartment; compartment names differ.\n"
      "- every material has `E` and `nu`, its own or `[geomech]`'s; `geomech.engine = \"geertsma\"` needs\n"
      "  them equal in every material (a homogeneous half-plane) and one compartment.\n"
      "- `mesh.size_reservoir <= mesh.size_background`.\n"
      "- `survey.trace_spacing` is a multiple of `seismic_grid.dx`; `survey.sample_interval < 0.15 / f_peak`;\n"
      "  the slowest material gets at least 3 cells per wavelength at `2 f_peak` with half velocity\n"
      "  (exploding reflector): `seismic_grid.dx <= vp_min / (12 f_peak)`.\n"
      "- `grid.dx <= width / 4`, `grid.dz <= depth / 4`, and at most half of each reservoir's width and\n"
      "  thickness (two columns across it, two rows through it).\n"
      "- with seismic: `seismic_grid.depth` reaches the deepest reservoir's base; `survey.trace_spacing <= width / 4`\n"
      "  and at most half the narrowest reservoir's width; `record_length` holds at least 16 samples and the\n"
      "  reflection from the deepest reservoir's base (vertical two-way time above its centre plus\n"
      "  `1.5 / f_peak`); with time shifts: `4 sample_interval <= timeshift.window <= record_length` and\n"
      "  `2 sample_interval <= max_shift < window / 2`.\n"
      "- at most 1e7 cells along an axis of the reporting and the seismic grid.\n"
      "- every number is finite (`nan`, `inf` are refused where they stand); the outlines are simple polygons,\n"
      "  compartments do not overlap (the engine's own input checks run);\n"
      "  the estimated memory of the run (apps/estimate.h) is below 80 % of the machine's.\n"
      "- `stress_model = \"macbeth\"` needs `macbeth_E` and `macbeth_P`; a `fluid` needs `porosity` and `K_min`;\n"
      "  `fluid_mixing = \"brie\"` is for gas; a `schedule[].sw` needs the reservoir material to have\n"
      "  `fluid = \"oil\"` or `\"gas\"`.\n"
      "\n## Rock-physics options by example\n\n"
      "One material per option (stress models, fluid substitution with Batzle-Wang fluids and\n"
      "saturation, cracks) with its meaning: docs/rockphys.md, \"Scene examples, one per option\";\n"
      "a test checks that those examples are valid scene materials.\n";
  return out;
}

std::string geomech_inputs(const Scene& s) {
  auto opt = [](const std::optional<double>& v) { return v ? fmt::format("{:.17g}", *v) : std::string("-"); };
  std::string t = fmt::format("v2|section {:.17g} {:.17g}|grid {:.17g} {:.17g}|", s.width, s.depth, s.grid_dx, s.grid_dz);
  for (const auto& [n, m] : s.materials)
    t += fmt::format("mat {} rho {:.17g} E {} nu {} biot {}|", n, m.rho, opt(m.E), opt(m.nu), opt(m.biot));
  for (const auto& l : s.layers) t += "layer " + l.material + points_text(l.base) + "|";
  for (const auto& u : s.units) t += "unit " + u.material + points_text(u.polygon) + "|";
  for (const auto& r : s.reservoirs) t += "res " + r.name + " " + r.material + points_text(r.polygon) + "|";
  const Geomech& g = s.geomech;
  for (const auto& q : g.pp_profile) t += fmt::format("pp {:.17g} {:.17g}|", q[0], q[1]);
  t += fmt::format("geo {} {:.17g} {:.17g} {:.17g} {} {:.17g}|", g.engine, g.E, g.nu, g.biot,
                   g.k0 ? fmt::format("{:.17g}", *g.k0) : "auto", g.pp_gradient);
  if (g.sh_eff)
    t += fmt::format("sh_eff {:.17g} {:.17g} {:.17g}|", *g.sh_eff, g.sh_eff_gradient, g.stress_reference_depth);
  if (g.engine == "mdem")
    t += fmt::format("mdem {} {} {} {} {:.17g} {:.17g} {:.17g}|mesh {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}|", g.bottom,
                     g.solver, g.explicit_start, g.damping, g.damping_alpha, g.tolerance, g.max_cycles, s.mesh.size_background, s.mesh.size_reservoir,
                     s.mesh.growth, s.mesh.min_angle, s.mesh.max_triangles);
  if (g.engine == "particles") {
    bool gravity = false;  // dem_contacts needs the contacts' gravity state (geomech_inputs.cpp)
    for (const auto& [name, m] : s.materials) gravity = gravity || m.stress_model == "dem_contacts";
    t += fmt::format("particles {} {:.17g} {} {:.17g} {:.17g} {:.17g} {}|", g.bottom, g.particle_radius, g.particle_loading, g.tolerance,
                     g.max_cycles, g.particle_load_increment, gravity) + strength_inputs(s);
  }
  for (const auto& f : s.faults)
    t += fmt::format("fault {} {:.17g} {} {} {:.17g} {} {:.17g} {:.17g}{}|", f.name, f.friction_angle, f.sliding, f.from_step,
                     f.reduced_friction_angle, f.reduced_from_step, f.normal_stiffness, f.shear_stiffness, points_text(f.points));
  if (g.engine == "mdem") {
    t += strength_inputs(s) + fmt::format("failure {:.17g} {} {:.17g} {:.17g}|", g.failure_round_fraction, g.max_failure_rounds,
                                                g.failure_round_radius, g.failure_round_tolerance);
    for (const auto& [n, m] : s.materials) t += fmt::format("ks_kn {} {:.17g}|", n, m.ks_kn_ratio);
  }
  for (const auto& st : s.schedule) {
    t += fmt::format("step {} {:.17g} {}", st.name, st.dp, st.sw ? fmt::format("{:.17g}", *st.sw) : "-");
    for (double d : st.dp_by_compartment) t += fmt::format(" {:.17g}", d);
    t += "|";
  }
  return t;
}

std::string rockphys_inputs(const Scene& s) {
  std::string t = geomech_inputs(s) + "rockphys v1|";
  for (const auto& [n, m] : s.materials) {
    t += fmt::format("mat {} {:.17g} {:.17g} {:.17g} {:.17g} {} {:.17g} {:.17g} {:.17g} {:.17g} {} {:.17g} {:.17g} {:.17g} {} {:.17g}|",
                     n, m.vp, m.vs, m.rho, m.r_factor, m.stress_model, m.macbeth_E, m.macbeth_P, m.porosity, m.K_min,
                     m.fluid, m.temperature, m.salinity, m.oil_rho0, m.gor ? fmt::format("{:.17g}", *m.gor) : "dead",
                     m.gas_gravity);
    t += fmt::format("mix {} {:.17g} {} {:.17g}|", n, m.sw, m.fluid_mixing, m.brie_exponent);
    t += fmt::format("cracks {} {} {:.17g} {} {:.17g}|", n, m.crack_model, m.crack_aspect_ratio, m.crack_normal, m.crack_window);
    t += fmt::format("walton {} {:.17g} {:.17g} {}|", n, m.G_min, m.coordination, m.walton_limit);
  }
  t += fmt::format("sgrid {:.17g} {:.17g}|", s.seismic_grid.dx, s.seismic_grid.depth);
  if (s.water.cells > 0) t += fmt::format("water {} {:.17g} {:.17g}|", s.water.cells, s.water.velocity, s.water.density);
  return t;
}

double horsrud_E(double vp) { return 0.076 * std::pow(vp * 1e-3, 3.23) * 1e9; }

double dynamic_poisson(double vp, double vs) {
  const double r2 = vp * vp, s2 = vs * vs;
  return (r2 - 2 * s2) / (2 * (r2 - s2));
}

double dynamic_young(double vp, double vs, double rho) {
  const double r2 = vp * vp, s2 = vs * vs;
  return rho * s2 * (3 * r2 - 4 * s2) / (r2 - s2);
}

std::vector<std::string> warnings(const Scene& sc) {
  std::vector<std::string> out;
  if (sc.water.cells == 0 && !sc.water.seabed_reflection)
    out.push_back(fmt::format("{}: water.seabed_reflection = false has no effect without a water column (water.depth = 0)", sc.path));
  const double dw = sc.water.modelled_depth(sc.seismic_grid.dx);
  if (sc.water.cells > 0 && std::abs(dw - sc.water.depth) > 1e-6 * sc.water.depth)
    out.push_back(fmt::format("{}: water.depth = {:g} m is modelled as {} seismic cells, {:g} m (seismic_grid.dx = {:g} m): "
                              "its two-way time is {:.3g} ms {} than the given depth's", sc.path, sc.water.depth,
                              sc.water.cells, dw, sc.seismic_grid.dx, 2e3 * std::abs(dw - sc.water.depth) / sc.water.velocity,
                              dw > sc.water.depth ? "longer" : "shorter"));
  for (const auto& [n, m] : sc.materials) {
    const double E = m.E.value_or(sc.geomech.E);
    if (m.vs > 0 && m.vp > m.vs && E > 0) {
      const double Ed = dynamic_young(m.vp, m.vs, m.rho);
      if (E > Ed)
        out.push_back(fmt::format("{}: materials.{}: the static (drained) E = {:.3g} GPa ({}) exceeds the dynamic E = "
                                  "{:.3g} GPa of its Vp, Vs and rho; static moduli of rocks are at most their dynamic ones "
                                  "(give E or static_moduli = \"horsrud\")", sc.path, n, E * 1e-9, m.E_source, Ed * 1e-9));
    }
    if (m.static_moduli == "horsrud" && (m.vp < 1500 || m.vp > 4500))
      out.push_back(fmt::format("{}: materials.{}: static_moduli = \"horsrud\" with Vp = {:g} m/s, outside the "
                                "1.5-4.5 km/s of the North Sea shales it was fitted to", sc.path, n, m.vp));
  }
  return out;
}

std::string survey_method(const Scene& s) {
  if (s.survey.method != "auto") return s.survey.method;
  return s.survey.free_surface ? "fd" : "convolution";
}

std::string seismic_inputs(const Scene& s) {
  const Shots& sh = s.survey.shots;
  std::string q_inputs = "q v1|";
  for (const auto& [n, m] : s.materials) q_inputs += fmt::format("{} {:.17g} {:.17g}|", n, m.qp, m.qs);
  std::string angles;
  for (double a : s.survey.angles) angles += fmt::format("{:.17g},", a);
  return rockphys_inputs(s) +
         fmt::format("seismic v3|{} {:.17g} {:.17g} {:.17g} {:.17g} {} {} {} {} {} {:.17g}|", s.survey.type, s.survey.f_peak,
                     s.survey.trace_spacing, s.survey.record_length, s.survey.sample_interval,
                     s.survey.free_surface, survey_method(s), s.survey.reflectivity, angles, s.survey.datum,
                     s.water.velocity) +
         fmt::format("water v1|{} {:.17g} {:.17g} {}|", s.water.cells, s.water.velocity, s.water.density, s.water.seabed_reflection) +
         (s.survey.type != "shots" ? std::string()
                                   : fmt::format("shots v1|{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {} {} {} {:.17g}|", sh.first,
                                                 sh.last, sh.spacing, sh.depth, sh.receiver_spacing, sh.offset_min, sh.offset_max,
                                                 sh.receiver_depth, sh.solver, sh.order, sh.source, sh.aperture_margin) +
                                       q_inputs);
}

std::string strength_inputs(const Scene& s) {
  auto range = [](const std::optional<std::array<double, 2>>& r) {
    return r ? fmt::format("{:.17g} {:.17g}", (*r)[0], (*r)[1]) : std::string("-");
  };
  std::string t = fmt::format("strength v1 seed {}|", s.geomech.seed);
  for (const auto& [n, m] : s.materials)
    t += fmt::format("{} {} {} {} {} {} {:.17g}|", n, range(m.cohesion), range(m.friction_angle), range(m.tensile_strength),
                     range(m.bond_tensile_strength), range(m.bond_shear_strength), m.contact_friction.value_or(-1.0));
  return t;
}

std::string avo_inputs(const Scene& s) { return fmt::format("avo v1|{}|", s.survey.avo_horizon);
}

std::string attributes_inputs(const Scene& s) {
  const Timeshift& t = s.timeshift;
  return seismic_inputs(s) + avo_inputs(s) + fmt::format("attributes v2|{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {} {:.17g} {:.17g}|", t.method,
                                         t.window, t.max_shift, t.min_correlation, t.max_strain, t.smoothing,
                                         t.lateral_smoothing, t.strain_smoothing, t.min_quality);
}

}  // namespace fourd::scene
