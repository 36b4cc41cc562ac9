#pragma once
// The scene: one TOML file that describes the section, its rocks, the reservoir, the
// production schedule, the survey and the outputs. Every key is declared once in the schema
// (scene.cpp: kSchema) with its type, unit, default, range and doc line; docs/scene.md is
// generated from it (`fourd scene doc`). Values are SI after parsing (CONVENTIONS.md).
#include <array>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fourd::scene {

using Point = std::array<double, 2>;  // (x, z), m

struct Material {
  std::string name;
  double vp = 0, vs = 0, rho = 0;  // baseline, m/s and kg/m^3
  double r_factor = 5.0;           // dV/V = -R eps_zz outside the reservoir (1.102)
  std::string stress_model = "auto";  // auto | hertz_mindlin | macbeth | r_factor | none
  double macbeth_E = 0, macbeth_P = 0;  // MacBeth (2004) E_m (-) and P_m (Pa)
  double porosity = 0, K_min = 0;       // for fluid substitution
  std::string fluid = "none";           // none | brine | oil | gas
  double temperature = 333.15;          // K
  double salinity = 0.035;              // brine NaCl mass fraction
  double oil_rho0 = 850;                // kg/m^3 at 15.6 degC
  std::optional<double> gor;            // L/L, live oil
  double gas_gravity = 0.6;
  double sw = 0;                        // initial water saturation with an oil or gas fluid
  std::string fluid_mixing = "wood";    // wood | brie (gas only)
  double brie_exponent = 3;
  double G_min = 0, coordination = 9;   // walton_anisotropic
  std::string walton_limit = "rough";   // rough | smooth
  std::string crack_model = "none";     // none | budiansky_oconnell | hudson
  double crack_aspect_ratio = 1e-3;
  double crack_window = 0;              // m: side of the area the engine's crack density is averaged over (0: per cell)
  std::string crack_normal = "x3";      // x3 (horizontal cracks, VTI) | x1 (vertical, HTI)
  // Quality factors for the shots survey's elastic solver (infinite: no attenuation).
  double qp = std::numeric_limits<double>::infinity(), qs = std::numeric_limits<double>::infinity();
  // Drained (static) mechanical properties for geomechanics; unset: [geomech]'s values.
  // With static_moduli = "horsrud", E is derived at load (horsrud_E) and nu taken from the
  // material, [geomech] or the dynamic Vp/Vs; E_source and nu_source say which.
  std::optional<double> E, nu, biot;
  // Strengths (Mohr-Coulomb with a tension cut-off, thesis §4.2.2): [low, high], equal for one
  // value; Pa, Pa and rad. Unset: the material does not fail.
  std::optional<std::array<double, 2>> cohesion, friction_angle, tensile_strength;
  // The particle engine's bond micro-parameters (fourd calibrate): [low, high] of the parallel
  // bonds' tensile and shear strength, Pa, and the contact friction coefficient. Unset: the
  // engine takes tensile_strength, cohesion and tan(friction_angle) as first guesses.
  std::optional<std::array<double, 2>> bond_tensile_strength, bond_shear_strength;
  std::optional<double> contact_friction;
  double ks_kn_ratio = 0.5;
  std::string static_moduli;  // given | horsrud (empty at parse: [geomech]'s)
  std::string E_source, nu_source;
};

// A horizon-bounded layer: from the previous layer's base (or z = 0) down to `base`, a
// piecewise-linear horizon through (x, z) points (constant depth if one point).
struct Layer {
  std::string material;
  std::vector<Point> base;
};

struct PolygonUnit {
  std::string material;
  std::vector<Point> polygon;
};

// A fault (the mdem engine): a polyline meshed as mesh edges, locked or sliding from a step.
struct Fault {
  std::string name;
  std::vector<Point> points;
  double friction_angle = 0.5235987755982988;  // rad
  bool sliding = true;
  int from_step = 1;
  double reduced_friction_angle = 0;  // rad, from reduced_from_step (0: no trigger)
  int reduced_from_step = 0;
  double normal_stiffness = 0, shear_stiffness = -1;  // N/m, particles (0 / -1: the host's)
};

// A reservoir compartment. The ellipse form is stored as its polygon (geomech::ellipse_polygon).
struct Reservoir {
  std::string name;
  std::string material;
  std::vector<Point> polygon;
};

struct Geomech {
  std::string engine = "geertsma";  // geertsma | mdem
  std::string static_moduli = "given";  // default of Material::static_moduli
  double E = 0, nu = 0, biot = 1.0;  // defaults for materials without their own (E, nu: 0 = none)
  std::optional<double> k0;  // sigma'_h / sigma'_v initially; default nu / (1 - nu)
  double pp_gradient = 9810.0;  // Pa/m, hydrostatic water
  std::vector<Point> pp_profile;  // (z m, pp Pa) points of an initial pore-pressure profile
  // Alternatively sigma'_h(z) = sh_eff + sh_eff_gradient (z - stress_reference_depth), Pa, Pa/m, m.
  std::optional<double> sh_eff;
  double sh_eff_gradient = 0, stress_reference_depth = 0;
  std::string bottom = "fixed";      // mdem: fixed | roller (sides are rollers, top free)
  std::string solver = "explicit";   // mdem: explicit | fem
  std::string explicit_start = "fem"; // mdem explicit: fem | previous
  std::string damping = "cundall";   // mdem explicit: cundall | adaptive | fire
  unsigned seed = 1;                 // per-cluster strength draws
  double failure_round_fraction = 0.5;
  double failure_round_radius = 0;       // cluster sizes; 0: the whole model
  double failure_round_tolerance = 10;   // x tolerance during the rounds
  int max_failure_rounds = 1000;
  double damping_alpha = 0.7;
  double tolerance = 1e-7;           // unbalanced-force ratio
  double max_cycles = 2e6;
  double particle_radius = 0;  // m; 0: the engine's default (particles)
  std::string particle_loading = "auto";
  double particle_load_increment = 0;  // Pa; 0: the engine's default (particles with strengths)
};

struct Mesh {
  double size_background = 200, size_reservoir = 50, growth = 1.2, min_angle = 10;  // m, m, -, degrees
  double max_triangles = 5e6;
};

struct Step {
  std::string name;
  double dp = 0;  // Pa, cumulative since the base survey; < 0 depletion (first compartment)
  std::vector<double> dp_by_compartment;  // Pa, one per reservoir compartment
  std::optional<double> sw;  // reservoir water saturation at this step (oil / gas reservoirs)
};

struct SeismicGrid {
  double dx = 5.0;     // m, square FD cells
  double depth = 0.0;  // m, modelled depth (default: the section depth)
};

// [survey] type = "shots": a line of shots, each with its spread of receivers (m, the section's x;
// depths below the models' top).
struct Shots {
  double first = 0, last = 0, spacing = 100;
  double depth = 10;
  double receiver_spacing = 25, offset_min = 0, offset_max = 2000;
  double receiver_depth = 10;
  std::string solver = "auto";    // auto | elastic | acoustic
  int order = 4;
  std::string source = "explosive";  // explosive | force_z (elastic)
  double aperture_margin = 1000;
  // The shots' x and one shot's signed offsets.
  std::vector<double> shot_x() const;
  std::vector<double> offsets() const;
};

struct Survey {
  std::string type = "zero_offset";  // zero_offset | shots (zero offset and shot gathers)
  Shots shots;
  double f_peak = 20.0;           // Hz
  double trace_spacing = 25.0;    // m
  double record_length = 3.0;     // s
  double sample_interval = 0.004; // s
  bool free_surface = false;
  std::string method = "auto";          // auto | fd | convolution
  std::string reflectivity = "zoeppritz";  // convolution: zoeppritz | aki_richards | shuey
  std::vector<double> angles;           // rad, angle stacks (by convolution, whatever the method)
  std::string avo_horizon = "reservoir_top";  // reservoir_top | reservoir_base | layer_<n>_base
  std::string datum = "sea_level";      // sea_level | ground | fixed
  int avo_layer = 0;                    // n of layer_<n>_base (1-based), 0 otherwise
};

// [water]: the sea above the seabed z = 0 (datum = sea_level).
struct Water {
  double depth = 0;         // m, as given; 0: no column in the models (t = 0 is the seabed)
  int cells = 0;            // the column in seismic cells, round(depth / seismic_grid.dx)
  double velocity = 1468;   // m/s
  double density = 1028;    // kg/m^3
  double temperature = 278.15, salinity = 0.035;
  bool seabed_reflection = true;
  std::string source;       // where velocity and density came from, for the run's printout
  // The modelled column, cells * seismic_grid.dx, m.
  double modelled_depth(double dx) const { return cells * dx; }
};

struct Timeshift {
  std::string method = "dw";  // dw | xcorr
  double window = 0.1;     // s
  double max_shift = 0.02; // s
  double min_correlation = 0.9;
  double max_strain = 0.25;
  double smoothing = 0.1;          // s
  int lateral_smoothing = 3;       // traces
  double strain_smoothing = 0.02;  // s
  double min_quality = 0.5;
};

// [compare]: a field section the run compares its synthetic with (apps/compare.h).
struct Compare {
  std::string field;                  // path (made absolute against the scene's folder)
  std::string what = "timeshift";     // timeshift | timestrain | monitor | difference
  std::string dataset = "/step_1/timeshift";
  double field_scale = 1;
  bool align = false;
  double max_time_shift = 0.05;       // s
  int max_trace_lag = 0;
  std::map<std::string, double> numbers;  // t_min, t_max, x_min, x_max, png_x_left, ... when given
  std::vector<double> png_box, png_colorbar, png_range;
};

struct Outputs {
  bool seismic = true;    // model base and monitor sections
  bool timeshift = true;  // 4D attributes (needs seismic)
  bool segy = true;
  bool png = true;
  bool report = true;
};

struct Scene {
  std::string path;
  double width = 0, depth = 0;
  double grid_dx = 50, grid_dz = 25;  // reporting grid, m
  std::map<std::string, Material> materials;
  std::vector<Layer> layers;
  std::vector<PolygonUnit> units;
  std::vector<Fault> faults;
  Reservoir reservoir;                // the first compartment (reservoirs[0])
  std::vector<Reservoir> reservoirs;  // every compartment: [reservoir], or the [[reservoirs]]
  Geomech geomech;
  Mesh mesh;
  std::vector<Step> schedule;
  SeismicGrid seismic_grid;
  Survey survey;
  Water water;
  Material water_material;            // the sea water as a material (seismic cells above z = 0)
  Timeshift timeshift;
  std::optional<Compare> compare;
  Outputs outputs;
};

// Parses and validates; throws fourd::InputError listing every problem (one per line), each
// "file:line key = value: what is allowed".
Scene load(const std::string& path);
// Every problem of the scene at once (empty when valid).
std::vector<std::string> check(const std::string& path);
// The same for scene text held in memory (`name` labels the messages); for the fuzzer and tools.
std::vector<std::string> check_text(const std::string& text, const std::string& name);
// Markdown reference of every key (docs/scene.md is this output).
std::string reference_markdown();

// Horsrud (2001), SPE Drilling & Completion 16(2) 68-73, for North Sea (Tertiary, high-porosity)
// shales: static Young's modulus E = 0.076 Vp^3.23 (E in GPa, Vp in km/s); here Pa from m/s.
double horsrud_E(double vp);
// Dynamic Poisson's ratio and Young's modulus (Pa) of an isotropic rock from Vp, Vs (m/s), rho.
double dynamic_poisson(double vp, double vs);
double dynamic_young(double vp, double vs, double rho);
// Legal but doubtful content, one line each (a static E above the dynamic one; Horsrud outside
// its range): `fourd scene check` and `fourd run` print them, neither stops for them.
std::vector<std::string> warnings(const Scene& s);

// Depth of a piecewise-linear horizon at x (constant beyond its end points), m.
double horizon_depth(const std::vector<Point>& horizon, double x);

// Canonical text of the parts of a scene each stage depends on (for the stage cache).
std::string geomech_inputs(const Scene& s);
std::string rockphys_inputs(const Scene& s);
std::string seismic_inputs(const Scene& s);
std::string avo_inputs(const Scene& s);
// The materials' strengths and the draw seed (the regime diagrams; the failure engines).
std::string strength_inputs(const Scene& s);
// The survey method a scene runs: "fd" or "convolution" (method = auto resolved).
std::string survey_method(const Scene& s);
std::string attributes_inputs(const Scene& s);

}  // namespace fourd::scene
