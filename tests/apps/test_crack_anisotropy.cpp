// Issue 10, point 4: the engine's cracks reach the elastic shots as anisotropy. The injection-
// fractures scene (vertical tensile fractures in the reservoir) with crack_model = "linear_slip"
// and the cracks' own orientation makes the reservoir HTI; the 4D delay of its base reflection
// then grows with offset as ray theory through the c_ij says, faster than with the isotropic
// Budiansky-O'Connell softening of the same cracks.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "apps/pipeline.h"
#include "apps/scene.h"
#include "core/h5io.h"
#include "tests/support/gathers.h"
#include "tests/support/scenes.h"

using namespace fourd;

namespace {

// The models of one run: the base's vp, the monitor's vp and (anisotropic runs) c_ij, rho.
struct Models {
  Field vp0, vp1, c11, c13, c33, c55, c15, c35, rho;
  bool aniso = false, tilted = false;
};

double bilinear(const Field& f, double x, double z) {
  const double fi = std::clamp((x - f.grid.x0) / f.grid.dx, 0.0, f.grid.nx - 1.0);
  const double fk = std::clamp((z - f.grid.z0) / f.grid.dz, 0.0, f.grid.nz - 1.0);
  const int i = std::min(static_cast<int>(fi), f.grid.nx - 2), k = std::min(static_cast<int>(fk), f.grid.nz - 2);
  const double a = fi - i, b = fk - k;
  return (1 - a) * (1 - b) * f(k, i) + a * (1 - b) * f(k, i + 1) + (1 - a) * b * f(k + 1, i) + a * b * f(k + 1, i + 1);
}

// The monitor's qP phase slowness (s/m) at (x, z) along the direction (sin_t, +-cos_t) (x, z;
// `up`: the upgoing leg, toward -z): the larger root of the 2D Christoffel matrix of c11 c13 c33
// c55 and, where the crack sets tilt, c15 c35 (isotropic runs: 1 / vp).
double monitor_slowness(const Models& m, double x, double z, double sin_t, bool up) {
  if (!m.aniso) return 1 / bilinear(m.vp1, x, z);
  const double s2 = sin_t * sin_t, c2 = 1 - s2, sc = (up ? -1 : 1) * sin_t * std::sqrt(c2);
  const double c11 = bilinear(m.c11, x, z), c13 = bilinear(m.c13, x, z), c33 = bilinear(m.c33, x, z), c55 = bilinear(m.c55, x, z);
  const double c15 = m.tilted ? bilinear(m.c15, x, z) : 0.0, c35 = m.tilted ? bilinear(m.c35, x, z) : 0.0;
  const double g11 = c11 * s2 + 2 * c15 * sc + c55 * c2, g33 = c55 * s2 + 2 * c35 * sc + c33 * c2, g13 = c15 * s2 + (c13 + c55) * sc + c35 * c2;
  const double tr = g11 + g33, det = g11 * g33 - g13 * g13;
  return std::sqrt(bilinear(m.rho, x, z) / (0.5 * (tr + std::sqrt(tr * tr - 4 * det))));
}

// Ray theory for the reflection at depth z_r below a source and a receiver at depth z_s (both
// in the water column of depth d_w and sound speed v_w, z < 0) a distance X apart about x_mid,
// through the base model's vp column at x_mid (layered near the reservoir's centre, which is
// flat within 60 m of it): the ray parameter by bisection, then the first-order 4D delay
// dt = sum over both legs of ds (s_monitor(direction) - s_base) (Fermat: the base ray's path,
// the monitor's slowness along it), each slowness averaged over +-w of the ray point (the
// reflection's first Fresnel zone, which the finite-frequency wave averages over).
struct RayDelay {
  double t = 0, delay = 0;
};
RayDelay ray_delay(const Models& m, double x_mid, double X, double z_s, double v_w, double z_r, double w) {
  const double dz = 1.0;
  auto vb = [&](double z) { return bilinear(m.vp0, x_mid, z); };
  auto spread = [&](double p) {  // the offset of ray parameter p
    double x = 0;
    for (double z = z_s + 0.5 * dz; z < z_r; z += dz) {
      const double s = p * (z < 0 ? v_w : vb(z));
      if (s >= 1) return 1e30;
      x += 2 * dz * s / std::sqrt(1 - s * s);
    }
    return x;
  };
  double v_max = v_w;  // the ray parameter is below 1 / v_max (no turning ray)
  for (double z = 0.5 * dz; z < z_r; z += dz) v_max = std::max(v_max, vb(z));
  double lo = 0, hi = 1 / v_max;
  for (int it = 0; it < 60; ++it) (spread(0.5 * (lo + hi)) < X ? lo : hi) = 0.5 * (lo + hi);
  const double p = 0.5 * (lo + hi);
  RayDelay r;
  double x = 0;  // from the source
  for (double z = z_s + 0.5 * dz; z < z_r; z += dz) {
    const double v = z < 0 ? v_w : vb(z), s = p * v, ds = dz / std::sqrt(1 - s * s);
    x += dz * s / std::sqrt(1 - s * s);
    r.t += 2 * ds / v;
    if (z < 0) continue;
    for (double sign : {-1.0, 1.0}) {  // the down and the up leg, mirrored about x_mid
      const double xr = x_mid + sign * (0.5 * X - x);
      double sum = 0;
      int n = 0;
      for (double q = -w; q <= w + 1e-9; q += 10, ++n) sum += monitor_slowness(m, xr + q, z, s, sign > 0) - 1 / bilinear(m.vp0, xr + q, z);
      r.delay += ds * sum / n;
    }
  }
  return r;
}

struct Measured {
  std::vector<double> offset, shift, predicted;  // m, s, s
  double c11_change = 0, c33_change = 0;         // at x = 4 km, z = 1450 m (the reservoir's upper half)
  double tilt = 0;                               // the largest |c15| / c11 (tilted crack sets)
  double growth() const { return shift.back() / shift.front() - 1; }
  double predicted_growth() const { return predicted.back() / predicted.front() - 1; }
};

// Runs the injection-fractures scene with the given crack-model lines, the crack density
// averaged over 100 m squares (a few crack lengths: the 25 m clusters' cracks are 7-25 m), and
// a common-midpoint gather over the reservoir's centre: shots at 4000 - X / 2, one receiver each
// at offset X = 0, 200, ..., 1000 m. Measures the base reflection's 4D delay per offset and its
// ray-theory prediction.
Measured run_cracked(const std::string& name, const std::string& crack_lines) {
  const auto dir = test::temp_dir(name);
  std::ifstream in(std::string(FOURD_SOURCE_DIR) + "/data/scenes/injection_fractures.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = test::replace_once(text, "crack_model = \"budiansky_oconnell\"", crack_lines + "\ncrack_window = \"100 m\"");
  text = test::replace_once(text, "record_length = \"2 s\"", "record_length = \"1.45 s\"");
  text = test::replace_once(text, "[water]\ndepth = \"100 m\"", "[water]\ndepth = \"100 m\"\nvelocity = \"1500 m/s\"");
  text = test::replace_once(text, "[survey]\n", "[survey]\ntype = \"shots\"\nshot_first = \"3500 m\"\nshot_last = \"4000 m\"\nshot_spacing = \"100 m\"\n"
                                               "offset_min = \"0 m\"\noffset_max = \"1000 m\"\nreceiver_spacing = \"200 m\"\n"
                                               "aperture_margin = \"400 m\"\n");
  text += "\n[outputs]\npng = false\nreport = false\ntimeshift = false\n";
  apps::RunOptions opt;
  opt.verbose = false;
  opt.out_dir = dir.string();
  apps::run_scene(scene::load(test::write_file(dir / "s.toml", text)), opt);

  const std::string rp = (dir / "rockphys.h5").string(), se = (dir / "seismic.h5").string();
  Models m;
  Measured out;
  m.vp0 = read_field(rp, "/step_0/vp"), m.vp1 = read_field(rp, "/step_1/vp");
  m.aniso = h5_has(rp, "/step_1/c11");
  if (m.aniso) {
    m.c11 = read_field(rp, "/step_1/c11"), m.c13 = read_field(rp, "/step_1/c13"), m.c33 = read_field(rp, "/step_1/c33");
    m.c55 = read_field(rp, "/step_1/c55"), m.rho = read_field(rp, "/step_1/rho");
    m.tilted = h5_has(rp, "/step_1/c15");
    if (m.tilted) m.c15 = read_field(rp, "/step_1/c15"), m.c35 = read_field(rp, "/step_1/c35");
    for (std::size_t n = 0; m.tilted && n < m.c15.data.size(); ++n) out.tilt = std::max(out.tilt, std::abs(m.c15.data[n]) / m.c11.data[n]);
    const Field c11_0 = read_field(rp, "/step_0/c11"), c33_0 = read_field(rp, "/step_0/c33");
    const int i = static_cast<int>(std::lround((4000 - c11_0.grid.x0) / c11_0.grid.dx));
    const int k = static_cast<int>(std::lround((1450 - c11_0.grid.z0) / c11_0.grid.dz));
    out.c11_change = m.c11(k, i) / c11_0(k, i) - 1, out.c33_change = m.c33(k, i) / c33_0(k, i) - 1;
  }
  const test::Gather b = test::read_gather(se, "/step_0/shots/p"), mo = test::read_gather(se, "/step_1/shots/p");
  const std::size_t n_rec = 6;
  REQUIRE(b.traces == 6 * n_rec);
  // The Ricker (25 Hz) peaks at t0 = 1.5 / f_peak = 60 ms; source and receivers 10 m below the
  // sea surface (z = -90 m); the reservoir's base 1600 m below the seabed. The ray theory's
  // slowness is averaged laterally over the reflection's first Fresnel zone, radius
  // sqrt(lambda L / 2) for the overburden's wavelength (3000 m/s) and the reflector's depth L.
  const double f_peak = 25, t0 = 1.5 / f_peak, fresnel = std::sqrt(3000 / f_peak * 1690 / 2);
  for (std::size_t h = 0; h < n_rec; ++h) {
    const double X = 200.0 * h;
    const std::size_t j = (5 - h) * n_rec + h;  // the shot at 4000 - X / 2, its receiver at offset X
    const RayDelay r = ray_delay(m, 4000, X, -90, 1500, 1600, fresnel);
    // The base reflection in the base gather: its largest |p| within 18 ms of the ray's time;
    // the window +-36 ms about it (the reservoir's top reflects 150 ms earlier, its internal
    // multiple is 150 ms later); the delay searched over [-10, +40] ms.
    const int hw = static_cast<int>(std::lround(0.6 * t0 / b.dt));
    const int nc = static_cast<int>(std::lround((r.t + t0) / b.dt));
    int pk = nc;
    for (int q = nc - hw / 2; q <= nc + hw / 2; ++q)
      if (std::abs(b.trace(j)[q]) > std::abs(b.trace(j)[pk])) pk = q;
    out.offset.push_back(X);
    const int lag_lo = static_cast<int>(std::floor(-0.01 / b.dt)), lag_hi = static_cast<int>(std::ceil(0.04 / b.dt));
    out.shift.push_back(test::xcorr_lag(b.trace(j), mo.trace(j), b.samples, pk - hw, pk + hw + 1, lag_lo, lag_hi, b.dt));
    out.predicted.push_back(r.delay);
  }
  return out;
}

}  // namespace

TEST_CASE("linear-slip fractures make the injected reservoir HTI, and the shots' 4D delay grows with offset as its c_ij say", "[apps][e2e][shots]") {
  const Measured hti = run_cracked("aniso_hti", "crack_model = \"linear_slip\"\ncrack_normal = \"cracks\"");
  const Measured iso = run_cracked("aniso_iso", "crack_model = \"budiansky_oconnell\"");
  std::string table;
  for (std::size_t j = 0; j < hti.offset.size(); ++j)
    table += fmt::format("\n  offset {:4.0f} m: HTI {:.3f} ms (ray theory {:.3f}), isotropic {:.3f} ms (ray theory {:.3f})", hti.offset[j],
                         hti.shift[j] * 1e3, hti.predicted[j] * 1e3, iso.shift[j] * 1e3, iso.predicted[j] * 1e3);
  INFO("x = 4 km, z = 1450 m: c11 " << 100 * hti.c11_change << " %, c33 " << 100 * hti.c33_change << " %; delay of the base "
       "reflection" << table << "\n  growth to 1 km: HTI " << 100 * hti.growth() << " % (ray theory " << 100 * hti.predicted_growth()
       << " %), isotropic " << 100 * iso.growth() << " % (ray theory " << 100 * iso.predicted_growth() << " %); largest |c15| / c11 "
       << hti.tilt);
  // The fractures' normals lie near x: the horizontal stiffness falls more (HTI), and the
  // models were isotropic before them.
  CHECK(hti.c11_change < -0.05);
  CHECK(hti.c11_change < 1.5 * hti.c33_change);
  // The cracks' normals scatter about x: the crack tensor's principal axes tilt cell by cell, so
  // the sets' stiffness carries c15, c35 and the shots run TTI.
  CHECK(hti.tilt > 1e-3);
  // The delays are slowdowns, and the HTI one grows with offset: the qP slowness of vertical
  // cracks rises away from the vertical (ray theory: +20 % at 1 km, the isotropic case +3 %,
  // its longer path alone). Measured +17.1 % and +1.1 % (25 Hz, dx 5 m, order 4) against ray
  // theory's +19.5 % (through c11..c55 and the tilted sets' c15, c35) and +3.0 %. Before the sets
  // tilted (x and z sets only, no c15, c35): +18.8 % against +20.1 %, and at 12 Hz (dx 10 m,
  // order 8) +15.9 % and +5.2 % against +20.1 % and +3.0 %: the finite-
  // frequency wave averages the directions and the cracks' heterogeneity in its Fresnel zone, so
  // it departs from the infinite-frequency ray by a few points, less as the frequency rises.
  // Bound: 5 points of growth (the isotropic case misses the HTI prediction by 19).
  for (std::size_t j = 0; j < hti.offset.size(); ++j) {
    CHECK(hti.shift[j] > 0);
    CHECK(iso.shift[j] > 0);
  }
  CHECK(hti.growth() == Approx(hti.predicted_growth()).margin(0.05));
  CHECK(iso.growth() == Approx(iso.predicted_growth()).margin(0.05));
  CHECK(hti.growth() > iso.growth() + 0.1);
  // The zero-offset delays' level: the ray through the cracks' 100 m averages against the wave
  // through them (measured -4 % for HTI, tilted sets, and -10 % isotropic at 25 Hz, +14 % and +1.5 % at 12 Hz:
  // the cracks' lateral heterogeneity within the Fresnel zone). Bound 15 %.
  CHECK(hti.shift.front() == Approx(hti.predicted.front()).epsilon(0.15));
  CHECK(iso.shift.front() == Approx(iso.predicted.front()).epsilon(0.15));
}
