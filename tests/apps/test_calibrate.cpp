// `fourd calibrate` (apps/calibrate.h): the bonds' strengths from a rock's T and UCS.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <iterator>

#include "apps/calibrate.h"
#include "apps/scene.h"
#include "core/error.h"
#include "tests/support/scenes.h"

#include <filesystem>
#include <sstream>
#include <fmt/format.h>

using namespace fourd;
using namespace fourd::geomech::particles;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string table_2_1_text() {
  std::ifstream in(std::string(FOURD_SOURCE_DIR) + "/data/scenes/table21_particles.toml");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The chalk of the Table 2.1 scene with a rock's strengths: T, and the cohesion that gives
// the UCS with a 30 deg friction angle.
std::string with_strengths(double T, double ucs) {
  const double phi = 30 * kPi / 180, S = ucs * (1 - std::sin(phi)) / (2 * std::cos(phi));
  return test::replace_once(table_2_1_text(), "rho = \"1800 kg/m^3\"",
                            fmt::format("rho = \"1800 kg/m^3\"\ncohesion = \"{:.10g} Pa\"\nfriction_angle = \"30 deg\"\n"
                                        "tensile_strength = \"{:.10g} Pa\"",
                                        S, T));
}

LabOptions small_lab() {
  LabOptions o;
  o.columns = 8, o.rows = 16, o.brazilian_diameter = 12;
  return o;
}

}  // namespace

TEST_CASE("calibrate finds back the bond strengths of a rock whose T and UCS its own tests measured", "[apps]") {
  // A rock of known micro-parameters (the Table 2.1 packing, bonds of 4 and 3.4 MPa): its T and
  // UCS on the same samples are the targets; calibration, starting from the first guess
  // (sigma_c = T, tau_c = S), must meet them and come back to the bonds within the search's
  // resolution (UCS / T within 2 %, then a scaling: sigma_c within 5 %).
  const LabOptions lab = small_lab();
  const HexagonalStiffness k = hexagonal_stiffness(35.07403e9, 0.125, 1800);
  BondedRock r;
  r.kn = k.kn, r.ks = k.ks, r.friction = std::tan(30 * kPi / 180), r.density = k.density;
  r.tensile[0] = r.tensile[1] = 4e6;
  r.shear[0] = r.shear[1] = 3.4e6;
  const double T = brazilian_test(r, lab).peak, ucs = biaxial_strength_test(r, 0, lab).peak;
  INFO("targets T " << T * 1e-6 << " MPa, UCS " << ucs * 1e-6 << " MPa");
  const auto dir = test::temp_dir("calibrate");
  const std::string text = with_strengths(T, ucs);
  const scene::Scene s = scene::load(test::write_file(dir / "s.toml", text));
  apps::CalibrateOptions o;
  o.lab = lab;
  o.confinements = {5e6, 10e6};
  std::ostringstream log;
  const std::vector<apps::MaterialCalibration> cal = apps::calibrate_particles(s, o, log);
  INFO(log.str());
  REQUIRE(cal.size() == 1);
  const apps::MaterialCalibration& c = cal[0];
  CHECK(c.name == "chalk");
  CHECK(c.T == Approx(T).epsilon(2 * o.tolerance));
  CHECK(c.ucs == Approx(ucs).epsilon(2 * o.tolerance));
  CHECK(c.sigma_c == Approx(4e6).epsilon(0.05));
  CHECK(c.tau_c == Approx(3.4e6).epsilon(0.05));
  CHECK_THAT(c.verdict, Catch::Matchers::StartsWith("T and UCS met"));
  // the chalk's Vp / Vs = 1.93 has no hexagonal (3.20)-(3.21) counterpart
  CHECK_THAT(c.dynamic, Catch::Matchers::Contains("exceeds the hexagonal packing's sqrt3"));
  // (3.22) from the confined test: the periodic cell has no boundary layer
  CHECK(c.E_measured == Approx(c.E_plane_stress).epsilon(2e-3));
  // the envelope: the UCS and two confinements, sigma_1 rising with sigma_3
  REQUIRE(c.sigma1.size() == 3);
  CHECK(c.sigma1[1] > c.sigma1[0]);
  CHECK(c.sigma1[2] > c.sigma1[1]);

  // the scene written: the micro-parameters in the chalk's table, read back as given; a second
  // calibration's keys replace the first's
  const std::string once = apps::calibrated_scene_text(text, cal);
  const std::string twice = apps::calibrated_scene_text(once, cal);
  CHECK(once == twice);
  const scene::Scene back = scene::load(test::write_file(dir / "s_cal.toml", twice));
  const scene::Material& m = back.materials.at("chalk");
  REQUIRE(m.bond_tensile_strength);
  CHECK((*m.bond_tensile_strength)[0] == Approx(c.sigma_c).epsilon(1e-3));
  CHECK((*m.bond_shear_strength)[1] == Approx(c.tau_c).epsilon(1e-3));
  CHECK(*m.contact_friction == Approx(std::tan(30 * kPi / 180)).epsilon(1e-5));
  CHECK(m.cohesion.has_value());  // the rock's own strengths stay

  // the files: a CSV row per trial and per curve point, the envelope's PNG
  const std::vector<std::string> files = apps::write_calibration_files(cal, (dir / "out").string());
  REQUIRE(files.size() == 2);
  CHECK(std::filesystem::file_size(files[1]) > 1000);
}

TEST_CASE("calibrate refuses what it cannot target, naming the material and the key", "[apps]") {
  const auto dir = test::temp_dir("calibrate_bad");
  apps::CalibrateOptions o;
  o.lab = small_lab();
  std::ostringstream log;
  // no strength anywhere
  const scene::Scene none = scene::load(test::write_file(dir / "a.toml", table_2_1_text()));
  CHECK_THROWS_WITH(apps::calibrate_particles(none, o, log), Catch::Matchers::Contains("no material of the scene has a strength"));
  o.materials = {"chalk"};
  CHECK_THROWS_WITH(apps::calibrate_particles(none, o, log), Catch::Matchers::Contains("materials.chalk has no cohesion"));
  o.materials = {"granite"};
  CHECK_THROWS_WITH(apps::calibrate_particles(none, o, log), Catch::Matchers::Contains("--material granite: no such material"));
  // no tensile strength: the Brazilian test has no target (skipped unless named)
  o.materials.clear();
  const std::string no_t = test::replace_once(table_2_1_text(), "rho = \"1800 kg/m^3\"",
                                              "rho = \"1800 kg/m^3\"\ncohesion = \"10 MPa\"\nfriction_angle = \"30 deg\"");
  const scene::Scene s = scene::load(test::write_file(dir / "b.toml", no_t));
  CHECK_THROWS_WITH(apps::calibrate_particles(s, o, log), Catch::Matchers::Contains("no material of the scene has a strength"));
  CHECK_THAT(log.str(), Catch::Matchers::Contains("materials.chalk skipped: no tensile_strength"));
  o.materials = {"chalk"};
  CHECK_THROWS_WITH(apps::calibrate_particles(s, o, log), Catch::Matchers::Contains("materials.chalk.tensile_strength = 0 Pa"));
  // a range from 0: bonds of no strength
  const std::string from_zero = test::replace_once(with_strengths(5e6, 30e6), "tensile_strength = \"5000000 Pa\"",
                                                   "tensile_strength = [\"0 MPa\", \"10 MPa\"]");
  CHECK_THROWS_WITH(apps::calibrate_particles(scene::load(test::write_file(dir / "d.toml", from_zero)), o, log),
                    Catch::Matchers::Contains("materials.chalk.tensile_strength = [0, 1e+07] Pa: the low end must be > 0"));
  o.confinements.clear();
  CHECK_THROWS_WITH(apps::calibrate_particles(s, o, log), Catch::Matchers::Contains("no --confinement"));
  // the scene's text without the material's table
  apps::MaterialCalibration c;
  c.name = "granite";
  CHECK_THROWS_WITH(apps::calibrated_scene_text(no_t, {c}), Catch::Matchers::Contains("no [materials.granite] table"));
}

TEST_CASE("calibrate writes its keys into the material's table of any TOML layout", "[apps]") {
  // CRLF line ends, a header with a comment, an old multi-line value, other tables after it
  const std::string text = "[materials.chalk]   # the reservoir\r\nvp = \"2900 m/s\"\r\nbond_tensile_strength = [\r\n  \"1 MPa\",\r\n"
                           "  \"2 MPa\"]\r\nbond_shear_strength = \"3 MPa\"\r\nrho = \"1800 kg/m^3\"\r\n\r\n[materials.shale]\r\n"
                           "contact_friction = 0.2\r\n";
  apps::MaterialCalibration c;
  c.name = "chalk";
  c.sigma_c = 4e6, c.tau_c = 5e6, c.friction = 0.5, c.spread_tensile = 0.25;
  const std::string out = apps::calibrated_scene_text(text, {c});
  CHECK(out.find('\r') == std::string::npos);
  CHECK_THAT(out, Catch::Matchers::Contains("[materials.chalk]   # the reservoir\n# fourd calibrate:"));
  CHECK_THAT(out, Catch::Matchers::Contains("bond_tensile_strength = [\"3 MPa\", \"5 MPa\"]\nbond_shear_strength = \"5 MPa\"\n"
                                            "contact_friction = 0.5\nvp = \"2900 m/s\"\nrho = \"1800 kg/m^3\"\n"));
  CHECK(out.find("1 MPa") == std::string::npos);  // the old array, all its lines
  CHECK(out.find("\"2 MPa\"]") == std::string::npos);
  CHECK_THAT(out, Catch::Matchers::EndsWith("[materials.shale]\ncontact_friction = 0.2\n"));  // another table's keys stay
}

TEST_CASE("calibrate --packing random: kn, ks of a loose packing for each material's E, nu by (3.47)", "[apps]") {
  // the Table 2.1 scene: every material takes [geomech]'s E, nu, so one packing calibration
  // serves all six; E measured back within the interpolation's 0.5 % (particles.loose_packing_3_47)
  const auto dir = test::temp_dir("calibrate_loose");
  const scene::Scene s = scene::load(test::write_file(dir / "s.toml", table_2_1_text()));
  const std::vector<apps::LooseMaterialCalibration> cal = apps::calibrate_loose(s, {}, {});
  REQUIRE(cal.size() == 6);
  for (const auto& c : cal) {
    CHECK(c.result.kn == cal[0].result.kn);
    CHECK(c.E_2d == Approx(35.07403e9 / (1 - 0.125 * 0.125)).epsilon(1e-12));
    CHECK(c.result.E == Approx(c.E_2d).epsilon(5e-3));
    CHECK(c.result.nu == Approx(c.nu_2d).margin(2e-3));
  }
  CHECK_THAT(apps::loose_calibration_lines(cal[0]).back(), Catch::Matchers::Contains("not written into the scene"));
  CHECK(std::filesystem::exists(apps::write_loose_calibration_csv(cal, (dir / "out").string())));
  CHECK_THROWS_WITH(apps::calibrate_loose(s, {"granite"}, {}), Catch::Matchers::Contains("--material granite: no such material"));
}
