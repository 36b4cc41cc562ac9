#include "geomech/cluster.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"

namespace fourd::geomech {

PlaneStiffness isotropic_plane_strain(double E, double nu) {
  if (!(E > 0) || !std::isfinite(E))
    throw InputError(fmt::format("Young's modulus E = {:g} Pa: must be finite and > 0", E));
  if (!(nu > -1.0 && nu < 0.5))
    throw InputError(fmt::format("Poisson's ratio nu = {:g}: must be in (-1, 0.5)", nu));
  const double mu = E / (2.0 * (1.0 + nu));
  const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  PlaneStiffness s;
  s.C << lambda + 2.0 * mu, lambda, 0.0,
         lambda, lambda + 2.0 * mu, 0.0,
         0.0, 0.0, mu;
  s.c_yy << lambda, lambda, 0.0;
  return s;
}

PlaneStiffness plane_strain_from_3d(const Eigen::Matrix<double, 6, 6>& C6) {
  // Voigt 11 22 33 23 13 12 -> in-plane (xx = 11, zz = 33, xz = 13) rows and columns 0, 2, 4.
  const int idx[3] = {0, 2, 4};
  PlaneStiffness s;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) s.C(a, b) = C6(idx[a], idx[b]);
    s.c_yy(a) = C6(1, idx[a]);
  }
  const double scale = s.C.cwiseAbs().maxCoeff();
  if (!(scale > 0) || !std::isfinite(scale) || (s.C - s.C.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw InputError("anisotropic stiffness: the in-plane C (C11, C33, C55, C13, ...) must be finite and symmetric");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(s.C);
  if (!(eig.eigenvalues().minCoeff() > 0))
    throw InputError(fmt::format("anisotropic stiffness: the in-plane C is not positive definite (smallest eigenvalue {:g} Pa)",
                                 eig.eigenvalues().minCoeff()));
  return s;
}

namespace {

double signed_area(const std::array<Point2, 3>& p) { return 0.5 * orient2d(p[0], p[1], p[2]); }

void require_positive_area(const std::array<Point2, 3>& p, double A) {
  // Relative to the squared longest edge: below ~1e-12 the triangle is degenerate to rounding.
  double l2 = 0;
  for (int m = 0; m < 3; ++m) {
    const double dx = p[(m + 1) % 3][0] - p[m][0], dz = p[(m + 1) % 3][1] - p[m][1];
    l2 = std::max(l2, dx * dx + dz * dz);
  }
  if (!(A > 1e-12 * l2))
    throw NumericalError(fmt::format(
        "triangle ({:g}, {:g}), ({:g}, {:g}), ({:g}, {:g}) m has signed area {:g} m^2: it is {} "
        "(corners must run counter-clockwise in (x, z) and span a positive area)",
        p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1], A, A < 0 ? "inverted" : "degenerate"));
}

}  // namespace

Cluster make_cluster(const std::array<Point2, 3>& p, const std::array<int, 3>& node,
                     const Eigen::Matrix3d& C) {
  Cluster c;
  c.node = node;
  c.area = signed_area(p);
  require_positive_area(p, c.area);
  for (int m = 0; m < 3; ++m) {
    const Point2& a = p[(m + 1) % 3];
    const Point2& b = p[(m + 2) % 3];
    const Eigen::Vector2d d(b[0] - a[0], b[1] - a[1]);
    c.length[m] = d.norm();
    c.normal[m] = d / c.length[m];
    const double l1 = c.normal[m](0), l2 = c.normal[m](1);
    c.M.row(m) << c.length[m] * l1 * l1, c.length[m] * l2 * l2, c.length[m] * l1 * l2;
  }
  // K = A M^-T C M^-1, symmetrised against rounding (C is symmetric, so K is).
  const Eigen::Matrix3d Minv = c.M.inverse();
  const Eigen::Matrix3d K = c.area * Minv.transpose() * C * Minv;
  c.K = 0.5 * (K + K.transpose());
  return c;
}

Eigen::Matrix<double, 3, 6> contact_operator(const Cluster& c) {
  Eigen::Matrix<double, 3, 6> G = Eigen::Matrix<double, 3, 6>::Zero();
  for (int m = 0; m < 3; ++m) {
    const int a = (m + 1) % 3, b = (m + 2) % 3;
    G(m, 2 * b) = c.normal[m](0);
    G(m, 2 * b + 1) = c.normal[m](1);
    G(m, 2 * a) = -c.normal[m](0);
    G(m, 2 * a + 1) = -c.normal[m](1);
  }
  return G;
}

Voigt3 cluster_stress(const Cluster& c, const Eigen::Vector3d& F) { return c.M.transpose() * F / c.area; }

Eigen::Vector3d contact_forces(const Cluster& c, const Voigt3& sigma) {
  return c.area * c.M.transpose().partialPivLu().solve(sigma);
}

Eigen::Matrix<double, 3, 6> strain_operator(const std::array<Point2, 3>& p) {
  const double A = signed_area(p);
  require_positive_area(p, A);
  // Linear shape functions N_i = (a_i + b_i x + c_i z) / (2A): b_i = z_j - z_k, c_i = x_k - x_j.
  Eigen::Matrix<double, 3, 6> B = Eigen::Matrix<double, 3, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    const Point2& pj = p[(i + 1) % 3];
    const Point2& pk = p[(i + 2) % 3];
    const double b = (pj[1] - pk[1]) / (2.0 * A);
    const double cc = (pk[0] - pj[0]) / (2.0 * A);
    B(0, 2 * i) = b;
    B(1, 2 * i + 1) = cc;
    B(2, 2 * i) = cc;
    B(2, 2 * i + 1) = b;
  }
  return B;
}

Eigen::Matrix<double, 6, 6> fem_triangle_stiffness(const std::array<Point2, 3>& p, const Eigen::Matrix3d& C) {
  const Eigen::Matrix<double, 3, 6> B = strain_operator(p);
  return signed_area(p) * B.transpose() * C * B;
}

}  // namespace fourd::geomech
