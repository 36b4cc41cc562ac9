#include "apps/shots.h"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <map>

#include "apps/model_builder.h"
#include "core/error.h"
#include "seismic/shot.h"

namespace fourd::apps {

namespace {

// The window of columns [i0, i1] of the models a shot runs on, and the model there (float32).
seismic::ElasticModel window(const rockphys::ElasticModel& m, int i0, int i1) {
  const Grid2D& g = m.vp.grid;
  seismic::ElasticModel w;
  w.grid = g;
  w.grid.nx = i1 - i0 + 1;
  w.grid.x0 = g.x(i0);
  auto cut = [&](const Field& f, std::vector<float>& out) {
    if (f.data.empty()) return;
    out.resize(w.grid.size());
    for (int k = 0; k < g.nz; ++k)
      for (int i = i0; i <= i1; ++i) out[w.grid.index(k, i - i0)] = static_cast<float>(f(k, i));
  };
  cut(m.vp, w.vp), cut(m.vs, w.vs), cut(m.rho, w.rho);
  cut(m.c11, w.c11), cut(m.c13, w.c13), cut(m.c33, w.c33), cut(m.c55, w.c55);
  cut(m.c15, w.c15), cut(m.c35, w.c35);
  return w;
}

seismic::ElasticModel whole(const rockphys::ElasticModel& m) { return window(m, 0, m.vp.grid.nx - 1); }

// The materials' quality factors on the models' grid (the base geometry: Q does not change
// between surveys, and the interfaces' sub-cell moves are left out), or none when no material
// has a finite Q.
struct QFields {
  std::vector<float> qp, qs;
};
QFields q_fields(const scene::Scene& s, const Grid2D& g) {
  bool any = false;
  for (const auto& [n, m] : s.materials) any = any || std::isfinite(m.qp) || std::isfinite(m.qs);
  QFields q;
  if (!any) return q;
  const MaterialMap mm = map_materials(s, g);
  q.qp.resize(g.size()), q.qs.resize(g.size());
  for (std::size_t c = 0; c < g.size(); ++c) {
    const scene::Material* m = mm.material[c];
    q.qp[c] = static_cast<float>(m ? m->qp : std::numeric_limits<double>::infinity());
    q.qs[c] = static_cast<float>(m ? m->qs : std::numeric_limits<double>::infinity());
  }
  return q;
}

void cut_q(const QFields& q, const Grid2D& g, int i0, int i1, seismic::ElasticModel& w) {
  if (q.qp.empty()) return;
  w.qp.resize(w.grid.size()), w.qs.resize(w.grid.size());
  for (int k = 0; k < g.nz; ++k)
    for (int i = i0; i <= i1; ++i) w.qp[w.grid.index(k, i - i0)] = q.qp[g.index(k, i)], w.qs[w.grid.index(k, i - i0)] = q.qs[g.index(k, i)];
}

}  // namespace

bool shots_elastic(const scene::Scene& s) {
  if (s.survey.shots.solver != "auto") return s.survey.shots.solver == "elastic";
  for (const auto& [name, m] : s.materials)
    if (m.vs > 0) return true;
  return false;
}

std::vector<std::string> shot_components(const scene::Scene& s) {
  return shots_elastic(s) ? std::vector<std::string>{"vx", "vz", "p"} : std::vector<std::string>{"p"};
}

ShotGathers model_shot_gathers(const scene::Scene& s, const std::vector<rockphys::ElasticModel>& models,
                               const std::function<void(long, long)>& progress) {
  const scene::Shots& sh = s.survey.shots;
  if (models.empty()) throw InputError(fmt::format("{}: survey.type = \"shots\": no velocity models", s.path));
  ShotGathers out;
  const Grid2D& mg = models[0].vp.grid;
  const double top = mg.z0 - 0.5 * mg.dz;  // the models' top: the sea surface, or z = 0
  out.top = top;

  // The solver, and why.
  double vs_max = 0;
  bool anisotropic = false, tilted = false;
  for (const auto& m : models) {
    for (double v : m.vs.data) vs_max = std::max(vs_max, v);
    anisotropic = anisotropic || !m.c33.data.empty();
    tilted = tilted || std::any_of(m.c15.data.begin(), m.c15.data.end(), [](double v) { return v != 0; });
  }
  if (sh.solver == "elastic") {
    out.elastic = true, out.why = "survey.solver = \"elastic\"";
  } else if (sh.solver == "acoustic") {
    out.elastic = false, out.why = "survey.solver = \"acoustic\"";
  } else {
    out.elastic = shots_elastic(s);
    out.why = out.elastic ? fmt::format("survey.solver = \"auto\": the models carry shear (vs up to {:.4g} m/s), so converted waves and "
                                        "the AVO of the shear contrast need the elastic solver", vs_max)
                          : "survey.solver = \"auto\": the models carry no shear (vs = 0 everywhere)";
  }
  if (out.elastic && anisotropic)
    out.why += tilted ? "; TTI from the anisotropic units' c11, c13, c33, c55 and the tilted crack sets' c15, c35"
                      : "; VTI from the anisotropic units' c11, c13, c33, c55";
  const QFields q = out.elastic ? q_fields(s, mg) : QFields{};
  if (!q.qp.empty())
    out.why += fmt::format("; attenuation from the materials' qp, qs (3 standard linear solids over {:.3g}-{:.3g} Hz, velocities at {:.3g} Hz)",
                           s.survey.f_peak / 5, 3 * s.survey.f_peak, s.survey.f_peak);
  if (!out.elastic) {
    for (const auto& [n, m] : s.materials)
      if (std::isfinite(m.qp) || std::isfinite(m.qs)) {
        out.notes.push_back("the acoustic solver does not attenuate: the materials' qp, qs are left out");
        break;
      }
  }
  if (!out.elastic && anisotropic) out.notes.push_back("the acoustic solver leaves the anisotropic units' c_ij out (vertical vp only)");
  out.solver = fmt::format("{} order {}", out.elastic ? "elastic" : "acoustic", out.elastic ? sh.order : 4);
  out.components = shot_components(s);

  seismic::ShotOptions so;
  so.acoustic = !out.elastic;
  so.solver.order = out.elastic ? sh.order : 4;
  so.solver.free_surface = s.survey.free_surface;
  so.solver.t_max = s.survey.record_length;
  so.solver.f_dominant = s.survey.f_peak;
  so.remove_time_dispersion = true;

  // One FD step for every shot and model: the largest stable for all that divides the sample
  // interval (sample n of the output is FD sample n * decimation).
  double dt_max = std::numeric_limits<double>::infinity();
  for (const auto& m : models) {
    seismic::ElasticModel w = whole(m);
    cut_q(q, mg, 0, mg.nx - 1, w);
    dt_max = std::min(dt_max, seismic::default_shot_dt(w, so));
  }
  const int decimation = std::max(1, static_cast<int>(std::ceil(s.survey.sample_interval / dt_max - 1e-9)));
  out.dt = s.survey.sample_interval;
  out.fd_dt = out.dt / decimation;
  so.solver.dt = out.fd_dt;
  // The FD runs ceil(t_max / dt) steps: samples 0 .. n_steps, every decimation-th kept.
  const long fd_steps = static_cast<long>(std::ceil(so.solver.t_max / so.solver.dt - 1e-9));
  out.n_samples = static_cast<int>(fd_steps / decimation) + 1;

  // Geometry.
  const std::vector<double> xs = sh.shot_x(), h = sh.offsets();
  out.n_shots = static_cast<int>(xs.size());
  out.n_receivers = static_cast<int>(h.size());
  for (int j = 0; j < out.n_shots; ++j)
    for (int r = 0; r < out.n_receivers; ++r) {
      out.source_x.push_back(xs[j]), out.source_z.push_back(top + sh.depth);
      out.receiver_x.push_back(xs[j] + h[r]), out.receiver_z.push_back(top + sh.receiver_depth);
      out.offset.push_back(h[r]), out.shot.push_back(j);
    }

  // Notes on sampling and the CPML, from the base model's window of the first shot.
  const double f_max = 2.5 * s.survey.f_peak;
  auto window_of = [&](int j) {
    const double lo = std::min(xs[j], xs[j] + h.front()) - sh.aperture_margin, hi = std::max(xs[j], xs[j] + h.back()) + sh.aperture_margin;
    const int i0 = std::clamp(static_cast<int>(std::floor((lo - mg.x0) / mg.dx)), 0, mg.nx - 1);
    const int i0c = std::min(i0, mg.nx - 2);
    const int i1 = std::clamp(static_cast<int>(std::ceil((hi - mg.x0) / mg.dx)), i0c + 1, mg.nx - 1);
    return std::pair<int, int>{i0c, i1};
  };
  {
    const seismic::ElasticModel w = whole(models[0]);
    const seismic::Sampling sm = seismic::wave_sampling(w, so, f_max);
    if (sm.points_per_wavelength < sm.needed)
      out.notes.push_back(fmt::format("{:.3g} points per wavelength at {:.4g} m/s and {:.3g} Hz (2.5 f_peak), the {} scheme needs {:.3g} for "
                                      "0.1 %: expect grid dispersion (seismic_grid.dx {:.3g} m, or survey.order 8)",
                                      sm.points_per_wavelength, sm.v_min, f_max, out.solver, sm.needed, sm.v_min / f_max / sm.needed));
    const auto [i0, i1] = window_of(0);
    const double ratio = seismic::cpml_shear_ratio(window(models[0], i0, i1), so);
    if (ratio > 33)
      out.notes.push_back(fmt::format("vp_max / vs = {:.3g} > 33 at the absorbing layers of a shot's window, beyond the ratio measured stable "
                                      "with the CPML's constant frequency shift and sponge (docs/seismic.md): it may grow an unstable mode of "
                                      "the slow layer; watch the gathers' late times", ratio));
  }

  // Every (model, shot) is a task; with at least as many tasks as threads each runs on one
  // thread (the solvers' own loops then run serially), otherwise one at a time on all threads.
  const int n_tasks = static_cast<int>(models.size()) * out.n_shots;
  const int n_threads = omp_get_max_threads();
  const bool by_shot = n_tasks >= n_threads && n_threads > 1;
  out.data.assign(models.size(), std::vector<std::vector<float>>(out.components.size(),
                                                                  std::vector<float>(static_cast<std::size_t>(out.n_traces()) * out.n_samples)));
  std::atomic<long> done{0};
  const long total = static_cast<long>(n_tasks) * fd_steps;
  std::exception_ptr failure;
  std::atomic<bool> failed{false};  // once a task fails the others are skipped
  auto task = [&](int t) {
    const std::size_t k = static_cast<std::size_t>(t / out.n_shots);
    const int j = t % out.n_shots;
    const auto [i0, i1] = window_of(j);
    seismic::ElasticModel w = window(models[k], i0, i1);
    cut_q(q, mg, i0, i1, w);
    seismic::ShotSource src;
    src.type = out.elastic ? sh.source : "acoustic";
    src.x = xs[j], src.z = top + sh.depth, src.f0 = s.survey.f_peak, src.t0 = 1.5 / s.survey.f_peak;
    std::vector<double> rx(h.size()), rz(h.size(), top + sh.receiver_depth);
    for (std::size_t r = 0; r < h.size(); ++r) rx[r] = xs[j] + h[r];
    seismic::ShotRecord rec;
    try {
      long last = 0;  // the hook sees every advance, one step or two
      rec = seismic::model_shot(w, so, {src}, rx, rz, [&](long n, long, double, const seismic::ShotFields&) {
        const long d = (done += n - last);
        last = n;
        if (progress && (n % 64 == 0) && (!by_shot || omp_get_thread_num() == 0)) progress(d, total);
      });
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: survey: the shot at x = {:g} m, step {}: {}", s.path, xs[j], k, e.what()));
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("{}: survey: the shot at x = {:g} m, step {}: {}", s.path, xs[j], k, e.what()));
    }
    for (std::size_t c = 0; c < out.components.size(); ++c) {
      const std::vector<float>& tr = rec.traces[c].second;
      std::vector<float>& dst = out.data[k][c];
      for (int r = 0; r < out.n_receivers; ++r) {
        const std::size_t row = static_cast<std::size_t>(j) * out.n_receivers + r;
        for (int n = 0; n < out.n_samples; ++n)
          dst[row * out.n_samples + n] = tr[static_cast<std::size_t>(r) * rec.n_samples + static_cast<std::size_t>(n) * decimation];
      }
    }
  };
  if (by_shot) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int t = 0; t < n_tasks; ++t) {
      omp_set_num_threads(1);  // this thread's nested regions (the solver's loops): serial
      if (failed) continue;
      try {
        task(t);
      } catch (...) {
        failed = true;
#pragma omp critical(fourd_shot_failure)
        if (!failure) failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
  } else {
    for (int t = 0; t < n_tasks; ++t) task(t);
  }
  if (progress) progress(total, total);
  return out;
}

std::vector<seismic::TraceHeader> shot_trace_headers(const ShotGathers& g) {
  const std::size_t n = g.source_x.size();
  double mid_min = std::numeric_limits<double>::infinity(), bin = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < n; ++t) mid_min = std::min(mid_min, 0.5 * (g.source_x[t] + g.receiver_x[t]));
  // The CDP bin: half the receiver spacing (the midpoints' natural spacing).
  if (g.n_receivers > 1) bin = 0.5 * std::abs(g.receiver_x[1] - g.receiver_x[0]);
  else if (g.n_shots > 1) bin = 0.5 * std::abs(g.source_x[1] - g.source_x[0]);  // one receiver per shot: half the shot spacing
  if (!(bin > 0) || !std::isfinite(bin)) bin = 1;
  std::vector<seismic::TraceHeader> out(n);
  std::map<int, int> fold;
  for (std::size_t t = 0; t < n; ++t) {
    seismic::TraceHeader& h = out[t];
    h.source_x = g.source_x[t], h.group_x = g.receiver_x[t], h.cdp_x = 0.5 * (h.source_x + h.group_x);
    h.offset = g.offset[t];
    h.source_depth = g.source_z[t] - g.top, h.group_depth = g.receiver_z[t] - g.top;
    h.field_record = g.shot[t] + 1;
    h.channel = static_cast<int>(t % static_cast<std::size_t>(std::max(g.n_receivers, 1))) + 1;
    h.cdp = static_cast<int>(std::lround((h.cdp_x - mid_min) / bin)) + 1;
    h.trace_in_cdp = ++fold[h.cdp];
  }
  return out;
}

Section shot_section(const ShotGathers& g, std::size_t k, std::size_t component) {
  Grid2D tg;
  tg.vertical = VerticalAxis::time;
  tg.nx = g.n_traces(), tg.nz = g.n_samples, tg.dz = g.dt, tg.z0 = 0, tg.x0 = 1, tg.dx = 1;
  Section s(tg, g.components[component] == "p" ? "Pa" : "m/s");
  const std::vector<float>& d = g.data[k][component];
  for (int t = 0; t < tg.nx; ++t)
    for (int n = 0; n < tg.nz; ++n) s(n, t) = d[static_cast<std::size_t>(t) * g.n_samples + n];
  return s;
}

}  // namespace fourd::apps
