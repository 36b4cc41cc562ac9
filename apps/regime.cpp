#include "apps/regime.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "apps/geomech_inputs.h"
#include "apps/model_builder.h"
#include "apps/render.h"
#include "core/error.h"
#include "geomech/geostatic.h"
#include "geomech/section_column.h"

namespace fourd::apps {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string roots_text(const std::vector<double>& r) {
  if (r.empty()) return "none in [0.001, 10]";
  std::string t;
  for (double e : r) t += (t.empty() ? "" : ", ") + fmt::format("{:.3g}", e);
  return t;
}

// What the final stresses do; without a strength only the tension cut-off at T = 0 is judged.
std::string outcome(const geomech::RegimeState& q, bool has_strength) {
  if (q.mode == geomech::FailureMode::tensile)
    return q.sh < q.sv ? "tensile failure: vertical fractures" : "tensile failure: horizontal fractures";
  if (!has_strength) return "no tensile failure (no strength given: shear not judged)";
  return q.mode == geomech::FailureMode::shear ? "shear failure" : "intact";
}

// log10(e) from 1e-3 to 10.
std::vector<double> e_axis() {
  std::vector<double> x;
  for (int i = 0; i <= 200; ++i) x.push_back(-3.0 + 4.0 * i / 200);
  return x;
}

}  // namespace

RegimeReport regime_report(const scene::Scene& s) {
  if (s.reservoirs.empty()) throw InputError(fmt::format("{}: fourd regime needs a reservoir", s.path));
  const geomech::GeomechInputs in = engine_inputs(s);
  RegimeReport r;
  r.material = s.reservoir.material;
  double xmin = 1e300, xmax = -1e300;
  for (const auto& v : s.reservoir.polygon) xmin = std::min(xmin, v[0]), xmax = std::max(xmax, v[0]);
  r.x = 0.5 * (xmin + xmax);
  double top = 0, bottom = 0;
  if (!polygon_vertical_extent(s.reservoir.polygon, r.x, top, bottom))
    throw InputError(fmt::format("{}: the reservoir's polygon does not cross its own centre line x = {:g} m", s.path, r.x));
  r.z = 0.5 * (top + bottom);
  r.thickness = bottom - top;
  r.length = xmax - xmin;
  r.e = r.thickness / r.length;
  const geomech::MechanicalMaterial& mat = in.materials.at(static_cast<std::size_t>(in.geometry.reservoir_material.at(0)));
  std::vector<double> rho;
  for (const auto& m : in.materials) rho.push_back(m.rho);
  const double sv = geomech::overburden_stress(in.geometry, rho, in.initial.gravity, r.x, r.z);
  const double pp = in.initial.pore_pressure(r.z);
  geomech::RegimeInputs& gi = r.inputs;
  gi.nu = mat.nu;
  gi.biot = mat.biot;
  gi.sv0 = sv - mat.biot * pp;
  gi.sh0 = geomech::horizontal_effective_stress(in.initial, gi.sv0, mat.nu, r.z);
  const scene::Material& sm = s.materials.at(s.reservoir.material);
  r.has_strength = sm.cohesion.has_value();
  if (r.has_strength) {
    gi.strength.cohesion = (*sm.cohesion)[0];
    gi.strength.friction_angle = (*sm.friction_angle)[0];
    gi.strength.tensile_strength = sm.tensile_strength ? (*sm.tensile_strength)[0] : 0.0;
  }
  for (const auto& st : s.schedule) {
    RegimeStep rs;
    rs.name = st.name;
    rs.dp = st.dp_by_compartment.empty() ? st.dp : st.dp_by_compartment.front();
    gi.dp = rs.dp;
    for (int k = 0; k < 2; ++k) {
      geomech::RegimeInputs q = gi;
      q.shape = k == 0 ? geomech::InclusionShape::spheroid : geomech::InclusionShape::elliptic_cylinder;
      (k == 0 ? rs.spheroid : rs.cylinder) = geomech::regime_at(q, r.e);
      if (q.dp > 0) {
        rs.e_h[k] = geomech::critical_aspect_ratios([&](double e) { return geomech::regime_at(q, e).f_h; });
        rs.e_v[k] = geomech::critical_aspect_ratios([&](double e) { return geomech::regime_at(q, e).f_v; });
      }
      if (r.has_strength)
        rs.e_shear[k] = geomech::critical_aspect_ratios([&](double e) { return geomech::regime_at(q, e).f_shear; });
    }
    r.steps.push_back(rs);
  }
  return r;
}

std::vector<std::string> regime_lines(const RegimeReport& r) {
  std::vector<std::string> out;
  const auto& in = r.inputs;
  out.push_back(fmt::format("reservoir {} at x = {:g} m, z = {:g} m: thickness {:g} m, length {:g} m, e = {:.4g}; static nu {:g}, "
                            "biot {:g}; initial sigma'_v {:.3g} MPa, sigma'_h {:.3g} MPa (K0 {:.3g})",
                            r.material, r.x, r.z, r.thickness, r.length, r.e, in.nu, in.biot, in.sv0 * 1e-6, in.sh0 * 1e-6,
                            in.sh0 / in.sv0));
  if (r.has_strength)
    out.push_back(fmt::format("strength (the weakest of a drawn range): S {:.3g} MPa, phi {:.3g} deg (tan beta {:.4g}), T {:.3g} MPa",
                              in.strength.cohesion * 1e-6, in.strength.friction_angle * 180 / kPi,
                              geomech::failure_angle_tan(in.strength.friction_angle), in.strength.tensile_strength * 1e-6));
  else
    out.push_back("no strength given for the reservoir's material (cohesion, friction_angle): the shear regime is not evaluated, "
                  "and tensile failure is at T = 0");
  for (const RegimeStep& st : r.steps) {
    for (int k = 0; k < 2; ++k) {
      const geomech::RegimeState& q = k == 0 ? st.spheroid : st.cylinder;
      std::string line = fmt::format("step \"{}\", dP {:+.3g} MPa, {}: gamma_h {:.4f}, gamma_v {:.4f}; final sigma'_h {:.3g} MPa, "
                                     "sigma'_v {:.3g} MPa: {}",
                                     st.name, st.dp * 1e-6, k == 0 ? "spheroid (3D)" : "elliptic cylinder (2D section)", q.gamma_h,
                                     q.gamma_v, q.sh * 1e-6, q.sv * 1e-6, outcome(q, r.has_strength));
      if (st.dp > 0)
        line += fmt::format("; f_h {:+.4f} (critical e {}), f_v {:+.4f} (critical e {})", q.f_h, roots_text(st.e_h[k]), q.f_v,
                            roots_text(st.e_v[k]));
      if (r.has_strength) line += fmt::format("; shear f {:+.3g} MPa (critical e {})", q.f_shear * 1e-6, roots_text(st.e_shear[k]));
      out.push_back(line);
    }
  }
  return out;
}

std::vector<Figure> render_regime(const RegimeReport& r, const std::string& dir) {
  std::vector<Figure> figs;
  if (r.steps.empty()) return figs;
  const RegimeStep& st = r.steps.back();
  geomech::RegimeInputs in = r.inputs;
  in.dp = st.dp;
  const std::vector<double> x = e_axis();
  const double xe = std::log10(r.e);
  auto values = [&](geomech::InclusionShape shape, auto fn) {
    geomech::RegimeInputs q = in;
    q.shape = shape;
    std::vector<double> y;
    for (double lx : x) y.push_back(fn(geomech::regime_at(q, std::pow(10.0, lx))));
    return y;
  };
  using geomech::InclusionShape;
  const std::string x_label = "log10 e (e = thickness / length)";
  const std::string where = fmt::format("e = {:.3g}", r.e);
  auto vertical = [&](double lo, double hi) { return render::Curve{"this scene, " + where, {xe, xe}, {lo, hi}}; };
  if (st.dp > 0) {
    // Fig 5.1 / 5.2: sigma'_ini / dP against the boundaries 1 - gamma_i.
    std::vector<render::Curve> c;
    c.push_back({"1 - gamma_h, spheroid (below: vertical fractures)", x, values(InclusionShape::spheroid, [](const auto& s) { return 1 - s.gamma_h; })});
    c.push_back({"1 - gamma_v, spheroid (below: horizontal fractures)", x, values(InclusionShape::spheroid, [](const auto& s) { return 1 - s.gamma_v; })});
    c.push_back({"1 - gamma_h, elliptic cylinder (2D)", x, values(InclusionShape::elliptic_cylinder, [](const auto& s) { return 1 - s.gamma_h; })});
    c.push_back({"1 - gamma_v, elliptic cylinder (2D)", x, values(InclusionShape::elliptic_cylinder, [](const auto& s) { return 1 - s.gamma_v; })});
    const double T = in.strength.tensile_strength;
    c.push_back({fmt::format("this scene: (sigma'_h,ini + T) / dP = {:.3g}", (in.sh0 + T) / in.dp), {xe - 0.15, xe + 0.15},
                 {(in.sh0 + T) / in.dp, (in.sh0 + T) / in.dp}});
    c.push_back({fmt::format("this scene: (sigma'_v,ini + T) / dP = {:.3g}", (in.sv0 + T) / in.dp), {xe - 0.15, xe + 0.15},
                 {(in.sv0 + T) / in.dp, (in.sv0 + T) / in.dp}});
    c.push_back(vertical(0, 1));
    render::CurveOptions o;
    o.title = fmt::format("Tensile regimes (thesis Figs 5.1-5.2), nu = {:g}, dP = {:+.3g} MPa", in.nu, in.dp * 1e-6);
    o.x_label = x_label;
    o.y_label = "sigma'_ini / dP";
    o.x_scale = 1;
    render::curves_png((std::filesystem::path(dir) / "regime_tensile.png").string(), c, o);
    figs.push_back({"regime_tensile.png", "Tensile failure regimes of an ellipsoidal reservoir under injection (thesis (5.2), Figs 5.1-5.2): "
                                          "an initial effective stress over dP below a curve fails in tension; the scene's values at its e."});
    // Fig 5.5: the envelopes f_h, f_v.
    std::vector<render::Curve> f;
    f.push_back({"f_h, spheroid", x, values(InclusionShape::spheroid, [](const auto& s) { return s.f_h; })});
    f.push_back({"f_v, spheroid", x, values(InclusionShape::spheroid, [](const auto& s) { return s.f_v; })});
    f.push_back({"f_h, elliptic cylinder (2D)", x, values(InclusionShape::elliptic_cylinder, [](const auto& s) { return s.f_h; })});
    f.push_back({"f_v, elliptic cylinder (2D)", x, values(InclusionShape::elliptic_cylinder, [](const auto& s) { return s.f_v; })});
    f.push_back({"", {x.front(), x.back()}, {0, 0}});
    double lo = 1e300, hi = -1e300;
    for (const auto& cv : f)
      for (double v : cv.y) lo = std::min(lo, v), hi = std::max(hi, v);
    f.push_back(vertical(lo, hi));
    o.title = fmt::format("Tensile envelopes (thesis (5.3), Fig 5.5): failure where f < 0, dP = {:+.3g} MPa", in.dp * 1e-6);
    o.y_label = "f = (sigma'_ini + T) / dP - (1 - gamma)";
    render::curves_png((std::filesystem::path(dir) / "regime_envelope_h.png").string(), f, o);
    figs.push_back({"regime_envelope_h.png", "The tensile envelopes f_h (vertical fractures) and f_v (horizontal ones) against the aspect ratio, "
                                             "negative where the reservoir fails (thesis (5.3), Fig 5.5)."});
  }
  if (r.has_strength) {
    std::vector<render::Curve> f;
    f.push_back({"f, spheroid", x, values(InclusionShape::spheroid, [](const auto& s) { return s.f_shear * 1e-6; })});
    f.push_back({"f, elliptic cylinder (2D)", x, values(InclusionShape::elliptic_cylinder, [](const auto& s) { return s.f_shear * 1e-6; })});
    f.push_back({"", {x.front(), x.back()}, {0, 0}});
    double lo = 1e300, hi = -1e300;
    for (const auto& cv : f)
      for (double v : cv.y) lo = std::min(lo, v), hi = std::max(hi, v);
    f.push_back(vertical(lo, hi));
    render::CurveOptions o;
    o.title = fmt::format("Shear envelope (thesis (5.5)-(5.7), Fig 5.8): failure where f < 0, dP = {:+.3g} MPa", in.dp * 1e-6);
    o.x_label = x_label;
    o.y_label = "f = 2 S tan(beta) + s3 tan^2(beta) - s1 (MPa)";
    o.x_scale = 1;
    render::curves_png((std::filesystem::path(dir) / "regime_shear.png").string(), f, o);
    figs.push_back({"regime_shear.png", "The Mohr-Coulomb envelope on the reservoir's final effective stresses against the aspect ratio, "
                                        "negative where it fails in shear (thesis (5.7), Fig 5.8)."});
  }
  return figs;
}

}  // namespace fourd::apps
