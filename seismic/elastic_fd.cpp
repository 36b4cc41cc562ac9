#include "seismic/elastic_fd.h"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "core/error.h"
#include "seismic/cpml.h"
#include "seismic/flush_subnormals.h"
#include "seismic/elastic_kernel.h"
#include "seismic/viscoelastic.h"

namespace fourd::seismic {

namespace {

namespace ek = elastic_kernel;

void validate_model(const ElasticModel& m) {
  const Grid2D& g = m.grid;
  if (g.vertical != VerticalAxis::depth) throw InputError("ElasticModel: grid.vertical is time; the elastic FD needs a depth grid");
  if (g.nx < 8 || g.nz < 8)
    throw InputError(fmt::format("ElasticModel: grid is {} x {} cells; the solver needs at least 8 x 8", g.nx, g.nz));
  if (!(g.dx > 0) || std::abs(g.dx - g.dz) > 1e-9 * g.dx)
    throw InputError(fmt::format("ElasticModel: dx = {} m and dz = {} m: the FD needs square cells, dx == dz > 0", g.dx, g.dz));
  const std::size_t n = g.size();
  if (m.vp.size() != n || m.vs.size() != n || m.rho.size() != n)
    throw InputError(fmt::format("ElasticModel: vp, vs, rho have {}, {}, {} values; the {} x {} grid needs {}", m.vp.size(),
                                 m.vs.size(), m.rho.size(), g.nx, g.nz, n));
  const double min_ratio = std::sqrt(4.0 / 3.0);
  for (std::size_t c = 0; c < n; ++c) {
    const double vp = m.vp[c], vs = m.vs[c], rho = m.rho[c];
    const double x = g.x(static_cast<int>(c % g.nx)), z = g.z(static_cast<int>(c / g.nx));
    if (!(std::isfinite(vp) && vp > 0) || !(std::isfinite(rho) && rho > 0) || !(std::isfinite(vs) && vs >= 0))
      throw InputError(fmt::format("ElasticModel: vp = {} m/s, vs = {} m/s, rho = {} kg/m^3 at x = {} m, z = {} m: vp and rho "
                                   "must be finite and > 0, vs finite and >= 0", vp, vs, rho, x, z));
    if (vs > 0 && vp < min_ratio * vs * (1 - 1e-6))
      throw InputError(fmt::format("ElasticModel: vp / vs = {:.4g} at x = {} m, z = {} m (vp {} m/s, vs {} m/s) is below "
                                   "sqrt(4/3) = 1.1547: a negative bulk modulus; raise vp or lower vs", vp / vs, x, z, vp, vs));
  }
  const bool vti = !m.c11.empty() || !m.c13.empty() || !m.c33.empty() || !m.c55.empty();
  if (!m.qp.empty() || !m.qs.empty()) {
    if (m.qp.size() != n || m.qs.size() != n)
      throw InputError(fmt::format("ElasticModel: qp, qs have {}, {} values; give both on the {} x {} grid ({}) or neither", m.qp.size(),
                                   m.qs.size(), g.nx, g.nz, n));
    if (vti) throw InputError("ElasticModel: attenuation (qp, qs) with VTI stiffness is not supported: give one or the other");
    for (std::size_t c = 0; c < n; ++c)
      if (!(m.qp[c] > 0) || !(m.qs[c] > 0) || std::isnan(m.qp[c]) || std::isnan(m.qs[c]))
        throw InputError(fmt::format("ElasticModel: qp = {}, qs = {} at x = {} m, z = {} m: Q must be > 0 (infinite: no attenuation)", m.qp[c],
                                     m.qs[c], g.x(static_cast<int>(c % g.nx)), g.z(static_cast<int>(c / g.nx))));
  }
  const bool tilted = !m.c15.empty() || !m.c35.empty();
  if (tilted && !vti) throw InputError("ElasticModel: c15, c35 (tilt) need c11, c13, c33, c55 too");
  if (tilted && (m.c15.size() != n || m.c35.size() != n))
    throw InputError(fmt::format("ElasticModel: c15, c35 have {}, {} values; give both on the {} x {} grid ({}) or neither", m.c15.size(),
                                 m.c35.size(), g.nx, g.nz, n));
  if (tilted)
    for (std::size_t c = 0; c < n; ++c) {
      const double c11 = m.c11[c], c13 = m.c13[c], c33 = m.c33[c], c55 = m.c55[c], c15 = m.c15[c], c35 = m.c35[c];
      const double det = c11 * (c33 * c55 - c35 * c35) - c13 * (c13 * c55 - c35 * c15) + c15 * (c13 * c35 - c33 * c15);
      const bool fluid = c55 == 0 && c15 == 0 && c35 == 0;
      if (!std::isfinite(c15) || !std::isfinite(c35) || !(fluid || det > 0))
        throw InputError(fmt::format("ElasticModel: c15 = {:.6g}, c35 = {:.6g} Pa at x = {} m, z = {} m make the stiffness [[c11, c13, c15], "
                                     "[c13, c33, c35], [c15, c35, c55]] not positive definite (determinant {:.4g} Pa^3)",
                                     c15, c35, g.x(static_cast<int>(c % g.nx)), g.z(static_cast<int>(c / g.nx)), det));
    }
  if (!vti) return;
  if (m.c11.size() != n || m.c13.size() != n || m.c33.size() != n || m.c55.size() != n)
    throw InputError(fmt::format("ElasticModel: c11, c13, c33, c55 have {}, {}, {}, {} values; give all four on the {} x {} grid ({}) or none",
                                 m.c11.size(), m.c13.size(), m.c33.size(), m.c55.size(), g.nx, g.nz, n));
  for (std::size_t c = 0; c < n; ++c) {
    const double c11 = m.c11[c], c13 = m.c13[c], c33 = m.c33[c], c55 = m.c55[c];
    const bool fluid = c55 == 0 && c11 == c33 && c13 == c11;
    if (!(std::isfinite(c11) && std::isfinite(c13) && std::isfinite(c33) && std::isfinite(c55)) || !(c11 > 0 && c33 > 0 && c55 >= 0) ||
        !(fluid || (c55 > 0 && c11 * c33 > c13 * c13)))
      throw InputError(fmt::format("ElasticModel: c11 = {:.6g}, c13 = {:.6g}, c33 = {:.6g}, c55 = {:.6g} Pa at x = {} m, z = {} m: the "
                                   "stiffness must be positive definite (c11, c33, c55 > 0, c11 c33 > c13^2), or a fluid's "
                                   "(c11 = c13 = c33, c55 = 0)", c11, c13, c33, c55, g.x(static_cast<int>(c % g.nx)), g.z(static_cast<int>(c / g.nx))));
  }
}

// The stiffness of cell c: the model's c_ij, or the isotropic ones from vp, vs, rho.
struct Stiffness {
  double c11, c13, c33, c55, c15 = 0, c35 = 0;
};
Stiffness stiffness(const ElasticModel& m, std::size_t c) {
  if (!m.c11.empty())
    return {m.c11[c], m.c13[c], m.c33[c], m.c55[c], m.c15.empty() ? 0.0 : m.c15[c], m.c35.empty() ? 0.0 : m.c35[c]};
  const double rho = m.rho[c], vp = m.vp[c], vs = m.vs[c];
  return {rho * vp * vp, rho * (vp * vp - 2 * vs * vs), rho * vp * vp, rho * vs * vs};
}

// The fastest qP phase velocity of cell c over all directions (m/s): vp when isotropic; for
// VTI/TTI the largest eigenvalue of the Christoffel matrix Gamma(n) = [[c11 s^2 + 2 c15 s co +
// c55 co^2, c15 s^2 + (c13 + c55) s co + c35 co^2], [., c55 s^2 + 2 c35 s co + c33 co^2]] / rho,
// n = (sin, cos), over 1-degree steps, plus 0.1 %.
double fastest_velocity(const ElasticModel& m, std::size_t c) {
  if (m.c11.empty()) return m.vp[c];
  const Stiffness k = stiffness(m, c);
  static const std::array<std::array<double, 2>, 180> angle = [] {
    std::array<std::array<double, 2>, 180> t{};
    for (int a = 0; a < 180; ++a) t[a] = {std::sin(a * 3.14159265358979323846 / 180), std::cos(a * 3.14159265358979323846 / 180)};
    return t;
  }();
  double best = 0;
  for (int a = 0; a < 180; ++a) {  // 0-90 deg suffice without tilt; a tilt needs the other half too
    const double sn = angle[a][0], cs = angle[a][1];
    const double g11 = k.c11 * sn * sn + 2 * k.c15 * sn * cs + k.c55 * cs * cs, g33 = k.c55 * sn * sn + 2 * k.c35 * sn * cs + k.c33 * cs * cs,
                 g13 = k.c15 * sn * sn + (k.c13 + k.c55) * sn * cs + k.c35 * cs * cs;
    best = std::max(best, 0.5 * (g11 + g33) + std::sqrt(0.25 * (g11 - g33) * (g11 - g33) + g13 * g13));
  }
  return 1.001 * std::sqrt(best / m.rho[c]);
}

void validate_options(const ElasticOptions& o) {
  if (o.order != 2 && o.order != 4 && o.order != 6 && o.order != 8)
    throw InputError(fmt::format("ElasticOptions: order = {}: must be 2, 4, 6 or 8", o.order));
  if (!(o.dt >= 0) || !std::isfinite(o.dt)) throw InputError(fmt::format("ElasticOptions: dt = {} s must be >= 0 (0: 0.9 of the largest stable)", o.dt));
  if (!(o.t_max > 0) || !std::isfinite(o.t_max)) throw InputError(fmt::format("ElasticOptions: t_max = {} s must be > 0", o.t_max));
  if (o.n_pml < 0 || o.n_pml > 1000) throw InputError(fmt::format("ElasticOptions: n_pml = {} must be in [0, 1000]", o.n_pml));
  if (!(o.pml_reflection > 0 && o.pml_reflection < 1))
    throw InputError(fmt::format("ElasticOptions: pml_reflection = {} must be in (0, 1)", o.pml_reflection));
  if (!(o.f_dominant > 0) || !std::isfinite(o.f_dominant))
    throw InputError(fmt::format("ElasticOptions: f_dominant = {} Hz must be > 0", o.f_dominant));
  if (!(o.cpml_sponge >= 0 || o.cpml_sponge == -1) || !std::isfinite(o.cpml_sponge))
    throw InputError(fmt::format("ElasticOptions: cpml_sponge = {} 1/s must be >= 0 (0: none) or -1 (automatic)", o.cpml_sponge));
  if (o.nan_check_interval < 1) throw InputError(fmt::format("ElasticOptions: nan_check_interval = {} must be >= 1", o.nan_check_interval));
  if (o.sls_mechanisms < 1 || o.sls_mechanisms > 8)
    throw InputError(fmt::format("ElasticOptions: sls_mechanisms = {} must be 1 to 8", o.sls_mechanisms));
  if (!(o.q_f_min >= 0 && o.q_f_max >= 0 && o.q_f_ref >= 0))
    throw InputError(fmt::format("ElasticOptions: q_f_min = {}, q_f_max = {}, q_f_ref = {} Hz must be >= 0 (0: from f_dominant)", o.q_f_min, o.q_f_max, o.q_f_ref));
}

std::size_t fastest_cell(const ElasticModel& m) {
  if (m.c11.empty()) return static_cast<std::size_t>(std::max_element(m.vp.begin(), m.vp.end()) - m.vp.begin());
  std::size_t best = 0;
  double v = 0;
  for (std::size_t c = 0; c < m.vp.size(); ++c)
    if (const double f = fastest_velocity(m, c); f > v) v = f, best = c;
  return best;
}

// The attenuation's mechanisms over the options' band (defaults from f_dominant).
Sls sls_of(const ElasticOptions& o) {
  const double f_min = o.q_f_min > 0 ? o.q_f_min : o.f_dominant / 5, f_max = o.q_f_max > 0 ? o.q_f_max : 3 * o.f_dominant;
  return make_sls(o.sls_mechanisms, f_min, f_max);
}
double q_f_ref(const ElasticOptions& o) { return o.q_f_ref > 0 ? o.q_f_ref : o.f_dominant; }

// With attenuation: the model with its unrelaxed velocities (sqrt(P_U / rho), sqrt(mu_U / rho)),
// which the stencils and the CFL take, and per cell eta = tau / (1 + L tau) for P and S
// (viscoelastic.h); without it the model itself and no eta.
ElasticModel unrelaxed(const ElasticModel& m, const ElasticOptions& o, std::vector<double>* eta_p = nullptr, std::vector<double>* eta_s = nullptr) {
  if (m.qp.empty()) return m;
  const Sls sls = sls_of(o);
  const double f_ref = q_f_ref(o);
  const int L = sls.n();
  std::map<float, double> fits;  // Q -> tau (models repeat their Q values)
  auto tau_of = [&](float q) {
    if (std::isinf(q)) return 0.0;
    auto it = fits.find(q);
    if (it == fits.end()) it = fits.emplace(q, sls.fit(q)).first;
    return it->second;
  };
  ElasticModel u = m;
  u.qp.clear(), u.qs.clear();
  if (eta_p) eta_p->resize(m.vp.size()), eta_s->resize(m.vp.size());
  for (std::size_t c = 0; c < m.vp.size(); ++c) {
    const double tp = tau_of(m.qp[c]), ts = m.vs[c] > 0 ? tau_of(m.qs[c]) : 0.0, rho = m.rho[c];
    const double p_u = sls.relaxed_modulus(tp, rho, m.vp[c], f_ref) * (1 + L * tp);
    const double mu_u = m.vs[c] > 0 ? sls.relaxed_modulus(ts, rho, m.vs[c], f_ref) * (1 + L * ts) : 0.0;
    if (!(p_u - 4.0 / 3.0 * mu_u > 0))
      throw InputError(fmt::format("ElasticModel: qp = {}, qs = {} with vp = {} m/s, vs = {} m/s at x = {} m, z = {} m give a non-positive "
                                   "unrelaxed bulk modulus (P_U - 4/3 mu_U = {:.4g} Pa): the S attenuation's dispersion outgrows the P "
                                   "one's at this vp / vs ({:.4g}); raise qs or vp / vs",
                                   m.qp[c], m.qs[c], m.vp[c], m.vs[c], m.grid.x(static_cast<int>(c % m.grid.nx)), m.grid.z(static_cast<int>(c / m.grid.nx)),
                                   p_u - 4.0 / 3.0 * mu_u, static_cast<double>(m.vp[c]) / m.vs[c]));
    u.vp[c] = static_cast<float>(std::sqrt(p_u / rho)), u.vs[c] = static_cast<float>(std::sqrt(mu_u / rho));
    if (eta_p) (*eta_p)[c] = tp / (1 + L * tp), (*eta_s)[c] = ts / (1 + L * ts);
  }
  return u;
}

}  // namespace

double cpml_shear_ratio(const ElasticModel& model, const ElasticOptions& options) {
  if (options.n_pml <= 0) return 0;
  const Grid2D& g = model.grid;
  double vs_edge = std::numeric_limits<double>::infinity(), vp_max = 0;
  auto edge = [&](int k, int i) {
    const float v = model.vs[g.index(k, i)];
    if (v > 0) vs_edge = std::min<double>(vs_edge, v);
  };
  for (int k = 0; k < g.nz; ++k) edge(k, 0), edge(k, g.nx - 1);
  for (int i = 0; i < g.nx; ++i) {
    edge(g.nz - 1, i);
    if (!options.free_surface) edge(0, i);
  }
  for (float v : model.vp) vp_max = std::max<double>(vp_max, v);
  return std::isfinite(vs_edge) ? vp_max / vs_edge : 0.0;
}

double cpml_constant_alpha_above(const ElasticOptions& options) { return options.free_surface ? 3.0 : 5.0; }

double elastic_max_stable_dt(const ElasticModel& model, const ElasticOptions& options) {
  validate_model(model);
  validate_options(options);
  const ElasticModel u = unrelaxed(model, options);
  const std::vector<double> c = staggered_coefficients(options.order, options.coefficients);
  return model.grid.dx / (fastest_velocity(u, fastest_cell(u)) * std::sqrt(2.0) * stencil_sum(c));
}

struct ElasticSolver::Impl {
  Grid2D grid;
  ElasticOptions options;
  double dt_stable = 0;
  int n_pml = 0, n_top = 0;
  ek::Layout layout;
  ek::Stencil stencil;
  std::vector<float> vx, vz, sxx, szz, sxz, bx, bz, c11, c13, c33, mxz;
  ek::Cpml cpml;
  ek::Sponge sponge;
  std::vector<Stiffness> stiffness_model;  // per model cell, for energy()
  std::vector<double> rho_model;
  // Attenuation: the stresses before the update, per cell alpha, beta (centres) and gamma (sxz
  // nodes) mapping the elastic increments to the mechanisms' sources (see anelastic_step), and
  // per mechanism its Crank-Nicolson factors and memory variables (as dt r, Pa per step).
  // Tilt: per centre the inverse of [[c11, c13], [c13, c33]] (i11, i13, i33) and c15, c35;
  // per sxz node 1 / c55 (0 in fluids) and the four cells' mean c15, c35; the recovered rates
  // (dt vx_x, dt vz_z, dt gamma_t) of a step.
  bool tilted = false;
  std::vector<float> i11, i13, i33, t15, t35, i55, n15, n35, rate_x, rate_z, rate_g;
  void tilt_step();
  bool anelastic = false;
  std::vector<float> sxx0, szz0, sxz0, alpha, beta, gamma;
  std::vector<float> e1, e2;
  std::vector<std::vector<float>> rxx, rzz, rxz;
  void anelastic_step();

  ek::Fields fields() { return {vx.data(), vz.data(), sxx.data(), szz.data(), sxz.data()}; }
  ek::Coefficients coefficients() const { return {bx.data(), bz.data(), c11.data(), c13.data(), c33.data(), mxz.data()}; }

  // A point's interpolation stencil on the nodes of a component offset (ox, oz) cells from the
  // centres: Kaiser-windowed sinc, 8 nodes per axis (Hicks 2002, Geophysics 67(1) 156: half
  // width r = 4, b = 6.31, accurate to about half the Nyquist wavenumber), the same weights
  // for receivers (interpolation) and sources (its adjoint). Below a free surface only rows at
  // or under it hold the field (row 0 of each component; the stresses' image rows and vz's
  // extrapolated row -1 do not): where the sinc would reach above row 0, the z weights are the
  // cubic Lagrange ones on the four rows nearest the point from row 0 down (4th order; they
  // extrapolate to a point above row 0, e.g. a vz source at the surface itself from rows
  // 1/2 .. 7/2; a vz receiver there takes surface_vz instead).
  // InputError outside the model's cell centres.
  struct PointStencil {
    std::vector<std::size_t> cell;
    std::vector<float> weight;
  };
  static constexpr int sinc_half_width = 4;
  static constexpr double kaiser_b = 6.31;
  static void sinc_weights(double pos, std::vector<int>& node, std::vector<double>& w) {
    constexpr double pi = 3.14159265358979323846;
    node.clear(), w.clear();
    const int base = static_cast<int>(std::floor(pos + 1e-9));
    const double frac = pos - base;
    if (std::abs(frac) < 1e-9) {  // on a node: exactly it
      node.push_back(base), w.push_back(1.0);
      return;
    }
    const double i0b = std::cyl_bessel_i(0.0, kaiser_b);
    for (int j = base - sinc_half_width + 1; j <= base + sinc_half_width; ++j) {
      const double x = pos - j, q = x / sinc_half_width;
      node.push_back(j);
      w.push_back(std::sin(pi * x) / (pi * x) * std::cyl_bessel_i(0.0, kaiser_b * std::sqrt(std::max(0.0, 1 - q * q))) / i0b);
    }
  }
  // z weights with the first valid row `first` (a free surface's row 0; none: the halo's).
  static void z_weights(double pos, int first, std::vector<int>& node, std::vector<double>& w) {
    sinc_weights(pos, node, w);
    if (node.front() >= first) return;
    const int j0 = std::max(first, static_cast<int>(std::floor(pos)) - 1);
    node.clear(), w.clear();
    for (int a = 0; a < 4; ++a) {
      double l = 1;
      for (int b = 0; b < 4; ++b)
        if (b != a) l *= (pos - (j0 + b)) / static_cast<double>(a - b);
      node.push_back(j0 + a), w.push_back(l);
    }
  }
  PointStencil point(double x, double z, double ox, double oz, const char* what) const {
    const double eps = 1e-9;
    const double fx0 = (x - grid.x0) / grid.dx, fz0 = (z - grid.z0) / grid.dz;
    if (!(fx0 >= -eps && fx0 <= grid.nx - 1 + eps && fz0 >= -eps && fz0 <= grid.nz - 1 + eps))
      throw InputError(fmt::format("ElasticSolver: {} at x = {} m, z = {} m lies outside the model's cell centres, x in [{}, {}] m, "
                                   "z in [{}, {}] m", what, x, z, grid.x0, grid.x(grid.nx - 1), grid.z0, grid.z(grid.nz - 1)));
    std::vector<int> ni, nk;
    std::vector<double> wi, wk;
    sinc_weights(fx0 - ox + n_pml, ni, wi);
    z_weights(fz0 - oz + n_top, options.free_surface ? 0 : -ek::Layout::halo, nk, wk);
    PointStencil s;
    for (std::size_t a = 0; a < nk.size(); ++a)
      for (std::size_t b = 0; b < ni.size(); ++b) {
        s.cell.push_back(layout.at(nk[a], ni[b]));
        s.weight.push_back(static_cast<float>(wk[a] * wi[b]));
      }
    return s;
  }

  struct Force {
    PointStencil at;
    bool along_x = true;
    Wavelet f;
  };
  struct Moment {
    PointStencil centre, shear;
    double mxx = 0, mzz = 0, mxz = 0;
    Wavelet m;
  };
  std::vector<Force> forces;
  std::vector<Moment> moments;
  // A vz receiver above the first vz row under a free surface (z - z0 < dz / 2): per vz column
  // x_i of its x stencil, the cubic p(u) (u = (z - z0) / dz) through vz at u = 1/2, 3/2, 5/2
  // whose slope at the surface is the traction-free one, dvz/dz = -(c13 / c33) dvx/dx (szz = 0;
  // dvx/dx from the surface row's vx by the staggered stencil), evaluated at the receiver: vz
  // weights on the three rows and vx weights on the surface row (the cubic Lagrange
  // extrapolation from four rows below, without the surface condition, was 0.21-0.42 % off
  // Garvin's surface vz at dx 5 m).
  void surface_vz(double x, double z, PointStencil& vz, PointStencil& vz_vx) const {
    const double u = (z - grid.z0) / grid.dz;
    std::vector<int> ni;
    std::vector<double> wi;
    sinc_weights((x - grid.x0) / grid.dx + n_pml, ni, wi);
    // p(u) = c0 + c1 u + c2 u^2 + c3 u^3, c1 = dz dvz/dz(0); [c0 c2 c3] = A^-1 (v - u_m c1).
    // The stencil below gives dx dvx/dx: c1 in those units takes dz / dx (1: the cells are
    // square, validate_model refuses others).
    const double um[3] = {0.5, 1.5, 2.5};
    Eigen::Matrix3d A;
    for (int m = 0; m < 3; ++m) A.row(m) << 1.0, um[m] * um[m], um[m] * um[m] * um[m];
    const Eigen::Vector3d e(1.0, u * u, u * u * u);
    const Eigen::Vector3d G = A.transpose().fullPivLu().solve(e);  // p(u) = G . v + H c1
    const double H = u - (G(0) * um[0] + G(1) * um[1] + G(2) * um[2]);
    vz = PointStencil{}, vz_vx = PointStencil{};
    for (std::size_t b = 0; b < ni.size(); ++b) {
      for (int m = 0; m < 3; ++m) vz.cell.push_back(layout.at(m, ni[b])), vz.weight.push_back(static_cast<float>(wi[b] * G(m)));
      // c1 = -(c13 / c33) sum_n c_n (vx[i + n - 1] - vx[i - n]) (vx[i] sits at x_i + dx/2).
      const std::size_t at = layout.at(0, ni[b]);
      const double ratio = c33[at] != 0.0f ? static_cast<double>(c13[at]) / c33[at] : 0.0;
      for (int n = 1; n <= stencil.n; ++n) {
        const double w = -wi[b] * H * ratio * stencil.c[n - 1] * (grid.dz / grid.dx);
        vz_vx.cell.push_back(layout.at(0, ni[b] + n - 1)), vz_vx.weight.push_back(static_cast<float>(w));
        vz_vx.cell.push_back(layout.at(0, ni[b] - n)), vz_vx.weight.push_back(static_cast<float>(-w));
      }
    }
  }

  struct Receiver {
    PointStencil vx, vz, centre, vz_vx;  // vz_vx: a surface vz receiver's weights on vx (surface_vz)
    double vx_half = 0, vz_half = 0;  // at the last half step
  };
  std::vector<Receiver> receivers;
  static double sample(const PointStencil& s, const std::vector<float>& f) {
    double v = 0;
    for (std::size_t c = 0; c < s.cell.size(); ++c) v += static_cast<double>(s.weight[c]) * f[s.cell[c]];
    return v;
  }

  // For advance(): per layout row, what step() does to it after its velocity update (the
  // sponge, then the forces, then the receivers' velocity cells read into slots) and after its
  // stress update (the moments, the sponge, the receivers' sxx and szz cells), in step()'s order
  // for every cell; rebuilt when sources or receivers are added. Items: {kind, a, b}.
  struct RowItem {
    int kind;  // velocity: 0 sponge, 1 force, 2 read vx, 3 read vz; stress: 0 moment centre, 1 moment shear, 2 sponge, 3 read sxx, 4 read szz
    std::size_t a, b;  // sponge entry; force or moment, cell; read: cell index, slot
  };
  struct RowItems {
    std::vector<std::size_t> start;
    std::vector<RowItem> items;
  };
  bool rows_stale = true, rows_inside = true;  // rows_inside: no source or receiver cell in a halo row
  RowItems velocity_items, stress_items;
  std::size_t n_velocity_slots = 0, n_stress_slots = 0;
  std::vector<float> slots[2][2];  // [level - 1][velocity, stress]
  std::vector<double> force_w[2], moment_dm[2];
  void build_rows();
  void after_velocity(int level, int k);
  void after_stress(int level, int k);
};

void ElasticSolver::Impl::build_rows() {
  const int nz = layout.nz;
  const auto row_of = [&](std::size_t at) { return static_cast<int>(at / static_cast<std::size_t>(layout.stride)) - ek::Layout::halo; };
  std::vector<std::pair<int, RowItem>> v, t;
  for (std::size_t q = 0; q < sponge.at.size(); ++q) v.push_back({row_of(sponge.at[q]), {0, q, 0}});
  for (std::size_t f = 0; f < forces.size(); ++f)
    for (std::size_t c = 0; c < forces[f].at.cell.size(); ++c) v.push_back({row_of(forces[f].at.cell[c]), {1, f, c}});
  n_velocity_slots = n_stress_slots = 0;
  for (const Receiver& r : receivers) {
    for (std::size_t c = 0; c < r.vx.cell.size(); ++c) v.push_back({row_of(r.vx.cell[c]), {2, r.vx.cell[c], n_velocity_slots++}});
    for (std::size_t c = 0; c < r.vz.cell.size(); ++c) v.push_back({row_of(r.vz.cell[c]), {3, r.vz.cell[c], n_velocity_slots++}});
    for (std::size_t c = 0; c < r.vz_vx.cell.size(); ++c) v.push_back({row_of(r.vz_vx.cell[c]), {2, r.vz_vx.cell[c], n_velocity_slots++}});
  }
  for (std::size_t m = 0; m < moments.size(); ++m) {
    for (std::size_t c = 0; c < moments[m].centre.cell.size(); ++c) t.push_back({row_of(moments[m].centre.cell[c]), {0, m, c}});
    for (std::size_t c = 0; c < moments[m].shear.cell.size(); ++c) t.push_back({row_of(moments[m].shear.cell[c]), {1, m, c}});
  }
  for (std::size_t q = 0; q < sponge.at.size(); ++q) t.push_back({row_of(sponge.at[q]), {2, q, 0}});
  for (const Receiver& r : receivers) {
    for (std::size_t c = 0; c < r.centre.cell.size(); ++c) t.push_back({row_of(r.centre.cell[c]), {3, r.centre.cell[c], n_stress_slots++}});
    for (std::size_t c = 0; c < r.centre.cell.size(); ++c) t.push_back({row_of(r.centre.cell[c]), {4, r.centre.cell[c], n_stress_slots++}});
  }
  // By row, stably: within a row the kinds keep the order above (step()'s per cell).
  rows_inside = true;
  for (const auto* e : {&v, &t})
    for (const auto& [k, item] : *e) rows_inside = rows_inside && k >= 0 && k < nz;
  auto by_row = [nz](std::vector<std::pair<int, RowItem>>& e, RowItems& out) {
    std::stable_sort(e.begin(), e.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    out.start.assign(static_cast<std::size_t>(nz) + 1, 0);
    out.items.clear();
    for (const auto& [k, item] : e) {
      if (k < 0 || k >= nz) continue;  // a halo cell (thin CPML): advance() then takes single steps
      ++out.start[static_cast<std::size_t>(k) + 1];
      out.items.push_back(item);
    }
    for (int k = 0; k < nz; ++k) out.start[k + 1] += out.start[k];
  };
  by_row(v, velocity_items), by_row(t, stress_items);
  for (auto& l : slots) l[0].assign(n_velocity_slots, 0.0f), l[1].assign(n_stress_slots, 0.0f);
  rows_stale = false;
}

void ElasticSolver::Impl::after_velocity(int level, int k) {
  float* sl = slots[level - 1][0].data();
  for (std::size_t q = velocity_items.start[k]; q < velocity_items.start[k + 1]; ++q) {
    const RowItem& it = velocity_items.items[q];
    if (it.kind == 0) {
      const std::size_t at = sponge.at[it.a];
      vx[at] *= sponge.factor[it.a], vz[at] *= sponge.factor[it.a];
    } else if (it.kind == 1) {
      const Force& f = forces[it.a];
      const double w = force_w[level - 1][it.a];
      if (w == 0.0) continue;
      std::vector<float>& v = f.along_x ? vx : vz;
      const std::vector<float>& b = f.along_x ? bx : bz;
      v[f.at.cell[it.b]] += static_cast<float>(w * f.at.weight[it.b] * b[f.at.cell[it.b]] / grid.dz);
    } else {
      sl[it.b] = (it.kind == 2 ? vx : vz)[it.a];
    }
  }
}

void ElasticSolver::Impl::after_stress(int level, int k) {
  float* sl = slots[level - 1][1].data();
  for (std::size_t q = stress_items.start[k]; q < stress_items.start[k + 1]; ++q) {
    const RowItem& it = stress_items.items[q];
    if (it.kind <= 1) {
      const Moment& m = moments[it.a];
      const double dm = moment_dm[level - 1][it.a];
      if (dm == 0.0) continue;
      if (it.kind == 0) {
        sxx[m.centre.cell[it.b]] -= static_cast<float>(dm * m.mxx * m.centre.weight[it.b]);
        szz[m.centre.cell[it.b]] -= static_cast<float>(dm * m.mzz * m.centre.weight[it.b]);
      } else {
        sxz[m.shear.cell[it.b]] -= static_cast<float>(dm * m.mxz * m.shear.weight[it.b]);
      }
    } else if (it.kind == 2) {
      const std::size_t at = sponge.at[it.a];
      sxx[at] *= sponge.factor[it.a], szz[at] *= sponge.factor[it.a], sxz[at] *= sponge.factor[it.a];
    } else {
      // step() samples after the images, which set the surface row's szz to 0.
      sl[it.b] = it.kind == 3 ? sxx[it.a] : (options.free_surface && k == 0 ? 0.0f : szz[it.a]);
    }
  }
}

ElasticSolver::ElasticSolver(const ElasticModel& given, const ElasticOptions& options) : impl_(std::make_unique<Impl>()) {
  const double dt_stable = elastic_max_stable_dt(given, options);
  std::vector<double> eta_p, eta_s;
  const ElasticModel model = unrelaxed(given, options, &eta_p, &eta_s);
  const Grid2D& g = model.grid;
  if (options.dt > dt_stable) {
    const std::size_t c = fastest_cell(model);
    throw NumericalError(fmt::format(
        "ElasticSolver: dt = {:.6g} s violates the CFL limit of the order-{} {} staggered scheme: the largest stable dt is {:.6g} s, "
        "set by the fastest P velocity {:.6g} m/s at x = {:.6g} m, z = {:.6g} m with dx = {:.6g} m; use dt <= {:.6g} s, or dt = 0 for 0.9 of it",
        options.dt, options.order, fd_coefficients_name(options.coefficients), dt_stable, fastest_velocity(model, c), g.x(static_cast<int>(c % g.nx)),
        g.z(static_cast<int>(c / g.nx)), g.dx, dt_stable));
  }
  dt_ = options.dt > 0 ? options.dt : 0.9 * dt_stable;
  n_steps_ = static_cast<int>(std::ceil(options.t_max / dt_ - 1e-9));
  Impl& s = *impl_;
  s.grid = g;
  s.options = options;
  s.dt_stable = dt_stable;
  s.n_pml = options.n_pml;
  s.n_top = options.free_surface ? 0 : options.n_pml;
  const int nx = g.nx + 2 * s.n_pml, nz = g.nz + s.n_top + s.n_pml;
  s.layout = ek::Layout(nx, nz);
  const std::vector<double> c = staggered_coefficients(options.order, options.coefficients);
  s.stencil.n = static_cast<int>(c.size());
  for (int m = 0; m < s.stencil.n; ++m) s.stencil.c[m] = static_cast<float>(c[m]);
  for (int n = 1; n <= s.stencil.n; ++n) {
    const std::vector<double> r = staggered_coefficients(2 * n, FdCoefficients::taylor);
    for (int m = 0; m < n; ++m) s.stencil.reduced[n - 1][m] = static_cast<float>(r[m]);
  }
  const std::size_t size = s.layout.size();
  for (auto* v : {&s.vx, &s.vz, &s.sxx, &s.szz, &s.sxz, &s.bx, &s.bz, &s.c11, &s.c13, &s.c33, &s.mxz}) v->assign(size, 0.0f);

  // Stiffness per model cell, extended into the absorbing layers.
  s.stiffness_model.resize(g.size()), s.rho_model.resize(g.size());
  for (std::size_t m = 0; m < g.size(); ++m) s.stiffness_model[m] = stiffness(model, m), s.rho_model[m] = model.rho[m];
  auto cell = [&](int k, int i) {
    return g.index(std::clamp(k - s.n_top, 0, g.nz - 1), std::clamp(i - s.n_pml, 0, g.nx - 1));
  };
  const double q = dt_ / g.dx;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const std::size_t at = s.layout.at(k, i), m = cell(k, i);
      const double b = 1.0 / s.rho_model[m];
      s.bz[at] = static_cast<float>(q * 0.5 * (b + 1.0 / s.rho_model[cell(k + 1, i)]));
      s.bx[at] = static_cast<float>(q * 0.5 * (b + 1.0 / s.rho_model[cell(k, i + 1)]));
      const Stiffness& c = s.stiffness_model[m];
      s.c11[at] = static_cast<float>(q * c.c11);
      s.c13[at] = static_cast<float>(q * c.c13);
      s.c33[at] = static_cast<float>(q * c.c33);
      // On the free surface szz = 0: dvz/dz = -(c13 / c33) dvx/dx, so dsxx/dt = (c11 - c13^2 / c33) dvx/dx.
      if (options.free_surface && k == 0) s.c11[at] = static_cast<float>(q * (c.c11 - c.c13 * c.c13 / c.c33));
      // Harmonic mean of the four cells' rigidities c55 around the sxz node (0 if any is 0).
      const double m4[4] = {c.c55, s.stiffness_model[cell(k, i + 1)].c55, s.stiffness_model[cell(k + 1, i)].c55,
                            s.stiffness_model[cell(k + 1, i + 1)].c55};
      double inv = 0;
      bool fluid = false;
      for (double v : m4) fluid |= v <= 0, inv += v > 0 ? 1.0 / v : 0.0;
      s.mxz[at] = fluid ? 0.0f : static_cast<float>(q * 4.0 / inv);
    }

  if (!eta_p.empty()) {
    // Sources of the mechanisms from the elastic increments A = dsxx, B = dszz, C = dsxz of a
    // step (viscoelastic.h (3) with div v = (A + B) / (2 dt (P_U - mu_U)), dvz/dz = (P_U div v
    // - A / dt) / (2 mu_U), dvx/dx alike with B):
    //   dt S_xx = alpha (A + B) + beta A,  dt S_zz = alpha (A + B) + beta B,  dt S_xz = gamma C,
    //   alpha = P_U (eta_p - eta_s) / (2 (P_U - mu_U)), beta = eta_s, gamma = eta_s at the sxz node
    // (the mean of its four cells'; 0 where one is a fluid). A fluid (mu_U = 0): dt S = eta_p A.
    s.anelastic = true;
    const Sls sls = sls_of(options);
    for (double ts : sls.tau_sigma) {
      const double h = dt_ / (2 * ts);
      s.e1.push_back(static_cast<float>((1 - h) / (1 + h)));
      s.e2.push_back(static_cast<float>(2 * h / (1 + h)));
    }
    for (auto* v : {&s.sxx0, &s.szz0, &s.sxz0, &s.alpha, &s.beta, &s.gamma}) v->assign(size, 0.0f);
    s.rxx.assign(sls.n(), std::vector<float>(size, 0.0f));
    s.rzz = s.rxx, s.rxz = s.rxx;
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const std::size_t at = s.layout.at(k, i), m = cell(k, i);
        const Stiffness& c = s.stiffness_model[m];
        const double p_u = c.c11, mu_u = c.c55;
        s.alpha[at] = static_cast<float>(p_u * (eta_p[m] - eta_s[m]) / (2 * (p_u - mu_u)));
        s.beta[at] = static_cast<float>(eta_s[m]);
        const std::size_t m4[4] = {m, cell(k, i + 1), cell(k + 1, i), cell(k + 1, i + 1)};
        double g = 0;
        bool fluid = false;
        for (std::size_t q4 : m4) fluid |= s.stiffness_model[q4].c55 <= 0, g += 0.25 * eta_s[q4];
        s.gamma[at] = fluid ? 0.0f : static_cast<float>(g);
      }
  }

  for (std::size_t m = 0; m < g.size() && !s.tilted; ++m) s.tilted = s.stiffness_model[m].c15 != 0 || s.stiffness_model[m].c35 != 0;
  if (s.tilted) {
    // With a free surface the top rows stay untilted: the surface row's sxx (from szz = 0) and
    // the couplings' four-point means, which would reach the image rows, assume c15 = c35 = 0 in
    // the rows the stencils near the surface reach (halo + 1).
    if (options.free_surface)
      for (int k = 0; k <= ek::Layout::halo && k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i)
          if (const Stiffness& c = s.stiffness_model[g.index(k, i)]; c.c15 != 0 || c.c35 != 0)
            throw InputError(fmt::format("ElasticSolver: a tilted cell (c15 = {:.4g}, c35 = {:.4g} Pa) at x = {} m, z = {} m, within {} rows of the free "
                                         "surface: the tilt must start deeper (or use an absorbing top)",
                                         c.c15, c.c35, g.x(i), g.z(k), ek::Layout::halo + 1));
    for (auto* v : {&s.sxx0, &s.szz0, &s.sxz0, &s.i11, &s.i13, &s.i33, &s.t15, &s.t35, &s.i55, &s.n15, &s.n35, &s.rate_x, &s.rate_z, &s.rate_g})
      v->assign(size, 0.0f);
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const std::size_t at = s.layout.at(k, i), m = cell(k, i);
        const Stiffness& c = s.stiffness_model[m];
        // A fluid cell (c11 = c13 = c33, c55 = 0) has no tilt and a singular [[c11, c13], [c13,
        // c33]]: its rates are left 0 (they only enter its neighbours' four-point means), and a
        // sxz node next to it (mu = 0 there, no shear) takes no coupling.
        const double d = c.c11 * c.c33 - c.c13 * c.c13;
        const bool solid = c.c55 > 0 && d > 0;
        s.i11[at] = solid ? static_cast<float>(c.c33 / d) : 0.0f, s.i13[at] = solid ? static_cast<float>(-c.c13 / d) : 0.0f;
        s.i33[at] = solid ? static_cast<float>(c.c11 / d) : 0.0f;
        s.t15[at] = static_cast<float>(c.c15), s.t35[at] = static_cast<float>(c.c35);
        const std::size_t m4[4] = {m, cell(k, i + 1), cell(k + 1, i), cell(k + 1, i + 1)};
        double a15 = 0, a35 = 0;
        for (std::size_t q4 : m4) a15 += 0.25 * s.stiffness_model[q4].c15, a35 += 0.25 * s.stiffness_model[q4].c35;
        const double mu = s.mxz[at] / q;  // the sxz node's (harmonic-mean) c55
        s.n15[at] = mu > 0 ? static_cast<float>(a15) : 0.0f, s.n35[at] = mu > 0 ? static_cast<float>(a35) : 0.0f;
        s.i55[at] = mu > 0 ? static_cast<float>(1.0 / mu) : 0.0f;
      }
  }

  ek::Cpml& cp = s.cpml;
  cp.n_left = cp.n_right = cp.n_bottom = s.n_pml;
  cp.n_top = s.n_top;
  if (s.n_pml > 0) {
    const double vmax = fastest_velocity(model, fastest_cell(model));
    const bool constant = options.cpml_alpha == ElasticOptions::CpmlAlpha::constant ||
                          (options.cpml_alpha == ElasticOptions::CpmlAlpha::automatic &&
                           cpml_shear_ratio(given, options) > cpml_constant_alpha_above(options));
    const double floor = constant ? 1.0 : 0.0;
    CpmlStrips x = cpml_strips(cp.n_left, cp.n_right, nx, s.n_pml, g.nx, s.n_pml, g.dx, vmax, options.pml_reflection, options.f_dominant, dt_, floor);
    CpmlStrips z = cpml_strips(cp.n_top, cp.n_bottom, nz, s.n_top, g.nz, s.n_pml, g.dx, vmax, options.pml_reflection, options.f_dominant, dt_, floor);
    cp.ax_int = std::move(x.a_int), cp.bx_int = std::move(x.b_int), cp.ax_half = std::move(x.a_half), cp.bx_half = std::move(x.b_half);
    cp.az_int = std::move(z.a_int), cp.bz_int = std::move(z.b_int), cp.az_half = std::move(z.a_half), cp.bz_half = std::move(z.b_half);
    const std::size_t nsx = cp.n_left + cp.n_right, nsz = cp.n_top + cp.n_bottom;
    for (auto* v : {&cp.x_dsxx, &cp.x_dsxz, &cp.x_dvx, &cp.x_dvz}) v->assign(static_cast<std::size_t>(nz) * nsx, 0.0f);
    for (auto* v : {&cp.z_dsxz, &cp.z_dszz, &cp.z_dvz, &cp.z_dvx}) v->assign(nsz * nx, 0.0f);
    // The sponge (ElasticOptions::cpml_sponge) on the layer cells whose (clamped) model cell is
    // of slow shear, in ascending index order.
    const double gamma = options.cpml_sponge < 0 ? (constant ? 3.14159265358979323846 * options.f_dominant : 0.0) : options.cpml_sponge;
    if (gamma > 0) {
      double vp_max = 0;
      for (float v : given.vp) vp_max = std::max<double>(vp_max, v);
      const double above = cpml_constant_alpha_above(options);
      auto depth = [&](int i, int n_before, int n_model) {  // normalised depth into the layer, as cpml_strips
        return std::min(1.0, std::max({0.0, (n_before - 0.5 - i) / s.n_pml, (i - (n_before + n_model - 0.5)) / s.n_pml}));
      };
      for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nx; ++i) {
          const double sx = depth(i, s.n_pml, g.nx), sz = depth(k, s.n_top, g.nz);
          const float vs = given.vs[cell(k, i)];
          if ((sx <= 0 && sz <= 0) || !(vs > 0) || vp_max / vs <= above) continue;
          s.sponge.at.push_back(s.layout.at(k, i));
          s.sponge.factor.push_back(static_cast<float>(std::exp(-gamma * (std::pow(sx, 4) + std::pow(sz, 4)) * dt_)));
        }
    }
  }
  recording_.dt = dt_;
  recording_.n_samples = n_steps_ + 1;
}

ElasticSolver::~ElasticSolver() = default;

void ElasticSolver::add_force(double x, double z, ForceDirection direction, Wavelet force) {
  Impl& s = *impl_;
  const bool along_x = direction == ForceDirection::x;
  s.forces.push_back({s.point(x, z, along_x ? 0.5 : 0.0, along_x ? 0.0 : 0.5, "force source"), along_x, std::move(force)});
  s.rows_stale = true;
}

void ElasticSolver::add_moment(double x, double z, double mxx, double mzz, double mxz, Wavelet moment) {
  Impl& s = *impl_;
  if (!std::isfinite(mxx) || !std::isfinite(mzz) || !std::isfinite(mxz))
    throw InputError(fmt::format("ElasticSolver: moment tensor ({}, {}, {}) must be finite", mxx, mzz, mxz));
  s.moments.push_back({s.point(x, z, 0, 0, "moment source"), s.point(x, z, 0.5, 0.5, "moment source"), mxx, mzz, mxz, std::move(moment)});
  s.rows_stale = true;
}

int ElasticSolver::add_receivers(const std::vector<double>& x, const std::vector<double>& z) {
  Impl& s = *impl_;
  if (x.size() != z.size()) throw InputError(fmt::format("ElasticSolver: {} receiver x but {} z positions", x.size(), z.size()));
  const int first = static_cast<int>(s.receivers.size());
  for (std::size_t j = 0; j < x.size(); ++j) {
    Impl::Receiver r;
    r.vx = s.point(x[j], z[j], 0.5, 0, "receiver");
    r.vz = s.point(x[j], z[j], 0, 0.5, "receiver");
    if (s.options.free_surface && (z[j] - s.grid.z0) / s.grid.dz < 0.5 - 1e-9) s.surface_vz(x[j], z[j], r.vz, r.vz_vx);
    r.centre = s.point(x[j], z[j], 0, 0, "receiver");
    s.receivers.push_back(r);
    s.rows_stale = true;
    recording_.x.push_back(x[j]);
    recording_.z.push_back(z[j]);
  }
  const std::size_t n = s.receivers.size() * static_cast<std::size_t>(recording_.n_samples);
  for (auto* v : {&recording_.vx, &recording_.vz, &recording_.p}) v->resize(n, 0.0f);
  return first;
}

void ElasticSolver::advance() {
  Impl& s = *impl_;
  const FlushSubnormals flush;  // the sources and samples on this thread as in the kernels' threads (either path)
  if (s.rows_stale) s.build_rows();
  // Single steps with attenuation or tilt (full-grid passes between the updates), and where a
  // source or receiver stencil reaches a halo row (an absorbing layer under 4 cells thick).
  if (n_steps_ - step_ < 2 || s.anelastic || s.tilted || !s.rows_inside) return step();
  const bool fs = s.options.free_surface;
  const double area = s.grid.dx * s.grid.dz;
  for (int l = 0; l < 2; ++l) {  // the sources' values at each step, as step() takes them
    const double t = (step_ + l) * dt_;
    s.force_w[l].resize(s.forces.size()), s.moment_dm[l].resize(s.moments.size());
    for (std::size_t f = 0; f < s.forces.size(); ++f) s.force_w[l][f] = s.forces[f].f(t);
    for (std::size_t m = 0; m < s.moments.size(); ++m) s.moment_dm[l][m] = (s.moments[m].m(t + dt_) - s.moments[m].m(t)) / area;
  }
  ek::StepHooks hooks;
  hooks.after_velocity = [&s](int level, int k) { s.after_velocity(level, k); };
  hooks.after_stress = [&s](int level, int k) { s.after_stress(level, k); };
  ek::update_two_steps(s.layout, s.stencil, s.fields(), s.coefficients(), s.cpml, fs, hooks);
  if (fs) ek::image_stresses(s.layout, s.fields());
  // The recordings of both steps from the slots, summed in sample()'s order.
  const int n = recording_.n_samples;
  for (int level = 1; level <= 2; ++level) {
    const float* vs = s.slots[level - 1][0].data();
    const float* ss = s.slots[level - 1][1].data();
    std::size_t qv = 0, qs = 0;
    auto sum = [](const Impl::PointStencil& st, const float* slot, std::size_t& q) {
      double v = 0;
      for (std::size_t c = 0; c < st.cell.size(); ++c) v += static_cast<double>(st.weight[c]) * slot[q++];
      return v;
    };
    for (std::size_t r = 0; r < s.receivers.size(); ++r) {
      auto& rc = s.receivers[r];
      const double vx = sum(rc.vx, vs, qv);
      const double vz_own = sum(rc.vz, vs, qv);
      const double vz = vz_own + sum(rc.vz_vx, vs, qv);
      if (step_ < n) {
        recording_.vx[r * n + step_] = static_cast<float>(0.5 * (vx + rc.vx_half));
        recording_.vz[r * n + step_] = static_cast<float>(0.5 * (vz + rc.vz_half));
      }
      rc.vx_half = vx, rc.vz_half = vz;
    }
    ++step_;
    for (std::size_t r = 0; r < s.receivers.size(); ++r) {
      const double a = sum(s.receivers[r].centre, ss, qs);
      const double b = sum(s.receivers[r].centre, ss, qs);
      if (step_ < n) recording_.p[r * n + step_] = static_cast<float>(-0.5 * (a + b));
    }
    if (step_ == n_steps_)
      for (std::size_t r = 0; r < s.receivers.size(); ++r) {
        const std::size_t at = r * n + step_;
        recording_.vx[at] = static_cast<float>(2 * s.receivers[r].vx_half - recording_.vx[at - 1]);
        recording_.vz[at] = static_cast<float>(2 * s.receivers[r].vz_half - recording_.vz[at - 1]);
      }
  }
}

void ElasticSolver::step() {
  Impl& s = *impl_;
  const FlushSubnormals flush;  // the sources and samples on this thread as in the kernels' threads (either path)
  const bool fs = s.options.free_surface;
  const double t = step_ * dt_, area = s.grid.dx * s.grid.dz;
  ek::update_velocity(s.layout, s.stencil, s.fields(), s.coefficients(), s.cpml);
  if (!s.sponge.at.empty()) ek::damp(s.layout, s.sponge, s.vx.data(), s.vz.data(), nullptr);
  // Forces at t (centred in the velocity step): v += dt b F / (dx dz); bx, bz hold dt b / dx.
  for (const auto& f : s.forces) {
    const double w = f.f(t);
    if (w == 0.0) continue;
    std::vector<float>& v = f.along_x ? s.vx : s.vz;
    const std::vector<float>& b = f.along_x ? s.bx : s.bz;
    for (std::size_t c = 0; c < f.at.cell.size(); ++c) v[f.at.cell[c]] += static_cast<float>(w * f.at.weight[c] * b[f.at.cell[c]] / s.grid.dz);
  }
  // Velocity samples at t: the mean of the half steps around it.
  const int n = recording_.n_samples;
  for (std::size_t r = 0; r < s.receivers.size(); ++r) {
    auto& rc = s.receivers[r];
    const double vx = Impl::sample(rc.vx, s.vx), vz = Impl::sample(rc.vz, s.vz) + Impl::sample(rc.vz_vx, s.vx);
    if (step_ < n) {
      recording_.vx[r * n + step_] = static_cast<float>(0.5 * (vx + rc.vx_half));
      recording_.vz[r * n + step_] = static_cast<float>(0.5 * (vz + rc.vz_half));
    }
    rc.vx_half = vx, rc.vz_half = vz;
  }
  if (s.anelastic || s.tilted) {  // the stresses before the update, copied row by row on every thread
    const long rows = s.layout.nz + 2 * ek::Layout::halo, stride = s.layout.stride;
#pragma omp parallel for schedule(static) if (ek::use_threads(s.layout))
    for (long r = 0; r < rows; ++r) {
      const std::size_t at = static_cast<std::size_t>(r * stride), bytes = static_cast<std::size_t>(stride) * sizeof(float);
      std::memcpy(s.sxx0.data() + at, s.sxx.data() + at, bytes);
      std::memcpy(s.szz0.data() + at, s.szz.data() + at, bytes);
      std::memcpy(s.sxz0.data() + at, s.sxz.data() + at, bytes);
    }
  }
  ek::update_stress(s.layout, s.stencil, s.fields(), s.coefficients(), s.cpml, fs);
  if (s.anelastic) s.anelastic_step();
  if (s.tilted) s.tilt_step();
  // Moment sources: sigma -= (M(t + dt) - M(t)) / (dx dz), so that sigma carries -M(t) exactly.
  for (const auto& m : s.moments) {
    const double dm = (m.m(t + dt_) - m.m(t)) / area;
    if (dm == 0.0) continue;
    for (std::size_t c = 0; c < m.centre.cell.size(); ++c) {
      s.sxx[m.centre.cell[c]] -= static_cast<float>(dm * m.mxx * m.centre.weight[c]);
      s.szz[m.centre.cell[c]] -= static_cast<float>(dm * m.mzz * m.centre.weight[c]);
    }
    for (std::size_t c = 0; c < m.shear.cell.size(); ++c) s.sxz[m.shear.cell[c]] -= static_cast<float>(dm * m.mxz * m.shear.weight[c]);
  }
  if (!s.sponge.at.empty()) ek::damp(s.layout, s.sponge, s.sxx.data(), s.szz.data(), s.sxz.data());
  if (fs) ek::image_stresses(s.layout, s.fields());
  ++step_;
  if (step_ < n)
    for (std::size_t r = 0; r < s.receivers.size(); ++r)
      recording_.p[r * n + step_] =
          static_cast<float>(-0.5 * (Impl::sample(s.receivers[r].centre, s.sxx) + Impl::sample(s.receivers[r].centre, s.szz)));
  // The last velocity sample, at t_max, extrapolated from the last two half steps.
  if (step_ == n_steps_)
    for (std::size_t r = 0; r < s.receivers.size(); ++r) {
      const std::size_t at = r * n + step_;
      recording_.vx[at] = static_cast<float>(2 * s.receivers[r].vx_half - recording_.vx[at - 1]);
      recording_.vz[at] = static_cast<float>(2 * s.receivers[r].vz_half - recording_.vz[at - 1]);
    }
}

// The mechanisms' memory variables and their stress increments (elastic_fd.h "Attenuation"),
// rows of the computational grid but a free surface's own.
void ElasticSolver::Impl::anelastic_step() {
  const int nx = layout.nx, L = static_cast<int>(e1.size());
#pragma omp parallel for schedule(static) if (ek::use_threads(layout))
  for (int k = 0; k < layout.nz; ++k) {
    // A free surface's row: szz = 0 and sxx from the surface's modulus stay elastic; its sxz
    // (half a cell below the surface) attenuates as any other.
    const bool normal = !(options.free_surface && k == 0);
    const std::size_t r = layout.at(k, 0);
    float* __restrict xx = sxx.data() + r;
    float* __restrict zz = szz.data() + r;
    float* __restrict xz = sxz.data() + r;
    const float* __restrict xx0 = sxx0.data() + r;
    const float* __restrict zz0 = szz0.data() + r;
    const float* __restrict xz0 = sxz0.data() + r;
    const float* __restrict al = alpha.data() + r;
    const float* __restrict be = beta.data() + r;
    const float* __restrict ga = gamma.data() + r;
    float* pxx[8];
    float* pzz[8];
    float* pxz[8];
    for (int l = 0; l < L; ++l) pxx[l] = rxx[l].data() + r, pzz[l] = rzz[l].data() + r, pxz[l] = rxz[l].data() + r;
    for (int i = 0; i < nx; ++i) {
      // This step's elastic increments, and the mechanisms' sources (dt S) from them.
      const float A = xx[i] - xx0[i], B = zz[i] - zz0[i], C = xz[i] - xz0[i];
      const float sab = normal ? al[i] * (A + B) : 0.0f, sA = normal ? sab + be[i] * A : 0.0f, sB = normal ? sab + be[i] * B : 0.0f,
                  sC = ga[i] * C;
      float dxx = 0, dzz = 0, dxz = 0;
      for (int l = 0; l < L; ++l) {
        const float qxx = e1[l] * pxx[l][i] - e2[l] * sA, qzz = e1[l] * pzz[l][i] - e2[l] * sB, qxz = e1[l] * pxz[l][i] - e2[l] * sC;
        dxx += 0.5f * (pxx[l][i] + qxx), dzz += 0.5f * (pzz[l][i] + qzz), dxz += 0.5f * (pxz[l][i] + qxz);
        pxx[l][i] = qxx, pzz[l][i] = qzz, pxz[l][i] = qxz;
      }
      if (normal) xx[i] += dxx, zz[i] += dzz;
      xz[i] += dxz;
    }
  }
}

// The tilt's coupling terms (elastic_fd.h "Tilted media"): the step's strain rates from its
// elastic increments, then the couplings from their four-point means.
void ElasticSolver::Impl::tilt_step() {
  const int nx = layout.nx, nz = layout.nz;
  const long st = layout.stride;
#pragma omp parallel if (ek::use_threads(layout))
  {
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k) {
      const std::size_t r = layout.at(k, 0);
      for (int i = 0; i < nx; ++i) {
        const float A = sxx[r + i] - sxx0[r + i], B = szz[r + i] - szz0[r + i];
        rate_x[r + i] = i11[r + i] * A + i13[r + i] * B;
        rate_z[r + i] = i13[r + i] * A + i33[r + i] * B;
        rate_g[r + i] = i55[r + i] * (sxz[r + i] - sxz0[r + i]);
      }
    }
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k) {
      const std::size_t r = layout.at(k, 0);
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = r + i;
        // gamma at the centre (i, k): the sxz nodes (i -+ 1/2, k -+ 1/2), stored at (k - 1, i - 1), (k - 1, i), (k, i - 1), (k, i).
        const float g = 0.25f * (rate_g[c - st - 1] + rate_g[c - st] + rate_g[c - 1] + rate_g[c]);
        // vx_x, vz_z at the node (i + 1/2, k + 1/2): the centres (k, i), (k, i + 1), (k + 1, i), (k + 1, i + 1).
        const float ex = 0.25f * (rate_x[c] + rate_x[c + 1] + rate_x[c + st] + rate_x[c + st + 1]);
        const float ez = 0.25f * (rate_z[c] + rate_z[c + 1] + rate_z[c + st] + rate_z[c + st + 1]);
        sxx[c] += t15[c] * g;
        szz[c] += t35[c] * g;
        sxz[c] += n15[c] * ex + n35[c] * ez;
      }
    }
  }
}

void ElasticSolver::check_finite() const {
  const Impl& s = *impl_;
  for (const std::vector<float>* f : {&s.vz, &s.vx, &s.sxx, &s.szz, &s.sxz}) {
    float probe = 0.0f;
    const float* p = f->data();
    const std::size_t n = f->size();
#pragma omp parallel for reduction(+ : probe) schedule(static) if (ek::use_threads(s.layout))
    for (std::size_t c = 0; c < n; ++c) probe += 0.0f * p[c];
    if (std::isfinite(probe)) continue;
    const auto bad = std::find_if(f->begin(), f->end(), [](float v) { return !std::isfinite(v); });
    const std::size_t at = static_cast<std::size_t>(bad - f->begin());
    const int k = static_cast<int>(at / s.layout.stride) - ek::Layout::halo - s.n_top;
    const int i = static_cast<int>(at % s.layout.stride) - ek::Layout::halo - s.n_pml;
    const bool inside = k >= 0 && k < s.grid.nz && i >= 0 && i < s.grid.nx;
    throw NumericalError(fmt::format(
        "ElasticSolver: the wavefield is {} at step {} of {} (t = {:.6g} s) in the cell at x = {:.6g} m, z = {:.6g} m ({}): the run "
        "is unstable or fed bad values; use a smaller dt (now {:.6g} s, largest stable {:.6g} s), and check the model (vp, vs, rho) "
        "and the source wavelets for NaN/Inf or extreme values",
        std::isnan(*bad) ? "NaN" : "Inf", step_, n_steps_, time(), s.grid.x(i), s.grid.z(k), inside ? "inside the model" : "in the absorbing layer",
        dt_, s.dt_stable));
  }
}

void ElasticSolver::run(const ProgressCallback& progress) { run_steps(*this, impl_->options.nan_check_interval, progress); }

double ElasticSolver::energy() const {
  const Impl& s = *impl_;
  const double q = s.grid.dx / dt_;  // mxz holds dt mu / dx
  double e = 0;
  for (int k = 0; k < s.grid.nz; ++k)
    for (int i = 0; i < s.grid.nx; ++i) {
      const std::size_t m = s.grid.index(k, i), at = s.layout.at(k + s.n_top, i + s.n_pml);
      const Stiffness& c = s.stiffness_model[m];
      const double rho = s.rho_model[m];
      const double vx = s.vx[at], vz = s.vz[at], sxx = s.sxx[at], szz = s.szz[at], sxz = s.sxz[at];
      e += 0.5 * rho * (vx * vx + vz * vz);
      if (c.c55 > 0) {
        // The normal block's compliance: [exx, ezz] = [[c11, c13], [c13, c33]]^-1 [sxx, szz].
        const double d = c.c11 * c.c33 - c.c13 * c.c13;
        const double exx = (c.c33 * sxx - c.c13 * szz) / d, ezz = (c.c11 * szz - c.c13 * sxx) / d;
        e += 0.5 * (sxx * exx + szz * ezz);
      } else {
        const double p = -0.5 * (sxx + szz);
        e += p * p / (2 * c.c11);
      }
      const double mu_xz = s.mxz[at] * q;
      if (mu_xz > 0) e += sxz * sxz / (2 * mu_xz);
    }
  return e * s.grid.dx * s.grid.dz;
}

Section ElasticSolver::vz_field() const {
  const Impl& s = *impl_;
  Grid2D g = s.grid;
  g.z0 += 0.5 * g.dz;
  Section out(g, "m/s");
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) out(k, i) = s.vz[s.layout.at(k + s.n_top, i + s.n_pml)];
  return out;
}

Section ElasticSolver::pressure() const {
  const Impl& s = *impl_;
  Section out(s.grid, "Pa");
  for (int k = 0; k < s.grid.nz; ++k)
    for (int i = 0; i < s.grid.nx; ++i) {
      const std::size_t at = s.layout.at(k + s.n_top, i + s.n_pml);
      out(k, i) = -0.5f * (s.sxx[at] + s.szz[at]);
    }
  return out;
}

}  // namespace fourd::seismic
