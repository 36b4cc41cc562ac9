// Periodic cells of the particle DEM (geomech/particles.h Periodic, strain_affinely, replicate),
// random packings by radius expansion (geomech/random_packing.h) and the cell measurements
// (geomech/particles_measure.h measure_cell_stress, cell_affine_stiffness, cell_relaxed_stiffness).
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "geomech/packing.h"
#include "geomech/particles.h"
#include "geomech/particles_measure.h"
#include "geomech/random_packing.h"
#include "geomech/validation.h"
#include "rockphys/dem_micromacro.h"

using namespace fourd;
using namespace fourd::geomech::particles;

namespace {

constexpr double kn = 30e9, ks = 15e9;

// A 10 x 10 hexagonal cell of radius r, periodic (width 20 r, height 10 sqrt3 r), joined by
// unbreakable contact bonds.
Model hexagonal_cell(double r) {
  Model m = bonded_packing(hexagonal_packing(10, 10, r), {kn, ks, 0.5, 2630}, {-r, 20 * r, -r, 10 * std::sqrt(3.0) * r});
  REQUIRE(m.n_bonds() == 300);  // 3 per disk: every disk has six neighbours, across the seams too
  return m;
}

}  // namespace

TEST_CASE("two disks overlapping across a periodic seam push each other as the same pair unwrapped does", "[geomech]") {
  auto pair_fx = [](bool periodic, double shear) {
    Model m;
    const auto mat = m.add_material({1e9, 5e8, 0.5, 1000});
    // periodic: disk 1 sits at x = 9.9, its image at -0.1 overlaps disk 0 at 1.8 by 0.1 m;
    // with a shear the image below (z + 10) is shifted by `shear` in x.
    m.add_disk(1.8, 0.0, 1.0, mat);
    if (periodic) m.add_disk(9.9 + shear, 10.0 - 1e-12, 1.0, mat);
    else m.add_disk(-0.1, 0.0, 1.0, mat);
    Options o;
    o.dt = 1e-4;
    m.set_options(o);
    if (periodic) m.set_periodic({0, 10, 0, 10, shear});
    m.finish_setup();
    m.cycle(1);
    REQUIRE(m.n_contacts() == 1);
    return m.contact_fx()[0];
  };
  const double reference = pair_fx(false, 0);
  CHECK(reference == Approx(0.1e9).epsilon(1e-6));  // kn x overlap, pushing disk 0 to +x
  CHECK(pair_fx(true, 0) == Approx(reference).epsilon(1e-9));
  CHECK(pair_fx(true, 2.5) == Approx(reference).epsilon(1e-9));
}

TEST_CASE("a periodic cell shorter than twice the contact reach is refused with the sizes", "[geomech]") {
  Model m;
  const auto mat = m.add_material({1e9, 5e8, 0.5, 1000});
  m.add_disk(0, 0, 1, mat);
  m.add_disk(3, 0, 1, mat);
  Options o;
  o.dt = 1e-4;
  m.set_options(o);
  m.set_periodic({0, 3.5, 0, 0});
  CHECK_THROWS_WITH(m.finish_setup(), Catch::Contains("periodic width = 3.5 m") && Catch::Contains("twice the largest reach"));
  CHECK_THROWS_AS(m.set_periodic({0, -1, 0, 0}), InputError);
  CHECK_THROWS_WITH(m.set_periodic({0, 10, 0, 0, 1.0}), Catch::Contains("periodic in x and z"));
}

TEST_CASE("the periodic hexagonal cell's relaxed stiffness by affine strains is (3.15)-(3.17), and its affine (3.14) too",
          "[geomech]") {
  const Model m = hexagonal_cell(1e-3);
  const double f = std::sqrt(3.0) / 4;  // (3.15)-(3.17)
  const double c11 = f * (3 * kn + ks), c12 = f * (kn - ks), c66 = f * (kn + ks);
  const auto A = cell_affine_stiffness(m);
  CHECK(A[0][0] == Approx(c11).epsilon(1e-12));
  CHECK(A[1][1] == Approx(c11).epsilon(1e-12));
  CHECK(A[0][1] == Approx(c12).epsilon(1e-12));
  CHECK(A[2][2] == Approx(c66).epsilon(1e-12));
  CHECK(std::fabs(A[0][2]) < 1e-12 * c11);
  // The relaxed stiffness of the strains xx, zz and the sheared cell: the hexagonal lattice
  // deforms affinely (each disk a centre of symmetry), so it equals (3.14). The error is the
  // strain's own nonlinearity (1e-4, the branches turn) and the relaxation's residual (1e-7 of
  // the forces): 1e-3.
  const RelaxedStiffness R = cell_relaxed_stiffness(m, 1e-4, 1e-7);
  CHECK(R.c[0][0] == Approx(c11).epsilon(1e-3));
  CHECK(R.c[1][1] == Approx(c11).epsilon(1e-3));
  CHECK(R.c[2][2] == Approx(c66).epsilon(1e-3));
  CHECK(R.c[0][1] == Approx(c12).margin(1e-3 * c11));
  CHECK(R.c[1][0] == Approx(c12).margin(1e-3 * c11));
  CHECK(std::fabs(R.c[0][2]) < 1e-3 * c11);
}

TEST_CASE("a random packing by radius expansion is reproducible, jammed at its target stress, and its cell (3.14) is rockphys's",
          "[geomech]") {
  RandomPackingSpec s;
  s.width = s.height = 3e-3;
  s.n_disks = 40;
  s.kn = kn;
  s.ks = ks;
  s.friction = 0.1;
  s.seed = 7;
  const RandomPacking a = random_packing(s), b = random_packing(s);
  REQUIRE(a.disks.size() == 40);
  bool same = true;
  for (std::size_t p = 0; p < a.disks.size(); ++p)
    same = same && a.disks[p].x == b.disks[p].x && a.disks[p].z == b.disks[p].z && a.disks[p].r == b.disks[p].r;
  CHECK(same);
  const double target = 1e-4 * kn;
  CHECK(a.stress > target / 1.3);
  CHECK(a.stress < target * 1.3);
  for (const Disk& d : a.disks) {  // wrapped into the cell
    CHECK(d.x >= 0);
    CHECK(d.x < s.width);
    CHECK(d.z >= 0);
    CHECK(d.z < s.height);
  }
  // jammed: a 2D disk packing holds at z >= 3 among its non-rattlers (isostatic with friction)
  CHECK(a.coordination * 40.0 / (40.0 - static_cast<double>(a.rattlers)) >= 3.0);
  CHECK(a.porosity > 0.1);
  CHECK(a.porosity < 0.3);
  // cell_affine_stiffness (written out per entry) against rockphys's tensor form of (3.14)
  Model m;
  const auto mat = m.add_material({kn, ks, 0.5, 2630});
  for (const Disk& d : a.disks) m.add_disk(d.x, d.z, d.r, mat);
  Options o;
  o.dt = 1;
  m.set_options(o);
  m.set_periodic({0, a.width, 0, a.height});
  m.finish_setup();
  std::vector<rockphys::Contact> contacts;
  for (std::size_t k = 0; k < m.n_pairs(); ++k) {
    const auto v = m.pair(k);
    if (v.touching) contacts.push_back({v.nx, v.nz, v.d, kn, ks});
  }
  const auto ref = rockphys::dem_stiffness(contacts, a.width * a.height);
  const auto C = cell_affine_stiffness(m);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK(C[i][j] == Approx(ref[i][j]).margin(1e-12 * ref[0][0]));
}

TEST_CASE("bad random-packing input names the value", "[geomech]") {
  RandomPackingSpec s;
  s.width = 1e-3;
  s.height = 0;
  s.n_disks = 10;
  CHECK_THROWS_WITH(random_packing(s), Catch::Contains("1e-3 x 0 m") || Catch::Contains("0.001 x 0 m"));
  s.height = 1e-3;
  s.radius_ratio = 0.5;
  CHECK_THROWS_WITH(random_packing(s), Catch::Contains("radius_ratio = 0.5"));
}

TEST_CASE("a settled prestressed cell replicated with its history stays at rest, with the cell's stress", "[geomech]") {
  const RandomPacking cell = fourd::geomech::table_3_6_cell(40, 3);
  Model m = bonded_packing(cell.disks, {kn, ks, 0.5, 2630}, {0, cell.width, 0, cell.height}, 0.0);
  Options o = m.options();
  o.local_damping = 0.7;
  m.set_options(o);
  m.scale_masses(1.0);
  for (int k = 0; k < 400 && !(m.unbalanced_ratio() > 0 && m.unbalanced_ratio() < 1e-10); ++k) m.cycle(500);
  REQUIRE(m.unbalanced_ratio() < 1e-10);
  const CircleStress s_cell = measure_cell_stress(m);
  Model big = m.replicate(3, 2);
  REQUIRE(big.n_disks() == 6 * m.n_disks());
  big.cycle(1);
  // the same contacts, the same forces: the replica is as balanced as the cell
  CHECK(big.unbalanced_ratio() < 1e-9);
  const CircleStress s_big = measure_cell_stress(big);
  CHECK(s_big.sxx == Approx(s_cell.sxx).epsilon(1e-9));
  CHECK(s_big.szz == Approx(s_cell.szz).epsilon(1e-9));
  CHECK(s_big.coordination == Approx(s_cell.coordination).epsilon(1e-12));
  CHECK(big.n_pairs() == 6 * m.n_pairs());
  CHECK(big.n_bonds() == 6 * m.n_bonds());
  // without the history (bonds installed afresh, shear springs at zero) it is not at rest
  std::vector<Disk> disks;
  for (std::size_t p = 0; p < big.n_disks(); ++p) disks.push_back({big.x()[p], big.z()[p], big.radius()[p], 0, 0, false});
  Model fresh = bonded_packing(disks, {kn, ks, 0.5, 2630}, big.periodic(), 1e-15);
  fresh.set_options(o);
  fresh.scale_masses(1.0);
  fresh.cycle(1);
  CHECK(fresh.unbalanced_ratio() > 1e3 * big.unbalanced_ratio());
}

TEST_CASE("control volumes hold each contact at its contact point, the disks' mass at their centres, and cracks", "[geomech]") {
  const double r = 1e-3;
  const Model m = hexagonal_cell(r);
  const Periodic& p = m.periodic();
  // 2 x 2 rectangles over the periodic cell: every contact lands in one, wrapped across the seams
  const ControlVolumes cv = control_volume_contacts(m, p.x0, p.z0, 0.5 * p.width, 0.5 * p.height, 2, 2);
  std::size_t n = 0;
  double mass = 0, total = 0;
  for (std::size_t c = 0; c < 4; ++c) {
    n += cv.contacts[c].size();
    mass += cv.mass[c];
    for (const VolumeContact& v : cv.contacts[c]) CHECK(v.normal_force == Approx(0.0).margin(1e-6));  // stress-free: round-off, kn r 1e-15
  }
  for (double q : m.physical_mass()) total += q;
  CHECK(n == 300);
  CHECK(mass == Approx(total).epsilon(1e-14));
  CHECK(cv.contacts[0].size() == 75);  // the lattice splits evenly into quarters
  // a contact bond sheared to breaking while the disks overlap: still a contact, cracked
  Model two;
  const auto mat = two.add_material({1e9, 5e8, 0.5, 1000.0});
  BondType cb;
  cb.kind = BondKind::contact;
  cb.normal_strength = 1e9;
  cb.shear_strength = 1e5;
  const auto bond = two.add_bond_type(cb);
  two.add_disk(0, 0, 1, mat);
  two.add_disk(1.999, 0, 1, mat);  // 1 mm overlap: 1e6 N/m compression
  Options o;
  o.dt = 1e-4;
  two.set_options(o);
  two.finish_setup();
  REQUIRE(two.install_bonds(bond) == 1);
  for (std::size_t q = 0; q < 2; ++q) two.fixity()[q] = fix_x | fix_z | fix_rotation;
  two.vz()[1] = 1e-3;
  for (int c = 0; c < 20000 && two.n_bonds() == 1; ++c) two.cycle(1);
  REQUIRE(two.broken_bonds().size() == 1);
  two.vz()[1] = 0;
  const ControlVolumes cv2 = control_volume_contacts(two, -2, -2, 5, 5, 1, 1);
  REQUIRE(cv2.contacts[0].size() == 1);
  CHECK(cv2.contacts[0][0].cracked);
  CHECK(cv2.contacts[0][0].normal_force == Approx(1e6).epsilon(1e-3));
  CHECK_THROWS_AS(control_volume_contacts(two, 0, 0, 0.0, 1, 1, 1), InputError);
}

TEST_CASE("a replica of a sheared parallel-bonded cell moves copy for copy as the cell does; stretched bonds are refused",
          "[geomech]") {
  const double r = 1e-3;
  Model m;
  const auto mat = m.add_material({kn, ks, 0.5, 2630});
  BondType pb;
  pb.kind = BondKind::parallel;
  pb.kn = kn / (4 * r);
  pb.ks = ks / (4 * r);
  pb.tensile_strength = pb.shear_strength_pb = 1e300;
  const auto bond = m.add_bond_type(pb);
  for (const Disk& d : hexagonal_packing(10, 10, r)) m.add_disk(d.x, d.z, d.r, mat);
  Options o;
  o.dt = 1;
  m.set_options(o);
  m.set_periodic({-r, 20 * r, -r, 10 * std::sqrt(3.0) * r});
  m.finish_setup();
  REQUIRE(m.install_bonds(bond) == 300);
  o.dt = 0.3 * m.critical_timestep();
  m.set_options(o);
  // a shear and a stretch, then a random kick: moments, rotations and shear springs all non-zero
  m.strain_affinely(1e-3, -5e-4, 2e-3);
  for (std::size_t p = 0; p < m.n_disks(); ++p) m.w()[p] = 1e-3 * std::sin(3.7 * static_cast<double>(p));
  m.cycle(50);
  Model big = m.replicate(2, 2);
  m.cycle(20);
  big.cycle(20);
  const std::size_t n = m.n_disks();
  double worst_w = 0, worst_x = 0, scale_w = 0;
  for (std::size_t c = 0; c < 4; ++c)
    for (std::size_t p = 0; p < n; ++p) {
      const std::size_t q = c * n + p;
      const double shift_x = static_cast<double>(c % 2) * m.periodic().width + static_cast<double>(c / 2) * m.periodic().shear;
      worst_w = std::max(worst_w, std::fabs(big.w()[q] - m.w()[p]));
      scale_w = std::max(scale_w, std::fabs(m.w()[p]));
      worst_x = std::max(worst_x, std::fabs(big.x()[q] - shift_x - m.x()[p]));
    }
  CHECK(scale_w > 0);
  CHECK(worst_w < 1e-9 * scale_w);
  CHECK(worst_x < 1e-12);
  // a bond stretched beyond the skin (kept in the cell's list) cannot be found in a replica
  Model stretched = m;
  for (int k = 0; k < 6; ++k) stretched.strain_affinely(9e-3, 9e-3, 0);
  CHECK_THROWS_WITH(stretched.replicate(2, 1), Catch::Contains("stretched beyond the neighbour-list skin"));
  // a shear on a model periodic along one axis only is refused
  Model strip = hexagonal_cell(r);
  strip.set_periodic({-r, 0, -r, 10 * std::sqrt(3.0) * r});
  CHECK_THROWS_WITH(strip.strain_affinely(0, 0, 1e-3), Catch::Contains("periodic along one axis only"));
}
