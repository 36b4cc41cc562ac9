// Failed clusters (geomech/relax.h FailedContacts, geomech/cluster_failure.h): the contact law
// on one triangle with every node prescribed, the crack geometry and density, the draws.
#include <catch2/catch.hpp>

#include <cmath>

#include "geomech/cluster.h"
#include "geomech/cluster_failure.h"
#include "geomech/elastic_problem.h"
#include "geomech/engine.h"
#include "geomech/validation.h"
#include "geomech/relax.h"

using namespace fourd;
using namespace fourd::geomech;

namespace {

struct OneTriangle {
  TriMesh mesh;
  ElasticProblem p;
  OneTriangle() {
    mesh.nodes = {{0, 0}, {1, 0}, {0, 1}};
    mesh.triangles = {{0, 1, 2}};
    mesh.material = {0};
    mesh.compartment = {-1};
    p.mesh = &mesh;
    p.C = {isotropic_plane_strain(10e9, 0.25).C};
    p.constrained.assign(6, 1);
  }
};

// Contact m = 2 joins node 0 (a) to node 1 (b): n = (1, 0), t = (0, 1).
FailedContacts failed_state() {
  FailedContacts fc;
  fc.resize(1);
  fc.failed[0] = 1;
  fc.mu[0] = 0.5;
  for (int m = 0; m < 3; ++m) {
    fc.kn[m] = 1e9, fc.ks[m] = 0.5e9, fc.fn_ref[m] = -1e6, fc.f_eff0[m] = -1e6;
  }
  return fc;
}

}  // namespace

TEST_CASE("a failed contact: compression-only normal spring, Coulomb-capped shear spring", "[geomech][failure]") {
  OneTriangle t;
  const ExplicitSolver ex(t.p);
  RelaxOptions opt;
  auto run = [&](double ux1, double uz1) {
    FailedContacts fc = failed_state();
    ElasticProblem q = t.p;
    q.prescribed = {0, 0, ux1, uz1, 0, 0};
    ex.relax(q, opt, {}, &fc);
    return fc;
  };
  // Closing by 0.1 mm: F_n = -1 MN/m - kn 1e-4 m.
  FailedContacts c = run(-1e-4, 0);
  CHECK(c.fn[2] == Approx(-1e6 - 1e5).epsilon(1e-12));
  CHECK(c.state[2] == 0);
  // Opening by 2 mm, past the 1 mm that unloads it: separated, no force.
  c = run(2e-3, 0);
  CHECK(c.fn[2] == 0.0);
  CHECK(c.state[2] == 1);
  // Sliding by 0.5 mm: ks 0.5 mm = 0.25 MN/m < mu |F_n| = 0.5 MN/m: elastic; by 2 mm the
  // trial 1 MN/m is capped at 0.5 MN/m and the contact slides.
  c = run(0, 0.5e-3);
  CHECK(c.fs_now[2] == Approx(0.25e6).epsilon(1e-12));
  CHECK(c.state[2] == 0);
  c = run(0, 2e-3);
  CHECK(c.fs_now[2] == Approx(0.5e6).epsilon(1e-12));
  CHECK(c.state[2] == 2);
}

TEST_CASE("cracks lie on the cluster's share of the contact facet; their density is sum L^2 / (8 A)", "[geomech][failure]") {
  OneTriangle t;
  const ExplicitSolver ex(t.p);
  FailedContacts fc = failed_state();
  fc.state = {0, 0, 1};  // contact 2 (node 0 -> node 1, along x) open
  std::vector<int> crack_step;
  const std::vector<Crack> cr = current_cracks(ex, t.mesh, fc, 3, crack_step);
  REQUIRE(cr.size() == 1);
  // Edge (0,0)-(1,0): midpoint (0.5, 0), length 1; h = 2 A / (3 d) = 1/3, inward +z: the
  // crack's midpoint (0.5, 1/6), normal along x (angle 0), mode 1, step 3.
  CHECK(cr[0].x == Approx(0.5));
  CHECK(cr[0].z == Approx(1.0 / 6));
  CHECK(cr[0].angle == Approx(0).margin(1e-15));
  CHECK(cr[0].length == Approx(1.0 / 3));
  CHECK(cr[0].mode == 1);
  CHECK(cr[0].step == 3);
  // The step stays the first one the crack was seen in.
  CHECK(current_cracks(ex, t.mesh, fc, 4, crack_step)[0].step == 3);
  Grid2D g{2, 2, 0.25, 0.5, 0.25, 0.5, VerticalAxis::depth};
  const Field d = crack_density_on_grid(cr, g);
  CHECK(d(0, 1) == Approx((1.0 / 9) / (8 * 0.25)));
  CHECK(d(0, 0) == 0.0);
  // The two clusters' shares of one opened edge are one crack of their summed length.
  std::vector<Crack> two = {cr[0], cr[0]};
  two[1].z = 0.2, two[1].length = 0.25;
  CHECK(crack_density_on_grid(two, g)(0, 1) == Approx((1.0 / 3 + 0.25) * (1.0 / 3 + 0.25) / (8 * 0.25)));
  // The orientation moments, L^2-weighted: cracks of lengths 1 and 2 with normals at 30 and
  // -60 deg in one cell (edges 1 and 2: not merged) give <cos 2 theta> = (cos 60 + 4 cos(-120)) / 5
  // = -0.3 and <sin 2 theta> = (sin 60 + 4 sin(-120)) / 5 = -0.6 sqrt 3 / 2.
  const double deg = 3.14159265358979323846 / 180;
  std::vector<Crack> pair = {{0.3, 0.3, 30 * deg, 1, 1, 1.0, 1}, {0.35, 0.3, -60 * deg, 1, 1, 2.0, 2}};
  CHECK(crack_orientation_on_grid(pair, g)(0, 0) == Approx(-0.3).epsilon(1e-12));
  CHECK(crack_orientation_on_grid(pair, g, CrackMoment::sin2)(0, 0) == Approx(-0.6 * std::sqrt(3.0) / 2).epsilon(1e-12));
  CHECK(crack_orientation_on_grid(pair, g, CrackMoment::sin2)(1, 1) == 0.0);  // no crack there
}

TEST_CASE("strength draws are uniform in their ranges and the same for the same seed", "[geomech][failure]") {
  StrengthRange r;
  r.given = true;
  r.cohesion[0] = 1e6, r.cohesion[1] = 10e6;
  r.friction[0] = r.friction[1] = 0.5;
  const std::vector<int> mat(20000, 0);
  const std::vector<Strength> a = draw_strengths(mat, {r}, 7), b = draw_strengths(mat, {r}, 7), c = draw_strengths(mat, {r}, 8);
  double mean = 0, lo = 1e300, hi = 0;
  for (const auto& s : a) mean += s.cohesion / a.size(), lo = std::min(lo, s.cohesion), hi = std::max(hi, s.cohesion);
  // Uniform on [1, 10] MPa: mean 5.5 MPa, standard error 2.6 MPa / sqrt(20000) = 0.018 MPa: 5 of them.
  CHECK(mean == Approx(5.5e6).margin(0.09e6));
  CHECK(lo >= 1e6);
  CHECK(hi < 10e6);
  CHECK(a[123].cohesion == b[123].cohesion);
  CHECK(a[123].cohesion != c[123].cohesion);
  CHECK(a[5].friction_angle == 0.5);
}

TEST_CASE("a cluster switched to contacts keeps its stress", "[geomech][failure]") {
  OneTriangle t;
  const ExplicitSolver ex(t.p);
  ElasticProblem q = t.p;
  q.prescribed = {0, 0, -1e-4, 2e-5, 3e-5, -1.2e-4};  // a compressive, sheared state
  const std::vector<double> f_eff0 = {-2e6, -3e6, -1e6};
  FailedContacts intact;
  intact.resize(1);
  const Voigt3 before = effective_cluster_stresses(ex, intact, f_eff0, q.prescribed)[0];
  RelaxOptions opt;
  FailedContacts fc;
  fc.resize(1);
  switch_to_contacts(ex, 0, 1.5 /* mu = tan 1.5 = 14: no slip */, 0.5, f_eff0, q.prescribed, fc);
  ex.relax(q, opt, {}, &fc);  // commits the contact forces at this u
  const Voigt3 after = effective_cluster_stresses(ex, fc, f_eff0, q.prescribed)[0];
  for (int c = 0; c < 3; ++c) CHECK(after(c) == Approx(before(c)).epsilon(1e-12).margin(1e-6));
}

namespace {

struct InjectionOutcome {
  std::vector<double> failure;  // per cluster, 0 intact, 1 tensile, 2 shear
  std::size_t rounds = 0, failed = 0;
  long cycles = 0;
};

// The §5.2.1 injection at +10 MPa on 25 m clusters (1435 in the reservoir), one step.
InjectionOutcome injection(double radius, double tolerance_factor) {
  GeomechInputs in = section_5_2_1_inputs({10e6}, 25, 300);
  in.failure.round_radius = radius;
  in.failure.round_tolerance_factor = tolerance_factor;
  const GeomechState st = run_engine("mdem", in);
  InjectionOutcome o;
  o.failure = st.mesh->steps.back().cluster_failure;
  o.rounds = st.mesh->failure.back().rounds;
  o.failed = st.mesh->failure.back().failed_total;
  o.cycles = st.mesh->failure.back().cycles;
  REQUIRE(st.mesh->failure.back().still_past == 0);
  return o;
}

}  // namespace

TEST_CASE("failure rounds: a looser tolerance during the rounds and a reach as large as the model keep the failed set", "[geomech][failure]") {
  // The rounds relaxed to 10 x the tolerance, then confirmed at it, fail the same clusters as
  // rounds relaxed to the tolerance each (the check that ends the rounds is at the tolerance
  // either way), in fewer cycles; a reach of 1e6 cluster sizes is the whole model, the round's
  // largest (radius 0), cluster for cluster.
  const InjectionOutcome tight = injection(0, 1), loose = injection(0, 10), wide = injection(1e6, 10);
  INFO("rounds " << tight.rounds << " / " << loose.rounds << ", failed " << tight.failed << " / " << loose.failed << ", cycles "
                 << tight.cycles << " / " << loose.cycles);
  CHECK(tight.failed > 500);
  CHECK(loose.failure == tight.failure);
  CHECK(loose.cycles < 0.8 * tight.cycles);
  CHECK(wide.failure == loose.failure);
  CHECK(wide.rounds == loose.rounds);
}

TEST_CASE("failure rounds: a local reach lets fronts far apart fail in the same round", "[geomech][failure]") {
  // With the rule's reach cut to 5 cluster sizes, the overstressed clusters at the reservoir's
  // two ends and along its top are judged against their own neighbourhood's worst: fewer
  // rounds, more clusters failed (a cluster is no longer held back by a worse one far away).
  const InjectionOutcome global = injection(0, 10), local = injection(5, 10);
  INFO("rounds " << global.rounds << " / " << local.rounds << ", failed " << global.failed << " / " << local.failed);
  CHECK(local.rounds < global.rounds);
  CHECK(local.failed >= global.failed);
}
