#include "geomech/section_column.h"

#include <algorithm>

namespace fourd::geomech {

double horizon_depth_at(const std::vector<Point2>& horizon, double x) {
  if (horizon.size() == 1 || x <= horizon.front()[0]) return horizon.front()[1];
  for (std::size_t i = 1; i < horizon.size(); ++i)
    if (x <= horizon[i][0]) {
      const double t = (x - horizon[i - 1][0]) / (horizon[i][0] - horizon[i - 1][0]);
      return horizon[i - 1][1] + t * (horizon[i][1] - horizon[i - 1][1]);
    }
  return horizon.back()[1];
}

PointClass classify(const SectionGeometry& g, double x, double z) {
  // Horizons do not cross, so the layer is the number of horizons above the point.
  std::size_t layer = 0;
  for (const auto& h : g.horizons)
    if (horizon_depth_at(h, x) < z) ++layer;
  PointClass c;
  c.material = g.layer_material.at(std::min(layer, g.layer_material.size() - 1));
  for (std::size_t u = 0; u < g.units.size(); ++u)
    if (g.units[u].contains(x, z)) c.material = g.unit_material[u];
  for (std::size_t r = 0; r < g.reservoirs.size(); ++r)
    if (g.reservoirs[r].contains(x, z)) {
      c.material = g.reservoir_material[r];
      c.compartment = static_cast<int>(r);
    }
  return c;
}

namespace {

void outline_crossings(const Polygon& p, double x, std::vector<double>& out) {
  const auto& v = p.vertices;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const double xi = v[i][0], zi = v[i][1], xj = v[j][0], zj = v[j][1];
    if (!((xi <= x && x <= xj) || (xj <= x && x <= xi))) continue;
    if (xi == xj) {
      out.push_back(zi);
      out.push_back(zj);
    } else {
      out.push_back(zi + (x - xi) * (zj - zi) / (xj - xi));
    }
  }
}

}  // namespace

bool vertical_extent(const Polygon& p, double x, double& top, double& bottom) {
  std::vector<double> z;
  outline_crossings(p, x, z);
  if (z.empty()) return false;
  top = *std::min_element(z.begin(), z.end());
  bottom = *std::max_element(z.begin(), z.end());
  return bottom > top;
}

double overburden_stress(const SectionGeometry& g, const std::vector<double>& rho_of_material,
                         double gravity, double x, double z) {
  if (!(z > 0)) return 0.0;
  std::vector<double> cuts{0.0, z};
  for (const auto& h : g.horizons) cuts.push_back(horizon_depth_at(h, x));
  for (const auto& u : g.units) outline_crossings(u, x, cuts);
  for (const auto& r : g.reservoirs) outline_crossings(r, x, cuts);
  std::vector<double> inside;
  for (double c : cuts)
    if (c >= 0.0 && c <= z) inside.push_back(c);
  std::sort(inside.begin(), inside.end());
  inside.erase(std::unique(inside.begin(), inside.end()), inside.end());
  double s = 0;
  for (std::size_t i = 1; i < inside.size(); ++i) {
    const double dz = inside[i] - inside[i - 1];
    if (dz <= 0) continue;
    s += rho_of_material.at(classify(g, x, 0.5 * (inside[i] + inside[i - 1])).material) * dz;
  }
  return gravity * s;
}

}  // namespace fourd::geomech
