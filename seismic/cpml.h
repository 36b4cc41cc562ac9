#pragma once
// CPML coefficient profiles shared by the acoustic and elastic FD solvers (Roden & Gedney 2000;
// Komatitsch & Martin 2007, Geophysics 72(5) SM155; kappa = 1; formulas in acoustic_fd.h):
//   d(s) = d0 s^2, d0 = -3 v_max ln(R) / (2 L), alpha(s) = pi f_dominant (1 - s + floor s),
//   b = exp(-(d + alpha) dt), a = d (b - 1) / (d + alpha),
// s in [0, 1] the normalised depth into a layer of L = n_pml dx. floor = 0 is the usual
// profile (alpha falling to 0 at the outer edge, Komatitsch & Martin 2007); floor = 1 keeps
// alpha constant, which suppresses the growing modes that a slow shear layer reaching the layer
// under fast rock excites where alpha vanishes (docs/seismic.md "Known limitation"), at the
// cost of a weaker absorption of the lowest frequencies (elastic.cpml: 0.029 % -> 0.16 %).
#include <vector>

namespace fourd::seismic {

// a, b at the integer nodes and the half nodes (+1/2) of one axis' two strips.
struct CpmlStrips {
  std::vector<float> a_int, b_int, a_half, b_half;
};

// The strips of an axis of n computational cells: n_first at its start and n_last at its end,
// the model's n_model cells after n_before layer cells (the model spans cell positions
// [n_before - 1/2, n_before + n_model - 1/2]); layers n_pml cells thick of cell size dx.
CpmlStrips cpml_strips(int n_first, int n_last, int n, int n_before, int n_model, int n_pml, double dx, double v_max,
                       double reflection, double f_dominant, double dt, double alpha_floor = 0);

}  // namespace fourd::seismic
