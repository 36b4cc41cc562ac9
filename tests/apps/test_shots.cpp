// The shots survey in the pipeline ([survey] type = "shots"): prestack gathers of base and
// monitor by the elastic solver, their layout in seismic.h5 and SEG-Y, their kinematics
// against the models, and their 4D shift against the models' vertical time shift.
#include <catch2/catch.hpp>

#include <segyio/segy.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "apps/pipeline.h"
#include "apps/scene.h"
#include "core/error.h"
#include "core/h5io.h"
#include "seismic/green.h"
#include "seismic/viscoelastic.h"
#include "seismic/wavelet.h"
#include "tests/support/gathers.h"
#include "tests/support/scenes.h"

using namespace fourd;
using fourd::test::Gather;
using fourd::test::read_gather;
using fourd::test::xcorr_lag;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// One shot over the reservoir's centre (x = 2 km), a split spread of +-1 km, order 8; the
// reservoir widened to 3.6 km so that its edges' diffractions arrive after the record at zero
// offset; datum fixed, the gathers' frame (they carry no datum static).
std::string shots_scene(const std::string& dx = "10 m") {
  std::string t = test::small_scene_text();
  t = test::replace_once(t, "x_left = \"1200 m\"\nx_right = \"2800 m\"", "x_left = \"200 m\"\nx_right = \"3800 m\"");
  t = test::replace_once(t, "[seismic_grid]\ndx = \"10 m\"", "[seismic_grid]\ndx = \"" + dx + "\"");
  return test::replace_once(t, "[survey]\nmethod = \"fd\"",
                            "[survey]\ntype = \"shots\"\nshot_first = \"2000 m\"\noffset_min = \"-1000 m\"\noffset_max = \"1000 m\"\n"
                            "receiver_spacing = \"50 m\"\norder = 8\ndatum = \"fixed\"\nmethod = \"convolution\"");
}

int segy_int(const char* header, int field) {
  int v = 0;
  REQUIRE(segy_get_field(header, field, &v) == SEGY_OK);
  return v;
}

}  // namespace

TEST_CASE("a shots survey writes base and monitor gathers whose reflections follow the models and whose 4D shift is the models'", "[apps][shots]") {
  const fs::path dir = test::temp_dir("shots");
  const fs::path out = dir / "out";
  apps::RunOptions opt;
  opt.out_dir = out.string();
  opt.verbose = false;
  const scene::Scene sc = scene::load(test::write_file(dir / "shots.toml", shots_scene(std::getenv("FOURD_DX") ? std::getenv("FOURD_DX") : "10 m")));
  apps::run_scene(sc, opt);
  const std::string se = (out / "seismic.h5").string();
  REQUIRE(read_root_attribute(se, "shots_solver") == "elastic order 8");

  // 1 shot x 41 receivers; every component at the survey's sample interval from t = 0.
  const std::size_t nr = 41;
  for (int k = 0; k <= 1; ++k)
    for (const char* q : {"vx", "vz", "p"}) {
      const std::string ds = "/step_" + std::to_string(k) + "/shots/" + q;
      INFO(ds);
      const Gather g = read_gather(se, ds);
      CHECK(g.traces == nr);
      CHECK(g.samples == static_cast<std::size_t>(std::lround(1.6 / 0.004)) + 1);
      CHECK(g.dt == Approx(0.004));
      CHECK(read_dataset_number(se, ds, "t0") == 0.0);
      CHECK(read_dataset_attribute(se, ds, "units") == (std::string(q) == "p" ? "Pa" : "m/s"));
    }
  const std::vector<double> sx = read_array(se, "/step_1/shots/source_x"), rx = read_array(se, "/step_1/shots/receiver_x"),
                            off = read_array(se, "/step_1/shots/offset"), rz = read_array(se, "/step_1/shots/receiver_z");
  REQUIRE(rx.size() == nr);
  for (std::size_t j = 0; j < nr; ++j) {
    CHECK(sx[j] == Approx(2000));
    CHECK(off[j] == Approx(-1000 + 50.0 * j));
    CHECK(rx[j] == Approx(sx[j] + off[j]));
    CHECK(rz[j] == Approx(10));
  }

  {  // the SEG-Y trace headers carry source x, receiver x, offset and the midpoint's CDP
    const std::string path = (out / "shots_vz_step_1.sgy").string();
    segy_file* fp = segy_open(path.c_str(), "rb");
    REQUIRE(fp);
    char bin[SEGY_BINARY_HEADER_SIZE];
    REQUIRE(segy_binheader(fp, bin) == SEGY_OK);
    const int ns = segy_samples(bin);
    CHECK(ns == 401);
    const long trace0 = segy_trace0(bin);
    const int bsize = segy_trsize(SEGY_IEEE_FLOAT_4_BYTE, ns);
    for (int j : {0, 20, 40}) {
      char h[SEGY_TRACE_HEADER_SIZE];
      REQUIRE(segy_traceheader(fp, j, h, trace0, bsize) == SEGY_OK);
      const int scalar = segy_int(h, SEGY_TR_SOURCE_GROUP_SCALAR);
      REQUIRE(scalar < 0);
      const double unit = -1.0 / scalar;
      CHECK(segy_int(h, SEGY_TR_SOURCE_X) * unit == Approx(2000));
      CHECK(segy_int(h, SEGY_TR_GROUP_X) * unit == Approx(1000 + 50.0 * j));
      CHECK(segy_int(h, SEGY_TR_OFFSET) == -1000 + 50 * j);
      CHECK(segy_int(h, SEGY_TR_CDP_X) * unit == Approx(1500 + 25.0 * j));
      CHECK(segy_int(h, SEGY_TR_ENSEMBLE) == j + 1);  // bins of half the receiver spacing
      CHECK(segy_int(h, SEGY_TR_FIELD_RECORD) == 1);
      CHECK(segy_int(h, SEGY_TR_NUMBER_ORIG_FIELD) == j + 1);
      // Depths below the datum with the elevation scalar: source 10 m deep, receivers at -10 m.
      const int es = segy_int(h, SEGY_TR_ELEV_SCALAR);
      REQUIRE(es < 0);
      CHECK(segy_int(h, SEGY_TR_SOURCE_DEPTH) / static_cast<double>(-es) == Approx(10));
      CHECK(segy_int(h, SEGY_TR_RECV_GROUP_ELEV) / static_cast<double>(-es) == Approx(-10));
    }
    segy_close(fp);
  }

  {  // the first interface's reflection moves out as the hyperbola of the model's velocity above it
    // Shale (vp from the base model, uniform above 500 m) over shale2: source and receivers at
    // 10 m, so t(h) = sqrt((2 (500 - 10))^2 + h^2) / vp + const. Moveout measured by
    // cross-correlating each trace with the zero-offset one in a window around the event.
    const Field vp = read_field((out / "rockphys.h5").string(), "/step_0/vp");
    const int col = static_cast<int>(std::lround((2000 - vp.grid.x0) / vp.grid.dx));
    const double v = vp(static_cast<int>(std::lround((250 - vp.grid.z0) / vp.grid.dz)), col);
    CHECK(vp(5, col) == Approx(v).epsilon(1e-9));  // uniform above the interface
    const Gather p = read_gather(se, "/step_0/shots/vz");
    const double d2 = 2 * (500.0 - 10.0), t00 = d2 / v;
    for (std::size_t j : {20u, 28u, 34u, 40u, 0u}) {
      const double h = -1000 + 50.0 * j;
      const double expected = std::sqrt(d2 * d2 + h * h) / v - t00;
      // The window: the zero-offset event +- 60 ms (its source t0 is 0.1 s); the lag searched
      // within 20 ms of the hyperbola's (the direct wave and the S events lie farther off).
      const int n0 = static_cast<int>((t00 + 0.1 - 0.06) / p.dt), n1 = static_cast<int>((t00 + 0.1 + 0.06) / p.dt);
      const int centre = static_cast<int>(std::lround(expected / p.dt));
      const double lag = xcorr_lag(p.trace(20), p.trace(j), p.samples, n0, n1, centre - 5, centre + 5, p.dt);
      INFO("offset " << h << " m: moveout " << lag * 1e3 << " ms, hyperbola " << expected * 1e3 << " ms");
      // Measured 0.16, 0.52 and 0.96 ms short of the hyperbola at 400, 700 and 1000 m, the same
      // at dx = 10 and 5 m and orders 4 and 8 (FOURD_DX="5 m" reruns this at 5 m): not the
      // solver's discretisation error; we attribute it to the finite-frequency reflection's (kr about 60, up to 46 degrees of
      // incidence, 60 the critical angle) departure from the ray's image-source time. The bound,
      // 1 % of the moveout + 0.2 ms, fails for a velocity 1 % off, a reflector a cell off
      // (1.5 ms at 1 km) or a receiver misplaced by one spacing (15 ms).
      CHECK(lag == Approx(expected).margin(0.01 * expected + 2e-4));
    }
  }

  {  // the 4D shift of the reflection below the reservoir at zero offset is the models' vertical time shift
    // The base of shale2 (1300 m), under the reservoir's centre: its zero-offset delay in the
    // gathers (monitor against base, by cross-correlation) against timeshift_true there.
    const Gather b = read_gather(se, "/step_0/shots/p"), m = read_gather(se, "/step_1/shots/p");
    const Field tt = read_field((out / "attributes.h5").string(), "/step_1/timeshift_true");
    const int col = static_cast<int>(std::lround((2000 - tt.grid.x0) / tt.grid.dx));
    // The event's base time from the zero-offset convolution section: the largest |amplitude|
    // between 1.08 and 1.3 s on the centre trace (the reservoir's base reflects at about 0.98 s,
    // shale2's base at 1.15 s).
    const Field zo = read_field(se, "/step_0/zero_offset");
    const int zcol = static_cast<int>(std::lround((2000 - zo.grid.x0) / zo.grid.dx));
    int best = static_cast<int>(1.08 / zo.grid.dz);
    for (int n = best; n < static_cast<int>(1.3 / zo.grid.dz); ++n)
      if (std::abs(zo(n, zcol)) > std::abs(zo(best, zcol))) best = n;
    const double t_event = zo.grid.z0 + best * zo.grid.dz;
    const double expected = tt(static_cast<int>(std::lround((t_event - tt.grid.z0) / tt.grid.dz)), col);
    // The shot's event is later by the source's t0 (0.1 s) and earlier by the 10 m depths' times;
    // the window from 60 ms above it to the end of the record (every event there has passed
    // under the reservoir).
    const double t_shot = t_event + 0.1 - 2 * 10.0 / 2000.0;
    const int n0 = static_cast<int>((t_shot - 0.06) / b.dt), n1 = static_cast<int>(b.samples) - 16;
    const double shift = xcorr_lag(b.trace(20), m.trace(20), b.samples, n0, n1, -15, 15, b.dt);
    INFO("event at " << t_event << " s: gather shift " << shift * 1e3 << " ms, timeshift_true " << expected * 1e3 << " ms");
    REQUIRE(std::abs(expected) > 0.01);
    // Measured -23.05 ms against -22.76 ms (1.3 %), the same at dx = 10 and 5 m and for the
    // acoustic solver (-23.16), and for windows of +-20 to +-80 ms: a wave's finite-frequency
    // shift through the compacted reservoir against the vertical ray's. 2 % bounds it.
    CHECK(shift == Approx(expected).epsilon(0.02));
  }

  {  // a second run reuses the seismic stage, the shots' SEG-Y files vouched for and kept
    const apps::RunResult again = apps::run_scene(sc, opt);
    const auto seismic_stage = std::find_if(again.stages.begin(), again.stages.end(), [](const auto& st) { return st.name == "seismic"; });
    REQUIRE(seismic_stage != again.stages.end());
    CHECK(seismic_stage->status == "reused");
    for (const char* f : {"shots_vx_step_0.sgy", "shots_vz_step_1.sgy", "shots_p_step_1.sgy", "shot_gather_step_0.png", "shot_gather_step_1.png"})
      CHECK(fs::exists(out / f));
  }
}

TEST_CASE("a shots survey's geometry is checked: spread inside the section, depths on the models, its keys only with type shots", "[apps][shots]") {
  const fs::path dir = test::temp_dir("shots_bad");
  auto problems = [&](const std::string& name, const std::string& text) {
    std::string all;
    for (const std::string& p : scene::check(test::write_file(dir / name, text))) all += p + "\n";
    return all;
  };
  const std::string good = shots_scene();
  CHECK(problems("good.toml", good).empty());
  CHECK_THAT(problems("wide.toml", test::replace_once(good, "offset_max = \"1000 m\"", "offset_max = \"2500 m\"")),
             Contains("survey.shot_last") && Contains("4500 m, outside the models' cell centres"));
  CHECK_THAT(problems("edge.toml", test::replace_once(good, "shot_first = \"2000 m\"", "shot_first = \"3000 m\"")),
             Contains("outside the models' cell centres [5, 3995] m"));
  CHECK_THAT(problems("half.toml", test::replace_once(good, "order = 8", "order = 4.5")), Contains("survey.order"));
  CHECK_THAT(problems("left.toml", test::replace_once(good, "offset_min = \"-1000 m\"", "offset_min = \"-2500 m\"")),
             Contains("survey.shot_first") && Contains("-500 m, outside the models' cell centres"));
  CHECK_THAT(problems("deep.toml", test::replace_once(good, "shot_first = \"2000 m\"", "shot_first = \"2000 m\"\nshot_depth = \"2 km\"")),
             Contains("survey.shot_depth") && Contains("must lie on the models' cell centres"));
  CHECK_THAT(problems("shallow.toml", test::replace_once(good, "shot_first = \"2000 m\"", "shot_first = \"2000 m\"\nreceiver_depth = \"2 m\"")),
             Contains("survey.receiver_depth"));
  CHECK_THAT(problems("order.toml", test::replace_once(good, "order = 8", "order = 5")), Contains("survey.order") && Contains("2, 4, 6 or 8"));
  CHECK_THAT(problems("acoustic.toml", test::replace_once(good, "order = 8", "solver = \"acoustic\"\norder = 8")),
             Contains("the acoustic solver is 4th order only"));
  CHECK_THAT(problems("reversed.toml", test::replace_once(good, "offset_max = \"1000 m\"", "offset_max = \"-1200 m\"")),
             Contains("survey.offset_max") && Contains("at least offset_min"));
  CHECK_THAT(problems("missing.toml", test::replace_once(good, "shot_first = \"2000 m\"\n", "")), Contains("survey.shot_first") && Contains("is missing"));
  CHECK_THAT(problems("zo.toml", test::replace_once(good, "type = \"shots\"", "type = \"zero_offset\"")),
             Contains("survey.shot_first is for type = \"shots\""));
}

TEST_CASE("a shots survey attenuates with the materials' qp, qs as the viscoelastic response of the same solids does", "[apps][shots]") {
  // Every material with Qp = Qs = 50, against the same scene without Q; the first reflection
  // travels 980 m in the top shale (vp 2000 m/s) from the 10 m deep shot to the 500 m
  // interface and back to the receiver at zero offset. Its spectral ratio over a 240 ms Hann
  // window, ln(A_Q / A) against f over 8-30 Hz, gives an apparent Q. A 2D wave's long tail,
  // cut by the window, biases that estimate, so the reference is the same estimate from the
  // analytic viscoelastic and elastic responses at 980 m (green.h, a P wave along a force; the
  // same solids' Q(w), viscoelastic.h): measured 63.2 against 62.0 (the solids' own Q over the
  // band is 48-52; a 600 ms window gives 55). 5 % bounds the source type's and the reflection's
  // small differences from the direct P wave. (With Q in the top shale only, the reflection
  // coefficient at the Q contrast varies with frequency, and the estimate differs: 58.6.)
  const fs::path dir = test::temp_dir("shots_q");
  apps::RunOptions opt;
  opt.verbose = false;
  const std::string base = test::replace_once(shots_scene(), "order = 8\n", "");
  std::vector<std::vector<double>> trace;
  for (bool q : {false, true}) {
    std::string text = base;
    if (q)
      for (const char* m : {"shale", "shale2", "deep", "sand"})
        text = test::replace_once(text, "[materials." + std::string(m) + "]\n", "[materials." + std::string(m) + "]\nqp = 50\nqs = 50\n");
    opt.out_dir = (dir / (q ? "q" : "elastic")).string();
    apps::run_scene(scene::load(test::write_file(dir / (q ? "q.toml" : "e.toml"), text)), opt);
    const Gather p = read_gather((fs::path(opt.out_dir) / "seismic.h5").string(), "/step_0/shots/vz");
    trace.emplace_back(p.trace(20), p.trace(20) + p.samples);
  }
  const double dt = 0.004, pi = 3.14159265358979323846;
  // Apparent Q of b against a (the same samples) from the event at t_event.
  auto apparent_q = [&](const std::vector<double>& a, const std::vector<double>& b, double t_event) {
    const int n0 = static_cast<int>((t_event - 0.12) / dt), n1 = static_cast<int>((t_event + 0.12) / dt);
    auto amplitude = [&](const std::vector<double>& tr, double f) {
      std::complex<double> z = 0;
      for (int n = n0; n < n1; ++n) z += (0.5 - 0.5 * std::cos(2 * pi * (n - n0) / (n1 - n0))) * tr[n] * std::polar(1.0, -2 * pi * f * n * dt);
      return std::abs(z);
    };
    double sf = 0, sy = 0, sff = 0, sfy = 0;
    int m = 0;
    for (double f = 8; f <= 30.01; f += 1, ++m) {
      const double y = std::log(amplitude(b, f) / amplitude(a, f));
      sf += f, sy += y, sff += f * f, sfy += f * y;
    }
    return -pi * 0.49 / ((m * sfy - sf * sy) / (m * sff - sf * sf));
  };
  const double measured = apparent_q(trace[0], trace[1], 0.1 + 0.49);
  const seismic::Sls sls = seismic::make_sls(3, 3, 45);
  const double tp = sls.fit(50), ts = sls.fit(50), rho = 2100;
  const double p_r = sls.relaxed_modulus(tp, rho, 2000, 15), mu_r = sls.relaxed_modulus(ts, rho, 1000, 15);
  auto cp = [&](double om) { return std::sqrt(p_r * sls.modulus(tp, om) / rho); };
  auto cs = [&](double om) { return std::sqrt(mu_r * sls.modulus(ts, om) / rho); };
  auto w = [](double t) { return seismic::ricker(t - 0.1, 15); };
  const int n = static_cast<int>(trace[0].size());
  const seismic::VelocityTraces va = seismic::viscoelastic_line_force(cp, cs, rho, true, 980, 0, w, dt, n, 60);
  const seismic::VelocityTraces ve = seismic::elastic_line_force(2000, 1000, rho, true, 980, 0, w, dt, n, 60);
  const double reference = apparent_q(ve.vx, va.vx, 0.1 + 0.49);
  INFO("apparent Q: the gathers " << measured << ", the analytic responses " << reference);
  CHECK(measured == Approx(reference).epsilon(0.05));
  CHECK(reference == Approx(62).epsilon(0.03));  // the window's bias, stated above
}
