#include "seismic/convolution.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/error.h"
#include "seismic/reflectivity.h"
#include "seismic/wavelet.h"

namespace fourd::seismic {

ReflectivityModel parse_reflectivity_model(const std::string& name, const std::string& who) {
  if (name == "zoeppritz") return ReflectivityModel::zoeppritz;
  if (name == "aki_richards") return ReflectivityModel::aki_richards;
  if (name == "shuey") return ReflectivityModel::shuey;
  throw InputError(fmt::format("{} = \"{}\": the reflectivity must be zoeppritz, aki_richards or shuey", who, name));
}

Section convolutional_section(const Grid2D& grid, const std::vector<double>& vp, const std::vector<double>& vs,
                              const std::vector<double>& rho, const ConvolutionSurvey& s, double theta) {
  if (grid.vertical != VerticalAxis::depth) throw InputError("convolutional_section: the model grid must be a depth grid");
  if (vp.size() != grid.size() || vs.size() != grid.size() || rho.size() != grid.size())
    throw InputError(fmt::format("convolutional_section: vp, vs, rho have {}, {}, {} values; the {} x {} grid needs {}",
                                 vp.size(), vs.size(), rho.size(), grid.nx, grid.nz, grid.size()));
  if (!(s.f_peak > 0) || !(s.sample_interval > 0) || !(s.record_length > 0) || !(s.trace_spacing > 0))
    throw InputError(fmt::format("convolutional_section: f_peak = {:g} Hz, sample_interval = {:g} s, record_length = {:g} s "
                                 "and trace_spacing = {:g} m must all be > 0", s.f_peak, s.sample_interval, s.record_length,
                                 s.trace_spacing));
  if (!(theta >= 0 && theta < 1.5707963267948966))
    throw InputError(fmt::format("convolutional_section: angle {:g} rad must be in [0, pi/2)", theta));
  const double ratio = s.trace_spacing / grid.dx;
  const int step = static_cast<int>(std::lround(ratio));
  if (step < 1 || std::abs(ratio - step) > 1e-6)
    throw InputError(fmt::format("convolutional_section: trace_spacing = {:g} m must be a whole multiple of the grid's dx = "
                                 "{:g} m", s.trace_spacing, grid.dx));
  for (std::size_t c = 0; c < vp.size(); ++c)
    if (!(std::isfinite(vp[c]) && vp[c] > 0 && std::isfinite(rho[c]) && rho[c] > 0 && std::isfinite(vs[c]) && vs[c] >= 0))
      throw InputError(fmt::format("convolutional_section: vp = {} m/s, vs = {} m/s, rho = {} kg/m^3 at x = {} m, z = {} m: "
                                   "vp and rho must be finite and > 0, vs finite and >= 0", vp[c], vs[c], rho[c],
                                   grid.x(static_cast<int>(c % grid.nx)), grid.z(static_cast<int>(c / grid.nx))));
  Grid2D tg;
  tg.vertical = VerticalAxis::time;
  tg.nx = (grid.nx - 1) / step + 1;
  tg.nz = static_cast<int>(std::lround(s.record_length / s.sample_interval)) + 1;
  tg.x0 = grid.x0;
  tg.dx = s.trace_spacing;
  tg.z0 = 0;
  tg.dz = s.sample_interval;
  Section out(tg, "1", 0.0f);
  const double reach = 1.5 / s.f_peak;  // the Ricker is 1e-8 of its peak there (wavelet.h)
  // An exception must not leave an OpenMP region: the first one is kept and rethrown after it.
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 4)
  for (int j = 0; j < tg.nx; ++j) {
    try {
    const int i = j * step;
    std::vector<double> trace(tg.nz, 0.0);
    double t = 0;  // after the increment below: the two-way time at the boundary k | k+1
    for (int k = 0; k + 1 < grid.nz; ++k) {
      const std::size_t a = grid.index(k, i), b = grid.index(k + 1, i);
      t += 2.0 * grid.dz / vp[a];
      if (vp[a] == vp[b] && vs[a] == vs[b] && rho[a] == rho[b]) continue;
      if (grid.z0 + (k + 0.5) * grid.dz <= s.mute_depth) continue;
      double r = 0;
      if (theta == 0.0 && (vs[a] == 0 || vs[b] == 0)) {
        r = (rho[b] * vp[b] - rho[a] * vp[a]) / (rho[b] * vp[b] + rho[a] * vp[a]);
      } else if (vs[a] == 0) {
        r = liquid_solid_pp({vp[a], 0.0, rho[a]}, {vp[b], vs[b], rho[b]}, theta).real();
      } else {
        if (vs[b] == 0)
          throw InputError(fmt::format("convolutional_section: a solid over a liquid (vs = 0) at x = {} m, z = {} m: angle "
                                       "stacks (theta > 0) need the solid-liquid coefficient, which is not implemented",
                                       grid.x(i), grid.z(k + 1)));
        const Layer up{vp[a], vs[a], rho[a]}, down{vp[b], vs[b], rho[b]};
        // The linearisations assume weak contrasts between two solids: next to a nearly liquid
        // cell (a seabed cell mixed with the sea) the exact coefficient is taken.
        const bool near_liquid = vs[a] < 0.05 * vp[a] || vs[b] < 0.05 * vp[b];
        switch (near_liquid ? ReflectivityModel::zoeppritz : s.reflectivity) {
          case ReflectivityModel::zoeppritz: r = zoeppritz_pp(up, down, theta).real(); break;
          case ReflectivityModel::aki_richards: r = aki_richards_pp(up, down, theta); break;
          case ReflectivityModel::shuey: r = shuey2(up, down, theta).Rpp; break;
        }
      }
      if (r == 0.0) continue;
      const int lo = std::max(0, static_cast<int>(std::ceil((t - reach) / tg.dz)));
      const int hi = std::min(tg.nz - 1, static_cast<int>(std::floor((t + reach) / tg.dz)));
      for (int q = lo; q <= hi; ++q) trace[q] += r * ricker(q * tg.dz - t, s.f_peak);
    }
    for (int q = 0; q < tg.nz; ++q) out(q, j) = static_cast<float>(trace[q]);
    } catch (...) {
#pragma omp critical(fourd_convolution_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return out;
}

}  // namespace fourd::seismic
