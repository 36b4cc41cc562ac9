#include "seismic/cpml.h"

#include <algorithm>
#include <cmath>

namespace fourd::seismic {

CpmlStrips cpml_strips(int n_first, int n_last, int n, int n_before, int n_model, int n_pml, double dx, double v_max,
                       double reflection, double f_dominant, double dt, double alpha_floor) {
  constexpr double pi = 3.14159265358979323846;
  const double d0 = -3.0 * v_max * std::log(reflection) / (2.0 * n_pml * dx);
  const double alpha_max = pi * f_dominant;
  auto coefficients = [&](double pos, float& a, float& b) {
    const double lo = n_before - 0.5, hi = n_before + n_model - 0.5;
    const double s = std::min(1.0, (pos < lo ? lo - pos : (pos > hi ? pos - hi : 0.0)) / n_pml);
    a = 0.0f, b = 1.0f;
    if (s <= 0) return;
    const double d = d0 * s * s, alpha = alpha_max * (1.0 - s + alpha_floor * s);
    const double bb = std::exp(-(d + alpha) * dt);
    b = static_cast<float>(bb);
    a = static_cast<float>(d + alpha > 0 ? d * (bb - 1.0) / (d + alpha) : 0.0);
  };
  CpmlStrips st;
  const int n_strip = n_first + n_last;
  for (auto* v : {&st.a_int, &st.b_int, &st.a_half, &st.b_half}) v->resize(n_strip);
  for (int j = 0; j < n_strip; ++j) {
    const int i = j < n_first ? j : n - n_last + (j - n_first);
    coefficients(i, st.a_int[j], st.b_int[j]);
    coefficients(i + 0.5, st.a_half[j], st.b_half[j]);
  }
  return st;
}

}  // namespace fourd::seismic
