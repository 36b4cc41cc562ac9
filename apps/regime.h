#pragma once
// `fourd regime SCENE`: the analytic failure regimes of thesis §5.2-5.3 (geomech/regime.h)
// for a scene's reservoir: its aspect ratio, the initial effective stresses at its centre
// (the geostatic state the engines start from), its static nu and biot, its strength (the
// low end of a drawn range: the weakest cluster), and each schedule step's dP; printed, and
// drawn as Fig 5.1/5.2-, 5.5- and 5.8-style diagrams with the scene's point on them (also in
// the report of `fourd run`).
#include <string>
#include <vector>

#include "apps/report.h"
#include "apps/scene.h"
#include "geomech/regime.h"

namespace fourd::apps {

struct RegimeStep {
  std::string name;
  double dp = 0;  // Pa, the reservoir's (first compartment's) change since step 0
  geomech::RegimeState spheroid, cylinder;
  // Critical aspect ratios in [1e-3, 10] of f_h, f_v (injection) and f_shear (with a strength).
  std::vector<double> e_h[2], e_v[2], e_shear[2];  // [0] spheroid, [1] elliptic cylinder
};

struct RegimeReport {
  std::string material;
  double x = 0, z = 0;                 // the reservoir's centre, m
  double thickness = 0, length = 0, e = 0;
  bool has_strength = false;
  geomech::RegimeInputs inputs;        // dp of the last step
  std::vector<RegimeStep> steps;
};

// Throws InputError for a scene without a reservoir or with an initial state the functions
// cannot take (non-finite stresses).
RegimeReport regime_report(const scene::Scene& s);
std::vector<std::string> regime_lines(const RegimeReport& r);
// The diagrams in dir (for the last step): regime_tensile.png and regime_envelope_h.png for an
// injection, regime_shear.png with a strength. Returns them as report figures.
std::vector<Figure> render_regime(const RegimeReport& r, const std::string& dir);

}  // namespace fourd::apps
