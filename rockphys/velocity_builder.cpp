#include "rockphys/velocity_builder.h"

#include <Eigen/LU>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/interp.h"
#include "rockphys/batzle_wang.h"
#include "rockphys/bounds.h"
#include "rockphys/cracks.h"
#include "rockphys/gassmann.h"
#include "rockphys/stress_models.h"
#include "rockphys/stress_sensitivity.h"
#include "rockphys/walton_anisotropic.h"

namespace fourd::rockphys {

double mean_effective_stress(const geomech::StepState& s, double biot, std::size_t n) {
  return (s.sxx.data[n] + s.szz.data[n] + s.syy.data[n]) / 3.0 - biot * s.pp.data[n];
}

namespace {

// The mean of f over its nodes within a w x w square about (x, z) whose mask is `want` (a
// per-area density's estimate over that representative area); interpolated where the square
// holds none of them.
double window_mean(const Field& f, const std::vector<std::uint8_t>& mask, std::uint8_t want, double x, double z, double w) {
  const Grid2D& g = f.grid;
  // Node indices, clamped in double first (a window wider than the grid is the whole grid).
  auto node = [](double v, int n) { return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(n))); };
  const int i0 = std::max(0, node(std::ceil((x - 0.5 * w - g.x0) / g.dx - 1e-9), g.nx));
  const int i1 = std::min(g.nx - 1, node(std::floor((x + 0.5 * w - g.x0) / g.dx + 1e-9), g.nx));
  const int k0 = std::max(0, node(std::ceil((z - 0.5 * w - g.z0) / g.dz - 1e-9), g.nz));
  const int k1 = std::min(g.nz - 1, node(std::floor((z + 0.5 * w - g.z0) / g.dz + 1e-9), g.nz));
  double sum = 0;
  long n = 0;
  for (int k = k0; k <= k1; ++k)
    for (int i = i0; i <= i1; ++i)
      if (mask[g.index(k, i)] == want) sum += f(k, i), ++n;
  return n ? sum / static_cast<double>(n) : interpolate_masked(f, mask, want, x, z);
}

// A crack density e as two orthogonal sets: density e_a with its normal at phi from x (toward
// +z) and e_b with its normal at phi + 90 deg. With the engine's orientation, the principal
// axes of the 2D crack tensor e <n n> = e [[1 + c, s], [s, 1 - c]] / 2 (c, s the cracks'
// <cos 2 theta>, <sin 2 theta>): phi = atan(s / c) / 2 in [-45, 45] deg, e_a = e (1 + c cos 2 phi
// + s sin 2 phi) / 2, e_b = e - e_a (s = 0: phi = 0, e_a = e (1 + c) / 2 the vertical cracks'
// set, e_b the horizontal ones'). Else all of e in the unit's one set, phi = 0.
struct CrackSets {
  double e_a = 0, e_b = 0, phi = 0;
};
CrackSets crack_sets(const UnitRockPhysics& unit, double e, double c, double s) {
  if (!unit.crack_normal_from_engine) return unit.crack_normal_vertical ? CrackSets{0.0, e, 0.0} : CrackSets{e, 0.0, 0.0};
  // |(c, s)| <= 1 for a mean of unit vectors; interpolation keeps it so, clamped for round-off.
  const double r = std::hypot(c, s);
  if (r > 1) c /= r, s /= r;
  const double phi = c != 0 ? 0.5 * std::atan(s / c) : (s > 0 ? 0.25 : s < 0 ? -0.25 : 0.0) * 3.14159265358979323846;
  const double e_a = 0.5 * e * (1 + c * std::cos(2 * phi) + s * std::sin(2 * phi));
  return {e_a, e - e_a, phi};
}

// Per-node Biot coefficient where the engine reports one (materials that differ), else the
// state's single value.
Field mean_effective_field(const geomech::StepState& s, const geomech::GeomechState& state) {
  Field f(s.sxx.grid, "Pa");
  const bool per_node = state.biot_field.data.size() == f.data.size();
  for (std::size_t n = 0; n < f.data.size(); ++n)
    f.data[n] = mean_effective_stress(s, per_node ? state.biot_field.data[n] : state.biot, n);
  return f;
}

std::size_t nearest_cell(const Grid2D& g, double x, double z) {
  const int i = std::clamp(static_cast<int>(std::lround((x - g.x0) / g.dx)), 0, g.nx - 1);
  const int k = std::clamp(static_cast<int>(std::lround((z - g.z0) / g.dz)), 0, g.nz - 1);
  return g.index(k, i);
}

// Pore-fluid properties at pore pressure p and water saturation sw (Batzle & Wang 1992;
// Wood or Brie mixing, rockphys/bounds.h).
FluidProperties fluid_at(const FluidSpec& f, double pressure, double sw) {
  const double p = std::max(pressure, 1e3);  // Batzle-Wang needs P > 0; 1 kPa near the surface
  const FluidProperties brine = batzle_wang_brine(f.temperature, p, f.salinity);
  if (f.kind == FluidKind::brine) return brine;
  FluidProperties hc{0, 0, 0};
  if (f.kind == FluidKind::oil) hc = batzle_wang_oil(f.temperature, p, f.oil_rho0, f.gor, f.gas_gravity);
  if (f.kind == FluidKind::gas) hc = batzle_wang_gas(f.temperature, p, f.gas_gravity);
  if (sw <= 0) return hc;
  const double K = f.kind == FluidKind::gas && f.mixing == FluidMixing::brie
                       ? brie(brine.K, hc.K, 1.0 - sw, f.brie_exponent)
                       : wood({brine.K, hc.K}, {sw, 1.0 - sw});
  const double rho = sw * brine.rho + (1.0 - sw) * hc.rho;
  return {rho, K, std::sqrt(K / rho)};
}

StressModel resolved(StressModel m, bool in_reservoir) {
  if (m != StressModel::automatic) return m;
  return in_reservoir ? StressModel::hertz_mindlin : StressModel::r_factor;
}

bool needs_stress(StressModel m) {
  return m == StressModel::hertz_mindlin || m == StressModel::macbeth || m == StressModel::walton_anisotropic;
}


// The elastic state of one monitor cell: density and the x-z stiffness (Voigt 11, 13, 33,
// 55 of the 6x6, Pa); an isotropic cell has C11 = C33 = M, C13 = M - 2 mu, C55 = mu.
struct CellElastic {
  double rho, c11, c13, c33, c55;
  double c15 = 0, c35 = 0;  // tilt couplings (cracks whose principal axes are not x and z)
};

CellElastic isotropic_cell(double rho, double K, double mu) {
  const double M = K + 4.0 / 3.0 * mu;
  return {rho, M, M - 2.0 * mu, M, mu};
}

// A rock cell c sharing a fraction w of its material point's stencil with a liquid (vp_l,
// rho_l): slowness and density averaged by volume, vs linearly, C11 and C13 kept in the rock's
// ratios to C33 (the header).
CellElastic mixed_with_liquid(const CellElastic& c, double w, double vp_l, double rho_l) {
  const double rho = (1 - w) * c.rho + w * rho_l;
  const double vp = 1.0 / ((1 - w) / std::sqrt(c.c33 / c.rho) + w / vp_l);
  const double vs = (1 - w) * std::sqrt(c.c55 / c.rho);
  const double c33 = rho * vp * vp;
  // The tilt couplings by sqrt(a b) (a = c33' / c33, b = c55' / c55): the congruence D C D,
  // D = diag(sqrt a, sqrt a, sqrt b), keeps [[c11, c13, c15], [c13, c33, c35], [c15, c35, c55]]
  // positive definite at any w, and the tilt vanishes as the cell turns liquid.
  const double c55 = rho * vs * vs, k = c.c55 > 0 ? std::sqrt(c33 / c.c33 * c55 / c.c55) : 0.0;
  return {rho, c.c11 * c33 / c.c33, c.c13 * c33 / c.c33, c33, c55, c.c15 * k, c.c35 * k};
}

// What the rock physics of one cell needs, gathered at its material point X.
struct CellInputs {
  const UnitRockPhysics* unit;
  StressModel model;
  double vp0, vs0, rho0;   // baseline at X
  double exx, ezz;         // strain change
  double sm0, sm1;         // mean effective stress, initial and now (only for stress models)
  double p0, p1;           // pore pressure, initial and now (only with a fluid)
  double sw1;              // water saturation now (only with a fluid)
  double e0, e1;           // crack density, initial and now
  double c0, c1;           // the cracks' <cos 2 theta>, initial and now (Hudson from the engine)
  double s0, s1;           // and their <sin 2 theta>
  double r11 = 1, r13 = 1, r33 = 1, r55 = 1;  // dem_contacts: C(step) / C(step 0)
};

// The stress model, fluid substitution and cracks of one cell (see the header). Throws Error
// (with the reason, not the place: the caller adds material and position).
CellElastic evaluate_cell(const CellInputs& in, std::size_t step, double dp) {
  const UnitRockPhysics& unit = *in.unit;
  const double rho_strained = in.rho0 / (1.0 + in.exx + in.ezz);  // mass conservation
  const double mu0 = in.rho0 * in.vs0 * in.vs0;
  const double K0 = in.rho0 * in.vp0 * in.vp0 - 4.0 / 3.0 * mu0;
  if (needs_stress(in.model) && !(in.sm1 > 0)) {
    throw InputError(fmt::format(
        "step {} (dp = {:g} MPa): the mean effective stress becomes {:.3g} MPa (not compressive): its "
        "stress model does not apply; reduce the injection dp",
        step, dp * 1e-6, in.sm1 * 1e-6));
  }
  if (in.model == StressModel::walton_anisotropic) {
    // Each stiffness component scales by the pack's C(eps0 + d eps) / C(eps0).
    const WaltonLimit limit = unit.walton_rough ? WaltonLimit::rough : WaltonLimit::smooth;
    const double e0 = walton_hydrostatic_strain(unit.K_min, unit.G_min, unit.porosity, unit.coordination, in.sm0);
    const double e1 = e0 - 0.5 * in.exx, e3 = e0 - in.ezz;  // compression positive; eps_yy = 0
    const Stiffness C0 = walton_anisotropic(unit.K_min, unit.G_min, unit.porosity, unit.coordination, e0, e0, limit);
    const Stiffness C1 = walton_anisotropic(unit.K_min, unit.G_min, unit.porosity, unit.coordination, e1, e3, limit);
    const CellElastic b = isotropic_cell(rho_strained, K0, mu0);
    return {rho_strained, b.c11 * C1(0, 0) / C0(0, 0), b.c13 * C1(0, 2) / C0(0, 2), b.c33 * C1(2, 2) / C0(2, 2),
            b.c55 * C1(4, 4) / C0(4, 4)};
  }
  if (in.model == StressModel::dem_contacts) {
    // Each stiffness component scales by the DEM contacts' C(step) / C(step 0).
    const CellElastic b = isotropic_cell(rho_strained, K0, mu0);
    return {rho_strained, b.c11 * in.r11, b.c13 * in.r13, b.c33 * in.r33, b.c55 * in.r55};
  }
  // Stress factor of the frame moduli (f) or of the velocities (R-factor).
  double f_moduli = 1.0, v_ratio = 1.0;
  if (in.model == StressModel::hertz_mindlin) f_moduli = std::cbrt(in.sm1 / in.sm0);
  if (in.model == StressModel::macbeth)
    f_moduli = macbeth_modulus(1.0, unit.macbeth_E, unit.macbeth_P, in.sm1) /
               macbeth_modulus(1.0, unit.macbeth_E, unit.macbeth_P, in.sm0);
  if (in.model == StressModel::r_factor) v_ratio = r_factor_velocity_ratio(unit.r_factor, in.ezz);
  double K = 0, mu = mu0 * f_moduli, rho = rho_strained;
  if (unit.fluid.kind == FluidKind::none) {
    // The stress factor acts on the velocities, V = V0 sqrt(f): the density change from strain
    // does not change V, so the moduli scale with rho / rho0 as well.
    K = K0 * f_moduli * rho / in.rho0;
    mu *= rho / in.rho0;
  } else {
    const FluidProperties fl0 = fluid_at(unit.fluid, in.p0, unit.fluid.sw), fl1 = fluid_at(unit.fluid, in.p1, in.sw1);
    const double Kdry0 = gassmann_dry(K0, unit.K_min, fl0.K, unit.porosity);
    K = gassmann_saturated(Kdry0 * f_moduli, unit.K_min, fl1.K, unit.porosity);
    rho = (in.rho0 + unit.porosity * (fl1.rho - fl0.rho)) / (1.0 + in.exx + in.ezz);
  }
  K *= v_ratio * v_ratio;  // the R-factor scales velocities
  mu *= v_ratio * v_ratio;
  switch (unit.crack) {
    case CrackModel::none: return isotropic_cell(rho, K, mu);
    case CrackModel::budiansky_oconnell: {
      const auto a = budiansky_oconnell_dry(K, mu, in.e0, CrackForm::self_consistent);
      const auto b = budiansky_oconnell_dry(K, mu, in.e1, CrackForm::self_consistent);
      return isotropic_cell(rho, K * (b.K / a.K), mu * (b.G / a.G));
    }
    case CrackModel::hudson: {  // C = C0 + dC(e1) - dC(e0), first order, the sets' corrections added
      const Stiffness C0 = isotropic_stiffness(K, mu);
      auto correction = [&](double e, double c, double sn) {  // hudson_first_order returns C0 + its set's dC
        const CrackSets q = crack_sets(unit, e, c, sn);
        const Stiffness d = hudson_first_order(K, mu, q.e_a, unit.crack_aspect_ratio, 0.0, 0.0, CrackNormal::x1) +
                            hudson_first_order(K, mu, q.e_b, unit.crack_aspect_ratio, 0.0, 0.0, CrackNormal::x3) - 2 * C0;
        return q.phi != 0 ? rotated_xz(d, q.phi) : d;  // the sets' frame turned to theirs
      };
      const Stiffness C = C0 + correction(in.e1, in.c1, in.s1) - correction(in.e0, in.c0, in.s0);
      return {rho, C(0, 0), C(0, 2), C(2, 2), C(4, 4), C(0, 4), C(2, 4)};
    }
    case CrackModel::linear_slip: {  // S = S(K, mu) + dS(e1) - dS(e0)
      auto excess = [&](double e, double c, double sn) {
        const CrackSets q = crack_sets(unit, e, c, sn);
        const Stiffness d = linear_slip_excess_compliance(K, mu, q.e_a, q.e_b);
        return q.phi != 0 ? rotated_xz_compliance(d, q.phi) : d;
      };
      const Stiffness S = Stiffness(isotropic_stiffness(K, mu).inverse()) + excess(in.e1, in.c1, in.s1) - excess(in.e0, in.c0, in.s0);
      const Stiffness C = S.inverse();
      return {rho, C(0, 0), C(0, 2), C(2, 2), C(4, 4), C(0, 4), C(2, 4)};
    }
  }
  return isotropic_cell(rho, K, mu);
}

}  // namespace

std::vector<ElasticModel> build_velocity_models(const BaseModel& base,
                                                const geomech::GeomechState& state,
                                                const std::function<void(long, long)>& progress) {
  std::vector<ElasticModel> out;
  out.push_back({base.vp, base.vs, base.rho, {}, {}, {}, {}, {}, {}});
  if (state.steps.empty()) return out;
  const Field sm0 = mean_effective_field(state.steps[0], state);
  // Hertz-Mindlin, MacBeth and Walton need a compressive initial state wherever a unit uses
  // them: checked on the seismic cells' own units.
  for (std::size_t n = 0; n < base.unit.size(); ++n) {
    const UnitRockPhysics& u = base.units[base.unit[n]];
    if (!needs_stress(resolved(u.stress, base.reservoir[n] != 0))) continue;
    const int i = static_cast<int>(n % base.grid.nx), k = static_cast<int>(n / base.grid.nx);
    const double s0 = interpolate_masked(sm0, state.region, base.reservoir[n], base.grid.x(i), base.grid.z(k));
    if (!(s0 > 0)) {
      throw InputError(fmt::format(
          "initial mean effective stress in material {} at x = {:g} m, z = {:g} m is {:.3g} MPa: "
          "its stress model needs compression (> 0); lower geomech.pp_gradient or raise geomech.k0",
          u.name, base.grid.x(i), base.grid.z(k), s0 * 1e-6));
    }
  }
  auto log_field = [](const Field& f) {
    Field o = f;
    for (double& v : o.data) v = std::log(v);
    return o;
  };
  // Baseline properties are interpolated in their logarithm: a reflector that moves by a
  // fraction f of a cell then splits its log-impedance contrast (the reflectivity) between the
  // two neighbouring interfaces in the ratio (1 - f) : f, so the reflectivity centroid moves by
  // exactly f cells (linear interpolation of V itself moves it by less, ~8 % less for a 15 %
  // contrast).
  const Field log_vp = log_field(base.vp), log_vs = log_field(base.vs), log_rho = log_field(base.rho);
  const Grid2D& g = base.grid;
  bool anisotropic = false;
  for (const auto& u : base.units)
    anisotropic = anisotropic || u.crack == CrackModel::hudson || u.crack == CrackModel::linear_slip ||
                  u.stress == StressModel::walton_anisotropic || u.stress == StressModel::dem_contacts;
  // Tilt (c15, c35) only from the engine's crack orientation with an anisotropic crack model.
  bool tilt = false;
  for (const auto& u : base.units)
    tilt = tilt || (u.crack_normal_from_engine && (u.crack == CrackModel::hudson || u.crack == CrackModel::linear_slip));
  auto store = [anisotropic, tilt](ElasticModel& m, std::size_t n, const CellElastic& c) {
    m.rho.data[n] = c.rho;
    m.vp.data[n] = std::sqrt(c.c33 / c.rho);  // vertical velocities (isotropic: the velocities)
    m.vs.data[n] = std::sqrt(c.c55 / c.rho);
    if (!anisotropic) return;
    m.c11.data[n] = c.c11;
    m.c13.data[n] = c.c13;
    m.c33.data[n] = c.c33;
    m.c55.data[n] = c.c55;
    if (!tilt) return;
    m.c15.data[n] = c.c15;
    m.c35.data[n] = c.c35;
  };
  if (anisotropic) {  // the base model as an (isotropic) stiffness too
    out[0].c11 = out[0].c13 = out[0].c33 = out[0].c55 = Field(g, "Pa");
    for (std::size_t n = 0; n < g.size(); ++n) {
      const double mu = base.rho.data[n] * base.vs.data[n] * base.vs.data[n];
      const CellElastic c = isotropic_cell(base.rho.data[n], base.rho.data[n] * base.vp.data[n] * base.vp.data[n] - 4.0 / 3.0 * mu, mu);
      out[0].c11.data[n] = c.c11;
      out[0].c13.data[n] = c.c13;
      out[0].c33.data[n] = c.c33;
      out[0].c55.data[n] = c.c55;
    }
    if (tilt) out[0].c15 = out[0].c35 = Field(g, "Pa", 0.0);
  }
  std::vector<std::uint8_t> liquid(g.size(), 0);
  bool any_liquid = false;
  for (std::size_t n = 0; n < g.size(); ++n) {
    liquid[n] = base.units[base.unit[n]].liquid ? 1 : 0;
    any_liquid = any_liquid || liquid[n];
  }
  const geomech::StepState& s0state = state.steps[0];
  const bool has_cracks0 = !s0state.crack_density.data.empty();
  const long total = static_cast<long>(state.steps.size() - 1) * g.nz;
  for (std::size_t step = 1; step < state.steps.size(); ++step) {
    const geomech::StepState& s = state.steps[step];
    const Field sm = mean_effective_field(s, state);
    const bool has_cracks = !s.crack_density.data.empty();
    auto product = [](const Field& e, const Field& c) {
      if (e.data.empty() || c.data.size() != e.data.size()) return Field();
      Field f = e;
      for (std::size_t n = 0; n < f.data.size(); ++n) f.data[n] *= c.data[n];
      return f;
    };
    const Field oriented = product(s.crack_density, s.crack_orientation);
    const Field oriented0 = product(s0state.crack_density, s0state.crack_orientation);
    const Field tilted = product(s.crack_density, s.crack_orientation_sin);
    const Field tilted0 = product(s0state.crack_density, s0state.crack_orientation_sin);
    for (const auto& u : base.units)
      if (u.stress == StressModel::dem_contacts && (s.dem_c11.data.empty() || s0state.dem_c11.data.empty()))
        throw InputError(fmt::format("material {}: stress_model = dem_contacts needs the particle engine's contact "
                                     "stiffness (engine = \"particles\"); step {} has none",
                                     u.name, step));
    ElasticModel m{Field(g, "m/s"), Field(g, "m/s"), Field(g, "kg/m^3"), {}, {}, {}, {}, {}, {}};
    if (anisotropic) m.c11 = m.c13 = m.c33 = m.c55 = Field(g, "Pa");
    if (tilt) m.c15 = m.c35 = Field(g, "Pa", 0.0);
    std::string failure;
#pragma omp parallel for schedule(dynamic, 4)
    for (int k = 0; k < g.nz; ++k) {
      for (int i = 0; i < g.nx; ++i) {
        const double yx = g.x(i), yz = g.z(k);
        double X = yx, Z = yz;
        for (int it = 0; it < 4; ++it) {  // X = y - u(X); contraction since |grad u| << 1
          X = yx - interpolate(s.ux, X, Z);
          Z = yz - interpolate(s.uz, X, Z);
        }
        std::size_t cell = nearest_cell(g, X, Z);
        // The liquid nodes' share of the stencil at X (0 without liquids), and the rock node
        // that weighs most.
        double w_liquid = 0;
        bool near_liquid = false;  // a liquid node in the stencil, whatever its weight
        if (any_liquid) {
          const Stencil st = bilinear_stencil(g, X, Z);
          double w_best = -1, w_rock = 0;
          for (int q = 0; q < 4; ++q) {
            if (liquid[st.node[q]]) {
              w_liquid += st.weight[q];
              near_liquid = true;
            } else {
              w_rock += st.weight[q];
              if (st.weight[q] > w_best) {
                w_best = st.weight[q];
                cell = st.node[q];
              }
            }
          }
          if (w_rock <= 1e-12) {  // all liquid: the baseline liquid, moved
            const std::size_t n = g.index(k, i);
            const double rho_l = std::exp(interpolate(log_rho, X, Z)), vp_l = std::exp(interpolate(log_vp, X, Z));
            store(m, n, isotropic_cell(rho_l, rho_l * vp_l * vp_l, 0.0));
            continue;
          }
        }
        const std::uint8_t reg = base.reservoir[cell];
        const UnitRockPhysics& unit = base.units[base.unit[cell]];
        auto at = [&](const Field& f) { return interpolate_masked(f, state.region, reg, X, Z); };
        // Baseline at X: on the rock nodes alone where liquid ones share the stencil.
        auto baseline = [&](const Field& lf) {
          return std::exp(near_liquid ? interpolate_masked(lf, liquid, 0, X, Z) : interpolate(lf, X, Z));
        };
        CellInputs in{};
        in.unit = &unit;
        in.model = resolved(unit.stress, reg != 0);
        in.vp0 = baseline(log_vp);
        in.vs0 = baseline(log_vs);
        in.rho0 = baseline(log_rho);
        in.exx = at(s.exx);
        in.ezz = at(s.ezz);
        if (needs_stress(in.model)) {
          in.sm0 = at(sm0);
          in.sm1 = at(sm);
        }
        if (in.model == StressModel::dem_contacts) {
          auto ratio = [&](const Field& now, const Field& then) {
            const double a = at(now), b = at(then);
            return a > 0 && b > 0 ? a / b : std::nan("");
          };
          in.r11 = ratio(s.dem_c11, s0state.dem_c11);
          in.r13 = ratio(s.dem_c13, s0state.dem_c13);
          in.r33 = ratio(s.dem_c33, s0state.dem_c33);
          in.r55 = ratio(s.dem_c55, s0state.dem_c55);
          if (!std::isfinite(in.r11 * in.r13 * in.r33 * in.r55)) {
#pragma omp critical
            failure = fmt::format("material {} at x = {:g} m, z = {:g} m: the particle model's contacts there carry no "
                                  "compression at step 0 or step {} (dem_contacts: no frame stiffness); use another "
                                  "stress_model for this material",
                                  unit.name, X, Z, step);
            continue;
          }
        }
        if (unit.fluid.kind != FluidKind::none) {
          in.p0 = at(s0state.pp);
          in.p1 = at(s.pp);
          in.sw1 = reg != 0 && s.sw ? *s.sw : unit.fluid.sw;
        }
        // The crack density per reporting cell, or averaged over the unit's crack_window.
        auto crack_at = [&](const Field& f) {
          return unit.crack_window > 0 ? window_mean(f, state.region, reg, X, Z, unit.crack_window) : at(f);
        };
        const double e0raw = has_cracks0 ? crack_at(s0state.crack_density) : 0.0, e1raw = has_cracks ? crack_at(s.crack_density) : 0.0;
        in.e0 = std::max(0.0, e0raw);
        in.e1 = std::max(0.0, e1raw);
        // <cos 2 theta> weighted by the density: interpolate e c and divide by the interpolated e
        // (the orientation alone is 0 where no crack is, and would pull its neighbours to 50/50).
        in.c0 = e0raw > 0 && !oriented0.data.empty() ? crack_at(oriented0) / e0raw : 0.0;
        in.c1 = e1raw > 0 && !oriented.data.empty() ? crack_at(oriented) / e1raw : 0.0;
        in.s0 = e0raw > 0 && !tilted0.data.empty() ? crack_at(tilted0) / e0raw : 0.0;
        in.s1 = e1raw > 0 && !tilted.data.empty() ? crack_at(tilted) / e1raw : 0.0;
        try {
          CellElastic c = evaluate_cell(in, step, s.dp);
          if (w_liquid > 0) c = mixed_with_liquid(c, w_liquid, std::exp(interpolate_masked(log_vp, liquid, 1, X, Z)),
                                                  std::exp(interpolate_masked(log_rho, liquid, 1, X, Z)));
          store(m, g.index(k, i), c);
        } catch (const Error& e) {
#pragma omp critical
          failure = fmt::format("material {} at x = {:g} m, z = {:g} m: {}", unit.name, X, Z, e.what());
        }
      }
      if (progress) {
#pragma omp critical
        progress(static_cast<long>(step - 1) * g.nz + k, total);
      }
    }
    if (!failure.empty()) throw InputError(failure);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace fourd::rockphys
