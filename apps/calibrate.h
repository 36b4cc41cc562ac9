#pragma once
// `fourd calibrate`: the particle engine's micro-parameters from a rock's properties (thesis
// ch. 3, §3.5; issue 12 item 4).
//
// Elastic: the engine's hexagonal packing takes kn, ks from the material's drained plane-strain
// E, nu by (3.15)-(3.17) (exact for the dense packing, thesis §3.3); calibrate prints them and
// checks them against the first confined biaxial test's initial slope, the packing's plane-stress
// E (3.22) (what the material's plane-strain E, nu give for 2D uniaxial stress: E / (1 - nu^2)).
// Beside them the dynamic kn, ks that the material's Vp, Vs and rho would give by (3.20)-(3.21)
// (possible only for Vp / Vs <= sqrt3), for comparison: the engine uses the static ones.
//
// Strength: the bonds' tensile strength sigma_c and shear strength tau_c to a target tensile
// strength T (the material's tensile_strength) and UCS (its Mohr-Coulomb envelope's,
// 2 S cos phi / (1 - sin phi) from cohesion S and friction_angle phi), by Brazilian (3.48) and
// unconfined biaxial tests (a periodic cell) on samples of the engine's bonded rock
// (geomech/particles_lab.h).
// The unconfined tests scale exactly with the strengths (linear springs, Coulomb friction and
// a strain step proportional to sigma_c: every force scales alike), so T = sigma_c f(r) and
// UCS = sigma_c g(r) with r = tau_c / sigma_c: the search is over r for UCS / T, then sigma_c
// scales both (least squares in the relative errors when UCS / T cannot be met). The ranges'
// relative spreads (hi - lo) / (hi + lo) of the scene's tensile_strength and cohesion carry to
// the bonds'. The contact friction is the material's contact_friction, else tan(friction_angle)
// (the engine's first guess), kept. "Met": T and UCS within twice `tolerance`.
// Then biaxial tests at the confinements give the sample's Mohr-Coulomb envelope (Fig 3.21):
// its S and phi against the targets.
#include <ostream>
#include <string>
#include <vector>

#include "apps/scene.h"
#include "geomech/particles_lab.h"

namespace fourd::apps {

struct CalibrateOptions {
  std::vector<std::string> materials;                       // empty: every material with a strength
  std::vector<double> confinements{5e6, 10e6, 20e6};        // Pa, the envelope's biaxial tests
  geomech::particles::LabOptions lab;                       // the samples (particles_lab.h)
  int max_trials = 8;                                       // evaluations of r = tau_c / sigma_c
  double tolerance = 0.02;                                  // relative: UCS / T met within it ends the search
};

// One evaluation: r, the strengths tried (means, Pa), the T and UCS measured (Pa) and the bonds
// broken in the unconfined test by mode.
struct CalibrationTrial {
  double ratio, sigma_c, tau_c, T, ucs;
  long ucs_tensile_breaks, ucs_shear_breaks;
};

struct MaterialCalibration {
  std::string name;
  double E = 0, nu = 0, rho = 0;               // the material's plane-strain E (Pa), nu, rho
  double kn = 0, ks = 0;                       // (3.15)-(3.17), N/m
  double E_plane_stress = 0, E_measured = 0;   // (3.22) and the first confined test's initial slope, Pa
  std::string dynamic;                         // kn, ks from the material's Vp, Vs by (3.20)-(3.21), or why not
  double T_target = 0, ucs_target = 0, S_target = 0, phi_target = 0;
  double spread_tensile = 0, spread_shear = 0; // relative half-widths of the ranges
  double sigma_c = 0, tau_c = 0, friction = 0; // the result: the bonds' mean strengths (Pa), mu_f
  double T = 0, ucs = 0;                       // measured with the result, Pa
  std::vector<double> sigma3, sigma1;          // the envelope's tests (0 first: the UCS), Pa
  geomech::particles::MohrCoulombFit envelope;
  std::vector<CalibrationTrial> trials;
  std::vector<geomech::particles::LabCurve> curves;  // the final tests: Brazilian, then biaxials
  std::string verdict;                         // how close it got, and why
};

// Calibrates the scene's materials (engine = "particles" is not required: the scene's
// materials and the particle engine's packing are what count). Throws InputError naming the
// material when a target is missing or out of the packing's range (nu > 0.25, no
// tensile_strength, no cohesion). Progress lines go to log.
std::vector<MaterialCalibration> calibrate_particles(const scene::Scene& s, const CalibrateOptions& o, std::ostream& log);

// The scene's text with each calibrated material's bond_tensile_strength, bond_shear_strength
// and contact_friction set (old lines of those keys in its table removed; the new ones and a
// comment with the figures inserted below the table's header). Throws InputError when a
// material's table header ([materials.NAME]) is not in the text.
std::string calibrated_scene_text(const std::string& text, const std::vector<MaterialCalibration>& cal);

// Printed summary, one block per material.
std::vector<std::string> calibration_lines(const MaterialCalibration& c);

// calibration.csv (every trial and every final test's curve) and calibration_<material>.png
// (the Mohr-Coulomb envelope: the tests' Mohr circles, the fitted and the target lines, the
// tension cut-off) in dir; returns the files written.
std::vector<std::string> write_calibration_files(const std::vector<MaterialCalibration>& cal, const std::string& dir);

// Loose (random) packings, elastic only (thesis §3.4.2, (3.47); geomech/particles_lab.h
// calibrate_loose_packing): kn and ks of a bonded random packing for each material's E, nu,
// converted to the tests' 2D uniaxial stress (E / (1 - nu^2), nu / (1 - nu)). The particle
// engine packs hexagonally, so these are printed and written to DIR/calibration_loose.csv, not
// into the scene. Materials as calibrate_particles's `materials` (empty: every material).
struct LooseMaterialCalibration {
  std::string name;
  double E_2d = 0, nu_2d = 0;  // the targets, Pa and -
  geomech::particles::LoosePackingCalibration result;
};
std::vector<LooseMaterialCalibration> calibrate_loose(const scene::Scene& s, const std::vector<std::string>& materials,
                                                      const geomech::particles::LoosePackingOptions& o);
std::vector<std::string> loose_calibration_lines(const LooseMaterialCalibration& c);
std::string write_loose_calibration_csv(const std::vector<LooseMaterialCalibration>& cal, const std::string& dir);

}  // namespace fourd::apps
