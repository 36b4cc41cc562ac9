#pragma once
// Single-phase fluid flow on the modified DEM's cluster mesh (thesis §4.7, Fig 4.17): a pipe
// network whose domains are the clusters (triangles) and whose pipes cross their shared edges.
//
// Geometry: each cluster's fluid domain sits at its circumcentre c, where the perpendiculars
// from its edges' midpoints meet (§4.7.2); sub-pipe i runs from c to the midpoint m_i of edge i,
// m_i - c = l_i n_i with n_i the edge's outward normal and l_i signed (negative where c lies
// beyond the edge: the longest edge of an obtuse triangle, Fig 4.18).
// Pipe permeabilities (4.30): per cluster, the three k_i (m^3: permeability times the pipe's
// width, per metre out of the plane) that reproduce the cluster's permeability tensor,
//   K = 1 / (2 A) sum_i L_i k_i n_i n_i^T, L_i = 2 l_i
// (the pipe's length as seen from the cluster, to the mirror image of its domain; the thesis's
// third row, kxy, is the coefficient of P_xz, 2 kxz). For an isotropic K the solution is
// k_i = k e_i exactly (sum_i e_i l_i n_i n_i^T = A I for every triangle): the network is the
// two-point finite-volume scheme on the Voronoi dual, consistent on a Delaunay mesh. Where
// l_i = 0 (c on the edge) k_i = e_i n_i^T K n_i. Clamped to 0 and counted
// (negative_permeabilities()): a negative k_i (an anisotropic K), a pipe whose sub-pipes'
// lengths do not add to a positive distance (a non-Delaunay pair), a boundary pipe whose c lies
// on or beyond its edge (given the length max(|l|, edge / 20)).
// Flow: the pipe across a shared edge is the two clusters' sub-pipes in series, conductance
// G = 1 / (mu_a l_a / k_a + mu_b l_b / k_b) (m^2 / (Pa s) per metre), Darcy (4.24)
// q = G (P_a - P_b); the cluster's volume balance (4.26)-(4.27) and the pressure update (4.31):
//   A Phi c_f dP/dt = -sum_pipes q (+ sources).
// Two clusters whose circumcentres coincide (a cyclic quadrilateral cut by a diagonal: two right
// triangles on their hypotenuse) are one domain.
// Boundary edges: no flow, or a fixed pressure at the midpoint through the cluster's own
// sub-pipe (G = k_a / (mu_a l_a)).
// Time stepping: explicit (forward Euler) below the network's stability limit, computed from
// the Gershgorin bound of C^-1 L (C = A Phi c_f per cluster, L the conductance Laplacian):
// dt_max = min_a C_a / sum_b G_ab, within a factor 2 of the true limit 2 / lambda_max; or
// implicit (backward Euler: (C / dt + L) P_new = C / dt P_old + boundary terms, a sparse
// Cholesky factorisation, unconditionally stable).
// Units SI: permeabilities m^2, viscosity Pa s, compressibility 1/Pa, pressures Pa, times s.
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "geomech/mesh.h"

namespace fourd::geomech {

struct FlowProperties {
  double kxx = 0, kzz = 0, kxz = 0;  // permeability tensor, m^2 (positive semi-definite)
  double porosity = 0;               // (0, 1]
  double viscosity = 0;              // Pa s, > 0
  double compressibility = 0;        // total (fluid and pore) compressibility c_f, 1/Pa, > 0
};

// A boundary edge's fixed pressure (Pa) by its midpoint, or nullopt: no flow through it.
using FlowBoundary = std::function<std::optional<double>(double x, double z)>;

class PipeNetwork {
 public:
  // properties per triangle (as many as mesh.triangles). Throws InputError naming the triangle
  // for a property out of range or a triangle that is clockwise or degenerate.
  PipeNetwork(const TriMesh& mesh, const std::vector<FlowProperties>& properties, const FlowBoundary& boundary);

  // Domains: one per cluster, but clusters sharing their circumcentre are one domain (on a
  // structured mesh of squares cut by diagonals the network is then the five-point
  // finite-volume scheme on the squares).
  std::size_t n_domains() const { return capacity_.size(); }
  int domain_of(std::size_t triangle) const { return domain_[triangle]; }
  long negative_permeabilities() const { return negative_; }  // sub-pipes clamped to 0 by (4.30)
  // The explicit scheme's largest stable step (s), from the Gershgorin bound above.
  double stable_timestep() const { return stable_dt_; }
  // Advances the pressures p (Pa, per domain) by dt: explicit needs dt <= stable_timestep()
  // (InputError otherwise); implicit any dt > 0 (the factorisation is kept for the same dt).
  // source (optional, per domain): volume rates into the domains, m^2/s (per metre out of the
  // plane; positive injects), held over the step: A Phi c_f dP/dt = -sum q + source.
  void step_explicit(std::vector<double>& p, double dt, const std::vector<double>* source = nullptr) const;
  void step_implicit(std::vector<double>& p, double dt, const std::vector<double>* source = nullptr);
  // The domain of the triangle holding (x, z) (a well perpendicular to the section), or -1
  // outside the mesh.
  int domain_at(double x, double z) const;
  // Volume rate out of each domain at pressures p, m^2/s (sum over its pipes of q), for checks.
  std::vector<double> outflow(const std::vector<double>& p) const;
  const std::vector<double>& capacity() const { return capacity_; }  // A Phi c_f, m^2/Pa
  const std::vector<Point2>& centres() const { return centre_; }      // each domain's circumcentre, m

  struct Pipe {
    int a, b;        // domains; b = -1: a boundary pipe to the fixed pressure `fixed`
    double g;        // conductance, m^2/(Pa s)
    double fixed;    // Pa (b = -1)
  };
  const std::vector<Pipe>& pipes() const { return pipes_; }

 private:
  std::vector<double> capacity_;
  std::vector<int> domain_;
  std::vector<Point2> centre_;
  std::vector<Point2> nodes_;                  // the mesh's, for domain_at
  std::vector<std::array<int, 3>> triangles_;
  std::vector<Pipe> pipes_;
  long negative_ = 0;
  double stable_dt_ = 0;
  struct Factor;
  std::shared_ptr<Factor> factor_;
  double factor_dt_ = 0;
};

}  // namespace fourd::geomech
