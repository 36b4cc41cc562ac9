// The particle DEM's Hertz-Mindlin velocity update (apps/particles_velocity.h): its validation case.
#include <catch2/catch.hpp>

#include "apps/particles_velocity.h"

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
