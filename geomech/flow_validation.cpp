// Validation cases of the pipe network (geomech/flow_network.h; thesis §4.7.3).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include <gsl/gsl_sf_expint.h>

#include "geomech/flow_network.h"
#include "geomech/mesh.h"
#include "geomech/structured_mesh.h"
#include "core/error.h"
#include "geomech/validation.h"

namespace fourd::geomech {

namespace {

constexpr double kPi = 3.14159265358979323846;

// (4.33): the bar 0 <= x <= L at P_R, its left end raised to P_L at t = 0, D = k / (Phi mu c_f).
double bar_pressure(double x, double t, double L, double PL, double PR, double D) {
  double s = 0;
  for (int n = 1; n <= 400; ++n) {
    const double e = std::exp(-n * n * kPi * kPi / (L * L) * D * t);
    if (e < 1e-18) break;
    s += e * std::sin(n * kPi * x / L) / n;
  }
  return PL + (PR - PL) * (x / L + 2 / kPi * s);
}

struct BarRun {
  std::size_t domains = 0;
  long negative = 0;
  double dt_stable = 0;
  double rms[2] = {0, 0}, worst[2] = {0, 0};  // at 100 s and 400 s, relative to P_L
  std::vector<double> x, p100, p400;          // the domains' x and pressures, for the plot
};

// The thesis's bar: L = 100 m, P_L = 1 MPa, P_R = P_0 = 0, Phi = 1, c_f = 1 / Pa, mu = 1000 cP,
// k = 1 m^2 (D = 1 m^2/s), 10 m high, no flow through the top and bottom; implicit steps of dt.
BarRun bar(const TriMesh& mesh, double dt, bool explicit_steps) {
  const double L = 100, PL = 1e6, D = 1;
  std::vector<FlowProperties> prop(mesh.triangles.size(), FlowProperties{1, 1, 0, 1, 1, 1});
  PipeNetwork net(mesh, prop, [&](double x, double) -> std::optional<double> {
    if (x < 1e-9 * L) return PL;
    if (x > L * (1 - 1e-9)) return 0.0;
    return std::nullopt;
  });
  BarRun out;
  out.domains = net.n_domains();
  out.negative = net.negative_permeabilities();
  out.dt_stable = net.stable_timestep();
  std::vector<double> p(net.n_domains(), 0.0);
  double t = 0;
  const double step = explicit_steps ? std::min(dt, net.stable_timestep()) : dt;
  int k = 0;
  for (double t_end : {100.0, 400.0}) {
    while (t < t_end - 1e-9) {
      const double h = std::min(step, t_end - t);
      if (explicit_steps) net.step_explicit(p, h);
      else net.step_implicit(p, h);
      t += h;
    }
    double ss = 0, worst = 0;
    for (std::size_t d = 0; d < p.size(); ++d) {
      // a domain's circumcentre beyond the bar's end (an obtuse angle at the boundary) is
      // compared at the end
      const double x = std::clamp(net.centres()[d][0], 0.0, L);
      const double e = (p[d] - bar_pressure(x, t, L, PL, 0, D)) / PL;
      ss += e * e;
      worst = std::max(worst, std::fabs(e));
    }
    out.rms[k] = std::sqrt(ss / static_cast<double>(p.size()));
    out.worst[k] = worst;
    (k == 0 ? out.p100 : out.p400) = p;
    ++k;
  }
  for (const Point2& c : net.centres()) out.x.push_back(c[0]);
  return out;
}

TriMesh random_bar(double h) {
  SectionGeometry g;
  g.width = 100;
  g.depth = 10;
  // one horizon at mid-height (the mesher needs a feature to fragment; both layers alike)
  g.horizons = {{{0.0, 5.0}, {100.0, 5.0}}};
  g.layer_material = {0, 0};
  MeshOptions o;
  o.size_background = o.size_reservoir = h;
  o.growth = 1.2;
  return mesh_section(g, o);
}

}  // namespace

// Thesis §4.7.3, (4.33), Figs 4.19-4.20: the bar on a uniform and on a random mesh at 100 s and
// 400 s, refined twice; implicit steps of 0.05 s (backward Euler's own error: 0.25 s steps gave
// an rms 1e-4 of P_L larger on the finest meshes, 0.05 s about 2e-5), and the explicit scheme at
// its computed stability limit on the finest random mesh. Tolerances: the rms at h = 1.25 m
// at most 4e-4 of P_L (second order from 3e-3 at 5 m predicts 1.9e-4; twice that); the uniform
// mesh is the five-point finite-volume scheme, second order (+-0.3).
validation::Result flow_bar_4_33() {
  using validation::Compare;
  validation::Result res;
  const std::vector<double> sizes = {5, 2.5, 1.25};
  std::vector<BarRun> uni, ran;
  for (double h : sizes) {
    uni.push_back(bar(structured_mesh(0, 0, 100, 10, static_cast<int>(std::lround(100 / h)), static_cast<int>(std::lround(10 / h))),
                      0.05, false));
    ran.push_back(bar(random_bar(h), 0.05, false));
  }
  validation::Table t{"the bar (4.33): rms and largest |P - P_exact| / P_L over the domains",
                      {"mesh", "h m", "domains", "negative k", "rms 100 s", "max 100 s", "rms 400 s", "max 400 s"},
                      {}};
  auto row = [&](const char* what, double h, const BarRun& b) {
    t.rows.push_back({what, fmt::format("{:g}", h), fmt::format("{}", b.domains), fmt::format("{}", b.negative),
                      fmt::format("{:.2e}", b.rms[0]), fmt::format("{:.2e}", b.worst[0]), fmt::format("{:.2e}", b.rms[1]),
                      fmt::format("{:.2e}", b.worst[1])});
  };
  for (std::size_t k = 0; k < sizes.size(); ++k) row("uniform", sizes[k], uni[k]);
  for (std::size_t k = 0; k < sizes.size(); ++k) row("random", sizes[k], ran[k]);
  res.tables.push_back(t);
  // the uniform mesh is the five-point finite-volume scheme: second order in h
  const double order_uni = std::log2(uni[1].rms[0] / uni[2].rms[0]);
  const double order_ran = std::log2(ran[1].rms[0] / ran[2].rms[0]);
  res.figures.push_back({"uniform mesh, h = 1.25 m: rms error at 100 s / P_L", uni[2].rms[0], 0.0, 4e-4, Compare::at_most, "1"});
  res.figures.push_back({"uniform mesh, h = 1.25 m: rms error at 400 s / P_L", uni[2].rms[1], 0.0, 4e-4, Compare::at_most, "1"});
  res.figures.push_back({"uniform mesh: order of the rms error at 100 s in h (2.5 -> 1.25 m)", order_uni, 2.0, 0.3, Compare::absolute, "1"});
  res.figures.push_back({"random mesh, h = 1.25 m: rms error at 100 s / P_L", ran[2].rms[0], 0.0, 4e-4, Compare::at_most, "1"});
  res.figures.push_back({"random mesh, h = 1.25 m: rms error at 400 s / P_L", ran[2].rms[1], 0.0, 4e-4, Compare::at_most, "1"});
  // Gmsh's random meshes are not nested (their quality changes with h): a wider band
  res.figures.push_back({"random mesh: order of the rms error at 100 s in h (2.5 -> 1.25 m)", order_ran, 2.0, 0.5, Compare::absolute, "1"});
  // explicit at the stability limit against implicit, the finest random mesh
  const BarRun ex = bar(random_bar(1.25), 1e9, true);
  res.figures.push_back({"random mesh, h = 1.25 m: explicit (at the computed limit) rms error at 400 s / P_L", ex.rms[1], 0.0, 4e-4,
                         Compare::at_most, "1"});
  res.notes.push_back(fmt::format("explicit limit on the finest random mesh {:.3g} s ({} domains, {} negative sub-pipe "
                                  "permeabilities clamped); on the finest uniform mesh {:.3g} s",
                                  ex.dt_stable, ex.domains, ex.negative, uni[2].dt_stable));
  validation::Plot plot{"pressure", "The bar (4.33): pressure along x at 100 s and 400 s (Fig 4.20)", "x (m)", "P (MPa)", {}};
  for (double tt : {100.0, 400.0}) {
    validation::Plot::Curve c{fmt::format("(4.33) at {:g} s", tt), {}, {}};
    for (int i = 0; i <= 200; ++i) {
      c.x.push_back(0.5 * i);
      c.y.push_back(bar_pressure(0.5 * i, tt, 100, 1e6, 0, 1) * 1e-6);
    }
    plot.curves.push_back(c);
  }
  auto scatter = [&](const BarRun& b, const char* label) {
    for (int k = 0; k < 2; ++k) {
      std::vector<std::pair<double, double>> pts;
      for (std::size_t d = 0; d < b.x.size(); ++d) pts.push_back({b.x[d], (k == 0 ? b.p100 : b.p400)[d] * 1e-6});
      std::sort(pts.begin(), pts.end());
      validation::Plot::Curve c{fmt::format("{} mesh, h = 2.5 m, {} s", label, k == 0 ? 100 : 400), {}, {}};
      for (std::size_t q = 0; q < pts.size(); q += 7) c.x.push_back(pts[q].first), c.y.push_back(pts[q].second);
      plot.curves.push_back(c);
    }
  };
  scatter(uni[1], "uniform");
  scatter(ran[1], "random");
  res.plots.push_back(plot);
  return res;
}

// A well perpendicular to the section at constant rate against the 2D line source (issue 13):
// dp = (Q mu / (4 pi k)) E1(r^2 / (4 D t)), D = k / (mu Phi c_t). A 2 x 2 km box (no flow out:
// the pressure has not reached it, E1 < 2e-3 at 1 km after a day), k = 100 mD, mu = 1 cP,
// Phi = 0.2, c_t = 1 / GPa (D = 0.5 m^2/s), Q = 1e-4 m^2/s; Gmsh's mesh of 5 m within 150 m of
// the well growing by 1.15 to 100 m; implicit steps of 60 s. Compared at 50, 100, 200 and 400 m
// (the mean over the domains within 2 % of each radius) after 6 h and 1 day.
validation::Result flow_line_source() {
  using validation::Compare;
  const double k = 1e-13, mu = 1e-3, phi = 0.2, ct = 1e-9, Q = 1e-4, xw = 1000, zw = 1000;
  const double D = k / (mu * phi * ct);
  SectionGeometry g;
  g.width = g.depth = 2000;
  g.layer_material = {0};
  g.reservoirs = {Polygon{{{xw - 150, zw - 150}, {xw + 150, zw - 150}, {xw + 150, zw + 150}, {xw - 150, zw + 150}}}};
  g.reservoir_material = {0};
  MeshOptions o;
  o.size_reservoir = 5;
  o.size_background = 100;
  o.growth = 1.15;
  const TriMesh mesh = mesh_section(g, o);
  PipeNetwork net(mesh, std::vector<FlowProperties>(mesh.triangles.size(), FlowProperties{k, k, 0, phi, mu, ct}), nullptr);
  const int well = net.domain_at(xw, zw);
  if (well < 0) throw NumericalError("flow.line_source: the well lies in no triangle of the mesh");
  // the source acts at its domain's centre (2.7 m from the well here): radii from there (from
  // the well itself the offset alone gives an rms of 3 % at 50 m, (delta / r) |d ln dp / d ln r|
  // / sqrt2)
  const double xs = net.centres()[static_cast<std::size_t>(well)][0], zs = net.centres()[static_cast<std::size_t>(well)][1];
  std::vector<double> source(net.n_domains(), 0.0), p(net.n_domains(), 0.0);
  source[static_cast<std::size_t>(well)] = Q;
  const double amplitude = Q * mu / (4 * kPi * k);
  validation::Result res;
  validation::Table t{"line source: the network's dp against (Q mu / 4 pi k) E1(r^2 / 4 D t), domain by domain",
                      {"t", "r m", "domains", "E1 at r kPa", "mean error", "rms error"},
                      {}};
  validation::Plot plot{"line_source", "A well at constant rate: dp against r (the line source)", "r (m)", "dp (kPa)", {}};
  double worst = 0;
  double t_now = 0;
  for (double t_end : {6 * 3600.0, 86400.0}) {
    while (t_now < t_end - 1e-6) {
      net.step_implicit(p, 60, &source);
      t_now += 60;
    }
    validation::Plot::Curve num{fmt::format("network, {:g} h", t_end / 3600), {}, {}}, ref{fmt::format("E1, {:g} h", t_end / 3600), {}, {}};
    for (double r = 10; r <= 600; r *= 1.2) {
      ref.x.push_back(r);
      ref.y.push_back(amplitude * gsl_sf_expint_E1(r * r / (4 * D * t_end)) * 1e-3);
    }
    for (std::size_t d = 0; d < p.size(); d += 3) {
      const double r = std::hypot(net.centres()[d][0] - xs, net.centres()[d][1] - zs);
      if (r > 10 && r < 600 && std::fabs(net.centres()[d][1] - zs) < 20 && net.centres()[d][0] > xs) num.x.push_back(r), num.y.push_back(p[d] * 1e-3);
    }
    plot.curves.push_back(ref);
    plot.curves.push_back(num);
    for (double r : {50.0, 100.0, 200.0, 400.0}) {
      // every domain within 2 % of r against E1 at its own radius: the mean (bias) and the rms
      // of the relative errors (the rms is the figure: angular errors do not cancel in it)
      double sum = 0, ss = 0;
      long n = 0;
      for (std::size_t d = 0; d < p.size(); ++d) {
        const double rd = std::hypot(net.centres()[d][0] - xs, net.centres()[d][1] - zs);
        if (std::fabs(rd / r - 1) >= 0.02) continue;
        const double e = p[d] / (amplitude * gsl_sf_expint_E1(rd * rd / (4 * D * t_end))) - 1;
        sum += e, ss += e * e, ++n;
      }
      if (n < 8) throw NumericalError(fmt::format("flow.line_source: {} domains within 2 % of r = {:g} m: too few to compare", n, r));
      const double bias = sum / static_cast<double>(n), rms = std::sqrt(ss / static_cast<double>(n));
      // the figure within 1.5 diffusion lengths sqrt(4 D t) (at 6 h, 400 m is 1.9 of them out,
      // where dp is 0.2 % of its value at 50 m, E1's exponential tail, which the 35 m cells there
      // resolve poorly: in the table, not the figure)
      if (r <= 1.5 * std::sqrt(4 * D * t_end)) worst = std::max(worst, rms);
      const double exact = amplitude * gsl_sf_expint_E1(r * r / (4 * D * t_end));
      t.rows.push_back({fmt::format("{:g} h", t_end / 3600), fmt::format("{:g}", r), fmt::format("{}", n),
                        fmt::format("{:.3f}", exact * 1e-3), fmt::format("{:+.2f} %", 100 * bias), fmt::format("{:.2f} %", 100 * rms)});
    }
  }
  res.tables.push_back(t);
  res.plots.push_back(plot);
  // 5 m domains within 150 m (the radii 50 and 100 m 10 and 20 cells out), then growing to
  // ~40 m at 400 m: the outer mesh's coarseness dominates at the larger radii and later times
  // (the error grows from 6 h to a day as the front crosses it); within 2 %
  res.figures.push_back({"largest rms |dp / E1 - 1| over the domains at 50-400 m within 1.5 sqrt(4 D t), 6 h and 1 day", worst, 0.0,
                         0.02, Compare::at_most, "1"});
  res.notes.push_back(fmt::format("{} domains, {} clamped; the well's domain at ({:.1f}, {:.1f}) m", net.n_domains(),
                                  net.negative_permeabilities(), net.centres()[static_cast<std::size_t>(well)][0],
                                  net.centres()[static_cast<std::size_t>(well)][1]));
  return res;
}

}  // namespace fourd::geomech
