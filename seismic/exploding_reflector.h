#pragma once
// Exploding-reflector zero-offset section (Loewenthal, Lu, Roberson & Sherwood 1976,
// Geophys. Prosp. 24; Claerbout, Imaging the Earth's Interior, 1985, §1.5).
//
// A zero-offset section is modelled as the wavefield of sources on every reflector, fired
// together at t = 0 and recorded at the surface, in the medium with half the velocity, so the
// one-way time at vp/2 equals the two-way time at vp. Steps:
//  1. Reflectivity from the impedance I = rho vp at each interface between rows k and k+1,
//       r(k + 1/2) = (I(k+1) - I(k)) / (I(k+1) + I(k)),
//     positive for an impedance increase downward (CONVENTIONS.md).
//  2. Source density f(x, z, t) = 2 c r delta(z - z_{k+1/2}) w(t) in eq. (1) of acoustic_fd.h,
//     c = vp/2, the delta split evenly over the two rows around the interface. A flat sheet of
//     this source radiates the plane wave p = r w(t -+ z / c) (the 1D Green's function is
//     H(ct - |z|) / (2c)), so a flat reflector's event has amplitude r and the shape of w.
//  3. AcousticSolver in the medium (vp/2, constant density: with constant rho the pressure
//     equation does not depend on its value), CPML on the sides and bottom, and on top unless
//     survey.free_surface. w is the causal Ricker delayed_ricker(t, f_peak), fired at t = 0.
//     The model and the reflectivity continue into the side absorbing layers, so reflectors
//     do not end (and diffract) at the sides; traces within about a Fresnel zone,
//     sqrt(lambda z / 2), of the sides still see the absorbing layer's taper of them.
//  4. Record p on the first row (z = grid.z0), every FD step, at x = grid.x0 + j trace_spacing.
//  5. Times: output time t corresponds to FD time t + ricker_delay(f_peak) - dz / vp(row 0):
//     the wavelet delay is removed, and the time axis is the two-way time from the top edge
//     of the grid, z_top = grid.z0 - dz/2 (z = 0 for the usual z0 = dz/2; as in
//     seismic/vertical_traveltime.h), the receiver row lying half a cell (two-way time
//     dz / vp) below it. So a reflector at depth z below z_top in velocity v peaks at 2 z / v.
//  6. Resampling from the FD step to sample_interval with the band-limited Kaiser-windowed
//     sinc of seismic/resample.h (anti-alias filter and interpolator in one), passband
//     3 f_peak (the Ricker spectrum there is 3e-3 of its peak).
//
// Accuracy: the scheme's phase error (acoustic_fd.h) moves events by a fraction of a percent
// of their two-way time, early from the leapfrog term (omega dt)^2 / 24, late from the
// spatial term (3/640) (k dx)^4. Measured at 0.3 s for 20 Hz: -0.12 ms with dx = 2.5 m and
// dt = 0.5 ms; -0.24 ms with dx = 5 m and dt = 1.8 ms (the two terms partly cancel); +1.1 ms
// with dx = 5 m and dt = 0.5 ms. It is the same for base and monitor, so it nearly cancels
// in time shifts. Keep dx <= vmin / (2 * 8 * 2.5 f_peak), 8 cells per shortest wavelength in
// the half-velocity medium, for small grid dispersion.
// With survey.free_surface, the first row lies half a cell below a p = 0 surface, so the
// record is the upgoing wave plus its inverted surface ghost, a time-derivative-like wavelet
// of relative amplitude ~2 sin(pi f dz / c) (0.31 measured for 20 Hz, dz = 2.5 m,
// c = 1000 m/s), plus surface multiples; the default (false) records primaries and interbed
// multiples with amplitude r.
#include <functional>
#include <limits>
#include <vector>

#include "core/grid.h"

namespace fourd::seismic {

struct ZeroOffsetSurvey {
  double f_peak = 20;            // Hz, Ricker peak frequency
  double trace_spacing = 25;     // m, a whole multiple of grid.dx
  double record_length = 3.0;    // s
  double sample_interval = 0.004;  // s, < 0.15 / f_peak (3 f_peak below 0.9 of Nyquist)
  bool free_surface = false;
  // FD time step, s; 0: exploding_reflector_dt of the model. Give base and monitor the same
  // step (the smaller of their exploding_reflector_dt) so the leapfrog phase error, about
  // (omega dt)^2 / 24, is the same in both and cancels in the time shift.
  double fd_dt = 0.0;
  // Interfaces (between rows k and k+1, at depth grid.z0 + (k + 1/2) dz) no deeper than this
  // emit no source: a muted seabed reflection (the water and the top of the rock still
  // propagate the waves). m; -inf: none muted.
  double mute_depth = -std::numeric_limits<double>::infinity();
};

// The FD step exploding_reflector uses by default for this model: 0.9 of the CFL limit of
// the half-velocity medium, at most the sample interval. s.
double exploding_reflector_dt(const Grid2D& grid, const std::vector<double>& vp,
                             const ZeroOffsetSurvey& survey);

// grid: cell-centred depth grid with dx == dz; vp (m/s) and rho (kg/m^3) row-major on it.
// Returns the section on a time grid: vertical = time, t0 = 0, dt = sample_interval,
// nz = round(record_length / sample_interval) + 1, traces at x = grid.x0 + j trace_spacing
// inside the grid (x0 = grid.x0, dx = trace_spacing), units "1" (relative amplitude, a flat
// reflector's event has peak r). progress(step, n_steps) is called from the FD driver loop.
// Throws InputError for bad input, NumericalError if the FD run fails.
Section exploding_reflector(const Grid2D& grid, const std::vector<double>& vp,
                            const std::vector<double>& rho, const ZeroOffsetSurvey& survey,
                            std::function<void(long, long)> progress = {});

}  // namespace fourd::seismic
