#include "geomech/validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <tuple>

#include "core/error.h"
#include "geomech/engine.h"
#include "geomech/geertsma.h"
#include "geomech/geertsma3d.h"
#include "geomech/regime.h"
#include "geomech/relax.h"

namespace fourd::geomech {

using validation::Compare;
using validation::Figure;
using validation::Result;
using validation::Table;
using validation::Plot;

namespace {

// A cell-centred reporting grid with an odd number of columns, so that the middle column
// sits at x = width / 2 (the symmetry axis of the cases below).
Grid2D grid_of(double width, double depth, int nx, int nz) {
  Grid2D g;
  g.nx = nx | 1;
  g.nz = nz;
  g.dx = width / g.nx;
  g.dz = depth / g.nz;
  g.x0 = 0.5 * g.dx;
  g.z0 = 0.5 * g.dz;
  return g;
}

Polygon rect(double x0, double x1, double z0, double z1) { return Polygon{{{x0, z0}, {x1, z0}, {x1, z1}, {x0, z1}}}; }

// Maxima that propagate NaN (std::max(m, NaN) would skip it and let a figure pass).
double nan_max(double m, double v) { return std::isnan(m) || std::isnan(v) ? NAN : std::max(m, v); }

double max_abs(const std::vector<double>& a) {
  double m = 0;
  for (double v : a) m = nan_max(m, std::abs(v));
  return m;
}

// max |a - b|; NaN when the sizes differ (the two runs must share one mesh).
double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return NAN;
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = nan_max(m, std::abs(a[i] - b[i]));
  return m;
}

// max |a - b| / max |b| over the entries where the reference b is defined (profiles are NaN
// off the reservoir); NaN when a is not finite where b is, or the sizes differ.
double profile_error(const Profile& a, const Profile& b) {
  if (a.values.size() != b.values.size()) return NAN;
  double num = 0, den = 0;
  for (std::size_t i = 0; i < b.values.size(); ++i) {
    if (!std::isfinite(b.values[i])) continue;
    num = nan_max(num, std::abs(a.values[i] - b.values[i]));
    den = std::max(den, std::abs(b.values[i]));
  }
  return den > 0 ? num / den : NAN;
}

// Least-squares slope of log(y) against log(x).
double log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::string sci(double v) { return fmt::format("{:.3e}", v); }

}  // namespace

GeomechInputs section_4_3_inputs() {
  GeomechInputs in;
  in.grid = grid_of(12000, 5000, 48, 20);
  in.geometry.width = 12000;
  in.geometry.depth = 5000;
  in.geometry.layer_material = {0};
  in.geometry.reservoirs = {rect(5000, 7000, 2500, 2700)};
  in.geometry.reservoir_material = {1};
  in.compartment_names = {"reservoir"};
  in.materials = {{"rock", 10e9, 0.25, 1.0, 2200}, {"reservoir", 10e9, 0.25, 1.0, 2200}};
  in.dp = {{-2e6}};
  in.sw = {std::nullopt};
  in.mesh.size_background = 500;
  in.mesh.size_reservoir = 50;
  in.mesh.growth = 1.3;
  return in;
}

namespace {

// ---- The thesis's Table 2.1 setting (data/scenes/table21.toml): a 4000 m x 500 m reservoir, top at
// 2000 m, E = 30 GPa, nu = 0.14, alpha = 1, depleted by 10 MPa, centred in a box
// width x depth. Mesh: size_reservoir h, background 10 h, growth 1 + 0.3 h / 100 m, so that
// halving h halves the whole size field h(d) = h + (g - 1) d (a uniform refinement).
GeomechInputs table_2_1(double width, double depth, double h) {
  GeomechInputs in;
  const double xc = 0.5 * width;
  // 100 m columns (at most 401) and 250 m rows (at most 80): the figures are surface and
  // reservoir-top profiles; large boxes need no fine grid at depth.
  in.grid = grid_of(width, depth, std::min(401, static_cast<int>(std::lround(width / 100.0))),
                    std::min(80, static_cast<int>(depth / 250.0)));
  in.geometry.width = width;
  in.geometry.depth = depth;
  in.geometry.layer_material = {0};
  in.geometry.reservoirs = {rect(xc - 2000, xc + 2000, 2000, 2500)};
  in.geometry.reservoir_material = {1};
  in.compartment_names = {"reservoir"};
  in.materials = {{"rock", 30e9, 0.14, 1.0, 2000}, {"chalk", 30e9, 0.14, 1.0, 2000}};
  in.dp = {{-10e6}};
  in.sw = {std::nullopt};
  in.mesh.size_reservoir = h;
  in.mesh.size_background = 10 * h;
  in.mesh.growth = 1.0 + 0.3 * h / 100.0;
  in.mesh.max_triangles = 2'000'000;
  in.solver = StaticSolver::fem;
  return in;
}

// Geertsma's half-plane displacement on the box boundary, the far field of case b.
void prescribe_geertsma(GeomechInputs& in) {
  const MechanicalMaterial& m = in.materials[0];
  const auto engine = std::make_shared<GeertsmaEngine>(ElasticHalfPlane{m.E, m.nu, m.biot}, in.geometry.reservoirs[0]);
  const std::vector<std::vector<double>> dp = in.dp;
  in.boundary_displacement = [engine, dp](std::size_t k, double x, double z) {
    const ReservoirResponse r = engine->at(x, z, dp.at(k - 1).at(0));
    return std::array<double, 2>{r.ux, r.uz};
  };
}

Result explicit_vs_fem() {
  Result res;
  GeomechInputs in = section_4_3_inputs();
  in.solver = StaticSolver::fem;
  const GeomechState fem = run_engine("mdem", in);
  in.solver = StaticSolver::explicit_dem;
  in.explicit_start = ExplicitStart::previous;  // the cycle does all the work
  const GeomechState ex = run_engine("mdem", in);
  if (fem.mesh->mesh.nodes != ex.mesh->mesh.nodes) throw NumericalError("mdem.explicit_vs_fem: the two runs meshed differently");
  const MeshStep& f = fem.mesh->steps[1];
  const MeshStep& e = ex.mesh->steps[1];
  const double scale = std::max(max_abs(f.node_ux), max_abs(f.node_uz));
  // Issue 6, point 6a: relative 1e-3 in displacement (max-norm error over the FEM's max-norm).
  res.figures.push_back({"node uz, max |explicit - FEM| / max |u_FEM|", max_diff(e.node_uz, f.node_uz) / scale, 0,
                         1e-3, Compare::at_most, "1"});
  res.figures.push_back({"node ux, max |explicit - FEM| / max |u_FEM|", max_diff(e.node_ux, f.node_ux) / scale, 0,
                         1e-3, Compare::at_most, "1"});
  res.notes.push_back(fmt::format("{} clusters, {} nodes", fem.mesh->mesh.triangles.size(), fem.mesh->mesh.nodes.size()));
  res.notes.push_back(ex.mesh->log.back());
  res.notes.push_back(fem.mesh->log.back());
  return res;
}

// Case b. The FEM on a graded mesh family against Geertsma, Geertsma's displacement on the
// sides and the bottom. Expected order: linear triangles converge as h^2 in displacement
// (L2, and pointwise away from singularities; Aubin-Nitsche). The solution has strain jumps
// across the reservoir outline, which the mesh follows, and log-singular strain at the
// reservoir's four corners (u ~ r log r there). Away from the corners (the surface, the
// reservoir top above the centre) that costs log factors: the error behaves as
// h^2 log(L / h)^k (k <= 2), order 2. Over the measured range (L / h = 20 to 160) a factor
// log(L / h)^2 lowers the local slope by k ln(log(L / h2) / log(L / h1)) / ln 2 ~ 0.2-0.6, and
// the non-nested (unstructured) mesh family scatters the error about the trend, so the slope
// fitted over four levels is checked to 2 +/- 0.4. Near a corner the pointwise error is of order
// h^2 |u''| ~ h^2 / r at r ~ h, i.e. order 1: the maximum over the whole reservoir top, which
// includes the corners, converges more slowly (table only).
Result geertsma_far_field() {
  Result res;
  const double width = 10000, depth = 4300;
  const std::vector<double> sizes{200, 100, 50, 25};
  Table t{"FEM against Geertsma, Geertsma's displacement on the sides and bottom (Table 2.1 setting, 10 km x 4.3 km); "
          "errors relative to the profile's maximum",
          {"size_reservoir (m)", "clusters", "surface uz, max error", "top uz at centre", "top uz, max error"}, {}};
  std::vector<double> e_surf, e_mid, e_top;
  for (double h : sizes) {
    GeomechInputs in = table_2_1(width, depth, h);
    prescribe_geertsma(in);
    const GeomechState fem = run_engine("mdem", in);
    const GeomechState ref = run_engine("geertsma", in);
    const Profile &top = fem.steps[1].reservoir_top_uz, &top_ref = ref.steps[1].reservoir_top_uz;
    const int mid = in.grid.nx / 2;
    e_surf.push_back(profile_error(fem.steps[1].surface_uz, ref.steps[1].surface_uz));
    e_mid.push_back(std::abs(top.values[mid] - top_ref.values[mid]) / std::abs(top_ref.values[mid]));
    e_top.push_back(profile_error(top, top_ref));
    t.rows.push_back({fmt::format("{:g}", h), std::to_string(fem.mesh->mesh.triangles.size()), sci(e_surf.back()),
                      sci(e_mid.back()), sci(e_top.back())});
  }
  const double p_surf = log_slope(sizes, e_surf), p_mid = log_slope(sizes, e_mid);
  t.rows.push_back({"fitted order", "", fmt::format("{:.2f}", p_surf), fmt::format("{:.2f}", p_mid),
                    fmt::format("{:.2f}", log_slope(sizes, e_top))});
  res.tables.push_back(t);
  validation::Plot plot{"convergence", "FEM against Geertsma (far field prescribed): error against element size",
                        "log10 size_reservoir (m)", "log10 error / max", {}};
  std::vector<double> lh;
  for (double h : sizes) lh.push_back(std::log10(h));
  auto logs = [](const std::vector<double>& v) {
    std::vector<double> o;
    for (double e : v) o.push_back(std::log10(e));
    return o;
  };
  plot.curves.push_back({"surface uz, max", lh, logs(e_surf)});
  plot.curves.push_back({"reservoir-top uz at the centre", lh, logs(e_mid)});
  plot.curves.push_back({"reservoir-top uz, max (corners)", lh, logs(e_top)});
  plot.curves.push_back({"slope 2", {lh.front(), lh.back()},
                         {std::log10(e_surf.back()) + 2 * (lh.front() - lh.back()), std::log10(e_surf.back())}});
  res.plots.push_back(plot);
  // Issue 6, point 6b: within 1 % (error max over the profile / max of the profile).
  res.figures.push_back({"FEM surface uz, max error / max (size 50 m)", e_surf[2], 0, 0.01, Compare::at_most, "1"});
  res.figures.push_back({"FEM reservoir-top uz, max error / max (size 50 m)", e_top[2], 0, 0.01, Compare::at_most, "1"});
  res.figures.push_back({"convergence order, surface uz", p_surf, 2.0, 0.4, Compare::absolute, "1"});
  res.figures.push_back({"convergence order, reservoir-top uz at the centre", p_mid, 2.0, 0.4, Compare::absolute, "1"});
  // The explicit cycle on the 50 m mesh: its relaxation error (1e-3 of the FEM at most) adds
  // to the discretisation error, still within 1 %.
  GeomechInputs in = table_2_1(width, depth, 50);
  prescribe_geertsma(in);
  in.solver = StaticSolver::explicit_dem;
  in.explicit_start = ExplicitStart::previous;
  const GeomechState ex = run_engine("mdem", in);
  const GeomechState ref = run_engine("geertsma", in);
  res.figures.push_back({"explicit surface uz, max error / max (size 50 m)",
                         profile_error(ex.steps[1].surface_uz, ref.steps[1].surface_uz), 0, 0.01, Compare::at_most, "1"});
  res.figures.push_back({"explicit reservoir-top uz, max error / max (size 50 m)",
                         profile_error(ex.steps[1].reservoir_top_uz, ref.steps[1].reservoir_top_uz), 0, 0.01,
                         Compare::at_most, "1"});
  res.notes.push_back(ex.mesh->log.back());
  return res;
}

// The Table 2.1 section for the particle engine: disks of `radius` whose kn = 24 GN/m,
// ks = 12 GN/m are, through the hexagonal packing's (3.15)-(3.17), the plane-strain E and nu of
// every material (lambda = sqrt3/4 (kn - ks), mu = sqrt3/4 (kn + ks)).
GeomechInputs table_2_1_particles(double radius) {
  GeomechInputs in = table_2_1(10000, 4300, 50);
  const double f = std::sqrt(3.0) / 4, kn = 24e9, ks = 12e9;
  const double lambda = f * (kn - ks), mu = f * (kn + ks);
  const double nu = lambda / (2 * (lambda + mu)), E = 2 * mu * (1 + nu);
  for (auto& m : in.materials) {
    m.E = E;
    m.nu = nu;
  }
  in.particle_radius = radius;
  return in;
}

// Thesis §2.4.1 (Figs 2.3-2.4): the Table 2.1 depletion with the particle engine. The DEM's
// kn = 24 GN/m, ks = 12 GN/m are, through the hexagonal packing's (3.15)-(3.17), the plane-strain
// E = 35.07 GPa, nu = 0.125 (lambda = sqrt3/4 (kn - ks), mu = sqrt3/4 (kn + ks)); the thesis's
// 30 GPa and 0.14 came from a biaxial test. The references on the same E, nu: the FEM on the
// same box (rollers, fixed bottom), which leaves the discreteness of the packing and of its
// depletion forces, and the Geertsma half-plane, which differs from both by the box's
// boundaries as well (mdem.box_size).
Result particles_depletion_table_2_1() {
  Result res;
  const double radius = 20;
  GeomechInputs in = table_2_1_particles(radius);
  in.particle_radius = radius;
  in.relax.tolerance = 1e-6;  // 1e-7 and 1e-8 gave the same figures to 1e-4 (trial runs at 40 m disks)
  const GeomechState dem = run_engine("particles", in);
  const GeomechState fem = run_engine("mdem", in);
  const GeomechState ref = run_engine("geertsma", in);
  const int mid = in.grid.nx / 2;
  const auto& sd = dem.steps[1].surface_uz.values;
  const auto& sf = fem.steps[1].surface_uz.values;
  const auto& sg = ref.steps[1].surface_uz.values;
  const auto& td = dem.steps[1].reservoir_top_uz.values;
  const auto& tf = fem.steps[1].reservoir_top_uz.values;
  const auto& tg = ref.steps[1].reservoir_top_uz.values;
  const auto& cd = dem.steps[1].compaction.values;
  const auto& cf = fem.steps[1].compaction.values;
  Table t{"Table 2.1 depletion (10 MPa), the centre of the section", {"", "particles", "FEM, same box", "Geertsma half-plane"}, {}};
  t.rows.push_back({"surface uz (m)", fmt::format("{:.5f}", sd[mid]), fmt::format("{:.5f}", sf[mid]), fmt::format("{:.5f}", sg[mid])});
  t.rows.push_back({"reservoir-top uz (m)", fmt::format("{:.5f}", td[mid]), fmt::format("{:.5f}", tf[mid]), fmt::format("{:.5f}", tg[mid])});
  t.rows.push_back({"compaction (m)", fmt::format("{:.5f}", cd[mid]), fmt::format("{:.5f}", cf[mid]),
                    fmt::format("{:.5f}", ref.steps[1].compaction.values[mid])});
  res.tables.push_back(t);
  // Tolerance 4 %: the packing's rows follow the reservoir's outline to the nearest face between
  // rows, so the DEM's reservoir is 14 rows of cells, 485 m thick against 500 m (-3 % of the
  // nucleus strength; particles_engine.cpp), and its lattice box ends 40-60 m short of the right
  // side; the FEM's own error on this mesh is under 1 % (mdem.geertsma_far_field).
  res.figures.push_back({"surface uz above the centre against the FEM on the same box", sd[mid], sf[mid], 0.04, Compare::relative, "m"});
  res.figures.push_back({"compaction at the centre against the FEM on the same box", cd[mid], cf[mid], 0.04, Compare::relative, "m"});
  res.figures.push_back({"surface uz, max error / max against the FEM on the same box",
                         profile_error(dem.steps[1].surface_uz, fem.steps[1].surface_uz), 0, 0.04, Compare::at_most, "1"});
  res.notes.push_back(fmt::format("against Geertsma's half-plane: surface uz {:+.1f} %, reservoir top {:+.1f} % (the FEM on the "
                                  "box: {:+.1f} %, {:+.1f} %: the box's boundaries)",
                                  100 * (sd[mid] / sg[mid] - 1), 100 * (td[mid] / tg[mid] - 1), 100 * (sf[mid] / sg[mid] - 1),
                                  100 * (tf[mid] / tg[mid] - 1)));
  Plot plot{"profiles", "Table 2.1 depletion: surface and reservoir-top uz", "x (m)", "uz (m)", {}};
  std::vector<double> xs;
  for (int i = 0; i < in.grid.nx; ++i) xs.push_back(in.grid.x(i));
  plot.curves.push_back({"particles, surface", xs, sd});
  plot.curves.push_back({"FEM same box, surface", xs, sf});
  plot.curves.push_back({"Geertsma, surface", xs, sg});
  plot.curves.push_back({"particles, reservoir top", xs, td});
  plot.curves.push_back({"FEM same box, reservoir top", xs, tf});
  plot.curves.push_back({"Geertsma, reservoir top", xs, tg});
  res.plots.push_back(plot);
  return res;
}

// Thesis §2.5, Figs 2.9-2.10: the Table 2.1 model with parallel bonds of 5 MPa (tensile and
// shear), inserted after gravity, depleted by 60 MPa and then 100 MPa. The thesis gives the
// pattern in words, and these are its claims, measured on the broken bonds:
//  - "while bonds fail largely in shear within the reservoir, tensile bond failures dominate
//    outside" (60 MPa outside; 100 MPa inside, where at 60 MPa only a few break);
//  - "bond breakage also in the surrounding material, in particular near the reservoir edges";
//  - "the fracture propagation follows the contour of zero horizontal stress" of Fig 1.11 (the
//    elastic change): a tensile crack outside lies where Geertsma's change of stress has a
//    tensile principal value (the bonds carry only the change since they were installed);
//  - after 100 MPa "the number of cracks inside and outside the reservoir increase
//    significantly".
// 50 m disks (4,800; 40 m disks give the same fractions, docs/validation.md)
// and load increments of 5 MPa (the strength; 2.5 MPa changed the counts by 3-7 % at 40 m)
// keep the case near a minute. Bonds on the outline (the contact point within R / 2 of it) are
// counted apart: they join the reservoir's disks to the rock's.
Result particles_cracks_figs_2_9_2_10() {
  Result res;
  const double radius = 50;
  GeomechInputs in = table_2_1_particles(radius);
  const double E = in.materials[0].E, nu = in.materials[0].nu;
  for (auto& m : in.materials) {
    m.strength.given = true;
    for (int i = 0; i < 2; ++i) {
      m.strength.tensile[i] = m.strength.cohesion[i] = 5e6;
      m.strength.friction[i] = 30 * 3.14159265358979323846 / 180;  // contact friction tan 30 deg (Table 2.1 gives none)
    }
  }
  in.dp = {{-60e6}, {-100e6}};
  in.sw = {std::nullopt, std::nullopt};
  in.particle_radius = radius;
  in.particle_load_increment = 5e6;
  in.relax.tolerance = 1e-5;
  const GeomechState st = run_engine("particles", in);
  const GeertsmaEngine elastic(ElasticHalfPlane{E, nu, 1.0}, in.geometry.reservoirs[0]);
  const double xl = 3000, xr = 7000, top = 2000, bottom = 2500;
  struct Count {
    long inside_tensile = 0, inside_shear = 0, outline = 0, outside_tensile = 0, outside_shear = 0;
    long near_edges = 0, tensile_where_elastic_tension = 0;
    double shallowest = 1e30;
  };
  std::vector<Count> counts;
  for (std::size_t k = 1; k < st.steps.size(); ++k) {
    Count c;
    const auto& cr = st.steps[k].cracks;
    for (std::size_t i = 0; i + 5 < cr.size(); i += 6) {
      const double x = cr[i], z = cr[i + 1];
      const bool tensile = cr[i + 3] == 1;
      // signed distance to the rectangle's outline (negative inside)
      const double dx = std::max(xl - x, x - xr), dz = std::max(top - z, z - bottom);
      const double dist = (dx > 0 || dz > 0) ? std::hypot(std::max(dx, 0.0), std::max(dz, 0.0)) : std::max(dx, dz);
      if (std::abs(dist) < 0.5 * radius) {
        ++c.outline;
      } else if (dist < 0) {
        ++(tensile ? c.inside_tensile : c.inside_shear);
      } else {
        ++(tensile ? c.outside_tensile : c.outside_shear);
        c.shallowest = std::min(c.shallowest, z);
        // near an edge: within 600 m (1.2 reservoir thicknesses) of a side face
        const double ex = std::min(std::abs(x - xl), std::abs(x - xr)), ez = std::max({top - z, 0.0, z - bottom});
        if (std::hypot(ex, ez) < 600) ++c.near_edges;
        if (tensile) {
          const ReservoirResponse r = elastic.at(x, z, in.dp[k - 1][0]);
          const double smin = 0.5 * (r.dsxx + r.dszz) - std::hypot(0.5 * (r.dsxx - r.dszz), r.dsxz);
          if (smin < 0) ++c.tensile_where_elastic_tension;
        }
      }
    }
    counts.push_back(c);
  }
  Table t{"Broken bonds of the Table 2.1 model (5 MPa bonds, 50 m disks)",
          {"dp (MPa)", "inside: tensile", "inside: shear", "on the outline", "outside: tensile", "outside: shear",
           "outside within 600 m of an edge", "shallowest outside (m)"},
          {}};
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const Count& c = counts[k];
    t.rows.push_back({fmt::format("{:g}", -in.dp[k][0] / 1e6), std::to_string(c.inside_tensile), std::to_string(c.inside_shear),
                      std::to_string(c.outline), std::to_string(c.outside_tensile), std::to_string(c.outside_shear),
                      std::to_string(c.near_edges), c.shallowest < 1e29 ? fmt::format("{:.0f}", c.shallowest) : "-"});
  }
  res.tables.push_back(t);
  const Count &a = counts[0], &b = counts[1];
  // no cracks to count: NaN, which fails the figure
  auto frac = [](long n, long d) { return d > 0 ? static_cast<double>(n) / static_cast<double>(d) : std::nan(""); };
  const long out_a = a.outside_tensile + a.outside_shear, in_b = b.inside_tensile + b.inside_shear;
  // Tolerances are the thesis's words read as fractions: "dominate" and "largely" as at least
  // 3 in 4 (at most 1/4 the other way); "in particular near the edges" as most (at least 1/2);
  // "follows the zero contour" as at least 9 in 10 (what a crack pattern not guided by the
  // elastic change would rarely give: the tension lobes cover a fraction of the section).
  res.figures.push_back({"60 MPa, outside: fraction of shear cracks (tensile dominate)",
                         frac(a.outside_shear, out_a), 0, 0.25, Compare::at_most, "1"});
  res.figures.push_back({"100 MPa, inside: fraction of tensile cracks (shear dominate)",
                         frac(b.inside_tensile, in_b), 0, 0.25, Compare::at_most, "1"});
  res.figures.push_back({"60 MPa, outside: fraction away from the edges (more than 600 m)",
                         1 - frac(a.near_edges, out_a), 0, 0.5, Compare::at_most, "1"});
  res.figures.push_back({"60 MPa: tensile cracks outside where the elastic change has no tension",
                         1 - frac(a.tensile_where_elastic_tension, a.outside_tensile), 0, 0.1, Compare::at_most, "1"});
  res.figures.push_back({"100 MPa: tensile cracks outside where the elastic change has no tension",
                         1 - frac(b.tensile_where_elastic_tension, b.outside_tensile), 0, 0.1, Compare::at_most, "1"});
  // "increase significantly": at least twice as many, inside and outside (the reciprocal is
  // the figure: at most 1/2)
  res.figures.push_back({"cracks outside, 60 MPa over 100 MPa", frac(out_a, b.outside_tensile + b.outside_shear), 0, 0.5,
                         Compare::at_most, "1"});
  res.figures.push_back({"cracks inside, 60 MPa over 100 MPa",
                         frac(a.inside_tensile + a.inside_shear, in_b), 0, 0.5, Compare::at_most, "1"});
  res.notes.push_back(fmt::format("{} disks of {:g} m; the shallowest crack outside after 100 MPa at {:.0f} m (the thesis's "
                                  "Fig 2.10 shows cracks reaching the surface: see docs/validation.md)",
                                  static_cast<long>(std::floor((10000 - radius) / (2 * radius))) *
                                      (static_cast<long>(std::floor((4300 - 2 * radius) / (radius * std::sqrt(3.0)))) + 1),
                                  radius, b.shallowest));
  return res;
}

// Thesis §2.6.1, Figs 2.13-2.14: a normal fault to the right of a depleting reservoir. The
// Table 2.1 section with a 2500 m x 500 m reservoir at 2000 m, a 1480 m fault dipping 60 deg away
// from it (the reservoir in its foot wall, Table 2.3: fault disks kn 1 GN/m, ks 0.5 GN/m,
// friction 0.3), depleted by 20 and 40 MPa; elastic rock (unbreakable bonds) so that the fault
// alone slides. The thesis's words: "the hanging wall moves downward", "the deformation of the
// lower boundary increases the amount of slip, while the deformation of the upper boundary of
// the reservoir decreases the slip", and Fig 2.14 grows from 20 to 40 MPa. The same fault
// locked (its disks glued) gives the band's elastic shear, against which the slip is measured.
Result particles_fault_fig_2_14() {
  Result res;
  const double radius = 50;
  GeomechInputs in = table_2_1_particles(radius);
  in.geometry.reservoirs = {rect(3750, 6250, 2000, 2500)};
  // 1480 m at 60 deg, centred at 2250 m depth 500 m right of the reservoir; first point the top
  const double c60 = 0.5 * 1480 * 0.5, s60 = 0.5 * 1480 * std::sqrt(3.0) / 2;
  in.geometry.faults = {{{6750 - c60, 2250 - s60}, {6750 + c60, 2250 + s60}}};
  GeomechInputs::FaultProperties fp;
  fp.name = "fault";
  fp.friction = std::atan(0.3);
  fp.kn = 1e9;
  fp.ks = 0.5e9;
  in.faults = {fp};
  in.dp = {{-20e6}, {-40e6}};
  in.sw = {std::nullopt, std::nullopt};
  in.particle_radius = radius;
  // one relaxation per step: the engine's default 5 MPa increments gave the same slip within
  // 0.5 % (0.103 and 0.219 m against 0.103 and 0.220 m) at 1.5 times the cost
  in.particle_load_increment = 20e6;
  in.relax.tolerance = 1e-5;
  const GeomechState sliding = run_engine("particles", in);
  in.faults[0].sliding = false;
  const GeomechState locked = run_engine("particles", in);
  // t runs down-dip (first point the top); + side n = (-t_z, t_x) is the foot wall: the normal
  // slip (hanging wall down-dip against the foot wall) is -RSD.
  const FaultProfile &ps = sliding.faults.at(0), &pl = locked.faults.at(0);
  auto peak = [](const std::vector<double>& r, std::size_t* at = nullptr) {
    double m = 0;
    for (std::size_t q = 0; q < r.size(); ++q)
      if (-r[q] > m) {
        m = -r[q];
        if (at) *at = q;
      }
    return m;
  };
  std::size_t at = 0;
  const double s20 = peak(ps.rsd[1]), s40 = peak(ps.rsd[2], &at);
  double locked_max = 0, top_slip = -ps.rsd[2].front();
  for (double r : pl.rsd[2]) locked_max = std::max(locked_max, std::abs(r));
  Table t{"Normal slip along the fault (hanging wall down-dip against the foot wall), m", {"z (m)", "20 MPa", "40 MPa", "locked, 40 MPa"}, {}};
  for (std::size_t q = 0; q < ps.z.size(); ++q)
    t.rows.push_back({fmt::format("{:.0f}", ps.z[q]), fmt::format("{:.4f}", -ps.rsd[1][q]), fmt::format("{:.4f}", -ps.rsd[2][q]),
                      fmt::format("{:.4f}", -pl.rsd[2][q])});
  res.tables.push_back(t);
  // "the hanging wall moves downward": the peak normal slip is positive, at least 1 cm (the
  // locked band's whole shear is a few cm)
  res.figures.push_back({"40 MPa: 1 cm over the peak normal slip (the hanging wall moves down)", s40 > 0 ? 0.01 / s40 : 1e9, 0, 1,
                         Compare::at_most, "1"});
  // grows with depletion: at least 1.5 times from 20 to 40 MPa (a fault at the Coulomb limit
  // grows at least in proportion; 1.5 leaves room for a threshold)
  res.figures.push_back({"peak slip, 20 MPa over 40 MPa", s20 / s40, 0, 1 / 1.5, Compare::at_most, "1"});
  // the upper boundary decreases the slip, the lower increases it: at the fault's top (above the
  // reservoir) less than half the peak, and the peak at or below the reservoir's top
  res.figures.push_back({"40 MPa: slip at the fault's top over the peak", top_slip / s40, 0, 0.5, Compare::at_most, "1"});
  res.figures.push_back({"40 MPa: reservoir top (2000 m) less the depth of the peak slip", 2000 - ps.z[at], 0, 0, Compare::at_most, "m"});
  // sliding, not the band's elastic shear: the locked fault's largest |RSD| at most half the
  // sliding one's peak
  res.figures.push_back({"40 MPa: locked fault's largest |RSD| over the sliding peak", locked_max / s40, 0, 0.5, Compare::at_most, "1"});
  res.notes.push_back(fmt::format("peak normal slip {:.3f} m at 20 MPa, {:.3f} m at 40 MPa (z = {:.0f} m); locked {:.3f} m; {} "
                                  "sample points every {:g} m",
                                  s20, s40, ps.z[at], locked_max, ps.z.size(), 2 * radius));
  return res;
}

// Case b, second half: the ordinary boundaries. A nucleus of strain's displacement decays as
// 1 / r in 2D, so rollers (ux = 0) at distance W / 2 and a fixed bottom (u = 0) at depth D
// remove a boundary field of order 1 / L, and the subsidence deficit against the half-plane
// falls as 1 / L: order 1 in the box size. The deficit is measured against the same mesh with
// Geertsma's displacement on the boundary, so that the discretisation error cancels.
Result box_size() {
  Result res;
  const std::vector<double> widths{10000, 20000, 40000, 80000, 160000, 320000};
  Table t{"Surface subsidence above the centre, roller sides and fixed bottom, against the half-plane (Table 2.1 "
          "setting; box depth = width / 2)",
          {"box (km)", "clusters", "half-plane (m)", "box (m)", "deficit"}, {}};
  std::vector<double> deficit;
  for (double w : widths) {
    GeomechInputs in = table_2_1(w, 0.5 * w, 100);
    in.mesh.size_background = std::max(1000.0, w / 40);
    in.mesh.growth = 1.3;
    in.bottom = Bottom::fixed;
    const GeomechState box = run_engine("mdem", in);
    prescribe_geertsma(in);
    const GeomechState far = run_engine("mdem", in);
    const int mid = in.grid.nx / 2;
    const double ub = box.steps[1].surface_uz.values[mid], uf = far.steps[1].surface_uz.values[mid];
    deficit.push_back((uf - ub) / uf);
    t.rows.push_back({fmt::format("{:g} x {:g}", w / 1000, w / 2000), std::to_string(box.mesh->mesh.triangles.size()),
                      fmt::format("{:.4f}", uf), fmt::format("{:.4f}", ub), fmt::format("{:.1f} %", 100 * deficit.back())});
  }
  res.tables.push_back(t);
  validation::Plot plot{"deficit", "Roller sides, fixed bottom: subsidence deficit against the half-plane",
                        "log10 box width (km)", "log10 deficit", {}};
  std::vector<double> lw, ld;
  for (std::size_t i = 0; i < widths.size(); ++i) {
    lw.push_back(std::log10(widths[i] / 1000));
    ld.push_back(std::log10(deficit[i]));
  }
  plot.curves.push_back({"measured", lw, ld});
  plot.curves.push_back({"slope -1", {lw[2], lw.back()}, {ld[2], ld[2] - (lw.back() - lw[2])}});
  res.plots.push_back(plot);
  const std::vector<double> w_big(widths.begin() + 2, widths.end()), d_big(deficit.begin() + 2, deficit.end());
  res.figures.push_back({"deficit decay order in box size (40-320 km)", -log_slope(w_big, d_big), 1.0, 0.15,
                         Compare::absolute, "1"});
  return res;
}

// Case c: the reservoir spans the width; with roller sides the strain is uniaxial and the
// compaction c_m alpha dP h with c_m = 1 / (lambda + 2 mu), exactly on any mesh (u is linear
// in z): the sparse solve's rounding only, ~1e-16 times the condition number (L / h)^2 ~ 1e4.
Result uniaxial() {
  Result res;
  GeomechInputs in;
  in.grid = grid_of(4000, 3000, 40, 30);
  in.geometry.width = 4000;
  in.geometry.depth = 3000;
  in.geometry.layer_material = {0};
  in.geometry.reservoirs = {rect(0, 4000, 2000, 2150)};
  in.geometry.reservoir_material = {1};
  in.compartment_names = {"layer"};
  const double E = 8e9, nu = 0.3, alpha = 0.9, dp = -6e6, h = 150;
  in.materials = {{"over", 20e9, 0.2, 1.0, 2300}, {"res", E, nu, alpha, 2100}};
  in.dp = {{dp}};
  in.sw = {std::nullopt};
  in.mesh.size_background = 400;
  in.mesh.size_reservoir = 50;
  in.solver = StaticSolver::fem;
  const GeomechState st = run_engine("mdem", in);
  const double c_m = (1 + nu) * (1 - 2 * nu) / (E * (1 - nu));
  const double expected = -c_m * alpha * dp * h;  // compaction uz(top) - uz(bottom) > 0 when depleting
  double worst_c = 0, worst_s = 0;
  for (double v : st.steps[1].compaction.values) worst_c = nan_max(worst_c, std::abs(v - expected));
  // Above the layer nothing strains (the total vertical stress is unchanged), below it the
  // bottom is fixed: the surface subsides by the compaction.
  for (double v : st.steps[1].surface_uz.values) worst_s = nan_max(worst_s, std::abs(v - expected));
  res.figures.push_back({"compaction, worst column", expected + worst_c, expected, 1e-9, Compare::relative, "m"});
  res.figures.push_back({"surface uz, worst column", expected + worst_s, expected, 1e-9, Compare::relative, "m"});
  return res;
}

// Case d: soft rock (E = 2 GPa) around a stiff reservoir (20 GPa) in the §4.3 section.
// Geertsma cannot take it; FEM and explicit must agree to 1e-3. Bracket for the compaction at
// the centre of this wide, thin reservoir (total vertical stress nearly unchanged): laterally
// confined (eps_xx = 0) it is the uniaxial c_m alpha dP h; laterally free (sigma_xx unchanged)
// the pore-pressure strain splits between x and z, alpha dP / (2 (lambda + mu)) each, a
// fraction (lambda + 2 mu) / (2 (lambda + mu)) = 0.75 (nu = 0.25) of the uniaxial value. Soft
// surroundings confine the reservoir only partly, so the ratio lies in [0.75, 1]; in the
// homogeneous case it is close to 1.
Result layered() {
  Result res;
  GeomechInputs in = section_4_3_inputs();
  in.solver = StaticSolver::fem;
  const GeomechState homogeneous = run_engine("mdem", in);
  in.materials[0].E = 2e9;
  in.materials[1].E = 20e9;
  const GeomechState fem = run_engine("mdem", in);
  in.solver = StaticSolver::explicit_dem;
  in.explicit_start = ExplicitStart::previous;
  const GeomechState ex = run_engine("mdem", in);
  const double scale = max_abs(fem.mesh->steps[1].node_uz);
  res.figures.push_back({"node uz, max |explicit - FEM| / max |u_FEM|",
                         max_diff(ex.mesh->steps[1].node_uz, fem.mesh->steps[1].node_uz) / scale, 0, 1e-3,
                         Compare::at_most, "1"});
  const int mid = in.grid.nx / 2;
  const MechanicalMaterial& r = in.materials[1];
  const double c_m = (1 + r.nu) * (1 - 2 * r.nu) / (r.E * (1 - r.nu));
  const double uniaxial = -c_m * r.biot * in.dp[0][0] * 200.0;
  const double comp = fem.steps[1].compaction.values[mid];
  const double lam = r.E * r.nu / ((1 + r.nu) * (1 - 2 * r.nu)), mu = r.E / (2 * (1 + r.nu));
  const double free = (lam + 2 * mu) / (2 * (lam + mu));
  res.figures.push_back({fmt::format("centre compaction / uniaxial, in [{:.2f}, 1] (mid, half-width)", free),
                         comp / uniaxial, 0.5 * (1 + free), 0.5 * (1 - free), Compare::absolute, "1"});
  res.notes.push_back("surface uz of the layered case is an uplift: the stiff reservoir, weakly confined, also contracts "
                      "horizontally and squeezes the soft overburden above its centre sideways, which thickens it");
  Table t{"Layered against homogeneous (E = 10 GPa everywhere), FEM, above the reservoir centre",
          {"", "homogeneous", "layered", "ratio"}, {}};
  auto row = [&](const char* what, double a, double b) {
    t.rows.push_back({what, fmt::format("{:.4f} m", a), fmt::format("{:.4f} m", b), fmt::format("{:.3f}", b / a)});
  };
  row("compaction", homogeneous.steps[1].compaction.values[mid], comp);
  row("surface uz", homogeneous.steps[1].surface_uz.values[mid], fem.steps[1].surface_uz.values[mid]);
  res.tables.push_back(t);
  validation::Plot plot{"profiles", "Soft rock around a stiff reservoir against the homogeneous section (FEM)", "x (km)",
                        "displacement (mm, down positive)", {}};
  auto curve = [](const char* label, const Profile& p) {
    validation::Plot::Curve c{label, {}, {}};
    for (std::size_t i = 0; i < p.values.size(); ++i) {
      c.x.push_back((p.x0 + p.dx * static_cast<double>(i)) * 1e-3);
      c.y.push_back(p.values[i] * 1e3);
    }
    return c;
  };
  plot.curves.push_back(curve("surface uz, homogeneous", homogeneous.steps[1].surface_uz));
  plot.curves.push_back(curve("surface uz, layered", fem.steps[1].surface_uz));
  plot.curves.push_back(curve("compaction, homogeneous", homogeneous.steps[1].compaction));
  plot.curves.push_back(curve("compaction, layered", fem.steps[1].compaction));
  res.plots.push_back(plot);
  return res;
}

}  // namespace

namespace {

// The thesis's Table 2.2 setting (§2.4.2, Fig 2.7): an 800 x 800 x 120 m reservoir at 400 m,
// E = 12 GPa, nu = 0, as a disc of the same area (R = 800 / sqrt(pi) = 451.4 m). The text
// does not say whether 400 m is the reservoir's top or its centre: both are computed.
// References: the exact axis solution (geertsma3d.h) on the axis; off the axis a brute-force
// sum of point nuclei over the disc's volume (an independent route: no depth integration in
// closed form, no polar coordinates about the field point), 5 m above the top.
Result geertsma3d_table_2_2() {
  Result r;
  const double R = 800 / std::sqrt(3.14159265358979323846), dp = -1e6;
  Table t{"Table 2.2 as a disc (R = 451.4 m), per MPa of depletion: vertical displacement (mm, down +)",
          {"reading of '400 m'", "surface r = 0", "top r = 0", "base r = 0", "top r = 200 m", "top r = 400 m",
           "top r = 600 m", "compaction / uniaxial"},
          {}};
  double worst_axis = 0, worst_off = 0;
  for (const auto& [label, top] : {std::pair<const char*, double>{"top at 400 m", 400.0}, {"centre at 400 m", 340.0}}) {
    const Geertsma3D g(12e9, 0.0, 1.0, DiscReservoir{R, top, top + 120});
    double ur = 0, uz = 0;
    auto uz_at = [&](double rr, double z) {
      g.displacement(rr, z, dp, ur, uz);
      return uz;
    };
    for (double z : {0.0, top, top + 60, top + 120}) worst_axis = std::max(worst_axis, std::abs(uz_at(0, z) / g.axis_uz(z, dp) - 1));
    // Brute force: the point nucleus (geertsma3d.h) on a polar grid over the disc and 24 Gauss
    // depths, at a point 5 m above the top (away from the faces, where it converges).
    auto brute = [&](double rr, double z) {
      const int nr = 400, nphi = 720, nc = 24;
      const double a = 3.0, C0 = g.compaction_coefficient() * dp / (4 * 3.14159265358979323846);
      double sum = 0;
      for (int ic = 0; ic < nc; ++ic) {
        const double c = top + 120 * (ic + 0.5) / nc, dc = 120.0 / nc;
        for (int ir = 0; ir < nr; ++ir) {
          const double rs = R * (ir + 0.5) / nr, drs = R / nr;
          for (int ip = 0; ip < nphi; ++ip) {
            const double ph = 2 * 3.14159265358979323846 * (ip + 0.5) / nphi;
            const double dx = rr - rs * std::cos(ph), dy = -rs * std::sin(ph), rho2 = dx * dx + dy * dy;
            const double t1 = z - c, s1 = z + c, R1 = std::sqrt(rho2 + t1 * t1), R2 = std::sqrt(rho2 + s1 * s1);
            const double V = rs * drs * (2 * 3.14159265358979323846 / nphi) * dc;
            sum += C0 * V * (t1 / (R1 * R1 * R1) - a * s1 / (R2 * R2 * R2) + 2 * z / (R2 * R2 * R2) - 6 * z * s1 * s1 / std::pow(R2, 5));
          }
        }
      }
      return sum;
    };
    for (double rr : {200.0, 600.0}) worst_off = std::max(worst_off, std::abs(uz_at(rr, top - 5) / brute(rr, top - 5) - 1));
    const double comp = uz_at(0, top) - uz_at(0, top + 120);
    t.rows.push_back({label, fmt::format("{:.3f}", uz_at(0, 0) * 1e3), fmt::format("{:.3f}", uz_at(0, top) * 1e3),
                      fmt::format("{:.3f}", uz_at(0, top + 120) * 1e3), fmt::format("{:.3f}", uz_at(200, top) * 1e3),
                      fmt::format("{:.3f}", uz_at(400, top) * 1e3), fmt::format("{:.3f}", uz_at(600, top) * 1e3),
                      fmt::format("{:.3f}", comp / (g.compaction_coefficient() * -dp * 120))});
  }
  r.tables.push_back(t);
  // The axis: Gauss-Legendre (48 angles, 2 x 24 radii) on a smooth integrand, 1e-6.
  r.figures.push_back({"axis: quadrature vs exact solution, largest relative difference", worst_axis, 0, 1e-6, Compare::at_most, "1"});
  // Off the axis: the brute-force midpoint sum converges as the square of its spacing
  // (R / 400 radially, 0.5 degree, 5 m in depth) at 5 m from the face: 1e-3.
  r.figures.push_back({"off the axis, 5 m above the top: quadrature vs point-nucleus sum", worst_off, 0, 1e-3, Compare::at_most, "1"});
  r.notes.push_back("Fig 2.7 compares the displacement at the reservoir top with PFC3D; the table gives the 3D Geertsma "
                    "curve for both readings of the reservoir's depth");
  return r;
}

}  // namespace

namespace {

// The failing cases' mesh sizes and solver: the explicit DEM cycle from the previous step's
// answer with FIRE damping (failure needs the explicit cycle).
void explicit_dem_from_previous(GeomechInputs& in, double h_reservoir, double h_background) {
  in.mesh.size_background = h_background;
  in.mesh.size_reservoir = h_reservoir;
  in.solver = StaticSolver::explicit_dem;
  in.explicit_start = ExplicitStart::previous;
  in.relax.damping = Damping::fire;
}

}  // namespace

GeomechInputs section_5_2_1_inputs(const std::vector<double>& dp, double h_reservoir, double h_background) {
  GeomechInputs in;
  in.grid = grid_of(8000, 3000, 80, 60);
  in.geometry.width = 8000;
  in.geometry.depth = 3000;
  in.geometry.layer_material = {0};
  in.geometry.reservoirs = {ellipse_polygon({4000, 1500}, 1000, 100, 1.0)};
  in.geometry.reservoir_material = {1};
  in.compartment_names = {"reservoir"};
  in.materials = {{"rock", 10e9, 0.3, 1.0, 2200}, {"reservoir", 10e9, 0.3, 1.0, 2200}};
  StrengthRange& sr = in.materials[1].strength;
  sr.given = true;
  sr.cohesion[0] = sr.cohesion[1] = 10e6;
  sr.friction[0] = sr.friction[1] = 30 * 3.14159265358979323846 / 180;
  in.initial.pp_gradient = 13582;
  in.initial.sh_eff = LinearStressProfile{1500, 4.5e6, 3000};
  for (double d : dp) {
    in.dp.push_back({d});
    in.sw.push_back(std::nullopt);
  }
  explicit_dem_from_previous(in, h_reservoir, h_background);
  return in;
}

namespace {

// The failed share of the reservoir's clusters, the tensile share of the failures, and the
// cracks' orientation <cos 2 theta> (length-weighted, theta the normal's angle from x: +1 all
// vertical cracks, 0 isotropic, -1 all horizontal).
struct FailureSummary {
  double failed_share = 0, tensile_share = 0, cos2 = 0;
  std::size_t cracks = 0, failed = 0;
};
FailureSummary failure_summary(const GeomechState& st) {
  FailureSummary f;
  const MeshStep& ms = st.mesh->steps.back();
  std::size_t in_res = 0, tensile = 0;
  for (std::size_t e = 0; e < ms.cluster_failure.size(); ++e) {
    if (st.mesh->mesh.compartment[e] < 0) continue;
    ++in_res;
    if (ms.cluster_failure[e] > 0) ++f.failed;
    if (ms.cluster_failure[e] == 1) ++tensile;
  }
  f.failed_share = in_res ? static_cast<double>(f.failed) / in_res : 0;
  f.tensile_share = f.failed ? static_cast<double>(tensile) / f.failed : 0;
  const std::vector<double>& c = st.steps.back().cracks;
  double wsum = 0, csum = 0;
  for (std::size_t i = 0; i + 5 < c.size(); i += 6) {
    wsum += c[i + 5];
    csum += c[i + 5] * std::cos(2 * c[i + 2]);
  }
  f.cracks = c.size() / 6;
  f.cos2 = wsum > 0 ? csum / wsum : 0;
  return f;
}

Result injection_fractures() {
  Result r;
  // The plane-strain regime per depth: sigma'_h,ini(z) = 4.5 MPa + 3 kPa/m (z - 1500 m) goes
  // tensile where sigma'_h,ini(z) < dP (1 - gamma_h), gamma_h = 0.5195 (e 0.1, nu 0.3): the
  // part of the ellipse above z* = 1500 + (dP (1 - gamma_h) - 4.5 MPa) / 3 kPa/m. Its area share,
  // y* = (z* - 1500) / 100: (y* sqrt(1 - y*^2) + asin y* + pi / 2) / pi.
  RegimeInputs ri;
  ri.nu = 0.3, ri.sh0 = 4.5e6, ri.sv0 = 12e6, ri.shape = InclusionShape::elliptic_cylinder;
  const double one_minus_gamma = 1 - regime_gamma_h(ri, 0.1);
  const double dp_c = 4.5e6 / one_minus_gamma;
  auto predicted_share = [&](double dp) {
    const double y = std::clamp((dp * one_minus_gamma - 4.5e6) / 3000.0 / 100.0, -1.0, 1.0);
    return (y * std::sqrt(1 - y * y) + std::asin(y) + 0.5 * 3.14159265358979323846) / 3.14159265358979323846;
  };
  Table t{fmt::format("§5.2.1 on the modified DEM (25 m clusters in the reservoir); the regime's onset at the centre dP_c = {:.3f} MPa",
                      dp_c * 1e-6),
          {"dP", "regime: share past T = 0", "reservoir clusters failed", "tensile share", "cracks", "<cos 2 theta> of the cracks"},
          {}};
  FailureSummary at[4];
  const double dps[4] = {8e6, 0.95 * dp_c, 1.05 * dp_c, 10e6};
  for (int n = 0; n < 4; ++n) {
    at[n] = failure_summary(run_engine("mdem", section_5_2_1_inputs({dps[n]}, 25, 300)));
    t.rows.push_back({fmt::format("{:+.3f} MPa", dps[n] * 1e-6), fmt::format("{:.1f} %", 100 * predicted_share(dps[n])),
                      fmt::format("{} ({:.1f} %)", at[n].failed, 100 * at[n].failed_share),
                      at[n].failed ? fmt::format("{:.3f}", at[n].tensile_share) : "-", fmt::format("{}", at[n].cracks),
                      at[n].cracks ? fmt::format("{:.3f}", at[n].cos2) : "-"});
  }
  r.tables.push_back(t);
  // Below the onset anywhere in the reservoir (8 MPa: the top's own onset is 8.74 MPa) nothing
  // fails; 1 % allows the discretisation's scatter at the tips.
  r.figures.push_back({"dP +8 MPa: reservoir share failed (the regime: none)", at[0].failed_share, predicted_share(dps[0]), 0.01,
                       Compare::at_most, "1"});
  // Just below the centre's onset only the top, where sigma'_h,ini is lower, fails: the share
  // the regime gives, to 5 points (the 25 m cap is one row of 25 m clusters).
  r.figures.push_back({"dP 0.95 dP_c: reservoir share failed vs the regime's, with its depth gradient", at[1].failed_share,
                       predicted_share(dps[1]), 0.05, Compare::absolute, "1"});
  // Past it most of the reservoir fails, all in tension, with vertical fractures. The regime
  // (before any redistribution) has the whole of it past T = 0 at +10 MPa; the failed upper
  // part's opened contacts shed its tension and shadow the lower part (measured: two thirds).
  r.figures.push_back({"dP +10 MPa: reservoir share left intact (the default rounds rule, 0.5)", 1 - at[3].failed_share, 0, 0.5,
                       Compare::at_most, "1"});
  r.figures.push_back({"dP +10 MPa: share of the failures in shear (sigma'_h goes tensile first)", 1 - at[3].tensile_share, 0, 0,
                       Compare::at_most, "1"});
  // Vertical fractures: the opened contacts' normals near the x axis. Isotropic 0, all vertical
  // cracks 1; bound 0.5 (normals within +-30 deg of x on average).
  r.figures.push_back({"dP +10 MPa: -<cos 2 theta> of the cracks (vertical fractures: near -1)", -at[3].cos2, 0, -0.5,
                       Compare::at_most, "1"});
  return r;
}

// ---- Rock samples for §4.4-4.5: a width x height block meshed uniformly (clusters of size h),
// loaded by prescribed vertical displacements of its top and bottom edges (ux free there, the
// bottom's middle node fixed in x), in increments; after each, relaxed and failed in rounds.
// No gravity, no initial stress, no pore pressure.
struct Sample {
  TriMesh mesh;
  ElasticProblem p;
  std::unique_ptr<ExplicitSolver> ex;
  FailedContacts fc;
  std::vector<Strength> strength;
  std::vector<std::uint8_t> can_fail, mode;
  std::vector<double> ks_kn, f_eff0, u;
  std::vector<int> failed_step, crack_step;
  std::vector<int> top, bottom;   // node indices
  double width = 0, height = 0;
  RelaxOptions relax;
  FailureOptions failure;
};

std::unique_ptr<Sample> make_sample(double width, double height, double h, double E, double nu, const StrengthRange& range,
                                    unsigned seed) {
  auto s = std::make_unique<Sample>();
  s->width = width, s->height = height;
  SectionGeometry g;
  g.width = width, g.depth = height, g.layer_material = {0};
  // A unit of the same material in the middle: Gmsh's fragmenting needs a second feature.
  g.units = {rect(0.25 * width, 0.75 * width, 0.25 * height, 0.75 * height)};
  g.unit_material = {0};
  MeshOptions mo;
  mo.size_background = mo.size_reservoir = h;
  s->mesh = mesh_section(g, mo);
  const std::size_t nt = s->mesh.triangles.size(), nn = s->mesh.nodes.size();
  s->p.mesh = &s->mesh;
  s->p.C.assign(nt, isotropic_plane_strain(E, nu).C);
  s->p.constrained.assign(2 * nn, 0);
  std::size_t mid = 0;
  for (std::size_t i = 0; i < nn; ++i) {
    const double z = s->mesh.nodes[i][1];
    if (z < 1e-9 * height) s->top.push_back(static_cast<int>(i)), s->p.constrained[2 * i + 1] = 1;
    if (z > height * (1 - 1e-9)) {
      s->bottom.push_back(static_cast<int>(i)), s->p.constrained[2 * i + 1] = 1;
      if (std::abs(s->mesh.nodes[i][0] - 0.5 * width) < std::abs(s->mesh.nodes[mid][0] - 0.5 * width) || s->mesh.nodes[mid][1] < height * (1 - 1e-9))
        mid = i;
    }
  }
  s->p.constrained[2 * mid] = 1;
  s->ex = std::make_unique<ExplicitSolver>(s->p);
  s->fc.resize(nt);
  std::vector<int> material(nt, 0);
  s->strength = draw_strengths(material, {range}, seed);
  s->can_fail.assign(nt, 1);
  s->mode.assign(nt, 0);
  s->ks_kn.assign(nt, 0.5);
  s->f_eff0.assign(3 * nt, 0.0);
  s->failed_step.assign(nt, 0);
  s->u.assign(2 * nn, 0.0);
  s->relax.damping = Damping::fire;
  return s;
}

// Clusters whose centroid lies within h / 2 of the segment (x0, z0)-(x1, z1) start failed
// (cohesionless contacts of friction mu, no tension): an initial crack.
void add_initial_crack(Sample& s, double x0, double z0, double x1, double z1, double h, double mu) {
  const double dx = x1 - x0, dz = z1 - z0, l2 = dx * dx + dz * dz;
  for (std::size_t e = 0; e < s.mesh.triangles.size(); ++e) {
    const Point2 c = s.mesh.centroid(e);
    const double t = std::clamp(((c[0] - x0) * dx + (c[1] - z0) * dz) / l2, 0.0, 1.0);
    if (std::hypot(c[0] - x0 - t * dx, c[1] - z0 - t * dz) > 0.5 * h) continue;
    s.fc.failed[e] = 1;
    s.fc.mu[e] = mu;
    s.mode[e] = 1;
    for (int m = 0; m < 3; ++m) {
      s.fc.kn[3 * e + m] = s.ex->clusters()[e].K(m, m);
      s.fc.ks[3 * e + m] = 0.5 * s.fc.kn[3 * e + m];
    }
  }
}

// One increment: the top at uz = -delta / 2, the bottom at +delta / 2 (delta > 0 stretches the
// sample); returns the mean axial stress on the top, tension positive (Pa).
double load_sample(Sample& s, double delta, int step) {
  ElasticProblem q = s.p;
  q.prescribed.assign(s.u.size(), 0.0);
  for (int i : s.top) q.prescribed[2 * i + 1] = -0.5 * delta;
  for (int i : s.bottom) q.prescribed[2 * i + 1] = 0.5 * delta;
  const RelaxResult r = s.ex->relax(q, s.relax, s.u, &s.fc);
  s.u = r.u;
  fail_progressively(*s.ex, q, s.relax, s.failure, s.strength, s.can_fail, s.ks_kn, s.f_eff0, step, s.u, s.fc, s.mode, s.failed_step);
  current_cracks(*s.ex, s.mesh, s.fc, step, s.crack_step);  // stamps each new crack with this increment
  // The stress the top carries: the clusters' force on the top nodes, after the last relaxation.
  const RelaxResult f = s.ex->relax(q, [&] { RelaxOptions o = s.relax; o.max_cycles = 0; o.throw_on_failure = false; return o; }(), s.u, &s.fc);
  double fz = 0;
  for (int i : s.top) fz += f.constrained_force[2 * i + 1];
  return fz / s.width;
}

// The principal axes of points weighted by w: the major axis's angle from x (rad, (-pi/2, pi/2])
// and the ratio of the minor to the major spread (0: a line, 1: isotropic).
std::pair<double, double> principal_axis(const std::vector<std::array<double, 3>>& pts) {
  double W = 0, mx = 0, mz = 0;
  for (const auto& p : pts) W += p[2], mx += p[2] * p[0], mz += p[2] * p[1];
  if (!(W > 0)) return {NAN, NAN};
  mx /= W, mz /= W;
  double sxx = 0, szz = 0, sxz = 0;
  for (const auto& p : pts) sxx += p[2] * (p[0] - mx) * (p[0] - mx), szz += p[2] * (p[1] - mz) * (p[1] - mz), sxz += p[2] * (p[0] - mx) * (p[1] - mz);
  const double c = 0.5 * (sxx + szz), r = std::hypot(0.5 * (sxx - szz), sxz);
  return {0.5 * std::atan2(2 * sxz, sxx - szz), (c - r) / (c + r)};
}

// How concentrated the deformation from u0 to u1 is: the share of the area that carries half of
// the area integral of the maximum shear strain increment, sqrt((de_xx - de_zz)^2 + dg_xz^2),
// the clusters taken from the most strained down. Uniform: 0.5; a band of width w across a
// sample of size L: about w / (2 L).
double strain_concentration(const TriMesh& mesh, const std::vector<double>& u0, const std::vector<double>& u1) {
  std::vector<double> du(u1.size());
  for (std::size_t d = 0; d < du.size(); ++d) du[d] = u1[d] - u0[d];
  const std::vector<Voigt3> eps = triangle_strains(mesh, du);
  std::vector<std::pair<double, double>> g(eps.size());  // (gamma, area)
  double total = 0, area = 0;
  for (std::size_t e = 0; e < eps.size(); ++e) {
    g[e] = {std::hypot(eps[e](0) - eps[e](1), eps[e](2)), mesh.area(e)};
    total += g[e].first * g[e].second, area += g[e].second;
  }
  std::sort(g.begin(), g.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  double acc = 0, a = 0;
  for (const auto& [gamma, ar] : g) {
    if (acc >= 0.5 * total) break;
    acc += gamma * ar, a += ar;
  }
  return a / area;
}

// How localised a set of failed clusters is: the sample is cut into square cells of side c, the
// failed area counted per cell, and A50 is the share of the cells, the fullest first, that holds
// half of it. The same number of clusters drawn uniformly at random (20 seeded draws) gives
// A50_random; the index is A50 / A50_random: about 1 for scattered failures, small for bands.
double failure_localisation(const TriMesh& mesh, const std::vector<std::size_t>& failed, double width, double height, double c) {
  const int nx = std::max(1, static_cast<int>(std::lround(width / c))), nz = std::max(1, static_cast<int>(std::lround(height / c)));
  auto a50 = [&](const std::vector<std::size_t>& set) {
    std::vector<double> cell(static_cast<std::size_t>(nx) * nz, 0.0);
    double total = 0;
    for (std::size_t e : set) {
      const Point2 p = mesh.centroid(e);
      const int i = std::clamp(static_cast<int>(p[0] / width * nx), 0, nx - 1), k = std::clamp(static_cast<int>(p[1] / height * nz), 0, nz - 1);
      cell[static_cast<std::size_t>(k) * nx + i] += mesh.area(e);
      total += mesh.area(e);
    }
    std::sort(cell.begin(), cell.end(), std::greater<>());
    double acc = 0;
    std::size_t n = 0;
    while (n < cell.size() && acc < 0.5 * total) acc += cell[n++];
    return static_cast<double>(n) / cell.size();
  };
  if (failed.empty()) return NAN;
  std::mt19937_64 rng(12345);
  std::vector<std::size_t> all(mesh.triangles.size());
  for (std::size_t e = 0; e < all.size(); ++e) all[e] = e;
  double random = 0;
  constexpr int draws = 20;
  for (int d = 0; d < draws; ++d) {
    std::shuffle(all.begin(), all.end(), rng);
    random += a50(std::vector<std::size_t>(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(std::min(failed.size(), all.size())))) / draws;
  }
  return a50(failed) / random;
}

// A strength range: S in [s_lo, s_hi], T in [t_lo, t_hi], one friction angle (rad).
StrengthRange strength_range(double s_lo, double s_hi, double phi, double t_lo, double t_hi) {
  StrengthRange sr;
  sr.given = true;
  sr.cohesion[0] = s_lo, sr.cohesion[1] = s_hi;
  sr.friction[0] = sr.friction[1] = phi;
  sr.tensile[0] = t_lo, sr.tensile[1] = t_hi;
  return sr;
}

// A crack as a line segment of a plot curve (NaN after it), height above the base upward.
void add_crack_segment(Plot::Curve& cv, const Crack& c, double height) {
  const double tx = -std::sin(c.angle), tz = std::cos(c.angle), h = 0.5 * c.length;
  cv.x.insert(cv.x.end(), {c.x - h * tx, c.x + h * tx, NAN});
  cv.y.insert(cv.y.end(), {height - (c.z - h * tz), height - (c.z + h * tz), NAN});
}

// The cracks as line segments (NaN between them), height above the block's base upward.
Plot crack_plot(const std::string& name, const std::string& title, const std::vector<Crack>& cracks, double height,
                double x0, double z0, double x1, double z1) {
  Plot p{name, title, "x (m)", "height above the base (m)", {}};
  Plot::Curve initial{"initial crack", {x0, x1}, {height - z0, height - z1}}, tensile{"tensile cracks", {}, {}},
      shear{"shear cracks", {}, {}};
  for (const Crack& c : cracks) add_crack_segment(c.mode == 1 ? tensile : shear, c, height);
  p.curves = {initial, tensile};
  if (!shear.x.empty()) p.curves.push_back(shear);
  return p;
}

// §4.4.1: a 0.2 m horizontal crack in a 2 m x 2 m block (E 10 GPa, nu 0.25, T 0.1 MPa) under
// vertical tension grows horizontally from both tips.
Result crack_propagation() {
  Result r;
  constexpr double pi = 3.14159265358979323846;
  const StrengthRange sr = strength_range(1e6, 1e6, 30 * pi / 180, 0.1e6, 0.1e6);
  const double h = 0.04;
  Table t{"§4.4: cracks grown from an initial 0.2 m crack in a 2 m x 2 m block (E 10 GPa, nu 0.25, T 0.1 MPa, 0.04 m clusters)",
          {"initial crack", "load", "new cracks", "their major axis from x", "spread ratio", "left / right of the tips"}, {}};
  // (a) Horizontal, under tension.
  {
    std::unique_ptr<Sample> s = make_sample(2, 2, h, 10e9, 0.25, sr, 1);
    add_initial_crack(*s, 0.9, 1.0, 1.1, 1.0, h, std::tan(30 * pi / 180));
    double peak = 0;
    int step = 0;
    for (double strain = 1e-6; strain <= 2.0e-5; strain += 1e-6) {
      const double sigma = load_sample(*s, strain * 2, ++step);
      peak = std::max(peak, sigma);
    }
    std::vector<std::array<double, 3>> pts;
    std::size_t left = 0, right = 0;
    const std::vector<Crack> cr = current_cracks(*s->ex, s->mesh, s->fc, step, s->crack_step);
    r.plots.push_back(crack_plot("horizontal", "Horizontal 0.2 m crack under vertical tension: cracks at the end (thesis Fig 4.12)", cr, 2,
                                 0.9, 1.0, 1.1, 1.0));
    for (const Crack& c : cr) {
      if (c.mode != 1) continue;
      // New cracks: not on the initial crack's clusters' span.
      if (std::abs(c.z - 1.0) < h && c.x > 0.9 - h && c.x < 1.1 + h) continue;
      pts.push_back({c.x, c.z, c.length});
      (c.x < 1.0 ? left : right) += 1;
    }
    const auto [angle, spread] = principal_axis(pts);
    t.rows.push_back({"horizontal", "vertical tension", fmt::format("{}", pts.size()), fmt::format("{:.1f} deg", angle * 180 / pi),
                      fmt::format("{:.3f}", spread), fmt::format("{} / {}", left, right)});
    r.figures.push_back({"horizontal crack under tension: the new cracks' major axis from horizontal (deg)", std::abs(angle * 180 / pi), 0,
                         10, Compare::at_most, "deg"});
    r.figures.push_back({"horizontal crack: both tips grow (the fewer side's share of the new cracks, at least 0.3)",
                         -static_cast<double>(std::min(left, right)) / std::max<std::size_t>(1, left + right), 0, -0.3,
                         Compare::at_most, "1"});
    t.rows.back().push_back(fmt::format("{:.3g} MPa", peak * 1e-6));
  }
  // (b) Dipping 70 degrees, under vertical compression: wing cracks from the tips. Loaded until
  // the first 40 new cracks have formed (the wings' onset; further on the block splits).
  {
    std::unique_ptr<Sample> s = make_sample(2, 2, h, 10e9, 0.25, sr, 1);
    // The increment where the wings start runs away at its fixed displacement (the wings grow
    // and the block splits, 3982 cracks in 1000 rounds): its first 100 rounds are the onset.
    s->failure.max_rounds = 100;
    const double hx = 0.1 * std::cos(70 * pi / 180), hz = 0.1 * std::sin(70 * pi / 180);
    add_initial_crack(*s, 1.0 - hx, 1.0 + hz, 1.0 + hx, 1.0 - hz, h, std::tan(10 * pi / 180));
    double sigma = 0;
    int step = 0;
    std::vector<std::array<double, 3>> wings;
    std::size_t n_new = 0, n_tensile = 0;
    for (double strain = 2e-5; strain <= 4e-4 && n_new < 40; strain += 2e-5) {
      sigma = -load_sample(*s, -strain * 2, ++step);
      wings.clear();
      n_new = n_tensile = 0;
      for (const Crack& c : current_cracks(*s->ex, s->mesh, s->fc, step, s->crack_step)) {
        const double along = ((c.x - 1.0) * hx - (c.z - 1.0) * hz) / 0.1;  // along the crack from its centre, m
        const double off = std::abs(((c.x - 1.0) * hz + (c.z - 1.0) * hx) / 0.1);
        if (std::abs(along) <= 0.1 + h && off < h) continue;  // the initial crack
        ++n_new;
        if (c.mode == 1) ++n_tensile;
        wings.push_back({c.x, c.z, c.length});
      }
    }
    r.plots.push_back(crack_plot("inclined", "70 deg crack under vertical compression: cracks at the wings' onset (thesis Fig 4.14)",
                                 current_cracks(*s->ex, s->mesh, s->fc, step, s->crack_step), 2, 1.0 - hx, 1.0 + hz, 1.0 + hx, 1.0 - hz));
    const auto [angle, spread] = principal_axis(wings);
    t.rows.push_back({"70 deg dip", "vertical compression", fmt::format("{} ({} tensile)", n_new, n_tensile),
                      fmt::format("{:.1f} deg", angle * 180 / pi), fmt::format("{:.3f}", spread), "-",
                      fmt::format("{:.3g} MPa (at the onset)", sigma * 1e-6)});
    // Wings grow toward the compression (vertical), out of the crack's own plane (20 deg from
    // vertical, which an extension of the crack along itself would follow): bound 10 deg, half way.
    r.figures.push_back({"inclined crack under compression: the new (wing) cracks' axis from vertical (deg)",
                         90 - std::abs(angle * 180 / pi), 0, 10, Compare::at_most, "deg"});
    r.figures.push_back({"inclined crack: the wings' share of tensile cracks (wing cracks open)",
                         n_new ? -static_cast<double>(n_tensile) / n_new : 0.0, 0, -0.8, Compare::at_most, "1"});
  }
  t.columns.push_back("peak stress");
  r.tables.push_back(t);
  return r;
}

// §4.5: an unconfined biaxial test, a 1 m x 2 m sample (E 10 GPa, nu 0.25), S and T drawn
// uniformly in 0.5-3.5 MPa per cluster, phi 30 deg, compressed by its top and bottom edges.
Result biaxial() {
  Result r;
  constexpr double pi = 3.14159265358979323846;
  const StrengthRange sr = strength_range(0.5e6, 3.5e6, 30 * pi / 180, 0.5e6, 3.5e6);
  // 0.035 m clusters: 6,600 of them (the thesis: 21,314 on 10,808 elements; bands need a few
  // clusters across).
  const double h = 0.035;
  std::unique_ptr<Sample> s = make_sample(1, 2, h, 10e9, 0.25, sr, 3);
  // §4.2-4.5 set the contacts' shear stiffness to zero ("In the previous sections we apply a
  // restriction on this method by setting the shear stiffness to zero", §4.6): a failed cluster
  // is three normal contacts, compression only. (With ks = 0.5 kn its contacts carry uniaxial
  // compression by friction at phi 30 deg, and the sample splits axially throughout instead of
  // localising: docs/validation.md.)
  std::fill(s->ks_kn.begin(), s->ks_kn.end(), 0.0);
  Plot curve{"stress_strain", "Unconfined biaxial test (thesis 4.5, Fig 4.15): axial stress against axial strain", "axial strain (1e-3)",
             "axial stress (MPa)", {{"sample", {0}, {0}}}};
  double peak = 0, last = 0;
  int step = 0, peak_step = 0;
  std::vector<double> u_peak;
  constexpr double d_strain = 5e-5;
  for (double strain = d_strain; strain <= 2e-3; strain += d_strain) {
    last = -load_sample(*s, -strain * 2, ++step);
    curve.curves[0].x.push_back(strain * 1e3);
    curve.curves[0].y.push_back(last * 1e-6);
    if (last > peak) peak = last, peak_step = step, u_peak = s->u;
    if (step > peak_step && last < 0.6 * peak) break;  // past the peak
  }
  r.plots.push_back(curve);
  {
    Plot cp{"cracks", "Unconfined biaxial test: the cracks before and after the peak (thesis Fig 4.15)", "x (m)", "height above the base (m)", {}};
    Plot::Curve pre{"cracks up to the peak", {}, {}}, post{"cracks after the peak", {}, {}};
    for (const Crack& c : current_cracks(*s->ex, s->mesh, s->fc, step, s->crack_step))
      add_crack_segment(c.step <= peak_step ? pre : post, c, 2);
    cp.curves = {pre, post};
    r.plots.push_back(cp);
  }
  // Failures before and after the peak: where (the spread ratio of their positions, 0 a line, 1
  // isotropic; a 1 x 2 m rectangle filled uniformly gives 0.25; and their cell index against a
  // random scatter, failure_localisation) and in which mode. The deformation: the share of the
  // area carrying half the shear strain increment from the start to the peak and from the peak
  // to the end (strain_concentration; uniform 0.5).
  std::vector<std::array<double, 3>> before, after;
  std::vector<std::size_t> fb, fa;
  std::size_t shear_before = 0, shear_after = 0;
  for (std::size_t e = 0; e < s->mesh.triangles.size(); ++e) {
    if (!s->fc.failed[e]) continue;
    const Point2 c = s->mesh.centroid(e);
    const bool pre = s->failed_step[e] <= peak_step;
    (pre ? before : after).push_back({c[0], c[1], s->mesh.area(e)});
    (pre ? fb : fa).push_back(e);
    if (s->mode[e] == 2) (pre ? shear_before : shear_after) += 1;
  }
  const double r_before = principal_axis(before).second, r_after = principal_axis(after).second;
  const double conc_before = strain_concentration(s->mesh, std::vector<double>(u_peak.size(), 0.0), u_peak);
  const double conc_after = strain_concentration(s->mesh, u_peak, s->u);
  const double cell = 0.1;
  Table t{fmt::format("§4.5 biaxial test ({} clusters of {} m, S and T 0.5-3.5 MPa, phi 30 deg, ks 0, no confinement)", s->mesh.triangles.size(), h),
          {"", "clusters failed", "in shear", "spread ratio of their positions", fmt::format("failed-area cell index ({} m cells; random 1)", cell),
           "area share carrying half the shear strain increment (uniform 0.5)"},
          {}};
  t.rows.push_back({fmt::format("up to the peak ({:.3g} MPa at strain {:.3g}e-3)", peak * 1e-6, peak_step * d_strain * 1e3), fmt::format("{}", before.size()),
                    fmt::format("{}", shear_before), fmt::format("{:.3f}", r_before),
                    fmt::format("{:.2f}", failure_localisation(s->mesh, fb, s->width, s->height, cell)), fmt::format("{:.3f}", conc_before)});
  t.rows.push_back({fmt::format("after it (to {:.3g} of the peak)", last / peak), fmt::format("{}", after.size()), fmt::format("{}", shear_after),
                    fmt::format("{:.3f}", r_after), fmt::format("{:.2f}", failure_localisation(s->mesh, fa, s->width, s->height, cell)),
                    fmt::format("{:.3f}", conc_after)});
  r.tables.push_back(t);
  // A peak: the stress falls below 0.6 of it within the strain run (displacement control).
  r.figures.push_back({"stress at the end over the peak stress (a peak and softening)", last / peak, 0, 0.6, Compare::at_most, "1"});
  // Scattered before the peak: the spread ratio at least half the uniform rectangle's 0.25.
  r.figures.push_back({"pre-peak failures scattered: -(spread ratio) (uniform: -0.25)", -r_before, 0, -0.125, Compare::at_most, "1"});
  r.figures.push_back({"pre-peak failures mostly in shear: -(shear share)", before.empty() ? 0.0 : -static_cast<double>(shear_before) / before.size(),
                       0, -0.5, Compare::at_most, "1"});
  // Diffuse before the peak: the strain increment nearly uniform (0.5), at least 0.4.
  r.figures.push_back({"pre-peak deformation diffuse: -(area share carrying half the shear strain)", -conc_before, 0, -0.4, Compare::at_most, "1"});
  // Localised after it: half the post-peak shear strain in at most 0.1 of the area. All of it
  // spread evenly over one band puts half in half the band: a band at 60 deg across the 1 m
  // width (2 m long) and 0.2 m (six clusters) wide covers 0.2 of the sample, so 0.1.
  r.figures.push_back({"post-peak deformation localised: area share carrying half the shear strain", conc_after, 0, 0.1, Compare::at_most, "1"});
  return r;
}

// Case c's mesh dependence: the §5.2.1 injection (+10 MPa) on 50, 25 and 12.5 m clusters.
Result failure_refinement() {
  Result r;
  Table t{"§5.2.1, dP +10 MPa, against the reservoir's cluster size",
          {"cluster size", "reservoir clusters", "failed area share", "cracks", "cracks per km^2", "mean crack density", "<cos 2 theta>"},
          {}};
  std::vector<double> share, density;
  for (double h : {50.0, 25.0, 12.5}) {
    const GeomechState st = run_engine("mdem", section_5_2_1_inputs({10e6}, h, 300));
    const MeshData& md = *st.mesh;
    double a_res = 0, a_failed = 0;
    std::size_t n_res = 0;
    for (std::size_t e = 0; e < md.mesh.triangles.size(); ++e) {
      if (md.mesh.compartment[e] < 0) continue;
      ++n_res;
      a_res += md.mesh.area(e);
      if (md.steps.back().cluster_failure[e] > 0) a_failed += md.mesh.area(e);
    }
    const std::vector<double>& c = st.steps.back().cracks;
    double l2 = 0, wsum = 0, csum = 0;
    for (std::size_t i = 0; i + 5 < c.size(); i += 6) wsum += c[i + 5] * c[i + 5], csum += c[i + 5] * c[i + 5] * std::cos(2 * c[i + 2]);
    // The density counts a facet opened in both its clusters once (crack_density_on_grid).
    const Field& cd = st.steps.back().crack_density;
    for (double v : cd.data) l2 += 8 * v * cd.grid.dx * cd.grid.dz;
    share.push_back(a_failed / a_res);
    density.push_back(l2 / (8 * a_res));
    t.rows.push_back({fmt::format("{:g} m", h), fmt::format("{}", n_res), fmt::format("{:.3f}", share.back()), fmt::format("{}", c.size() / 6),
                      fmt::format("{:.0f}", c.size() / 6 / (a_res * 1e-6)), fmt::format("{:.4f}", density.back()),
                      fmt::format("{:.3f}", wsum > 0 ? csum / wsum : 0.0)});
  }
  r.tables.push_back(t);
  // The failed region's outline is resolved to a cluster: h / (the 200 m thickness) = 6 % at 12.5 m; bound 0.1.
  r.figures.push_back({"failed area share, 12.5 m vs 25 m clusters: relative change", std::abs(share[2] / share[1] - 1), 0, 0.1,
                       Compare::at_most, "1"});
  // The mean density changes by -3 % and -6 % per halving (measured): scattered cracks converge,
  // but a through-going fracture's N facets of size h count N h^2 ~ h (docs/geomech.md); bound 0.15.
  r.figures.push_back({"mean crack density, 12.5 m vs 25 m clusters: relative change", std::abs(density[2] / density[1] - 1), 0, 0.15,
                       Compare::at_most, "1"});
  r.notes.push_back("The crack count grows as 1 / h^2 (one to three per failed cluster): a count is a property of the mesh, the "
                    "failed area and the crack density (sum L^2 / 8 A) are the physics.");
  return r;
}

// Thesis §5.3 (Fig 5.9) on the modified DEM: an elliptical reservoir 2000 m x 100 m (e 0.05) at
// 2200 m, E 10 GPa, nu 0.1, K0 0.2 (sigma'_v 25 MPa, sigma'_h 5 MPa at its centre), S drawn
// uniformly in 1-10 MPa per cluster, phi 30 deg (tan beta 1.732), T 10 MPa (no tension),
// depleted by 10 MPa.
GeomechInputs depletion_ellipse(double dp, double h) {
  GeomechInputs in = section_5_2_1_inputs({dp}, h, 300);
  in.geometry.reservoirs = {ellipse_polygon({4000, 2200}, 1000, 50, 0.5)};
  for (auto& m : in.materials) m.nu = 0.1;
  StrengthRange& sr = in.materials[1].strength;
  sr.cohesion[0] = 1e6, sr.cohesion[1] = 10e6;
  sr.tensile[0] = sr.tensile[1] = 10e6;
  // sigma_v(2200 m) = 2200 x 9.81 x 2200 = 47.48 MPa; pp = 22.48 MPa for sigma'_v = 25 MPa.
  in.initial.pp_gradient = 22.48e6 / 2200;
  in.initial.sh_eff.reset();
  in.initial.k0 = 0.2;
  return in;
}

Result depletion_shear() {
  Result r;
  // The regime per cluster: f(S) = 2 S tan(beta) + f(0) < 0 for S below S_c = -f(0) / (2 tan beta),
  // so the share of a uniform S in [1, 10] MPa below it, (S_c - 1) / 9, fails (plane strain,
  // e 0.05, at the centre's stresses).
  RegimeInputs ri;
  ri.nu = 0.1, ri.sh0 = 5e6, ri.sv0 = 25e6, ri.dp = -10e6, ri.shape = InclusionShape::elliptic_cylinder;
  ri.strength = {0.0, 30 * 3.14159265358979323846 / 180, 10e6};
  const double f0 = regime_at(ri, 0.05).f_shear, tb = failure_angle_tan(ri.strength.friction_angle);
  const double s_c = -f0 / (2 * tb);
  const double predicted = std::clamp((s_c - 1e6) / 9e6, 0.0, 1.0);
  // Without depletion (dP = 0) the initial state alone: S_c0 from f at dP = 0.
  ri.dp = 0;
  const double s_c0 = -regime_at(ri, 0.05).f_shear / (2 * tb);
  const double predicted0 = std::clamp((s_c0 - 1e6) / 9e6, 0.0, 1.0);
  const FailureSummary d = failure_summary(run_engine("mdem", depletion_ellipse(-10e6, 12.5)));
  const FailureSummary z = failure_summary(run_engine("mdem", depletion_ellipse(-1.0, 12.5)));
  Table t{"§5.3 on the modified DEM (12.5 m clusters in the reservoir)",
          {"dP", "regime: S_c", "regime: share with S < S_c", "reservoir clusters failed", "shear share", "cracks"},
          {}};
  t.rows.push_back({"-10 MPa", fmt::format("{:.2f} MPa", s_c * 1e-6), fmt::format("{:.1f} %", 100 * predicted),
                    fmt::format("{} ({:.1f} %)", d.failed, 100 * d.failed_share), fmt::format("{:.3f}", 1 - d.tensile_share),
                    fmt::format("{}", d.cracks)});
  t.rows.push_back({"0 (the initial state)", fmt::format("{:.2f} MPa", s_c0 * 1e-6), fmt::format("{:.1f} %", 100 * predicted0),
                    fmt::format("{} ({:.1f} %)", z.failed, 100 * z.failed_share), z.failed ? fmt::format("{:.3f}", 1 - z.tensile_share) : "-",
                    fmt::format("{}", z.cracks)});
  r.tables.push_back(t);
  // All failures in shear, inside the reservoir (only it has a strength), and their share the
  // regime's to 0.1 (the interior's stress is uniform; failures shed load to intact neighbours,
  // which the regime does not see).
  r.figures.push_back({"dP -10 MPa: share of the failures in tension", d.tensile_share, 0, 0, Compare::at_most, "1"});
  // 0.05: sigma' varies by +-2.3 % over the reservoir's thickness (S_c by about 0.1 MPa, the share by 1 %), and
  // the failed clusters shed load the regime does not see (measured: 3 points).
  r.figures.push_back({"dP -10 MPa: reservoir share failed vs the regime's share of S < S_c", d.failed_share, predicted, 0.05,
                       Compare::absolute, "1"});
  r.figures.push_back({"the initial state (dP = 0): reservoir share failed vs the regime's", z.failed_share, predicted0, 0.05,
                       Compare::absolute, "1"});
  r.notes.push_back("The stated initial state (K0 0.2, sigma'_v 25 MPa) already fails clusters with S below S_c at dP = 0: "
                    "the thesis's Fig 5.9 does not separate them from those the depletion fails.");
  return r;
}

// ---- Thesis §5.4 (Figs 5.10-5.13), after the Elgin-Franklin section: one reservoir in three
// compartments offset by two normal faults dipping 60 degrees east; the hanging walls step down
// by 100 m (the west fault) and 200 m (the east fault). HPHT initial state: pp hydrostatic to
// 3000 m, then overpressured to 110 MPa at 5300 m (Elgin-Franklin's initial 1100 bar at 5.1-5.6
// km, Hawkins et al. 2007); homogeneous E 10 GPa, nu 0.25 (the thesis's ch. 5 values), rho 2300.
// Every compartment depleted by 30 MPa, the faults locked (continuous rock) or sliding at 30 deg.
struct FaultBlocks {
  static constexpr double cot60 = 0.57735026918962576;
  // The faults' x at depth z: through (8500, 5300) and (11500, 5500).
  static double west_x(double z) { return 8500 + (z - 5300) * cot60; }
  static double east_x(double z) { return 11500 + (z - 5475) * cot60; }
};

GeomechInputs fault_blocks_inputs(bool sliding, double friction_deg, double h_reservoir, double h_background) {
  using F = FaultBlocks;
  GeomechInputs in;  // sliding: both faults from step 1 at friction_deg
  in.grid = grid_of(20000, 8000, 400, 320);
  in.geometry.width = 20000;
  in.geometry.depth = 8000;
  in.geometry.layer_material = {0};
  auto block = [](double x_left_top, double x_left_bottom, double x_right_top, double x_right_bottom, double top, double bottom) {
    return Polygon{{{x_left_top, top}, {x_right_top, top}, {x_right_bottom, bottom}, {x_left_bottom, bottom}}};
  };
  in.geometry.reservoirs = {block(6000, 6000, F::west_x(5200), F::west_x(5500), 5200, 5500),
                            block(F::west_x(5275), F::west_x(5575), F::east_x(5275), F::east_x(5575), 5275, 5575),
                            block(F::east_x(5475), F::east_x(5775), 14500, 14500, 5475, 5775)};
  in.geometry.reservoir_material = {1, 1, 1};
  in.compartment_names = {"west", "middle", "east"};
  in.geometry.faults = {{{F::west_x(4500), 4500}, {F::west_x(6300), 6300}}, {{F::east_x(4500), 4500}, {F::east_x(6500), 6500}}};
  in.faults.resize(2);
  in.faults[0].name = "west", in.faults[1].name = "east";
  for (auto& f : in.faults) f.sliding = sliding, f.friction = friction_deg * 3.14159265358979323846 / 180;
  in.materials = {{"rock", 10e9, 0.25, 1.0, 2300}, {"sand", 10e9, 0.25, 1.0, 2300}};
  in.initial.pp_gradient = 10.2e3;
  in.initial.pp_profile = {{3000, 30.6e6}, {5300, 110e6}};
  in.initial.k0 = 0.8;
  in.dp = {{-30e6, -30e6, -30e6}};
  in.sw = {std::nullopt};
  explicit_dem_from_previous(in, h_reservoir, h_background);
  return in;
}

Result fault_reactivation() {
  Result r;
  const GeomechState locked = run_engine("mdem", fault_blocks_inputs(false, 30, 50, 800));
  const GeomechState sliding = run_engine("mdem", fault_blocks_inputs(true, 30, 50, 800));
  const GeomechState fine = run_engine("mdem", fault_blocks_inputs(true, 30, 25, 800));
  const GeomechState weak = run_engine("mdem", fault_blocks_inputs(true, 10, 50, 800));  // friction's effect
  const GeomechState weak_fine = run_engine("mdem", fault_blocks_inputs(true, 10, 25, 800));
  const Grid2D& g = locked.grid;
  // Mean d sigma'_v over the rock (reporting nodes outside the reservoir; there d szz) with
  // z0 <= z <= z1 and x - fault_x(z) in [dx0, dx1].
  auto zone_mean = [&](const GeomechState& st, double (*fx)(double), double z0, double z1, double dx0, double dx1) {
    double s = 0;
    int n = 0;
    for (int k = 0; k < g.nz; ++k) {
      const double z = g.z(k);
      if (z < z0 || z > z1) continue;
      for (int i = 0; i < g.nx; ++i) {
        const double d = g.x(i) - fx(z);
        if (d < dx0 || d > dx1) continue;
        if (st.region[g.index(k, i)] != kOutside) continue;
        s += st.steps.back().szz(k, i) - st.steps[0].szz(k, i);
        ++n;
      }
    }
    return n ? s / n : NAN;
  };
  struct Zone { const char* name; double (*fx)(double); double z0, z1, dx0, dx1; bool step; };
  const Zone zones[] = {
      {"west: hanging wall between the compartments' tops", &FaultBlocks::west_x, 5200, 5275, 0, 250, true},
      {"west: footwall between their bottoms", &FaultBlocks::west_x, 5500, 5575, -250, 0, true},
      {"west: overburden within 250 m, 500 m above", &FaultBlocks::west_x, 4700, 5200, -250, 250, false},
      {"east: hanging wall between the compartments' tops", &FaultBlocks::east_x, 5275, 5475, 0, 250, true},
      {"east: footwall between their bottoms", &FaultBlocks::east_x, 5575, 5775, -250, 0, true},
      {"east: overburden within 250 m, 500 m above", &FaultBlocks::east_x, 4775, 5275, -250, 250, false},
      {"overburden above the middle compartment's centre, 500 m", &FaultBlocks::west_x, 4775, 5275, 1300, 1700, false},
  };
  Table t{"§5.4: d sigma'_v (MPa, + compression) after 30 MPa depletion, 50 m clusters",
          {"where", "faults locked", "faults sliding (30 deg)", "sliding (10 deg)"}, {}};
  double step_min = 1e300, relief_max = -1e300, weak_max = -1e300;
  for (const Zone& zn : zones) {
    const double l = zone_mean(locked, zn.fx, zn.z0, zn.z1, zn.dx0, zn.dx1), sl = zone_mean(sliding, zn.fx, zn.z0, zn.z1, zn.dx0, zn.dx1);
    t.rows.push_back({zn.name, fmt::format("{:+.3f}", 1e-6 * l), fmt::format("{:+.3f}", 1e-6 * sl),
                      fmt::format("{:+.3f}", 1e-6 * zone_mean(weak, zn.fx, zn.z0, zn.z1, zn.dx0, zn.dx1))});
    if (zn.step)
      step_min = std::min(step_min, l), relief_max = std::max(relief_max, sl - l),
      weak_max = std::max(weak_max, zone_mean(weak, zn.fx, zn.z0, zn.z1, zn.dx0, zn.dx1));
  }
  r.tables.push_back(t);
  const double centre = zone_mean(locked, &FaultBlocks::west_x, 4775, 5275, 1300, 1700);
  auto max_rsd = [](const GeomechState& st, std::size_t f, double* z_at = nullptr) {
    double m = 0;
    for (std::size_t q = 0; q < st.faults[f].z.size(); ++q)
      if (std::abs(st.faults[f].rsd.back()[q]) > m) {
        m = std::abs(st.faults[f].rsd.back()[q]);
        if (z_at) *z_at = st.faults[f].z[q];
      }
    return m;
  };
  double z_west = 0, z_east = 0;
  const double west = max_rsd(sliding, 0, &z_west), east = max_rsd(sliding, 1, &z_east);
  const double locked_rsd = std::max(max_rsd(locked, 0), max_rsd(locked, 1));
  Table rt{"RSD (Fig 5.13): largest slip along each fault",
           {"fault", "throw", "max |RSD|, 50 m", "at z", "max |RSD|, 25 m", "10 deg: 50 m", "10 deg: 25 m"}, {}};
  rt.rows.push_back({"west", "75 m", fmt::format("{:.4f} m", west), fmt::format("{:.0f} m", z_west), fmt::format("{:.4f} m", max_rsd(fine, 0)),
                     fmt::format("{:.4f} m", max_rsd(weak, 0)), fmt::format("{:.4f} m", max_rsd(weak_fine, 0))});
  rt.rows.push_back({"east", "200 m", fmt::format("{:.4f} m", east), fmt::format("{:.0f} m", z_east), fmt::format("{:.4f} m", max_rsd(fine, 1)),
                     fmt::format("{:.4f} m", max_rsd(weak, 1)), fmt::format("{:.4f} m", max_rsd(weak_fine, 1))});
  r.tables.push_back(rt);
  // RSD against depth (Fig 5.13), both faults at both frictions; RSD in mm, up the plot -z.
  Plot rp{"rsd", "Relative shear displacement along the faults after 30 MPa depletion (thesis Fig 5.13)",
          "RSD (mm, + side relative to - side along the fault)", "elevation -z (m)", {}};
  for (auto [label, st] : {std::pair{"30 deg", &sliding}, std::pair{"10 deg", &weak}})
    for (const FaultProfile& f : st->faults) {
      Plot::Curve cv{f.name + " fault, " + label, {}, {}};
      for (std::size_t q = 0; q < f.z.size(); ++q) cv.x.push_back(1e3 * f.rsd.back()[q]), cv.y.push_back(-f.z[q]);
      rp.curves.push_back(cv);
    }
  r.plots.push_back(rp);
  // The thesis's Fig 5.11: with the faults locked, the offset compartments arch the stress onto
  // the rock between them (an increase, where the overburden above a compartment stretches).
  r.figures.push_back({"locked: smallest mean d sigma'_v of the four zones between offset compartments, MPa (negated; "
                       "an increase: < 0)", -1e-6 * step_min, 0, 0, Compare::at_most, "MPa"});
  r.figures.push_back({"locked: d sigma'_v in the overburden above a compartment's centre, MPa (a decrease: < 0)", 1e-6 * centre, 0, 0,
                       Compare::at_most, "MPa"});
  // Fig 5.12: sliding relieves that arching, in every zone.
  r.figures.push_back({"sliding minus locked d sigma'_v, largest over the four zones, MPa (relieved: < 0)", 1e-6 * relief_max, 0, 0,
                       Compare::at_most, "MPa"});
  r.figures.push_back({"locked faults: largest |RSD|", locked_rsd, 0, 0, Compare::at_most, "m"});
  // Fig 5.13: the fault with the larger throw slides more.
  r.figures.push_back({"max |RSD| of the 75 m throw over the 200 m throw's", west / east, 0, 1, Compare::at_most, "1"});
  // Mesh convergence of the larger slip (the joints converge at first order, tests/geomech/
  // test_fault_joints.cpp): 50 m to 25 m clusters within 10 %.
  r.figures.push_back({"east max |RSD|, 25 m vs 50 m clusters: relative change", std::abs(max_rsd(fine, 1) / east - 1), 0, 0.1,
                       Compare::at_most, "1"});
  // Weak faults (10 deg): Fig 5.12's "large decrease" where the locked model arched, and slip
  // of the thesis's order (Fig 5.13: 1 m on the largest throw), converged as above.
  r.figures.push_back({"sliding at 10 deg: largest mean d sigma'_v of the four zones, MPa (the arching reversed: < 0)", 1e-6 * weak_max, 0,
                       0, Compare::at_most, "MPa"});
  r.figures.push_back({"sliding at 10 deg: max |RSD| of the 75 m throw over the 200 m throw's", max_rsd(weak, 0) / max_rsd(weak, 1), 0, 1,
                       Compare::at_most, "1"});
  r.figures.push_back({"sliding at 10 deg: east max |RSD|, 25 m vs 50 m clusters: relative change",
                       std::abs(max_rsd(weak_fine, 1) / max_rsd(weak, 1) - 1), 0, 0.1, Compare::at_most, "1"});
  r.notes.push_back("The thesis's Figs 5.11-5.13 need weak faults: at Byerlee's 30 deg sliding relieves only 6-8 % of the "
                    "arching between the compartments and the slip is 5 cm; at 10 deg the arching turns into the large decrease "
                    "of Fig 5.12 and the larger throw slips by about 1 m, as Fig 5.13's middle fault (the thesis gives neither its "
                    "faults' friction nor its section's sizes and moduli).");
  return r;
}

// Thesis §5.2-5.3: the analytic failure regimes (regime.h) against the thesis's own numbers.
Result regime_thesis_ch5() {
  Result r;
  constexpr double MPa = 1e6, pi = 3.14159265358979323846;
  RegimeInputs in;
  in.nu = 0.25, in.sh0 = 3 * MPa, in.sv0 = 8 * MPa, in.dp = 7 * MPa;
  const std::vector<double> roots = critical_aspect_ratios([&](double e) { return regime_at(in, e).f_h; });
  // Fig 5.5 is read to two digits: half a unit of the second, 0.005.
  r.figures.push_back({"(5.3) Gullfaks case 1 (nu 0.25, sigma'_h 3 MPa, dP +7 MPa): critical e of f_h", roots.size() == 1 ? roots[0] : NAN,
                       0.24, 0.005, Compare::absolute, "1"});
  RegimeInputs t;
  t.nu = 0.3, t.sh0 = 4.5 * MPa, t.sv0 = 12 * MPa, t.dp = 10 * MPa;
  const RegimeState s = regime_at(t, 0.1);
  r.figures.push_back({"§5.2.1 (e 0.1, nu 0.3, 12 / 4.5 MPa, dP +10 MPa): f_h (< 0: vertical fractures, Fig 5.3)", s.f_h, 0, 0,
                       Compare::at_most, "1"});
  r.figures.push_back({"§5.2.1: -f_v (f_v > 0: no horizontal fractures)", -s.f_v, 0, 0, Compare::at_most, "1"});
  RegimeInputs d;
  d.nu = 0.1, d.sh0 = 5 * MPa, d.sv0 = 25 * MPa, d.dp = -10 * MPa, d.strength = {1 * MPa, 30 * pi / 180, 0};
  double worst = 0;
  for (double e = 0.001; e < 10; e *= 1.1)
    worst = std::max(worst, std::abs(thesis_shear_envelope(d, e) - regime_at(d, e).f_shear) / (1 * MPa));
  // Two evaluations of the same sums in a different order: rounding, 1e-12 of 1 MPa.
  r.figures.push_back({"(5.7) as printed vs Mohr-Coulomb on the final stresses (5.5), largest difference / 1 MPa", worst, 0, 1e-12,
                       Compare::at_most, "1"});
  const std::vector<double> shear = critical_aspect_ratios([&](double e) { return regime_at(d, e).f_shear; });
  Table tb{"Fig 5.1 / 5.2 boundaries sigma'_ini / dP = 1 - gamma (spheroid; plane-strain elliptic cylinder in brackets)",
           {"e", "nu 0.25: 1 - gamma_h", "nu 0.25: 1 - gamma_v", "nu 0.3: 1 - gamma_h", "nu 0.3: 1 - gamma_v"}, {}};
  for (double e : {0.01, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0}) {
    std::vector<std::string> row{fmt::format("{:g}", e)};
    for (double nu : {0.25, 0.3}) {
      RegimeInputs q;
      q.nu = nu;
      RegimeInputs c = q;
      c.shape = InclusionShape::elliptic_cylinder;
      row.push_back(fmt::format("{:.4f} [{:.4f}]", 1 - regime_gamma_h(q, e), 1 - regime_gamma_h(c, e)));
      row.push_back(fmt::format("{:.4f} [{:.4f}]", 1 - regime_gamma_v(q, e), 1 - regime_gamma_v(c, e)));
    }
    tb.rows.push_back(row);
  }
  r.tables.push_back(tb);
  r.notes.push_back(fmt::format(
      "(5.7) with §5.3's values (S 1 MPa, nu 0.1, tan beta 1.732, K0 0.2, sigma'_h 5 MPa, dP -10 MPa) crosses zero at e = {:.3f}, "
      "not the 0.11 the thesis states: the formula is right (it equals (5.5) on the final stresses), so the text's values and its "
      "figure disagree; K0 = 0.33 would give 0.110. The initial state itself already fails there (f = -6.54 MPa at dP = 0). "
      "Fig 5.9's test (e = 0.05) fails in shear under either reading.",
      shear.empty() ? NAN : shear[0]));
  return r;
}

}  // namespace

std::vector<validation::Case> validation_cases() {
  return {
      {"mdem.injection_fractures", "thesis 5.2.1: an elliptical reservoir injected by +10 MPa fails in tension with vertical "
                                   "fractures, +8 MPa leaves it intact, as the regime (5.3) says", injection_fractures},
      {"mdem.depletion_shear", "thesis 5.3: an elliptical reservoir (e 0.05, nu 0.1, K0 0.2, S 1-10 MPa) depleted by 10 MPa "
                               "fails in shear, the share the regime (5.7) gives", depletion_shear},
      {"mdem.failure_refinement", "thesis 5.2.1 injection on 50, 25 and 12.5 m clusters: how mesh-dependent the failed area and "
                                    "the cracks are", failure_refinement},
      {"mdem.crack_propagation", "thesis 4.4: initial cracks in a 2 m x 2 m block grow: a horizontal one under tension "
                                   "horizontally from both tips", crack_propagation},
      {"mdem.biaxial", "thesis 4.5: an unconfined biaxial test peaks and softens; failures scattered before the peak, "
                       "localised after it", biaxial},
      {"mdem.fault_reactivation", "thesis 5.4 after Elgin-Franklin: three compartments offset by two faults, depleted by 30 MPa, "
                                  "faults locked and sliding", fault_reactivation},
      {"regime.thesis_ch5", "thesis 5.2-5.3: the analytic tensile (5.3) and shear (5.7) regimes against the thesis's critical aspect "
                            "ratio and its 5.2.1 test", regime_thesis_ch5},
      {"geertsma3d.table_2_2", "thesis Table 2.2 (800 x 800 x 120 m at 400 m, E 12 GPa, nu 0) as a disc: 3D Geertsma on and off the axis",
       geertsma3d_table_2_2},
      {"mdem.explicit_vs_fem",
       "thesis 4.3: 2000 m x 200 m reservoir at 2500 m, E 10 GPa, nu 0.25, dP -2 MPa; explicit DEM cycle vs FEM, same mesh",
       explicit_vs_fem},
      {"mdem.geertsma_far_field",
       "Table 2.1 setting, Geertsma displacement on sides and bottom: FEM and explicit vs Geertsma, order with mesh size",
       geertsma_far_field},
      {"mdem.box_size", "Table 2.1 setting, roller sides and fixed bottom: subsidence deficit vs the half-plane, 10-320 km",
       box_size},
      {"mdem.uniaxial", "laterally confined layer: compaction c_m alpha dP h (exact on any mesh)", uniaxial},
      {"mdem.layered", "soft overburden over a stiff reservoir: explicit vs FEM; compaction vs the uniaxial estimate", layered},
      {"flow.bar_4_33", "thesis §4.7.3, (4.33), Figs 4.19-4.20: the pipe network's pressure in a bar with a raised end "
                        "at 100 s and 400 s, uniform and random meshes refined twice, implicit and explicit",
       flow_bar_4_33},
      {"flow.line_source", "a well perpendicular to the section at constant rate in the pipe network against the 2D "
                           "line source (Q mu / 4 pi k) E1(r^2 / 4 D t) at 50-400 m, 6 h and 1 day",
       flow_line_source},
      {"particles.damping_fig_1_4", "thesis Fig 1.4: a disk pushed onto a fixed one by 1e6 N/m (kn 1e9 N/m) settles at "
                                    "u = 1e-3 m with local damping 0.4 and 0.7, 0.7 first, and oscillates undamped",
       particles_damping_fig_1_4},
      {"particles.biaxial_hexagonal", "thesis Table 3.2: unconfined biaxial test on a bonded hexagonal packing (kn 8.8e10, ks "
                                      "4.4e10 N/m): E, nu against (3.22)-(3.23), stress (3.11) against the wall's",
       particles_biaxial_hexagonal},
      {"particles.biaxial_square", "thesis Table 3.5: the same on the square packing with centre disks (Fig 3.10b): E, nu "
                                   "against (3.30)-(3.31)",
       particles_biaxial_square},
      {"particles.waves_hexagonal", "thesis Table 3.1: P and S plane waves (200 kHz Ricker line sources) through a bonded "
                                    "hexagonal packing: phase velocities against (3.20)-(3.21)",
       particles_waves_hexagonal},
      {"particles.waves_square", "thesis Table 3.4: the same in the square packing with centre disks against (3.28)-(3.29)",
       particles_waves_square},
      {"particles.isotropy_fig_3_12", "thesis Fig 3.12: C22/C11 and C16/C11 of (3.14) for random periodic cells of 16 to 144 "
                                      "disks against the spread of independent contact normals",
       particles_isotropy_fig_3_12},
      {"particles.waves_random", "thesis Table 3.6: plane waves (80 kHz) through the replicated random Pbrick (z = 3.4) "
                                 "against the cell's static relaxed stiffness, the affine (3.14) bound and (3.43)-(3.44)",
       particles_waves_random},
      {"particles.loose_packing_3_47", "thesis §3.4.2, (3.47), Fig 3.16: a bonded loose (random) Pbrick's static nu against "
                                       "ks / kn, a logarithm with the thesis's slope; calibrated to Table 2.1's E, nu and "
                                       "measured back",
       particles_loose_packing_3_47},
      {"particles.cosserat_3_69", "thesis (3.69)-(3.70): plane waves through a bonded hexagonal packing with every rotation "
                                  "held and ks = 3 kn: S faster than P, as the Cosserat relations say",
       particles_cosserat_3_69},
      {"particles.gravity_table_2_1", "thesis §2.4.1: the Table 2.1 model (31,250 disks, R 20 m) settled by gravity between rigid "
                                      "walls against the discrete hexagonal column's prediction",
       particles_gravity_table_2_1},
      {"particles.depletion_table_2_1", "thesis §2.4.1: the Table 2.1 depletion (10 MPa) by the particle engine (31,250 disks "
                                        "of 20 m) against the FEM on the same box and Geertsma's half-plane",
       particles_depletion_table_2_1},
      {"particles.cracks_figs_2_9_2_10", "thesis §2.5, Figs 2.9-2.10: bond breakage of the Table 2.1 model (5 MPa bonds) "
                                         "after 60 and 100 MPa of depletion: shear inside, tension outside near the edges, "
                                         "where the elastic change is tensile",
       particles_cracks_figs_2_9_2_10},
      {"particles.fault_fig_2_14", "thesis §2.6.1, Figs 2.13-2.14: a Table 2.3 normal fault beside a depleting reservoir "
                                   "(20, 40 MPa): the hanging wall slides down, more with depletion and below the reservoir's "
                                   "top, beyond the locked fault's elastic shear",
       particles_fault_fig_2_14},
  };
}

}  // namespace fourd::geomech
