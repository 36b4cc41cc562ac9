// `fourd regime` (apps/regime.h) on a scene set up as the thesis's §5.2.1 test, and the scene's
// strength keys.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "apps/regime.h"
#include "apps/scene.h"
#include "tests/support/scenes.h"

using namespace fourd;

namespace {

// §5.2.1: an elliptical reservoir 2000 m x 200 m at 1500 m, nu = 0.3, dP = +10 MPa, and the
// initial effective stresses sigma'_v = 12 MPa (rho g z = 32.373 MPa, pp gradient chosen for
// pp = 20.373 MPa there) and sigma'_h = 4.5 MPa (given at 1500 m).
std::string ellipse_scene(const std::string& strength) {
  return R"([section]
width = "8 km"
depth = "3 km"

[materials.rock]
vp = "3000 m/s"
vs = "1600 m/s"
rho = "2200 kg/m^3"
)" + strength + R"(
[[layers]]
material = "rock"

[reservoir]
material = "rock"
centre = ["4000 m", "1500 m"]
semi_axes = ["1000 m", "100 m"]

[geomech]
engine = "geertsma"
E = "10 GPa"
nu = 0.3
pp_gradient = "13.582 kPa/m"
sh_eff = "4.5 MPa"
stress_reference_depth = "1500 m"

[[schedule]]
name = "injected"
dp = "+10 MPa"
)";
}

}  // namespace

TEST_CASE("fourd regime: the §5.2.1 reservoir fails in tension with vertical fractures, as the thesis finds", "[apps]") {
  const auto dir = test::temp_dir("regime");
  const scene::Scene s = scene::load(test::write_file(dir / "e.toml", ellipse_scene("cohesion = \"2 MPa\"\nfriction_angle = \"30 deg\"\n")));
  const apps::RegimeReport r = apps::regime_report(s);
  CHECK(r.inputs.sv0 == Approx(12e6).epsilon(1e-3));
  CHECK(r.inputs.sh0 == Approx(4.5e6).epsilon(1e-9));
  CHECK(r.e == Approx(0.1).epsilon(1e-3));  // the meshed ellipse (chords within 1 % of the minor axis)
  REQUIRE(r.steps.size() == 1);
  // The spheroid at e = 0.1 gives f_h = -0.0183 (test_regime.cpp); the polygon's e and the
  // 1e-3 of sigma'_v move it by less than 1e-3.
  CHECK(r.steps[0].spheroid.f_h == Approx(-0.0183).margin(1e-3));
  CHECK(r.steps[0].spheroid.mode == geomech::FailureMode::tensile);
  CHECK(r.steps[0].spheroid.sh < r.steps[0].spheroid.sv);  // the horizontal stress goes: vertical fractures
  CHECK(r.steps[0].cylinder.f_h < r.steps[0].spheroid.f_h);
  std::string all;
  for (const auto& line : apps::regime_lines(r)) all += line + "\n";
  CHECK_THAT(all, Catch::Contains("tensile failure: vertical fractures") && Catch::Contains("critical e 0.05"));
  const auto figs = apps::render_regime(r, dir.string());
  REQUIRE(figs.size() == 3);
  for (const auto& f : figs) CHECK(std::filesystem::file_size(dir / f.file) > 10000);
}

TEST_CASE("strength keys: one value or a [low, high] range, Mohr-Coulomb needs cohesion and friction", "[apps]") {
  const auto dir = test::temp_dir("strength_keys");
  const scene::Scene s = scene::load(test::write_file(
      dir / "r.toml", ellipse_scene("cohesion = [\"1 MPa\", \"10 MPa\"]\nfriction_angle = \"30 deg\"\ntensile_strength = \"0.5 MPa\"\n")));
  const scene::Material& m = s.materials.at("rock");
  REQUIRE(m.cohesion);
  CHECK((*m.cohesion)[0] == Approx(1e6));
  CHECK((*m.cohesion)[1] == Approx(10e6));
  CHECK((*m.friction_angle)[0] == Approx((*m.friction_angle)[1]));
  CHECK((*m.tensile_strength)[0] == Approx(0.5e6));
  auto problems = [&](const std::string& name, const std::string& strength) {
    std::string all;
    for (const auto& p : scene::check(test::write_file(dir / name, ellipse_scene(strength)))) all += p + "\n";
    return all;
  };
  CHECK_THAT(problems("a.toml", "cohesion = \"1 MPa\"\n"), Catch::Contains("materials.rock.cohesion") && Catch::Contains("without friction_angle"));
  CHECK_THAT(problems("b.toml", "cohesion = [\"5 MPa\", \"1 MPa\"]\nfriction_angle = \"30 deg\"\n"), Catch::Contains("low <= high"));
  CHECK_THAT(problems("c.toml", "cohesion = \"1 MPa\"\nfriction_angle = \"95 deg\"\n"), Catch::Contains("materials.rock.friction_angle"));
  CHECK_THAT(problems("d.toml", "cohesion = \"-1 MPa\"\nfriction_angle = \"30 deg\"\n"), Catch::Contains("materials.rock.cohesion"));
  CHECK_THAT(problems("e.toml", "tensile_strength = \"1 MPa\"\n"), Catch::Contains("without cohesion"));
}
