#pragma once
// Clusters of the modified DEM (thesis §4.2, Figs 4.1-4.2): a triangle of the mesh is a
// cluster of three elements (its nodes) joined by three contacts (its edges). Each contact m
// carries a normal force F_m along the unit vector n_m = (l_m1, l_m2) from one element to the
// other; the micro-stiffness K (3 x 3) couples the three forces to the three relative normal
// displacements U_m (4.2)-(4.3), and is chosen so that the cluster reproduces the continuum
// stiffness C exactly:
//   M (4.7)-(4.8):   row m = d_m [l_m1^2, l_m2^2, l_m1 l_m2]   (U = M eps for uniform strain)
//   stress (4.5)-(4.6):  sigma = (1/A) M^T F
//   C = (1/A) M^T K M  (4.10)-(4.11)   =>   K = A M^-T C M^-1.
// M is invertible for every non-degenerate triangle (three distinct edge directions), obtuse
// ones included (thesis §4.2.4: the edge whose Voronoi contact falls outside the triangle is
// "imaginary", the algebra is unchanged). The cluster's nodal forces are those of the
// constant-strain finite element with the same C (K^e = A B^T C B, thesis p. 81), which the
// tests check.
//
// Sign convention of these kernels (stated once, CONVENTIONS.md): strain extension positive,
// stress TENSION positive, so that sigma = C eps and F = K U with F > 0 a pulling contact.
// The engine (mdem_engine.h) turns stresses to compression positive where it fills the
// GeomechState. Voigt order (xx, zz, xz) with engineering shear gamma_xz = 2 eps_xz, so that
// sigma . eps is the energy density. Units: Pa, m, N/m (forces per metre out of the plane).
#include <array>

#include <Eigen/Dense>

#include "geomech/polygon.h"

namespace fourd::geomech {

using Voigt3 = Eigen::Vector3d;  // (xx, zz, xz): stress in Pa, or strain with gamma_xz

// In-plane stiffness of a plane-strain material: sigma = C eps on (xx, zz, xz), and the
// out-of-plane stress sigma_yy = c_yy . eps (eps_yy = 0).
struct PlaneStiffness {
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  Eigen::RowVector3d c_yy = Eigen::RowVector3d::Zero();
};

// Isotropic, plane strain: lambda + 2 mu on the diagonal, lambda off it, mu for shear;
// c_yy = (lambda, lambda, 0). E in Pa (> 0), nu in (-1, 0.5); throws InputError otherwise.
PlaneStiffness isotropic_plane_strain(double E, double nu);

// A general anisotropic material from its 3D Voigt stiffness (6 x 6, order 11 22 33 23 13 12
// with x = 1, y = 2 (out of plane), z = 3), reduced to plane strain in the x-z plane.
// Throws InputError unless the in-plane C is symmetric positive definite.
PlaneStiffness plane_strain_from_3d(const Eigen::Matrix<double, 6, 6>& C6);

struct Cluster {
  std::array<int, 3> node{};          // mesh node indices, counter-clockwise
  double area = 0;                    // m^2 (unit thickness)
  // Contact m joins corners (m + 1) % 3 -> (m + 2) % 3 (the edge opposite corner m).
  std::array<Eigen::Vector2d, 3> normal;  // unit vector along the contact, (l_m1, l_m2)
  std::array<double, 3> length{};     // d_m, m
  Eigen::Matrix3d M;                  // (4.7)
  Eigen::Matrix3d K;                  // micro-stiffness (4.11) inverted, N/m
};

// The cluster of a triangle with corners p (counter-clockwise in (x, z)) for the stiffness C.
// Throws NumericalError for a triangle whose signed area is not positive (inverted or
// degenerate), naming the corners.
Cluster make_cluster(const std::array<Point2, 3>& p, const std::array<int, 3>& node,
                     const Eigen::Matrix3d& C);

// G (3 x 6): relative normal displacements U = G u of the three contacts from the corner
// displacements u = (ux0, uz0, ux1, uz1, ux2, uz2); U_m = n_m . (u_b - u_a) for the contact
// a -> b. The nodal internal forces of the contact forces F are -G^T F.
Eigen::Matrix<double, 3, 6> contact_operator(const Cluster& c);

// sigma = (1/A) M^T F (4.6), Pa.
Voigt3 cluster_stress(const Cluster& c, const Eigen::Vector3d& F);
// The contact forces that carry the stress sigma: F = A M^-T sigma (inverse of (4.6)).
Eigen::Vector3d contact_forces(const Cluster& c, const Voigt3& sigma);

// The constant-strain triangle of the finite element method, independently of the cluster
// algebra: B (3 x 6) from the linear shape functions, eps = B u; and K^e = A B^T C B.
Eigen::Matrix<double, 3, 6> strain_operator(const std::array<Point2, 3>& p);
Eigen::Matrix<double, 6, 6> fem_triangle_stiffness(const std::array<Point2, 3>& p,
                                                    const Eigen::Matrix3d& C);

}  // namespace fourd::geomech
