// Clusters of the modified DEM (thesis (4.2)-(4.13)): the micro-stiffness reproduces the
// macro-stiffness C, for good, obtuse and anisotropic cases, and equals the constant-strain
// finite element.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "geomech/cluster.h"
#include "tests/geomech/mdem_tolerances.h"

using namespace fourd;
using namespace fourd::geomech;
using fourd::geomech::test::kRoundingPerCondition2;

namespace {

using Tri = std::array<Point2, 3>;

// Corner displacements of the uniform strain eps = (exx, ezz, gamma_xz) plus a rigid motion.
Eigen::Matrix<double, 6, 1> uniform_strain_displacements(const Tri& p, const Voigt3& eps, double rot) {
  Eigen::Matrix<double, 6, 1> u;
  for (int c = 0; c < 3; ++c) {
    const double x = p[c][0], z = p[c][1];
    u(2 * c) = eps(0) * x + 0.5 * eps(2) * z - rot * z + 0.3;
    u(2 * c + 1) = 0.5 * eps(2) * x + eps(1) * z + rot * x - 0.2;
  }
  return u;
}

Eigen::Matrix3d anisotropic_C() {
  // A tilted-TI-like in-plane stiffness with all couplings non-zero (positive definite).
  Eigen::Matrix3d C;
  C << 30e9, 8e9, 2e9,
       8e9, 20e9, -1.5e9,
       2e9, -1.5e9, 7e9;
  return C;
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

void check_reproduces(const Tri& p, const Eigen::Matrix3d& C) {
  const Cluster c = make_cluster(p, {0, 1, 2}, C);
  // K = A M^-T C M^-1 carries two inverses of M: rounding grows as cond(M)^2.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(c.M);
  const double cond = svd.singularValues()(0) / svd.singularValues()(2);
  const double kDenseAlgebra = std::max(fourd::geomech::test::kDenseAlgebra, kRoundingPerCondition2 * cond * cond);
  INFO("cond(M) = " << cond);
  // (4.11): C = (1/A) M^T K M
  CHECK(rel(c.M.transpose() * c.K * c.M / c.area, C) < kDenseAlgebra);
  // A uniform strain: relative displacements are M eps (4.8), and the stress of the contact
  // forces (4.6) is C eps; a rigid motion adds nothing.
  for (const Voigt3& eps : {Voigt3(1e-4, 0, 0), Voigt3(0, -2e-4, 0), Voigt3(0, 0, 3e-4), Voigt3(1e-4, -5e-5, 2e-4)}) {
    const Eigen::Vector3d U = contact_operator(c) * uniform_strain_displacements(p, eps, 1e-3);
    CHECK(rel(U, c.M * eps) < kDenseAlgebra);
    const Voigt3 sigma = cluster_stress(c, c.K * U);
    CHECK(rel(sigma, C * eps) < kDenseAlgebra);
    CHECK(rel(contact_forces(c, sigma), c.K * U) < kDenseAlgebra);
  }
  // Nodal stiffness of the cluster, G^T K G, is the constant-strain triangle's A B^T C B.
  const Eigen::Matrix<double, 3, 6> G = contact_operator(c);
  CHECK(rel(G.transpose() * c.K * G, fem_triangle_stiffness(p, C)) < kDenseAlgebra);
}

}  // namespace

TEST_CASE("a cluster reproduces an isotropic plane-strain C for a good triangle", "[geomech]") {
  check_reproduces({Point2{0, 0}, Point2{100, 10}, Point2{40, 90}}, isotropic_plane_strain(10e9, 0.25).C);
}

TEST_CASE("a cluster reproduces C for an obtuse triangle with an imaginary edge (thesis Fig 4.7)", "[geomech]") {
  // Largest angle ~157 degrees: the edges' Voronoi contacts meet outside the triangle.
  check_reproduces({Point2{0, 0}, Point2{100, 0}, Point2{50, 10}}, isotropic_plane_strain(10e9, 0.25).C);
  // Nearly degenerate (largest angle ~176 degrees).
  check_reproduces({Point2{0, 0}, Point2{100, 0}, Point2{50, 2}}, isotropic_plane_strain(10e9, 0.25).C);
}

TEST_CASE("a cluster reproduces a general anisotropic C", "[geomech]") {
  check_reproduces({Point2{10, 20}, Point2{80, 35}, Point2{30, 70}}, anisotropic_C());
  check_reproduces({Point2{0, 0}, Point2{60, 0}, Point2{58, 5}}, anisotropic_C());
}

TEST_CASE("plane strain from a 3D VTI stiffness keeps C11, C13, C33, C55 and C12 out of plane", "[geomech]") {
  Eigen::Matrix<double, 6, 6> C6 = Eigen::Matrix<double, 6, 6>::Zero();
  const double c11 = 40e9, c12 = 12e9, c13 = 10e9, c33 = 30e9, c44 = 9e9, c66 = 14e9;
  C6(0, 0) = C6(1, 1) = c11;
  C6(0, 1) = C6(1, 0) = c12;
  C6(0, 2) = C6(2, 0) = C6(1, 2) = C6(2, 1) = c13;
  C6(2, 2) = c33;
  C6(3, 3) = C6(4, 4) = c44;
  C6(5, 5) = c66;
  const PlaneStiffness s = plane_strain_from_3d(C6);
  CHECK(s.C(0, 0) == c11);
  CHECK(s.C(1, 1) == c33);
  CHECK(s.C(0, 1) == c13);
  CHECK(s.C(2, 2) == c44);
  CHECK(s.c_yy(0) == c12);
  CHECK(s.c_yy(1) == c13);
  C6(4, 4) = -1e9;
  REQUIRE_THROWS_WITH(plane_strain_from_3d(C6), Catch::Contains("not positive definite"));
}

TEST_CASE("isotropic plane strain matches lambda and mu, and refuses bad E and nu", "[geomech]") {
  const PlaneStiffness s = isotropic_plane_strain(10e9, 0.25);
  const double mu = 4e9, lambda = 4e9;
  CHECK(s.C(0, 0) == Approx(lambda + 2 * mu).epsilon(1e-14));
  CHECK(s.C(0, 1) == Approx(lambda).epsilon(1e-14));
  CHECK(s.C(2, 2) == Approx(mu).epsilon(1e-14));
  CHECK(s.c_yy(0) == Approx(lambda).epsilon(1e-14));
  REQUIRE_THROWS_AS(isotropic_plane_strain(10e9, 0.5), InputError);
  REQUIRE_THROWS_WITH(isotropic_plane_strain(10e9, -1.0), Catch::Contains("(-1, 0.5)"));
  REQUIRE_THROWS_WITH(isotropic_plane_strain(0, 0.2), Catch::Contains("> 0"));
}

TEST_CASE("an inverted or degenerate triangle is refused with its corners", "[geomech]") {
  const Eigen::Matrix3d C = isotropic_plane_strain(10e9, 0.25).C;
  REQUIRE_THROWS_WITH(make_cluster({Point2{0, 0}, Point2{0, 10}, Point2{10, 0}}, {0, 1, 2}, C), Catch::Contains("inverted"));
  REQUIRE_THROWS_WITH(make_cluster({Point2{0, 0}, Point2{5, 5}, Point2{10, 10}}, {0, 1, 2}, C), Catch::Contains("degenerate"));
  REQUIRE_THROWS_AS(strain_operator({Point2{0, 0}, Point2{0, 10}, Point2{10, 0}}), NumericalError);
}
