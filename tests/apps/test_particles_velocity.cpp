// The particle DEM's Hertz-Mindlin velocity update (apps/particles_velocity.h): its validation case.
#include <catch2/catch.hpp>

#include "apps/estimate.h"
#include "apps/particles_velocity.h"
#include "apps/scene.h"

using namespace fourd;

TEST_CASE("fourd validate particles.hertz_mindlin_3_49 passes: the hexagonal closed form, the 1/6 law, load anisotropy",
          "[apps]") {
  const validation::Result r = apps::particles_hertz_mindlin_3_49();
  for (const auto& f : r.figures) {
    INFO(f.name << ": " << f.measured << " against " << f.reference << ", tolerance " << f.tolerance);
    CHECK(f.pass());
  }
  CHECK(r.figures.size() == 4);
}

TEST_CASE("the run estimate of a particle scene counts its disks", "[apps]") {
  const scene::Scene s = scene::load(std::string(FOURD_SOURCE_DIR) + "/data/scenes/table21_particles.toml");
  const apps::RunEstimate e = apps::estimate_run(s);
  REQUIRE(!e.stages.empty());
  CHECK(e.stages.front().stage == "geomech");
  // 10 km x 4.3 km of 20 m disks: 4.3e7 / (2 sqrt3 400) = 31,032 cells of the packing
  CHECK_THAT(e.stages.front().detail, Catch::Contains("3.1e+04 disks of 20 m"));
  CHECK(e.stages.front().bytes > 31032 * 500.0);
}
