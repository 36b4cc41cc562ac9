// fourd: the command line (DESIGN.md "Command line"; docs/cli.md).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>

#include "apps/compare.h"
#include "apps/pipeline.h"
#include "apps/calibrate.h"
#include "apps/regime.h"
#include "apps/render.h"
#include "apps/rockphys_cli.h"
#include "apps/scene.h"
#include "apps/validate.h"
#include "apps/wave.h"
#include "core/error.h"
#include "core/h5io.h"
#include "core/units.h"
#include "seismic/segy.h"
#include "seismic/attributes.h"

namespace fs = std::filesystem;
using namespace fourd;

namespace {

int cmd_run(const std::string& scene_path, std::string out, bool quiet) {
  const scene::Scene s = scene::load(scene_path);  // throws before anything is written
  if (out.empty()) out = (fs::path("out") / fs::path(scene_path).stem()).string();
  apps::RunOptions opt;
  opt.out_dir = out;
  opt.verbose = !quiet;
  const apps::RunResult r = apps::run_scene(s, opt);
  if (!r.report_path.empty()) fmt::print("report: {}\n", fs::absolute(r.report_path).string());
  return 0;
}

int cmd_check(const std::string& scene_path) {
  const std::vector<std::string> problems = scene::check(scene_path);
  for (const auto& p : problems) fmt::print("{}\n", p);
  if (problems.empty())
    for (const auto& w : scene::warnings(scene::load(scene_path))) fmt::print("warning: {}\n", w);
  if (!problems.empty()) {
    fmt::print("{} problem{}\n", problems.size(), problems.size() == 1 ? "" : "s");
    return 1;
  }
  fmt::print("{}: ok\n", scene_path);
  return 0;
}

// Two SEG-Y sections from anywhere on one time axis, their geometry checked against each
// other (errors name both files); warnings and resampling notes on stderr.
std::pair<Section, Section> read_section_pair(const std::string& base_path, const std::string& monitor_path,
                                              const seismic::SegyReadOptions& segy) {
  const Section b = seismic::read_segy(base_path, segy);
  const Section m = seismic::read_segy(monitor_path, segy);
  for (const auto& [sec, name] : {std::pair{&b, &base_path}, std::pair{&m, &monitor_path}})
    for (const std::string& w : seismic::section_warnings(*sec, *name)) fmt::print(stderr, "warning: {}\n", w);
  std::vector<std::string> notes;
  auto pair = seismic::common_time_axis(b, m, base_path, monitor_path, &notes);
  for (const std::string& n : notes) fmt::print(stderr, "note: {}\n", n);
  seismic::check_section_pair(pair.first, pair.second, fmt::format("{} (base) and {} (monitor)", base_path, monitor_path));
  return pair;
}

int cmd_timeshift(const std::string& base_path, const std::string& monitor_path, const std::string& out,
                  const std::string& method, seismic::TimeshiftSettings opt, const seismic::SegyReadOptions& segy) {
  opt.method = seismic::parse_timeshift_method(method, "--method");
  const auto [base, monitor] = read_section_pair(base_path, monitor_path, segy);
  const seismic::TimeshiftMeasurement m = seismic::measure_timeshift(base, monitor, opt);
  fmt::print("{}\n", seismic::describe(opt));
  fs::create_directories(out);
  H5Writer w((fs::path(out) / "attributes.h5").string());
  w.root_attribute("base", base_path);
  w.root_attribute("monitor", monitor_path);
  w.root_attribute("timeshift_method", seismic::to_string(opt.method));
  w.root_attribute("timeshift_settings", seismic::describe(opt));
  w.write("/step_1/timeshift", m.dt);
  w.write("/step_1/timeshift_quality", m.quality);
  w.write("/step_1/timestrain", m.strain);
  w.commit();
  seismic::write_segy((fs::path(out) / "timeshift.sgy").string(), convert<float>(m.dt));
  seismic::write_segy((fs::path(out) / "timestrain.sgy").string(), convert<float>(m.strain));
  render::ImageOptions o;
  o.title = fmt::format("Time shift (monitor - base), {}", opt.method == seismic::TimeshiftMethod::dw ? "dynamic warping" : "cross-correlation");
  o.colorbar_label = "dt (ms)";
  o.value_scale = 1e3;
  o.diverging = true;
  render::field_png((fs::path(out) / "timeshift.png").string(), m.dt, o);
  render::ImageOptions so;
  so.title = "Time strain d(dt)/dt";
  so.colorbar_label = "time strain (%)";
  so.value_scale = 100;
  so.diverging = true;
  render::field_png((fs::path(out) / "timestrain.png").string(), m.strain, so);
  render::ImageOptions qo;
  qo.title = "Time-shift quality (correlation after alignment)";
  qo.colorbar_label = "quality";
  qo.vmin = -1;
  qo.vmax = 1;
  render::field_png((fs::path(out) / "timeshift_quality.png").string(), m.quality, qo);
  fmt::print("wrote {}/attributes.h5, timeshift.sgy, timestrain.sgy, timeshift.png, timestrain.png, timeshift_quality.png\n", out);
  return 0;
}

int cmd_rockphys(const std::string& model, const std::vector<std::string>& extras, const std::string& sweep,
                 const std::string& batch, bool list, const std::string& png) {
  if (list) {
    fmt::print("{}", apps::rockphys_reference_markdown());
    return 0;
  }
  if (!batch.empty()) return apps::rockphys_batch(batch, std::cout);
  if (model.empty()) throw InputError("rockphys: give a MODEL (fourd rockphys --list), or --batch CASES.json");
  std::map<std::string, std::string> inputs;
  for (std::size_t i = 0; i < extras.size(); ++i) {
    const std::string& a = extras[i];
    if (a.rfind("--", 0) != 0)
      throw InputError(fmt::format("rockphys {}: \"{}\": expected --NAME VALUE", model, a));
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    } else {
      if (i + 1 >= extras.size()) throw InputError(fmt::format("rockphys {}: --{} has no value", model, name));
      value = extras[++i];
    }
    inputs[name] = value;
  }
  if (!sweep.empty()) return apps::rockphys_sweep(model, inputs, sweep, std::cout, png);
  return apps::rockphys_case(model, inputs, std::cout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"FourD: 4D seismic forward modelling of producing reservoirs.\n"
               "geomech -> rockphys -> seismic -> 4D attributes -> pictures and report."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("fourd ") + FOURD_VERSION);

  std::string scene_path, out;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "Run the whole pipeline for a scene; prints what ran, what was reused and why");
  run->add_option("SCENE", scene_path, "Scene file (TOML)")->required();
  run->add_option("--out", out, "Output directory (default out/<scene name>)");
  run->add_flag("--quiet", quiet, "Print only the report path");

  auto* scene_cmd = app.add_subcommand("scene", "Scene tools");
  scene_cmd->require_subcommand(1);
  auto* check = scene_cmd->add_subcommand("check", "List every problem in a scene at once, or nothing; exit 1 on problems");
  check->add_option("SCENE", scene_path, "Scene file (TOML)")->required();
  auto* doc = scene_cmd->add_subcommand("doc", "Print the scene reference (docs/scene.md) generated from the schema");

  auto* regime = app.add_subcommand("regime", "Analytic failure regimes of the scene's reservoir (thesis (5.2), (5.3), (5.7)): "
                                              "prints them per schedule step and draws Figs 5.1/5.5/5.8-style diagrams");
  regime->add_option("SCENE", scene_path, "Scene file (TOML)")->required();
  regime->add_option("--out", out, "Output directory for the PNGs (default out/<scene name>)");

  std::string base, monitor, ts_method = "dw";
  seismic::TimeshiftSettings ts_opt;  // the defaults of `fourd run`'s [timeshift] table
  auto* ts = app.add_subcommand("timeshift", "Time shift, time strain and their quality between two SEG-Y sections (base, monitor) from anywhere");
  ts->add_option("BASE", base, "Base section, SEG-Y")->required();
  ts->add_option("MONITOR", monitor, "Monitor section, SEG-Y")->required();
  ts->add_option("--out", out, "Output directory")->required();
  ts->add_option("--method", ts_method, "dw (dynamic warping, default) or xcorr (windowed cross-correlation)");
  ts->add_option("--max-shift", ts_opt.max_shift, fmt::format("Largest shift searched, s (default {:g})", ts_opt.max_shift));
  ts->add_option("--window", ts_opt.window, fmt::format("xcorr window and quality window (Hann), s (default {:g})", ts_opt.window));
  ts->add_option("--min-correlation", ts_opt.min_correlation, fmt::format("xcorr: lowest peak correlation kept (default {:g})", ts_opt.min_correlation));
  ts->add_option("--max-strain", ts_opt.max_strain, fmt::format("dw: largest |d(dt)/dt| (default {:g})", ts_opt.max_strain));
  ts->add_option("--smoothing", ts_opt.smoothing, fmt::format("dw: half-width of the error smoothing along time, s (default {:g})", ts_opt.smoothing));
  ts->add_option("--lateral-smoothing", ts_opt.lateral_smoothing, fmt::format("dw: half-width of the error averaging across traces, traces (default {})", ts_opt.lateral_smoothing));
  ts->add_option("--min-quality", ts_opt.min_quality, fmt::format("estimates of lower quality are interpolated (default {:g})", ts_opt.min_quality));
  seismic::SegyReadOptions segy_opt;
  int inline_number = 0;
  auto add_segy_options = [&](CLI::App* c) {
    c->add_option("--x-from", segy_opt.x_from, "Trace positions: cdp_x (default), distance (from the first trace's x, y), crossline (x crossline spacing) or trace (ordinal x spacing)");
    c->add_option("--x-byte", segy_opt.x_byte, "Trace-header byte of the x coordinate (default 181, CDP X)");
    c->add_option("--y-byte", segy_opt.y_byte, "Trace-header byte of the y coordinate (default 185, CDP Y; x_from = distance)");
    c->add_option("--scalar-byte", segy_opt.scalar_byte, "Trace-header byte of the coordinate scalar (default 71; 0: unscaled)");
    c->add_option("--inline-byte", segy_opt.inline_byte, "Trace-header byte of the inline number (default 189)");
    c->add_option("--crossline-byte", segy_opt.crossline_byte, "Trace-header byte of the crossline number (default 193)");
    c->add_option("--inline", inline_number, "Keep only the traces of this inline (one line out of a 3D file)");
    c->add_option("--trace-spacing", segy_opt.trace_spacing, "Trace spacing, m (x_from = crossline or trace)");
  };
  add_segy_options(ts);
  ts->add_option("--strain-smoothing", ts_opt.strain_smoothing, fmt::format("half-width of the smoothing before d(dt)/dt, s (default {:g})", ts_opt.strain_smoothing));

  std::string rp_model, rp_sweep, rp_batch;
  bool rp_list = false;
  apps::CompareArgs cmp;
  std::vector<int> png_box, png_bar;
  std::vector<double> png_extent, png_range, window;
  std::string png_units = "1";
  double png_distance = 12;
  auto* cm = app.add_subcommand("compare", "Similarity of a synthetic and a field section (SEG-Y, HDF5 dataset, or a "
                                           "picture of a published section): correlation, sign agreement, NRMS, L2 misfit, pictures");
  cm->add_option("SYNTHETIC", cmp.synthetic.path, "Synthetic section: .sgy/.segy, or .h5 with --synthetic-dataset")->required();
  cm->add_option("FIELD", cmp.field.path, "Field section: .sgy/.segy, .h5 with --field-dataset, or a picture with the --png-* options")->required();
  cm->add_option("--out", out, "Output directory")->required();
  cm->add_option("--synthetic-dataset", cmp.synthetic.dataset, "HDF5 dataset of the synthetic (default /step_1/timeshift)");
  cm->add_option("--field-dataset", cmp.field.dataset, "HDF5 dataset of the field (default /step_1/timeshift)");
  cm->add_option("--synthetic-scale", cmp.synthetic.scale, "Multiplies the synthetic's values (default 1)");
  cm->add_option("--field-scale", cmp.field.scale, "Multiplies the field's values, e.g. 1e-3 for a field in ms against shifts in s (default 1)");
  cm->add_option("--window", window, "T_MIN,T_MAX,X_MIN,X_MAX: the window compared (s or m, m)")->delimiter(',')->expected(4);
  cm->add_flag("--align", cmp.options.align, "Bulk alignment: shift the synthetic in time (and --max-trace-lag traces) for the best correlation");
  cm->add_option("--max-time-shift", cmp.options.max_time_shift, "Largest bulk time shift, s (default 0.05)");
  cm->add_option("--max-trace-lag", cmp.options.max_trace_lag, "Largest bulk lateral shift, traces (default 0)");
  cm->add_option("--signal-fraction", cmp.options.signal_fraction, "Sign agreement where |field| >= this fraction of its largest (default 0.1)");
  cm->add_option("--png-box", png_box, "Picture: the data area, pixels LEFT,TOP,RIGHT,BOTTOM")->delimiter(',')->expected(4);
  cm->add_option("--png-extent", png_extent, "Picture: the data area's edges X_LEFT,X_RIGHT,TOP,BOTTOM (m, m, s, s)")->delimiter(',')->expected(4);
  cm->add_option("--png-colorbar", png_bar, "Picture: the colour bar, pixels LEFT,TOP,RIGHT,BOTTOM")->delimiter(',')->expected(4);
  cm->add_option("--png-range", png_range, "Picture: the values at the colour bar's bottom (left) and top (right) ends, VMIN,VMAX")->delimiter(',')->expected(2);
  cm->add_option("--png-colour-distance", png_distance, "Picture: largest Lab distance from the bar's colours (default 12)");
  cm->add_option("--label", cmp.label, "Colour-bar label of the pictures (default \"time shift (ms)\")");
  cm->add_option("--display-scale", cmp.display_scale, "Values -> label units in the pictures (default 1e3: s to ms)");
  add_segy_options(cm);

  auto* rp = app.add_subcommand("rockphys",
                                "Any rock-physics model: fourd rockphys MODEL --NAME VALUE ... [--sweep NAME=FROM:TO:N], "
                                "or --batch CASES.json, or --list (docs/rockphys.md)");
  rp->add_option("MODEL", rp_model, "Model name (see --list)");
  rp->add_option("--sweep", rp_sweep, "Sweep one input: NAME=FROM:TO:N; prints CSV");
  rp->add_option("--batch", rp_batch, "JSON list of {\"model\": ..., \"inputs\": {...}}; prints a JSON list of outputs");
  rp->add_flag("--list", rp_list, "List the models with their inputs and outputs");
  std::string rp_png;
  rp->add_option("--png", rp_png, "With --sweep: also plot the outputs to this PNG");
  rp->allow_extras();

  std::string wave_path, wave_out;
  bool wave_doc = false;
  auto* wave = app.add_subcommand("wave", "A standalone wave-modelling experiment (medium, grid, solver, sources, receivers: "
                                          "docs/wave.md): traces.h5, SEG-Y, snapshots");
  wave->add_option("EXPERIMENT", wave_path, "Experiment file (TOML)");
  wave->add_option("--out", wave_out, "Output directory (default out/<experiment name>)");
  wave->add_flag("--doc", wave_doc, "Print the experiment reference (docs/wave.md) generated from the schema");

  std::vector<std::string> cal_materials, cal_confinements;
  std::string cal_write;
  int cal_trials = 8;
  auto* cal = app.add_subcommand("calibrate",
                                 "The particle engine's bond strengths from the scene's rock strengths (thesis §3.5): "
                                 "Brazilian (3.48) and biaxial tests on its bonded hexagonal packing, the Mohr-Coulomb "
                                 "envelope (Fig 3.21); prints how close it got, writes calibration.csv, a PNG per "
                                 "material and, with --write, the scene with the micro-parameters (docs/cli.md)");
  cal->add_option("SCENE", scene_path, "Scene file (TOML)")->required();
  cal->add_option("--material", cal_materials, "Materials to calibrate (default: every material with a strength)");
  cal->add_option("--confinement", cal_confinements, "Confinements of the envelope's biaxial tests, e.g. \"5 MPa\" (default 5, 10, 20 MPa)");
  cal->add_option("--trials", cal_trials, "Most evaluations of tau_c / sigma_c (default 8)");
  cal->add_option("--write", cal_write, "Write the scene with bond_tensile_strength, bond_shear_strength, contact_friction here");
  cal->add_option("--out", out, "Output directory for calibration.csv and the PNGs (default out/<scene name>_calibrate)");
  std::string cal_packing = "hexagonal";
  cal->add_option("--packing", cal_packing, "hexagonal (the engine's: strengths and elastic check) or random (loose packings: "
                                            "kn, ks by the fit (3.47), printed, not written)")
      ->check(CLI::IsMember({"hexagonal", "random"}));

  std::vector<std::string> val_cases;
  std::string val_out = "out/validate";
  bool val_list = false;
  auto* val = app.add_subcommand("validate",
                                 "Built-in cases against analytic and reference solutions: measured, reference, "
                                 "tolerance, PASS/FAIL per figure; exit 1 on any failure (docs/validation.md)");
  val->add_option("CASE", val_cases, "Cases to run (default all); a prefix ending in '.' picks a family, e.g. mdem.");
  val->add_flag("--list", val_list, "List the cases");
  val->add_option("--out", val_out, "Where summary.json goes (default out/validate)");

  // Usage errors exit 1 (docs/cli.md), not CLI11's own codes; --help and --version exit 0.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 1;
  }
  try {
    if (run->parsed()) return cmd_run(scene_path, out, quiet);
    if (check->parsed()) return cmd_check(scene_path);
    if (regime->parsed()) {
      const scene::Scene s = scene::load(scene_path);
      if (out.empty()) out = (fs::path("out") / fs::path(scene_path).stem()).string();
      fs::create_directories(out);
      const apps::RegimeReport r = apps::regime_report(s);
      for (const std::string& line : apps::regime_lines(r)) fmt::print("{}\n", line);
      for (const apps::Figure& f : apps::render_regime(r, out)) fmt::print("{}\n", (fs::path(out) / f.file).string());
      return 0;
    }
    if (wave->parsed()) {
      if (wave_doc) {
        fmt::print("{}", apps::wave_reference_markdown());
        return 0;
      }
      if (wave_path.empty()) throw InputError("wave: give an EXPERIMENT file (or --doc for the reference)");
      const apps::WaveExperiment e = apps::load_wave(wave_path);
      if (wave_out.empty()) wave_out = (fs::path("out") / fs::path(wave_path).stem()).string();
      return apps::run_wave(e, wave_out, std::cout);
    }
    if (doc->parsed()) {
      fmt::print("{}", scene::reference_markdown());
      return 0;
    }
    if (cm->parsed()) {
      if (cm->count("--inline")) segy_opt.inline_number = inline_number;
      cmp.segy = segy_opt;
      cmp.out_dir = out;
      if (!window.empty()) {
        cmp.options.t_min = window[0], cmp.options.t_max = window[1];
        cmp.options.x_min = window[2], cmp.options.x_max = window[3];
      }
      const bool any_png = !png_box.empty() || !png_extent.empty() || !png_bar.empty() || !png_range.empty();
      if (any_png) {
        if (png_box.empty() || png_extent.empty() || png_bar.empty() || png_range.empty())
          throw InputError("compare: a picture needs all of --png-box, --png-extent, --png-colorbar and --png-range");
        apps::PictureSection p;
        std::copy(png_box.begin(), png_box.end(), p.box.begin());
        std::copy(png_extent.begin(), png_extent.end(), p.extent.begin());
        std::copy(png_bar.begin(), png_bar.end(), p.colorbar.begin());
        p.vmin = png_range[0];
        p.vmax = png_range[1];
        p.max_colour_distance = png_distance;
        p.units = png_units;
        cmp.field.picture = p;
      }
      apps::run_compare(cmp, std::cout);
      return 0;
    }
    if (ts->parsed()) {
      if (ts->count("--inline")) segy_opt.inline_number = inline_number;
      return cmd_timeshift(base, monitor, out, ts_method, ts_opt, segy_opt);
    }
    if (cal->parsed()) {
      const scene::Scene s = scene::load(scene_path);
      if (out.empty()) out = (fs::path("out") / (fs::path(scene_path).stem().string() + "_calibrate")).string();
      if (cal_packing == "random") {
        if (!cal_write.empty()) throw InputError("calibrate --packing random --write: the particle engine packs hexagonally; "
                                                 "a random packing's kn, ks are printed, not written into a scene");
        const auto loose = apps::calibrate_loose(s, cal_materials, {});
        for (const auto& c : loose)
          for (const std::string& line : apps::loose_calibration_lines(c)) fmt::print("{}\n", line);
        fmt::print("{}\n", apps::write_loose_calibration_csv(loose, out));
        return 0;
      }
      apps::CalibrateOptions co;
      co.materials = cal_materials;
      co.max_trials = cal_trials;
      if (!cal_confinements.empty()) {
        co.confinements.clear();
        for (const auto& c : cal_confinements) co.confinements.push_back(parse_quantity(c, Dimension::pressure));
      }
      const std::vector<apps::MaterialCalibration> result = apps::calibrate_particles(s, co, std::cout);
      for (const auto& c : result)
        for (const std::string& line : apps::calibration_lines(c)) fmt::print("{}\n", line);
      for (const std::string& f : apps::write_calibration_files(result, out)) fmt::print("{}\n", f);
      if (!cal_write.empty()) {
        std::ifstream in(scene_path);
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::string written = apps::calibrated_scene_text(text, result);
        // checked as the input scene's text (its relative paths resolve as the input's)
        const std::vector<std::string> problems = scene::check_text(written, scene_path);
        if (!problems.empty()) throw Error("calibrate: the scene to write does not check: " + problems.front());
        {
          std::ofstream f(cal_write + ".tmp");
          f << written;
          if (!f) throw Error("calibrate: cannot write " + cal_write);
        }
        fs::rename(cal_write + ".tmp", cal_write);
        fmt::print("{}\n", cal_write);
      }
      return 0;
    }
    if (val->parsed()) {
      if (val_list) {
        apps::list_validation_cases(std::cout);
        return 0;
      }
      return apps::run_validation(val_cases, val_out, std::cout);
    }
    if (rp->parsed()) return cmd_rockphys(rp_model, rp->remaining(), rp_sweep, rp_batch, rp_list, rp_png);
  } catch (const NumericalError& e) {
    fmt::print(stderr, "numerical error: {}\n", e.what());
    return 2;
  } catch (const Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
