// Validation cases of the particle DEM (geomech/particles.h), registered in
// geomech::validation_cases() (fourd validate particles.).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "geomech/packing.h"
#include "geomech/particles.h"
#include "geomech/particles_lab.h"
#include "geomech/particles_measure.h"
#include "geomech/random_packing.h"
#include "geomech/validation.h"

namespace fourd::geomech {

particles::Model fig_1_4_particles(double alpha, double dt_fraction) {
  using namespace particles;
  Model m;
  const auto mat = m.add_material({1e9, 0.0, 0.5, 1000.0});
  m.add_disk(0, 0, 1, mat);
  m.add_disk(2, 0, 1, mat);
  Options o;
  o.dt = 1;
  o.local_damping = alpha;
  m.set_options(o);
  m.finish_setup();
  m.fixity()[1] = fix_x | fix_z | fix_rotation;
  m.fx_external()[0] = 1e6;
  o.dt = dt_fraction * m.critical_timestep();
  m.set_options(o);
  return m;
}

namespace {

// u_x(A) per cycle of the Fig 1.4 model.
std::vector<double> fig_1_4_history(double alpha, long cycles) {
  particles::Model m = fig_1_4_particles(alpha, 0.5);
  std::vector<double> u;
  u.reserve(static_cast<std::size_t>(cycles));
  for (long c = 0; c < cycles; ++c) {
    m.cycle(1);
    u.push_back(m.x()[0]);
  }
  return u;
}

long settling_cycles(const std::vector<double>& u, double target, double band) {
  long last = 0;
  for (std::size_t c = 0; c < u.size(); ++c)
    if (std::fabs(u[c] - target) > band) last = static_cast<long>(c) + 1;
  return last;
}

}  // namespace

validation::Result particles_damping_fig_1_4() {
  using validation::Compare;
  validation::Result res;
  const double u_static = 1e6 / 1e9;
  const long cycles = 2000;
  const auto u0 = fig_1_4_history(0.0, cycles), u4 = fig_1_4_history(0.4, cycles), u7 = fig_1_4_history(0.7, cycles);
  res.figures.push_back({"alpha 0.7: u_x after 2000 cycles", u7.back(), u_static, 1e-9, Compare::relative, "m"});
  res.figures.push_back({"alpha 0.4: u_x after 2000 cycles", u4.back(), u_static, 1e-9, Compare::relative, "m"});
  const long s4 = settling_cycles(u4, u_static, 0.01 * u_static), s7 = settling_cycles(u7, u_static, 0.01 * u_static);
  // alpha 0.7 settles (within 1 % for good) no later than alpha 0.4: the thesis's reason for 0.7.
  res.figures.push_back({"cycles to settle within 1 %: alpha 0.7, at most those of alpha 0.4", static_cast<double>(s7), 0.0,
                         static_cast<double>(s4), Compare::at_most, "cycles"});
  // Undamped the oscillation never decays: it swings between 0 and 2 u over the last periods.
  const double hi = *std::max_element(u0.end() - 60, u0.end()), lo = *std::min_element(u0.end() - 60, u0.end());
  res.figures.push_back({"alpha 0: swing (max - min) over the last 60 cycles", hi - lo, 2.0 * u_static, 0.05,
                         Compare::relative, "m"});
  validation::Table t{"u_x of disk A (m) against cycles (omega dt = 1)", {"cycle", "alpha 0", "alpha 0.4", "alpha 0.7"}, {}};
  for (long c : {1L, 2L, 3L, 5L, 10L, 20L, 40L, 80L, 160L, 2000L}) {
    const std::size_t k = static_cast<std::size_t>(c - 1);
    t.rows.push_back({fmt::format("{}", c), fmt::format("{:.6e}", u0[k]), fmt::format("{:.6e}", u4[k]),
                      fmt::format("{:.6e}", u7[k])});
  }
  res.tables.push_back(t);
  res.notes.push_back(fmt::format("settling within 1 %: alpha 0.4 after {} cycles, alpha 0.7 after {}", s4, s7));
  return res;
}

}  // namespace fourd::geomech

namespace fourd::geomech {

namespace {

struct BiaxialOutcome {
  double E = 0, nu = 0;                 // plane stress, from the circle's stress and strain
  double E_wall = 0, nu_wall = 0;       // from the wall's stress and the circle's strain
  double E_error = 0, nu_error = 0;     // standard errors of E and nu over the circles
  double sigma_wall = 0, sigma_circle = 0;
  double sxx_circle = 0;
  long cycles = 0, disks_in_circle = 0;
  double unbalanced = 0;
};

// An unconfined (plane-stress) biaxial test on a bonded sample (thesis §3.3.1.2.1, §3.3.2.2):
// frictionless rigid floor, a servo-controlled top wall at the axial stress `sigma` (Pa), free
// sides; unbreakable contact bonds (the thesis's "high contact bond strength"); statics by
// density scaling (dt = 1) and local damping 0.7 until the unbalanced-force ratio is below
// 1e-7 and the wall within 1e-6 of its target. E and nu from the stress (3.11) and the best-fit
// strain in circles around its centre, by the plane-stress compliance (sigma_xx need not
// vanish exactly there).
BiaxialOutcome biaxial(const std::vector<particles::Disk>& disks, double width, double height, double kn, double ks,
                       double sigma) {
  using namespace particles;
  Model m;
  const auto mat = m.add_material({kn, ks, 0.5, 2630.0});
  BondType cb;
  cb.kind = BondKind::contact;
  cb.normal_strength = cb.shear_strength = 1e300;
  const auto bond = m.add_bond_type(cb);
  for (const Disk& d : disks) m.add_disk(d.x, d.z, d.r, mat);
  Wall floor, top;
  floor.axis = top.axis = Wall::Axis::z;
  floor.kn = top.kn = kn;
  floor.position = height;
  floor.side = -1;
  top.position = 0;
  top.side = 1;
  top.servo_target = sigma;
  top.length = width;
  top.servo_alpha = 0.2;
  m.add_wall(floor);
  m.add_wall(top);
  Options o;
  o.dt = 1;
  o.local_damping = 0.7;
  m.set_options(o);
  m.finish_setup();
  m.install_bonds(bond);
  m.scale_masses(1.0);
  const std::vector<double> x_ref = m.x(), z_ref = m.z();
  BiaxialOutcome out;
  for (long c = 0; c < 400'000; c += 500) {
    m.cycle(500);
    out.cycles = c + 500;
    const double s_wall = m.walls()[1].force / width;
    if (m.unbalanced_ratio() < 1e-7 && std::fabs(s_wall - sigma) < 1e-6 * sigma) break;
  }
  out.unbalanced = m.unbalanced_ratio();
  out.sigma_wall = m.walls()[1].force / width;
  // Five concentric measurement circles (0.2 to 0.4 of the smaller side): a circle samples a
  // lattice's disks and contacts unevenly near its rim (for two disk sizes by up to +-0.3 %
  // here), so E and nu are their mean, with the standard error of that mean.
  std::vector<double> Es, nus;
  CircleStress s;
  for (double f : {0.2, 0.25, 0.3, 0.35, 0.4}) {
    const Circle circle{0.5 * width, 0.5 * height, f * std::min(width, height)};
    s = measure_stress(m, circle);
    const CircleStrain e = measure_strain(m, x_ref, z_ref, circle);
    // Plane-stress compliance, strains compression positive.
    const double szz = s.szz, sxx = s.sxx, ezz = -e.ezz, exx = -e.exx;
    const double E = (szz * szz - sxx * sxx) / (szz * ezz - sxx * exx);
    Es.push_back(E);
    nus.push_back((sxx - E * exx) / szz);
    if (f == 0.3) {
      // The whole sample: the wall's load over the fitted strain (free sides: uniaxial stress on
      // average).
      out.E_wall = out.sigma_wall / ezz;
      out.nu_wall = -exx / ezz;
      out.sigma_circle = s.szz;
      out.sxx_circle = s.sxx;
      out.disks_in_circle = e.n_disks;
    }
  }
  auto mean_and_error = [](const std::vector<double>& v, double& mean, double& error) {
    mean = 0;
    for (double a : v) mean += a;
    mean /= static_cast<double>(v.size());
    double var = 0;
    for (double a : v) var += (a - mean) * (a - mean);
    error = std::sqrt(var / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  };
  mean_and_error(Es, out.E, out.E_error);
  mean_and_error(nus, out.nu, out.nu_error);
  return out;
}

void biaxial_figures(validation::Result& res, const BiaxialOutcome& b, double E_ref, double nu_ref, const char* eqs,
                     double tolerance) {
  using validation::Compare;
  // Tolerance: the lattice's interior deforms affinely (every disk is a centre of symmetry), so
  // the analytic relations hold there exactly; what is left is the geometric nonlinearity of the
  // finite strain (~1e-4 at 10 MPa), the relaxation residual, and the circles' sampling: one
  // circle cuts a lattice unevenly near its rim, by up to +-0.3 % for the two disk sizes of the
  // square packing (+-0.05 % for the hexagonal one), of which a mean of five keeps about half:
  // 1e-3 for one disk size, 3e-3 for two (tolerance, below).
  res.figures.push_back({fmt::format("E (plane stress) in the interior against {}", eqs), b.E / 1e9, E_ref / 1e9, tolerance,
                         Compare::relative, "GPa"});
  res.figures.push_back({fmt::format("nu (plane stress) in the interior against {}", eqs), b.nu, nu_ref, tolerance,
                         Compare::relative, "1"});
  res.figures.push_back({"unbalanced-force ratio at the end (settled)", b.unbalanced, 0.0, 1e-7, Compare::at_most, "1"});
  res.notes.push_back(fmt::format("over five circles: E standard error {:.2g} %, nu {:.2g} %", 100 * b.E_error / b.E,
                                  100 * b.nu_error / b.nu));
  res.notes.push_back(fmt::format("{} cycles, unbalanced-force ratio {:.2g}, {} disks in the circle; there sigma_zz = {:.4g} MPa "
                                  "against the wall's {:.4g} MPa and sigma_xx = {:.3g} MPa (the free edges' boundary layer)",
                                  b.cycles, b.unbalanced, b.disks_in_circle, b.sigma_circle / 1e6, b.sigma_wall / 1e6,
                                  b.sxx_circle / 1e6));
  res.notes.push_back(fmt::format("the whole sample (wall load over the fitted strain): E = {:.4g} GPa, nu = {:.4g}", b.E_wall / 1e9,
                                  b.nu_wall));
}

}  // namespace

// Table 3.2: hexagonal packing, kn = 8.8e10 N/m, ks = 4.4e10 N/m: E = 130.6 GPa, nu = 0.1428
// by (3.22)-(3.23); the thesis's PFC2D biaxial test gave 130.3 GPa and 0.1426. A 60 x 35 disk
// sample (the thesis: 60 x 30 mm of 1 mm disks).
validation::Result particles_biaxial_hexagonal() {
  using validation::Compare;
  const double kn = 8.8e10, ks = 4.4e10, r = 0.5e-3;
  auto run = [&](std::size_t ncol, std::size_t nrow) {
    return biaxial(particles::hexagonal_packing(ncol, nrow, r), 2.0 * ncol * r, 2 * r + (nrow - 1) * r * std::sqrt(3.0), kn, ks,
                   10e6);
  };
  const BiaxialOutcome b = run(60, 35), fine = run(120, 70);
  // (3.22)-(3.23), written out here: geomech does not depend on rockphys (DESIGN.md), whose
  // dem_hexagonal() gives the same.
  const double E_ref = 2.0 * std::sqrt(3.0) * kn * (kn + ks) / (3 * kn + ks), nu_ref = (kn - ks) / (3 * kn + ks);
  validation::Result res;
  biaxial_figures(res, b, E_ref, nu_ref, "(3.22)-(3.23)", 1e-3);
  // The whole sample is softer than its interior by a boundary layer along the free edges and
  // the walls a few disks wide: its share falls as 1 / size. Measured order of the sample's
  // E and nu errors from 60 x 35 to 120 x 70 disks: 1 within 0.3.
  const double eE = std::fabs(b.E_wall / E_ref - 1), eE2 = std::fabs(fine.E_wall / E_ref - 1);
  const double en = std::fabs(b.nu_wall / nu_ref - 1), en2 = std::fabs(fine.nu_wall / nu_ref - 1);
  res.figures.push_back({"order of the whole sample's E error in its size (60 -> 120 disks wide)", std::log2(eE / eE2), 1.0, 0.3,
                         Compare::absolute, "1"});
  res.figures.push_back({"order of the whole sample's nu error in its size", std::log2(en / en2), 1.0, 0.3, Compare::absolute, "1"});
  res.notes.push_back(fmt::format("whole sample E error {:.3g} % at 60 x 35 disks, {:.3g} % at 120 x 70; nu {:.3g} %, {:.3g} %",
                                  100 * (b.E_wall / E_ref - 1), 100 * (fine.E_wall / E_ref - 1), 100 * (b.nu_wall / nu_ref - 1),
                                  100 * (fine.nu_wall / nu_ref - 1)));
  res.notes.push_back("thesis Table 3.2: analytical 130.6 GPa, 0.1428; PFC2D biaxial 130.3 GPa, 0.1426");
  return res;
}

// Table 3.5: the square packing with centre disks (Fig 3.10b), the same kn, ks: E = 150.8 GPa,
// nu = 0.1428 by (3.30)-(3.31); PFC2D 150.3 GPa and 0.1425. 60 x 30 squares.
validation::Result particles_biaxial_square() {
  const double kn = 8.8e10, ks = 4.4e10, r = 0.5e-3;
  const auto disks = particles::square_centred_packing(61, 31, r);
  const double width = 122 * r, height = 62 * r;
  const BiaxialOutcome b = biaxial(disks, width, height, kn, ks, 10e6);
  const double E_ref = 4.0 * kn * (kn + ks) / (3 * kn + ks), nu_ref = (kn - ks) / (3 * kn + ks);  // (3.30)-(3.31)
  validation::Result res;
  biaxial_figures(res, b, E_ref, nu_ref, "(3.30)-(3.31)", 3e-3);
  res.notes.push_back("thesis Table 3.5: analytical 150.8 GPa, 0.1428; PFC2D biaxial 150.3 GPa, 0.1425");
  return res;
}

}  // namespace fourd::geomech

namespace fourd::geomech {

namespace {

// Ricker wavelet, unit peak: (1 - 2 a (t - t0)^2) exp(-a (t - t0)^2), a = (pi f0)^2.
double ricker(double t, double f0, double t0) {
  const double a = 3.14159265358979323846 * 3.14159265358979323846 * f0 * f0, s = (t - t0) * (t - t0);
  return (1 - 2 * a * s) * std::exp(-a * s);
}

// Delay of b against a (same sampling dt) by the cross-correlation's peak, refined by a
// parabola through the peak and its neighbours, s.
double xcorr_delay(const std::vector<double>& a, const std::vector<double>& b, double dt) {
  const long n = static_cast<long>(a.size());
  long best = 0;
  double best_v = -1e300;
  std::vector<double> cc(static_cast<std::size_t>(n), 0.0);
  for (long lag = 0; lag < n; ++lag) {
    double s = 0;
    for (long i = 0; i + lag < n; ++i) s += a[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(i + lag)];
    cc[static_cast<std::size_t>(lag)] = s;
    if (s > best_v) {
      best_v = s;
      best = lag;
    }
  }
  double frac = 0;
  if (best > 0 && best + 1 < n) {
    const double y0 = cc[static_cast<std::size_t>(best - 1)], y1 = cc[static_cast<std::size_t>(best)],
                 y2 = cc[static_cast<std::size_t>(best + 1)];
    frac = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2);
  }
  return (static_cast<double>(best) + frac) * dt;
}

struct WaveSpeeds {
  double vp = 0, vs = 0;
  long disks = 0, cycles = 0;
};

// Phase delay of b against a at frequency f (Hz), near the cross-correlation delay tau0: the
// traces are Hann-windowed over +-1.5 / f0 around their peaks; tau = tau0 + the residual phase of
// B / A e^{i w tau0} over w (unambiguous while |residual| < pi).
double phase_delay(const std::vector<double>& a, const std::vector<double>& b, double dt, double f, double f0, double tau0) {
  const double pi = 3.14159265358979323846, w = 2 * pi * f;
  auto windowed = [&](const std::vector<double>& v) {
    std::size_t peak = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::fabs(v[i]) > std::fabs(v[peak])) peak = i;
    const double half = 1.5 / f0, tp = static_cast<double>(peak) * dt;
    std::vector<double> out(v.size(), 0.0);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double u = (static_cast<double>(i) * dt - tp) / half;
      if (std::fabs(u) < 1) out[i] = v[i] * 0.5 * (1 + std::cos(pi * u));
    }
    return out;
  };
  const std::vector<double> aw = windowed(a), bw = windowed(b);
  double ar = 0, ai = 0, br = 0, bi = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double t = static_cast<double>(i) * dt;
    ar += aw[i] * std::cos(w * t);
    ai -= aw[i] * std::sin(w * t);
    br += bw[i] * std::cos(w * t);
    bi -= bw[i] * std::sin(w * t);
  }
  // B / A = exp(-i w tau): residual phase of (B / A) exp(i w tau0).
  const double qr = br * ar + bi * ai, qi = bi * ar - br * ai;  // B conj(A)
  const double cr = std::cos(w * tau0), ci = std::sin(w * tau0);
  const double residual = std::atan2(qi * cr + qr * ci, qr * cr - qi * ci);
  return tau0 - residual / w;
}

// The dynamic test of thesis §3.3.1.1.1 / §3.3.2.1 with plane waves: a bonded strip (unbreakable
// contact bonds, no damping, physical masses, half the critical step) 110 disk diameters long
// and 240 high; a line of Ricker forces (f0) on its first column, along x for P and along z for
// S; records (vx, resp. vz) averaged over the disks of one column within 10 diameters of the
// strip's middle, at 20 and 80 diameters from the source. A plane wave keeps its shape (no
// spreading), and the edge diffractions from the line's ends reach the receivers later than
// the windows. The speed is the receivers' distance over the phase delay at f0, where the
// windowed pulses carry their energy (at f0 / 4 a window of 3 / f0 holds under a cycle, and the
// phase there is the window's); the lattice's dispersion at f0 is about (k d)^2 / 24: 0.12 % for
// P and 0.27 % for S in the hexagonal packing at 200 kHz (wavelengths 37 and 24 diameters).
// The receivers' distances from the source (in d). periodic: the model is a ring, periodic in
// x and z (a replicated cell): the source is the slab of disks within d of the smallest x and
// the receivers every disk within d/2 of their distance (no edges: a plane wave that runs both
// ways round the ring; the ring must be long enough that the wave going the other way reaches
// the far receiver after the direct one has passed). Otherwise a finite strip: the source is
// the first column (within 0.76 d) and the receivers the disks within 0.26 d of their column
// and 10 d of the strip's middle.
struct WaveSetup {
  double x1_d = 20, x2_d = 80;
  bool periodic = false;
};

// A lattice bonded by unbreakable contact bonds at every touching pair, undamped, at rest.
particles::Model bonded_lattice(const std::vector<particles::Disk>& disks, double kn, double ks, double rho_s,
                                const particles::Periodic& periodic = {}) {
  return particles::bonded_packing(disks, {kn, ks, 0.5, rho_s}, periodic);
}

// eligible: the disks that may be sources or receivers (not the square packing's centre disks).
WaveSpeeds wave_speeds(const particles::Model& base, const std::vector<char>& eligible, double d, double kn,
                       double rho_s, double f0, const WaveSetup& setup = {}) {
  using namespace particles;
  const bool periodic = setup.periodic;
  WaveSpeeds out;
  const std::size_t n = base.n_disks();
  const auto &X = base.x(), &Z = base.z();
  const double xmin = *std::min_element(X.begin(), X.end());
  const double zc = 0.5 * (*std::min_element(Z.begin(), Z.end()) + *std::max_element(Z.begin(), Z.end()));
  for (int mode = 0; mode < 2; ++mode) {  // 0: P (forces along x), 1: S (along z)
    Model m = base;
    Options o = m.options();
    o.dt = 0.5 * m.critical_timestep();
    o.local_damping = o.viscous_damping = o.contact_damping = 0;
    m.set_options(o);
    std::vector<std::size_t> source, rec1, rec2;
    double x1 = 0, x2 = 0;
    for (std::size_t p = 0; p < n; ++p) {
      if (!eligible[p]) continue;
      if (X[p] < xmin + (periodic ? 1.0 : 0.76) * d) source.push_back(p);
      if (!periodic && std::fabs(Z[p] - zc) > 10 * d) continue;
      const double slab = periodic ? 0.5 * d : 0.26 * d;
      if (std::fabs(X[p] - (xmin + setup.x1_d * d)) < slab) {
        rec1.push_back(p);
        x1 += X[p];
      }
      if (std::fabs(X[p] - (xmin + setup.x2_d * d)) < slab) {
        rec2.push_back(p);
        x2 += X[p];
      }
    }
    x1 /= static_cast<double>(rec1.size());
    x2 /= static_cast<double>(rec2.size());
    const double t0 = 1.2 / f0;
    const double v_slow = 0.3 * std::sqrt(kn / rho_s);  // generous: both waves pass the far receiver before
    const double t_end = t0 + 1.5 / f0 + (x2 - xmin) / v_slow;
    std::vector<double> a, b;
    long c = 0;
    auto mean_v = [&](const std::vector<std::size_t>& set) {
      double s = 0;
      for (std::size_t p : set) s += mode == 0 ? m.vx()[p] : m.vz()[p];
      return s / static_cast<double>(set.size());
    };
    // Record until the far receiver's first arrival has passed: 1.5 / f0 after its largest
    // |v| so far, once that exceeds a fifth of the near one's (the reflection from the strip's
    // far end, 30 diameters beyond, comes 60 diameters of travel later).
    double peak_a = 0, peak_b = 0, t_peak_b = 0;
    for (double t = 0; t < t_end; t += o.dt, ++c) {
      const double f = ricker(t, f0, t0);
      for (std::size_t p : source) (mode == 0 ? m.fx_external() : m.fz_external())[p] = f;
      m.cycle(1);
      a.push_back(mean_v(rec1));
      b.push_back(mean_v(rec2));
      peak_a = std::max(peak_a, std::fabs(a.back()));
      if (std::fabs(b.back()) > peak_b) {
        peak_b = std::fabs(b.back());
        t_peak_b = t;
      }
      if (peak_b > 0.2 * peak_a && t > t_peak_b + 1.5 / f0) break;
    }
    const double tau0 = xcorr_delay(a, b, o.dt);
    const double tau = phase_delay(a, b, o.dt, f0, f0, tau0);
    (mode == 0 ? out.vp : out.vs) = (x2 - x1) / tau;
    out.cycles += c;
    out.disks = static_cast<long>(m.n_disks());
  }
  return out;
}

WaveSpeeds wave_speeds(const std::vector<particles::Disk>& disks, double d, double kn, double ks, double rho_s, double f0) {
  std::vector<char> eligible;
  for (const particles::Disk& q : disks) eligible.push_back(q.centre ? 0 : 1);
  return wave_speeds(bonded_lattice(disks, kn, ks, rho_s), eligible, d, kn, rho_s, f0);
}

}  // namespace

// Table 3.1: hexagonal packing, kn = 8.8e10, ks = 4.4e10 N/m, rho_s = 2630 kg/m^3: Vp = 7477 m/s,
// Vs = 4895 m/s by (3.20)-(3.21); the thesis's PFC2D arrivals gave 7418 and 4887 m/s.
validation::Result particles_waves_hexagonal() {
  using validation::Compare;
  const double kn = 8.8e10, ks = 4.4e10, rho_s = 2630, r = 0.5e-3, f0 = 200e3;
  const auto disks = particles::hexagonal_packing(110, 278, r);
  const WaveSpeeds w = wave_speeds(disks, 2 * r, kn, ks, rho_s, f0);
  const double c = 3.0 / (2.0 * 3.14159265358979323846 * rho_s);  // (3.20)-(3.21)
  const double vp = std::sqrt(c * (3 * kn + ks)), vs = std::sqrt(c * (kn + ks));
  validation::Result res;
  // Tolerance: the lattice's dispersion at f0, (k d)^2 / 24 <= 0.3 % (S), and the phase
  // measurement's own error (~0.1 %: the cross-correlation delay and the phase delay differ by
  // that at f0 for P): 0.5 %.
  res.figures.push_back({"Vp, plane-wave phase velocity at f0, against (3.20)", w.vp, vp, 5e-3, Compare::relative, "m/s"});
  res.figures.push_back({"Vs, plane-wave phase velocity at f0, against (3.21)", w.vs, vs, 5e-3, Compare::relative, "m/s"});
  res.notes.push_back(fmt::format("{} disks, {} cycles; thesis Table 3.1: analytical 7477, 4895 m/s; PFC2D 7418, 4887 m/s",
                                  w.disks, w.cycles));
  return res;
}

// §3.5, (3.69)-(3.70): the Cosserat case. With every disk's rotation held (theta = 0), a shear
// wave turns the contacts' branches and stretches their shear springs by the macroscopic
// rotation too: in the hexagonal packing (affine, z = 6) the shear modulus becomes
// sqrt3/4 (kn + 3 ks), Vs^2 = 3 (kn + 3 ks) / (2 pi rho_s) = z (kn + 3 ks) / (4 pi rho_s) (3.69),
// while Vp is (3.70) = (3.20). With ks = 3 kn the S wave outruns the P wave (Vs / Vp =
// sqrt(10 / 6)), which no isotropic rock does: the reason the thesis lets the disks turn.
validation::Result particles_cosserat_3_69() {
  using validation::Compare;
  // A ring: 720 columns by 4 rows of the packing, periodic in x and z (a plane wave without
  // edges or ends; the wave going round the other way reaches the far receiver 160 diameters
  // after the direct one, over 3 wavelengths at f0). f0 300 kHz: the waves are faster than
  // Table 3.1's; their wavelengths here are 33 (P) and 42 (S) diameters.
  const double kn = 8.8e10, ks = 3 * kn, rho_s = 2630, r = 0.5e-3, f0 = 300e3;
  const std::size_t columns = 720, rows = 4;
  const auto disks = particles::hexagonal_packing(columns, rows, r);
  particles::Model m = bonded_lattice(disks, kn, ks, rho_s,
                                      {-r, 2 * r * columns, -r, r * std::sqrt(3.0) * rows});
  for (auto& f : m.fixity()) f |= particles::fix_rotation;
  WaveSetup setup;
  setup.x1_d = 40;
  setup.x2_d = 280;
  setup.periodic = true;
  const WaveSpeeds w = wave_speeds(m, std::vector<char>(m.n_disks(), 1), 2 * r, kn, rho_s, f0, setup);
  const double c = 3.0 / (2.0 * 3.14159265358979323846 * rho_s);
  const double vp = std::sqrt(c * (3 * kn + ks)), vs = std::sqrt(c * (kn + 3 * ks));
  validation::Result res;
  // Tolerance as particles.waves_hexagonal (the lattice's dispersion at f0, (k d)^2 / 24 <= 0.15 %,
  // and the phase measurement): 0.5 %.
  res.figures.push_back({"Vp with rotations held, against (3.70)", w.vp, vp, 5e-3, Compare::relative, "m/s"});
  res.figures.push_back({"Vs with rotations held, against (3.69)", w.vs, vs, 5e-3, Compare::relative, "m/s"});
  res.figures.push_back({"Vs / Vp with rotations held (> 1: S faster than P)", w.vs / w.vp, std::sqrt(10.0 / 6.0), 5e-3,
                         Compare::relative, "1"});
  res.notes.push_back(fmt::format("hexagonal packing, {} disks, kn {:.3g}, ks = 3 kn; {} cycles; with free rotations (3.21) "
                                  "would give Vs = {:.0f} m/s < Vp",
                                  w.disks, kn, w.cycles, std::sqrt(c * (kn + ks))));
  return res;
}

// Table 3.4: the square packing with centre disks: Vp = 7977 m/s, Vs = 5222 m/s by (3.28) and
// (3.29) corrected (rockphys/dem_micromacro.h); PFC2D 7871 and 5148 m/s.
validation::Result particles_waves_square() {
  using validation::Compare;
  const double kn = 8.8e10, ks = 4.4e10, rho_s = 2630, r = 0.5e-3, f0 = 200e3;
  const auto disks = particles::square_centred_packing(111, 241, r);
  const WaveSpeeds w = wave_speeds(disks, 2 * r, kn, ks, rho_s, f0);
  const double c = 1.0 / (3.14159265358979323846 * (2 - std::sqrt(2.0)) * rho_s);
  const double vp = std::sqrt(c * (3 * kn + ks)), vs = std::sqrt(c * (kn + ks));
  validation::Result res;
  res.figures.push_back({"Vp, plane-wave phase velocity at f0, against (3.28)", w.vp, vp, 5e-3, Compare::relative, "m/s"});
  res.figures.push_back({"Vs, plane-wave phase velocity at f0, against (3.29) corrected", w.vs, vs, 5e-3, Compare::relative,
                         "m/s"});
  res.notes.push_back(fmt::format("{} disks, {} cycles; thesis Table 3.4: analytical 7977, 5222 m/s; PFC2D 7871, 5148 m/s",
                                  w.disks, w.cycles));
  return res;
}

}  // namespace fourd::geomech

namespace fourd::geomech {

// Gravity settling of the Table 2.1 model itself (thesis §2.4.1: 31,250 disks of radius 20 m in
// a hexagonal packing, 250 x 125 rows = 10 km x 4.3 km, kn = 24 GN/m, ks = 12 GN/m, friction
// 0.5; density 2650 kg/m^3, not given there) under gravity between rigid walls (zero lateral
// strain) on a rigid floor, statics by density scaling and local damping 0.7.
// Discrete prediction for a hexagonal column under zero lateral strain: every disk of a row is
// alike, nothing moves sideways or turns, and a disk rests on the two below it through contacts
// at 30 deg from the vertical, whose vertical stiffness is
// kn cos^2 30 + ks sin^2 30 each; row j from the top (0-based) carries (j + 1) m g per disk, so
// the gap to row j + 1 closes by (j + 1) m g / ((3 kn + ks) / 2), and the bottom row presses the
// floor by 125 m g / kn. The middle disk of the top row settles by their sum.
particles::Model table_2_1_particles(bool parallel_bonds) {
  using namespace particles;
  const double r = 20, kn = 24e9, ks = 12e9;
  const std::size_t ncol = 250, nrow = 125;
  Model m;
  const auto mat = m.add_material({kn, ks, 0.5, 2650.0});
  for (const Disk& d : hexagonal_packing(ncol, nrow, r)) m.add_disk(d.x, d.z, d.r, mat);
  const double depth = 2 * r + r * std::sqrt(3.0) * (nrow - 1), width = 2 * r * ncol + r;
  Wall left, right, floor;
  left.axis = right.axis = Wall::Axis::x;
  floor.axis = Wall::Axis::z;
  left.position = 0;
  left.side = 1;
  right.position = width;
  right.side = -1;
  floor.position = depth;
  floor.side = -1;
  left.kn = right.kn = floor.kn = kn;
  m.add_wall(left);
  m.add_wall(right);
  m.add_wall(floor);
  Options o;
  o.dt = 1;
  o.gravity_z = 9.81;
  o.local_damping = 0.7;
  m.set_options(o);
  m.finish_setup();
  if (parallel_bonds) {
    BondType pb;
    pb.kind = BondKind::parallel;
    pb.kn = kn / (4.0 * r);
    pb.ks = ks / (4.0 * r);
    pb.tensile_strength = pb.shear_strength_pb = 5e6;
    m.install_bonds(m.add_bond_type(pb));
  }
  o.dt = 0.5 * m.critical_timestep();
  m.set_options(o);
  return m;
}

validation::Result particles_gravity_table_2_1() {
  using namespace particles;
  using validation::Compare;
  const double r = 20, kn = 24e9, ks = 12e9, rho = 2650, g = 9.81;
  const std::size_t ncol = 250, nrow = 125;
  Model m = table_2_1_particles(false);
  const auto disks = hexagonal_packing(ncol, nrow, r);  // the initial positions
  m.scale_masses(1.0);
  long cycles = 0;
  while (cycles < 200'000) {
    m.cycle(1000);
    cycles += 1000;
    if (m.unbalanced_ratio() < 1e-7) break;
  }
  const double mg = rho * 3.14159265358979323846 * r * r * g;
  double predicted = static_cast<double>(nrow) * mg / kn;
  for (std::size_t j = 0; j + 1 < nrow; ++j) predicted += static_cast<double>(j + 1) * mg / ((3 * kn + ks) / 2);
  const std::size_t middle = ncol / 2, near_wall = 1;
  const double settled = m.z()[middle] - disks[middle].z, settled_edge = m.z()[near_wall] - disks[near_wall].z;
  // Tolerance 0.5 %: the prediction is linear (the deepest contacts strain by 2.5e-3 and turn
  // by as much: ~0.1 % of the settlement), and the walls soften the column near them (each row
  // touches one wall: the rows alternate by a radius), an effect that falls with the distance:
  // the middle of a column 48 disks wide settled 1.7 % more than predicted, 12 wide 4.7 % (trial
  // runs with the rows' end disks held in x; docs/validation.md).
  validation::Result res;
  res.figures.push_back({"settlement of the top row's middle disk against the hexagonal column", settled, predicted, 5e-3,
                         Compare::relative, "m"});
  res.figures.push_back({"unbalanced-force ratio at the end (settled)", m.unbalanced_ratio(), 0.0, 1e-7, Compare::at_most, "1"});
  res.notes.push_back(fmt::format("{} disks, {} cycles (density scaling), unbalanced-force ratio {:.2g}; next to the left wall "
                                  "the top row settled {:.4g} m ({:+.2f} %)",
                                  m.n_disks(), cycles, m.unbalanced_ratio(), settled_edge, 100 * (settled_edge / predicted - 1)));
  return res;
}

}  // namespace fourd::geomech

namespace fourd::geomech {

// The Table 3.6 Pbrick: 120 disks (radii uniform over a ratio 1.5) in a 5 x 5 mm periodic cell,
// packed by radius expansion with friction 0.1 (which gives the thesis's z = 3.4) at kn 30e9,
// ks 15e9 N/m to a mean stress 1e-4 kn.
particles::RandomPacking table_3_6_cell(long n_disks, std::uint64_t seed) {
  particles::RandomPackingSpec s;
  s.width = s.height = 5e-3 * std::sqrt(static_cast<double>(n_disks) / 120.0);
  s.n_disks = n_disks;
  s.radius_ratio = 1.5;
  s.kn = 30e9;
  s.ks = 15e9;
  s.friction = 0.1;
  s.seed = seed;
  return particles::random_packing(s);
}

namespace {

// A bonded periodic model of a packed cell (contact bonds that do not break on every touching
// pair, as the thesis's dynamic tests).
particles::Model bonded_cell(const particles::RandomPacking& cell, double kn, double ks, double rho_s) {
  return particles::bonded_packing(cell.disks, {kn, ks, 0.5, rho_s}, {0, cell.width, 0, cell.height}, 0.0);
}

}  // namespace

// Fig 3.12: C22/C11 and C16/C11 of (3.14) per cell against the number of disks per cell. For
// contact normals drawn independently and uniformly, C22 - C11 = kn sum d^2 (-cos 2 theta) and
// C11 = Nc (3 kn + ks) <d^2> / 8, so the spread of C22/C11 - 1 is 8 kn / ((3 kn + ks) sqrt(2 Nc))
// and that of C16/C11 is 8 sqrt((kn^2 / 16 + (kn - ks)^2 / 64) / 2) / ((3 kn + ks) sqrt(Nc)):
// isotropy comes as 1 / sqrt(contacts). A jammed packing's contacts are not independent (each
// disk's contacts balance), which makes it more isotropic, not less: the independent spread is
// an upper bound of the measured one.
validation::Result particles_isotropy_fig_3_12() {
  using validation::Compare;
  const double kn = 30e9, ks = 15e9;
  const std::vector<long> sizes = {16, 36, 64, 144};
  const int seeds = 6;
  validation::Result res;
  validation::Table table{"Fig 3.12: (3.14) of random periodic cells, 6 packings per size",
                          {"disks", "contacts (mean)", "rms C22/C11 - 1", "independent", "rms C16/C11", "independent",
                           "mean C22/C11"},
                          {}};
  validation::Plot plot{"isotropy", "Fig 3.12: isotropy of (3.14) against disks per cell", "disks per cell",
                        "C22/C11, C16/C11", {}};
  validation::Plot::Curve c22{"C22/C11 (each packing)", {}, {}}, c16{"C16/C11 (each packing)", {}, {}};
  validation::Plot::Curve b_hi{"1 + independent spread", {}, {}}, b_lo{"1 - independent spread", {}, {}};
  double worst_ratio22 = 0, worst_ratio16 = 0, sum22 = 0, sum22sq = 0;
  int n_all = 0;
  std::vector<double> rms22_of;
  for (long np : sizes) {
    double s22 = 0, s16 = 0, m22 = 0, nc = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      const particles::RandomPacking cell = table_3_6_cell(np, static_cast<std::uint64_t>(seed));
      const particles::Model m = bonded_cell(cell, kn, ks, 2630);
      const auto C = particles::cell_affine_stiffness(m);
      const double a = C[1][1] / C[0][0], b = C[0][2] / C[0][0];
      s22 += (a - 1) * (a - 1);
      s16 += b * b;
      m22 += a;
      sum22 += a;
      sum22sq += a * a;
      ++n_all;
      nc += 0.5 * cell.coordination * static_cast<double>(np);
      c22.x.push_back(static_cast<double>(np));
      c22.y.push_back(a);
      c16.x.push_back(static_cast<double>(np));
      c16.y.push_back(b);
    }
    nc /= seeds;
    const double rms22 = std::sqrt(s22 / seeds), rms16 = std::sqrt(s16 / seeds);
    const double ind22 = 8 * kn / ((3 * kn + ks) * std::sqrt(2 * nc));
    const double ind16 = 8 * std::sqrt((kn * kn / 16 + (kn - ks) * (kn - ks) / 64) / 2) / ((3 * kn + ks) * std::sqrt(nc));
    worst_ratio22 = std::max(worst_ratio22, rms22 / ind22);
    worst_ratio16 = std::max(worst_ratio16, rms16 / ind16);
    rms22_of.push_back(rms22);
    b_hi.x.push_back(static_cast<double>(np));
    b_hi.y.push_back(1 + ind22);
    b_lo.x.push_back(static_cast<double>(np));
    b_lo.y.push_back(1 - ind22);
    table.rows.push_back({fmt::format("{}", np), fmt::format("{:.1f}", nc), fmt::format("{:.4f}", rms22),
                          fmt::format("{:.4f}", ind22), fmt::format("{:.4f}", rms16), fmt::format("{:.4f}", ind16),
                          fmt::format("{:.4f}", m22 / seeds)});
  }
  const double mean22 = sum22 / n_all, se22 = std::sqrt((sum22sq / n_all - mean22 * mean22) / (n_all - 1));
  // The rms of 6 packings scatters by ~1 / sqrt(12) = 29 % of itself: the bound is asserted on
  // the worst size with that margin (1.3 x the independent spread) ...
  res.figures.push_back({"rms C22/C11 - 1 over the independent-contact spread, worst size", worst_ratio22, 1.0, 1.3,
                         Compare::at_most, "1"});
  res.figures.push_back({"rms C16/C11 over the independent-contact spread, worst size", worst_ratio16, 1.0, 1.3,
                         Compare::at_most, "1"});
  // ... and the fall with size: 144 disks against 16 (9 x the contacts: 1/3 expected).
  res.figures.push_back({"rms C22/C11 - 1 at 144 disks over that at 16 (1/sqrt(9) for independent contacts)",
                         rms22_of.back() / rms22_of.front(), 1.0 / 3.0, 0.6, Compare::at_most, "1"});
  // No bias between x and z: the mean of the 24 packings' C22/C11 within 3 standard errors of 1.
  res.figures.push_back({"mean C22/C11 over all packings", mean22, 1.0, 3 * se22, Compare::absolute, "1"});
  res.tables.push_back(table);
  plot.curves = {c22, c16, b_hi, b_lo};
  res.plots.push_back(plot);
  res.notes.push_back("thesis: around 100 disks per Pbrick give isotropy (Fig 3.12, one packing per size); here 6 packings per "
                      "size (friction 0.1 while packing, radius ratio 1.5)");
  return res;
}

// Table 3.6: the random packing, kn 30e9, ks 15e9 N/m, rho_s 2630 kg/m^3, z = 3.4: (3.43)-(3.44)
// give Vp 3286, Vs 2151 m/s; PFC2D's arrivals 3111, 2040 m/s. The dynamic test of §3.4.1 with
// plane waves: the Pbrick, bonded and settled, replicated with its state into a ring 720 mean
// diameters round, periodic in x and z (a plane wave with no edges or ends), 80 kHz Ricker line
// forces, receivers at 40 and 280 mean diameters. The references:
//  - the cell's static relaxed stiffness (cell_relaxed_stiffness: the disks free to move
//    non-affinely) with the density of the disks that carry the wave (rattlers excluded): the
//    long-wave limit the plane wave must approach;
//  - the affine (3.14) stiffness of the same contacts, an upper bound (Voigt);
//  - (3.43)-(3.44) at the cell's own z, and the thesis's figures, for context.
validation::Result particles_waves_random() {
  using validation::Compare;
  const double kn = 30e9, ks = 15e9, rho_s = 2630, f0 = 80e3;
  const particles::RandomPacking cell = table_3_6_cell(120, 1);
  const particles::Model m = bonded_cell(cell, kn, ks, rho_s);
  const auto C = particles::cell_affine_stiffness(m);
  const particles::RelaxedStiffness R = particles::cell_relaxed_stiffness(m);
  // density of the connected disks
  std::vector<int> contacts(m.n_disks(), 0);
  for (std::size_t k = 0; k < m.n_pairs(); ++k) {
    const auto v = m.pair(k);
    if (v.touching) ++contacts[v.i], ++contacts[v.j];
  }
  double mass = 0, mass_all = 0;
  for (std::size_t p = 0; p < m.n_disks(); ++p) {
    mass_all += m.physical_mass()[p];
    if (contacts[p] > 0) mass += m.physical_mass()[p];
  }
  const double area = cell.width * cell.height, rho = mass / area, rho_all = mass_all / area;
  const double vp_static = std::sqrt(R.c[0][0] / rho), vs_static = std::sqrt(R.c[2][2] / rho);
  const double vp_affine = std::sqrt(C[0][0] / rho), vs_affine = std::sqrt(C[2][2] / rho);
  const double z = cell.coordination, pi = 3.14159265358979323846;
  const double vp_343 = std::sqrt(z / (4 * pi * rho_s) * (3 * kn + ks)), vs_344 = std::sqrt(z / (4 * pi * rho_s) * (kn + ks));
  const double d = 2 * cell.mean_radius;
  // The bonded cell settled (its shear springs start from zero, the packing's friction had
  // carried part of the load): density scaling and local damping to an unbalanced-force ratio of
  // 1e-9, then at rest with physical masses, replicated with its state into a ring 720 mean
  // diameters round (the wave going the other way reaches the far receiver 160 diameters after
  // the direct one, over 2 P wavelengths).
  particles::Model settled = m;
  particles::settle_statically(settled, 1e-9);
  settled.physical_masses();
  std::fill(settled.vx().begin(), settled.vx().end(), 0.0);
  std::fill(settled.vz().begin(), settled.vz().end(), 0.0);
  std::fill(settled.w().begin(), settled.w().end(), 0.0);
  const double settle_ratio = settled.unbalanced_ratio();
  const long settle_cycles = settled.cycles_done();
  const long n_bricks = static_cast<long>(std::ceil(720 * d / cell.width));
  const particles::Model ring = settled.replicate(n_bricks, 1);
  WaveSetup setup;
  setup.x1_d = 40;
  setup.x2_d = 280;
  setup.periodic = true;
  const WaveSpeeds w = wave_speeds(ring, std::vector<char>(ring.n_disks(), 1), d, kn, rho_s, f0, setup);
  validation::Result res;
  // Tolerance 3 %: the wave at 80 kHz (P wavelength ~70 mean diameters, ~7 bricks) is not quite
  // the long-wave limit; dispersion raises the phase velocity toward the affine one as the
  // frequency rises (measured: docs/validation.md).
  res.figures.push_back({"Vp, plane-wave phase velocity at 80 kHz, against the cell's static relaxed sqrt(C11/rho)", w.vp,
                         vp_static, 3e-2, Compare::relative, "m/s"});
  res.figures.push_back({"Vs, plane-wave phase velocity at 80 kHz, against the cell's static relaxed sqrt(C66/rho)", w.vs,
                         vs_static, 3e-2, Compare::relative, "m/s"});
  res.figures.push_back({"relaxed C11 over the affine (3.14) C11 (at most 1: the Voigt bound)", R.c[0][0] / C[0][0], 1.0, 1.0,
                         Compare::at_most, "1"});
  res.figures.push_back({"relaxed C66 over the affine (3.14) C66", R.c[2][2] / C[2][2], 1.0, 1.0, Compare::at_most, "1"});
  // Reciprocity of the relaxed stiffness (Maxwell-Betti): C12 = C21 to the relaxation's
  // tolerance (unbalanced ratio 1e-7 against stresses of ~1e-4 of the moduli: ~1e-3).
  res.figures.push_back({"relaxed |C12 - C21| / C11 (reciprocity)", std::fabs(R.c[0][1] - R.c[1][0]) / R.c[0][0], 0.0, 2e-3,
                         Compare::at_most, "1"});
  // The coordination the packing reaches: the seeds' spread is +-0.1 (3.30 to 3.45 over seeds 1-3).
  res.figures.push_back({"coordination number z = 2 Nc / Np of the cell, against the thesis's", z, 3.4, 0.15,
                         Compare::absolute, "1"});
  validation::Table t{"Table 3.6 with the cell's own z", {"", "Vp m/s", "Vs m/s"}, {}};
  auto row = [&](const std::string& what, double vp, double vs) {
    t.rows.push_back({what, fmt::format("{:.0f}", vp), fmt::format("{:.0f}", vs)});
  };
  row(fmt::format("(3.43)-(3.44) at z = {:.3f}", z), vp_343, vs_344);
  row("thesis (3.43)-(3.44), z = 3.4", 3286, 2151);
  row("affine (3.14) of the cell", vp_affine, vs_affine);
  row("static relaxed, the cell", vp_static, vs_static);
  row("plane waves at 80 kHz (this run)", w.vp, w.vs);
  row("thesis PFC2D arrivals", 3111, 2040);
  res.tables.push_back(t);
  res.notes.push_back(fmt::format("cell: {} disks, porosity {:.4f}, z {:.3f}, {} rattlers (density {:.0f} of {:.0f} kg/m^3 "
                                  "carries the wave); settled in {} cycles to an unbalanced ratio {:.2g}; ring of {} bricks, {} disks, {} "
                                  "cycles; static relaxation {} cycles",
                                  cell.disks.size(), cell.porosity, z, cell.rattlers, rho, rho_all, settle_cycles,
                                  settle_ratio, n_bricks, w.disks, w.cycles, R.cycles));
  res.notes.push_back(fmt::format("against (3.43)-(3.44) at the cell's z: plane waves {:+.1f} % (Vp), {:+.1f} % (Vs); the "
                                  "thesis's PFC2D -5.3 %, -5.2 %",
                                  100 * (w.vp / vp_343 - 1), 100 * (w.vs / vs_344 - 1)));
  return res;
}

// Thesis §3.4.2, (3.47) and Fig 3.16: a loose packing's static Poisson's ratio against ks / kn
// (kn fixed), a logarithm; the thesis's PFC2D sample: A = -0.172, B = 0.091, with nu beyond
// the dense packings' limit 1/3 at small ks / kn. Here the Table 3.6 Pbrick (120 disks, packed
// with friction 0.1), bonded, its relaxed static stiffness at ks / kn 0.05 to 2; then the
// calibration to Table 2.1's E, nu (2D uniaxial stress) measured back.
validation::Result particles_loose_packing_3_47() {
  using validation::Compare;
  const double E_ps = 35.07403e9 / (1 - 0.125 * 0.125), nu_ps = 0.125 / (1 - 0.125);
  const particles::LoosePackingCalibration c = particles::calibrate_loose_packing(E_ps, nu_ps, {});
  validation::Result res;
  // A: the seeds 1-3 give -0.175, -0.165, -0.188 (std 0.012): the sample's own spread, 2.5 of it
  res.figures.push_back({"(3.47) A, the slope of nu in ln(ks / kn), against the thesis's", c.A, -0.172, 0.03, Compare::absolute, "1"});
  res.figures.push_back({"1/3 - nu at ks / kn = 0.05 (below 0: beyond the dense packings' limit, Fig 3.16)",
                         1.0 / 3 - c.points.front().nu, 0.0, 0.0, Compare::at_most, "1"});
  // the logarithm's residual over ks / kn 0.05-2 (measured 0.014-0.027 over the seeds)
  res.figures.push_back({"(3.47)'s largest residual over the tested ratios", c.worst, 0.0, 0.04, Compare::at_most, "1"});
  // nu and E between two tested ratios linear in ln(ks / kn): the curvature of nu over a step
  // of ln 1.43-2 leaves up to ~1e-3 (measured 7e-4); E to 0.5 % (measured 0.1 %)
  res.figures.push_back({"calibrated to Table 2.1: nu measured back against the target", c.nu, nu_ps, 2e-3, Compare::absolute, "1"});
  res.figures.push_back({"calibrated to Table 2.1: E measured back against the target", c.E * 1e-9, E_ps * 1e-9, 5e-3,
                         Compare::relative, "GPa"});
  validation::Table t{"the Pbrick's static E and nu against ks / kn (kn 1e10 N/m)", {"ks / kn", "E GPa", "nu", "(3.47) fit"}, {}};
  for (const auto& p : c.points)
    t.rows.push_back({fmt::format("{:g}", p.ks_kn), fmt::format("{:.4g}", p.E * 1e-9), fmt::format("{:.4f}", p.nu),
                      fmt::format("{:.4f}", c.A * std::log(p.ks_kn) + c.B)});
  res.tables.push_back(t);
  res.notes.push_back(fmt::format("Pbrick: {} disks, porosity {:.3f}, z {:.2f}, {} rattlers; A = {:.4f}, B = {:.4f} (thesis -0.172, "
                                  "0.091: B varies from sample to sample, 0.14-0.21 over seeds 1-3)",
                                  c.disks, c.porosity, c.coordination, c.rattlers, c.A, c.B));
  res.notes.push_back(fmt::format("Table 2.1 (E {:.4g} GPa, nu {:.4f} in 2D uniaxial stress): kn {:.4g} N/m, ks {:.4g} N/m (ks / kn "
                                  "{:.4g}) give E {:.4g} GPa, nu {:.4f}; the dense hexagonal packing needs kn 24e9, ks 12e9",
                                  E_ps * 1e-9, nu_ps, c.kn, c.ks, c.ks_kn, c.E * 1e-9, c.nu));
  return res;
}

}  // namespace fourd::geomech
