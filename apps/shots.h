#pragma once
// The shots survey of a scene ([survey] type = "shots"): prestack shot gathers of every model
// (base and monitors) by the elastic or the acoustic FD solver (seismic/shot.h), shots in
// parallel, for seismic.h5 /step_<k>/shots and SEG-Y (apps/pipeline.cpp writes them).
//
// Geometry: shots at survey.shot_first + n shot_spacing up to shot_last, each with receivers at
// the signed offsets offset_min + m receiver_spacing up to offset_max (receiver x - shot x), at
// shot_depth and receiver_depth below the models' top (the sea surface with a water column,
// else z = 0). Each shot runs on the models' window from its leftmost to its rightmost source
// or receiver widened by aperture_margin on each side (clipped to the section), its full depth,
// with CPML outside it (and on top unless survey.free_surface: then the elastic solver's free
// surface is the models' first row of cell centres, half a cell below their top; the acoustic
// solver's p = 0 lies on the top itself, half a cell above its first row).
// Time: one FD step for every shot and model, the largest that is stable for all models and
// divides survey.sample_interval; the leapfrog's time dispersion removed from the traces
// (seismic/time_dispersion.h), which are then taken every sample_interval without a filter: the
// scene check keeps sample_interval below 0.15 / f_peak, so above their Nyquist frequency the
// Ricker's spectrum is below 5e-4 of its peak.
// The gathers are in the models' frame: no datum static is applied to them (the zero-offset
// section's datum static, survey.datum, is for vertical rays).
#include <functional>
#include <string>
#include <vector>

#include "apps/scene.h"
#include "rockphys/velocity_builder.h"
#include "seismic/segy.h"

namespace fourd::apps {

struct ShotGathers {
  bool elastic = true;
  std::string solver;         // "elastic order 4" | "acoustic order 4"
  std::string why;            // the reason for the solver, for the run's printout
  std::vector<std::string> notes;  // warnings (sampling, CPML) for the run's printout
  std::vector<std::string> components;  // elastic: vx, vz, p; acoustic: p
  double top = 0;             // m, z of the models' top (the depths' datum)
  double dt = 0;              // s, the output sample interval
  double fd_dt = 0;           // s, the solver's step
  int n_samples = 0;
  int n_shots = 0, n_receivers = 0;  // receivers per shot
  // Per trace, shot-major (trace = shot * n_receivers + receiver), m.
  std::vector<double> source_x, source_z, receiver_x, receiver_z, offset;
  std::vector<int> shot;
  // data[k][c]: step k, component c, n_traces x n_samples.
  std::vector<std::vector<std::vector<float>>> data;
  int n_traces() const { return n_shots * n_receivers; }
};

// Whether the survey runs the elastic solver: survey.solver, or with "auto" whether any
// material carries shear (vs > 0); and the components it records (vx, vz, p or p).
bool shots_elastic(const scene::Scene& s);
std::vector<std::string> shot_components(const scene::Scene& s);

// Models the survey of s on models (one per step). progress(done, total) in solver steps.
ShotGathers model_shot_gathers(const scene::Scene& s, const std::vector<rockphys::ElasticModel>& models,
                               const std::function<void(long, long)>& progress = {});

// The SEG-Y trace headers of the gathers: field record = shot, channel = receiver, CDP the
// midpoint's bin of half the receiver spacing (half the shot spacing with one receiver per
// shot) from the smallest midpoint.
std::vector<seismic::TraceHeader> shot_trace_headers(const ShotGathers& g);

// One component of step k as a time section (samples down, traces across in shot order).
Section shot_section(const ShotGathers& g, std::size_t k, std::size_t component);

}  // namespace fourd::apps
