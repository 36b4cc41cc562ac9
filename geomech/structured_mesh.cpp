#include "geomech/structured_mesh.h"

#include <fmt/format.h>

#include "core/error.h"

namespace fourd::geomech {

TriMesh structured_mesh(double x0, double z0, double width, double depth, int nx, int nz) {
  if (!(width > 0) || !(depth > 0) || nx < 1 || nz < 1)
    throw InputError(fmt::format("structured mesh: width {:g} m, depth {:g} m, nx {}, nz {}: sizes must be > 0 "
                                 "and counts >= 1", width, depth, nx, nz));
  TriMesh m;
  const double dx = width / nx, dz = depth / nz;
  for (int k = 0; k <= nz; ++k)
    for (int i = 0; i <= nx; ++i) m.nodes.push_back({x0 + i * dx, z0 + k * dz});
  auto id = [nx](int i, int k) { return k * (nx + 1) + i; };
  for (int k = 0; k < nz; ++k) {
    for (int i = 0; i < nx; ++i) {
      const int a = id(i, k), b = id(i + 1, k), c = id(i + 1, k + 1), d = id(i, k + 1);
      // Counter-clockwise in (x, z): (x right, z down) a -> b -> c is positive.
      if ((i + k) % 2 == 0) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      }
    }
  }
  m.material.assign(m.triangles.size(), 0);
  m.compartment.assign(m.triangles.size(), -1);
  return m;
}

}  // namespace fourd::geomech
