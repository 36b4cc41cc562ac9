#pragma once
// Convolutional modelling, the fast path (issue 8): sections from the reflectivity of the
// velocity models along vertical rays, convolved with the wavelet, in each model's own
// depth-to-time, so that base and monitor differ by the models' own time shifts.
//
// Per trace (the model column under it) and per cell boundary k | k+1 (depth z_k), the
// two-way time t_k = 2 sum dz / vp down to z_k (piecewise constant vp, as
// vertical_traveltime.h) and the PP reflection coefficient R_k(theta) of the two cells
// (seismic/reflectivity.h: exact Zoeppritz by default, Aki-Richards or Shuey two-term), theta
// the incidence angle in the upper cell (an angle stack: NMO-corrected and stacked gathers
// seen as the same angle at every interface; theta = 0 is the zero-offset section). Then
//   trace(t) = sum_k R_k w(t - t_k),  w the zero-phase Ricker of peak 1 (wavelet.h),
// evaluated at the output samples directly (no time-grid rounding of t_k: a reflector moved
// by a millimetre moves its event by 2 mm / v). This is what the exploding reflector gives a
// flat reflector (amplitude r, shape w, at 2 z / v), without diffractions, transmission
// losses, internal multiples or the FD's dispersion. Below a liquid cell (vs = 0: the sea over
// the seabed) the coefficient is the exact liquid-solid one whatever the reflectivity model
// (reflectivity.h liquid_solid_pp; the linearisations assume weak contrasts and two solids, so
// they also give way to exact Zoeppritz where either cell has vs < 0.05 vp);
// at normal incidence any fluid interface is the acoustic (I2 - I1) / (I2 + I1); a solid over
// a liquid at theta > 0 is refused (not implemented).
#include <limits>
#include <string>
#include <vector>

#include "core/grid.h"

namespace fourd::seismic {

enum class ReflectivityModel { zoeppritz, aki_richards, shuey };
ReflectivityModel parse_reflectivity_model(const std::string& name, const std::string& who);

struct ConvolutionSurvey {
  double f_peak = 20;              // Hz, Ricker
  double trace_spacing = 25;       // m, a whole multiple of the grid's dx
  double record_length = 3.0;      // s
  double sample_interval = 0.004;  // s
  ReflectivityModel reflectivity = ReflectivityModel::zoeppritz;
  // Interfaces no deeper than this reflect nothing (a muted seabed); m, -inf: none muted.
  double mute_depth = -std::numeric_limits<double>::infinity();
};

// grid: cell-centred depth grid; vp, vs (m/s), rho (kg/m^3) on it, row-major. theta in radians,
// [0, pi/2). Returns a time section like exploding_reflector's: t0 = 0, dt = sample_interval,
// nz = round(record_length / dt) + 1, traces at x = grid.x0 + j trace_spacing, units "1".
// Throws InputError for bad input (naming the value and the cell).
Section convolutional_section(const Grid2D& grid, const std::vector<double>& vp, const std::vector<double>& vs,
                              const std::vector<double>& rho, const ConvolutionSurvey& survey, double theta);

}  // namespace fourd::seismic
