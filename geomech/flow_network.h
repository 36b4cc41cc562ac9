#pragma once
// Single-phase fluid flow on the modified DEM's cluster mesh (thesis §4.7, Fig 4.17): a pipe
// network whose domains are the clusters (triangles) and whose pipes cross their shared edges.
//
// Geometry: each cluster's fluid domain sits at its circumcentre c, where the perpendiculars
// from its edges' midpoints meet (§4.7.2); sub-pipe i runs from c to the midpoint m_i of edge i,
// length l_i = |m_i - c|, direction I_i = (m_i - c) / l_i. (For an obtuse triangle c lies
// outside it, beyond the longest edge, whose sub-pipe then points inward: Fig 4.18.)
// Pipe permeabilities (4.30): per cluster, the three k_i (m^3: permeability times the pipe's
// width, per metre out of the plane) that reproduce the cluster's permeability tensor,
//   [kxx, kzz, kxz]^T = 1 / (2 A) M [k_1, k_2, k_3]^T,
//   M = [[I_11^2 L_1, I_21^2 L_2, I_31^2 L_3], [I_12^2 L_1, ...], [2 I_11 I_12 L_1, ...]],
// with L_i = 2 l_i, the pipe's length as seen from the cluster (to the mirror image of its
// domain across the edge): on a mesh of equilateral triangles the network is then exactly the
// finite-volume scheme on the Voronoi dual, k_i = 2 A k / (3 l_i) . A negative k_i (poor
// triangles, §4.7.2) is set to 0 and counted, as the thesis suggests; a singular M (a right
// angle puts c on the hypotenuse: l = 0) is solved in the least-squares sense.
// Flow: the pipe across a shared edge is the two clusters' sub-pipes in series, conductance
// G = 1 / (mu (l_a / k_a + l_b / k_b)) (m^2 / (Pa s) per metre), Darcy (4.24) q = G (P_a - P_b);
// the cluster's volume balance (4.26)-(4.27) and the pressure update (4.31):
//   A Phi c_f dP/dt = -sum_pipes q.
// Boundary edges: no flow, or a fixed pressure reached through the cluster's own sub-pipe
// (G = k_a / (mu l_a)).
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
  // for a property out of range.
  PipeNetwork(const TriMesh& mesh, const std::vector<FlowProperties>& properties, const FlowBoundary& boundary);

  // Domains: one per cluster, but two right triangles that share their hypotenuse share their
  // circumcentre (a zero-length pipe) and are one domain (on a structured mesh of squares cut
  // by diagonals the network is then the five-point finite-volume scheme on the squares).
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
