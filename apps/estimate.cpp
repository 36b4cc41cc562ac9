#include "apps/estimate.h"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "apps/geomech_inputs.h"
#include "apps/shots.h"
#include "apps/model_builder.h"
#include "geomech/engine.h"

namespace fourd::apps {

std::string format_bytes(double b) {
  if (b >= 1e12) return fmt::format("{:.3g} TB", b / 1e12);
  if (b >= 1e9) return fmt::format("{:.1f} GB", b / 1e9);
  if (b >= 1e6) return fmt::format("{:.1f} MB", b / 1e6);
  return fmt::format("{:.0f} kB", b / 1e3);
}

double physical_memory_bytes() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

RunEstimate estimate_run(const scene::Scene& s) {
  RunEstimate e;
  const double n_models = static_cast<double>(s.schedule.size() + 1);
  const Grid2D rep = reporting_grid(s);
  const double n_rep = static_cast<double>(rep.size());
  if (s.geomech.engine == "mdem") {
    const geomech::GeomechInputs in = engine_inputs(s);
    e.stages.push_back({"geomech", geomech::mdem_memory_bytes(in),
                        fmt::format("about {:.3g} clusters", geomech::estimate_triangles(in.geometry, in.mesh))});
  } else if (s.geomech.engine == "particles") {
    // disks as geomech/particles_engine.cpp makes them; per disk ~120 B and three contacts of
    // ~150 B in the model, per step its displacement (16 B) and three contact records (72 B)
    const double r = s.geomech.particle_radius > 0 ? s.geomech.particle_radius
                                                  : std::sqrt(s.width * s.depth / (30000.0 * 2.0 * std::sqrt(3.0)));
    const double disks = s.width * s.depth / (2.0 * std::sqrt(3.0) * r * r);
    e.stages.push_back({"geomech", disks * (120 + 3 * 150 + n_models * (16 + 3 * 72)) + 14 * 8 * n_rep * (n_models + 1),
                        fmt::format("about {:.3g} disks of {:g} m", disks, r)});
  } else {
    e.stages.push_back({"geomech", 14 * 8 * n_rep * (n_models + 1), fmt::format("{} x {} reporting grid", rep.nx, rep.nz)});
  }
  const Grid2D sg = seismic_grid(s);
  const double n_seis = static_cast<double>(sg.size());
  bool hudson = false;
  double vmax = 0;
  for (const auto& [n, m] : s.materials) {
    hudson = hudson || m.crack_model == "hudson" || m.crack_model == "linear_slip";
    vmax = std::max(vmax, m.vp);
  }
  e.stages.push_back({"rockphys", 8 * n_seis * ((hudson ? 7 : 3) * n_models + 5),
                      fmt::format("{} x {} seismic grid, {} models", sg.nx, sg.nz, s.schedule.size() + 1)});
  if (s.outputs.seismic && scene::survey_method(s) == "convolution") {
    const double traces = std::floor(s.width / s.survey.trace_spacing);
    const double samples = std::ceil(s.survey.record_length / s.survey.sample_interval);
    e.stages.push_back({"seismic", 4 * traces * samples * n_models * (1 + s.survey.angles.size()) + 8 * traces * samples,
                        fmt::format("convolution: {} sections of {:.0f} x {:.0f} samples", n_models * (1 + s.survey.angles.size()),
                                    traces, samples)});
    if (s.outputs.timeshift)
      e.stages.push_back({"attributes", 2 * 8 * traces * samples * (n_models - 1), "time shifts per trace sample"});
  } else if (s.outputs.seismic) {
    const int n_pml = 20;
    const double cells = static_cast<double>(sg.nx + 2 * n_pml) * (sg.nz + (s.survey.free_surface ? 1 : 2) * n_pml);
    // acoustic_fd.h: dt = 0.9 dx / (v sqrt(2) sum|c|) with the 4th-order stencil sum 7/6, at
    // half the fastest velocity (exploding reflector), at most the sample interval.
    const double dt = std::min(0.9 * sg.dx / (0.5 * std::max(vmax, 1.0) * std::sqrt(2.0) * (7.0 / 6.0)), s.survey.sample_interval);
    e.fd_steps = std::ceil((s.survey.record_length + 1.5 / s.survey.f_peak) / dt);
    const double traces = std::floor(s.width / s.survey.trace_spacing);
    const double samples = std::ceil(s.survey.record_length / s.survey.sample_interval);
    e.fd_cell_updates = cells * e.fd_steps * n_models;
    e.stages.push_back({"seismic", 4 * cells * 8 + 4 * traces * e.fd_steps + 4 * traces * samples * n_models,
                        fmt::format("FD {:.2g} cell updates ({} models x {:.3g} steps of {:.3g} ms on {:.3g} cells)",
                                    e.fd_cell_updates, s.schedule.size() + 1, e.fd_steps, dt * 1e3, cells)});
    if (s.outputs.timeshift)
      e.stages.push_back({"attributes", 2 * 8 * traces * samples * (n_models - 1), "time shifts per trace sample"});
  }
  if (s.outputs.seismic && s.survey.type == "shots") {
    // apps/shots.h: each shot on its window (spread + 2 aperture_margin, full depth) with 20
    // CPML cells a side, the elastic solver's 11 float32 arrays (the acoustic one's 6), one
    // solver per thread at once; the gathers of every model in memory; dt 0.9 of the elastic
    // CFL limit of the 4th-order stencil (sum 7/6; order 8's is 1.35) for the fastest vp, made
    // a divisor of the sample interval.
    const scene::Shots& sh = s.survey.shots;
    const double n_shots = static_cast<double>(sh.shot_x().size()), n_rec = static_cast<double>(sh.offsets().size());
    const double width = std::min(s.width, std::max(sh.offset_max, 0.0) - std::min(sh.offset_min, 0.0) + 2 * sh.aperture_margin);
    const double cells = (width / sg.dx + 40) * (sg.nz + 40);
    const bool el = shots_elastic(s);
    const double sum = !el || sh.order <= 4 ? 7.0 / 6.0 : 1.35;
    const double dt_max = 0.9 * sg.dx / (std::max(vmax, 1.0) * std::sqrt(2.0) * sum);
    const double dt = s.survey.sample_interval / std::max(1.0, std::ceil(s.survey.sample_interval / dt_max));  // divides it
    const double steps = std::ceil(s.survey.record_length / dt);
    const double samples = std::ceil(s.survey.record_length / s.survey.sample_interval) + 1;
    const double comps = el ? 3 : 1;
    const double threads = std::max(1, omp_get_max_threads());
    e.fd_cell_updates += cells * steps * n_shots * n_models;
    e.stages.push_back({"seismic", threads * cells * 4 * (el ? 11 : 6) + 4 * comps * n_shots * n_rec * (samples * n_models + steps),
                        fmt::format("shots: {:.3g} cell updates ({:g} shots x {} models x {:.3g} steps on {:.3g} cells)",
                                    cells * steps * n_shots * n_models, n_shots, s.schedule.size() + 1, steps, cells)});
  }
  if (s.outputs.png) e.stages.push_back({"render", 4 * 1500 * 1000, "image buffers"});
  for (const auto& st : e.stages) e.peak_bytes += st.bytes;
  return e;
}

std::string memory_problem(const RunEstimate& e, double memory_bytes) {
  if (!(memory_bytes > 0) || e.peak_bytes <= 0.8 * memory_bytes) return "";
  const auto big = std::max_element(e.stages.begin(), e.stages.end(),
                                    [](const StageEstimate& a, const StageEstimate& b) { return a.bytes < b.bytes; });
  const char* keys = big->stage == "geomech"    ? "mesh.size_reservoir, mesh.size_background (mdem) or grid.dx, grid.dz"
                     : big->stage == "rockphys" ? "seismic_grid.dx (memory scales as 1 / dx^2) or seismic_grid.depth"
                     : big->stage == "seismic"  ? "seismic_grid.dx, survey.record_length or survey.trace_spacing"
                                                : "survey.record_length, survey.trace_spacing";
  return fmt::format("the run needs about {} of memory, more than 80 % of this machine's {}; the largest part is the {} "
                     "stage ({}, {}): change {}",
                     format_bytes(e.peak_bytes), format_bytes(memory_bytes), big->stage, format_bytes(big->bytes),
                     big->detail, keys);
}

}  // namespace fourd::apps
