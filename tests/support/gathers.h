#pragma once
// Shot gathers read back from seismic.h5 (/step_<k>/shots/<component>, traces x samples) and
// the lag between two traces' events by windowed cross-correlation, for the tests.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "core/h5io.h"

namespace fourd::test {

struct Gather {
  std::vector<double> data;  // traces x samples
  std::size_t traces = 0, samples = 0;
  double dt = 0;
  const double* trace(std::size_t j) const { return data.data() + j * samples; }
};

inline Gather read_gather(const std::string& file, const std::string& ds) {
  Gather g;
  g.data = read_array(file, ds, &g.traces, &g.samples);
  g.dt = read_dataset_number(file, ds, "dt");
  return g;
}

// Lag (s) of b against a that maximises their cross-correlation over samples [n0, n1) of a,
// searched over [lag_lo, lag_hi] samples, refined by a parabola through the peak.
inline double xcorr_lag(const double* a, const double* b, std::size_t n, int n0, int n1, int lag_lo, int lag_hi, double dt) {
  n0 = std::max(n0, 0), n1 = std::min(n1, static_cast<int>(n));
  auto cc = [&](int lag) {
    double s = 0;
    for (int i = n0; i < n1; ++i)
      if (i + lag >= 0 && i + lag < static_cast<int>(n)) s += a[i] * b[i + lag];
    return s;
  };
  int best = lag_lo;
  for (int l = lag_lo; l <= lag_hi; ++l)
    if (cc(l) > cc(best)) best = l;
  const double cm = cc(best - 1), c0 = cc(best), cp = cc(best + 1);
  const double den = cm - 2 * c0 + cp;
  return (best + (den != 0 ? 0.5 * (cm - cp) / den : 0.0)) * dt;
}

}  // namespace fourd::test
