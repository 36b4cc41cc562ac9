// `fourd calibrate`: see calibrate.h.
#include "apps/calibrate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "apps/geomech_inputs.h"
#include "apps/render.h"
#include "core/error.h"
#include "rockphys/dem_micromacro.h"

namespace fourd::apps {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt3 = 1.7320508075688772;

double mean(const double r[2]) { return 0.5 * (r[0] + r[1]); }
double spread(const double r[2]) { return r[0] + r[1] > 0 ? (r[1] - r[0]) / (r[1] + r[0]) : 0.0; }

geomech::particles::BondedRock rock_of(const MaterialCalibration& c, double sigma_c, double tau_c, unsigned seed) {
  geomech::particles::BondedRock r;
  r.kn = c.kn;
  r.ks = c.ks;
  r.friction = c.friction;
  r.density = c.rho / (kPi / (2 * kSqrt3));  // the disks' density (does not change a static answer)
  r.tensile[0] = sigma_c * (1 - c.spread_tensile);
  r.tensile[1] = sigma_c * (1 + c.spread_tensile);
  r.shear[0] = tau_c * (1 - c.spread_shear);
  r.shear[1] = tau_c * (1 + c.spread_shear);
  r.seed = seed;
  return r;
}

// The curve's initial slope: least squares over its increments before the first bond broke
// (at most the first eight), of the stress change from the confinement against the strain.
double initial_slope(const geomech::particles::LabCurve& c) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  long n = 0;
  for (std::size_t k = 0; k < c.strain.size() && k < 8 && c.broken[k] == c.broken[0]; ++k, ++n) {
    sx += c.strain[k], sy += c.stress[k], sxx += c.strain[k] * c.strain[k], sxy += c.strain[k] * c.stress[k];
  }
  if (n < 2) return 0.0;
  const double d = static_cast<double>(n) * sxx - sx * sx;
  return d > 0 ? (static_cast<double>(n) * sxy - sx * sy) / d : 0.0;
}

std::string mpa(double pa) { return fmt::format("{:.4g} MPa", pa * 1e-6); }

}  // namespace

std::vector<MaterialCalibration> calibrate_particles(const scene::Scene& s, const CalibrateOptions& o, std::ostream& log) {
  using namespace geomech::particles;
  const geomech::GeomechInputs in = engine_inputs(s);
  for (const std::string& name : o.materials) {
    bool found = false;
    for (const auto& mm : in.materials) found = found || mm.name == name;
    if (!found) throw InputError(fmt::format("calibrate --material {}: no such material in the scene", name));
  }
  if (o.max_trials < 2) throw InputError(fmt::format("calibrate --trials {}: at least 2", o.max_trials));
  if (o.confinements.empty())
    throw InputError("calibrate: no --confinement: the envelope needs at least one confined biaxial test (default 5, 10, 20 MPa)");
  for (double pc : o.confinements)
    if (!(pc > 0)) throw InputError(fmt::format("calibrate --confinement {:g} Pa: must be > 0 (0 is the UCS test, always run)", pc));
  std::vector<MaterialCalibration> out;
  for (const auto& mm : in.materials) {
    const bool asked = std::find(o.materials.begin(), o.materials.end(), mm.name) != o.materials.end();
    if (!o.materials.empty() && !asked) continue;
    if (!mm.strength.given) {
      if (asked)
        throw InputError(fmt::format("calibrate: materials.{} has no cohesion and friction_angle: the targets of the calibration "
                                     "are its strengths (cohesion, friction_angle, tensile_strength)",
                                     mm.name));
      continue;
    }
    if (!asked && !(mean(mm.strength.tensile) > 0)) {
      log << fmt::format("calibrate: materials.{} skipped: no tensile_strength (the Brazilian test's target)\n", mm.name);
      continue;
    }
    // a range whose low end is 0 would give bonds of no strength (they break at once)
    for (const auto& [key, range] : {std::pair<const char*, const double*>{"tensile_strength", mm.strength.tensile},
                                     std::pair<const char*, const double*>{"cohesion", mm.strength.cohesion}})
      if (range[0] <= 0 && range[1] > 0)
        throw InputError(fmt::format("calibrate: materials.{}.{} = [{:g}, {:g}] Pa: the low end must be > 0 (its relative spread "
                                     "carries to the bonds', and a bond of no strength breaks at once)",
                                     mm.name, key, range[0], range[1]));
    MaterialCalibration c;
    c.name = mm.name;
    c.E = mm.E, c.nu = mm.nu, c.rho = mm.rho;
    c.T_target = mean(mm.strength.tensile);
    c.S_target = mean(mm.strength.cohesion);
    c.phi_target = mean(mm.strength.friction);
    if (!(c.T_target > 0))
      throw InputError(fmt::format("calibrate: materials.{}.tensile_strength = {:g} Pa: the Brazilian test's target must be > 0",
                                   mm.name, c.T_target));
    if (!(c.S_target > 0))
      throw InputError(fmt::format("calibrate: materials.{}.cohesion = {:g} Pa: the UCS's target needs a cohesion > 0", mm.name,
                                   c.S_target));
    c.ucs_target = 2 * c.S_target * std::cos(c.phi_target) / (1 - std::sin(c.phi_target));
    c.spread_tensile = spread(mm.strength.tensile);
    c.spread_shear = spread(mm.strength.cohesion);
    try {
      const HexagonalStiffness k = hexagonal_stiffness(mm.E, mm.nu, mm.rho);
      c.kn = k.kn, c.ks = k.ks;
    } catch (const InputError& e) {
      throw InputError(fmt::format("calibrate: materials.{}: {}", mm.name, e.what()));
    }
    c.E_plane_stress = 2 * kSqrt3 * c.kn * (c.kn + c.ks) / (3 * c.kn + c.ks);  // (3.22)
    {
      const scene::Material& sm = s.materials.at(mm.name);
      const double rho_s = mm.rho / (kPi / (2 * kSqrt3));
      if (sm.vp / sm.vs <= kSqrt3) {
        const rockphys::ContactStiffness2 d = rockphys::dem_inverse_from_velocities(rockphys::Packing::hexagonal, sm.vp, sm.vs, rho_s);
        c.dynamic = fmt::format("kn {:.4g} N/m, ks {:.4g} N/m from Vp {:g} m/s, Vs {:g} m/s by (3.20)-(3.21) (static / dynamic kn "
                                "{:.3g}); the engine uses the static ones",
                                d.kn, d.ks, sm.vp, sm.vs, c.kn / d.kn);
      } else {
        c.dynamic = fmt::format("none from Vp {:g} m/s, Vs {:g} m/s: Vp / Vs = {:.3g} exceeds the hexagonal packing's sqrt3 "
                                "(ks < 0); the engine uses the static E, nu",
                                sm.vp, sm.vs, sm.vp / sm.vs);
      }
    }
    // the material's contact_friction when given, else tan(phi) (the engine's first guess), at
    // most the scene's limit 10
    c.friction = mm.bonds.friction >= 0 ? mm.bonds.friction : std::min(10.0, std::tan(c.phi_target));
    const double h_target = c.ucs_target / c.T_target;
    log << fmt::format("calibrate {}: E {:.4g} GPa, nu {:.3g} -> kn {:.4g} N/m, ks {:.4g} N/m; targets T {}, UCS {} (S {}, phi "
                       "{:.1f} deg), UCS / T {:.3g}\n",
                       c.name, c.E * 1e-9, c.nu, c.kn, c.ks, mpa(c.T_target), mpa(c.ucs_target), mpa(c.S_target),
                       c.phi_target * 180 / kPi, h_target);
    // one evaluation at r, sigma_c = T (the unconfined tests scale with the strengths)
    auto trial = [&](double r) {
      const BondedRock rock = rock_of(c, c.T_target, r * c.T_target, s.geomech.seed);
      const LabCurve b = brazilian_test(rock, o.lab), u = biaxial_strength_test(rock, 0, o.lab);
      CalibrationTrial t{r, c.T_target, r * c.T_target, b.peak, u.peak, u.tensile_breaks, u.shear_breaks};
      log << fmt::format("  trial {}: tau_c / sigma_c = {:.4g}: T {}, UCS {} (UCS / T {:.3g}; the UCS test broke {} tensile, {} "
                         "shear bonds)\n",
                         c.trials.size() + 1, r, mpa(t.T), mpa(t.ucs), t.ucs / t.T, t.ucs_tensile_breaks, t.ucs_shear_breaks);
      c.trials.push_back(t);
      return t.ucs / t.T;
    };
    // r from the engine's first guess (cohesion over tensile strength), doubled or halved
    // toward UCS / T until bracketed, then bisected in log r
    double r = c.S_target / c.T_target;
    double h = trial(r);
    double lo_r = 0, hi_r = 0;  // the largest r with h below the target, the smallest above it
    auto bracket = [&](double rr, double hh) {
      if (hh < h_target) lo_r = std::max(lo_r, rr);
      else hi_r = hi_r > 0 ? std::min(hi_r, rr) : rr;
    };
    bracket(r, h);
    while (static_cast<int>(c.trials.size()) < o.max_trials && std::fabs(h / h_target - 1) > o.tolerance) {
      const bool bracketed = lo_r > 0 && hi_r > 0;
      r = bracketed ? std::sqrt(lo_r * hi_r) : h < h_target ? 2 * r : 0.5 * r;
      const double prev = h;
      h = trial(r);
      bracket(r, h);
      // not bracketed and UCS / T no longer moves with r: the packing's limit
      if (!bracketed && !(lo_r > 0 && hi_r > 0) && std::fabs(h - prev) < 0.01 * std::fabs(prev)) break;
    }
    // the trial closest to UCS / T, scaled by least squares in the two relative errors; then
    // measured at the scaled strengths and scaled again (the tests scale with the strengths
    // only nearly: a perfect lattice's bifurcation at the peak is sensitive to the geometry's
    // nonlinearity), at most three times
    const CalibrationTrial* best = &c.trials.front();
    for (const auto& t : c.trials)
      if (std::fabs(std::log(t.ucs / t.T / h_target)) < std::fabs(std::log(best->ucs / best->T / h_target))) best = &t;
    double T_m = best->T, U_m = best->ucs;
    c.sigma_c = best->sigma_c;
    c.tau_c = best->tau_c;
    geomech::particles::LabCurve brazil, ucs_curve;
    for (int pass = 0; pass < 3; ++pass) {
      const double a = T_m / c.T_target, b = U_m / c.ucs_target;
      const double lambda = (a + b) / (a * a + b * b);
      c.sigma_c *= lambda;
      c.tau_c *= lambda;
      const BondedRock rock = rock_of(c, c.sigma_c, c.tau_c, s.geomech.seed);
      brazil = brazilian_test(rock, o.lab);
      ucs_curve = biaxial_strength_test(rock, 0, o.lab);
      T_m = brazil.peak, U_m = ucs_curve.peak;
      log << fmt::format("  scaled: sigma_c {}, tau_c {}: T {}, UCS {}\n", mpa(c.sigma_c), mpa(c.tau_c), mpa(T_m), mpa(U_m));
      const double a2 = T_m / c.T_target, b2 = U_m / c.ucs_target;
      if (std::fabs(a2 / b2 - 1) > 2 * o.tolerance) {
        // UCS / T not met: stop once the scale is (the least-squares optimum of this r)
        if (std::fabs((a2 + b2) / (a2 * a2 + b2 * b2) - 1) < 0.5 * o.tolerance) break;
      } else if (std::fabs(a2 - 1) <= o.tolerance && std::fabs(b2 - 1) <= o.tolerance) {
        break;
      }
    }
    c.T = T_m;
    c.ucs = U_m;
    c.curves.push_back(brazil);
    c.curves.push_back(ucs_curve);
    c.sigma3.push_back(0);
    c.sigma1.push_back(c.ucs);
    const BondedRock rock = rock_of(c, c.sigma_c, c.tau_c, s.geomech.seed);
    for (double pc : o.confinements) {
      c.curves.push_back(biaxial_strength_test(rock, pc, o.lab));
      c.sigma3.push_back(pc);
      c.sigma1.push_back(c.curves.back().peak);
      log << fmt::format("  biaxial at {}: peak sigma_1 {}\n", mpa(pc), mpa(c.curves.back().peak));
    }
    // the elastic check: the first confined test's initial slope (every contact compressed, so
    // the contact springs and the bonds both act, as (3.22) assumes), else the unconfined one's
    c.E_measured = initial_slope(c.curves.size() > 2 ? c.curves[2] : c.curves[1]);
    // tests that ran out of increments before the sample failed measured no strength
    std::string unfinished;
    for (const auto& cv : c.curves)
      if (!cv.stopped_after_peak)
        unfinished += fmt::format("{}{} at {}", unfinished.empty() ? "" : ", ", cv.test, mpa(cv.confinement));
    // the envelope from the confined tests (the thesis's Fig 3.20-3.21), the UCS too when fewer
    // than two confinements
    if (o.confinements.size() >= 2)
      c.envelope = fit_mohr_coulomb(std::vector<double>(c.sigma3.begin() + 1, c.sigma3.end()),
                                    std::vector<double>(c.sigma1.begin() + 1, c.sigma1.end()));
    else
      c.envelope = fit_mohr_coulomb(c.sigma3, c.sigma1);
    double h_lo = 1e300, h_hi = 0;
    double r_lo = 1e300, r_hi = 0;
    for (const auto& t : c.trials) {
      h_lo = std::min(h_lo, t.ucs / t.T), h_hi = std::max(h_hi, t.ucs / t.T);
      r_lo = std::min(r_lo, t.ratio), r_hi = std::max(r_hi, t.ratio);
    }
    const double eT = c.T / c.T_target - 1, eU = c.ucs / c.ucs_target - 1;
    // the envelope's friction angle is not a target (the contact friction is kept): say so when
    // it misses by more than 5 deg
    const std::string phi_note =
        std::fabs(c.envelope.friction_angle - c.phi_target) > 5 * kPi / 180
            ? fmt::format(". The biaxial envelope's friction angle is {:.1f} deg against the rock's {:.1f} deg: the bonds' "
                          "strengths set the confined peaks, the contacts' friction (tan phi) acts only once they broke",
                          c.envelope.friction_angle * 180 / kPi, c.phi_target * 180 / kPi)
            : "";
    if (std::fabs(eT) <= 2 * o.tolerance && std::fabs(eU) <= 2 * o.tolerance)
      c.verdict = fmt::format("T and UCS met: T within {:+.1f} %, UCS within {:+.1f} %{}", 100 * eT, 100 * eU, phi_note);
    else
      c.verdict = fmt::format(
          "not met: T {:+.1f} %, UCS {:+.1f} %. The target's UCS / T is {:.3g}; the packing's over the trials (tau_c / sigma_c "
          "from {:.3g} to {:.3g}) ranged {:.3g} to {:.3g}{}: the strengths minimise the sum of the two squared relative errors",
          100 * eT, 100 * eU, h_target, r_lo, r_hi, h_lo, h_hi,
          h_target > h_hi ? ", below the target's: the unconfined test's splitting by the bonds' tension caps it"
          : h_target < h_lo ? ", above the target's"
                            : "") + phi_note;
    if (!unfinished.empty())
      c.verdict += fmt::format(". Warning: {} ran out of increments before failing (its peak is a lower bound)", unfinished);
    log << fmt::format("  {}: sigma_c {}, tau_c {}: {}\n", c.name, mpa(c.sigma_c), mpa(c.tau_c), c.verdict);
    out.push_back(std::move(c));
  }
  if (out.empty())
    throw InputError("calibrate: no material of the scene has a strength to calibrate to (cohesion, friction_angle and "
                     "tensile_strength > 0)");
  return out;
}

std::vector<std::string> calibration_lines(const MaterialCalibration& c) {
  std::vector<std::string> l;
  l.push_back(fmt::format("material {}", c.name));
  l.push_back(fmt::format("  elastic: E {:.4g} GPa, nu {:.3g} (plane strain) -> kn {:.4g} N/m, ks {:.4g} N/m by (3.15)-(3.17)",
                          c.E * 1e-9, c.nu, c.kn, c.ks));
  l.push_back("  dynamic: " + c.dynamic);
  l.push_back(fmt::format("  {} test's initial slope {:.4g} GPa against (3.22) {:.4g} GPa = E / (1 - nu^2) ({:+.2f} %)",
                          c.sigma3.size() > 1 ? "the first confined" : "the unconfined", c.E_measured * 1e-9,
                          c.E_plane_stress * 1e-9, 100 * (c.E_measured / c.E_plane_stress - 1)));
  l.push_back(fmt::format("  bonds: sigma_c {} (spread +-{:.0f} %), tau_c {} (+-{:.0f} %), contact friction {:.4g}", mpa(c.sigma_c),
                          100 * c.spread_tensile, mpa(c.tau_c), 100 * c.spread_shear, c.friction));
  l.push_back(fmt::format("  {:<28} {:>12} {:>12} {:>9}", "", "measured", "target", "error"));
  auto row = [&](const char* what, double m, double t, double scale, const char* unit) {
    l.push_back(fmt::format("  {:<28} {:>12} {:>12} {:>8.1f}%", what, fmt::format("{:.4g} {}", m * scale, unit),
                            fmt::format("{:.4g} {}", t * scale, unit), 100 * (m / t - 1)));
  };
  row("T, Brazilian (3.48)", c.T, c.T_target, 1e-6, "MPa");
  row("UCS, unconfined biaxial", c.ucs, c.ucs_target, 1e-6, "MPa");
  row("S, envelope of the biaxials", c.envelope.cohesion, c.S_target, 1e-6, "MPa");
  row("phi, envelope", c.envelope.friction_angle, c.phi_target, 180 / kPi, "deg");
  std::string tests;
  for (std::size_t k = 0; k < c.sigma3.size(); ++k) tests += fmt::format(" {:.3g}/{:.4g}", c.sigma3[k] * 1e-6, c.sigma1[k] * 1e-6);
  l.push_back(fmt::format("  biaxial peaks sigma_3/sigma_1 (MPa):{}; the envelope's largest residual {}", tests,
                          mpa(c.envelope.worst_residual)));
  l.push_back("  " + c.verdict);
  return l;
}

std::string calibrated_scene_text(const std::string& text, const std::vector<MaterialCalibration>& cal) {
  std::vector<std::string> lines;
  {
    std::istringstream is(text);
    for (std::string line; std::getline(is, line);) {
      if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF files
      lines.push_back(line);
    }
  }
  const std::regex key(R"(^\s*(bond_tensile_strength|bond_shear_strength|contact_friction)\s*=.*$)");
  auto strength = [](double mean, double sp) {
    if (sp == 0) return fmt::format("\"{:.4g} MPa\"", mean * 1e-6);
    return fmt::format("[\"{:.4g} MPa\", \"{:.4g} MPa\"]", mean * (1 - sp) * 1e-6, mean * (1 + sp) * 1e-6);
  };
  for (const MaterialCalibration& c : cal) {
    const std::regex header("^\\s*\\[\\s*materials\\.\"?" + std::regex_replace(c.name, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                            "\"?\\s*\\]\\s*(#.*)?$");
    std::size_t h = lines.size();
    for (std::size_t k = 0; k < lines.size(); ++k)
      if (std::regex_match(lines[k], header)) h = k;
    if (h == lines.size())
      throw InputError(fmt::format("calibrate: the scene's text has no [materials.{}] table to write the micro-parameters into", c.name));
    std::size_t end = h + 1;
    while (end < lines.size() && !(lines[end].find_first_not_of(" \t") != std::string::npos &&
                                   lines[end][lines[end].find_first_not_of(" \t")] == '['))
      ++end;
    std::vector<std::string> kept;
    for (std::size_t k = h + 1; k < end; ++k) {
      if (lines[k].rfind("# fourd calibrate:", 0) == 0) continue;
      if (!std::regex_match(lines[k], key)) {
        kept.push_back(lines[k]);
        continue;
      }
      // an old value, with its continuation lines while an array is open
      long open = 0;
      for (std::size_t q = k; q < end; ++q) {
        for (char ch : lines[q]) open += ch == '[' ? 1 : ch == ']' ? -1 : 0;
        if (open <= 0) {
          k = q;
          break;
        }
        k = q;
      }
    }
    std::vector<std::string> added = {
        fmt::format("# fourd calibrate: T {:.4g} MPa (target {:.4g}), UCS {:.4g} MPa (target {:.4g}), envelope S {:.4g} MPa, phi "
                    "{:.1f} deg (targets {:.4g} MPa, {:.1f} deg)",
                    c.T * 1e-6, c.T_target * 1e-6, c.ucs * 1e-6, c.ucs_target * 1e-6, c.envelope.cohesion * 1e-6,
                    c.envelope.friction_angle * 180 / kPi, c.S_target * 1e-6, c.phi_target * 180 / kPi),
        "bond_tensile_strength = " + strength(c.sigma_c, c.spread_tensile),
        "bond_shear_strength = " + strength(c.tau_c, c.spread_shear),
        fmt::format("contact_friction = {:.6g}", c.friction)};
    std::vector<std::string> next(lines.begin(), lines.begin() + static_cast<long>(h) + 1);
    next.insert(next.end(), added.begin(), added.end());
    next.insert(next.end(), kept.begin(), kept.end());
    next.insert(next.end(), lines.begin() + static_cast<long>(end), lines.end());
    lines = std::move(next);
  }
  std::string t;
  for (const auto& l : lines) t += l + "\n";
  return t;
}

std::vector<std::string> write_calibration_files(const std::vector<MaterialCalibration>& cal, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  std::vector<std::string> files;
  const std::string csv = (fs::path(dir) / "calibration.csv").string();
  {
    std::ofstream f(csv + ".tmp");
    f << "material,record,test,confinement_pa,ratio,sigma_c_pa,tau_c_pa,strain,stress_pa\n";
    for (const auto& c : cal) {
      for (const auto& t : c.trials) {
        f << fmt::format("{},trial,brazilian,0,{:.8g},{:.8g},{:.8g},,{:.8g}\n", c.name, t.ratio, t.sigma_c, t.tau_c, t.T);
        f << fmt::format("{},trial,biaxial,0,{:.8g},{:.8g},{:.8g},,{:.8g}\n", c.name, t.ratio, t.sigma_c, t.tau_c, t.ucs);
      }
      for (const auto& cv : c.curves)
        for (std::size_t k = 0; k < cv.strain.size(); ++k)
          f << fmt::format("{},curve,{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n", c.name, cv.test, cv.confinement,
                           c.tau_c / c.sigma_c, c.sigma_c, c.tau_c, cv.strain[k], cv.stress[k]);
    }
    if (!f) throw Error("calibrate: cannot write " + csv);
  }
  fs::rename(csv + ".tmp", csv);
  files.push_back(csv);
  for (const auto& c : cal) {
    std::vector<render::Curve> curves;
    auto circle = [](double s3, double s1, const std::string& label) {
      render::Curve cv{label, {}, {}};
      const double m = 0.5 * (s1 + s3), r = 0.5 * (s1 - s3);
      for (int k = 0; k <= 90; ++k) {
        const double t = kPi * k / 90;
        cv.x.push_back((m + r * std::cos(t)) * 1e-6);
        cv.y.push_back(r * std::sin(t) * 1e-6);
      }
      return cv;
    };
    curves.push_back(circle(-c.T, 3 * c.T, "Brazilian (sigma_3 = -T, sigma_1 = 3 T)"));
    for (std::size_t k = 0; k < c.sigma3.size(); ++k)
      curves.push_back(circle(c.sigma3[k], c.sigma1[k], fmt::format("biaxial at {:.3g} MPa (peak)", c.sigma3[k] * 1e-6)));
    double s_hi = 0;
    for (double v : c.sigma1) s_hi = std::max(s_hi, v);
    auto line = [&](double S, double phi, double T, const std::string& label) {
      render::Curve cv{label, {-T * 1e-6, -T * 1e-6}, {0, (S - T * std::tan(phi)) * 1e-6}};
      cv.x.push_back(s_hi * 1e-6);
      cv.y.push_back((S + s_hi * std::tan(phi)) * 1e-6);
      return cv;
    };
    curves.push_back(line(c.envelope.cohesion, c.envelope.friction_angle, c.T, "the sample's envelope (fit) and cut-off -T"));
    curves.push_back(line(c.S_target, c.phi_target, c.T_target, "target: cohesion, friction_angle, tensile_strength"));
    render::CurveOptions opt;
    opt.title = fmt::format("{}: failure envelope of the calibrated particle rock (thesis Fig 3.21)", c.name);
    opt.x_label = "normal stress sigma (MPa, compression +)";
    opt.y_label = "shear stress tau (MPa)";
    opt.x_scale = 1;
    const std::string png = (fs::path(dir) / fmt::format("calibration_{}.png", c.name)).string();
    render::curves_png(png, curves, opt);
    files.push_back(png);
  }
  return files;
}

std::vector<LooseMaterialCalibration> calibrate_loose(const scene::Scene& s, const std::vector<std::string>& materials,
                                                      const geomech::particles::LoosePackingOptions& o) {
  const geomech::GeomechInputs in = engine_inputs(s);
  for (const std::string& name : materials) {
    bool found = false;
    for (const auto& mm : in.materials) found = found || mm.name == name;
    if (!found) throw InputError(fmt::format("calibrate --material {}: no such material in the scene", name));
  }
  std::vector<LooseMaterialCalibration> out;
  for (const auto& mm : in.materials) {
    if (!materials.empty() && std::find(materials.begin(), materials.end(), mm.name) == materials.end()) continue;
    LooseMaterialCalibration c;
    c.name = mm.name;
    c.E_2d = mm.E / (1 - mm.nu * mm.nu);
    c.nu_2d = mm.nu / (1 - mm.nu);
    // materials of the same E, nu share one calibration
    bool reused = false;
    for (const auto& d : out)
      if (d.E_2d == c.E_2d && d.nu_2d == c.nu_2d) c.result = d.result, reused = true;
    if (!reused) c.result = geomech::particles::calibrate_loose_packing(c.E_2d, c.nu_2d, o);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<std::string> loose_calibration_lines(const LooseMaterialCalibration& c) {
  const auto& r = c.result;
  std::vector<std::string> l;
  l.push_back(fmt::format("material {} (random packing: {} disks, porosity {:.3f}, z {:.2f}, {} rattlers)", c.name, r.disks,
                          r.porosity, r.coordination, r.rattlers));
  l.push_back(fmt::format("  targets (2D uniaxial stress): E {:.4g} GPa, nu {:.4f}", c.E_2d * 1e-9, c.nu_2d));
  for (const auto& p : r.points)
    l.push_back(fmt::format("  ks / kn {:<6g} E {:.4g} GPa  nu {:.4f}  (kn {:.3g} N/m)", p.ks_kn, p.E * 1e-9, p.nu, r.kn_trial));
  l.push_back(fmt::format("  (3.47) nu = {:.4f} ln(ks / kn) + {:.4f} (largest residual {:.3g}; the thesis's PFC2D sample: A = "
                          "-0.172, B = 0.091)",
                          r.A, r.B, r.worst));
  l.push_back(fmt::format("  kn {:.4g} N/m, ks {:.4g} N/m (ks / kn {:.4g}{}): measured E {:.4g} GPa ({:+.2f} %), nu {:.4f} ({:+.4f})",
                          r.kn, r.ks, r.ks_kn, r.clamped ? ", clamped to the tested range: the target nu is beyond the fit's" : "",
                          r.E * 1e-9, 100 * (r.E / c.E_2d - 1), r.nu, r.nu - c.nu_2d));
  l.push_back("  (the particle engine packs hexagonally: these are not written into the scene)");
  return l;
}

std::string write_loose_calibration_csv(const std::vector<LooseMaterialCalibration>& cal, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const std::string csv = (fs::path(dir) / "calibration_loose.csv").string();
  {
    std::ofstream f(csv + ".tmp");
    f << "material,record,ks_kn,kn_n_per_m,E_pa,nu,A,B\n";
    for (const auto& c : cal) {
      const auto& r = c.result;
      for (const auto& p : r.points)
        f << fmt::format("{},test,{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n", c.name, p.ks_kn, r.kn_trial, p.E, p.nu, r.A, r.B);
      f << fmt::format("{},result,{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n", c.name, r.ks_kn, r.kn, r.E, r.nu, r.A, r.B);
    }
    if (!f) throw Error("calibrate: cannot write " + csv);
  }
  fs::rename(csv + ".tmp", csv);
  return csv;
}

}  // namespace fourd::apps
