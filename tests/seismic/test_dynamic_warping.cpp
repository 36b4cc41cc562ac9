// Dynamic warping (seismic/dynamic_warping.h, Hale 2013) on traces whose exact whole-sample
// shifts are known: the warp that aligns them exactly is the unique zero-error path.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include "core/error.h"
#include "seismic/dynamic_warping.h"
#include "seismic/wavelet.h"

using namespace fourd;
using namespace fourd::seismic;

namespace {

std::vector<float> noise(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = g(gen);
  return v;
}

}  // namespace

TEST_CASE("dynamic warping recovers a constant whole-sample delay", "[seismic]") {
  const int n = 300, shift = 3;
  const std::vector<float> base = noise(n, 1);
  std::vector<float> monitor = noise(n, 2);  // the first samples are whatever arrives before
  for (int i = 0; i + shift < n; ++i) monitor[i + shift] = base[i];
  const std::vector<int> u = dynamic_warp(base, monitor, WarpOptions{8, 1});
  for (int i = 0; i + shift < n; ++i) CHECK(u[i] == shift);
}

TEST_CASE("dynamic warping follows a shift growing with time within the strain limit", "[seismic]") {
  // u grows by one sample every 25 samples (strain 0.04 <= 1 / b for b = 4), from -2 to 9.
  const int n = 300, b = 4;
  std::vector<int> truth(n);
  for (int i = 0; i < n; ++i) truth[i] = -2 + i / 25;
  const std::vector<float> base = noise(n, 3);
  std::vector<float> monitor = noise(n, 4);  // samples the warp skips keep their noise
  for (int i = 0; i < n; ++i)
    if (i + truth[i] >= 0 && i + truth[i] < n) monitor[i + truth[i]] = base[i];
  const std::vector<int> u = dynamic_warp(base, monitor, WarpOptions{12, b});
  int wrong = 0;
  for (int i = 2; i < n - 12; ++i) wrong += u[i] != truth[i];
  CHECK(wrong == 0);
}

TEST_CASE("dynamic-warping shifts never change faster than the strain limit, even on noise", "[seismic]") {
  const int n = 400;
  for (int b : {1, 3, 7}) {
    const std::vector<int> u = dynamic_warp(noise(n, 5), noise(n, 6), WarpOptions{10, b});
    int last_change = -1000;
    for (int i = 1; i < n; ++i) {
      REQUIRE(std::abs(u[i] - u[i - 1]) <= 1);
      if (u[i] != u[i - 1]) {
        CHECK(i - last_change >= b);
        last_change = i;
      }
      CHECK(std::abs(u[i]) <= 10);
    }
  }
}

TEST_CASE("dynamic warping refuses traces of different length and bad limits", "[seismic]") {
  using Catch::Contains;
  REQUIRE_THROWS_WITH(dynamic_warp(noise(10, 1), noise(11, 1), WarpOptions{}), Contains("base has 10 samples, monitor 11"));
  REQUIRE_THROWS_WITH(dynamic_warp(noise(10, 1), noise(10, 1), WarpOptions{0, 1}), Contains("max_lag = 0"));
  REQUIRE_THROWS_WITH(dynamic_warp(noise(10, 1), noise(10, 1), WarpOptions{3, 0}), Contains("strain_step = 0"));
}

namespace {

// A 20 Hz Ricker reflectivity trace sampled at 4 ms (period 12.5 samples): events every 3
// samples with random amplitudes, evaluated analytically at t - delay.
std::vector<float> ricker_trace(int n, double delay_samples, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> amp(-1.0, 1.0);
  const double dt = 0.004;
  std::vector<double> r;
  for (int k = 0; k < n / 3; ++k) r.push_back(amp(gen));
  std::vector<float> v(n, 0.0f);
  for (int i = 0; i < n; ++i) {
    double s = 0;
    for (std::size_t k = 0; k < r.size(); ++k) s += r[k] * ricker((i - delay_samples - 3.0 * k) * dt, 20.0);
    v[i] = static_cast<float>(s);
  }
  return v;
}

// nx traces of n samples at 4 ms, 25 m apart.
Grid2D time_grid(int nx, int n) {
  Grid2D g;
  g.vertical = VerticalAxis::time;
  g.nx = nx;
  g.nz = n;
  g.dx = 25;
  g.dz = 0.004;
  return g;
}

}  // namespace

TEST_CASE("smoothed dynamic warping refines a fractional delay well below the whole-sample error", "[seismic]") {
  // The whole-sample warp is off by 0.4 samples everywhere. The parabola through the smoothed
  // errors is exact only for errors quadratic in the lag; for 1 - cos(2 pi (l - u) / T) its
  // vertex is off by 0.003 (T = 12.5) to 0.02 samples (T = 5, the Ricker's upper band edge),
  // and the finite window makes the errors slightly asymmetric (measured worst 0.042, mean
  // below 0.01). Required: at least 5 times better than whole samples at every interior
  // sample (< 0.08), and unbiased on average to 0.02.
  const int n = 400;
  const std::vector<float> base = ricker_trace(n, 0.0, 7), monitor = ricker_trace(n, 2.4, 7);
  WarpOptions o{6, 4, 10};
  const std::vector<double> u = dynamic_warp_shifts(base, monitor, o);
  double worst = 0, mean = 0;
  for (int i = 30; i < n - 30; ++i) {
    worst = std::max(worst, std::abs(u[i] - 2.4));
    mean += (u[i] - 2.4) / (n - 60);
  }
  CAPTURE(worst, mean);
  CHECK(worst < 0.08);
  CHECK(std::abs(mean) < 0.02);
  // Whole-sample warping alone cannot do better than the nearest sample.
  const std::vector<int> w = dynamic_warp(base, monitor, o);
  CHECK(std::abs(w[n / 2] - 2.4) >= 0.4 - 1e-12);
}

TEST_CASE("timeshift_dw measures a section's delay in seconds and refuses bad options", "[seismic]") {
  const int n = 300, nx = 3;
  const Grid2D g = time_grid(nx, n);
  Section base(g, "1"), monitor(g, "1");
  const std::vector<float> b = ricker_trace(n, 0.0, 11), m = ricker_trace(n, 2.4, 11);
  for (int s = 0; s < n; ++s)
    for (int j = 0; j < nx; ++j) base(s, j) = b[s], monitor(s, j) = m[s];
  const Field dt = timeshift_dw(base, monitor, DwSectionOptions{0.02, 0.25, 0.04});
  CHECK(dt.units == "s");
  for (int j = 0; j < nx; ++j) CHECK(dt(n / 2, j) == Approx(2.4 * 0.004).margin(0.08 * 0.004));
  using Catch::Contains;
  REQUIRE_THROWS_WITH(timeshift_dw(base, monitor, DwSectionOptions{0.001, 0.25, 0.04}), Contains("max_shift = 0.001 s"));
  REQUIRE_THROWS_WITH(timeshift_dw(base, monitor, DwSectionOptions{0.02, 0.0, 0.04}), Contains("max_strain = 0"));
  monitor(5, 1) = NAN;
  REQUIRE_THROWS_WITH(timeshift_dw(base, monitor, DwSectionOptions{}), Contains("monitor section has a non-finite sample"));
}

TEST_CASE("averaging the alignment errors across traces steadies noisy shifts", "[seismic]") {
  // Nine traces with the same 2.4-sample delay and independent noise (RMS 0.7 of the signal's)
  // on base and monitor. Averaging nine independent error fields lowers the noise in the
  // errors roughly threefold, so the shift error must fall clearly: required below 0.6 of the
  // single-trace RMS error.
  const int n = 400, nx = 9;
  const Grid2D g = time_grid(nx, n);
  Section base(g, "1"), monitor(g, "1");
  const std::vector<float> b = ricker_trace(n, 0.0, 21), m = ricker_trace(n, 2.4, 21);
  double rms = 0;
  for (float v : b) rms += v * v / n;
  rms = std::sqrt(rms);
  std::mt19937 gen(5);
  std::normal_distribution<double> noise(0.0, 0.7 * rms);
  for (int s = 0; s < n; ++s)
    for (int j = 0; j < nx; ++j) {
      base(s, j) = static_cast<float>(b[s] + noise(gen));
      monitor(s, j) = static_cast<float>(m[s] + noise(gen));
    }
  auto centre_rms = [&](int lateral) {
    DwSectionOptions o{0.02, 0.25, 0.04, lateral};
    const Field dt = timeshift_dw(base, monitor, o);
    double e2 = 0;
    for (int s = 30; s < n - 30; ++s) e2 += std::pow(dt(s, nx / 2) / 0.004 - 2.4, 2) / (n - 60);
    return std::sqrt(e2);
  };
  const double single = centre_rms(0), averaged = centre_rms(4);
  CAPTURE(single, averaged);
  CHECK(averaged < 0.6 * single);
}

TEST_CASE("time strain of a shift growing linearly with time is its slope, smoothed or not", "[seismic]") {
  const Grid2D g = time_grid(2, 100);
  Field dt(g, "s");
  for (int i = 0; i < g.nz; ++i)
    for (int j = 0; j < g.nx; ++j) dt(i, j) = 0.002 + 0.01 * (i * g.dz) * (j + 1);  // strain 1 % and 2 %
  for (double smoothing : {0.0, 0.02, 0.1}) {
    const Field e = time_strain(dt, smoothing);
    CHECK(e.units == "1");
    for (int i = 0; i < g.nz; ++i) {
      CHECK(e(i, 0) == Approx(0.01).epsilon(1e-9));
      CHECK(e(i, 1) == Approx(0.02).epsilon(1e-9));
    }
  }
  // Smoothing regularises: a shift with sample-to-sample jitter of 0.1 ms has a strain whose
  // scatter falls with the window (triangle of half-width w: variance of the difference of
  // two smoothed values falls as about 1 / w^3).
  Field noisy = dt;
  std::mt19937 gen(3);
  std::normal_distribution<double> jitter(0.0, 1e-4);
  for (double& v : noisy.data) v += jitter(gen);
  auto scatter = [&](double smoothing) {
    const Field e = time_strain(noisy, smoothing);
    double s2 = 0;
    for (int i = 20; i < 80; ++i) s2 += std::pow(e(i, 0) - 0.01, 2) / 60;
    return std::sqrt(s2);
  };
  CHECK(scatter(0.04) < 0.1 * scatter(0.0));
}
