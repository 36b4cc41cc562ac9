// Time shifts by windowed cross-correlation (seismic/timeshift.h) on analytic Ricker traces
// shifted by known fractions of a sample.
#include <catch2/catch.hpp>
#include <limits>
#include <cmath>
#include <functional>

#include "core/error.h"
#include "seismic/timeshift.h"
#include "seismic/wavelet.h"
#include "tests/seismic/seismic_tolerances.h"

using namespace fourd;
using namespace fourd::seismic;

namespace {

constexpr double dt = 0.004;  // s, 4 ms sampling; a 20 Hz Ricker has 12.5 samples a period

// Section of n_traces identical traces of 20 Hz Ricker events at event_times (+ shift(t)),
// amplitudes alternating 1, -0.6, 0.8, ... as a reflectivity series might.
Section ricker_section(int n_traces, int n_samples, const std::vector<double>& event_times,
                       const std::function<double(double)>& shift) {
  Grid2D g;
  g.vertical = VerticalAxis::time;
  g.nx = n_traces;
  g.nz = n_samples;
  g.x0 = 0;
  g.dx = 25;
  g.z0 = 0;
  g.dz = dt;
  Section s(g, "1");
  const double amplitude[] = {1.0, -0.6, 0.8, -0.9};
  for (int n = 0; n < n_samples; ++n) {
    double v = 0;
    for (std::size_t e = 0; e < event_times.size(); ++e) {
      const double t0 = event_times[e] + shift(event_times[e]);
      v += amplitude[e % 4] * ricker(n * dt - t0, 20.0);
    }
    for (int j = 0; j < n_traces; ++j) s(n, j) = static_cast<float>(v);
  }
  return s;
}

}  // namespace

TEST_CASE("a trace shifted by a fraction of a sample gives that shift at every sample",
          "[seismic]") {
  // 0.37 samples (sub-sample) and 3.6 samples (whole + fraction), later and earlier.
  for (double samples : {0.37, 3.6, -0.37, -3.6}) {
    const double shift = samples * dt;
    const std::vector<double> events = {0.2, 0.5, 0.8};
    const Section base = ricker_section(2, 251, events, [](double) { return 0.0; });
    const Section monitor = ricker_section(2, 251, events, [shift](double) { return shift; });
    TimeshiftOptions options;  // 100 ms window, 20 ms = 5 samples search
    const Field ts = timeshift_xcorr(base, monitor, options);
    REQUIRE(ts.units == "s");
    REQUIRE(ts.grid == base.grid);
    double worst = 0;
    for (int n = 0; n < ts.grid.nz; ++n)
      for (int j = 0; j < ts.grid.nx; ++j) worst = std::max(worst, std::abs(ts(n, j) - shift));
    CAPTURE(samples, worst / dt);
    // Where the windows see an event the estimate is the maximiser of the band-limited
    // correlation, exact for a pure shift up to the sinc interpolation of the lags and the
    // float32 traces; between events (windows below min_energy) it is interpolated from the
    // neighbours, so with a constant shift it is that shift everywhere.
    REQUIRE(worst <= tol::timeshift_samples * dt);
  }
}

TEST_CASE("a monitor that arrives later gives a positive time shift", "[seismic]") {
  const std::vector<double> events = {0.3, 0.6};
  const Section base = ricker_section(1, 226, events, [](double) { return 0.0; });
  const Section later = ricker_section(1, 226, events, [](double) { return 0.002; });
  const Field ts = timeshift_xcorr(base, later, TimeshiftOptions{});
  REQUIRE(ts(static_cast<int>(0.3 / dt), 0) > 0);
  REQUIRE(ts(static_cast<int>(0.3 / dt), 0) == Approx(0.002).margin(tol::timeshift_samples * dt));
  // Swapping base and monitor flips the sign (CONVENTIONS.md: dt = t_monitor - t_base).
  const Field swapped = timeshift_xcorr(later, base, TimeshiftOptions{});
  REQUIRE(swapped(static_cast<int>(0.3 / dt), 0) ==
          Approx(-0.002).margin(tol::timeshift_samples * dt));
}

TEST_CASE("a time shift growing with time is followed event by event", "[seismic]") {
  // Time strain 1e-2: dt(t) = 0.01 (t - 0.1) for events at 0.2 .. 0.95 s (shifts 0.25 to 2.1
  // samples). Each window holds one event, so the estimate at an event is its own shift.
  auto strain = [](double t) { return 0.01 * (t - 0.1); };
  const std::vector<double> events = {0.2, 0.45, 0.7, 0.95};
  const Section base = ricker_section(1, 276, events, [](double) { return 0.0; });
  const Section monitor = ricker_section(1, 276, events, strain);
  const Field ts = timeshift_xcorr(base, monitor, TimeshiftOptions{});
  for (double t : events) {
    const int n = static_cast<int>(std::lround(t / dt));
    CAPTURE(t, ts(n, 0), strain(t));
    REQUIRE(ts(n, 0) == Approx(strain(t)).margin(tol::timeshift_samples * dt));
  }
}

TEST_CASE("windows without energy are filled along the trace and a dead trace is NaN",
          "[seismic]") {
  // Trace 0: one event at 0.5 s shifted by 1.5 samples: everything else is low energy and is
  // held at the event's value. Trace 1: all zero: NaN throughout.
  Section base = ricker_section(2, 251, {0.5}, [](double) { return 0.0; });
  Section monitor = ricker_section(2, 251, {0.5}, [](double) { return 1.5 * dt; });
  for (int n = 0; n < base.grid.nz; ++n) base(n, 1) = monitor(n, 1) = 0.0f;
  const Field ts = timeshift_xcorr(base, monitor, TimeshiftOptions{});
  REQUIRE(ts(0, 0) == Approx(1.5 * dt).margin(tol::timeshift_samples * dt));
  REQUIRE(ts(250, 0) == Approx(1.5 * dt).margin(tol::timeshift_samples * dt));
  for (int n = 0; n < ts.grid.nz; ++n) REQUIRE(std::isnan(ts(n, 1)));
}

TEST_CASE("sections of different sizes are rejected naming both sizes", "[seismic]") {
  const Section base = ricker_section(3, 100, {0.2}, [](double) { return 0.0; });
  const Section monitor = ricker_section(2, 100, {0.2}, [](double) { return 0.0; });
  REQUIRE_THROWS_AS(timeshift_xcorr(base, monitor, TimeshiftOptions{}), InputError);
  REQUIRE_THROWS_WITH(timeshift_xcorr(base, monitor, TimeshiftOptions{}),
                      Catch::Contains("base has 3 traces of 100 samples, monitor 2 of 100"));
}

TEST_CASE("a search range below two samples is rejected with the smallest allowed",
          "[seismic]") {
  const Section base = ricker_section(1, 100, {0.2}, [](double) { return 0.0; });
  TimeshiftOptions options;
  options.max_shift = 0.004;
  REQUIRE_THROWS_WITH(timeshift_xcorr(base, base, options),
                      Catch::Contains("max_shift = 0.004 s") && Catch::Contains(">= 0.008 s"));
}

TEST_CASE("windows whose waveforms differ by more than a shift are filled and not trusted", "[seismic]") {
  // Base: two 20 Hz events; monitor: the first shifted by +2 ms, the second replaced by a
  // 10 Hz wavelet at the same time (a change of waveform, not a shift). With
  // min_correlation 0.9 the windows on the second event are unreliable and take the first
  // event's shift (held to the trace end); without it they report the lag of best match of
  // two different wavelets, here about 0.
  const std::vector<double> events = {0.3, 0.6};
  const Section base = ricker_section(1, 251, events, [](double) { return 0.0; });
  Section monitor = ricker_section(1, 251, {0.3}, [](double) { return 0.002; });
  for (int n = 0; n < 251; ++n) monitor(n, 0) += static_cast<float>(-0.6 * ricker(n * dt - 0.6, 10.0));
  TimeshiftOptions strict;
  strict.min_correlation = 0.9;
  const Field ts = timeshift_xcorr(base, monitor, strict);
  const int at_second = static_cast<int>(std::lround(0.6 / dt));
  CHECK(ts(at_second, 0) == Approx(0.002).margin(1e-5));
  TimeshiftOptions loose;  // default: every window with energy is trusted
  const Field raw = timeshift_xcorr(base, monitor, loose);
  CHECK(std::abs(raw(at_second, 0) - 0.002) > 1e-3);
  TimeshiftOptions bad;
  bad.min_correlation = 1.5;
  REQUIRE_THROWS_WITH(timeshift_xcorr(base, monitor, bad), Catch::Matchers::Contains("min_correlation = 1.5"));
}

TEST_CASE("a window longer than the traces or a search beyond half the window is refused before any work", "[seismic]") {
  const auto none = [](double) { return 0.0; };
  const Section short_traces = ricker_section(2, 5, {0.008}, none);  // 5 samples, 0.02 s
  TimeshiftOptions o;
  REQUIRE_THROWS_WITH(timeshift_xcorr(short_traces, short_traces, o),
                      Catch::Contains("window = 0.1 s") && Catch::Contains("the trace length (5 samples"));
  const Section base = ricker_section(2, 200, {0.2}, none);
  o.window = 1e9;  // once an unbounded allocation
  REQUIRE_THROWS_WITH(timeshift_xcorr(base, base, o), Catch::Contains("must be in (0, 0.8] s"));
  o.window = 0.08;
  o.max_shift = 0.5;  // reported 260 ms against a true 0.68 ms
  REQUIRE_THROWS_WITH(timeshift_xcorr(base, base, o), Catch::Contains("max_shift = 0.5 s") && Catch::Contains("half the window"));
  o.max_shift = 1e9;
  REQUIRE_THROWS_WITH(timeshift_xcorr(base, base, o), Catch::Contains("max_shift = 1e+09 s"));
}

TEST_CASE("monitor traces away from their base traces, or a non-finite sample, are refused naming them", "[seismic]") {
  const auto none = [](double) { return 0.0; };
  const Section base = ricker_section(3, 200, {0.2}, none);
  Section moved = base;
  moved.grid.x0 = 1000;  // 1 km away
  REQUIRE_THROWS_WITH(timeshift_xcorr(base, moved, TimeshiftOptions{}),
                      Catch::Contains("monitor at x0 = 1000 m") && Catch::Contains("within half a trace spacing"));
  Section late = base;
  late.grid.z0 = 0.1;
  REQUIRE_THROWS_WITH(timeshift_xcorr(base, late, TimeshiftOptions{}), Catch::Contains("monitor at 0.1 s"));
  Section bad = base;
  bad(17, 1) = std::numeric_limits<float>::infinity();
  REQUIRE_THROWS_WITH(timeshift_xcorr(base, bad, TimeshiftOptions{}),
                      Catch::Contains("monitor section has a non-finite sample (inf) in trace 2 at t = 0.068 s"));
}
