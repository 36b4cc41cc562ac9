#include "apps/wave.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <ostream>
#include <unistd.h>

#include "apps/render.h"
#include "apps/schema.h"
#include "core/error.h"
#include "core/h5io.h"
#include "core/interp.h"
#include "core/progress.h"
#include "seismic/acoustic_fd.h"
#include "seismic/elastic_fd.h"
#include "seismic/shot.h"
#include "seismic/viscoelastic.h"
#include "seismic/fd_accuracy.h"
#include "seismic/fd_coefficients.h"
#include "seismic/segy.h"

namespace fourd::apps {

namespace {

namespace fs = std::filesystem;
using schema::D;
using schema::KeySpec;
using schema::kInf;
using schema::Type;
using schema::Value;
using schema::Values;

const KeySpec kWave[] = {
    {"medium", "vp", Type::quantity, D::velocity, "", 0, 20000, true, false, "", "P velocity of a homogeneous medium (with rho; or give [[layers]] or file)."},
    {"medium", "vs", Type::quantity, D::velocity, "0 m/s", 0, 20000, false, false, "", "S velocity of a homogeneous medium; 0: a fluid (the elastic solver then carries no shear)."},
    {"medium", "rho", Type::quantity, D::density, "", 0, 25000, true, false, "", "Density of a homogeneous medium."},
    {"medium", "file", Type::string, D::dimensionless, "", 0, 0, false, false, "", "An HDF5 model (relative to the experiment's folder) with /step_<k>/vp, vs, rho on a depth grid (rockphys.h5 of `fourd run`), sampled bilinearly onto [grid] (edge values beyond it); with /step_<k>/c11, c13, c33, c55 too (an anisotropic unit), the elastic solver runs VTI, and with c15, c35 as well TTI (with a free surface the top 5 rows untilted)."},
    {"medium", "step", Type::quantity, D::dimensionless, "0", 0, 10000, false, false, "", "The file's step k."},
    {"medium", "qp", Type::quantity, D::dimensionless, "", 0, kInf, true, false, "", "P-wave quality factor of the whole medium (homogeneous or file; [[layers]] take their own): attenuation by standard linear solids, elastic solver (docs/seismic.md \"Attenuation\"); absent: none (qs alone: only S attenuates)."},
    {"medium", "qs", Type::quantity, D::dimensionless, "", 0, kInf, true, false, "", "S-wave quality factor (as qp)."},
    {"layers[]", "base", Type::quantity, D::length, "", -kInf, kInf, true, true, "", "Depth of the layer's base (the last layer's may be left out: it reaches the bottom); layers go top down."},
    {"layers[]", "vp", Type::quantity, D::velocity, nullptr, 0, 20000, true, false, "", "P velocity."},
    {"layers[]", "vs", Type::quantity, D::velocity, "0 m/s", 0, 20000, false, false, "", "S velocity (0: fluid, e.g. water over the seabed)."},
    {"layers[]", "rho", Type::quantity, D::density, nullptr, 0, 25000, true, false, "", "Density."},
    {"layers[]", "qp", Type::quantity, D::dimensionless, "", 0, kInf, true, false, "", "P quality factor of the layer (absent: none); any Q in the experiment turns attenuation on."},
    {"layers[]", "qs", Type::quantity, D::dimensionless, "", 0, kInf, true, false, "", "S quality factor of the layer (absent: none)."},
    {"grid", "dx", Type::quantity, D::length, "", 0, kInf, true, true, "", "Cell size (square cells); required unless solver.accuracy picks it."},
    {"grid", "x_min", Type::quantity, D::length, nullptr, -kInf, kInf, true, true, "", "First cell centre in x (absorbing layers are added outside the domain)."},
    {"grid", "x_max", Type::quantity, D::length, nullptr, -kInf, kInf, true, true, "", "Last cell centre in x (rounded to whole cells from x_min)."},
    {"grid", "z_min", Type::quantity, D::length, nullptr, -kInf, kInf, true, true, "", "Top of the domain (the free surface's depth when there is one)."},
    {"grid", "z_max", Type::quantity, D::length, nullptr, -kInf, kInf, true, true, "", "Bottom of the domain."},
    {"solver", "type", Type::string, D::dimensionless, "elastic", 0, 0, false, false, "elastic|acoustic", "elastic: velocity-stress P-SV (docs/seismic.md); acoustic: velocity-pressure, 4th order."},
    {"solver", "order", Type::quantity, D::dimensionless, "4", 2, 8, false, false, "", "Spatial order of the elastic solver: 2, 4, 6 or 8 (acoustic: 4)."},
    {"solver", "coefficients", Type::string, D::dimensionless, "taylor", 0, 0, false, false, "taylor|optimised", "Staggered-difference coefficients: Taylor, or dispersion-optimised (0.1 % over a wider band; seismic/fd_coefficients.h)."},
    {"solver", "free_surface", Type::boolean, D::dimensionless, "false", 0, 0, false, false, "", "true: traction-free (elastic) or p = 0 (acoustic) at z_min; false: absorbing there too."},
    {"solver", "cpml_width", Type::quantity, D::dimensionless, "20", 0, 1000, false, false, "", "CPML thickness in cells on each absorbing side."},
    {"solver", "cpml_alpha", Type::string, D::dimensionless, "auto", 0, 0, false, false, "auto|linear|constant", "The CPML's frequency shift alpha across the layer: linear (pi f0 at the inner edge to 0 at the outer, the usual profile), constant (pi f0 throughout, with a sponge of pi f0 1/s at the outer edge in the layers' cells of slow shear: stable under a slow shear layer reaching the layer beneath fast rock, to vp_max / vs of 33 measured; absorbs the lowest frequencies less), auto: constant where vp_max / vs at the absorbing edges exceeds 5, or 3 with a free surface (docs/seismic.md)."},
    {"solver", "cpml_reflection", Type::quantity, D::dimensionless, "1e-4", 0, 1, true, true, "", "Nominal reflection coefficient of the CPML."},
    {"solver", "dt", Type::quantity, D::time, "", 0, kInf, true, true, "", "Time step; default 0.9 of the stable limit (a larger one is refused, naming the limit)."},
    {"solver", "accuracy", Type::quantity, D::dimensionless, "", 0, 1, true, true, "", "Instead of grid.dx and solver.order (elastic): the relative L2 misfit to reach (e.g. 0.005); the cheapest order (2, 4, 8) and spacing whose dispersion-predicted misfit meets it, for the slowest wave over the longest source-receiver distance (seismic/fd_accuracy.h), printed with the other orders' costs. A free surface's own error (docs/validation.md elastic.garvin) is not in the prediction."},
    {"solver", "time_dispersion", Type::string, D::dimensionless, "remove", 0, 0, false, false, "remove|keep", "remove: the leapfrog's time dispersion taken out of the traces (the sources pre-distorted, the traces corrected; Koene et al. 2018; seismic/time_dispersion.h); keep: raw traces. Snapshots are raw."},
    {"solver", "sls_mechanisms", Type::quantity, D::dimensionless, "3", 1, 8, false, false, "", "With Q: standard linear solids (relaxation mechanisms) that approximate a constant Q over the band."},
    {"solver", "q_f_min", Type::quantity, D::frequency, "", 0, kInf, true, true, "", "With Q: low end of the band where Q is held constant (default f0 / 5 of the first source)."},
    {"solver", "q_f_max", Type::quantity, D::frequency, "", 0, kInf, true, true, "", "With Q: high end of the band (default 3 f0)."},
    {"solver", "q_f_ref", Type::quantity, D::frequency, "", 0, kInf, true, true, "", "With Q: the frequency at which vp and vs are the phase velocities (default f0); others disperse (faster above, slower below)."},
    {"sources[]", "type", Type::string, D::dimensionless, nullptr, 0, 0, false, false, "explosive|force_x|force_z|moment|acoustic", "explosive: sigma = c:e - M0 I delta (N m/m); force_x, force_z: a point force (N/m); moment: (mxx, mzz, mxz) (N m/m); acoustic: a volume injection q (m^2/s), acoustic solver."},
    {"sources[]", "x", Type::quantity, D::length, nullptr, -kInf, kInf, true, true, "", "Source position x (anywhere in the domain: interpolated)."},
    {"sources[]", "z", Type::quantity, D::length, nullptr, -kInf, kInf, true, true, "", "Source depth z (down)."},
    {"sources[]", "f0", Type::quantity, D::frequency, nullptr, 0, kInf, true, true, "", "Ricker peak frequency."},
    {"sources[]", "t0", Type::quantity, D::time, "", 0, kInf, false, true, "", "Ricker centre time; default 1.5 / f0 (the wavelet starts at 1e-8 of its peak)."},
    {"sources[]", "amplitude", Type::quantity, D::dimensionless, "1", -kInf, kInf, true, true, "", "Peak of the source time function: N m/m (explosive, moment), N/m (force), m^2/s (acoustic)."},
    {"sources[]", "mxx", Type::quantity, D::dimensionless, "0", -kInf, kInf, true, true, "", "Moment tensor component (type moment), times amplitude."},
    {"sources[]", "mzz", Type::quantity, D::dimensionless, "0", -kInf, kInf, true, true, "", "Moment tensor component (type moment)."},
    {"sources[]", "mxz", Type::quantity, D::dimensionless, "0", -kInf, kInf, true, true, "", "Moment tensor component (type moment)."},
    {"receivers", "x", Type::quantities, D::length, nullptr, -kInf, kInf, true, true, "", "Receiver x positions."},
    {"receivers", "z", Type::quantities, D::length, nullptr, -kInf, kInf, true, true, "", "Receiver depths: one value for all, or one per x."},
    {"record", "length", Type::quantity, D::time, nullptr, 0, kInf, true, true, "", "Record length (samples at the solver's dt from t = 0)."},
    {"record", "snapshot_interval", Type::quantity, D::time, "", 0, kInf, true, true, "", "Wavefield snapshots (vz and p elastic, p acoustic) every this long into traces.h5 /snapshots, and the one of largest RMS (the wavefield in full flight) as a PNG."},
};
const std::vector<std::string> kWaveTables = {"medium", "layers", "grid", "solver", "sources", "receivers", "record"};

bool has(const Values& v, const char* k) { return v.count(k) && v.at(k).present; }
double num(const Values& v, const char* k, double fallback = 0) { return v.count(k) ? v.at(k).num : fallback; }

WaveExperiment parse(const std::string& path, schema::Reader& r) {
  WaveExperiment e;
  e.path = path;
  const std::optional<toml::table> parsed = schema::parse_toml(path, r, nullptr, "experiment");
  if (!parsed) return e;
  const toml::table& root = *parsed;
  schema::check_tables(root, r, kWaveTables);
  auto table = [&](const char* name, bool required) {
    static const toml::table empty;
    const toml::node* n = root.get(name);
    if (!n) {
      if (required) r.problem(0, fmt::format("[{}]", name), "is missing: the experiment needs this table");
      return r.read(empty, name, name, 0);
    }
    if (!n->is_table()) {
      r.problem(schema::line_of(*n), name, fmt::format("must be a table [{}]", name));
      return r.read(empty, name, name, 0);
    }
    return r.read(*n->as_table(), name, name, schema::line_of(*n));
  };
  auto entries = [&](const char* name, const char* table_name, auto&& each) {
    const toml::node* n = root.get(name);
    if (!n) return;
    if (!n->is_array_of_tables()) {
      r.problem(schema::line_of(*n), name, fmt::format("must be an array of tables [[{}]]", name));
      return;
    }
    const toml::array& arr = *n->as_array();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string prefix = fmt::format("{}[{}]", name, i);
      each(r.read(*arr[i].as_table(), table_name, prefix, schema::line_of(arr[i])), prefix, schema::line_of(arr[i]));
    }
  };

  // Medium: exactly one of homogeneous, layers, file.
  const Values m = table("medium", false);
  e.vp = num(m, "vp"), e.vs = num(m, "vs"), e.rho = num(m, "rho");
  e.qp = has(m, "qp") ? num(m, "qp") : kInf, e.qs = has(m, "qs") ? num(m, "qs") : kInf;
  bool any_q = has(m, "qp") || has(m, "qs");
  // A relative model path is the experiment file's folder's (as a scene's paths are).
  if (has(m, "file")) {
    const fs::path f(m.at("file").text);
    e.model_file = f.is_absolute() ? f.string() : (fs::path(path).parent_path() / f).string();
    e.model_step = static_cast<int>(num(m, "step"));
    if (!fs::exists(e.model_file)) r.problem(m.at("file").line, "medium.file", fmt::format("= \"{}\": no such file ({})", m.at("file").text, e.model_file));
  }
  if (has(m, "step") && num(m, "step") != std::floor(num(m, "step")))
    r.problem(m.at("step").line, "medium.step", fmt::format("= {:g}: must be a whole step number", num(m, "step")));
  entries("layers", "layers[]", [&](const Values& v, const std::string& prefix, int line) {
    WaveLayer l{has(v, "base") ? num(v, "base") : kInf, num(v, "vp"), num(v, "vs"), num(v, "rho"), has(v, "qp") ? num(v, "qp") : kInf,
                has(v, "qs") ? num(v, "qs") : kInf};
    any_q = any_q || has(v, "qp") || has(v, "qs");

    if (!e.layers.empty() && !(l.base > e.layers.back().base))
      r.problem(line, prefix + ".base", fmt::format("= {:g} m: layers go top down, below the previous base ({:g} m)", l.base, e.layers.back().base));
    if (!e.layers.empty() && std::isinf(e.layers.back().base))
      r.problem(line, prefix, "follows a layer without a base: only the last layer may leave it out");
    if (l.vs > 0 && l.vp < std::sqrt(4.0 / 3.0) * l.vs)
      r.problem(v.at("vs").line, prefix + ".vs", fmt::format("= {:g} m/s: vp / vs = {:.4g} is below sqrt(4/3) (a negative bulk modulus); must be below {:g} m/s",
                                                              l.vs, l.vp / l.vs, l.vp / std::sqrt(4.0 / 3.0)));
    e.layers.push_back(l);
  });
  if ((has(m, "qp") || has(m, "qs")) && !e.layers.empty())
    r.problem(has(m, "qp") ? m.at("qp").line : m.at("qs").line, has(m, "qp") ? "medium.qp" : "medium.qs",
              "is for a homogeneous or file medium: with [[layers]] give qp, qs per layer");
  const int n_forms = (has(m, "vp") || has(m, "rho")) + !e.layers.empty() + !e.model_file.empty();
  if (n_forms != 1)
    r.problem(0, "[medium]", n_forms == 0 ? "is missing: give [medium] vp and rho, [[layers]], or [medium] file"
                                          : "has more than one form: give one of [medium] vp and rho, [[layers]], or [medium] file");
  if ((has(m, "vp") || has(m, "rho")) && !(has(m, "vp") && has(m, "rho")))
    r.problem(0, "[medium]", "a homogeneous medium needs both vp and rho");
  if (has(m, "vp") && e.vs > 0 && e.vp < std::sqrt(4.0 / 3.0) * e.vs)
    r.problem(m.at("vs").line, "medium.vs", fmt::format("= {:g} m/s: vp / vs = {:.4g} is below sqrt(4/3) (a negative bulk modulus)", e.vs, e.vp / e.vs));

  const Values g = table("grid", true);
  e.dx = num(g, "dx"), e.x_min = num(g, "x_min"), e.x_max = num(g, "x_max"), e.z_min = num(g, "z_min"), e.z_max = num(g, "z_max");
  if (has(g, "x_max") && has(g, "x_min") && !(e.x_max > e.x_min)) r.problem(g.at("x_max").line, "grid.x_max", fmt::format("= {:g} m: must exceed x_min = {:g} m", e.x_max, e.x_min));
  if (has(g, "z_max") && has(g, "z_min") && !(e.z_max > e.z_min)) r.problem(g.at("z_max").line, "grid.z_max", fmt::format("= {:g} m: must exceed z_min = {:g} m", e.z_max, e.z_min));

  const Values s = table("solver", false);
  e.type = s.at("type").text;
  e.order = static_cast<int>(num(s, "order", 4));
  if (e.order != 2 && e.order != 4 && e.order != 6 && e.order != 8)
    r.problem(s.count("order") ? s.at("order").line : 0, "solver.order", fmt::format("= {}: must be 2, 4, 6 or 8", num(s, "order")));
  if (e.type == "acoustic" && e.order != 4 && has(s, "order"))
    r.problem(s.at("order").line, "solver.order", fmt::format("= {}: the acoustic solver is 4th order only", e.order));
  e.coefficients = s.at("coefficients").text;
  if (e.type == "acoustic" && e.coefficients != "taylor")
    r.problem(s.at("coefficients").line, "solver.coefficients", "= \"optimised\": the acoustic solver has Taylor coefficients only");
  e.free_surface = s.at("free_surface").flag;
  e.cpml_width = static_cast<int>(num(s, "cpml_width", 20));
  e.cpml_reflection = num(s, "cpml_reflection", 1e-4);
  e.cpml_alpha = s.at("cpml_alpha").text;
  if (e.type == "acoustic" && has(s, "cpml_alpha")) r.problem(s.at("cpml_alpha").line, "solver.cpml_alpha", "is for the elastic solver");
  e.dt = num(s, "dt");
  e.accuracy = num(s, "accuracy");
  if (has(s, "accuracy") && (has(g, "dx") || has(s, "order")))
    r.problem(s.at("accuracy").line, "solver.accuracy", "is given with grid.dx or solver.order: give the accuracy, or the spacing and order");
  if (has(s, "accuracy") && s.at("coefficients").text != "taylor")
    r.problem(s.at("accuracy").line, "solver.accuracy", "is given with coefficients = \"optimised\": the accuracy target picks among Taylor orders (they are cheaper for a given misfit: docs/seismic.md)");
  if (has(s, "accuracy") && s.at("time_dispersion").text != "remove")
    r.problem(s.at("accuracy").line, "solver.accuracy", "is given with time_dispersion = \"keep\": the prediction leaves the leapfrog's time error out, which only holds with it removed");
  if (has(s, "accuracy") && e.type == "acoustic")
    r.problem(s.at("accuracy").line, "solver.accuracy", "is for the elastic solver (the acoustic one is 4th order: give grid.dx)");
  if (!has(s, "accuracy") && !has(g, "dx")) r.problem(g.count("dx") ? g.at("dx").line : 0, "grid.dx", "is missing: give it, or solver.accuracy");
  e.remove_time_dispersion = s.at("time_dispersion").text == "remove";
  e.attenuation = any_q;
  e.sls_mechanisms = static_cast<int>(num(s, "sls_mechanisms", 3));
  e.q_f_min = num(s, "q_f_min"), e.q_f_max = num(s, "q_f_max"), e.q_f_ref = num(s, "q_f_ref");
  if (any_q && e.type == "acoustic") r.problem(0, "[medium] qp/qs", "attenuation is for the elastic solver (solver.type = \"elastic\")");
  if (!any_q)
    for (const char* k : {"q_f_min", "q_f_max", "q_f_ref"})
      if (has(s, k)) r.problem(s.at(k).line, std::string("solver.") + k, "is for attenuation: give qp or qs in [medium] or [[layers]]");
  if (has(s, "q_f_min") && has(s, "q_f_max") && !(e.q_f_max > e.q_f_min))
    r.problem(s.at("q_f_max").line, "solver.q_f_max", fmt::format("= {:g} Hz: must exceed q_f_min = {:g} Hz", e.q_f_max, e.q_f_min));

  // Where sources and receivers may lie: the model's cell centres, x from x_min in whole cells
  // up to x_max, z from z_min (the acoustic solver with a free surface: z_min + dx/2, its p = 0
  // plane being z_min) likewise; with solver.accuracy the spacing is not known yet (the nominal
  // extents; the solver checks again).
  double x_hi = e.x_max, z_lo = e.z_min, z_hi = e.z_max;
  if (e.dx > 0 && e.x_max > e.x_min && e.z_max > e.z_min) {
    x_hi = e.x_min + std::floor((e.x_max - e.x_min) / e.dx + 1e-9) * e.dx;
    z_lo = e.z_min + (e.type == "acoustic" && e.free_surface ? 0.5 * e.dx : 0.0);
    z_hi = z_lo + std::floor((e.z_max - z_lo) / e.dx + 1e-9) * e.dx;
  }
  auto outside = [&](double x, double z) { return !(x >= e.x_min - 1e-9 && x <= x_hi + 1e-9 && z >= z_lo - 1e-9 && z <= z_hi + 1e-9); };
  const std::string extent = fmt::format("the model's cell centres, x in [{:g}, {:g}] m, z in [{:g}, {:g}] m (the absorbing layers are outside them)",
                                         e.x_min, x_hi, z_lo, z_hi);
  entries("sources", "sources[]", [&](const Values& v, const std::string& prefix, int line) {
    WaveSource src;
    src.type = v.count("type") ? v.at("type").text : "";
    src.x = num(v, "x"), src.z = num(v, "z"), src.f0 = num(v, "f0");
    src.t0 = has(v, "t0") ? num(v, "t0") : (src.f0 > 0 ? 1.5 / src.f0 : 0);
    src.amplitude = num(v, "amplitude", 1);
    src.mxx = num(v, "mxx"), src.mzz = num(v, "mzz"), src.mxz = num(v, "mxz");
    if (src.type == "moment" && src.mxx == 0 && src.mzz == 0 && src.mxz == 0)
      r.problem(line, prefix, "type = \"moment\" needs mxx, mzz or mxz");
    if (src.type != "moment" && (has(v, "mxx") || has(v, "mzz") || has(v, "mxz")))
      r.problem(line, prefix, fmt::format("type = \"{}\": mxx, mzz, mxz are for type = \"moment\"", src.type));
    if (!src.type.empty() && (src.type == "acoustic") != (e.type == "acoustic"))
      r.problem(v.at("type").line, prefix + ".type",
                fmt::format("= \"{}\": the {} solver takes {}", src.type, e.type,
                            e.type == "acoustic" ? "type = \"acoustic\" sources" : "explosive, force_x, force_z or moment sources"));
    if (has(v, "x") && has(v, "z") && outside(src.x, src.z))
      r.problem(line, prefix, fmt::format("at x = {:g} m, z = {:g} m lies outside the grid: {}", src.x, src.z, extent));
    e.sources.push_back(src);
  });
  if (e.sources.empty()) r.problem(0, "[[sources]]", "is missing: the experiment needs at least one source");

  const Values rc = table("receivers", true);
  if (has(rc, "x") && has(rc, "z")) {
    for (const auto& p : rc.at("x").points) e.receiver_x.push_back(p[0]);
    for (const auto& p : rc.at("z").points) e.receiver_z.push_back(p[0]);
    if (e.receiver_z.size() == 1) e.receiver_z.assign(e.receiver_x.size(), e.receiver_z[0]);
    if (e.receiver_z.size() != e.receiver_x.size())
      r.problem(rc.at("z").line, "receivers.z", fmt::format("has {} values for {} x: give one, or one per x", e.receiver_z.size(), e.receiver_x.size()));
    for (std::size_t j = 0; j < e.receiver_x.size() && j < e.receiver_z.size(); ++j)
      if (outside(e.receiver_x[j], e.receiver_z[j]))
        r.problem(rc.at("x").line, fmt::format("receivers[{}]", j),
                  fmt::format("at x = {:g} m, z = {:g} m lies outside the grid: {}", e.receiver_x[j], e.receiver_z[j], extent));
  }
  if (any_q && !e.sources.empty()) {
    const double f0 = e.sources.front().f0;
    const double lo = e.q_f_min > 0 ? e.q_f_min : f0 / 5, hi = e.q_f_max > 0 ? e.q_f_max : 3 * f0;
    if (!(hi > lo))
      r.problem(has(s, "q_f_min") ? s.at("q_f_min").line : s.at("q_f_max").line, has(s, "q_f_min") ? "solver.q_f_min" : "solver.q_f_max",
                fmt::format("gives the band [{:g}, {:g}] Hz (the other end defaults from the first source's f0 = {:g} Hz): needs q_f_min < q_f_max",
                            lo, hi, f0));
  }
  const Values rec = table("record", true);
  e.length = num(rec, "length");
  e.snapshot_interval = num(rec, "snapshot_interval");
  return e;
}

// The medium on the grid's cell centres (nx x nz, row-major), float32.
struct Medium {
  Grid2D grid;
  std::vector<float> vp, vs, rho;
  std::vector<float> c11, c13, c33, c55;  // VTI stiffness from a model file that has it
  std::vector<float> qp, qs;              // with attenuation
  std::vector<float> c15, c35;            // TTI couplings from a model file that has them
};

Medium build_medium(const WaveExperiment& e, bool acoustic_free_surface) {
  Medium m;
  Grid2D& g = m.grid;
  g.dx = g.dz = e.dx;
  g.x0 = e.x_min;
  // The acoustic solver's free surface is half a cell above its first row: that row sits at
  // z_min + dz/2, so that p = 0 falls on z_min.
  g.z0 = e.z_min + (acoustic_free_surface ? 0.5 * e.dx : 0.0);
  g.nx = static_cast<int>(std::floor((e.x_max - e.x_min) / e.dx + 1e-9)) + 1;
  g.nz = static_cast<int>(std::floor((e.z_max - g.z0) / e.dx + 1e-9)) + 1;
  const std::size_t n = g.size();
  m.vp.resize(n), m.vs.resize(n), m.rho.resize(n);
  if (!e.model_file.empty()) {
    const std::string step = fmt::format("/step_{}/", e.model_step);
    const Field vp = read_field(e.model_file, step + "vp"), vs = read_field(e.model_file, step + "vs"), rho = read_field(e.model_file, step + "rho");
    auto at = [](const Field& f, double x, double z) { return interpolate(f, x, z); };  // bilinear, clamped
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t c = g.index(k, i);
        m.vp[c] = static_cast<float>(at(vp, g.x(i), g.z(k)));
        m.vs[c] = static_cast<float>(at(vs, g.x(i), g.z(k)));
        m.rho[c] = static_cast<float>(at(rho, g.x(i), g.z(k)));
      }
    if (e.attenuation) m.qp.assign(n, static_cast<float>(e.qp)), m.qs.assign(n, static_cast<float>(e.qs));
    // An anisotropic unit's stiffness (rockphys.h5 writes c11, c13, c33, c55 then): VTI.
    if (h5_has(e.model_file, step + "c11")) {
      const bool tilt = h5_has(e.model_file, step + "c15");
      std::vector<float>* out[6] = {&m.c11, &m.c13, &m.c33, &m.c55, &m.c15, &m.c35};
      const char* names[6] = {"c11", "c13", "c33", "c55", "c15", "c35"};
      for (int q = 0; q < (tilt ? 6 : 4); ++q) {
        const Field f = read_field(e.model_file, step + names[q]);
        out[q]->resize(n);
        for (int k = 0; k < g.nz; ++k)
          for (int i = 0; i < g.nx; ++i) (*out[q])[g.index(k, i)] = static_cast<float>(at(f, g.x(i), g.z(k)));
      }
    }
    return m;
  }
  if (e.attenuation) m.qp.resize(n), m.qs.resize(n);
  for (int k = 0; k < g.nz; ++k) {
    WaveLayer l{kInf, e.vp, e.vs, e.rho, e.qp, e.qs};
    if (!e.layers.empty()) {
      l = e.layers.back();
      for (const WaveLayer& c : e.layers)
        if (g.z(k) < c.base) {
          l = c;
          break;
        }
    }
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t c = g.index(k, i);
      m.vp[c] = static_cast<float>(l.vp), m.vs[c] = static_cast<float>(l.vs), m.rho[c] = static_cast<float>(l.rho);
      if (e.attenuation) m.qp[c] = static_cast<float>(l.qp), m.qs[c] = static_cast<float>(l.qs);
    }
  }
  return m;
}

double available_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * size : 0.0;
}

}  // namespace

WaveExperiment load_wave(const std::string& path) {
  schema::Reader r(path, std::begin(kWave), std::end(kWave));
  WaveExperiment e = parse(path, r);
  if (!r.problems().empty()) {
    std::string msg;
    for (const std::string& p : r.problems()) msg += (msg.empty() ? "" : "\n") + p;
    throw InputError(msg);
  }
  return e;
}

std::string wave_reference_markdown() {
  return "# `fourd wave` experiment reference\n\n"
         "An experiment is a TOML file run by `fourd wave EXPERIMENT.toml --out DIR` (apps/wave.h): a medium,\n"
         "a grid, a solver, sources, receivers, a record length. Values with a unit are strings such as\n"
         "`\"5 m\"`, `\"15 Hz\"`, `\"2 s\"`; a bare number is SI. Unknown keys and tables are errors. This page\n"
         "is generated by `fourd wave --doc` from the schema in `apps/wave.cpp`.\n" +
         schema::markdown_tables(std::begin(kWave), std::end(kWave)) +
         "\n## Cross-checks\n\n"
         "- the medium in exactly one form: `[medium]` vp and rho, `[[layers]]` (top down), or `[medium] file`;\n"
         "  `vp / vs >= sqrt(4/3)` where vs > 0;\n"
         "- sources and receivers inside the grid; `type = \"acoustic\"` sources with the acoustic solver only;\n"
         "  `receivers.z` one value or one per x;\n"
         "- the elastic order 2, 4, 6 or 8; the acoustic solver 4th order with Taylor coefficients;\n"
         "- `solver.dt` at most the stable limit (the error names it, and the cell and velocity that set it).\n";
}

int run_wave(const WaveExperiment& experiment, const std::string& out_dir, std::ostream& log) {
  const auto t_start = std::chrono::steady_clock::now();
  WaveExperiment e = experiment;
  const bool acoustic = e.type == "acoustic";
  if (e.accuracy > 0) {
    // The slowest wave the run carries (vs where there is shear) and the longest path.
    double v_min = kInf, f0 = 0, distance = 0;
    if (!e.model_file.empty()) {
      const std::string step = fmt::format("/step_{}/", e.model_step);
      const Field vp = read_field(e.model_file, step + "vp"), vs = read_field(e.model_file, step + "vs");
      for (std::size_t c = 0; c < vp.data.size(); ++c) v_min = std::min(v_min, vs.data[c] > 0 ? vs.data[c] : vp.data[c]);
    } else if (e.layers.empty()) {
      v_min = e.vs > 0 ? e.vs : e.vp;
    } else {
      for (const WaveLayer& l : e.layers) v_min = std::min(v_min, l.vs > 0 ? l.vs : l.vp);
    }
    for (const WaveSource& src : e.sources) {
      f0 = std::max(f0, src.f0);
      for (std::size_t j = 0; j < e.receiver_x.size(); ++j) distance = std::max(distance, std::hypot(e.receiver_x[j] - src.x, e.receiver_z[j] - src.z));
    }
    std::vector<seismic::GridChoice> per_order;
    seismic::GridChoice g;
    try {
      g = seismic::choose_grid(e.accuracy, v_min, f0, std::max(distance, 1.0), &per_order);
    } catch (const InputError& err) {
      throw InputError(fmt::format("{}: solver.{}", e.path, err.what()));
    }
    // A whole number of cells across the domain: dx rounded down so that (x_max - x_min) / dx is whole.
    const double cells = std::ceil((e.x_max - e.x_min) / g.dx - 1e-9);
    e.dx = (e.x_max - e.x_min) / cells;
    e.order = g.order;
    log << fmt::format("fourd wave: accuracy {:g}: order {} at dx {:.4g} m, the cheapest whose predicted misfit ({:.3g}) meets it for {:.4g} m/s "
                       "over {:.4g} m (a {:g} Hz Ricker; the slowest wave along a grid axis, the worst direction)\n",
                       e.accuracy, g.order, e.dx, g.predicted, v_min, distance, f0);
    for (const seismic::GridChoice& c : per_order)
      log << fmt::format("  order {}: dx {:.4g} m, predicted {:.3g}, cost {:.3g} x the chosen\n", c.order, c.dx, c.predicted, c.cost / g.cost);
  }
  const Medium m = build_medium(e, acoustic && e.free_surface);
  const Grid2D& g = m.grid;
  // Memory: the fields and coefficients over the padded grid, plus the CPML strips.
  const int pad = e.cpml_width;
  const double cells = static_cast<double>(g.nx + 2 * pad + 8) * (g.nz + 2 * pad + 8);
  // The recording's samples at the given dt, or at 0.9 of the smallest CFL limit of the orders
  // (stencil sum at most 1.35, order 8) for the fastest vp.
  const double vp_top = *std::max_element(m.vp.begin(), m.vp.end());
  const double dt_estimate = e.dt > 0 ? e.dt : 0.9 * g.dx / (vp_top * std::sqrt(2.0) * 1.35);
  const double bytes = cells * 4.0 * (acoustic ? 6 : 11) + 4.0 * pad * 2 * (g.nx + g.nz + 4 * pad) * (acoustic ? 4 : 8) * 2 +
                       12.0 * e.receiver_x.size() * (e.length / dt_estimate + 1);
  const double limit = available_memory();
  log << fmt::format("fourd wave: {} solver, order {} ({}), {} x {} cells of {:g} m (+{} CPML cells), memory ~{:.3g} MB\n",
                     e.type, acoustic ? 4 : e.order, acoustic ? "taylor" : e.coefficients, g.nx, g.nz, g.dx, pad, bytes / 1e6);
  const seismic::ElasticModel em{g, m.vp, m.vs, m.rho, m.c11, m.c13, m.c33, m.c55, m.qp, m.qs, m.c15, m.c35};
  seismic::ShotOptions so;
  so.acoustic = acoustic, so.remove_time_dispersion = e.remove_time_dispersion;
  seismic::ElasticOptions& o = so.solver;
  o.t_max = e.length, o.order = e.order, o.coefficients = seismic::parse_fd_coefficients(e.coefficients);
  o.free_surface = e.free_surface, o.n_pml = e.cpml_width, o.pml_reflection = e.cpml_reflection, o.f_dominant = e.sources.front().f0;
  o.cpml_alpha = e.cpml_alpha == "linear"     ? seismic::ElasticOptions::CpmlAlpha::linear
                 : e.cpml_alpha == "constant" ? seismic::ElasticOptions::CpmlAlpha::constant
                                              : seismic::ElasticOptions::CpmlAlpha::automatic;
  o.sls_mechanisms = e.sls_mechanisms, o.q_f_min = e.q_f_min, o.q_f_max = e.q_f_max, o.q_f_ref = e.q_f_ref;
  if (e.attenuation) {
    const double f0 = e.sources.front().f0;
    const double lo = e.q_f_min > 0 ? e.q_f_min : f0 / 5, hi = e.q_f_max > 0 ? e.q_f_max : 3 * f0;
    const seismic::Sls sls = seismic::make_sls(e.sls_mechanisms, lo, hi);
    std::set<float> qs;  // the distinct Q values (a fit each)
    for (std::size_t c = 0; c < m.qp.size(); ++c) {
      qs.insert(m.qp[c]);
      if (m.vs[c] > 0) qs.insert(m.qs[c]);
    }
    double worst = 0;
    for (float q : qs) worst = std::max(worst, sls.max_q_error(q));
    log << fmt::format("  attenuation: {} standard linear solids over {:.3g}-{:.3g} Hz, velocities at {:.3g} Hz; Q within {:.3g} % of the "
                       "given over the band\n",
                       e.sls_mechanisms, lo, hi, e.q_f_ref > 0 ? e.q_f_ref : f0, 100 * worst);
  }
  // Sampling: the slowest wave at the top of the Ricker band, 2.5 f0 (|W(2.5 f0)| = 0.24 of its
  // peak), against the points per wavelength the order's coefficients need for 0.1 %.
  {
    double f_max = 0;
    for (const WaveSource& src : e.sources) f_max = std::max(f_max, 2.5 * src.f0);
    const seismic::Sampling sm = seismic::wave_sampling(em, so, f_max);
    log << fmt::format("  {:.3g} points per wavelength at {:.3g} m/s and {:.3g} Hz (2.5 f0); the order-{} {} scheme needs {:.3g} for 0.1 %\n",
                       sm.points_per_wavelength, sm.v_min, f_max, acoustic ? 4 : e.order, acoustic ? "taylor" : e.coefficients, sm.needed);
    if (sm.points_per_wavelength < sm.needed)
      log << fmt::format("  warning: the slowest waves are undersampled: expect grid dispersion (refine grid.dx to {:.3g} m, or raise the order)\n",
                         sm.v_min / f_max / sm.needed);
  }
  // A slow shear layer reaching the side or bottom absorbing layers under a fast rock can make
  // the CPML unstable (docs/seismic.md "Known limitation"): above a ratio of 5 (3 with a free
  // surface) the solver keeps the CPML's frequency shift constant and adds a sponge in the slow
  // cells of the layers (ElasticOptions::cpml_sponge; measured stable to a ratio of 33).
  const double above = seismic::cpml_constant_alpha_above(so.solver);
  if (const double ratio = seismic::cpml_shear_ratio(em, so); ratio > above) {
    if (e.cpml_alpha != "linear")
      log << fmt::format("  CPML: vp_max / vs = {:.3g} > {:g} over the cells at the absorbing layers: its frequency shift kept constant "
                         "(solver.cpml_alpha = \"{}\") and a sponge of {:.3g} 1/s at the outer edge in the layers' slow-shear cells, "
                         "stable under a slow shear layer\n", ratio, above, e.cpml_alpha, 3.14159265358979323846 * so.solver.f_dominant);
    if (ratio > 33 || e.cpml_alpha == "linear")
      log << fmt::format("  warning: vp_max / vs = {:.3g} at the absorbing layers{}: the CPML may grow an unstable mode of the slow layer "
                         "(docs/seismic.md); widen the model so the slow layer ends inside it, or watch the traces' late times\n",
                         ratio, e.cpml_alpha == "linear" ? " with cpml_alpha = \"linear\"" : ", beyond the 33 measured stable");
  }
  if (limit > 0 && bytes > 0.8 * limit)
    throw InputError(fmt::format("{}: the run needs about {:.3g} GB, more than 80 % of this machine's {:.3g} GB: coarsen grid.dx or shrink the grid",
                                 e.path, bytes / 1e9, limit / 1e9));
  const std::size_t nr = e.receiver_x.size();
  // The snapshot drawn as a PNG: the one with the largest RMS (the wavefield in full flight).
  std::vector<float> shown;
  double shown_rms = -1, shown_t = 0;
  auto keep = [&](const std::vector<float>& f, double t) {
    double s2 = 0;
    for (float v : f) s2 += static_cast<double>(v) * v;
    if (s2 > shown_rms) shown_rms = s2, shown = f, shown_t = t;
  };
  if (!acoustic && !m.c11.empty())
    log << (m.c15.empty() ? "  VTI: the model file's c11, c13, c33, c55\n" : "  TTI: the model file's c11, c13, c33, c55, c15, c35\n");
  o.dt = e.dt > 0 ? e.dt : seismic::default_shot_dt(em, so);
  const double dt = o.dt;
  int snapshot_every = 0, n_snap = 0;  // steps between snapshots (0: none), snapshots written
  if (e.snapshot_interval > 0) snapshot_every = std::max(1, static_cast<int>(std::lround(e.snapshot_interval / dt)));
  so.hook_every = snapshot_every;  // the solvers stop at every snapshot step (two steps per sweep otherwise)
  // The output opens once the solver has accepted the model and options (at its first step): a
  // refused run leaves nothing behind.
  const std::string h5 = (fs::path(out_dir) / "traces.h5").string();
  std::unique_ptr<H5Writer> writer;
  auto open_output = [&] {
    fs::create_directories(out_dir);
    writer = std::make_unique<H5Writer>(h5);
  };
  std::unique_ptr<Progress> prog;
  seismic::ShotRecord rec;
  try {
    rec = seismic::model_shot(em, so, e.sources, e.receiver_x, e.receiver_z, [&](long n, long total, double t, const seismic::ShotFields& fields) {
      if (!prog) {
        open_output();
        prog = std::make_unique<Progress>(acoustic ? std::string("wave: acoustic") : fmt::format("wave: elastic order {}", e.order), total);
      }
      prog->update(n);
      if (snapshot_every > 0 && n % snapshot_every == 0) {
        const auto f = fields();
        for (const auto& [name, s] : f) writer->write(fmt::format("/snapshots/{}/{}", name, n_snap), s);
        ++n_snap;
        keep(f.front().second.data, t);
      }
    });
  } catch (const InputError& err) {
    throw InputError(fmt::format("{}: {}", e.path, err.what()));
  }
  if (prog) prog->done();
  if (!writer) open_output();
  const int n_samples = rec.n_samples;
  const long n_steps = rec.n_steps;
  const auto& traces = rec.traces;
  // Traces: n_receivers x n_samples, sample n at t = n dt.
  for (const auto& [name, data] : traces) {
    const std::string path = "/" + name;
    writer->write_array(path, data, nr, static_cast<std::size_t>(n_samples), name == "p" ? "Pa" : "m/s");
    writer->number_attribute(path, "dt", dt);
    writer->number_attribute(path, "t0", 0.0);
  }
  writer->write_array("/receiver_x", e.receiver_x, nr, 0, "m");
  writer->write_array("/receiver_z", e.receiver_z, nr, 0, "m");
  writer->attribute("/", "solver", fmt::format("{} order {} {}", e.type, acoustic ? 4 : e.order, acoustic ? "taylor" : e.coefficients));
  writer->number_attribute("/", "dt", dt);
  if (n_snap > 0) writer->number_attribute("/snapshots", "interval", snapshot_every * dt);
  writer->commit();
  log << fmt::format("  dt {:.4g} ms ({}), {} steps, {} receivers x {} samples, time dispersion {} -> {}\n", dt * 1e3,
                     e.dt > 0 ? "given" : "0.9 of the stable limit, in whole microseconds", n_steps, nr, n_samples,
                     e.remove_time_dispersion ? fmt::format("removed (band 0-{:.3g} Hz)", rec.band) : "kept", h5);
  // SEG-Y per component: traces along x at the receivers' spacing when regular (else index).
  for (const auto& [name, data] : traces) {
    Grid2D tg;
    tg.vertical = VerticalAxis::time;
    tg.nx = static_cast<int>(nr), tg.nz = n_samples, tg.dz = dt, tg.z0 = 0;
    tg.x0 = nr ? e.receiver_x[0] : 0, tg.dx = 1;
    if (nr > 1) {
      const double step = (e.receiver_x.back() - e.receiver_x.front()) / (nr - 1);
      bool regular = step > 0;
      for (std::size_t j = 0; j < nr && regular; ++j) regular = std::abs(e.receiver_x[j] - (e.receiver_x[0] + j * step)) < 1e-6 * std::max(1.0, step);
      if (regular) tg.dx = step;
    }
    Section s(tg, name == "p" ? "Pa" : "m/s");
    for (std::size_t j = 0; j < nr; ++j)
      for (int n = 0; n < n_samples; ++n) s(n, static_cast<int>(j)) = data[j * n_samples + n];
    const std::string sgy = (fs::path(out_dir) / ("traces_" + name + ".sgy")).string();
    // SEG-Y stores whole microseconds; a dt that is not one is left to traces.h5.
    if (std::abs(dt * 1e6 - std::round(dt * 1e6)) < 1e-6) {
      seismic::write_segy(sgy, s);
      log << "  " << sgy << "\n";
    } else if (&name == &traces.front().first) {
      log << fmt::format("  no SEG-Y: dt = {:.6g} us is not a whole number of microseconds (give solver.dt, e.g. \"{:.0f} us\")\n", dt * 1e6,
                         std::floor(dt * 1e6));
    }
  }
  if (n_snap > 0) {
    render::ImageOptions io;
    io.diverging = true;
    const std::string png = (fs::path(out_dir) / "snapshot.png").string();
    Grid2D sg = g;
    if (!acoustic) sg.z0 += 0.5 * g.dz;
    Field f(sg, acoustic ? "Pa" : "m/s");
    for (std::size_t c = 0; c < f.data.size(); ++c) f.data[c] = shown[c];
    io.title = fmt::format("{} at t = {:.3g} s (the snapshot of largest RMS)", acoustic ? "p" : "vz", shown_t);
    io.colorbar_label = acoustic ? "p (Pa)" : "vz (m/s)";
    render::field_png(png, f, io);
    log << "  " << png << "\n";
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  log << fmt::format("  {:.3g} s, {:.3g} Mcell-steps/s\n", secs, static_cast<double>(g.nx) * g.nz * n_steps / secs / 1e6);
  return 0;
}

}  // namespace fourd::apps
