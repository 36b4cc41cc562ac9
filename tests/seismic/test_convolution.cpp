// Convolutional modelling (seismic/convolution.h) on models whose sections are known: event
// times from the models' own velocities, amplitudes from the chosen reflection coefficient.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/error.h"
#include "seismic/convolution.h"
#include "seismic/reflectivity.h"
#include "seismic/wavelet.h"

using namespace fourd;
using namespace fourd::seismic;
using Catch::Contains;

namespace {

struct Model {
  Grid2D g;
  std::vector<double> vp, vs, rho;
};

// Two half-spaces (boundary at z = 500 m) on 5 m cells, 4 columns; optionally a slow layer
// 200-300 m in the monitor.
Model two_layers(double vp1, double vp2, bool slow_layer = false, double vs_scale = 0.5) {
  Model m;
  m.g.nx = 4;
  m.g.nz = 160;
  m.g.dx = m.g.dz = 5;
  m.g.x0 = m.g.z0 = 2.5;
  for (int k = 0; k < m.g.nz; ++k)
    for (int i = 0; i < m.g.nx; ++i) {
      const double z = m.g.z(k);
      double v = z < 500 ? vp1 : vp2;
      if (slow_layer && z > 200 && z < 300) v *= 0.9;
      m.vp.push_back(v);
      m.vs.push_back(vs_scale * v);
      m.rho.push_back(2000);
    }
  return m;
}

ConvolutionSurvey survey() {
  ConvolutionSurvey s;
  s.f_peak = 20;
  s.trace_spacing = 5;
  s.record_length = 1.0;
  s.sample_interval = 0.002;
  return s;
}

}  // namespace

TEST_CASE("a flat reflector's zero-offset event is R times the Ricker at 2 z / v", "[seismic]") {
  const Model m = two_layers(2000, 2500);
  const Section s = convolutional_section(m.g, m.vp, m.vs, m.rho, survey(), 0.0);
  REQUIRE(s.grid.nz == 501);
  REQUIRE(s.grid.nx == 4);
  const double r = (2500.0 - 2000.0) / (2500.0 + 2000.0);
  for (int i = 0; i < s.grid.nz; ++i)  // float32 samples: 1e-7 relative to the peak
    CHECK(s(i, 1) == Approx(r * ricker(s.grid.z(i) - 0.5, 20.0)).margin(1e-7));
}

TEST_CASE("angle stacks take the chosen coefficient at the upper layer's angle", "[seismic]") {
  const Model m = two_layers(2200, 2700);
  const double theta = 25 * 3.14159265358979323846 / 180;
  const Layer up{2200, 1100, 2000}, down{2700, 1350, 2000};
  ConvolutionSurvey s = survey();
  const int peak = 250;  // t = 2 * 500 / 2200 = 0.4545 s is not a sample: compare at the nearest
  const double w = ricker(peak * 0.002 - 1000.0 / 2200.0, 20.0);
  CHECK(convolutional_section(m.g, m.vp, m.vs, m.rho, s, theta)(peak, 0) ==
        Approx(zoeppritz_pp(up, down, theta).real() * w).epsilon(1e-6));
  s.reflectivity = ReflectivityModel::aki_richards;
  CHECK(convolutional_section(m.g, m.vp, m.vs, m.rho, s, theta)(peak, 0) == Approx(aki_richards_pp(up, down, theta) * w).epsilon(1e-6));
  s.reflectivity = ReflectivityModel::shuey;
  CHECK(convolutional_section(m.g, m.vp, m.vs, m.rho, s, theta)(peak, 0) == Approx(shuey2(up, down, theta).Rpp * w).epsilon(1e-6));
}

TEST_CASE("a slower layer in the monitor delays the events below it by exactly its traveltime change", "[seismic]") {
  const Model mo = two_layers(2000, 2500, true);
  const Section sm = convolutional_section(mo.g, mo.vp, mo.vs, mo.rho, survey(), 0.0);
  // 100 m at 1800 instead of 2000 m/s: 2 * 100 * (1/1800 - 1/2000) = 11.11 ms, not a whole
  // number of 2 ms samples; the event moves by exactly that (no time-grid rounding).
  const double delay = 2 * 100 * (1 / 1800.0 - 1 / 2000.0);
  const double r = 500.0 / 4500.0;
  for (int i = 200; i < 350; ++i) CHECK(sm(i, 2) == Approx(r * ricker(sm.grid.z(i) - 0.5 - delay, 20.0)).margin(1e-7));
}

TEST_CASE("fluid layers: the acoustic coefficient at zero offset, the liquid-solid one at an angle, a muted seabed", "[seismic]") {
  const Model m = two_layers(1500, 2500, false, 0.0);  // vs = 0 everywhere
  const Section s = convolutional_section(m.g, m.vp, m.vs, m.rho, survey(), 0.0);
  CHECK(s(333, 0) == Approx(0.25 * ricker(0.666 - 1000.0 / 1500.0, 20.0)).epsilon(1e-5));
  // The sea over a solid seabed (vs 1250 m/s below 500 m): the angle stack takes the exact
  // liquid-solid coefficient whatever the reflectivity model asked for.
  Model sea = two_layers(1500, 2500, false, 0.0);
  for (std::size_t c = 0; c < sea.vs.size(); ++c) sea.vs[c] = sea.vp[c] > 2000 ? 1250 : 0.0;
  const double theta = 20 * 3.14159265358979323846 / 180;
  const double r = liquid_solid_pp({1500, 0, 2000}, {2500, 1250, 2000}, theta).real();
  ConvolutionSurvey sv = survey();
  for (ReflectivityModel model : {ReflectivityModel::zoeppritz, ReflectivityModel::aki_richards}) {
    sv.reflectivity = model;
    CHECK(convolutional_section(sea.g, sea.vp, sea.vs, sea.rho, sv, theta)(333, 0) ==
          Approx(r * ricker(0.666 - 1000.0 / 1500.0, 20.0)).epsilon(1e-5));
  }
  // Muted down to the seabed's interface (500 m), nothing reflects.
  sv.mute_depth = 500;
  const Section muted = convolutional_section(sea.g, sea.vp, sea.vs, sea.rho, sv, theta);
  for (float v : muted.data) CHECK(v == 0.0f);
  // A solid over a liquid at an angle is not implemented, and says so.
  Model under = two_layers(2500, 1500, false, 0.0);
  for (std::size_t c = 0; c < under.vs.size(); ++c) under.vs[c] = under.vp[c] > 2000 ? 1250 : 0.0;
  REQUIRE_THROWS_WITH(convolutional_section(under.g, under.vp, under.vs, under.rho, survey(), 0.2), Contains("a solid over a liquid"));
  ConvolutionSurvey bad = survey();
  bad.trace_spacing = 7;
  REQUIRE_THROWS_WITH(convolutional_section(m.g, m.vp, m.vs, m.rho, bad, 0.0), Contains("whole multiple"));
  REQUIRE_THROWS_WITH(parse_reflectivity_model("elastic", "survey.reflectivity"), Contains("zoeppritz, aki_richards or shuey"));
}
