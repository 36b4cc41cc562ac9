// Tests of the 2D acoustic FD solver (seismic/acoustic_fd.h) against analytic solutions and
// the scheme's own dispersion relation. Grids are small (<= 0.4 M cells) so the file runs in
// a few seconds on two cores.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include <omp.h>

#include "core/error.h"
#include "seismic/acoustic_fd.h"
#include "seismic/acoustic_kernel.h"
#include "seismic/wavelet.h"
#include "tests/seismic/seismic_reference.h"
#include "tests/seismic/seismic_tolerances.h"

using namespace fourd;
using namespace fourd::seismic;

namespace {

// Square homogeneous model, nodes at x = i dx, z = k dx (cell centres).
AcousticModel homogeneous(int n_x, int n_z, double dx, float vp, float rho = 1000.0f) {
  AcousticModel m;
  m.grid.nx = n_x;
  m.grid.nz = n_z;
  m.grid.dx = m.grid.dz = dx;
  m.grid.x0 = 0;
  m.grid.z0 = 0;
  m.vp.assign(m.grid.size(), vp);
  m.rho.assign(m.grid.size(), rho);
  return m;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

}  // namespace

TEST_CASE("a time step above the CFL limit throws naming the largest stable dt", "[seismic]") {
  const auto model = homogeneous(20, 20, 10.0, 2000.0f);
  const double dt_max = max_stable_dt(model);
  // Eq. (4): dx / (vmax sqrt(2) (9/8 + 1/24)).
  REQUIRE(dt_max == Approx(10.0 / (2000.0 * std::sqrt(2.0) * (9.0 / 8.0 + 1.0 / 24.0))));
  AcousticOptions options;
  options.dt = 1.01 * dt_max;
  REQUIRE_THROWS_AS(AcousticSolver(model, options), NumericalError);
  REQUIRE_THROWS_WITH(AcousticSolver(model, options),
                      Catch::Contains(fmt::format("largest stable dt is {:.6g} s", dt_max)) &&
                          Catch::Contains("vmax = 2000 m/s") && Catch::Contains("dx = 10 m") &&
                          Catch::Contains(fmt::format("dt = {:.6g} s", options.dt)));
  options.dt = dt_max;  // the limit itself is allowed
  REQUIRE_NOTHROW(AcousticSolver(model, options));
}

TEST_CASE("a model with non-square cells is rejected with both spacings in the message",
          "[seismic]") {
  auto model = homogeneous(20, 20, 10.0, 2000.0f);
  model.grid.dz = 5.0;
  REQUIRE_THROWS_WITH(AcousticSolver(model, AcousticOptions{}),
                      Catch::Contains("dx = 10 m and dz = 5 m") && Catch::Contains("dx == dz"));
}

TEST_CASE("a NaN in the wavefield stops the run naming the step, the time and the cell",
          "[seismic]") {
  const auto model = homogeneous(30, 30, 10.0, 2000.0f);
  AcousticOptions options;
  options.t_max = 0.1;
  options.nan_check_interval = 1;
  AcousticSolver solver(model, options);
  // The wavelet turns NaN from the 6th half step (t = 5.5 dt) on, so the pressure of step 6
  // is the first one that holds it, in the source cell (x = 120 m, z = 70 m).
  const double dt = solver.dt();
  solver.add_point_source(120.0, 70.0, [dt](double t) {
    return t > 5.0 * dt ? std::numeric_limits<double>::quiet_NaN() : 0.0;
  });
  REQUIRE_THROWS_AS(solver.run(), NumericalError);
  AcousticSolver again(model, options);
  again.add_point_source(120.0, 70.0, [dt](double t) {
    return t > 5.0 * dt ? std::numeric_limits<double>::quiet_NaN() : 0.0;
  });
  REQUIRE_THROWS_WITH(again.run(), Catch::Contains("NaN at step 6 of") &&
                                       Catch::Contains(fmt::format("t = {:.6g} s", 6 * dt)) &&
                                       Catch::Contains("x = 120 m, z = 70 m") &&
                                       Catch::Contains("smaller dt"));
}

TEST_CASE("a point source in a homogeneous medium matches the 2D Green's function within the "
          "dispersion error the scheme predicts",
          "[seismic]") {
  // c = 2000 m/s, 15 Hz Ricker (energy up to ~40 Hz), dx = 5 m (10 points per wavelength at
  // 40 Hz), default dt = 0.9 of the CFL limit. Receiver 600 m away along x, i.e. 2.7
  // wavelengths at the peak frequency; the CPML keeps the boundaries out of the window.
  const double c = 2000, f = 15, dx = 5;
  const auto model = homogeneous(241, 201, dx, static_cast<float>(c));
  AcousticOptions options;
  options.t_max = 0.55;
  options.f_dominant = f;
  AcousticSolver solver(model, options);
  const double xs = 300, zs = 500, r = 600;
  solver.add_point_source(xs, zs, [f](double t) { return delayed_ricker(t, f); });
  solver.add_receivers({xs + r}, {zs});
  solver.run();
  const auto& rec = solver.recording();
  std::vector<double> diff, ref;
  double t_peak_fd = 0, v_peak = 0;
  for (int n = 0; n < rec.n_samples; ++n) {
    const double a = test::green2d_ricker(r, n * rec.dt, c, f);
    diff.push_back(rec.trace(0)[n] - a);
    ref.push_back(a);
    if (rec.trace(0)[n] > v_peak) {
      v_peak = rec.trace(0)[n];
      t_peak_fd = n * rec.dt;
    }
  }
  const double error = rms(diff) / rms(ref);
  const double predicted = test::predicted_dispersion_error(r, c, f, dx, rec.dt);
  CAPTURE(error, predicted, rec.dt);
  // The measured error must be the scheme's dispersion and nothing else (no amplitude, source
  // scaling or timing mistake, which would add to it): within tol::dispersion_prediction of
  // the prediction (about 5 % of amplitude here, dominated by the leapfrog time error).
  REQUIRE(error == Approx(predicted).epsilon(tol::dispersion_prediction));
  REQUIRE(error < 0.08);
  // The peak arrives at r/c plus the wavelet delay, plus the peak time of the 2D Green's
  // function convolved with w' (found from the analytic trace), within one time step.
  double t_peak_ref = 0, a_peak = 0;
  for (int n = 0; n < rec.n_samples; ++n)
    if (ref[n] > a_peak) a_peak = ref[n], t_peak_ref = n * rec.dt;
  CAPTURE(t_peak_fd, t_peak_ref);
  // (The 2D response G * w' peaks a little before r/c + delay: the 2D Green's function acts
  // as a half-integration, a phase lag of 45 degrees on w' = a -90 degree shift of w, so the
  // peak moves by about 1/8 of a period; it must stay within a quarter period.)
  REQUIRE(std::abs(t_peak_ref - (r / c + ricker_delay(f))) < 0.25 / f);
  REQUIRE(std::abs(t_peak_fd - t_peak_ref) <= rec.dt + 1e-12);
  // Peak amplitude: the analytic value within the same error budget.
  REQUIRE(v_peak == Approx(a_peak).epsilon(2 * predicted));
}

TEST_CASE("the spatial error falls at 4th order under grid refinement at a fixed small dt",
          "[seismic]") {
  // Traces at the same receiver for dx = 10, 5, 2.5 m with one dt (0.5 ms, stable on the finest
  // grid). The leapfrog error depends on dt only, so it cancels in the differences of
  // successive refinements, d(h) = u_h - u_{h/2} ~ (1 - 2^-4) C h^4, and log2 of their ratio
  // measures the spatial order. Boundaries 700 m from the source: their reflections (however
  // small) arrive after the window, which ends after the direct wave.
  const double c = 2000, f = 15, dt = 0.5e-3, r = 400;
  const double half = 700;
  std::vector<std::vector<float>> traces;
  int n_samples = 0;
  for (double dx : {10.0, 5.0, 2.5}) {
    const int n = static_cast<int>(std::lround(2 * half / dx)) + 1;
    const auto model = homogeneous(n, n, dx, static_cast<float>(c));
    AcousticOptions options;
    options.dt = dt;
    options.t_max = r / c + 2 * ricker_delay(f) + 0.05;
    options.f_dominant = f;
    AcousticSolver solver(model, options);
    solver.add_point_source(half, half, [f](double t) { return delayed_ricker(t, f); });
    solver.add_receivers({half + r}, {half});
    solver.run();
    n_samples = solver.recording().n_samples;
    traces.emplace_back(solver.recording().trace(0), solver.recording().trace(0) + n_samples);
  }
  std::vector<double> d_coarse, d_fine, fine;
  for (int n = 0; n < n_samples; ++n) {
    d_coarse.push_back(traces[0][n] - traces[1][n]);
    d_fine.push_back(traces[1][n] - traces[2][n]);
    fine.push_back(traces[2][n]);
  }
  const double order = std::log2(rms(d_coarse) / rms(d_fine));
  CAPTURE(order, rms(d_coarse) / rms(fine), rms(d_fine) / rms(fine));
  REQUIRE(order == Approx(4.0).margin(tol::convergence_order));
}

TEST_CASE("the CPML absorbs the outgoing wave: little energy is left in the model after it has "
          "passed",
          "[seismic]") {
  // 1 km square, source in the middle; by t = 0.9 s the wavefront (and the 0.2 s wavelet
  // behind it) has crossed the farthest corner (707 m / 2000 m/s + 0.2 s = 0.55 s) and
  // 0.35 s more have passed. What is left is what the layers reflected.
  const double c = 2000, f = 15;
  const auto model = homogeneous(101, 101, 10.0, static_cast<float>(c));
  AcousticOptions options;
  options.t_max = 0.9;
  options.f_dominant = f;
  AcousticSolver solver(model, options);
  solver.add_point_source(500, 500, [f](double t) { return delayed_ricker(t, f); });
  double e_max = 0;
  while (solver.step_index() < solver.n_steps()) {
    solver.step();
    e_max = std::max(e_max, solver.energy());
  }
  const double remaining = solver.energy() / e_max;
  CAPTURE(remaining);
  REQUIRE(remaining < tol::cpml_energy_left);
}

TEST_CASE("a receiver near the CPML sees a boundary reflection below 1 % of the direct wave",
          "[seismic]") {
  // Receiver 100 m from the right edge of a small model, source 400 m left of it. The
  // reference is the same geometry in a model 1.2 km wider on every side, whose boundary
  // reflections arrive after the window; the difference is the small model's reflection.
  const double c = 2000, f = 15, dx = 10;
  auto trace = [&](int pad_cells, int n_pml) {
    const auto model = homogeneous(61 + 2 * pad_cells, 41 + 2 * pad_cells, dx,
                                   static_cast<float>(c));
    AcousticOptions options;
    options.t_max = 0.6;
    options.f_dominant = f;
    options.n_pml = n_pml;
    AcousticSolver solver(model, options);
    const double x0 = pad_cells * dx, z0 = pad_cells * dx;
    solver.add_point_source(x0 + 100, z0 + 200, [f](double t) { return delayed_ricker(t, f); });
    solver.add_receivers({x0 + 500}, {z0 + 200});
    solver.run();
    return std::vector<float>(solver.recording().trace(0),
                              solver.recording().trace(0) + solver.recording().n_samples);
  };
  const auto reference = trace(120, 20);
  double direct = 0;
  for (float v : reference) direct = std::max(direct, std::abs(static_cast<double>(v)));
  auto reflection = [&](const std::vector<float>& small) {
    double m = 0;
    for (std::size_t n = 0; n < small.size(); ++n)
      m = std::max(m, std::abs(static_cast<double>(small[n]) - reference[n]));
    return m / direct;
  };
  const double with_cpml = reflection(trace(0, 20));
  const double rigid = reflection(trace(0, 0));  // p = 0 edges: the test can see reflections
  CAPTURE(with_cpml, rigid);
  REQUIRE(with_cpml < tol::cpml_reflection);
  REQUIRE(rigid > 0.3);
}

TEST_CASE("the free surface reflects with reversed polarity, as an image source of opposite "
          "sign",
          "[seismic]") {
  // Free surface at z = z0 - dz/2 = 0. Source at 202.5 m depth (a cell centre), receiver at
  // the same depth 300 m away: direct path 300 m, surface ghost path from the image source at
  // -202.5 m, hypot(300, 405) = 504 m. The analytic trace is G(300) - G(504). The coefficient
  // of the ghost, fitted by least squares to the FD trace minus the analytic direct wave over
  // the ghost's window, is the free surface's reflection coefficient: -1.
  const double c = 2000, f = 15, dx = 5;
  auto model = homogeneous(181, 121, dx, static_cast<float>(c));
  model.grid.z0 = dx / 2;
  const double xs = 150, zs = 200 + dx / 2, offset = 300;
  const double r_ghost = std::hypot(offset, 2 * zs);
  double dt = 0;
  auto ghost_coefficient = [&](bool free_surface, double* trace_error) {
    AcousticOptions options;
    options.t_max = 0.6;
    options.f_dominant = f;
    options.free_surface = free_surface;
    AcousticSolver solver(model, options);
    dt = solver.dt();
    solver.add_point_source(xs, zs, [f](double t) { return delayed_ricker(t, f); });
    solver.add_receivers({xs + offset}, {zs});
    solver.run();
    const auto& rec = solver.recording();
    double num = 0, den = 0;
    std::vector<double> diff, ref;
    const double t_ghost = r_ghost / c;
    for (int n = 0; n < rec.n_samples; ++n) {
      const double t = n * rec.dt;
      const double direct = test::green2d_ricker(offset, t, c, f);
      const double ghost = test::green2d_ricker(r_ghost, t, c, f);
      if (t > t_ghost && t < t_ghost + 2 * ricker_delay(f) + 0.02) {
        num += (rec.trace(0)[n] - direct) * ghost;
        den += ghost * ghost;
      }
      diff.push_back(rec.trace(0)[n] - (direct - ghost));
      ref.push_back(direct - ghost);
    }
    if (trace_error) *trace_error = rms(diff) / rms(ref);
    return num / den;
  };
  double trace_error = 0;
  const double with_surface = ghost_coefficient(true, &trace_error);
  const double without = ghost_coefficient(false, nullptr);
  // Dispersion error bound: that of the longer (ghost) path applies to both events.
  const double predicted = test::predicted_dispersion_error(r_ghost, c, f, dx, dt);
  CAPTURE(with_surface, without, trace_error, predicted);
  REQUIRE(with_surface == Approx(-1.0).margin(tol::free_surface_coefficient));
  REQUIRE(std::abs(without) < tol::cpml_reflection);
  // The whole trace matches the image-source solution to the dispersion error: a surface
  // misplaced by a quarter cell would double the error (measured when writing this test).
  REQUIRE(trace_error < (1 + tol::dispersion_prediction) * predicted);
}

TEST_CASE("the progress callback is called once per advance (two steps) with the step reached and the total", "[seismic]") {
  const auto model = homogeneous(10, 10, 10.0, 2000.0f);
  AcousticOptions options;
  options.t_max = 0.02;
  AcousticSolver solver(model, options);
  long calls = 0, last = 0, total = 0;
  bool by_two = true;
  solver.run([&](long step, long n_steps) {
    ++calls;
    by_two = by_two && (step - last == 2 || (step == n_steps && step - last == 1));
    last = step;
    total = n_steps;
  });
  CHECK(by_two);
  REQUIRE(calls == (solver.n_steps() + 1) / 2);
  REQUIRE(last == solver.n_steps());
  REQUIRE(total == solver.n_steps());
}

TEST_CASE("the fused acoustic sweep gives the two-sweep update bit for bit, on 1 and 2 threads, with and without a free surface",
          "[seismic]") {
  // A grid above the threading threshold (acoustic_kernel.h), random fields and coefficients,
  // CPML strips on every side with random memory variables: update_fused must equal
  // update_velocity, the velocity mirror, update_pressure exactly (same operations per row).
  namespace k = seismic::kernel;
  for (const k::Layout L : {k::Layout(700, 620), k::Layout(5000, 90), k::Layout(40000, 10)}) {
  CAPTURE(L.nx, L.nz);
  REQUIRE(static_cast<long>(L.nx) * L.nz >= k::min_cells_for_threads);
  std::mt19937 gen(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), pos(0.01f, 0.2f);
  auto field = [&](auto& d) {
    std::vector<float> f(L.size(), 0.0f);
    for (int kk = 0; kk < L.nz; ++kk)
      for (int i = 0; i < L.nx; ++i) f[L.at(kk, i)] = d(gen);
    return f;
  };
  const std::vector<float> p0 = field(u), vx0 = field(u), vz0 = field(u), cbx = field(pos), cbz = field(pos), ck = field(pos);
  k::Cpml cp0;
  cp0.n_left = cp0.n_right = cp0.n_top = cp0.n_bottom = 20;
  for (auto* v : {&cp0.ax_int, &cp0.bx_int, &cp0.ax_half, &cp0.bx_half, &cp0.az_int, &cp0.bz_int, &cp0.az_half, &cp0.bz_half}) {
    v->resize(40);
    for (float& x : *v) x = pos(gen);
  }
  for (auto* v : {&cp0.psi_dpdx, &cp0.psi_dvxdx}) v->resize(static_cast<std::size_t>(L.nz) * 40);
  for (auto* v : {&cp0.psi_dpdz, &cp0.psi_dvzdz}) v->resize(static_cast<std::size_t>(40) * L.nx);
  for (auto* v : {&cp0.psi_dpdx, &cp0.psi_dvxdx, &cp0.psi_dpdz, &cp0.psi_dvzdz})
    for (float& x : *v) x = u(gen);
  // The fields and every CPML memory equal, bit for bit.
  auto same_state = [](const std::vector<float>& pa, const std::vector<float>& vxa, const std::vector<float>& vza, const k::Cpml& ca,
                       const std::vector<float>& pb, const std::vector<float>& vxb, const std::vector<float>& vzb, const k::Cpml& cb) {
    CHECK(pa == pb);
    CHECK(vxa == vxb);
    CHECK(vza == vzb);
    CHECK(ca.psi_dvxdx == cb.psi_dvxdx);
    CHECK(ca.psi_dpdx == cb.psi_dpdx);
    CHECK(ca.psi_dvzdz == cb.psi_dvzdz);
    CHECK(ca.psi_dpdz == cb.psi_dpdz);
  };
  const int threads_before = omp_get_max_threads();
  // 3 threads: uneven blocks; 90 and 10 rows: blocks of a few rows, and (10 < 4 x 3) the
  // unsplit path.
  for (int threads : {1, 2, 3})
    for (bool fs : {false, true}) {
      CAPTURE(threads, fs);
      omp_set_num_threads(threads);
      std::vector<float> pa = p0, vxa = vx0, vza = vz0, pb = p0, vxb = vx0, vzb = vz0;
      k::Cpml ca = cp0, cb = cp0;
      if (fs) ca.n_top = cb.n_top = 0;
      for (int step = 0; step < 3; ++step) {
        k::update_velocity(L, pa.data(), vxa.data(), vza.data(), cbx.data(), cbz.data(), ca, fs ? -1 : 0);
        if (fs) k::mirror_velocity_free_surface(L, vza.data());
        k::update_pressure(L, pa.data(), vxa.data(), vza.data(), ck.data(), ca);
        k::update_fused(L, pb.data(), vxb.data(), vzb.data(), cbx.data(), cbz.data(), ck.data(), cb, fs);
        if (fs) k::mirror_pressure_free_surface(L, pa.data()), k::mirror_pressure_free_surface(L, pb.data());
      }
      same_state(pa, vxa, vza, ca, pb, vxb, vzb, cb);
      // Two steps in one sweep against two fused steps, with a first-step hook that adds a
      // source to every row (two cells) and reads a receiver cell of it: the same fields, CPML
      // memories and receiver values, bit for bit.
      std::vector<float> pc = p0, vxc = vx0, vzc = vz0, pd = p0, vxd = vx0, vzd = vz0;
      k::Cpml cc = cp0, cd = cp0;
      if (fs) cc.n_top = cd.n_top = 0;
      auto source = [&](std::vector<float>& pp, int row) {
        pp[L.at(row, row % L.nx)] += 0.25f;
        pp[L.at(row, (7 * row + 3) % L.nx)] -= 0.125f;
      };
      std::vector<float> seen_c(L.nz), seen_d(L.nz);
      for (int pair = 0; pair < 2; ++pair) {
        k::update_fused(L, pc.data(), vxc.data(), vzc.data(), cbx.data(), cbz.data(), ck.data(), cc, fs);
        for (int row = 0; row < L.nz; ++row) source(pc, row), seen_c[row] = pc[L.at(row, (3 * row) % L.nx)];
        if (fs) k::mirror_pressure_free_surface(L, pc.data());
        k::update_fused(L, pc.data(), vxc.data(), vzc.data(), cbx.data(), cbz.data(), ck.data(), cc, fs);
        if (fs) k::mirror_pressure_free_surface(L, pc.data());
        std::vector<int> calls(L.nz, 0);
        k::update_fused_two(L, pd.data(), vxd.data(), vzd.data(), cbx.data(), cbz.data(), ck.data(), cd, fs, [&](int row) {
          ++calls[row];
          source(pd, row), seen_d[row] = pd[L.at(row, (3 * row) % L.nx)];
        });
        if (fs) k::mirror_pressure_free_surface(L, pd.data());
        CHECK(std::all_of(calls.begin(), calls.end(), [](int c) { return c == 1; }));
        CHECK(seen_c == seen_d);
      }
      same_state(pc, vxc, vzc, cc, pd, vxd, vzd, cd);
    }
  omp_set_num_threads(threads_before);
  }
}

TEST_CASE("the acoustic solver's two-step advance records what step() does, bit for bit", "[seismic]") {
  // A layered model above the threading threshold with a free surface and without, a point
  // source, a distributed source reaching into the side layers, receivers at the surface and at
  // depth, an odd number of steps (the last advance one step): run() (two steps per sweep)
  // against step() alone, 1 and 2 threads.
  AcousticModel model;
  model.grid = Grid2D{660, 600, 0.0, 5.0, 0.0, 5.0, VerticalAxis::depth};
  model.vp.assign(model.grid.size(), 2000.0f);
  model.rho.assign(model.grid.size(), 2100.0f);
  for (int kk = 300; kk < model.grid.nz; ++kk)
    for (int i = 0; i < model.grid.nx; ++i) model.vp[model.grid.index(kk, i)] = 2800.0f, model.rho[model.grid.index(kk, i)] = 2300.0f;
  std::vector<float> reflector(model.grid.size(), 0.0f);
  for (int i = 0; i < model.grid.nx; ++i) reflector[model.grid.index(300, i)] = 1e3f;
  const int threads_before = omp_get_max_threads();
  for (bool fs : {false, true})
    for (int threads : {1, 2}) {
      CAPTURE(fs, threads);
      omp_set_num_threads(threads);
      AcousticOptions o;
      o.free_surface = fs;
      o.t_max = 0.1;
      std::vector<Recording> rec;
      std::vector<std::vector<float>> fields;
      for (bool paired : {false, true}) {
        AcousticSolver s(model, o);
        s.add_point_source(1000, 400, [](double t) { return delayed_ricker(t, 25.0); });
        s.add_distributed_source(reflector, [](double t) { return delayed_ricker(t, 30.0); }, AcousticSolver::SourceEdges::extend_sideways);
        s.add_receivers({500, 1500, 3000, 1234.5}, {0, 0, 1000, 777.7});
        REQUIRE(s.n_steps() % 2 == 1);
        if (paired)
          s.run();
        else
          while (s.step_index() < s.n_steps()) s.step();
        rec.push_back(s.recording());
        fields.push_back(s.pressure().data);
      }
      CHECK(rec[0].samples == rec[1].samples);
      CHECK(fields[0] == fields[1]);
    }
  omp_set_num_threads(threads_before);
}
