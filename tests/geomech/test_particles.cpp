// The bonded-particle DEM core (geomech/particles.h): contact law, bonds, damping, time step,
// energy bookkeeping, walls, neighbour lists and threads.
#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>

#include "core/error.h"
#include "geomech/packing.h"
#include "geomech/particles.h"
#include "geomech/particles_measure.h"
#include "geomech/validation.h"

using namespace fourd;
using namespace fourd::geomech::particles;

namespace {

// Thesis §1.2.3, Fig 1.4 (geomech/validation.h): the fixed disk B and the loaded disk A.
Model fig_1_4(double alpha, double dt_fraction) { return fourd::geomech::fig_1_4_particles(alpha, dt_fraction); }

// Two touching disks of radius 1 m on the x axis (kn 1e9, ks 5e8 N/m, 1000 kg/m^3) joined by a
// bond of the given type, both held (their velocities are set by the test), dt = 1e-4 s.
Model two_held_bonded_disks(const BondType& type) {
  Model m;
  const auto mat = m.add_material({1e9, 5e8, 0.5, 1000.0});
  const auto bond = m.add_bond_type(type);
  m.add_disk(0, 0, 1, mat);
  m.add_disk(2, 0, 1, mat);
  Options o;
  o.dt = 1e-4;
  m.set_options(o);
  m.finish_setup();
  REQUIRE(m.install_bonds(bond) == 1);
  for (std::size_t p = 0; p < 2; ++p) m.fixity()[p] = fix_x | fix_z | fix_rotation;
  return m;
}

// An n x n hexagonal lattice of disks of radius r (Table 3.1's kn = 8.8e10, ks = 4.4e10 N/m,
// 2630 kg/m^3) joined by unbreakable contact bonds; dt = 1 until the test sets it.
Model bonded_lattice(std::size_t n, double r, bool track_energy = false) {
  Model m;
  const auto mat = m.add_material({8.8e10, 4.4e10, 0.5, 2630.0});
  BondType cb;
  cb.kind = BondKind::contact;
  cb.normal_strength = cb.shear_strength = 1e300;
  const auto bond = m.add_bond_type(cb);
  for (const Disk& d : hexagonal_packing(n, n, r)) m.add_disk(d.x, d.z, d.r, mat);
  Options o;
  o.dt = 1;
  o.track_energy = track_energy;
  m.set_options(o);
  m.finish_setup();
  m.install_bonds(bond);
  return m;
}

// A block of bonded disks of radius 20 m (hexagonal, n x n, Table 2.1's kn, ks) resting under
// gravity on a bottom wall; parallel bonds with half the contact stiffness per area
// (Potyondy & Cundall 2004's equal contact and bond moduli) and the given strength.
Model bonded_block(std::size_t n, double strength, double alpha, double friction) {
  Model m;
  const auto mat = m.add_material({24e9, 12e9, friction, 2650.0});
  BondType pb;
  pb.kind = BondKind::parallel;
  pb.kn = 24e9 / 80.0;
  pb.ks = 12e9 / 80.0;
  pb.tensile_strength = pb.shear_strength_pb = strength;
  const auto bond = m.add_bond_type(pb);
  for (const Disk& d : hexagonal_packing(n, n, 20.0)) m.add_disk(d.x, d.z, d.r, mat);
  Options o;
  o.dt = 1;
  o.gravity_z = 9.81;
  o.local_damping = alpha;
  o.track_energy = true;
  m.set_options(o);
  Wall floor;
  floor.axis = Wall::Axis::z;
  floor.position = 40.0 + 20.0 * std::sqrt(3.0) * static_cast<double>(n - 1);
  floor.side = -1;
  floor.kn = 24e9;
  m.add_wall(floor);
  m.finish_setup();
  m.install_bonds(bond);
  return m;
}

double balance_residual(double strength, double alpha, double dt_fraction, double duration) {
  Model m = bonded_block(16, strength, alpha, 0.5);
  Options o = m.options();
  o.dt = dt_fraction * m.critical_timestep();
  m.set_options(o);
  m.cycle(static_cast<long>(std::llround(duration / o.dt)));
  return std::fabs(m.energy().balance()) / m.energy().external_work;
}

}  // namespace

TEST_CASE("two disks, one fixed, under 1e6 N/m come to rest at F/kn = 1e-3 m with local damping, and oscillate without (Fig 1.4)",
          "[geomech]") {
  long settled[2] = {0, 0};
  int a = 0;
  for (double alpha : {0.4, 0.7}) {
    Model m = fig_1_4(alpha, 0.5);
    long last_outside = 0;
    for (long c = 1; c <= 2000; ++c) {
      m.cycle(1);
      if (std::fabs(m.x()[0] - 1e-3) > 1e-5) last_outside = c;  // 1 % of u
    }
    CHECK(std::fabs(m.x()[0] - 1e-3) < 1e-12);
    CHECK(last_outside < 200);
    settled[a++] = last_outside;
  }
  CHECK(settled[1] < settled[0]);  // 0.7 settles faster than 0.4, the thesis's reason for 0.7
  // Undamped: the central-difference scheme conserves the oscillation; it swings 0 .. 2e-3 m.
  Model m = fig_1_4(0.0, 0.5);
  m.cycle(100'000);
  double lo = 1, hi = -1;
  for (int c = 0; c < 12; ++c) {  // two periods (6 cycles each at omega dt = 1)
    m.cycle(1);
    lo = std::min(lo, m.x()[0]);
    hi = std::max(hi, m.x()[0]);
  }
  CHECK(hi > 1.9e-3);
  CHECK(lo < 0.1e-3);
}

TEST_CASE("the critical time step of a disk on one spring is 2 sqrt(m / kn): just below it the disk oscillates, just above it diverges",
          "[geomech]") {
  Model probe = fig_1_4(0.0, 0.5);
  const double m = probe.mass()[0];
  CHECK(probe.critical_timestep() == Approx(2.0 * std::sqrt(m / 1e9)).epsilon(1e-14));
  // An unbreakable contact bond makes the spring two-sided (a one-sided contact is a
  // piecewise system that near the limit can be thrown off the spring): then the scheme is
  // linear, stable for omega dt < 2, with the amplitude ratio |lambda| = 1 below and
  // 1.22 per cycle at 1 % above.
  auto bonded = [](double fraction) {
    Model b = fig_1_4(0.0, fraction);
    BondType cb;
    cb.kind = BondKind::contact;
    cb.normal_strength = cb.shear_strength = 1e30;
    b.install_bonds(b.add_bond_type(cb));
    return b;
  };
  Model below = bonded(0.99);
  double early = 0, late = 0;  // the largest |u - 1e-3| in the first and the last 500 cycles
  for (int c = 0; c < 20000; ++c) {
    below.cycle(1);
    const double a = std::fabs(below.x()[0] - 1e-3);
    if (c < 500) early = std::max(early, a);
    if (c >= 19500) late = std::max(late, a);
  }
  // Stable: the amplitude neither grows nor decays (the undamped scheme conserves a modified
  // energy); it is larger than the continuous 1e-3 m by about 1 / sqrt(1 - (omega dt / 2)^2).
  CHECK(late == Approx(early).epsilon(0.02));
  CHECK(early > 3e-3);
  Model above = bonded(1.01);
  double far = 0;
  for (int c = 0; c < 200 && far < 1.0; ++c) {
    above.cycle(1);
    far = std::max(far, std::fabs(above.x()[0]));
  }
  CHECK(far > 1.0);
}

TEST_CASE("density scaling (1.30) reaches the same static answer with dt = 1", "[geomech]") {
  Model m = fig_1_4(0.7, 0.5);
  m.scale_masses(1.0);
  CHECK(m.critical_timestep() >= 2.0 - 1e-12);  // the bound at dt = 1 leaves a factor 2
  m.cycle(300);
  CHECK(std::fabs(m.x()[0] - 1e-3) < 1e-12);
}

TEST_CASE("the energy balance of a bonded block settling under gravity holds to second order in dt, with friction and damping",
          "[geomech]") {
  // Unbreakable bonds: every term is smooth in time; the residual must fall 4x per halving.
  const double r1 = balance_residual(1e12, 0.3, 0.4, 0.2);
  const double r2 = balance_residual(1e12, 0.3, 0.2, 0.2);
  const double r3 = balance_residual(1e12, 0.3, 0.1, 0.2);
  INFO("residuals " << r1 << " " << r2 << " " << r3);
  CHECK(std::log2(r1 / r2) > 1.8);
  CHECK(std::log2(r2 / r3) > 1.8);
  CHECK(r3 < 1e-5);  // and small: at 0.1 of the critical step, 1e-5 of the work
}

TEST_CASE("the energy balance with breaking bonds converges at first order: a bond breaks within a step of its strength",
          "[geomech]") {
  const double r1 = balance_residual(3e5, 0.3, 0.4, 0.2);
  const double r2 = balance_residual(3e5, 0.3, 0.2, 0.2);
  INFO("residuals " << r1 << " " << r2);
  CHECK(std::log2(r1 / r2) > 0.8);
  CHECK(r2 < 2e-3);  // at 0.2 of the critical step, 2e-3 of the work
  Model m = bonded_block(16, 3e5, 0.3, 0.5);
  Options o = m.options();
  o.dt = 0.3 * m.critical_timestep();
  m.set_options(o);
  m.cycle(2000);
  CHECK(m.broken_bonds().size() > 100);
  long late = 0;  // every break is stamped with a cycle that has been run
  for (const BrokenBond& b : m.broken_bonds()) late += b.cycle > m.cycles_done() || b.cycle < 1 ? 1 : 0;
  CHECK(late == 0);
  CHECK(m.energy().breakage > 0);
  CHECK(m.energy().friction > 0);
}

TEST_CASE("a contact bond pulled apart breaks in tension at its normal strength, sheared it breaks in shear", "[geomech]") {
  for (int mode : {1, 2}) {
    BondType cb;
    cb.kind = BondKind::contact;
    cb.normal_strength = 2e6;
    cb.shear_strength = 1e6;
    Model m = two_held_bonded_disks(cb);
    const Options o = m.options();
    const double v = 1e-3;  // m/s: 1e-7 m per step against break displacements ~1e-3 m
    if (mode == 1) m.vx()[1] = v;
    else m.vz()[1] = v;
    double peak = 0;
    for (int c = 0; c < 40000 && m.n_bonds() == 1; ++c) {
      m.cycle(1);
      const auto p = m.pair(0);
      peak = std::max(peak, mode == 1 ? -p.fn : std::fabs(p.fs));
    }
    REQUIRE(m.broken_bonds().size() == 1);
    CHECK(m.broken_bonds()[0].mode == mode);
    const double strength = mode == 1 ? cb.normal_strength : cb.shear_strength;
    const double step_force = (mode == 1 ? 1e9 : 5e8) * v * o.dt;  // force change per step
    if (mode == 1) {
      // pair() gives the normal force of the positions the next cycle sees: the last one
      // before the break is the first at or beyond the strength.
      CHECK(peak >= strength);
      CHECK(peak < strength + 1.01 * step_force);
    } else {
      // The shear force is incremented in the cycle: the last one kept is within a step below.
      CHECK(peak < strength);
      CHECK(peak > strength - 1.01 * step_force);
    }
    CHECK(m.broken_bonds()[0].x == Approx(1.0).margin(1e-2));
  }
}

namespace {

// A parallel bond of kn_bar 1e9, ks_bar 5e8 Pa/m, tensile strength 1 MPa, shear 10 MPa.
BondType parallel_bond_1mpa() {
  BondType pb;
  pb.kind = BondKind::parallel;
  pb.kn = 1e9;
  pb.ks = 5e8;
  pb.tensile_strength = 1e6;
  pb.shear_strength_pb = 1e7;
  return pb;
}

// Pulls disk 1 of two_held_bonded_disks away at 1e-3 m per cycle until the bond breaks (at
// most 40000 cycles); returns the stretch at the break.
double pull_until_break(Model& m) {
  m.vx()[1] = 1e-3;
  double stretch = 0;
  for (int c = 0; c < 40000 && m.n_bonds() == 1; ++c) {
    m.cycle(1);
    stretch = m.x()[1] - 2.0;
  }
  return stretch;
}

}  // namespace

TEST_CASE("a parallel bond breaks when -Fn/A + |M| R/I reaches its tensile strength, at the stretch sigma_c / kn_bar", "[geomech]") {
  const BondType pb = parallel_bond_1mpa();
  Model m = two_held_bonded_disks(pb);
  const Options o = m.options();
  const double stretch_at_break = pull_until_break(m);
  REQUIRE(m.broken_bonds().size() == 1);
  CHECK(m.broken_bonds()[0].mode == 1);
  CHECK(m.broken_bonds()[0].length == Approx(2.0));
  // sigma = kn_bar * stretch (A cancels); breaks on the first step past 1e-3 m.
  CHECK(stretch_at_break == Approx(1e-3).margin(2e-7));
  // Bending alone: rotating one disk at w gives M = kn_bar I w t, sigma = M R / I = kn_bar R w t.
  Model b = two_held_bonded_disks(pb);
  b.w()[1] = 1e-3;
  long cycles = 0;
  while (b.n_bonds() == 1 && cycles < 40000) {
    b.cycle(1);
    ++cycles;
  }
  REQUIRE(b.broken_bonds().size() == 1);
  CHECK(b.broken_bonds()[0].mode == 1);
  CHECK(static_cast<double>(cycles) * 1e-3 * o.dt == Approx(1e-3).margin(2e-7));  // rotation at break, R = 1
}

TEST_CASE("a parallel bond's own strengths replace its type's: half the tensile strength breaks at half the stretch", "[geomech]") {
  const BondType pb = parallel_bond_1mpa();
  Model m = two_held_bonded_disks(pb);
  REQUIRE(m.n_pairs() == 1);
  CHECK(m.bond_strengths(0)[0] == 1e6);
  CHECK(m.bond_strengths(0)[1] == 1e7);
  m.set_bond_strengths(0, 0.5e6, 1e7);
  const double stretch_at_break = pull_until_break(m);
  REQUIRE(m.broken_bonds().size() == 1);
  CHECK(m.broken_bonds()[0].mode == 1);
  CHECK(stretch_at_break == Approx(0.5e-3).margin(2e-7));
  CHECK(m.bond_strengths(0)[0] == 0.0);  // broken: no bond, no strength
  CHECK_THROWS_AS(m.set_bond_strengths(0, 1e6, 1e6), InputError);  // no intact bond left
  Model n = two_held_bonded_disks(pb);
  CHECK_THROWS_AS(n.set_bond_strengths(0, -1, 1e6), InputError);
  CHECK_THROWS_AS(n.set_bond_strengths(5, 1e6, 1e6), InputError);
}

TEST_CASE("a disk pushed sideways on a fixed one sticks below mu N with the shear stretch T / ks and slides above it", "[geomech]") {
  for (double t_over_mu_n : {0.5, 1.5}) {
    Model m;
    const auto mat = m.add_material({1e9, 5e8, 0.4, 1000.0});
    m.add_disk(0, 0, 1, mat);
    m.add_disk(0, 2, 1, mat);  // below the first (z down)
    Options o;
    o.dt = 1;
    o.local_damping = 0.7;
    m.set_options(o);
    m.finish_setup();
    m.fixity()[1] = fix_x | fix_z | fix_rotation;
    m.fixity()[0] = fix_rotation;  // rolling would otherwise release the shear
    const double N = 1e6, T = t_over_mu_n * 0.4 * N;
    m.fz_external()[0] = N;
    m.scale_masses(1.0);
    m.cycle(1000);  // the normal load first: applied together, the shear would slip at F_n ~ 0
    m.fx_external()[0] = T;
    m.cycle(3000);
    if (t_over_mu_n < 1) {
      // At rest the contact normal has turned by x / d (d = 2 m), so the normal force adds
      // N x / d to the load the shear spring holds: F_s = -(T + N x / d) (the force on the
      // upper disk is -F_s t, t ~ (-1, 0)), and the spring stretch is |F_s| / ks.
      const double x = m.x()[0];
      CHECK(m.pair(0).fs == Approx(-(T + N * x / 2.0)).epsilon(1e-6));
      CHECK(x == Approx(-m.pair(0).fs / 5e8).epsilon(1e-6));
      CHECK(x == Approx(T / 5e8).epsilon(2e-3));  // the small-displacement answer
    } else {
      CHECK(m.x()[0] > 10 * T / 5e8);  // sliding away
    }
  }
}

TEST_CASE("a servo-controlled wall brings a packed box to its target stress", "[geomech]") {
  Model m;
  const auto mat = m.add_material({1e9, 5e8, 0.5, 2000.0});
  for (const Disk& d : hexagonal_packing(10, 10, 1.0)) m.add_disk(d.x, d.z, d.r, mat);
  const double bottom = 2.0 + 9 * std::sqrt(3.0);
  Wall floor, top;
  floor.axis = top.axis = Wall::Axis::z;
  floor.position = bottom;
  floor.side = -1;
  floor.kn = top.kn = 1e9;
  top.position = 0.0;
  top.side = 1;
  top.servo_target = 1e6;  // Pa
  top.length = 21.0;
  Wall left, right;  // rigid sides: a uniaxial (oedometric) box
  left.axis = right.axis = Wall::Axis::x;
  left.kn = right.kn = 1e9;
  left.position = 0;
  left.side = 1;
  right.position = 21.0;
  right.side = -1;
  Options o;
  o.dt = 1;
  o.local_damping = 0.7;
  m.set_options(o);
  m.add_wall(floor);
  m.add_wall(top);
  m.add_wall(left);
  m.add_wall(right);
  m.finish_setup();
  m.scale_masses(1.0);
  m.cycle(20000);
  const double sigma_top = m.walls()[1].force / top.length;
  const double sigma_floor = m.walls()[0].force / top.length;
  CHECK(sigma_top == Approx(1e6).epsilon(1e-3));
  CHECK(sigma_floor == Approx(1e6).epsilon(1e-2));  // the same load reaches the floor at rest
}

TEST_CASE("the particle cycle gives the same bits on 1 and 2 threads, and the neighbour-list skin does not change the answer",
          "[geomech]") {
  auto run = [](int threads, double skin) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    Model m = bonded_block(12, 3e5, 0.3, 0.5);
    // A servo wall on top: its force, summed over the disks, steers the run.
    Wall top;
    top.axis = Wall::Axis::z;
    top.position = 0;
    top.side = 1;
    top.kn = 24e9;
    top.length = 12 * 40.0;
    top.servo_target = 2e5;
    m.add_wall(top);
    Options o = m.options();
    o.skin = skin;
    o.dt = 0.3 * m.critical_timestep();
    m.set_options(o);
    m.cycle(3000);
    omp_set_num_threads(before);
    return m;
  };
  Model a = run(1, 0), b = run(2, 0), c = run(2, 10.0);
  REQUIRE(a.broken_bonds().size() > 10);
  long differ = 0, differ_skin = 0;
  double worst_skin = 0;
  for (std::size_t p = 0; p < a.n_disks(); ++p) {
    differ += (a.x()[p] != b.x()[p] || a.z()[p] != b.z()[p] || a.w()[p] != b.w()[p]) ? 1 : 0;
    differ_skin += (a.x()[p] != c.x()[p] || a.z()[p] != c.z()[p]) ? 1 : 0;
    worst_skin = std::max(worst_skin, std::fabs(a.z()[p] - c.z()[p]));
  }
  CHECK(differ == 0);
  CHECK(a.broken_bonds().size() == b.broken_bonds().size());
  INFO("disks that differ with a 10 m skin: " << differ_skin << ", largest |dz| " << worst_skin);
  CHECK(worst_skin < 1e-9);
}

TEST_CASE("the packings tile without overlap: hexagonal disks touch six neighbours, square-centred disks their corners", "[geomech]") {
  Model m;
  const auto mat = m.add_material({1e9, 5e8, 0.5, 2000.0});
  const auto hex = hexagonal_packing(12, 12, 1.0);
  for (const Disk& d : hex) m.add_disk(d.x, d.z, d.r, mat);
  Options o;
  o.dt = 1;
  m.set_options(o);
  m.finish_setup();
  std::vector<int> contacts(hex.size(), 0);
  for (std::size_t k = 0; k < m.n_pairs(); ++k) {
    const auto p = m.pair(k);
    const double gap = p.d - 2.0;
    CHECK(gap > -1e-12);
    if (gap < 1e-12) {
      ++contacts[p.i];
      ++contacts[p.j];
    }
  }
  for (std::size_t q = 0; q < hex.size(); ++q)
    if (hex[q].row > 0 && hex[q].row < 11 && hex[q].column > 0 && hex[q].column < 11) CHECK(contacts[q] == 6);
  const auto sq = square_centred_packing(5, 5, 1.0);
  CHECK(sq.size() == 25u + 16u);
  for (const Disk& c : sq) {
    if (!c.centre) continue;
    int touching = 0;
    for (const Disk& d : sq) {
      if (d.centre) continue;
      const double gap = std::hypot(d.x - c.x, d.z - c.z) - d.r - c.r;
      CHECK(gap > -1e-12);
      touching += std::fabs(gap) < 1e-12 ? 1 : 0;
    }
    CHECK(touching == 4);
  }
}

TEST_CASE("bad particle input names the value and the range", "[geomech]") {
  Model m;
  REQUIRE_THROWS_WITH(m.add_material({0.0, 1.0, 0.5, 1000.0}), Catch::Contains("kn = 0 N/m: must be > 0"));
  const auto mat = m.add_material({1e9, 5e8, 0.5, 1000.0});
  REQUIRE_THROWS_WITH(m.add_disk(0, 0, -1, mat), Catch::Contains("radius = -1 m: must be > 0"));
  Options o;
  o.dt = 1;
  o.local_damping = 1.2;
  REQUIRE_THROWS_WITH(m.set_options(o), Catch::Contains("alpha = 1.2: must be in [0, 1)"));
  // A blow-up names the disk, the cycle and the largest stable step (here a non-finite load).
  Model f = fig_1_4(0.0, 0.5);
  f.cycle(10);
  f.fx_external()[0] = std::nan("");
  REQUIRE_THROWS_WITH(f.cycle(5), Catch::Contains("disk 0") && Catch::Contains("at cycle 11") &&
                                      Catch::Contains("largest stable step"));
}

TEST_CASE("measurement circles: an affine strain of the hexagonal lattice gives (3.11)'s stress up to the circle's porosity, and the strain back",
          "[geomech]") {
  const double kn = 8.8e10, r = 1.0;  // bonded_lattice's kn
  Model m = bonded_lattice(40, r);
  const std::vector<double> x0 = m.x(), z0 = m.z();
  // A small affine displacement u = G X (compression along z, shear), disks held, rotations
  // equal to the macroscopic one so that the shear springs carry the symmetric part only.
  const double gxx = 1e-5, gxz = 1e-5, gzx = 3e-5, gzz = -6e-5;
  for (std::size_t p = 0; p < m.n_disks(); ++p) {
    m.x()[p] = x0[p] + gxx * x0[p] + gxz * z0[p];
    m.z()[p] = z0[p] + gzx * x0[p] + gzz * z0[p];
    m.fixity()[p] = fix_x | fix_z | fix_rotation;
  }
  // One cycle computes the forces of the shifted state: normal springs from the overlaps; the
  // shear springs from nothing (they are incremental), so compare the normal part only:
  // sigma_ij = (1/V) sum d^2 kn (I.eps.I) I_i I_j with ks = 0 in (3.14).
  m.cycle(1);
  const Circle c{40.0, 35.0, 12.0};
  const CircleStress s = measure_stress(m, c);
  const double exx = gxx, ezz = gzz, exz = 0.5 * (gxz + gzx);
  // (3.14) for the hexagonal lattice's three contact directions, ks -> 0 (the springs of an
  // instantly imposed strain): C_ijkl = (1/V) kn d^2 sum I_i I_j I_k I_l, V = 2 sqrt(3) r^2.
  double ref[2][2] = {{0, 0}, {0, 0}};
  const double pi = 3.14159265358979323846;
  for (double a : {0.0, pi / 3, 2 * pi / 3}) {
    const double I[2] = {std::cos(a), std::sin(a)};
    const double stretch = I[0] * I[0] * exx + 2 * I[0] * I[1] * exz + I[1] * I[1] * ezz;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) ref[i][j] -= kn * 4 * r * r * stretch * I[i] * I[j] / (2 * std::sqrt(3.0) * r * r);
  }
  // The estimator scales the disks' sum by (1 - n_circle) / (disk area): exact when the circle's
  // porosity is the lattice's, off by their ratio otherwise; the remaining error is the finite
  // strain's (~1e-4).
  const double n_hex = 1 - pi / (2 * std::sqrt(3.0));
  const double factor = (1 - s.porosity) / (1 - n_hex);
  const double scale = std::fabs(ref[1][1]);
  CHECK(s.szz == Approx(factor * ref[1][1]).margin(2e-4 * scale));
  CHECK(s.sxx == Approx(factor * ref[0][0]).margin(2e-4 * scale));
  CHECK(s.sxz == Approx(factor * ref[0][1]).margin(2e-4 * scale));
  CHECK(std::fabs(factor - 1) < 0.02);
  CHECK(s.coordination == Approx(6.0));
  const CircleStrain e = measure_strain(m, x0, z0, c);
  CHECK(e.exx == Approx(exx).epsilon(1e-9));
  CHECK(e.ezz == Approx(ezz).epsilon(1e-9));
  CHECK(e.exz == Approx(exz).epsilon(1e-9));
  CHECK(e.rotation == Approx(0.5 * (gzx - gxz)).epsilon(1e-9));
}

TEST_CASE("the disk-circle overlap is the lens area: none, whole, half at the rim of a large circle", "[geomech]") {
  const double pi = 3.14159265358979323846;
  CHECK(disk_circle_overlap(1, 5, 3) == 0.0);
  CHECK(disk_circle_overlap(1, 1, 3) == Approx(pi));
  CHECK(disk_circle_overlap(5, 1, 2) == Approx(4 * pi));               // the circle inside the disk
  CHECK(disk_circle_overlap(1e-3, 1e3, 1e3) == Approx(0.5 * pi * 1e-6).epsilon(1e-5));  // rim of a huge circle
  // Two equal unit circles at distance 1: 2 pi / 3 - sqrt(3) / 2.
  CHECK(disk_circle_overlap(1, 1, 1) == Approx(2 * pi / 3 - std::sqrt(3.0) / 2).epsilon(1e-12));
}

TEST_CASE("the critical time step of a bonded lattice scales with the disk size, and a random vibration at 0.99 of it stays bounded",
          "[geomech]") {
  Model big = bonded_lattice(10, 1.0, true), small = bonded_lattice(10, 1e-3, true);
  // m ~ r^2 at fixed kn: every frequency scales as 1 / r (a bound mixing a rotation's r^2 with a
  // translation's 1 would not).
  CHECK(small.critical_timestep() / big.critical_timestep() == Approx(1e-3).epsilon(1e-9));
  Options o = small.options();
  o.dt = 0.99 * small.critical_timestep();
  small.set_options(o);
  unsigned seed = 12345;
  auto uniform = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / static_cast<double>(1u << 24) - 0.5;
  };
  for (std::size_t p = 0; p < small.n_disks(); ++p) {
    small.vx()[p] = 1e-3 * uniform();
    small.vz()[p] = 1e-3 * uniform();
    small.w()[p] = 1.0 * uniform();
  }
  small.cycle(10);
  const double e0 = small.energy().kinetic + small.energy().strain;
  small.cycle(5000);
  const double e1 = small.energy().kinetic + small.energy().strain;
  CHECK(e1 < 1.5 * e0);  // undamped and stable: the energy neither grows nor leaks away
  CHECK(e1 > 0.5 * e0);
}
