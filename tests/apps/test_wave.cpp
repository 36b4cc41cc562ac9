// `fourd wave`: standalone experiments, their traces against analytic solutions, and their
// input errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "apps/wave.h"
#include "core/error.h"
#include "core/h5io.h"
#include "seismic/green.h"
#include "seismic/viscoelastic.h"
#include "seismic/wavelet.h"
#include "tests/seismic/seismic_reference.h"
#include "tests/support/scenes.h"

using namespace fourd;
using Catch::Matchers::Contains;

namespace {

const char* kElastic = R"(
[medium]
vp = "3000 m/s"
vs = "1732 m/s"
rho = "2000 kg/m^3"
[grid]
dx = "5 m"
x_min = "-500 m"
x_max = "500 m"
z_min = "0 m"
z_max = "600 m"
[solver]
type = "elastic"
order = 4
dt = "0.2 ms"
[[sources]]
type = "force_z"
x = "0 m"
z = "300 m"
f0 = "15 Hz"
t0 = "0.1 s"
amplitude = 1e6
[receivers]
x = ["176.7767 m", "250 m"]
z = ["476.7767 m", "300 m"]
[record]
length = "0.45 s"
snapshot_interval = "0.0998 s"  # 499 steps: odd, so the solver stops between its two-step sweeps
)";

// The InputError message of loading an experiment ("" when it loads).
std::string load_error(const std::string& path) {
  try {
    apps::load_wave(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

double misfit(const std::vector<double>& a, std::size_t offset, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (std::size_t n = 0; n < ref.size(); ++n) num += std::pow(a[offset + n] - ref[n], 2), den += ref[n] * ref[n];
  return std::sqrt(num / den);
}

}  // namespace

TEST_CASE("fourd wave writes traces.h5 whose traces match the analytic point-force response", "[apps]") {
  const auto dir = test::temp_dir("wave_elastic");
  const std::string path = test::write_file(dir / "exp.toml", kElastic);
  std::ostringstream log;
  REQUIRE(apps::run_wave(apps::load_wave(path), (dir / "out").string(), log) == 0);
  CHECK_THAT(log.str(), Contains("elastic solver, order 4") && Contains("dt 0.2 ms (given)"));
  const std::string h5 = (dir / "out" / "traces.h5").string();
  std::size_t rows = 0, cols = 0;
  const std::vector<double> vz = read_array(h5, "/vz", &rows, &cols), vx = read_array(h5, "/vx");
  REQUIRE(rows == 2);
  REQUIRE(cols == 2251);  // 0.45 s / 0.2 ms + 1
  CHECK(read_dataset_number(h5, "/vz", "dt") == Approx(0.2e-3));
  CHECK(read_dataset_number(h5, "/vz", "t0") == 0.0);
  CHECK(read_dataset_attribute(h5, "/vz", "units") == "m/s");
  CHECK(read_array(h5, "/receiver_x")[1] == Approx(250));
  CHECK(h5_has(h5, "/p"));
  CHECK(h5_has(h5, "/snapshots/vz/0"));
  // Every 499 steps of 2250: 4 snapshots, each at its step (the solver takes a single step to
  // reach an odd one).
  CHECK(h5_has(h5, "/snapshots/vz/3"));
  CHECK_FALSE(h5_has(h5, "/snapshots/vz/4"));
  CHECK(std::filesystem::exists(dir / "out" / "traces_vz.sgy"));
  CHECK(std::filesystem::exists(dir / "out" / "snapshot.png"));
  // The force along z at (0, 300 m), 1e6 N/m peak, against the analytic response (the solver's
  // own test, tests/seismic/test_elastic_fd.cpp, bounds it by 0.5 % at this dx and a small dt):
  // the experiment's units, positions and wavelet (t0, amplitude) reach the solver unchanged.
  auto w = [](double t) { return 1e6 * seismic::ricker(t - 0.1, 15); };
  for (std::size_t r = 0; r < 2; ++r) {
    const double x = r == 0 ? 176.7767 : 250, z = r == 0 ? 176.7767 : 0;
    const seismic::VelocityTraces a = seismic::elastic_line_force(3000, 1732, 2000, false, x, z, w, 0.2e-3, static_cast<int>(cols), 60);
    CAPTURE(r);
    CHECK(misfit(vz, r * cols, a.vz) < 0.005);
    if (r == 0) CHECK(misfit(vx, r * cols, a.vx) < 0.005);
  }
}

TEST_CASE("fourd wave's acoustic solver takes a volume source q in m^2/s: p = K G * dq/dt", "[apps]") {
  const auto dir = test::temp_dir("wave_acoustic");
  const std::string path = test::write_file(dir / "exp.toml", R"(
[medium]
vp = "2000 m/s"
rho = "1000 kg/m^3"
[grid]
dx = "5 m"
x_min = "0 m"
x_max = "1200 m"
z_min = "0 m"
z_max = "1000 m"
[solver]
type = "acoustic"
[[sources]]
type = "acoustic"
x = "300 m"
z = "500 m"
f0 = "15 Hz"
amplitude = 2
[receivers]
x = ["900 m"]
z = ["500 m"]
[record]
length = "0.55 s"
)");
  std::ostringstream log;
  REQUIRE(apps::run_wave(apps::load_wave(path), (dir / "out").string(), log) == 0);
  const std::string h5 = (dir / "out" / "traces.h5").string();
  const std::vector<double> p = read_array(h5, "/p");
  const double dt = read_dataset_number(h5, "/p", "dt");
  CHECK_FALSE(h5_has(h5, "/vz"));  // the acoustic solver records p only
  // (1/K) p_t = -div v + q delta gives p_tt - c^2 lap p = K dq/dt delta: p = K (G * q'), the
  // reference green2d_ricker for a unit delayed Ricker (t0 = 1.5 / f0, the default) times
  // K q0 = rho c^2 * 2. With the time dispersion removed (the default) what is left is the 4th-
  // order space scheme's dispersion, predicted from its dispersion relation (dt -> 0 in
  // seismic_reference.h); twice the prediction bounds it (at the default dt the raw traces
  // miss by about 5 %, tests/seismic/test_acoustic_fd.cpp).
  std::vector<double> ref(p.size());
  for (std::size_t n = 0; n < p.size(); ++n) ref[n] = 2 * 1000.0 * 2000 * 2000 * seismic::test::green2d_ricker(600, n * dt, 2000, 15);
  const double predicted = seismic::test::predicted_dispersion_error(600, 2000, 15, 5, 0.0);
  CAPTURE(predicted);
  CHECK(misfit(p, 0, ref) < 2 * predicted);
}

TEST_CASE("fourd wave lists every problem of an experiment with file, line, key and range, and writes nothing", "[apps]") {
  const auto dir = test::temp_dir("wave_bad");
  const std::string path = test::write_file(dir / "exp.toml", R"(
[medium]
vp = "3000 m/s"
vs = "2700 m/s"
rho = "2000 kg/m^3"
[grid]
dx = "5 m"
x_min = "0 m"
x_max = "1000 m"
z_min = "0 m"
z_max = "500 m"
[solver]
type = "elastic"
order = 5
[[sources]]
type = "acoustic"
x = "2000 m"
z = "100 m"
f0 = "15 Hz"
[receivers]
x = ["100 m", "200 m"]
z = ["0 m", "0 m", "10 m"]
[record]
length = "-1 s"
colour = "red"
)");
  const std::string msg = load_error(path);
  CHECK_THAT(msg, Contains(path + ":4 medium.vs") && Contains("sqrt(4/3)"));
  CHECK_THAT(msg, Contains("solver.order = 5") && Contains("2, 4, 6 or 8"));
  CHECK_THAT(msg, Contains("sources[0].type = \"acoustic\": the elastic solver takes"));
  CHECK_THAT(msg, Contains("sources[0] at x = 2000 m") && Contains("outside the grid"));
  CHECK_THAT(msg, Contains("receivers.z has 3 values for 2 x"));
  CHECK_THAT(msg, Contains("record.length = \"-1 s\": must be in (0, inf) s"));
  CHECK_THAT(msg, Contains("record.colour") && Contains("unknown key"));
  // A receiver beyond the last cell centre (x_max not a whole number of cells from x_min) is
  // outside the model too.
  std::string off = kElastic;
  off.replace(off.find("x_max = \"500 m\""), 15, "x_max = \"502 m\"");
  off.replace(off.find("\"250 m\"]"), 8, "\"501 m\"]");
  const std::string off_msg = load_error(test::write_file(dir / "off.toml", off));
  CHECK_THAT(off_msg, Contains("receivers[1] at x = 501 m") && Contains("x in [-500, 500] m"));
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
  // A dt above the stable limit stops before anything is written, naming the limit.
  const std::string fast = test::write_file(dir / "fast.toml", std::string(kElastic).replace(std::string(kElastic).find("0.2 ms"), 6, "2 ms"));
  std::ostringstream log;
  CHECK_THROWS_WITH(apps::run_wave(apps::load_wave(fast), (dir / "fast").string(), log),
                    Contains("largest stable dt") && Contains("P velocity 3000 m/s"));
  CHECK_FALSE(std::filesystem::exists(dir / "fast"));
}

TEST_CASE("the embedded experiments load", "[apps]") {
  for (const auto& entry : std::filesystem::directory_iterator(std::string(FOURD_SOURCE_DIR) + "/data/experiments")) {
    CAPTURE(entry.path().string());
    CHECK_NOTHROW(apps::load_wave(entry.path().string()));
  }
}

TEST_CASE("fourd wave reads a model file, VTI stiffness included, and gives the homogeneous run's traces for its isotropic c_ij", "[apps]") {
  const auto dir = test::temp_dir("wave_file");
  // A rockphys.h5-like model: /step_0/vp, vs, rho and c11, c13, c33, c55 on a 10 m grid that
  // covers the experiment's; the stiffness is the isotropic rock's.
  Grid2D g;
  g.nx = 121, g.nz = 71, g.dx = g.dz = 10, g.x0 = -600, g.z0 = 0;
  const double vp = 3000, vs = 1732, rho = 2000;
  auto field = [&](double v, const char* units) { return Field(g, units, v); };
  {
    H5Writer w((dir / "model.h5").string());
    w.write("/step_0/vp", field(vp, "m/s"));
    w.write("/step_0/vs", field(vs, "m/s"));
    w.write("/step_0/rho", field(rho, "kg/m^3"));
    w.write("/step_0/c11", field(rho * vp * vp, "Pa"));
    w.write("/step_0/c33", field(rho * vp * vp, "Pa"));
    w.write("/step_0/c13", field(rho * (vp * vp - 2 * vs * vs), "Pa"));
    w.write("/step_0/c55", field(rho * vs * vs, "Pa"));
    w.commit();
  }
  std::string text = kElastic;
  text.replace(text.find("[medium]"), text.find("[grid]") - text.find("[medium]"),
               "[medium]\nfile = \"" + (dir / "model.h5").string() + "\"\n");
  const std::string from_file = test::write_file(dir / "file.toml", text), homogeneous = test::write_file(dir / "homog.toml", kElastic);
  std::ostringstream log_a, log_b;
  apps::run_wave(apps::load_wave(from_file), (dir / "a").string(), log_a);
  apps::run_wave(apps::load_wave(homogeneous), (dir / "b").string(), log_b);
  CHECK_THAT(log_a.str(), Contains("VTI: the model file's c11"));
  const std::vector<double> a = read_array((dir / "a" / "traces.h5").string(), "/vz"), b = read_array((dir / "b" / "traces.h5").string(), "/vz");
  REQUIRE(a.size() == b.size());
  double num = 0, den = 0;
  for (std::size_t k = 0; k < a.size(); ++k) num += (a[k] - b[k]) * (a[k] - b[k]), den += b[k] * b[k];
  // Float rounding of the stiffness and the CPML's 0.1 % velocity margin only (1e-5).
  CHECK(std::sqrt(num / den) < 1e-5);
}

TEST_CASE("fourd wave picks the cheapest order and spacing for an accuracy target, and meets it", "[apps]") {
  const auto dir = test::temp_dir("wave_accuracy");
  std::string text = kElastic;
  text.replace(text.find("dx = \"5 m\"\n"), 11, "");
  text.replace(text.find("order = 4\n"), 10, "accuracy = 0.005\n");
  const std::string path = test::write_file(dir / "exp.toml", text);
  std::ostringstream log;
  REQUIRE(apps::run_wave(apps::load_wave(path), (dir / "out").string(), log) == 0);
  CHECK_THAT(log.str(), Contains("accuracy 0.005: order") && Contains("cost"));
  const std::string h5 = (dir / "out" / "traces.h5").string();
  std::size_t rows = 0, cols = 0;
  const std::vector<double> vz = read_array(h5, "/vz", &rows, &cols);
  auto w = [](double t) { return 1e6 * seismic::ricker(t - 0.1, 15); };
  // The grid it chose meets the target at the receivers (the prediction is conservative: the
  // S wave along a grid axis).
  for (std::size_t r = 0; r < 2; ++r) {
    const double x = r == 0 ? 176.7767 : 250, z = r == 0 ? 176.7767 : 0;
    const seismic::VelocityTraces a = seismic::elastic_line_force(3000, 1732, 2000, false, x, z, w, 0.2e-3, static_cast<int>(cols), 60);
    CAPTURE(r, log.str());
    CHECK(misfit(vz, r * cols, a.vz) < 0.005);
  }
  // With optimised coefficients or the time dispersion kept, which the prediction does not cover:
  // refused.
  std::string optimised = text;
  optimised.replace(optimised.find("accuracy = 0.005\n"), 17, "accuracy = 0.005\ncoefficients = \"optimised\"\ntime_dispersion = \"keep\"\n");
  const std::string msg = load_error(test::write_file(dir / "optimised.toml", optimised));
  CHECK_THAT(msg, Contains("coefficients = \"optimised\"") && Contains("time_dispersion = \"keep\""));
  // With grid.dx too: refused, naming both.
  const std::string both = test::write_file(dir / "both.toml", std::string(kElastic).replace(std::string(kElastic).find("order = 4\n"), 10, "accuracy = 0.005\n"));
  CHECK_THROWS_WITH(apps::load_wave(both), Contains("solver.accuracy is given with grid.dx or solver.order"));
}

TEST_CASE("fourd wave attenuates with qp and qs: its traces are the viscoelastic response of the solids' Q(w)", "[apps][attenuation]") {
  const auto dir = test::temp_dir("wave_q");
  std::string text = test::replace_once(kElastic, "rho = \"2000 kg/m^3\"\n", "rho = \"2000 kg/m^3\"\nqp = 40\nqs = 25\n");
  text = test::replace_once(text, "dt = \"0.2 ms\"\n", "dt = \"0.2 ms\"\nq_f_min = \"3 Hz\"\nq_f_max = \"45 Hz\"\n");
  const std::string path = test::write_file(dir / "exp.toml", text);
  std::ostringstream log;
  REQUIRE(apps::run_wave(apps::load_wave(path), (dir / "out").string(), log) == 0);
  CHECK_THAT(log.str(), Contains("attenuation: 3 standard linear solids over 3-45 Hz, velocities at 15 Hz"));
  const std::string h5 = (dir / "out" / "traces.h5").string();
  std::size_t rows = 0, cols = 0;
  const std::vector<double> vz = read_array(h5, "/vz", &rows, &cols);
  // The reference of tests/seismic/test_viscoelastic.cpp (bounded there by 0.5 % at order 8;
  // here order 4, whose elastic misfit at this dx is 0.1 %).
  const seismic::Sls sls = seismic::make_sls(3, 3, 45);
  const double tp = sls.fit(40), ts = sls.fit(25);
  const double p_r = sls.relaxed_modulus(tp, 2000, 3000, 15), mu_r = sls.relaxed_modulus(ts, 2000, 1732, 15);
  auto cp = [&](double om) { return std::sqrt(p_r * sls.modulus(tp, om) / 2000.0); };
  auto cs = [&](double om) { return std::sqrt(mu_r * sls.modulus(ts, om) / 2000.0); };
  auto w = [](double t) { return 1e6 * seismic::ricker(t - 0.1, 15); };
  const seismic::VelocityTraces a = seismic::viscoelastic_line_force(cp, cs, 2000, false, 250, 0, w, 0.2e-3, static_cast<int>(cols), 60);
  CHECK(misfit(vz, cols, a.vz) < 0.005);

  const auto bad = [&](const std::string& name, const std::string& t) { return load_error(test::write_file(dir / name, t)); };
  CHECK_THAT(bad("ac.toml", test::replace_once(text, "type = \"elastic\"", "type = \"acoustic\"")), Contains("attenuation is for the elastic solver"));
  CHECK_THAT(bad("noq.toml", test::replace_once(test::replace_once(text, "qp = 40\n", ""), "qs = 25\n", "")),
             Contains("solver.q_f_min is for attenuation"));
  CHECK_THAT(bad("neg.toml", test::replace_once(text, "qp = 40", "qp = -4")), Contains("medium.qp"));
}
