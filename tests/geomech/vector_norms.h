#pragma once
// Max-norms of displacement vectors for the modified-DEM tests.
#include <algorithm>
#include <cmath>
#include <vector>

namespace fourd::geomech::test {

inline double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

inline double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

}  // namespace fourd::geomech::test
