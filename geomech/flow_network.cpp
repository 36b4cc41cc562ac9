// Fluid flow on the cluster mesh: see flow_network.h.
#include "geomech/flow_network.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <utility>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <fmt/format.h>

#include "core/error.h"

namespace fourd::geomech {

struct PipeNetwork::Factor {
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt;
};

namespace {

// The circumcentre's offset from a (computed from the edge vectors: no cancellation at large
// coordinates).
Point2 circumcentre_offset(const Point2& a, const Point2& b, const Point2& c) {
  const double bx = b[0] - a[0], bz = b[1] - a[1], cx = c[0] - a[0], cz = c[1] - a[1];
  const double d = 2 * (bx * cz - bz * cx);
  const double b2 = bx * bx + bz * bz, c2 = cx * cx + cz * cz;
  return {(cz * b2 - bz * c2) / d, (bx * c2 - cx * b2) / d};
}

}  // namespace

PipeNetwork::PipeNetwork(const TriMesh& mesh, const std::vector<FlowProperties>& prop, const FlowBoundary& boundary) {
  const std::size_t nt = mesh.triangles.size();
  nodes_ = mesh.nodes;
  triangles_ = mesh.triangles;
  if (prop.size() != nt)
    throw InputError(fmt::format("pipe network: {} flow properties for {} triangles", prop.size(), nt));
  for (std::size_t t = 0; t < nt; ++t) {
    const FlowProperties& f = prop[t];
    const bool psd = f.kxx >= 0 && f.kzz >= 0 && f.kxx * f.kzz - f.kxz * f.kxz >= -1e-12 * (f.kxx * f.kzz + 1e-300);
    if (!psd || !std::isfinite(f.kxx + f.kzz + f.kxz))
      throw InputError(fmt::format("pipe network: triangle {}: permeability kxx = {:g}, kzz = {:g}, kxz = {:g} m^2: must be a "
                                   "finite positive semi-definite tensor",
                                   t, f.kxx, f.kzz, f.kxz));
    if (!(f.porosity > 0 && f.porosity <= 1) || !(f.viscosity > 0) || !(f.compressibility > 0))
      throw InputError(fmt::format("pipe network: triangle {}: porosity {:g} (allowed (0, 1]), viscosity {:g} Pa s (> 0), "
                                   "compressibility {:g} 1/Pa (> 0)",
                                   t, f.porosity, f.viscosity, f.compressibility));
  }
  // per triangle: sub-pipe lengths l_i and permeabilities k_i (edge i from vertex i to i + 1)
  std::vector<std::array<double, 3>> len(nt), perm(nt);
  std::vector<Point2> centre(nt);
  capacity_.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const Point2 p[3] = {mesh.nodes[static_cast<std::size_t>(tri[0])], mesh.nodes[static_cast<std::size_t>(tri[1])],
                         mesh.nodes[static_cast<std::size_t>(tri[2])]};
    const double A = mesh.area(t);
    if (!(A > 0) || !std::isfinite(A))
      throw InputError(fmt::format("pipe network: triangle {} ({:g}, {:g})-({:g}, {:g})-({:g}, {:g}) m has area {:g} m^2: the "
                                   "mesh's triangles must be counter-clockwise in (x, z) and not degenerate",
                                   t, p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1], A));
    capacity_[t] = A * prop[t].porosity * prop[t].compressibility;
    const Point2 off = circumcentre_offset(p[0], p[1], p[2]);
    centre[t] = {p[0][0] + off[0], p[0][1] + off[1]};
    Eigen::Matrix3d M;
    double knn[3];  // e_i n_i^T K n_i: the sub-pipe's permeability for an isotropic K, (4.30)'s
                    // solution then; used where l_i = 0 leaves (4.30)'s k_i undetermined
    for (int i = 0; i < 3; ++i) {
      const Point2 &u = p[i], &v = p[(i + 1) % 3];
      // c lies on the edge's perpendicular bisector: m_i - c = l_i n_i, n_i the outward normal,
      // l_i signed (negative where c lies beyond the edge: the longest edge of an obtuse triangle)
      const double edge = std::hypot(v[0] - u[0], v[1] - u[1]);
      const double dx = (v[1] - u[1]) / edge, dz = -(v[0] - u[0]) / edge;
      // m_i - c from the offsets: (u - p0) + (v - u) / 2 - off
      const double mx = (u[0] - p[0][0]) + 0.5 * (v[0] - u[0]) - off[0], mz = (u[1] - p[0][1]) + 0.5 * (v[1] - u[1]) - off[1];
      double l = mx * dx + mz * dz;
      if (std::fabs(l) < 1e-12 * edge) l = 0;  // c on the edge: a right angle opposite
      len[t][static_cast<std::size_t>(i)] = l;
      knn[i] = edge * (dx * dx * prop[t].kxx + 2 * dx * dz * prop[t].kxz + dz * dz * prop[t].kzz);
      // K = 1 / (2 A) sum_i L_i k_i I_i (x) I_i with L_i = 2 l_i ((4.30); its third row's kxy
      // is the coefficient of P_xz, twice the tensor's kxz)
      M(0, i) = dx * dx * 2 * l;
      M(1, i) = dz * dz * 2 * l;
      M(2, i) = dx * dz * 2 * l;
    }
    const Eigen::Vector3d rhs(2 * A * prop[t].kxx, 2 * A * prop[t].kzz, 2 * A * prop[t].kxz);
    const Eigen::Vector3d k = M.completeOrthogonalDecomposition().solve(rhs);
    for (int i = 0; i < 3; ++i) {
      double ki = len[t][static_cast<std::size_t>(i)] == 0 ? knn[i] : k(i);
      if (ki < 0) {
        ++negative_;
        ki = 0;
      }
      perm[t][static_cast<std::size_t>(i)] = ki;
    }
  }
  // pipes: shared edges (two sub-pipes in series) and fixed-pressure boundary edges
  std::map<std::pair<int, int>, std::pair<std::size_t, int>> open;
  std::vector<int> parent(nt);
  for (std::size_t t = 0; t < nt; ++t) parent[t] = static_cast<int>(t);
  auto find = [&](int a) {
    while (parent[static_cast<std::size_t>(a)] != a) a = parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
    return a;
  };
  auto unite = [&](int a, int b) { parent[static_cast<std::size_t>(find(a))] = find(b); };
  auto sub_resistance = [&](std::size_t t, int i) {
    const double k = perm[t][static_cast<std::size_t>(i)];
    return k > 0 ? prop[t].viscosity * len[t][static_cast<std::size_t>(i)] / k : std::numeric_limits<double>::infinity();
  };
  for (std::size_t t = 0; t < nt; ++t)
    for (int i = 0; i < 3; ++i) {
      const int u = mesh.triangles[t][static_cast<std::size_t>(i)], v = mesh.triangles[t][static_cast<std::size_t>((i + 1) % 3)];
      const std::pair<int, int> key{std::min(u, v), std::max(u, v)};
      const auto it = open.find(key);
      if (it == open.end()) {
        open.emplace(key, std::make_pair(t, i));
        continue;
      }
      const auto [s, j] = it->second;
      open.erase(it);
      const double la = len[s][static_cast<std::size_t>(j)], lb = len[t][static_cast<std::size_t>(i)];
      const Point2 &eu = mesh.nodes[static_cast<std::size_t>(u)], &ev = mesh.nodes[static_cast<std::size_t>(v)];
      if (std::fabs(la + lb) <= 1e-9 * std::hypot(ev[0] - eu[0], ev[1] - eu[1])) {
        // two triangles of one circle (a cyclic quadrilateral cut by a diagonal; two right
        // triangles on their shared hypotenuse) share their circumcentre: one domain
        unite(static_cast<int>(s), static_cast<int>(t));
        continue;
      }
      // the two sub-pipes in series, their signed lengths adding to the distance between the
      // circumcentres: not positive where the pair is not Delaunay (c_b before c_a across the
      // edge), a pipe of negative permeability: clamped to none and counted
      const double r = sub_resistance(t, i) + sub_resistance(s, j);
      if (!(r > 0)) ++negative_;
      pipes_.push_back({static_cast<int>(s), static_cast<int>(t), r > 0 && std::isfinite(r) ? 1 / r : 0.0, 0});
    }
  for (const auto& [key, where] : open) {
    const auto [t, i] = where;
    const Point2 &u = mesh.nodes[static_cast<std::size_t>(key.first)], &v = mesh.nodes[static_cast<std::size_t>(key.second)];
    const std::optional<double> fixed = boundary ? boundary(0.5 * (u[0] + v[0]), 0.5 * (u[1] + v[1])) : std::nullopt;
    if (!fixed) continue;
    // the fixed pressure at the edge's midpoint, l_a from the domain; a circumcentre on or
    // beyond the boundary edge (an obtuse or right angle opposite it) is counted and its
    // pipe given the length |l_a|, at least a twentieth of the edge
    const double edge = std::hypot(v[0] - u[0], v[1] - u[1]);
    const double l = len[t][static_cast<std::size_t>(i)], k = perm[t][static_cast<std::size_t>(i)];
    if (l <= 0) ++negative_;
    const double r = k > 0 ? prop[t].viscosity * std::max(std::fabs(l), 0.05 * edge) / k : std::numeric_limits<double>::infinity();
    pipes_.push_back({static_cast<int>(t), -1, std::isfinite(r) ? 1 / r : 0.0, *fixed});
  }
  // domains: the clusters, those sharing a circumcentre merged
  domain_.resize(nt);
  std::vector<int> index(nt, -1);
  std::vector<double> cap;
  for (std::size_t t = 0; t < nt; ++t) {
    const int root = find(static_cast<int>(t));
    if (index[static_cast<std::size_t>(root)] < 0) {
      index[static_cast<std::size_t>(root)] = static_cast<int>(cap.size());
      cap.push_back(0);
      centre_.push_back(centre[t]);
    }
    domain_[t] = index[static_cast<std::size_t>(root)];
    cap[static_cast<std::size_t>(domain_[t])] += capacity_[t];
  }
  capacity_ = std::move(cap);
  std::vector<Pipe> merged;
  for (Pipe q : pipes_) {
    q.a = domain_[static_cast<std::size_t>(q.a)];
    if (q.b >= 0) q.b = domain_[static_cast<std::size_t>(q.b)];
    if (q.a != q.b && q.g > 0) merged.push_back(q);
  }
  pipes_ = std::move(merged);
  const std::size_t nd = capacity_.size();
  std::vector<double> row(nd, 0.0);
  for (const Pipe& q : pipes_) {
    row[static_cast<std::size_t>(q.a)] += q.g;
    if (q.b >= 0) row[static_cast<std::size_t>(q.b)] += q.g;
  }
  stable_dt_ = std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d < nd; ++d)
    if (row[d] > 0) stable_dt_ = std::min(stable_dt_, capacity_[d] / row[d]);
}

std::vector<double> PipeNetwork::outflow(const std::vector<double>& p) const {
  std::vector<double> out(capacity_.size(), 0.0);
  for (const Pipe& q : pipes_) {
    const double pb = q.b >= 0 ? p[static_cast<std::size_t>(q.b)] : q.fixed;
    const double flow = q.g * (p[static_cast<std::size_t>(q.a)] - pb);
    out[static_cast<std::size_t>(q.a)] += flow;
    if (q.b >= 0) out[static_cast<std::size_t>(q.b)] -= flow;
  }
  return out;
}

int PipeNetwork::domain_at(double x, double z) const {
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const auto& tri = triangles_[t];
    const Point2 &a = nodes_[static_cast<std::size_t>(tri[0])], &b = nodes_[static_cast<std::size_t>(tri[1])],
                 &c = nodes_[static_cast<std::size_t>(tri[2])];
    auto side = [&](const Point2& u, const Point2& v) { return (v[0] - u[0]) * (z - u[1]) - (v[1] - u[1]) * (x - u[0]); };
    if (side(a, b) >= 0 && side(b, c) >= 0 && side(c, a) >= 0) return domain_[t];
  }
  return -1;
}

void PipeNetwork::step_explicit(std::vector<double>& p, double dt, const std::vector<double>* source) const {
  if (p.size() != capacity_.size()) throw InputError("pipe network: pressures per domain expected");
  if (!(dt > 0) || dt > stable_dt_ * (1 + 1e-12))
    throw InputError(fmt::format("pipe network: explicit step dt = {:g} s: must be in (0, {:g}] s, the network's stability limit; "
                                 "take smaller steps or the implicit scheme",
                                 dt, stable_dt_));
  if (source && source->size() != p.size()) throw InputError("pipe network: sources per domain expected");
  const std::vector<double> q = outflow(p);
  for (std::size_t t = 0; t < p.size(); ++t) p[t] += dt * ((source ? (*source)[t] : 0.0) - q[t]) / capacity_[t];  // (4.31)
}

void PipeNetwork::step_implicit(std::vector<double>& p, double dt, const std::vector<double>* source) {
  if (p.size() != capacity_.size()) throw InputError("pipe network: pressures per domain expected");
  if (source && source->size() != p.size()) throw InputError("pipe network: sources per domain expected");
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError(fmt::format("pipe network: implicit step dt = {:g} s: must be > 0", dt));
  const std::size_t n = capacity_.size();
  if (!factor_ || factor_dt_ != dt) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(n + 4 * pipes_.size());
    for (std::size_t t = 0; t < n; ++t) trip.emplace_back(static_cast<int>(t), static_cast<int>(t), capacity_[t] / dt);
    for (const Pipe& q : pipes_) {
      trip.emplace_back(q.a, q.a, q.g);
      if (q.b >= 0) {
        trip.emplace_back(q.b, q.b, q.g);
        trip.emplace_back(q.a, q.b, -q.g);
        trip.emplace_back(q.b, q.a, -q.g);
      }
    }
    Eigen::SparseMatrix<double> K(static_cast<int>(n), static_cast<int>(n));
    K.setFromTriplets(trip.begin(), trip.end());
    factor_ = std::make_shared<Factor>();
    factor_->llt.compute(K);
    if (factor_->llt.info() != Eigen::Success) {
      factor_.reset();
      throw NumericalError("pipe network: the implicit system's Cholesky factorisation failed (not positive definite)");
    }
    factor_dt_ = dt;
  }
  Eigen::VectorXd rhs(static_cast<int>(n));
  for (std::size_t t = 0; t < n; ++t) rhs(static_cast<int>(t)) = capacity_[t] / dt * p[t] + (source ? (*source)[t] : 0.0);
  for (const Pipe& q : pipes_)
    if (q.b < 0) rhs(q.a) += q.g * q.fixed;
  const Eigen::VectorXd x = factor_->llt.solve(rhs);
  for (std::size_t t = 0; t < n; ++t) p[t] = x(static_cast<int>(t));
}

}  // namespace fourd::geomech
