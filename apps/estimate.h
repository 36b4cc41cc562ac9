#pragma once
// Memory and work of a run, estimated from the scene before anything is computed (issue 7,
// point 2). `fourd run` prints it; a run whose peak exceeds 80 % of the machine's memory is
// refused with the estimate and the keys that size it (also by `fourd scene check`).
#include <string>
#include <vector>

#include "apps/scene.h"

namespace fourd::apps {

struct StageEstimate {
  std::string stage;
  double bytes = 0;    // what the stage allocates and keeps (a run keeps every stage's data)
  std::string detail;  // what sizes it, e.g. "FD 1.9e10 cell updates, 4 x 6000 steps"
};

struct RunEstimate {
  std::vector<StageEstimate> stages;
  double peak_bytes = 0;        // sum of the stages' (they are kept to the render stage)
  double fd_cell_updates = 0;   // all FD steps of all models, cells including absorbing layers
  double fd_steps = 0;          // per model (a double: absurd inputs must not overflow it)
};

// Counts, for the scene's sizes (doubles 8 B, FD floats 4 B):
//   geomech: Geertsma 14 doubles per reporting node and step (+ one unit response); mdem
//            geomech::mdem_memory_bytes (measured per-triangle footprints); particles ~120 B
//            per disk and 3 contacts of ~150 B, per step 16 B and 3 contact records of 72 B
//            per disk, and the reporting fields as Geertsma's;
//   rockphys: per seismic cell and step 7 fields (vp, vs, rho, c11 c13 c33 c55 where Hudson
//            cracks are used, else 3), plus the base model and material map (5 doubles);
//   seismic: the FD arrays (p, vx, vz, three coefficients) and the model (2) on the grid with
//            its CPML (n_pml = 20), the receivers' full-rate record (traces x FD steps) and the
//            output sections; FD steps = (record length + wavelet delay) / dt, dt from the CFL
//            bound at half the fastest velocity;
//   attributes: time shift and timeshift_true per trace sample and step (2 doubles);
//   render: the largest image's buffers (about 4 x 1500 x 1000 B).
RunEstimate estimate_run(const scene::Scene& s);

// Physical memory of this machine, bytes (sysconf).
double physical_memory_bytes();

// "" when the run fits in 80 % of `memory_bytes`, else the message naming the estimate, the
// largest stage and the keys to change.
std::string memory_problem(const RunEstimate& e, double memory_bytes);

std::string format_bytes(double bytes);  // "12.3 MB", "4.1 GB"

}  // namespace fourd::apps
