#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

#include "apps/pipeline.h"
#include "apps/scene.h"
#include "core/error.h"
#include "tests/support/scenes.h"

using namespace fourd;
using Catch::Matchers::Contains;

namespace {

std::vector<std::string> problems_of(const std::string& name, const std::string& text) {
  const auto dir = test::temp_dir("scene_" + name);
  return scene::check(test::write_file(dir / "scene.toml", text));
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& p : v) s += p + "\n";
  return s;
}

// The malformed scenes of the tests: each edit of the small scene and the error it documents.
struct MalformedCase {
  std::string name, from, to, expect;
};

std::vector<MalformedCase> malformed_cases() {
  return {
      {"poisson", "nu = 0.25", "nu = 0.55", "scene.toml:52 geomech.nu = 0.55: must be in (-1, 0.5)"},
      {"typo_key", "f_peak = \"15 Hz\"", "f_peek = \"12 Hz\"", "survey.f_peek = \"12 Hz\": unknown key (allowed in [survey]: type, f_peak"},
      {"unknown_unit", "E = \"5 GPa\"", "E = \"5 Gpa\"", "geomech.E = \"5 Gpa\": \"5 Gpa\": unknown unit \"Gpa\" (a pressure takes Pa, kPa, MPa, GPa"},
      {"wrong_dimension", "width = \"4 km\"", "width = \"4 MPa\"", "section.width = \"4 MPa\": \"4 MPa\": unit \"MPa\" is a pressure, expected a length"},
      {"missing_material", "material = \"sand\"", "material = \"sandstone\"", "reservoir.material = \"sandstone\": no such material (defined: deep, sand, shale, shale2)"},
      {"reservoir_outside", "x_right = \"2800 m\"", "x_right = \"4800 m\"", "reservoir.polygon[1] = [4800, 800] m: must lie inside the section"},
      {"negative_density", "rho = \"2100 kg/m^3\"", "rho = \"-2100 kg/m^3\"", "materials.shale.rho = \"-2100 kg/m^3\": must be in (0, 25000] kg/m^3"},
      {"syntax", "[geomech]", "[geomech", "TOML syntax error"},
      {"unknown_table", "[timeshift]", "[timeshifts]", "timeshifts is not a known table"},
      {"missing_required", "E = \"5 GPa\"\n", "", "geomech.E is missing: materials deep, sand, shale, shale2 give no E; set it there or here"},
      {"trace_spacing", "trace_spacing = \"50 m\"", "trace_spacing = \"55 m\"", "survey.trace_spacing = 55 m: must be a multiple of seismic_grid.dx = 10 m"},
      {"vs_above_vp", "vs = \"1000 m/s\"", "vs = \"1900 m/s\"", "materials.shale.vs = 1900 m/s: must be below vp / sqrt(4/3)"},
      {"undersampled", "sample_interval = \"4 ms\"", "sample_interval = \"20 ms\"", "survey.sample_interval = 0.02 s: must be below 0.15 / f_peak = 0.01 s"},
      {"bool_type", "[timeshift]", "[outputs]\npng = \"yes\"\n\n[timeshift]", "outputs.png = \"yes\": expected true or false"},
      {"sw_without_hydrocarbon", "dp = \"-10 MPa\"", "dp = \"-10 MPa\"\nsw = 0.6", "schedule[0].sw = 0.6: a saturation change needs the reservoir material (sand) to have fluid = \"oil\" or \"gas\""},
      {"sh_eff_and_k0", "nu = 0.25", "nu = 0.25\nk0 = 0.5\nsh_eff = \"10 MPa\"\nstress_reference_depth = \"1000 m\"", "geomech.sh_eff and geomech.k0 both given"},
      {"sh_eff_tension", "nu = 0.25", "nu = 0.25\nsh_eff = \"5 MPa\"\nsh_eff_gradient = \"10 kPa/m\"\nstress_reference_depth = \"1000 m\"", "geomech.sh_eff = 5 MPa at 1000 m with sh_eff_gradient 10 kPa/m gives sigma'_h = -5 MPa (tension) at z = 0 m"},
      {"sh_eff_no_depth", "nu = 0.25", "nu = 0.25\nsh_eff = \"5 MPa\"", "geomech.stress_reference_depth is missing"},
      {"gradient_without_sh_eff", "nu = 0.25", "nu = 0.25\nsh_eff_gradient = \"5 kPa/m\"", "geomech.sh_eff_gradient is given without geomech.sh_eff"},
      {"geertsma_differing", "rho = \"2100 kg/m^3\"", "rho = \"2100 kg/m^3\"\nE = \"2 GPa\"", "differ mechanically, but the Geertsma engine is a homogeneous half-plane"},
      {"self_intersecting_unit", "[reservoir]", "[[units]]\nmaterial = \"shale2\"\npolygon = [[100, 100], [900, 900], [900, 100], [100, 900]]\n\n[reservoir]", "units[0] polygon edges 0 (100, 100)-(900, 900) and 2 (900, 100)-(100, 900) m cross or touch"},
      {"record_too_short_for_sampling", "record_length = \"1.6 s\"", "record_length = \"2 ms\"", "survey.record_length = 0.002 s with sample_interval = 0.004 s gives 0 samples: need at least 16"},
      {"record_ends_above_reservoir", "record_length = \"1.6 s\"", "record_length = \"0.7 s\"", "survey.record_length = 0.7 s ends before the reflection from the base of reservoir"},
      {"traces_wider_than_section", "trace_spacing = \"50 m\"", "trace_spacing = \"5 km\"", "survey.trace_spacing = 5000 m: must be at most width / 4 = 1000 m"},
      {"traces_miss_reservoir", "trace_spacing = \"50 m\"", "trace_spacing = \"1 km\"", "survey.trace_spacing = 1000 m: reservoir reservoir_0 is 1600 m wide; at most 800 m"},
      {"model_above_reservoir", "depth = \"1.4 km\"", "depth = \"700 m\"", "seismic_grid.depth = 700 m: the velocity model stops above the base of reservoir reservoir_0 at 1100 m"},
      {"max_shift_beyond_window", "max_shift = \"30 ms\"", "method = \"xcorr\"\nmax_shift = \"500 ms\"", "timeshift.max_shift = 0.5 s: must be below half the correlation window (0.04 s)"},
      {"dw_max_shift_beyond_trace", "max_shift = \"30 ms\"", "max_shift = \"1 s\"", "timeshift.max_shift = 1 s: must be below half the record length (0.8 s)"},
      {"unknown_method", "max_shift = \"30 ms\"", "method = \"phase\"\nmax_shift = \"30 ms\"", "timeshift.method = \"phase\": must be one of dw|xcorr"},
      {"fractional_lateral", "max_shift = \"30 ms\"", "lateral_smoothing = 2.5\nmax_shift = \"30 ms\"", "timeshift.lateral_smoothing = 2.5: a number of traces, must be a whole number"},
      {"huge_window", "window = \"80 ms\"", "window = \"1e9 s\"", "timeshift.window = 1e+09 s: longer than survey.record_length = 1.6 s"},
      {"nan_vertex", "base = \"500 m\"", "base = [[0, 500], [2000, nan], [4000, 500]]", "layers[0].base[1] = nan: must be a finite number"},
      {"inf_value", "r_factor = 5", "r_factor = inf", "= inf: must be a finite number"},
      {"grid_coarser_than_reservoir", "dz = \"25 m\"", "dz = \"200 m\"", "grid.dz = 200 m: reservoir reservoir_0 is 300 m thick; the reporting grid needs dz <= 150 m"},
      {"absurd_velocity", "vp = \"2000 m/s\"", "vp = \"400011111111111111111111111111111111111111111111111111111 m/s\"", "must be in (0, 20000] m/s"},  // fuzz_scene: it overflowed the FD step count
      {"grid_count_overflow", "dx = \"10 m\"", "dx = \"1e-300 m\"", "seismic_grid.dx gives 4e+303 cells along the section: at most 1e7"},
      {"max_shift_one_sample", "max_shift = \"30 ms\"", "max_shift = \"4 ms\"", "timeshift.max_shift = 0.004 s: must be at least two samples of 0.004 s"},
      {"memory_bomb", "dx = \"10 m\"", "dx = \"0.01 m\"", "of memory, more than 80 % of this machine's"},
      {"dem_contacts_needs_particles", "vs = \"1500 m/s\"", "vs = \"1500 m/s\"\nstress_model = \"dem_contacts\"\nK_min = \"70 GPa\"\nG_min = \"32 GPa\"", "geomech.engine = \"geertsma\": materials.sand.stress_model = \"dem_contacts\" needs engine = \"particles\""},
      {"dem_contacts_needs_grains", "vs = \"1500 m/s\"", "vs = \"1500 m/s\"\nstress_model = \"dem_contacts\"\nK_min = \"70 GPa\"", "materials.sand.stress_model = \"dem_contacts\": needs K_min and G_min"},
      {"dem_contacts_dry", "vs = \"1500 m/s\"", "vs = \"1500 m/s\"\nstress_model = \"dem_contacts\"\nK_min = \"70 GPa\"\nG_min = \"32 GPa\"\nfluid = \"brine\"\nporosity = 0.3", "materials.sand.fluid = \"brine\": fluid substitution of the DEM contacts' anisotropic frame (dem_contacts) is not supported"},
      {"bond_strength_alone", "vs = \"1500 m/s\"", "vs = \"1500 m/s\"\nbond_tensile_strength = \"2 MPa\"", "materials.sand.bond_tensile_strength is given without bond_shear_strength"},
      {"layer_outside", "base = \"500 m\"", "base = \"1700 m\"", "layers[0].base[0] = [0, 1700] m: must lie inside the section, x in [0, 4000] m, z in [0, 1600] m"},
  };
}

}  // namespace

TEST_CASE("a valid scene has no problems and parses to SI values", "[apps][scene]") {
  const auto dir = test::temp_dir("scene_valid");
  const std::string path = test::write_file(dir / "scene.toml", test::small_scene_text());
  REQUIRE(scene::check(path).empty());
  const scene::Scene s = scene::load(path);
  CHECK(s.width == 4000.0);
  CHECK(s.geomech.E == 5e9);
  CHECK(s.schedule.at(0).dp == -10e6);
  CHECK(s.survey.sample_interval == Approx(0.004));
  CHECK(s.reservoir.polygon.size() == 4);
  CHECK(s.materials.at("shale").r_factor == 5.0);
  CHECK(s.materials.at("deep").r_factor == 5.0);  // default
  CHECK(s.geomech.biot == 1.0);                    // default
  CHECK(s.geomech.pp_gradient == Approx(9810.0));  // default "9.81 kPa/m"
}

TEST_CASE("the shipped scenes are valid", "[apps][scene]") {
  for (const auto& entry : std::filesystem::directory_iterator(std::string(FOURD_SOURCE_DIR) + "/data/scenes")) {
    INFO(entry.path());
    CHECK(joined(scene::check(entry.path().string())) == "");
  }
}

// Each malformed scene gives its documented error, naming file, line, key, value and range.
TEST_CASE("malformed scenes give their documented errors", "[apps][scene]") {
  const std::string ok = test::small_scene_text();
  const std::vector<MalformedCase> cases = malformed_cases();
  for (const auto& c : cases) {
    INFO(c.name);
    const auto problems = problems_of(c.name, test::replace_once(ok, c.from, c.to));
    REQUIRE_THAT(joined(problems), Contains(c.expect));
    CHECK_THAT(joined(problems), Contains("scene.toml"));
  }
}

TEST_CASE("scene check refuses overlapping compartments before anything runs", "[apps][scene]") {
  std::string text = test::small_scene_text();
  text = test::replace_once(text, "engine = \"geertsma\"", "engine = \"mdem\"");
  text = test::replace_once(text, "[reservoir]\nmaterial = \"sand\"\nx_left = \"1200 m\"\nx_right = \"2800 m\"",
                            "[[reservoirs]]\nmaterial = \"sand\"\nx_left = \"2000 m\"\nx_right = \"3000 m\"\ntop = \"700 m\"\n"
                            "bottom = \"900 m\"\n\n[[reservoirs]]\nmaterial = \"sand\"\nx_left = \"1200 m\"\nx_right = \"2800 m\"");
  const std::string all = joined(problems_of("overlap", text));
  CHECK_THAT(all, Contains("compartments must not overlap"));
}

TEST_CASE("scene check reports every problem at once", "[apps][scene]") {
  std::string text = test::small_scene_text();
  text = test::replace_once(text, "nu = 0.25", "nu = 0.7");
  text = test::replace_once(text, "f_peak = \"15 Hz\"", "f_peek = 12");
  text = test::replace_once(text, "rho = \"2100 kg/m^3\"", "rho = \"2100 kg\"");
  const auto problems = problems_of("many", text);
  CHECK(problems.size() >= 3);
  const std::string all = joined(problems);
  CHECK_THAT(all, Contains("geomech.nu"));
  CHECK_THAT(all, Contains("survey.f_peek"));
  CHECK_THAT(all, Contains("materials.shale.rho"));
}

TEST_CASE("load throws one InputError listing every problem", "[apps][scene]") {
  const auto dir = test::temp_dir("scene_throw");
  const std::string path = test::write_file(dir / "scene.toml", test::replace_once(test::small_scene_text(), "nu = 0.25", "nu = -1.5"));
  REQUIRE_THROWS_AS(scene::load(path), InputError);
  REQUIRE_THROWS_WITH(scene::load(path), Contains("1 problem in the scene") && Contains("geomech.nu = -1.5"));
}

TEST_CASE("a malformed scene leaves no output behind", "[apps][scene]") {
  const auto dir = test::temp_dir("scene_no_output");
  int index = 0;
  for (const auto& c : malformed_cases()) {
    INFO(c.name);
    const auto scene_path = test::write_file(dir / (c.name + ".toml"),
                                             test::replace_once(test::small_scene_text(), c.from, c.to));
    const auto out = dir / ("out" + std::to_string(index++));
    const std::string cmd = std::string(FOURD_BINARY) + " run " + scene_path + " --out " + out.string() + " > " +
                            (dir / (c.name + ".log")).string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    CHECK(WEXITSTATUS(rc) == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

TEST_CASE("the scene reference documents every key with its unit and default", "[apps][scene]") {
  const std::string md = scene::reference_markdown();
  for (const char* key : {"`width`", "`dp`", "`f_peak`", "`r_factor`", "`pp_gradient`", "`k0`", "`free_surface`"})
    CHECK_THAT(md, Contains(key));
  CHECK_THAT(md, Contains("`20 Hz`"));
  CHECK_THAT(md, Contains("(-1, 0.5)"));
}

TEST_CASE("docs/scene.md is the generated scene reference", "[apps][scene]") {
  std::ifstream f(std::string(FOURD_SOURCE_DIR) + "/docs/scene.md");
  REQUIRE(f.good());
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  CHECK(text == scene::reference_markdown());  // regenerate with: build/fourd scene doc > docs/scene.md
}

TEST_CASE("scene text in memory is checked as a file would be (the fuzzer's entry)", "[apps][scene]") {
  CHECK(scene::check_text(test::small_scene_text(), "mem.toml").empty());
  const auto problems = scene::check_text("[section\nwidth = 3", "mem.toml");
  REQUIRE(problems.size() == 1);
  CHECK_THAT(problems[0], Contains("mem.toml:1") && Contains("TOML syntax error"));
}

TEST_CASE("an empty scene lists the missing tables instead of failing inside the parser (found by fuzz_scene)", "[apps][scene]") {
  const auto problems = scene::check_text("", "empty.toml");
  const std::string all = joined(problems);
  CHECK_THAT(all, Contains("[section] is missing") && Contains("[geomech] is missing") && Contains("[[schedule]] is missing"));
  CHECK(scene::check_text("[section]\nwidth = \"4 km\"\ndepth = \"2 km\"\n", "partial.toml").size() >= 4);
}

TEST_CASE("fourd run's [timeshift] defaults are fourd timeshift's (one TimeshiftSettings)", "[apps]") {
  const auto dir = test::temp_dir("scene_timeshift_defaults");
  const std::string path = test::write_file(
      dir / "scene.toml",
      test::replace_once(test::small_scene_text(), "[timeshift]\nwindow = \"80 ms\"\nmax_shift = \"30 ms\"\n", ""));
  const seismic::TimeshiftSettings from_scene = apps::timeshift_settings(scene::load(path)), defaults;
  CHECK(from_scene.method == defaults.method);
  CHECK(from_scene.max_shift == defaults.max_shift);
  CHECK(from_scene.window == defaults.window);
  CHECK(from_scene.min_correlation == defaults.min_correlation);
  CHECK(from_scene.max_strain == defaults.max_strain);
  CHECK(from_scene.smoothing == defaults.smoothing);
  CHECK(from_scene.lateral_smoothing == defaults.lateral_smoothing);
  CHECK(from_scene.strain_smoothing == defaults.strain_smoothing);
  CHECK(from_scene.min_quality == defaults.min_quality);
}

TEST_CASE("an AVO horizon beyond the scene's layers is a scene problem", "[apps]") {
  const auto dir = test::temp_dir("scene_avo_layer");
  const std::string path = test::write_file(
      dir / "scene.toml", test::replace_once(test::small_scene_text(), "method = \"fd\"\n",
                                             "method = \"fd\"\nangles = [\"20 deg\"]\navo_horizon = \"layer_3_base\"\n"));
  const auto problems = scene::check(path);
  REQUIRE(problems.size() == 1);
  CHECK_THAT(problems[0], Catch::Contains("survey.avo_horizon = \"layer_3_base\": the scene's layers with a base horizon are 1 to 2"));
}

TEST_CASE("static moduli: Horsrud (2001) from Vp on request, their sources, and a warning when static exceeds dynamic", "[apps]") {
  // Horsrud's North Sea shale correlation E = 0.076 Vp^3.23 (GPa, km/s): 0.076 * 2^3.23 = 0.713 GPa.
  CHECK(scene::horsrud_E(2000) == Approx(0.076 * std::pow(2.0, 3.23) * 1e9).epsilon(1e-12));
  CHECK(scene::horsrud_E(2000) == Approx(0.7126e9).epsilon(1e-3));
  // Dynamic moduli of vp = 2 vs: nu = (4 - 2) / (2 (4 - 1)) = 1/3, E = rho vs^2 (12 - 4) / 3.
  CHECK(scene::dynamic_poisson(2000, 1000) == Approx(1.0 / 3.0).epsilon(1e-12));
  CHECK(scene::dynamic_young(2000, 1000, 2000) == Approx(2000 * 1e6 * 8.0 / 3.0).epsilon(1e-12));
  const auto dir = test::temp_dir("scene_moduli");
  // The small scene's shale by Horsrud (its nu from [geomech]); the others keep [geomech]'s
  // E, now 20 GPa: above the sand's dynamic E (2200 * 1500^2 * (3 * 2800^2 - 4 * 1500^2) /
  // (2800^2 - 1500^2) = 12.6 GPa), a warning; the shale's 0.71 GPa is below its own 5.6 GPa.
  std::string text = test::replace_once(test::small_scene_text(), "vp = \"2000 m/s\"", "vp = \"2000 m/s\"\nstatic_moduli = \"horsrud\"");
  text = test::replace_once(text, "E = \"5 GPa\"", "E = \"20 GPa\"");
  text = test::replace_once(text, "engine = \"geertsma\"", "engine = \"mdem\"");  // layered stiffness
  const scene::Scene s = scene::load(test::write_file(dir / "scene.toml", text));
  const scene::Material& shale = s.materials.at("shale");
  REQUIRE(shale.E);
  CHECK(*shale.E == Approx(scene::horsrud_E(2000)).epsilon(1e-12));
  CHECK_FALSE(shale.nu.has_value());  // taken from [geomech] where used
  CHECK(shale.nu.value_or(s.geomech.nu) == Approx(0.25));
  CHECK_THAT(shale.E_source, Catch::Contains("Horsrud (2001)"));
  CHECK(shale.nu_source == "[geomech]");
  CHECK(s.materials.at("sand").E_source == "[geomech]");
  bool sand = false, shale_warned = false;
  for (const auto& line : scene::warnings(s)) {
    sand = sand || line.find("materials.sand: the static (drained) E = 20 GPa") != std::string::npos;
    shale_warned = shale_warned || line.find("materials.shale:") != std::string::npos;
  }
  CHECK(sand);
  CHECK_FALSE(shale_warned);
  // Every material by Horsrud ([geomech].static_moduli) and no [geomech] E or nu: nu from Vp/Vs.
  std::string all = test::replace_once(test::small_scene_text(), "E = \"5 GPa\"\nnu = 0.25", "static_moduli = \"horsrud\"");
  all = test::replace_once(all, "engine = \"geertsma\"", "engine = \"mdem\"");
  const scene::Scene sa = scene::load(test::write_file(dir / "all.toml", all));
  for (const auto& [n, m] : sa.materials) {
    INFO(n);
    CHECK(*m.E == Approx(scene::horsrud_E(m.vp)).epsilon(1e-12));
    CHECK(*m.nu == Approx(scene::dynamic_poisson(m.vp, m.vs)).epsilon(1e-12));
    CHECK(m.nu_source == "dynamic, from Vp / Vs");
  }
  // Without Horsrud and without [geomech] E or nu: a problem naming the materials.
  const std::string none = test::write_file(dir / "none.toml", test::replace_once(test::small_scene_text(), "E = \"5 GPa\"\nnu = 0.25", ""));
  const auto problems = scene::check(none);
  REQUIRE(problems.size() == 2);
  CHECK_THAT(problems[0], Catch::Contains("geomech.E is missing") && Catch::Contains("or static_moduli = \"horsrud\""));
  // [geomech]'s Horsrud default and its E together are a conflict too.
  const std::string geo_both = test::write_file(dir / "geo_both.toml", test::replace_once(test::small_scene_text(), "E = \"5 GPa\"", "E = \"5 GPa\"\nstatic_moduli = \"horsrud\""));
  bool geo_conflict = false;
  for (const auto& p : scene::check(geo_both)) geo_conflict = geo_conflict || p.find("geomech.static_moduli = \"horsrud\" with geomech.E given") != std::string::npos;
  CHECK(geo_conflict);
  // E and Horsrud together are a conflict.
  const std::string both = test::write_file(dir / "both.toml", test::replace_once(text, "static_moduli = \"horsrud\"", "static_moduli = \"horsrud\"\nE = \"3 GPa\""));
  bool conflict = false;
  for (const auto& p : scene::check(both)) conflict = conflict || p.find("given with static_moduli = \"horsrud\"") != std::string::npos;
  CHECK(conflict);
}

TEST_CASE("a scene gives an initial pore-pressure profile as depths and pressures", "[apps]") {
  const auto dir = test::temp_dir("scene_pp_profile");
  const std::string good = test::write_file(
      dir / "good.toml", test::replace_once(test::small_scene_text(), "nu = 0.25",
                                            "nu = 0.25\npp_profile_depths = [\"600 m\", \"900 m\"]\npp_profile_values = [\"5.9 MPa\", \"12 MPa\"]"));
  const scene::Scene s = scene::load(good);
  REQUIRE(s.geomech.pp_profile.size() == 2);
  CHECK(s.geomech.pp_profile[1][0] == Approx(900.0));
  CHECK(s.geomech.pp_profile[1][1] == Approx(12e6));
  const std::string bad = test::write_file(
      dir / "bad.toml", test::replace_once(test::small_scene_text(), "nu = 0.25",
                                           "nu = 0.25\npp_profile_depths = [\"600 m\", \"500 m\"]\npp_profile_values = [\"5.9 MPa\"]"));
  const auto problems = scene::check(bad);
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  CHECK_THAT(all, Catch::Contains("has 2 depths and pp_profile_values 1 pressures") && Catch::Contains("the depths must increase"));
}

namespace {
// The small scene at 12 Hz, so that its 10 m FD grid samples sea water (1470 m/s).
std::string water_scene() { return test::replace_once(test::small_scene_text(), "f_peak = \"15 Hz\"", "f_peak = \"12 Hz\""); }
}  // namespace

TEST_CASE("the sea water's velocity defaults to Batzle-Wang brine at the sea-bottom temperature", "[apps]") {
  const auto dir = test::temp_dir("scene_water");
  const scene::Scene s = scene::load(test::write_file(dir / "s.toml", test::small_scene_text()));
  // Sea water at 5 degC, 3.5 % salt and atmospheric pressure is about 1470 m/s (UNESCO); B&W's
  // brine fit, not written for sea water, gives 1468 m/s: bound 0.5 %. Its density, 1028 kg/m^3
  // (sea water at 5 degC: 1027.7), to 0.5 %.
  CHECK(s.water.velocity == Approx(1470).epsilon(0.005));
  CHECK(s.water.density == Approx(1027.7).epsilon(0.005));
  CHECK(s.water.cells == 0);
  const scene::Scene w = scene::load(test::write_file(dir / "w.toml", water_scene() + "\n[water]\ntemperature = \"20 degC\"\n"));
  CHECK(w.water.velocity > s.water.velocity + 40);  // warmer water is faster (~1520 m/s)
  // 2 km of water: the mid-column pressure, 10 MPa, makes it about 16 m/s faster (Batzle-Wang
  // brine, ~1.6 m/s per MPa); at most 30 m/s.
  const scene::Scene d = scene::load(test::write_file(dir / "d.toml", water_scene() + "\n[water]\ndepth = \"2 km\"\n"));
  CHECK(d.water.velocity - s.water.velocity > 10);
  CHECK(d.water.velocity - s.water.velocity < 30);
  CHECK(d.water.cells == 200);
}

TEST_CASE("a water column: whole seismic cells, marine datum only, the old survey keys point to [water]", "[apps]") {
  const auto dir = test::temp_dir("scene_water_column");
  auto problems_of = [&](const std::string& name, const std::string& text) {
    std::string all;
    for (const auto& p : scene::check(test::write_file(dir / name, text))) all += p + "\n";
    return all;
  };
  // 75 m on a 10 m grid: 8 cells, 80 m, and a warning that says so.
  const scene::Scene s = scene::load(test::write_file(dir / "w.toml", water_scene() + "\n[water]\ndepth = \"75 m\"\n"));
  CHECK(s.water.cells == 8);
  std::string warned;
  for (const auto& w : scene::warnings(s)) warned += w;
  CHECK_THAT(warned, Catch::Contains("water.depth = 75 m is modelled as 8 seismic cells, 80 m"));
  CHECK(scene::warnings(scene::load(test::write_file(dir / "w2.toml", water_scene() + "\n[water]\ndepth = \"70 m\"\n"))).empty());
  CHECK_THAT(problems_of("g.toml", test::replace_once(water_scene(), "f_peak = ", "datum = \"ground\"\nf_peak = ") +
                                       "\n[water]\ndepth = \"70 m\"\n"),
             Catch::Contains("survey.datum") && Catch::Contains("a water column is marine"));
  CHECK_THAT(problems_of("t.toml", water_scene() + "\n[water]\ndepth = \"3 m\"\n"),
             Catch::Contains("water.depth") && Catch::Contains("at least half a seismic cell"));
  CHECK_THAT(problems_of("m.toml", test::replace_once(test::small_scene_text(), "f_peak = ", "water_velocity = \"1500 m/s\"\nf_peak = ")),
             Catch::Contains("survey.water_velocity") && Catch::Contains("moved to [water] velocity"));
}
