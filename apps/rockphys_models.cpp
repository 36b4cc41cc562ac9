// The models of `fourd rockphys`, declared once each: inputs, outputs, evaluation.
// The names are a contract with other programs' scripts (issue 3): keep them.
#include <fmt/format.h>

#include "apps/rockphys_cli.h"
#include "core/error.h"
#include "rockphys/batzle_wang.h"
#include "rockphys/bounds.h"
#include "rockphys/cracks.h"
#include "rockphys/dem_micromacro.h"
#include "rockphys/granular.h"
#include "seismic/reflectivity.h"
#include "rockphys/gassmann.h"
#include "rockphys/moduli.h"

namespace fourd::apps {
namespace {

using K = RpValue::Kind;
using D = Dimension;

double num(const RpInputs& in, const std::string& name) { return in.at(name).number; }

// Porosity under the command line's name (the library functions call it phi).
double porosity(const RpInputs& in, bool open_at_zero = false) {
  const double phi = num(in, "porosity");
  if (open_at_zero ? !(phi > 0 && phi < 1) : !(phi >= 0 && phi < 1))
    throw InputError(fmt::format("porosity = {:g}: must be in {}0, 1)", phi, open_at_zero ? "(" : "["));
  return phi;
}
const std::vector<double>& list(const RpInputs& in, const std::string& name) { return in.at(name).values; }

std::vector<rockphys::Phase> phases(const RpInputs& in) {
  const auto& f = list(in, "fractions");
  const auto& k = list(in, "K");
  const auto& g = list(in, "G");
  if (k.size() != f.size() || g.size() != f.size())
    throw InputError(fmt::format("fractions, K and G must have the same length (got {}, {}, {})", f.size(), k.size(), g.size()));
  std::vector<rockphys::Phase> p;
  for (std::size_t i = 0; i < f.size(); ++i) p.push_back({k[i], g[i], f[i]});
  return p;
}

RpModel average_model(const std::string& name, const std::string& doc, const std::string& source,
                      rockphys::Isotropic (*average)(const std::vector<rockphys::Phase>&)) {
  return {name, doc, source,
          {{"fractions", K::list, D::dimensionless, std::nullopt, "volume fractions summing to 1", ""},
           {"K", K::list, D::pressure, std::nullopt, "bulk moduli of the constituents", ""},
           {"G", K::list, D::pressure, std::nullopt, "shear moduli of the constituents", ""}},
          {{"K", "Pa"}, {"G", "Pa"}},
          [average](const RpInputs& in) {
            const rockphys::Isotropic r = average(phases(in));
            return RpOutputs{{"K", RpValue::of(r.K)}, {"G", RpValue::of(r.mu)}};
          }};
}

std::vector<RpModel> build() {
  std::vector<RpModel> m;
  m.push_back({"gassmann", "Gassmann fluid substitution, dry frame to saturated rock", "thesis (1.99)-(1.100); Gassmann 1951",
               {{"K_dry", K::number, D::pressure, std::nullopt, "dry-frame bulk modulus", ""},
                {"G_dry", K::number, D::pressure, std::nullopt, "dry-frame shear modulus", ""},
                {"K_min", K::number, D::pressure, std::nullopt, "mineral bulk modulus", ""},
                {"rho_min", K::number, D::density, std::nullopt, "mineral density", ""},
                {"K_fl", K::number, D::pressure, std::nullopt, "fluid bulk modulus", ""},
                {"rho_fl", K::number, D::density, std::nullopt, "fluid density", ""},
                {"porosity", K::number, D::dimensionless, std::nullopt, "porosity in [0, 1)", ""}},
               {{"K_sat", "Pa"}, {"G_sat", "Pa"}, {"rho_sat", "kg/m^3"}, {"vp", "m/s"}, {"vs", "m/s"}},
               [](const RpInputs& in) {
                 const auto r = rockphys::gassmann_saturate(num(in, "K_dry"), num(in, "G_dry"), num(in, "K_min"),
                                                            num(in, "rho_min"), num(in, "K_fl"), num(in, "rho_fl"),
                                                            porosity(in));
                 return RpOutputs{{"K_sat", RpValue::of(r.K)}, {"G_sat", RpValue::of(r.mu)}, {"rho_sat", RpValue::of(r.rho)},
                                  {"vp", RpValue::of(r.vp)}, {"vs", RpValue::of(r.vs)}};
               }});
  m.push_back({"gassmann_dry", "Gassmann inverse, saturated rock to dry frame", "thesis (1.99), inverted",
               {{"K_sat", K::number, D::pressure, std::nullopt, "saturated bulk modulus", ""},
                {"K_min", K::number, D::pressure, std::nullopt, "mineral bulk modulus", ""},
                {"K_fl", K::number, D::pressure, std::nullopt, "fluid bulk modulus", ""},
                {"porosity", K::number, D::dimensionless, std::nullopt, "porosity in (0, 1)", ""}},
               {{"K_dry", "Pa"}},
               [](const RpInputs& in) {
                 return RpOutputs{{"K_dry", RpValue::of(rockphys::gassmann_dry(num(in, "K_sat"), num(in, "K_min"),
                                                                               num(in, "K_fl"), porosity(in, true)))}};
               }});
  m.push_back(average_model("voigt", "Voigt average (upper bound)", "thesis (1.84); RPH 4.2", &rockphys::voigt_average));
  m.push_back(average_model("reuss", "Reuss average (lower bound)", "thesis (1.85); RPH 4.2", &rockphys::reuss_average));
  m.push_back(average_model("hill", "Voigt-Reuss-Hill average", "Hill 1952; RPH 4.2", &rockphys::hill_average));
  m.push_back({"hashin_shtrikman", "Hashin-Shtrikman bounds, any number of constituents", "Berryman's form; RPH 4.1",
               average_model("x", "", "", &rockphys::voigt_average).inputs,
               {{"K_lower", "Pa"}, {"K_upper", "Pa"}, {"G_lower", "Pa"}, {"G_upper", "Pa"}},
               [](const RpInputs& in) {
                 const auto b = rockphys::hashin_shtrikman(phases(in));
                 return RpOutputs{{"K_lower", RpValue::of(b.K.lower)}, {"K_upper", RpValue::of(b.K.upper)},
                                  {"G_lower", RpValue::of(b.mu.lower)}, {"G_upper", RpValue::of(b.mu.upper)}};
               }});
  auto fluid_outputs = [](const rockphys::FluidProperties& f) {
    return RpOutputs{{"rho", RpValue::of(f.rho)}, {"K", RpValue::of(f.K)}, {"vp", RpValue::of(f.vp)}};
  };
  const std::vector<RpOutput> fluid_out = {{"rho", "kg/m^3"}, {"K", "Pa"}, {"vp", "m/s"}};
  const RpInput T{"T", K::number, D::temperature, std::nullopt, "temperature (kelvin when bare)", ""};
  const RpInput P{"P", K::number, D::pressure, std::nullopt, "pore pressure", ""};
  m.push_back({"batzle_wang_brine", "Brine density, bulk modulus and velocity", "Batzle & Wang 1992, eqs. 27-29",
               {T, P, {"salinity", K::number, D::dimensionless, std::nullopt, "NaCl mass fraction in [0, 0.35)", ""}},
               fluid_out,
               [fluid_outputs](const RpInputs& in) {
                 return fluid_outputs(rockphys::batzle_wang_brine(num(in, "T"), num(in, "P"), num(in, "salinity")));
               }});
  m.push_back({"batzle_wang_oil", "Dead or live oil (with GOR)", "Batzle & Wang 1992, eqs. 18-24",
               {T, P, {"rho0", K::number, D::density, std::nullopt, "density at 15.6 degC and 1 atm", ""},
                {"GOR", K::number, D::dimensionless, std::string(), "gas-oil ratio, L/L (live oil when given)", ""},
                {"gas_gravity", K::number, D::dimensionless, std::string("0.6"), "gas gravity (air = 1), live oil", ""}},
               fluid_out,
               [fluid_outputs](const RpInputs& in) {
                 std::optional<double> gor;
                 if (in.count("GOR")) gor = num(in, "GOR");
                 return fluid_outputs(rockphys::batzle_wang_oil(num(in, "T"), num(in, "P"), num(in, "rho0"), gor,
                                                                num(in, "gas_gravity")));
               }});
  m.push_back({"batzle_wang_gas", "Hydrocarbon gas", "Batzle & Wang 1992, eqs. 9-11",
               {T, P, {"gas_gravity", K::number, D::dimensionless, std::nullopt, "gas gravity (air = 1)", ""}},
               fluid_out,
               [fluid_outputs](const RpInputs& in) {
                 return fluid_outputs(rockphys::batzle_wang_gas(num(in, "T"), num(in, "P"), num(in, "gas_gravity")));
               }});
  // Granular media.
  const std::vector<RpInput> grain = {
      {"K_min", K::number, D::pressure, std::nullopt, "grain bulk modulus", ""},
      {"G_min", K::number, D::pressure, std::nullopt, "grain shear modulus", ""},
      {"porosity", K::number, D::dimensionless, std::nullopt, "porosity in [0, 1)", ""},
      {"coordination", K::number, D::dimensionless, std::nullopt, "contacts per grain", ""},
      {"pressure", K::number, D::pressure, std::nullopt, "effective pressure (> 0)", ""}};
  auto dry = [](const rockphys::DryModuli& d) { return RpOutputs{{"K_dry", RpValue::of(d.K_dry)}, {"G_dry", RpValue::of(d.G_dry)}}; };
  {
    auto inputs = grain;
    inputs.push_back({"slip", K::number, D::dimensionless, std::string("1"), "1 = no-slip Mindlin, 0 = frictionless", ""});
    m.push_back({"hertz_mindlin", "Hertz-Mindlin dry random sphere pack", "thesis (1.97)-(1.98) (slip 1); Mindlin 1949; RPH 5.4",
                 inputs, {{"K_dry", "Pa"}, {"G_dry", "Pa"}},
                 [dry](const RpInputs& in) {
                   return dry(rockphys::hertz_mindlin(num(in, "K_min"), num(in, "G_min"), num(in, "porosity"),
                                                      num(in, "coordination"), num(in, "pressure"), num(in, "slip")));
                 }});
  }
  {
    auto inputs = grain;
    inputs.push_back({"limit", K::text, D::dimensionless, std::nullopt, "contact limit", "rough|smooth"});
    m.push_back({"walton", "Walton rough or smooth sphere pack", "Walton 1987; RPH 5.4", inputs, {{"K_dry", "Pa"}, {"G_dry", "Pa"}},
                 [dry](const RpInputs& in) {
                   const auto limit = in.at("limit").text == "rough" ? rockphys::WaltonLimit::rough : rockphys::WaltonLimit::smooth;
                   return dry(rockphys::walton(num(in, "K_min"), num(in, "G_min"), num(in, "porosity"),
                                               num(in, "coordination"), num(in, "pressure"), limit));
                 }});
  }
  // Cracks.
  m.push_back({"budiansky_oconnell", "Budiansky-O'Connell cracked solid (dry, or saturated with K_fl)",
               "thesis (1.86)-(1.90) (dilute); Budiansky & O'Connell 1976; O'Connell & Budiansky 1974",
               {{"K0", K::number, D::pressure, std::nullopt, "intact bulk modulus", ""},
                {"G0", K::number, D::pressure, std::nullopt, "intact shear modulus", ""},
                {"crack_density", K::number, D::dimensionless, std::nullopt, "crack density (1.88)", ""},
                {"form", K::text, D::dimensionless, std::string("self_consistent"), "dilute or self-consistent", "dilute|self_consistent"},
                {"K_fl", K::number, D::pressure, std::string(), "fluid bulk modulus (saturated, self-consistent)", ""},
                {"aspect_ratio", K::number, D::dimensionless, std::string(), "crack aspect ratio (saturated)", ""}},
               {{"K", "Pa"}, {"G", "Pa"}, {"nu", "1"}},
               [](const RpInputs& in) {
                 rockphys::CrackedModuli r{};
                 const bool saturated = in.count("K_fl") > 0;
                 if (saturated) {
                   if (!in.count("aspect_ratio")) throw InputError("K_fl given: the saturated form also needs aspect_ratio");
                   if (in.at("form").text != "self_consistent")
                     throw InputError("K_fl given: the saturated form is self-consistent (form = self_consistent)");
                   r = rockphys::budiansky_oconnell_saturated(num(in, "K0"), num(in, "G0"), num(in, "crack_density"),
                                                              num(in, "K_fl"), num(in, "aspect_ratio"));
                 } else {
                   r = rockphys::budiansky_oconnell_dry(num(in, "K0"), num(in, "G0"), num(in, "crack_density"),
                                                        in.at("form").text == "dilute" ? rockphys::CrackForm::dilute
                                                                                       : rockphys::CrackForm::self_consistent);
                 }
                 return RpOutputs{{"K", RpValue::of(r.K)}, {"G", RpValue::of(r.G)}, {"nu", RpValue::of(r.nu)}};
               }});
  m.push_back({"hudson", "Hudson first-order aligned penny cracks, 6x6 stiffness", "thesis (1.91)-(1.95); Hudson 1980, 1981; RPH 4.10",
               {{"K0", K::number, D::pressure, std::nullopt, "background bulk modulus", ""},
                {"G0", K::number, D::pressure, std::nullopt, "background shear modulus", ""},
                {"crack_density", K::number, D::dimensionless, std::nullopt, "crack density e = N a^3 / V", ""},
                {"aspect_ratio", K::number, D::dimensionless, std::nullopt, "crack aspect ratio", ""},
                {"K_incl", K::number, D::pressure, std::string("0"), "inclusion bulk modulus", ""},
                {"G_incl", K::number, D::pressure, std::string("0"), "inclusion shear modulus", ""},
                {"normal", K::text, D::dimensionless, std::string("x3"), "crack normal: x3 = VTI, x1 = HTI", "x1|x3"}},
               {{"C", "Pa"}},
               [](const RpInputs& in) {
                 const auto c = rockphys::hudson_first_order(num(in, "K0"), num(in, "G0"), num(in, "crack_density"),
                                                             num(in, "aspect_ratio"), num(in, "K_incl"), num(in, "G_incl"),
                                                             in.at("normal").text == "x1" ? rockphys::CrackNormal::x1 : rockphys::CrackNormal::x3);
                 std::vector<double> v;
                 for (int r = 0; r < 6; ++r)
                   for (int q = 0; q < 6; ++q) v.push_back(c(r, q));
                 return RpOutputs{{"C", RpValue::matrix(6, 6, v)}};
               }});
  m.push_back({"linear_slip", "Dry penny cracks as linear-slip compliances (Hudson's first order to first order; any density), 6x6 stiffness",
               "Schoenberg & Douma 1988; Schoenberg & Sayers 1995",
               {{"K0", K::number, D::pressure, std::nullopt, "background bulk modulus", ""},
                {"G0", K::number, D::pressure, std::nullopt, "background shear modulus", ""},
                {"crack_density_x1", K::number, D::dimensionless, std::string("0"), "density of the set with normal x1 (vertical cracks: HTI)", ""},
                {"crack_density_x3", K::number, D::dimensionless, std::string("0"), "density of the set with normal x3 (horizontal cracks: VTI)", ""}},
               {{"C", "Pa"}},
               [](const RpInputs& in) {
                 const auto c = rockphys::linear_slip_dry(num(in, "K0"), num(in, "G0"), num(in, "crack_density_x1"), num(in, "crack_density_x3"));
                 std::vector<double> v;
                 for (int r = 0; r < 6; ++r)
                   for (int q = 0; q < 6; ++q) v.push_back(c(r, q));
                 return RpOutputs{{"C", RpValue::matrix(6, 6, v)}};
               }});
  // Reflectivity (seismic/reflectivity.h).
  const std::vector<RpInput> interface = {
      {"vp1", K::number, D::velocity, std::nullopt, "upper P velocity", ""},
      {"vs1", K::number, D::velocity, std::nullopt, "upper S velocity", ""},
      {"rho1", K::number, D::density, std::nullopt, "upper density", ""},
      {"vp2", K::number, D::velocity, std::nullopt, "lower P velocity", ""},
      {"vs2", K::number, D::velocity, std::nullopt, "lower S velocity", ""},
      {"rho2", K::number, D::density, std::nullopt, "lower density", ""},
      {"angle", K::number, D::angle, std::nullopt, "incidence angle, degrees", ""}};
  auto layers = [](const RpInputs& in) {
    return std::pair<seismic::Layer, seismic::Layer>{{num(in, "vp1"), num(in, "vs1"), num(in, "rho1")},
                                                     {num(in, "vp2"), num(in, "vs2"), num(in, "rho2")}};
  };
  m.push_back({"zoeppritz_pp", "Exact PP reflection coefficient (complex past the critical angle)", "Zoeppritz 1919; Aki & Richards 2002 5.2",
               interface, {{"Rpp_re", "1"}, {"Rpp_im", "1"}},
               [layers](const RpInputs& in) {
                 const auto [a, b] = layers(in);
                 const auto r = seismic::zoeppritz_pp(a, b, num(in, "angle"));
                 return RpOutputs{{"Rpp_re", RpValue::of(r.real())}, {"Rpp_im", RpValue::of(r.imag())}};
               }});
  m.push_back({"aki_richards_pp", "Aki-Richards linearised PP reflection coefficient", "Aki & Richards 1980",
               interface, {{"Rpp", "1"}},
               [layers](const RpInputs& in) {
                 const auto [a, b] = layers(in);
                 return RpOutputs{{"Rpp", RpValue::of(seismic::aki_richards_pp(a, b, num(in, "angle")))}};
               }});
  m.push_back({"shuey2", "Shuey two-term intercept and gradient", "Shuey 1985", interface, {{"R0", "1"}, {"G", "1"}, {"Rpp", "1"}},
               [layers](const RpInputs& in) {
                 const auto [a, b] = layers(in);
                 const auto r = seismic::shuey2(a, b, num(in, "angle"));
                 return RpOutputs{{"R0", RpValue::of(r.R0)}, {"G", RpValue::of(r.G)}, {"Rpp", RpValue::of(r.Rpp)}};
               }});
  // DEM micro-macro relations (thesis ch. 3).
  const std::vector<RpInput> contacts = {
      {"kn", K::number, D::dimensionless, std::nullopt, "contact normal stiffness, N/m", ""},
      {"ks", K::number, D::dimensionless, std::nullopt, "contact shear stiffness, N/m", ""},
      {"rho_s", K::number, D::density, std::nullopt, "particle density", ""}};
  const std::vector<RpOutput> macro = {{"lambda", "Pa"}, {"mu", "Pa"}, {"E", "Pa"}, {"nu", "1"}, {"vp", "m/s"}, {"vs", "m/s"}};
  auto macro_out = [](const rockphys::DemMacro& d) {
    return RpOutputs{{"lambda", RpValue::of(d.lambda)}, {"mu", RpValue::of(d.mu)}, {"E", RpValue::of(d.E)},
                     {"nu", RpValue::of(d.nu)}, {"vp", RpValue::of(d.vp)}, {"vs", RpValue::of(d.vs)}};
  };
  m.push_back({"dem_hexagonal", "Hexagonal packing micro-macro relations (E, nu plane stress)", "thesis (3.15)-(3.23)", contacts, macro,
               [macro_out](const RpInputs& in) { return macro_out(rockphys::dem_hexagonal(num(in, "kn"), num(in, "ks"), num(in, "rho_s"))); }});
  m.push_back({"dem_square", "Square packing with centre particle (E, nu plane stress)", "thesis (3.24)-(3.31), (3.29) corrected", contacts, macro,
               [macro_out](const RpInputs& in) { return macro_out(rockphys::dem_square(num(in, "kn"), num(in, "ks"), num(in, "rho_s"))); }});
  {
    auto inputs = contacts;
    inputs.push_back({"coordination", K::number, D::dimensionless, std::nullopt, "coordination number", ""});
    inputs.push_back({"porosity", K::number, D::dimensionless, std::nullopt, "porosity in [0, 1)", ""});
    m.push_back({"dem_random", "Random packing micro-macro relations (E, nu plane stress)", "thesis (3.40)-(3.44)", inputs, macro,
                 [macro_out](const RpInputs& in) {
                   return macro_out(rockphys::dem_random(num(in, "kn"), num(in, "ks"), num(in, "rho_s"), num(in, "coordination"),
                                                         num(in, "porosity")));
                 }});
  }
  return m;
}

}  // namespace

const std::vector<RpModel>& rockphys_models() {
  static const std::vector<RpModel> models = build();
  return models;
}

}  // namespace fourd::apps
