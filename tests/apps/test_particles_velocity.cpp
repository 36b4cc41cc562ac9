// The particle DEM's Hertz-Mindlin velocity update (apps/particles_velocity.h): its validation case.
#include <catch2/catch.hpp>

#include "apps/estimate.h"
#include "apps/particles_velocity.h"
#include "apps/scene.h"
#include "rockphys/granular.h"

#include <cmath>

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

TEST_CASE("the dem_contacts stiffness per node: (3.14) of a hexagonal lattice's contacts in the node's window, region "
          "by region",
          "[apps]") {
  // A hexagonal lattice (R = 10 m) over 2000 x 1000 m with every contact at normal force F;
  // the reservoir the rows 400-600 m. Step 1: 8 F outside the reservoir, F inside.
  const double R = 10, F = 2e6, G = 32e9, nu = 0.2;
  geomech::ParticleData pd;
  const double row = std::sqrt(3.0) * R;
  for (int k = 0; R + k * row + R <= 1000; ++k)
    for (int i = 0; R + 2 * R * i + (k % 2) * R + R <= 2000; ++i) {
      pd.x.push_back(R + 2 * R * i + (k % 2) * R);
      pd.z.push_back(R + k * row);
      pd.radius.push_back(R);
      pd.material.push_back(0);
      pd.fault.push_back(-1);
      pd.compartment.push_back(pd.z.back() > 400 && pd.z.back() < 600 ? 0 : -1);
    }
  const std::size_t n = pd.x.size();
  geomech::ParticleData::Step s0;
  s0.ux.assign(n, 0.0);
  s0.uz.assign(n, 0.0);
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t b = a + 1; b < n && pd.z[b] < pd.z[a] + 1.5 * row; ++b)
      if (std::hypot(pd.x[b] - pd.x[a], pd.z[b] - pd.z[a]) < 2 * R * (1 + 1e-9)) {
        s0.i.push_back(a);
        s0.j.push_back(b);
        s0.fn.push_back(F);
        s0.fs.push_back(0);
        s0.bond.push_back(0);
      }
  geomech::ParticleData::Step s1 = s0;
  for (std::size_t c = 0; c < s1.i.size(); ++c)
    if (pd.compartment[s1.i[c]] < 0 && pd.compartment[s1.j[c]] < 0) s1.fn[c] = 8 * F;
  pd.steps = {s0, s1};
  geomech::GeomechState st;
  st.grid = Grid2D{21, 11, 0, 100, 0, 100};  // window half-width h = max(3 R, dx, dz) = 100 m
  st.region.assign(st.grid.size(), geomech::kOutside);
  for (int k = 0; k < st.grid.nz; ++k)
    for (int i = 0; i < st.grid.nx; ++i)
      if (st.grid.z(k) > 400 && st.grid.z(k) < 600) st.region[st.grid.index(k, i)] = geomech::kReservoir;
  st.steps.resize(2);
  st.particles = pd;
  apps::fill_dem_contact_stiffness(st, {{G, nu}});
  // the infinite lattice: (3.14) over the disk's cell 2 sqrt3 R^2 with its three contacts at
  // 0, 60, 120 deg gives C11 = C33 = sqrt3/4 (3 kn + ks), C13 = sqrt3/4 (kn - ks); kn, ks the
  // Hertz-Mindlin sphere's across the slice t = 2 R, per metre (rockphys/dem_micromacro.h)
  const rockphys::ContactStiffness hm = rockphys::hertz_mindlin_contact(G, nu, F * 2 * R, R, R);
  const double kn = hm.kn / (2 * R), ks = hm.ks / (2 * R);
  const double c11 = std::sqrt(3.0) / 4 * (3 * kn + ks), c13 = std::sqrt(3.0) / 4 * (kn - ks);
  const auto& a = st.steps[0];
  const auto& b = st.steps[1];
  // an interior node outside the reservoir (1000, 200 m): the window 200 x 200 m holds some 23
  // rows of contact midpoints each way; where its edges cut a row the count can miss or gain
  // one at each of the four sides, 4 / 46 of the contacts: within 10 %
  const std::size_t q = st.grid.index(2, 10);
  CHECK(a.dem_c11.data[q] == Approx(c11).epsilon(0.10));
  CHECK(a.dem_c33.data[q] == Approx(c11).epsilon(0.10));
  CHECK(a.dem_c13.data[q] == Approx(c13).epsilon(0.10));
  // kn, ks ~ F^(1/3): 8 F doubles C exactly outside; inside the reservoir only its own contacts
  // count (the rows 400-600 m at F): no change, even at 500 m where the window reaches 100 m
  // into the overburden and underburden
  for (std::size_t p = 0; p < st.grid.size(); ++p) {
    if (!(a.dem_c11.data[p] > 0)) continue;
    const double expect = st.region[p] == geomech::kReservoir ? 1.0 : 2.0;
    INFO("node " << p << " region " << int(st.region[p]));
    CHECK(b.dem_c11.data[p] / a.dem_c11.data[p] == Approx(expect).epsilon(1e-12));
    CHECK(b.dem_c55.data[p] / a.dem_c55.data[p] == Approx(expect).epsilon(1e-12));
  }
}
