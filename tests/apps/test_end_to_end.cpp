#include <catch2/catch.hpp>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "apps/manifest.h"
#include "apps/pipeline.h"
#include "apps/scene.h"
#include "core/h5io.h"
#include "geomech/geertsma3d.h"
#include "tests/support/scenes.h"

using namespace fourd;
namespace fs = std::filesystem;

namespace {

std::string status_of(const apps::RunResult& r, const std::string& stage) {
  for (const auto& s : r.stages)
    if (s.name == stage) return s.status;
  return "absent";
}

}  // namespace

TEST_CASE("a small scene runs end to end, writes the output contract and reuses unchanged stages", "[apps][e2e]") {
  const fs::path dir = test::temp_dir("e2e");
  const std::string path = test::write_file(dir / "small.toml", test::small_scene_text());
  const fs::path out = dir / "out";
  apps::RunOptions opt;
  opt.out_dir = out.string();
  opt.verbose = false;
  const apps::RunResult first = apps::run_scene(scene::load(path), opt);
  for (const char* st : {"geomech", "rockphys", "seismic", "attributes", "render"}) CHECK(status_of(first, st) == "ran");

  SECTION("contract datasets exist with their units and grid attributes") {
    const std::string geo = (out / "geomech.h5").string();
    const std::vector<std::pair<std::string, std::string>> geo_sets = {
        {"ux", "m"}, {"uz", "m"}, {"sxx", "Pa"}, {"szz", "Pa"}, {"sxz", "Pa"}, {"pp", "Pa"}, {"surface_uz", "m"}};
    for (int k = 0; k <= 1; ++k)
      for (const auto& [name, units] : geo_sets) {
        const std::string ds = "/step_" + std::to_string(k) + "/" + name;
        INFO(ds);
        REQUIRE(h5_has(geo, ds));
        CHECK(read_dataset_attribute(geo, ds, "units") == units);
        CHECK(std::isfinite(read_dataset_number(geo, ds, "dx")));
      }
    const Field szz = read_field(geo, "/step_0/szz");
    CHECK(szz.grid.dz == Approx(25.0));
    CHECK(read_dataset_number(geo, "/step_0/szz", "z0") == Approx(12.5));
    const std::string rp = (out / "rockphys.h5").string();
    for (const char* name : {"vp", "vs", "rho"}) CHECK(h5_has(rp, std::string("/step_1/") + name));
    CHECK(read_dataset_attribute(rp, "/step_0/vp", "units") == "m/s");
    CHECK(read_dataset_attribute(rp, "/step_0/rho", "units") == "kg/m^3");
    const std::string se = (out / "seismic.h5").string();
    CHECK(std::isfinite(read_dataset_number(se, "/step_1/zero_offset", "dt")));
    CHECK(std::isfinite(read_dataset_number(se, "/step_1/zero_offset", "t0")));
    const std::string at = (out / "attributes.h5").string();
    CHECK(read_dataset_attribute(at, "/step_1/timeshift", "units") == "s");
    CHECK(read_dataset_attribute(at, "/step_1/timeshift_true", "units") == "s");
    CHECK(read_dataset_attribute(at, "/step_1/timeshift_quality", "units") == "1");
    CHECK(read_dataset_attribute(at, "/step_1/timestrain", "units") == "1");
    CHECK(read_dataset_attribute(at, "/step_1/nrms", "units") == "%");
    CHECK(read_dataset_attribute(at, "/step_1/predictability", "units") == "%");
    CHECK(read_root_attribute(at, "timeshift_method") == "dw");
    for (const char* f : {"zero_offset_step_0.sgy", "zero_offset_step_1.sgy", "timeshift_step_1.sgy", "timestrain_step_1.sgy",
                          "timestrain_step_1.png", "timeshift_quality_step_1.png", "timeshift_masked_step_1.png", "nrms_step_1.png",
                          "predictability_step_1.png", "report.html",
                          "vp_base.png", "dvp_step_1.png", "dsigma_zz_eff_step_1.png", "subsidence.png",
                          "compaction.png", "section_step_0.png", "section_step_1.png", "timeshift_step_1.png"})
      CHECK(fs::exists(out / f));
    for (const auto& e : fs::directory_iterator(out)) CHECK(e.path().extension() != ".tmp");
  }

  SECTION("the measured time shift agrees with timeshift_true above the reservoir") {
    const apps::KeyNumbers& kn = first.numbers;
    // Depletion stretches the overburden: the monitor arrives later above the reservoir.
    REQUIRE(kn.max_timeshift_true_above > 0.5e-3);
    // Above the reservoir (windows ending before the reservoir-top reflection) the measured
    // shift comes from the overburden reflector at 500 m. Its RMS difference from the model's
    // vertical shift stays below 25 % of that shift. The bound is the discretisation of the
    // monitor model: a reflector moved by a fraction of a cell is a reflectivity split over
    // two interfaces tau = 2 dx / v = 8.7 ms apart (two-way), whose cross-correlation shift
    // for a Ricker (autocorrelation moments <nu^2> = 1.25 f^2, <nu^4> = 2.19 f^4) is the
    // centroid shift times 1 - 11.5 f^2 tau^2 = 0.80 at f = 15 Hz: up to 20 % of the reflector
    // move; the exploding reflector's Fresnel-zone averaging of the laterally varying
    // stretch (~250 m) adds a few percent near the reservoir edges.
    CHECK(kn.rms_timeshift_error_above < 0.25 * kn.max_timeshift_true_above);
    // And in absolute terms below a tenth of the 4 ms sample interval.
    CHECK(kn.rms_timeshift_error_above < 0.4e-3);
  }

  SECTION("dynamic warping follows the shift through and below the reservoir without a cycle skip") {
    const apps::KeyNumbers& kn = first.numbers;
    REQUIRE(kn.events > 100);
    REQUIRE(kn.max_timeshift_true_events > 15e-3);  // the reservoir's speed-up below it
    // At the events of the model's reflectors, every trace. Measured 1.15 ms RMS of 22.5 ms:
    // the reflector 200 m below the reservoir comes out 2-3 ms earlier than the
    // vertical-incidence truth on the traces over the reservoir, with xcorr as with dw, so it
    // is in the wavefield, not the estimator (docs/validation.md). The bound, 8 % of the
    // largest shift, holds that with a margin and fails for a skipped cycle (a period is
    // 67 ms at 15 Hz).
    CHECK(kn.rms_timeshift_error < 0.08 * kn.max_timeshift_true_events);
    // No skipped cycle: that puts an event off by about a period (67 ms at 15 Hz); every
    // event stays within a quarter period.
    CHECK(kn.max_timeshift_error < 0.25 / 15.0);
  }

  SECTION("the reservoir's R-factor from the measured time strain matches the models' own") {
    const apps::KeyNumbers& kn = first.numbers;
    const auto it = std::find_if(kn.r_factors.begin(), kn.r_factors.end(), [](const auto& r) { return r.layer == "reservoir"; });
    REQUIRE(it != kn.r_factors.end());
    // The reservoir's shift change (22 ms) is measured at its top and base events to about
    // 1 ms (5 %), which the fitted 1 + R inherits; measured 80 against 79.4.
    CHECK(it->measured == Approx(it->from_truth).epsilon(0.1));
    CHECK(it->from_truth > 20);  // a stress-sensitive sand, not the shales' 5
  }

  SECTION("running the unchanged scene again does no work") {
    const apps::RunResult again = apps::run_scene(scene::load(path), opt);
    for (const char* st : {"geomech", "rockphys", "seismic", "attributes", "render"}) CHECK(status_of(again, st) == "reused");
  }

  SECTION("changing only the survey reruns only seismic, attributes and render") {
    const std::string changed = test::write_file(
        dir / "small2.toml", test::replace_once(test::small_scene_text(), "f_peak = \"15 Hz\"", "f_peak = \"10 Hz\""));
    const apps::RunResult r = apps::run_scene(scene::load(changed), opt);
    CHECK(status_of(r, "geomech") == "reused");
    CHECK(status_of(r, "rockphys") == "reused");
    CHECK(status_of(r, "seismic") == "ran");
    CHECK(status_of(r, "attributes") == "ran");
  }

  SECTION("stages a scene does not ask for are skipped") {
    const std::string noseis = test::write_file(
        dir / "small3.toml", test::small_scene_text() + "\n[outputs]\nseismic = false\ntimeshift = false\n");
    const apps::RunResult r = apps::run_scene(scene::load(noseis), opt);
    CHECK(status_of(r, "seismic") == "skipped");
    CHECK(status_of(r, "attributes") == "skipped");
    CHECK(status_of(r, "geomech") == "reused");
  }
}

TEST_CASE("a brine-saturated reservoir follows Gassmann with Batzle-Wang through the pipeline", "[apps][e2e]") {
  const fs::path dir = test::temp_dir("e2e_fluid");
  std::string text = test::small_scene_text() + "\n[outputs]\nseismic = false\ntimeshift = false\npng = false\nreport = false\n";
  const std::string sand = "rho = \"2200 kg/m^3\"\n\n[[layers]]";
  auto scene_with = [&](const std::string& stress) {
    return test::replace_once(text, sand,
                              "rho = \"2200 kg/m^3\"\nfluid = \"brine\"\nporosity = 0.25\nK_min = \"36 GPa\"\n"
                              "salinity = 0.05\ntemperature = \"70 degC\"\nstress_model = \"" + stress + "\"\n\n[[layers]]");
  };
  apps::RunOptions opt;
  opt.verbose = false;
  auto centre_vp = [&](const std::string& stress) {
    const std::string path = test::write_file(dir / (stress + ".toml"), scene_with(stress));
    opt.out_dir = (dir / stress).string();
    apps::run_scene(scene::load(path), opt);
    const Field vp0 = read_field((dir / stress / "rockphys.h5").string(), "/step_0/vp");
    const Field vp1 = read_field((dir / stress / "rockphys.h5").string(), "/step_1/vp");
    const int i = static_cast<int>((2000.0 - vp0.grid.x0) / vp0.grid.dx), k = static_cast<int>((950.0 - vp0.grid.z0) / vp0.grid.dz);
    return std::pair<double, double>{vp0(k, i), vp1(k, i)};
  };
  // Fluid only: depletion by 10 MPa softens the brine, the saturated sand slows slightly.
  const auto [base_none, mon_none] = centre_vp("none");
  CHECK(base_none == 2800.0);
  CHECK(mon_none < base_none);
  CHECK(mon_none > 0.99 * base_none);
  // Frame stiffening (Hertz-Mindlin) outweighs the fluid softening.
  const auto [base_hm, mon_hm] = centre_vp("hertz_mindlin");
  CHECK(base_hm == 2800.0);
  CHECK(mon_hm > 1.02 * base_hm);
}

TEST_CASE("an mdem scene with two compartments and layered stiffness runs through the pipeline", "[apps][e2e]") {
  const fs::path dir = test::temp_dir("e2e_mdem");
  std::string text = test::small_scene_text();
  text = test::replace_once(text, "engine = \"geertsma\"", "engine = \"mdem\"\nsolver = \"explicit\"");
  text = test::replace_once(text, "rho = \"2100 kg/m^3\"", "rho = \"2100 kg/m^3\"\nE = \"2 GPa\"");
  text = test::replace_once(text, "[reservoir]\nmaterial = \"sand\"\nx_left = \"1200 m\"\nx_right = \"2800 m\"\ntop = \"800 m\"\nbottom = \"1100 m\"",
                            "[[reservoirs]]\nname = \"west\"\nmaterial = \"sand\"\nx_left = \"1000 m\"\nx_right = \"1900 m\"\ntop = \"800 m\"\nbottom = \"1100 m\"\n\n"
                            "[[reservoirs]]\nname = \"east\"\nmaterial = \"sand\"\nshape = \"ellipse\"\ncentre = [\"2800 m\", \"950 m\"]\nsemi_axes = [\"600 m\", \"120 m\"]");
  text = test::replace_once(text, "dp = \"-10 MPa\"", "dp = [\"-10 MPa\", \"0 MPa\"]");
  text += "\n[mesh]\nsize_background = \"200 m\"\nsize_reservoir = \"50 m\"\n\n[outputs]\nseismic = false\ntimeshift = false\n";
  const std::string path = test::write_file(dir / "mdem.toml", text);
  const fs::path out = dir / "out";
  apps::RunOptions opt;
  opt.out_dir = out.string();
  opt.verbose = false;
  const apps::RunResult r = apps::run_scene(scene::load(path), opt);
  CHECK(status_of(r, "geomech") == "ran");
  const std::string geo = (out / "geomech.h5").string();
  std::size_t rows = 0, cols = 0;
  const std::vector<double> nodes = read_array(geo, "/mesh/nodes", &rows, &cols);
  CHECK(cols == 2);
  const std::vector<int> tris = read_int_array(geo, "/mesh/triangles", &rows, &cols);
  CHECK(cols == 3);
  CHECK(read_array(geo, "/step_1/cluster_szz").size() == rows);
  CHECK(read_array(geo, "/step_1/node_uz").size() == nodes.size() / 2);
  for (const char* f : {"mesh_quality.png", "mesh_material.png", "mesh_dszz_step_1.png", "mesh_step_1.vtu", "report.html"})
    CHECK(fs::exists(out / f));
  // Only the west compartment is depleted: the compaction is positive over it and zero over
  // the east one (no pressure change, and a stiff neighbour's response is second order).
  const Profile comp = read_profile(geo, "/step_1/compaction");
  const auto at = [&](double x) { return comp.values[static_cast<std::size_t>((x - comp.x0) / comp.dx)]; };
  CHECK(at(1450) > 0);
  CHECK(std::abs(at(2800)) < 0.05 * at(1450));
  // A rerun reuses the stage.
  const apps::RunResult again = apps::run_scene(scene::load(path), opt);
  CHECK(status_of(again, "geomech") == "reused");
}

TEST_CASE("an mdem mesh refused at run time leaves no output directory", "[apps][e2e]") {
  const fs::path dir = test::temp_dir("e2e_mdem_refused");
  std::string text = test::small_scene_text();
  text = test::replace_once(text, "engine = \"geertsma\"", "engine = \"mdem\"");
  text += "\n[mesh]\nmin_angle = 45\n";  // no Delaunay mesh of a real section is that good
  const std::string path = test::write_file(dir / "refused.toml", text);
  apps::RunOptions opt;
  opt.out_dir = (dir / "out").string();
  opt.verbose = false;
  REQUIRE_THROWS_WITH(apps::run_scene(scene::load(path), opt), Catch::Contains("below min_angle_deg = 45"));
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("the stage cache reruns a stage whose file was deleted, truncated or altered, and drops foreign outputs", "[apps][e2e]") {
  const fs::path dir = test::temp_dir("e2e_cache");
  const std::string path = test::write_file(dir / "small.toml", test::small_scene_text());
  const fs::path out = dir / "out";
  apps::RunOptions opt;
  opt.out_dir = out.string();
  opt.verbose = false;
  apps::run_scene(scene::load(path), opt);
  struct Damage {
    const char* file;
    const char* stage;
    const char* how;
  };
  for (const Damage& d : {Damage{"geomech.h5", "geomech", "flip"}, Damage{"zero_offset_step_0.sgy", "seismic", "truncate"},
                          Damage{"attributes.h5", "attributes", "nan"}, Damage{"subsidence.png", "render", "delete"},
                          Damage{"report.html", "render", "flip"}, Damage{"rockphys.h5", "rockphys", "header"}}) {
    INFO(d.file << " " << d.how);
    const fs::path f = out / d.file;
    const std::string original = apps::file_checksum(f.string());
    const auto size = fs::file_size(f);
    if (std::string(d.how) == "delete") {
      fs::remove(f);
    } else if (std::string(d.how) == "truncate") {
      fs::resize_file(f, size / 2);
    } else {
      std::fstream s(f, std::ios::in | std::ios::out | std::ios::binary);
      // flip: a byte in the middle; nan: a float NaN pattern near the end (data); header: the
      // HDF5 superblock signature, so that the file no longer opens.
      const std::streamoff at = std::string(d.how) == "header" ? 1 : std::string(d.how) == "nan" ? size - 4096 : size / 2;
      s.seekp(at);
      const char bytes[4] = {'\x7f', '\xc0', '\x00', '\x00'};
      s.write(bytes, std::string(d.how) == "flip" ? 1 : 4);
    }
    const std::string damaged = fs::exists(f) ? apps::file_checksum(f.string()) : "";
    const apps::RunResult r = apps::run_scene(scene::load(path), opt);
    CHECK(status_of(r, d.stage) == "ran");
    REQUIRE(fs::exists(f));
    if (std::string(d.file) == "report.html")  // it quotes the stages' run times
      CHECK(apps::file_checksum(f.string()) != damaged);
    else
      CHECK(apps::file_checksum(f.string()) == original);  // the rerun is bitwise the same
  }
  // An undamaged directory is reused whole.
  const apps::RunResult again = apps::run_scene(scene::load(path), opt);
  for (const char* st : {"geomech", "rockphys", "seismic", "attributes", "render"}) CHECK(status_of(again, st) == "reused");
  // Outputs the scene does not produce (another scene's, or an option turned off) are removed;
  // files of other kinds are left alone.
  test::write_file(out / "timeshift_step_7.png", "not ours");
  test::write_file(out / "notes.txt", "the user's");
  test::write_file(out / "base.sgy", "the user's SEG-Y");  // not a FourD output name, never listed
  std::string text = test::small_scene_text() + "\n[outputs]\nsegy = false\n";
  const std::string no_segy = test::write_file(dir / "no_segy.toml", text);
  apps::run_scene(scene::load(no_segy), opt);
  CHECK_FALSE(fs::exists(out / "timeshift_step_7.png"));
  CHECK_FALSE(fs::exists(out / "zero_offset_step_0.sgy"));
  CHECK(fs::exists(out / "notes.txt"));
  CHECK(fs::exists(out / "base.sgy"));
  CHECK(fs::exists(out / "seismic.h5"));
  // The seismic stage was reused, and its manifest no longer counts the removed SEG-Y: the
  // next run reuses it again rather than rerunning the FD for a file it need not write.
  const apps::RunResult third = apps::run_scene(scene::load(no_segy), opt);
  CHECK(status_of(third, "seismic") == "reused");
  CHECK(status_of(third, "attributes") == "reused");
}

TEST_CASE("a scene that names a field section compares its synthetic with it in the run", "[apps][e2e]") {
  // The field here is an earlier run's measured time shift: the comparison must give a
  // perfect match, and a scaled copy the L2 misfit of its scale.
  const auto dir = test::temp_dir("e2e_compare");
  const std::string base_scene = test::small_scene_text() + "\n[outputs]\npng = false\nreport = false\n";
  const std::string first = test::write_file(dir / "first.toml", base_scene);
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = (dir / "first").string();
  apps::run_scene(scene::load(first), opt);
  const std::string field = (dir / "first" / "attributes.h5").string();
  const std::string second = test::write_file(
      dir / "second.toml", test::small_scene_text() + "\n[compare]\nfield = \"first/attributes.h5\"\nfield_scale = 0.5\n");
  opt.out_dir = (dir / "second").string();
  const apps::RunResult r = apps::run_scene(scene::load(second), opt);
  CHECK(status_of(r, "compare") == "ran");
  REQUIRE(r.numbers.compared);
  CHECK(r.numbers.compare_pearson == Approx(1.0).epsilon(1e-9));
  CHECK(r.numbers.compare_l2 == Approx(1.0).epsilon(1e-6));  // ||s - s/2|| / ||s/2||
  CHECK(r.numbers.compare_sign_agreement == 1.0);
  for (const char* f : {"compare.json", "compare_side_by_side.png", "compare_difference.png"}) CHECK(fs::exists(dir / "second" / f));
  // Unchanged: reused; the field file changed: rerun.
  CHECK(status_of(apps::run_scene(scene::load(second), opt), "compare") == "reused");
  {
    H5Writer w(field);
    const Field z = read_field((dir / "second" / "attributes.h5").string(), "/step_1/timestrain");
    w.write("/step_1/timeshift", z);
    w.commit();
  }
  CHECK(status_of(apps::run_scene(scene::load(second), opt), "compare") == "ran");
  // A missing field file is a scene problem, found before anything runs.
  const std::string bad = test::write_file(dir / "bad.toml", test::small_scene_text() + "\n[compare]\nfield = \"nowhere.sgy\"\n");
  const auto problems = scene::check(bad);
  REQUIRE(problems.size() == 1);
  CHECK_THAT(problems[0], Catch::Contains("compare.field = \"nowhere.sgy\": no such file"));
}

TEST_CASE("a scene without waveform needs runs the convolutional fast path, with angle stacks", "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_convolution");
  std::string text = test::replace_once(test::small_scene_text(), "method = \"fd\"\n", "angles = [\"15 deg\", \"30 deg\"]\n");
  text += "\n[outputs]\npng = false\nreport = false\n";
  const std::string path = test::write_file(dir / "conv.toml", text);
  CHECK(scene::survey_method(scene::load(path)) == "convolution");
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = (dir / "out").string();
  const apps::RunResult r = apps::run_scene(scene::load(path), opt);
  const std::string se = (dir / "out" / "seismic.h5").string();
  CHECK(read_root_attribute(se, "method") == "convolution");
  for (int k = 0; k <= 1; ++k)
    for (const char* d : {"zero_offset", "angle_15", "angle_30"}) {
      INFO(d);
      CHECK(h5_has(se, "/step_" + std::to_string(k) + "/" + d));
      CHECK(fs::exists(dir / "out" / (std::string(d) + "_step_" + std::to_string(k) + ".sgy")));
    }
  // Vertical rays and no FD dispersion: the measured shift follows the models' own to well
  // under the FD path's 5 % (a tenth of a 4 ms sample, 0.4 ms, at the events).
  CHECK(r.numbers.rms_timeshift_error < 0.4e-3);
  // AVO at the reservoir top: intercept and gradient per trace and their changes; the
  // depleted sand stiffens, so its intercept grows.
  const std::string at = (dir / "out" / "attributes.h5").string();
  for (const char* d : {"r0", "g", "d_r0", "d_g"}) CHECK(h5_has(at, std::string("/step_1/avo/reservoir_top/") + d));
  CHECK(h5_has(at, "/step_0/avo/reservoir_top/r0"));
  REQUIRE(r.numbers.avo_horizon == "reservoir_top");
  CHECK(r.numbers.avo_r0_monitor > r.numbers.avo_r0_base);
  // shale2 (2300 m/s, 2200 kg/m^3) over the sand (2800, 2200) at normal incidence: 0.0980; the
  // line fitted to the Zoeppritz values at 0-30 degrees meets the axis near it (the
  // coefficient curves in sin^2 theta, which moves the fitted intercept by 1-2 %).
  CHECK(r.numbers.avo_r0_base == Approx((2800.0 - 2300.0) / (2800.0 + 2300.0)).epsilon(0.02));
  // A bad horizon is a scene problem.
  const std::string bad = test::write_file(dir / "bad.toml", test::replace_once(text, "angles = ", "avo_horizon = \"top\"\nangles = "));
  const auto problems = scene::check(bad);
  REQUIRE(problems.size() == 1);
  CHECK_THAT(problems[0], Catch::Contains("survey.avo_horizon = \"top\": must be reservoir_top, reservoir_base or layer_<n>_base"));
}

TEST_CASE("signs in words: injection reads as uplift and expansion, depletion as subsidence and compaction", "[apps][e2e]") {
  CHECK(apps::surface_words(0.1268) == "surface subsidence 0.1268 m");
  CHECK(apps::surface_words(-0.1268) == "surface uplift 0.1268 m");
  CHECK(apps::compaction_words(0.151) == "reservoir compaction 0.151 m");
  CHECK(apps::compaction_words(-0.151) == "reservoir expansion 0.151 m");
  CHECK(std::string(apps::shift_word(2e-4)) == "slowdown");
  CHECK(std::string(apps::shift_word(-0.03)) == "speed-up");
  // The geomechanics of an injection: the signed extremes have the injection's signs.
  const auto dir = test::temp_dir("e2e_injection");
  const std::string text = test::replace_once(test::small_scene_text(), "dp = \"-10 MPa\"", "dp = \"3 MPa\"") +
                           "\n[outputs]\nseismic = false\ntimeshift = false\npng = false\nreport = false\n";
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = (dir / "out").string();
  const apps::RunResult r = apps::run_scene(scene::load(test::write_file(dir / "inject.toml", text)), opt);
  CHECK(r.numbers.surface_uz_extreme < 0);
  CHECK(r.numbers.compaction_extreme < 0);
  CHECK(r.numbers.max_subsidence == Approx(-r.numbers.surface_uz_extreme));
}

TEST_CASE("the R the models imply outside the reservoir is the scene's r_factor", "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_implied_r");
  const std::string text = test::small_scene_text() + "\n[outputs]\nseismic = false\ntimeshift = false\npng = false\nreport = false\n";
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = (dir / "out").string();
  const apps::RunResult r = apps::run_scene(scene::load(test::write_file(dir / "s.toml", text)), opt);
  bool shale = false, sand = false;
  for (const auto& ir : r.numbers.implied_r) {
    INFO(ir.material << (ir.in_reservoir ? " inside" : " outside"));
    if (ir.material == "shale" && !ir.in_reservoir) {
      shale = true;
      // dV/V = -R eps_zz cell by cell (rockphys r_factor), with the strain interpolated from the
      // 50 x 25 m reporting grid onto the 10 m cells: the ratio holds to the interpolation's
      // departure from the strain the builder used, a fraction of a percent.
      CHECK(ir.r == Approx(5.0).epsilon(0.02));
    }
    if (ir.material == "sand" && ir.in_reservoir) {
      sand = true;
      CHECK(ir.r > 20);  // Hertz-Mindlin, not a strain law
    }
  }
  CHECK(shale);
  CHECK(sand);
}

TEST_CASE("the default scene, Valhall-like (thesis §3.3.1), compacts uniaxially and arches stress toward the reservoir's edges", "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_valhall");
  std::ifstream in(std::string(FOURD_SOURCE_DIR) + "/data/scenes/default.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text += "\n[outputs]\nseismic = false\ntimeshift = false\npng = false\nreport = false\n";
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = (dir / "out").string();
  const apps::RunResult r = apps::run_scene(scene::load(test::write_file(dir / "valhall.toml", text)), opt);
  // A reservoir 44 times wider than thick compacts as a laterally confined layer at its centre:
  // c_m h dp with c_m = (1 + nu)(1 - 2 nu) / (E (1 - nu)) = 1.0e-10 /Pa: 0.540 m. The edges
  // and the soft surroundings (E 1.4-7.4 GPa against the chalk's 9) let the centre compact a
  // little more; bound 5 %.
  const double cm = (1 + 0.2) * (1 - 0.4) / (9e9 * 0.8);
  CHECK(r.numbers.max_compaction == Approx(cm * 180 * 30e6).epsilon(0.05));
  // The mean effective stress change (Figs 3.8-3.9): large inside, small in the over- and
  // underburden, larger toward the reservoir's edges than at its centre (arching).
  const std::string geo = (dir / "out" / "geomech.h5").string();
  const Field sxx0 = read_field(geo, "/step_0/sxx"), szz0 = read_field(geo, "/step_0/szz"), pp0 = read_field(geo, "/step_0/pp");
  const Field sxx1 = read_field(geo, "/step_1/sxx"), szz1 = read_field(geo, "/step_1/szz"), pp1 = read_field(geo, "/step_1/pp");
  const Grid2D& g = sxx0.grid;
  auto dmean = [&](double x, double z) {
    const int i = static_cast<int>(std::lround((x - g.x0) / g.dx)), k = static_cast<int>(std::lround((z - g.z0) / g.dz));
    return 0.5 * (sxx1(k, i) - sxx0(k, i) + szz1(k, i) - szz0(k, i)) - (pp1(k, i) - pp0(k, i));
  };
  const double centre = dmean(12000, 2890), near_edge = dmean(8500, 2890);
  CHECK(centre > 10e6);
  CHECK(near_edge > centre);
  CHECK(std::abs(dmean(12000, 1500)) < 0.05 * centre);  // overburden
  CHECK(std::abs(dmean(12000, 3600)) < 0.05 * centre);  // underburden
}

TEST_CASE("the datum: the water fills the seabed's subsidence at sea level, the receivers move with the ground on land", "[apps][e2e]") {
  // At the top of the section timeshift_true is the datum's term alone: with the surface rock
  // filling the subsidence u (fixed datum) 2 u / v_top; at sea level the water's 2 u / v_w
  // instead; on land nothing. The first sample (4 ms, 4 m down) adds the shallow rock's
  // strain, (1 + R) eps_zz t, a few 1e-6 ms: bounds 1 % of the datum term. The default water
  // velocity is Batzle-Wang's (1468 m/s at 5 degC); 1500 m/s is given here.
  const auto dir = test::temp_dir("e2e_datum");
  const std::string base = test::replace_once(test::small_scene_text(), "method = \"fd\"\n", "") +
                           "\n[outputs]\npng = false\nreport = false\n";
  std::map<std::string, double> first;
  std::map<std::string, Field> measured;
  double u = 0, v_top = 2000;
  for (const char* datum : {"fixed", "sea_level", "ground"}) {
    const std::string text = test::replace_once(base, "f_peak = ", std::string("datum = \"") + datum + "\"\nf_peak = ") +
                             "\n[water]\nvelocity = \"1500 m/s\"\n";
    apps::RunOptions opt;
    opt.verbose = false;
    opt.out_dir = (dir / datum).string();
    apps::run_scene(scene::load(test::write_file(dir / (std::string(datum) + ".toml"), text)), opt);
    const Field tt = read_field((dir / datum / "attributes.h5").string(), "/step_1/timeshift_true");
    const int j = tt.grid.nx / 2;
    first[datum] = tt(1, j);
    measured[datum] = read_field((dir / datum / "attributes.h5").string(), "/step_1/timeshift");
    u = read_profile((dir / datum / "geomech.h5").string(), "/step_1/surface_uz").values[tt.grid.nx / 2];  // 50 m grid, 50 m traces
  }
  REQUIRE(u > 0.01);
  CHECK(first["fixed"] == Approx(2 * u / v_top).epsilon(0.01));
  CHECK(first["sea_level"] == Approx(2 * u / 1500.0).epsilon(0.01));
  CHECK(std::abs(first["ground"]) < 0.01 * 2 * u / v_top);
  // The static moves the monitor's traces themselves: the measured shift of the fixed datum
  // exceeds the ground datum's by 2 u / v_top at the overburden reflector (500 m, 0.5 s),
  // to a tenth of it (the parabolic sub-sample step of two nearly equal inputs).
  const Field& mf = measured["fixed"];
  const Field& mg = measured["ground"];
  const int j = mf.grid.nx / 2, k = static_cast<int>(std::lround(0.5 / mf.grid.dz));
  CHECK(mf(k, j) - mg(k, j) == Approx(2 * u / v_top).epsilon(0.1));
}

TEST_CASE("a water column: the seabed reflects at 2 D / v_w, every event and timeshift_true move by the water's time, and the sea fills the seabed's subsidence", "[apps][e2e]") {
  // The small scene (FD, 12 Hz so the 10 m grid samples the water) without and with 100 m of
  // water (1500 m/s, 1025 kg/m^3) and with the seabed's reflection muted.
  const auto dir = test::temp_dir("e2e_water");
  const std::string base = test::replace_once(test::small_scene_text(), "f_peak = \"15 Hz\"", "f_peak = \"12 Hz\"") +
                           "\n[outputs]\npng = false\nreport = false\n";
  const std::string water = "\n[water]\nvelocity = \"1500 m/s\"\ndensity = \"1025 kg/m^3\"\n";
  std::map<std::string, std::string> texts{{"none", base + water},
                                           {"sea", base + water + "depth = \"100 m\"\n"},
                                           {"muted", base + water + "depth = \"100 m\"\nseabed_reflection = false\n"}};
  std::map<std::string, Field> section, truth;
  double u = 0;
  for (const auto& [name, text] : texts) {
    apps::RunOptions opt;
    opt.verbose = false;
    opt.out_dir = (dir / name).string();
    apps::run_scene(scene::load(test::write_file(dir / (name + ".toml"), text)), opt);
    section[name] = read_field((dir / name / "seismic.h5").string(), "/step_0/zero_offset");
    truth[name] = read_field((dir / name / "attributes.h5").string(), "/step_1/timeshift_true");
    u = read_profile((dir / name / "geomech.h5").string(), "/step_1/surface_uz").values[truth[name].grid.nx / 2];
  }
  REQUIRE(u > 0.1);
  const double t_w = 2 * 100 / 1500.0, dt = section["sea"].grid.dz, v_top = 2000;
  const int j = section["sea"].grid.nx / 2;
  auto peak = [&](const Field& f, double t0, double t1, int& at) {
    double best = 0;
    for (int k = static_cast<int>(std::ceil(t0 / dt)); k <= static_cast<int>(std::floor(t1 / dt)); ++k)
      if (std::abs(f(k, j)) > std::abs(best)) best = f(k, j), at = k;
    return best;
  };
  // The seabed: the largest event, at t_w to a sample. Its amplitude, by the exploding
  // reflector in the constant-density half-velocity medium, is not exactly the impedance
  // contrast at so strong a velocity jump (half its source sheet lies in the rock and
  // transmits into the water: 0.855 of it measured); within 20 %. The convolution's (an exact
  // coefficient per interface) is tested in test_convolution.cpp. Muted, it is gone.
  const double r_seabed = (2100 * 2000.0 - 1025 * 1500.0) / (2100 * 2000.0 + 1025 * 1500.0);
  int k_sb = 0, k_any = 0;
  CHECK(peak(section["sea"], t_w - 0.03, t_w + 0.03, k_sb) == Approx(r_seabed).epsilon(0.2));
  CHECK(std::abs(k_sb * dt - t_w) <= dt);
  CHECK(std::abs(peak(section["sea"], 0.0, 1.5, k_any)) == Approx(std::abs(section["sea"](k_sb, j))));
  int k_m = 0;
  CHECK(std::abs(peak(section["muted"], t_w - 0.03, t_w + 0.03, k_m)) < 0.02 * r_seabed);
  // The first reflector (500 m, 0.5 s below the seabed) arrives t_w later.
  int k_none = 0, k_sea = 0;
  peak(section["none"], 0.45, 0.55, k_none);
  peak(section["sea"], 0.45 + t_w, 0.55 + t_w, k_sea);
  CHECK(std::abs((k_sea - k_none) * dt - t_w) <= dt);
  // timeshift_true with the water in the models equals the seabed datum's (its static
  // 2 u (1 / v_w - 1 / v_top)) t_w later, at the reflectors above, in and below the reservoir:
  // to 5 % of the water's term (the seabed's uz is read from the reporting grid's top row,
  // 12.5 m down, in one and from the surface in the other), plus 2 % of the truth's change over
  // a sample (linear interpolation a third of a sample off). The times lie inside layers:
  // at a moving interface the truth has a kink that interpolation would blur.
  const Field& ts = truth["sea"];
  const Field& tn = truth["none"];
  const double water_term = 2 * u * (1 / 1500.0 - 1 / v_top);
  for (double t : {0.02, 0.3, 0.66, 0.88, 1.04, 1.2}) {  // whole samples below the seabed
    const double f = (t + t_w) / dt;
    const int k0 = static_cast<int>(f);
    const double with_water = (1 - (f - k0)) * ts(k0, j) + (f - k0) * ts(k0 + 1, j);
    const double without = tn(static_cast<int>(std::lround(t / dt)), j);
    INFO("t = " << t << " s below the seabed: " << with_water * 1e3 << " ms with the water, " << without * 1e3 << " ms without");
    CHECK(std::abs(with_water - without) < 0.05 * water_term + 0.02 * std::abs(without - tn(static_cast<int>(std::lround(t / dt)) + 1, j)));
  }
  // 20 m below the seabed (past the cell its sub-cell move mixes) the shift is the sea's
  // thickening, 2 u / v_w, and the shallow rock's strain, (1 + R) eps_zz t with eps_zz ~ u / L
  // ~ 1e-4 over the 1.6 km bowl: 0.012 ms, under 5 % of the first.
  CHECK(ts(static_cast<int>(std::lround(t_w / dt)) + 5, j) == Approx(2 * u / 1500.0).epsilon(0.05));
  // At the seabed and in the sea above it (moved with the seabed, nothing reflects there) the
  // shift is the seabed's 2 u / v_w.
  CHECK(ts(static_cast<int>(std::lround(t_w / dt)), j) == Approx(2 * u / 1500.0).epsilon(0.01));
  CHECK(ts(static_cast<int>(std::lround(0.5 * t_w / dt)), j) == Approx(2 * u / 1500.0).epsilon(0.01));
}

TEST_CASE("geertsma3d runs the pipeline on the section through a disc's axis and subsides less than the 2D section", "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_geertsma3d");
  const std::string text2d = test::small_scene_text() + "\n[outputs]\nseismic = false\ntimeshift = false\npng = false\nreport = false\n";
  const std::string text3d = test::replace_once(text2d, "engine = \"geertsma\"", "engine = \"geertsma3d\"");
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = (dir / "2d").string();
  const apps::RunResult r2 = apps::run_scene(scene::load(test::write_file(dir / "2d.toml", text2d)), opt);
  opt.out_dir = (dir / "3d").string();
  const apps::RunResult r3 = apps::run_scene(scene::load(test::write_file(dir / "3d.toml", text3d)), opt);
  // The small scene's reservoir (1600 m wide, 800-1100 m, E = 5 GPa, nu = 0.25, dp = -10 MPa)
  // as a disc of radius 800 m: the surface on its axis is Geertsma's closed form; the reporting
  // column nearest the axis is 25 m off it, which changes u_z by O((25 / 950)^2) ~ 1e-3.
  const geomech::Geertsma3D g(5e9, 0.25, 1.0, geomech::DiscReservoir{800, 800, 1100});
  const Profile su = read_profile((dir / "3d" / "geomech.h5").string(), "/step_1/surface_uz");
  const int ic = static_cast<int>(std::lround((2000 - su.x0) / su.dx));
  CHECK(su.values[ic] == Approx(g.axis_uz(0.0, -10e6)).epsilon(0.005));
  // A disc subsides less than a reservoir infinitely long out of the plane.
  CHECK(r3.numbers.max_subsidence < 0.8 * r2.numbers.max_subsidence);
  CHECK(r3.numbers.surface_uz_extreme > 0);
  // A reservoir that is not a rectangle is refused.
  std::string ellipse = test::replace_once(text3d, "x_left = \"1200 m\"\nx_right = \"2800 m\"\ntop = \"800 m\"\nbottom = \"1100 m\"",
                                           "centre = [\"2000 m\", \"950 m\"]\nsemi_axes = [\"800 m\", \"150 m\"]");
  bool refused = false;
  for (const auto& p : scene::check(test::write_file(dir / "ellipse.toml", ellipse)))
    refused = refused || p.find("geertsma3d\": the reservoir must be a rectangle") != std::string::npos;
  CHECK(refused);
}

TEST_CASE("the injection-fractures scene: the reservoir fractures, the fractures slow Vp and delay the events below", "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_injection_fractures");
  std::ifstream in(std::string(FOURD_SOURCE_DIR) + "/data/scenes/injection_fractures.toml");
  const std::string text = std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()) +
                           "\n[outputs]\npng = false\nreport = false\n";
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = dir.string();
  const apps::RunResult r = apps::run_scene(scene::load(test::write_file(dir / "s.toml", text)), opt);
  const std::string g = (dir / "geomech.h5").string(), rp = (dir / "rockphys.h5").string();
  std::size_t rows = 0, cols = 0;
  const std::vector<double> cracks = read_array(g, "/step_1/cracks", &rows, &cols);
  REQUIRE(cols == 6);
  CHECK(rows > 500);  // most of the reservoir fractures (fourd validate mdem.injection_fractures: 1051)
  // Vp with the cracks is lower than without them inside the reservoir, and only there.
  const Field vp = read_field(rp, "/step_1/vp"), nc = read_field(rp, "/step_1/vp_no_cracks");
  double lowest = 0, outside = 0;
  for (int k = 0; k < vp.grid.nz; ++k)
    for (int i = 0; i < vp.grid.nx; ++i) {
      const double d = vp(k, i) / nc(k, i) - 1, x = vp.grid.x(i), z = vp.grid.z(k);
      const bool in_res = std::pow((x - 4000) / 1000, 2) + std::pow((z - 1500) / 100, 2) <= 1.05;
      if (in_res) lowest = std::min(lowest, d);
      else outside = std::max(outside, std::abs(d));
    }
  CHECK(lowest < -0.01);
  CHECK(outside == 0.0);
  // The events below the reservoir are late (a slowdown), as the truth says.
  CHECK(r.numbers.centre_below_true > 1e-3);
  CHECK(r.numbers.centre_below_measured > 0.5 * r.numbers.centre_below_true);
}

namespace {

// A 2000 m x 200 m reservoir at 2.5 km depleted by 20 MPa beside a fault dipping 80 deg (friction
// 20 deg), on the modified DEM: the fault tests' scene.
std::string fault_scene() {
  return R"([section]
width = "12 km"
depth = "5 km"

[grid]
dx = "100 m"
dz = "50 m"

[materials.rock]
vp = "3000 m/s"
vs = "1600 m/s"
rho = "2200 kg/m^3"

[[layers]]
material = "rock"

[reservoir]
material = "rock"
x_left = "5000 m"
x_right = "7000 m"
top = "2500 m"
bottom = "2700 m"

[[faults]]
name = "east"
points = [[7200, 1500], [6800, 3700]]
friction_angle = "20 deg"

[geomech]
engine = "mdem"
solver = "explicit"
explicit_start = "previous"
damping = "fire"
E = "10 GPa"
nu = 0.25
k0 = 0.6

[mesh]
size_background = "500 m"
size_reservoir = "50 m"

[[schedule]]
name = "depleted"
dp = "-20 MPa"

[outputs]
seismic = false
timeshift = false
png = false
report = false
)";
}

}  // namespace

TEST_CASE("a sliding fault slips along its length and writes its RSD; a locked one does not; faults need the modified DEM", "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_fault");
  const std::string text = fault_scene();
  std::map<std::string, double> largest;
  for (const char* state : {"sliding", "locked"}) {
    apps::RunOptions opt;
    opt.verbose = false;
    opt.out_dir = (dir / state).string();
    const std::string t = test::replace_once(text, "friction_angle = \"20 deg\"", std::string("friction_angle = \"20 deg\"\nstate = \"") + state + "\"");
    apps::run_scene(scene::load(test::write_file(dir / (std::string(state) + ".toml"), t)), opt);
    const std::string g = (dir / state / "geomech.h5").string();
    std::size_t rows = 0, cols = 0;
    const std::vector<double> rsd = read_array(g, "/faults/east/rsd", &rows, &cols);
    const std::vector<double> z = read_array(g, "/faults/east/z");
    REQUIRE(rows == 2);  // step 0 and the depletion
    REQUIRE(cols == z.size());
    CHECK(cols > 40);  // every 50 m along the 2.2 km fault
    double m = 0;
    for (std::size_t q = 0; q < cols; ++q) {
      CHECK(rsd[q] == 0.0);  // step 0
      m = std::max(m, std::abs(rsd[cols + q]));
    }
    largest[state] = m;
  }
  // The depletion's 0.3 m of compaction beside it drives slip of centimetres on the sliding
  // fault; the locked fault is continuous rock: no slip.
  CHECK(largest["sliding"] > 0.01);
  CHECK(largest["locked"] == 0.0);
  std::string all;
  for (const auto& p : scene::check(test::write_file(dir / "geertsma.toml", test::replace_once(text, "engine = \"mdem\"", "engine = \"geertsma\""))))
    all += p + "\n";
  CHECK_THAT(all, Catch::Contains("faults need the modified DEM"));
  all.clear();
  for (const auto& p : scene::check(test::write_file(dir / "fem.toml", test::replace_once(text, "solver = \"explicit\"", "solver = \"fem\""))))
    all += p + "\n";
  CHECK_THAT(all, Catch::Contains("geomech.solver") && Catch::Contains("sliding needs the explicit DEM cycle"));
}

TEST_CASE("a fault's friction lowered at a later step (triggered slip, thesis §2.6) slips more from that step; the trigger's keys are checked",
          "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_fault_trigger");
  std::string text = test::replace_once(fault_scene(), "friction_angle = \"20 deg\"",
                                        "friction_angle = \"30 deg\"\nreduced_friction_angle = \"5 deg\"\nreduced_from_step = 2");
  text = test::replace_once(text, "dp = \"-20 MPa\"\n", "dp = \"-20 MPa\"\n\n[[schedule]]\nname = \"same pressure, weaker fault\"\ndp = \"-20 MPa\"\n");
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = (dir / "run").string();
  apps::run_scene(scene::load(test::write_file(dir / "s.toml", text)), opt);
  std::size_t rows = 0, cols = 0;
  const std::vector<double> rsd = read_array((dir / "run" / "geomech.h5").string(), "/faults/east/rsd", &rows, &cols);
  REQUIRE(rows == 3);
  double m1 = 0, m2 = 0;
  for (std::size_t q = 0; q < cols; ++q) m1 = std::max(m1, std::abs(rsd[cols + q])), m2 = std::max(m2, std::abs(rsd[2 * cols + q]));
  // Same load, friction 30 -> 5 deg: the fault slips further at the second step.
  CHECK(m2 > 1.5 * m1);
  std::string all;
  for (const auto& p : scene::check(test::write_file(dir / "half.toml", test::replace_once(text, "reduced_from_step = 2\n", ""))))
    all += p + "\n";
  CHECK_THAT(all, Catch::Contains("faults[0].reduced_from_step") && Catch::Contains("needs both"));
  all.clear();
  for (const auto& p : scene::check(test::write_file(dir / "late.toml", test::replace_once(text, "reduced_from_step = 2", "reduced_from_step = 3"))))
    all += p + "\n";
  CHECK_THAT(all, Catch::Contains("reduced_from_step = 3"));
}

TEST_CASE("the fault reactivation scene (thesis §5.4, Elgin-Franklin-like) runs to time shifts: the larger throw slides more, "
          "locked faults arch the stress between the compartments, sliding relieves it", "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_fault_reactivation");
  std::ifstream in(std::string(FOURD_SOURCE_DIR) + "/data/scenes/fault_reactivation.toml");
  const std::string scene_text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string outputs = "\n[outputs]\npng = false\nreport = false\n";
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = (dir / "sliding").string();
  const apps::RunResult r = apps::run_scene(scene::load(test::write_file(dir / "sliding.toml", scene_text + outputs)), opt);
  // Locked: both faults continuous rock; geomech only.
  const std::string trigger = "friction_angle = \"30 deg\"\nreduced_friction_angle = \"10 deg\"\nreduced_from_step = 2";
  std::string locked_text = test::replace_once(scene_text, "name = \"west\"\n" + trigger, "name = \"west\"\nstate = \"locked\"");
  locked_text = test::replace_once(locked_text, "name = \"east\"\n" + trigger, "name = \"east\"\nstate = \"locked\"");
  opt.out_dir = (dir / "locked").string();
  apps::run_scene(scene::load(test::write_file(dir / "locked.toml", locked_text + "\n[outputs]\nseismic = false\ntimeshift = false\npng = false\nreport = false\n")), opt);

  auto largest = [](const std::string& file, const std::string& fault, std::size_t step) {
    std::size_t rows = 0, cols = 0;
    const std::vector<double> rsd = read_array(file, "/faults/" + fault + "/rsd", &rows, &cols);
    double m = 0;
    for (std::size_t q = 0; q < cols; ++q) m = std::max(m, std::abs(rsd[step * cols + q]));
    return m;
  };
  const std::string gs = (dir / "sliding" / "geomech.h5").string(), gl = (dir / "locked" / "geomech.h5").string();
  // Fig 5.13: the 200 m throw slides more than the 75 m one, by far more once the faults are
  // weakened (step 2); a locked fault not at all.
  // Measured: 0.222 and 0.017 m at 30 deg, 1.23 and 0.97 m at 10 deg.
  CHECK(largest(gs, "east", 1) > 2 * largest(gs, "west", 1));
  CHECK(largest(gs, "west", 1) > 1e-3);
  CHECK(largest(gs, "east", 2) > 2 * largest(gs, "east", 1));
  CHECK(largest(gs, "east", 2) > largest(gs, "west", 2));
  CHECK(largest(gl, "east", 2) == 0.0);
  // Fig 5.11-5.12: the rock between the middle and east compartments (the hanging wall between
  // their tops, 5275-5475 m, within 250 m east of the fault) gains vertical stress with the
  // faults locked, less with them sliding, and loses it once they are weak.
  const Field s0 = read_field(gs, "/step_0/szz"), ss = read_field(gs, "/step_1/szz"), sl = read_field(gl, "/step_1/szz");
  const Field l0 = read_field(gl, "/step_0/szz"), sw = read_field(gs, "/step_2/szz");
  double d_sliding = 0, d_locked = 0, d_weak = 0;
  int n = 0;
  for (int k = 0; k < s0.grid.nz; ++k)
    for (int i = 0; i < s0.grid.nx; ++i) {
      const double z = s0.grid.z(k), x = s0.grid.x(i), fx = 11500 + (z - 5475) * 0.57735026918962576;
      if (z < 5300 || z > 5450 || x < fx + 50 || x > fx + 250) continue;
      d_sliding += ss(k, i) - s0(k, i);
      d_locked += sl(k, i) - l0(k, i);
      d_weak += sw(k, i) - s0(k, i);
      ++n;
    }
  REQUIRE(n > 10);
  // Measured: +1.15 MPa locked, +0.54 MPa sliding at 30 deg, -1.63 MPa at 10 deg (Fig 5.12's
  // decrease where the locked model arches).
  CHECK(d_locked > 0);
  CHECK(d_sliding < 0.75 * d_locked);
  CHECK(d_weak < 0);
  // The slipping fault fails a few clusters beside it; their cracks change Vp there only.
  std::size_t rows = 0, cols = 0;
  read_array(gs, "/step_2/cracks", &rows, &cols);
  CHECK(rows >= 1);
  const std::string rp = (dir / "sliding" / "rockphys.h5").string();
  const Field vp = read_field(rp, "/step_2/vp"), nc = read_field(rp, "/step_2/vp_no_cracks");
  double near = 0, far = 0;
  for (int k = 0; k < vp.grid.nz; ++k)
    for (int i = 0; i < vp.grid.nx; ++i) {
      const double d = std::abs(vp(k, i) / nc(k, i) - 1);
      const double z = vp.grid.z(k), x = vp.grid.x(i);
      if (std::hypot(x - 11540, z - 5525) < 500) near = std::max(near, d); else far = std::max(far, d);
    }
  CHECK(near > 0.0);
  CHECK(far == 0.0);
  // The overburden stretches: a slowdown above the reservoir, as the models' truth says.
  CHECK(r.numbers.centre_below_true > 0);
  CHECK(r.numbers.centre_below_measured > 0.5 * r.numbers.centre_below_true);
}

TEST_CASE("the Table 2.1 particle scene runs end to end: compaction and subsidence reach geomech.h5 and the seismic", "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_table21_particles");
  std::ifstream in(std::string(FOURD_SOURCE_DIR) + "/data/scenes/table21_particles.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // coarser disks (about 1,600) and the convolutional survey keep the test short
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  };
  replace("particle_radius = \"20 m\"", "particle_radius = \"90 m\"");
  replace("method = \"fd\"", "method = \"convolution\"");
  text += "\n[outputs]\npng = false\nreport = false\n";
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = dir.string();
  const apps::RunResult r = apps::run_scene(scene::load(test::write_file(dir / "s.toml", text)), opt);
  const std::string g = (dir / "geomech.h5").string();
  const Field uz = read_field(g, "/step_1/uz"), szz0 = read_field(g, "/step_0/szz"), szz1 = read_field(g, "/step_1/szz");
  // the reservoir's middle (x = 5 km, z = 2250 m) compacts: its top moves down more than its bottom
  auto at = [&](const Field& f, double x, double z) {
    const int i = static_cast<int>(std::lround((x - f.grid.x0) / f.grid.dx));
    const int k = static_cast<int>(std::lround((z - f.grid.z0) / f.grid.dz));
    return f(k, i);
  };
  CHECK(at(uz, 5000, 2050) > at(uz, 5000, 2450) + 0.05);
  CHECK(at(uz, 5000, 100) > 0.05);  // subsidence (z down positive)
  // the overburden's total vertical stress hardly changes; the reservoir's effective stress rises
  CHECK(std::fabs(at(szz1, 5000, 1000) - at(szz0, 5000, 1000)) < 1e6);
  CHECK(r.numbers.centre_below_true != 0.0);
}

TEST_CASE("a fault of particles in the Table 2.1 particle scene writes its RSD to geomech.h5: normal slip beside the depleted "
          "reservoir",
          "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_particles_fault");
  std::ifstream in(std::string(FOURD_SOURCE_DIR) + "/data/scenes/table21_particles.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = test::replace_once(text, "particle_radius = \"20 m\"", "particle_radius = \"90 m\"");
  text = test::replace_once(text, "method = \"fd\"", "method = \"convolution\"");
  // a Table 2.3 fault dipping 60 deg away from the reservoir's right edge (x = 7 km), the
  // reservoir in its foot wall (thesis Fig 2.13)
  text += "\n[[faults]]\nname = \"east\"\npoints = [[7200, 1609], [7940, 2891]]\nfriction_angle = \"16.7 deg\"\n"
          "normal_stiffness = \"1 GN/m\"\nshear_stiffness = \"0.5 GN/m\"\n\n[outputs]\npng = false\nreport = false\n";
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = dir.string();
  apps::run_scene(scene::load(test::write_file(dir / "s.toml", text)), opt);
  const std::string g = (dir / "geomech.h5").string();
  std::size_t rows = 0, cols = 0;
  const std::vector<double> rsd = read_array(g, "/faults/east/rsd", &rows, &cols);
  const std::vector<double> z = read_array(g, "/faults/east/z");
  REQUIRE(rows == 2);
  REQUIRE(cols == z.size());
  CHECK(cols >= 7);  // every disk diameter (180 m) along 1480 m
  double normal = 0;
  for (std::size_t q = 0; q < cols; ++q) normal = std::max(normal, -rsd[cols + q]);  // t down-dip, + side the foot wall
  CHECK(normal > 0.005);  // the hanging wall slides down beside 0.13 m of compaction
}

TEST_CASE("the dem_contacts stress model: the particle engine's own contacts, Hertz-Mindlin per contact force, stiffen the "
          "depleted chalk as the effective stress's cube root",
          "[apps][e2e]") {
  const auto dir = test::temp_dir("e2e_dem_contacts");
  std::ifstream in(std::string(FOURD_SOURCE_DIR) + "/data/scenes/table21_particles.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = test::replace_once(text, "particle_radius = \"20 m\"", "particle_radius = \"90 m\"");
  text = test::replace_once(text, "method = \"fd\"", "method = \"convolution\"");
  // the chalk dry, its frame from the DEM's contacts (calcite grains: Mavko et al. 2009, Table 7.1)
  text = test::replace_once(text, "fluid = \"brine\"", "fluid = \"none\"\nstress_model = \"dem_contacts\"\nG_min = \"32 GPa\"\n#");
  text += "\n[outputs]\npng = false\nreport = false\n";
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = dir.string();
  apps::run_scene(scene::load(test::write_file(dir / "s.toml", text)), opt);
  const std::string g = (dir / "geomech.h5").string(), r = (dir / "rockphys.h5").string();
  const Field vp0 = read_field(r, "/step_0/vp"), vp1 = read_field(r, "/step_1/vp");
  const Field szz0 = read_field(g, "/step_0/szz"), szz1 = read_field(g, "/step_1/szz"), pp0 = read_field(g, "/step_0/pp"),
              pp1 = read_field(g, "/step_1/pp");
  auto at = [](const Field& f, double x, double z) {
    const int i = static_cast<int>(std::lround((x - f.grid.x0) / f.grid.dx));
    const int k = static_cast<int>(std::lround((z - f.grid.z0) / f.grid.dz));
    return f(k, i);
  };
  const double ratio = at(vp1, 5000, 2250) / at(vp0, 5000, 2250);
  const double s0 = at(szz0, 5000, 2250) - at(pp0, 5000, 2250), s1 = at(szz1, 5000, 2250) - at(pp1, 5000, 2250);
  INFO("vertical Vp ratio " << ratio << "; sigma'_zz " << s0 * 1e-6 << " -> " << s1 * 1e-6 << " MPa, (ratio)^(1/6) "
                            << std::pow(s1 / s0, 1.0 / 6));
  // Hertz-Mindlin: a contact's stiffness grows as F^(1/3), so C33 as sigma'^(1/3) where the
  // contacts' forces grow with the vertical effective stress and Vp as its sixth root; the
  // lattice's inclined contacts share the load unevenly: within a third of the exponent
  REQUIRE(s1 > s0);
  CHECK(ratio > std::pow(s1 / s0, 1.0 / 9));
  CHECK(ratio < std::pow(s1 / s0, 1.0 / 4.5));
  // the stage reused: the contacts come back from geomech.h5 and give the same velocities
  std::filesystem::remove(dir / "rockphys.h5");
  apps::run_scene(scene::load(test::write_file(dir / "s.toml", text)), opt);
  CHECK(read_field(r, "/step_1/vp").data == vp1.data);
}
