#include "apps/pipeline.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/compare.h"
#include "apps/estimate.h"
#include "apps/geomech_inputs.h"
#include "apps/manifest.h"
#include "apps/model_builder.h"
#include "apps/regime.h"
#include "apps/render.h"
#include "apps/report.h"
#include "apps/shots.h"
#include "core/error.h"
#include "core/h5io.h"
#include "core/hash.h"
#include "core/interp.h"
#include "core/progress.h"
#include "geomech/engine.h"
#include "geomech/vtu.h"
#include "apps/particles_velocity.h"
#include "rockphys/velocity_builder.h"
#include "seismic/convolution.h"
#include "seismic/exploding_reflector.h"
#include "seismic/resample.h"
#include "seismic/segy.h"
#include "seismic/attributes.h"
#include "seismic/avo.h"
#include "seismic/timeshift.h"
#include "seismic/vertical_traveltime.h"

namespace fs = std::filesystem;

namespace fourd::apps {
namespace {

using Clock = std::chrono::steady_clock;

struct Context {
  const scene::Scene& s;
  std::string dir;
  bool verbose;
  RunResult result;
  std::optional<geomech::GeomechState> geo;
  std::optional<std::vector<rockphys::ElasticModel>> models;
  std::optional<std::vector<Section>> sections;
  std::optional<std::vector<Field>> timeshift, timeshift_true;  // index k-1 for step k
  std::optional<std::vector<Field>> quality, timestrain;         // index k-1 for step k
  std::optional<std::vector<Field>> nrms, predictability;        // index k-1 for step k
  std::optional<std::vector<std::pair<Profile, Profile>>> avo;   // (R0, G) per step k, from 0
  std::string file(const std::string& name) const { return (fs::path(dir) / name).string(); }
  std::set<std::string> produced;  // file names the stages of this run vouch for (manifests)
  std::size_t n_steps() const { return s.schedule.size() + 1; }
};

std::string step_group(std::size_t k) { return fmt::format("/step_{}", k); }

void say(const Context& c, const std::string& line) {
  if (!c.verbose) return;
  fmt::print("{}\n", line);
  std::fflush(stdout);  // keep the stage lines in order with the progress lines on stderr
}

// Runs, reuses or skips one stage, records and prints the decision. `files`: the names (in the
// output directory) the stage must produce; run() may return more it wrote. Reuse needs the
// stage's manifest to vouch for every file (apps/manifest.h). On reuse the stage produces
// `files` only (a file its manifest lists beyond them, e.g. a SEG-Y since turned off, is left
// to remove_foreign_outputs), unless `listed_by_run` (the render stage, whose figures are
// known only once it has run): then every file its manifest lists.
template <typename Run>
void stage(Context& c, const std::string& name, const std::string& hash, const std::vector<std::string>& files,
           bool needed, const std::string& skip_why, Run run, bool listed_by_run = false) {
  StageReport rep;
  rep.name = name;
  const auto t0 = Clock::now();
  if (!needed) {
    rep.status = "skipped";
    rep.why = skip_why;
    remove_manifest(c.dir, name);
  } else {
    const std::string problem = reuse_problem(c.dir, name, hash, files);
    if (problem.empty()) {
      rep.status = "reused";
      rep.why = fmt::format("inputs unchanged (hash {}), {} files verified", hash, read_manifest(c.dir, name)->files.size());
    } else {
      rep.status = "ran";
      rep.why = problem;
      remove_manifest(c.dir, name);
      for (const std::string& f : files) fs::remove(c.file(f));  // the run must write each anew
      std::vector<std::string> written = files;
      for (const std::string& extra : run())
        if (std::find(written.begin(), written.end(), extra) == written.end()) written.push_back(extra);
      write_manifest(c.dir, name, hash, written);
    }
    const std::optional<Manifest> m = read_manifest(c.dir, name);
    if (!m) throw InputError(fmt::format("{}: the {} stage's manifest cannot be read back", c.dir, name));
    if (rep.status == "ran" || listed_by_run)
      for (const ManifestEntry& e : m->files) c.produced.insert(e.name);
    else
    {
      c.produced.insert(files.begin(), files.end());
      // The manifest keeps vouching only for what this scene produces (a SEG-Y since turned off
      // is removed as foreign and must not be missed on the next run).
      if (m->files.size() > files.size()) restrict_manifest(c.dir, name, files);
    }
  }
  rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  say(c, fmt::format("  {:<11} {:<7} {:>7.2f} s  {}", rep.name, rep.status, rep.seconds, rep.why));
  c.result.stages.push_back(rep);
}

std::function<void(long, long)> progress_callback(Progress& p) {
  return [&p](long done, long total) {
    (void)total;
    p.update(done);
  };
}

// ---------------------------------------------------------------- geomech
void write_mesh_data(H5Writer& w, const geomech::MeshData& md) {
  const geomech::TriMesh& m = md.mesh;
  std::vector<double> nodes;
  for (const auto& p : m.nodes) nodes.insert(nodes.end(), {p[0], p[1]});
  std::vector<int> tris;
  for (const auto& t : m.triangles) tris.insert(tris.end(), {t[0], t[1], t[2]});
  w.write_array("/mesh/nodes", nodes, m.nodes.size(), 2, "m");
  w.write_array("/mesh/triangles", tris, m.triangles.size(), 3, "index");
  w.write_array("/mesh/material", m.material, m.triangles.size(), 0, "index");
  w.write_array("/mesh/compartment", m.compartment, m.triangles.size(), 0, "index");
  std::string names;
  for (const auto& n : md.material_names) names += (names.empty() ? "" : ",") + n;
  w.attribute("/mesh/material", "names", names);
  for (std::size_t k = 0; k < md.steps.size(); ++k) {
    const geomech::MeshStep& ms = md.steps[k];
    const std::string g = step_group(k);
    w.write_array(g + "/node_ux", ms.node_ux, ms.node_ux.size(), 0, "m");
    w.write_array(g + "/node_uz", ms.node_uz, ms.node_uz.size(), 0, "m");
    w.write_array(g + "/cluster_sxx", ms.cluster_sxx, ms.cluster_sxx.size(), 0, "Pa");
    w.write_array(g + "/cluster_szz", ms.cluster_szz, ms.cluster_szz.size(), 0, "Pa");
    w.write_array(g + "/cluster_sxz", ms.cluster_sxz, ms.cluster_sxz.size(), 0, "Pa");
    if (!ms.cluster_failure.empty())
      w.write_array(g + "/cluster_failure", ms.cluster_failure, ms.cluster_failure.size(), 0, "0 intact, 1 tensile, 2 shear");
  }
}

std::vector<std::string> write_vtu_files(const Context& c, const geomech::MeshData& md) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < md.steps.size(); ++k) {
    const geomech::MeshStep& ms = md.steps[k];
    std::vector<double> u;
    for (std::size_t i = 0; i < ms.node_ux.size(); ++i) u.insert(u.end(), {ms.node_ux[i], ms.node_uz[i]});
    names.push_back(fmt::format("mesh_step_{}.vtu", k));
    geomech::write_vtu(c.file(names.back()), md.mesh, {{"displacement", 2, u}},
                       {{"sxx", 1, ms.cluster_sxx}, {"szz", 1, ms.cluster_szz}, {"sxz", 1, ms.cluster_sxz}});
  }
  return names;
}

// The particle engine's disks and contacts per step for ParaView (formats.md).
std::vector<std::string> write_vtp_files(const Context& c, const geomech::ParticleData& pd) {
  std::vector<std::string> names;
  std::vector<geomech::Point2> centres;
  for (std::size_t p = 0; p < pd.x.size(); ++p) centres.push_back({pd.x[p], pd.z[p]});
  auto as_double = [](const std::vector<int>& v) { return std::vector<double>(v.begin(), v.end()); };
  for (std::size_t k = 0; k < pd.steps.size(); ++k) {
    const geomech::ParticleData::Step& ps = pd.steps[k];
    std::vector<double> u;
    u.reserve(2 * ps.ux.size());
    for (std::size_t p = 0; p < ps.ux.size(); ++p) u.insert(u.end(), {ps.ux[p], ps.uz[p]});
    names.push_back(fmt::format("particles_step_{}.vtp", k));
    geomech::write_vtp(c.file(names.back()), centres,
                       {{"radius", 1, pd.radius},
                        {"displacement", 2, u},
                        {"material", 1, as_double(pd.material)},
                        {"compartment", 1, as_double(pd.compartment)},
                        {"fault", 1, as_double(pd.fault)}},
                       {}, {});
    std::vector<std::array<std::uint32_t, 2>> lines;
    lines.reserve(ps.i.size());
    for (std::size_t q = 0; q < ps.i.size(); ++q) lines.push_back({ps.i[q], ps.j[q]});
    names.push_back(fmt::format("contacts_step_{}.vtp", k));
    geomech::write_vtp(c.file(names.back()), centres, {{"displacement", 2, u}}, lines,
                       {{"normal_force", 1, ps.fn},
                        {"shear_force", 1, ps.fs},
                        {"bond", 1, std::vector<double>(ps.bond.begin(), ps.bond.end())}});
  }
  return names;
}

std::vector<std::string> run_geomech(Context& c, const std::string& hash) {
  const scene::Scene& s = c.s;
  const geomech::GeomechInputs in = engine_inputs(s);
  Progress prog(fmt::format("geomech: {} engine", s.geomech.engine), 1, c.verbose);
  c.geo = geomech::run_engine(s.geomech.engine, in, [&prog](long done, long total) {
    prog.set_total(total);
    prog.update(done);
  });
  prog.done();
  if (c.geo->mesh)
    for (const auto& line : c.geo->mesh->log) say(c, "    " + line);

  H5Writer w(c.file("geomech.h5"));
  w.root_attribute("input_hash", hash);
  w.root_attribute("engine", s.geomech.engine);
  w.root_attribute("biot", fmt::format("{:.17g}", c.geo->biot));
  Field region(c.geo->grid, "1");
  for (std::size_t n = 0; n < region.data.size(); ++n) region.data[n] = c.geo->region[n];
  w.write("/region", region);
  if (!c.geo->biot_field.data.empty()) w.write("/biot", c.geo->biot_field);
  for (std::size_t k = 0; k < c.geo->steps.size(); ++k) {
    const auto& st = c.geo->steps[k];
    const std::string g = step_group(k);
    w.root_attribute(fmt::format("dp_step_{}", k), fmt::format("{:.17g}", st.dp));
    if (st.sw) w.root_attribute(fmt::format("sw_step_{}", k), fmt::format("{:.17g}", *st.sw));
    w.write(g + "/ux", st.ux);
    w.write(g + "/uz", st.uz);
    w.write(g + "/sxx", st.sxx);
    w.write(g + "/szz", st.szz);
    w.write(g + "/sxz", st.sxz);
    w.write(g + "/syy", st.syy);
    w.write(g + "/pp", st.pp);
    w.write(g + "/exx", st.exx);
    w.write(g + "/ezz", st.ezz);
    w.write(g + "/exz", st.exz);
    w.write(g + "/surface_uz", st.surface_uz);
    w.write(g + "/compaction", st.compaction);
    w.write(g + "/reservoir_top_uz", st.reservoir_top_uz);
    if (!st.crack_density.data.empty()) {
      w.write(g + "/crack_density", st.crack_density);
      w.write_array(g + "/cracks", st.cracks, st.cracks.size() / 6, 6, "x m, z m, normal angle rad, mode 1 tensile / 2 shear, step, length m");
      if (!st.crack_orientation.data.empty()) w.write(g + "/crack_orientation", st.crack_orientation);
      if (!st.crack_orientation_sin.data.empty()) w.write(g + "/crack_orientation_sin", st.crack_orientation_sin);
    }
  }
  for (const auto& f : c.geo->faults) {
    const std::string g = "/faults/" + f.name;
    w.write_array(g + "/x", f.x, f.x.size(), 0, "m");
    w.write_array(g + "/z", f.z, f.z.size(), 0, "m");
    std::vector<double> r;
    for (const auto& step : f.rsd) r.insert(r.end(), step.begin(), step.end());
    w.write_array(g + "/rsd", r, f.rsd.size(), f.x.size(), "m");
  }
  std::vector<std::string> vtu;
  if (c.geo->mesh) {
    write_mesh_data(w, *c.geo->mesh);
    vtu = write_vtu_files(c, *c.geo->mesh);
  }
  if (c.geo->particles) {
    // the disks and their contacts per step (state.h ParticleData): for the .vtp files and for
    // rockphys's dem_contacts stress model when the geomech stage is reused
    const geomech::ParticleData& pd = *c.geo->particles;
    auto doubles = [](const auto& v) { return std::vector<double>(v.begin(), v.end()); };
    w.write_array("/particles/x", pd.x, pd.x.size(), 0, "m");
    w.write_array("/particles/z", pd.z, pd.z.size(), 0, "m");
    w.write_array("/particles/radius", pd.radius, pd.radius.size(), 0, "m");
    w.write_array("/particles/material", doubles(pd.material), pd.material.size(), 0, "index of the scene's materials");
    w.write_array("/particles/compartment", doubles(pd.compartment), pd.compartment.size(), 0, "-1 outside");
    w.write_array("/particles/fault", doubles(pd.fault), pd.fault.size(), 0, "-1 none");
    for (std::size_t k = 0; k < pd.steps.size(); ++k) {
      const geomech::ParticleData::Step& ps = pd.steps[k];
      const std::string g = fmt::format("/particles/step_{}", k);
      w.write_array(g + "/ux", ps.ux, ps.ux.size(), 0, "m");
      w.write_array(g + "/uz", ps.uz, ps.uz.size(), 0, "m");
      std::vector<double> contacts;
      contacts.reserve(5 * ps.i.size());
      for (std::size_t q = 0; q < ps.i.size(); ++q)
        contacts.insert(contacts.end(), {static_cast<double>(ps.i[q]), static_cast<double>(ps.j[q]), ps.fn[q], ps.fs[q],
                                         static_cast<double>(ps.bond[q])});
      w.write_array(g + "/contacts", contacts, ps.i.size(), 5, "i, j, normal force N/m (compression +), shear force N/m, bond kind");
    }
    const std::vector<std::string> vtp = write_vtp_files(c, pd);
    vtu.insert(vtu.end(), vtp.begin(), vtp.end());
  }
  w.commit();
  return vtu;
}

void load_geomech(Context& c) {
  if (c.geo) return;
  const std::string f = c.file("geomech.h5");
  geomech::GeomechState st;
  const Field region = read_field(f, "/region");
  st.grid = region.grid;
  for (double v : region.data) st.region.push_back(static_cast<std::uint8_t>(v));
  st.biot = std::stod(read_root_attribute(f, "biot"));
  if (h5_has(f, "/biot")) st.biot_field = read_field(f, "/biot");
  for (std::size_t k = 0; k < c.n_steps(); ++k) {
    const std::string g = step_group(k);
    geomech::StepState s;
    s.dp = std::stod(read_root_attribute(f, fmt::format("dp_step_{}", k)));
    const std::string sw = read_root_attribute(f, fmt::format("sw_step_{}", k));
    if (!sw.empty()) s.sw = std::stod(sw);
    s.ux = read_field(f, g + "/ux");
    s.uz = read_field(f, g + "/uz");
    s.sxx = read_field(f, g + "/sxx");
    s.szz = read_field(f, g + "/szz");
    s.sxz = read_field(f, g + "/sxz");
    s.syy = read_field(f, g + "/syy");
    s.pp = read_field(f, g + "/pp");
    s.exx = read_field(f, g + "/exx");
    s.ezz = read_field(f, g + "/ezz");
    s.exz = read_field(f, g + "/exz");
    s.surface_uz = read_profile(f, g + "/surface_uz");
    s.compaction = read_profile(f, g + "/compaction");
    s.reservoir_top_uz = read_profile(f, g + "/reservoir_top_uz");
    if (h5_has(f, g + "/crack_density")) {
      s.crack_density = read_field(f, g + "/crack_density");
      if (h5_has(f, g + "/cracks")) s.cracks = read_array(f, g + "/cracks");
      if (h5_has(f, g + "/crack_orientation")) s.crack_orientation = read_field(f, g + "/crack_orientation");
      if (h5_has(f, g + "/crack_orientation_sin")) s.crack_orientation_sin = read_field(f, g + "/crack_orientation_sin");
    }
    st.steps.push_back(std::move(s));
  }
  for (const auto& fault : c.s.faults) {
    const std::string g = "/faults/" + fault.name;
    if (!h5_has(f, g + "/rsd")) continue;
    geomech::FaultProfile p;
    p.name = fault.name;
    p.x = read_array(f, g + "/x");
    p.z = read_array(f, g + "/z");
    std::size_t rows = 0, cols = 0;
    const std::vector<double> r = read_array(f, g + "/rsd", &rows, &cols);
    for (std::size_t k = 0; k < rows; ++k) p.rsd.emplace_back(r.begin() + k * cols, r.begin() + (k + 1) * cols);
    st.faults.push_back(std::move(p));
  }
  if (h5_has(f, "/mesh") && h5_has(f, "/mesh/nodes")) {
    geomech::MeshData md;
    std::size_t rows = 0, cols = 0;
    const std::vector<double> nodes = read_array(f, "/mesh/nodes", &rows, &cols);
    for (std::size_t i = 0; i < rows; ++i) md.mesh.nodes.push_back({nodes[2 * i], nodes[2 * i + 1]});
    const std::vector<int> tris = read_int_array(f, "/mesh/triangles", &rows, &cols);
    for (std::size_t t = 0; t < rows; ++t) md.mesh.triangles.push_back({tris[3 * t], tris[3 * t + 1], tris[3 * t + 2]});
    md.mesh.material = read_int_array(f, "/mesh/material");
    md.mesh.compartment = read_int_array(f, "/mesh/compartment");
    md.quality = geomech::mesh_quality(md.mesh);
    const std::string names = read_dataset_attribute(f, "/mesh/material", "names");
    for (std::size_t a = 0; a <= names.size();) {
      const std::size_t b = std::min(names.find(',', a), names.size());
      md.material_names.push_back(names.substr(a, b - a));
      a = b + 1;
    }
    for (std::size_t k = 0; k < c.n_steps(); ++k) {
      const std::string g = step_group(k);
      md.steps.push_back({read_array(f, g + "/node_ux"), read_array(f, g + "/node_uz"), read_array(f, g + "/cluster_sxx"),
                          read_array(f, g + "/cluster_szz"), read_array(f, g + "/cluster_sxz"),
                          h5_has(f, g + "/cluster_failure") ? read_array(f, g + "/cluster_failure") : std::vector<double>{}});
    }
    st.mesh = std::move(md);
  }
  if (h5_has(f, "/particles") && h5_has(f, "/particles/x")) {
    geomech::ParticleData pd;
    auto ints = [](const std::vector<double>& v) {
      std::vector<int> o;
      for (double d : v) o.push_back(static_cast<int>(d));
      return o;
    };
    pd.x = read_array(f, "/particles/x");
    pd.z = read_array(f, "/particles/z");
    pd.radius = read_array(f, "/particles/radius");
    pd.material = ints(read_array(f, "/particles/material"));
    pd.compartment = ints(read_array(f, "/particles/compartment"));
    pd.fault = ints(read_array(f, "/particles/fault"));
    for (std::size_t k = 0; h5_has(f, fmt::format("/particles/step_{}/ux", k)); ++k) {
      const std::string g = fmt::format("/particles/step_{}", k);
      geomech::ParticleData::Step ps;
      ps.ux = read_array(f, g + "/ux");
      ps.uz = read_array(f, g + "/uz");
      std::size_t rows = 0, cols = 0;
      const std::vector<double> a = read_array(f, g + "/contacts", &rows, &cols);
      for (std::size_t q = 0; q < rows && cols == 5; ++q) {
        ps.i.push_back(static_cast<std::uint32_t>(a[5 * q]));
        ps.j.push_back(static_cast<std::uint32_t>(a[5 * q + 1]));
        ps.fn.push_back(a[5 * q + 2]);
        ps.fs.push_back(a[5 * q + 3]);
        ps.bond.push_back(static_cast<std::uint8_t>(a[5 * q + 4]));
      }
      pd.steps.push_back(std::move(ps));
    }
    st.particles = std::move(pd);
  }
  c.geo = std::move(st);
}

// ---------------------------------------------------------------- rockphys
void run_rockphys(Context& c, const std::string& hash) {
  load_geomech(c);
  const MaterialMap mats = map_materials(c.s, seismic_grid(c.s));
  const rockphys::BaseModel base = base_model(mats);
  bool dem_contacts = false;
  for (const auto& u : base.units) dem_contacts = dem_contacts || u.stress == rockphys::StressModel::dem_contacts;
  if (dem_contacts && c.geo->particles) {
    // the grains' elasticity per scene material (the engine's disk material index): K_min, G_min
    std::vector<GrainElasticity> grains;
    for (const auto& [name, m] : c.s.materials) {
      const double K = m.K_min, G = m.G_min;
      grains.push_back({G, G > 0 && K > 0 ? (3 * K - 2 * G) / (2 * (3 * K + G)) : 0.0});
    }
    fill_dem_contact_stiffness(*c.geo, grains);
  }
  Progress prog("rockphys: velocity models", static_cast<long>(c.s.schedule.size()) * base.grid.nz, c.verbose);
  c.models = rockphys::build_velocity_models(base, *c.geo, progress_callback(prog));
  prog.done();
  H5Writer w(c.file("rockphys.h5"));
  w.root_attribute("input_hash", hash);
  for (std::size_t k = 0; k < c.models->size(); ++k) {
    const std::string g = step_group(k);
    w.write(g + "/vp", (*c.models)[k].vp);
    w.write(g + "/vs", (*c.models)[k].vs);
    w.write(g + "/rho", (*c.models)[k].rho);
    if (!(*c.models)[k].c33.data.empty()) {  // anisotropic units (Hudson cracks)
      w.write(g + "/c11", (*c.models)[k].c11);
      w.write(g + "/c13", (*c.models)[k].c13);
      w.write(g + "/c33", (*c.models)[k].c33);
      w.write(g + "/c55", (*c.models)[k].c55);
      // Tilted crack sets (crack_normal = "cracks" with cracks whose axes are not x and z).
      const auto& m = (*c.models)[k];
      const auto nonzero = [](const Field& f) { return std::any_of(f.data.begin(), f.data.end(), [](double v) { return v != 0; }); };
      if (nonzero(m.c15) || nonzero(m.c35)) {
        w.write(g + "/c15", m.c15);
        w.write(g + "/c35", m.c35);
      }
    }
  }
  // With an engine's cracks and a unit that feels them: the models without the crack change,
  // for the report's "with and without cracks" (vp_no_cracks).
  bool cracked = false, feels = false;
  for (const auto& st : c.geo->steps) cracked = cracked || !st.crack_density.data.empty();
  for (const auto& u : base.units) feels = feels || u.crack != rockphys::CrackModel::none;
  if (cracked && feels) {
    geomech::GeomechState no = *c.geo;
    for (auto& st : no.steps) st.crack_density = Field(), st.crack_orientation = Field(), st.crack_orientation_sin = Field();
    const std::vector<rockphys::ElasticModel> nc = rockphys::build_velocity_models(base, no);
    for (std::size_t k = 1; k < nc.size(); ++k) w.write(step_group(k) + "/vp_no_cracks", nc[k].vp);
    say(c, "  rockphys: the models also without the cracks' change (vp_no_cracks), for the report");
  }
  w.commit();
}

void load_rockphys(Context& c) {
  if (c.models) return;
  const std::string f = c.file("rockphys.h5");
  std::vector<rockphys::ElasticModel> m;
  for (std::size_t k = 0; k < c.n_steps(); ++k) {
    const std::string g = step_group(k);
    rockphys::ElasticModel e{read_field(f, g + "/vp"), read_field(f, g + "/vs"), read_field(f, g + "/rho"), {}, {}, {}, {}, {}, {}};
    if (h5_has(f, g + "/c33")) {
      e.c11 = read_field(f, g + "/c11");
      e.c13 = read_field(f, g + "/c13");
      e.c33 = read_field(f, g + "/c33");
      e.c55 = read_field(f, g + "/c55");
    }
    if (h5_has(f, g + "/c15")) {
      e.c15 = read_field(f, g + "/c15");
      e.c35 = read_field(f, g + "/c35");
    }
    m.push_back(std::move(e));
  }
  c.models = std::move(m);
}

// ---------------------------------------------------------------- seismic
std::string segy_name(const std::string& what, std::size_t k) { return fmt::format("{}_step_{}.sgy", what, k); }

// The datum static of step k per trace (s), a(x) = 2 u (1 / v_top - [1 / water.velocity]), for
// scenes whose models end at the seabed or the ground (water.depth = 0): the monitor model has
// the surface rock filling the subsidence u between z = 0 and the displaced surface
// (velocity_builder.h), so its times include 2 u / v_top that the datum replaces by nothing
// (ground: the receivers moved down with it) or by the water's 2 u / v_w (sea_level). Fixed:
// none. The datum-corrected monitor is m(t + a), its true shift dt - a. With a water column in
// the models (water.cells > 0) the sea fills the subsidence there, and there is no static.
std::vector<double> datum_static(const Context& c, std::size_t k, const Grid2D& section) {
  std::vector<double> a(section.nx, 0.0);
  if (k == 0 || c.s.survey.datum == "fixed" || c.s.water.cells > 0) return a;
  if (!c.geo) throw NumericalError("datum_static: the geomech state is not loaded (a pipeline ordering error)");
  const Profile& su = c.geo->steps[k].surface_uz;
  const Field& vp = (*c.models)[k].vp;
  for (int j = 0; j < section.nx; ++j) {
    const double x = section.x(j);
    const double f = std::clamp((x - su.x0) / su.dx, 0.0, static_cast<double>(su.values.size() - 1));
    const std::size_t i0 = std::min(static_cast<std::size_t>(f), su.values.size() - 1), i1 = std::min(i0 + 1, su.values.size() - 1);
    const double u = (1 - (f - i0)) * su.values[i0] + (f - i0) * su.values[i1];
    const int col = std::clamp(static_cast<int>(std::lround((x - vp.grid.x0) / vp.grid.dx)), 0, vp.grid.nx - 1);
    a[j] = 2 * u / vp(0, col) - (c.s.survey.datum == "sea_level" ? 2 * u / c.s.water.velocity : 0.0);
  }
  return a;
}

// With water.seabed_reflection = false: the depth down to which interfaces are muted, one
// seismic cell below the deepest seabed of any step (its reflectivity spreads over the two
// cells around it as it moves, velocity_builder.h); -inf otherwise.
double seabed_mute_depth(const Context& c) {
  if (c.s.water.cells == 0 || c.s.water.seabed_reflection) return -std::numeric_limits<double>::infinity();
  if (!c.geo) throw NumericalError("seabed_mute_depth: the geomech state is not loaded (a pipeline ordering error)");
  double u_max = 0;
  for (const auto& st : c.geo->steps)
    for (double u : st.surface_uz.values)
      if (std::isfinite(u)) u_max = std::max(u_max, u);
  const double dz = c.s.seismic_grid.dx;
  return (std::ceil(u_max / dz) + 1) * dz + 1e-9 * dz;
}

// The monitor section moved to the datum: each trace resampled at t + a(x) (windowed sinc).
void apply_datum_static(Section& s, const std::vector<double>& a) {
  const seismic::SincInterpolator interp;
  const Grid2D& g = s.grid;
  std::vector<float> col(g.nz);
  for (int j = 0; j < g.nx; ++j) {
    if (a[j] == 0.0) continue;
    for (int i = 0; i < g.nz; ++i) col[i] = s(i, j);
    for (int i = 0; i < g.nz; ++i) s(i, j) = static_cast<float>(interp.value(col.data(), g.nz, i + a[j] / g.dz));
  }
}

std::string angle_name(double theta) { return fmt::format("angle_{:g}", std::round(theta * 180.0 / 3.14159265358979323846 * 1e3) / 1e3); }

seismic::ConvolutionSurvey convolution_survey(const scene::Scene& s) {
  seismic::ConvolutionSurvey cs;
  cs.f_peak = s.survey.f_peak;
  cs.trace_spacing = s.survey.trace_spacing;
  cs.record_length = s.survey.record_length;
  cs.sample_interval = s.survey.sample_interval;
  cs.reflectivity = seismic::parse_reflectivity_model(s.survey.reflectivity, s.path + " survey.reflectivity");
  return cs;
}

seismic::ConvolutionSurvey convolution_survey(const Context& c) {
  seismic::ConvolutionSurvey cs = convolution_survey(c.s);
  cs.mute_depth = seabed_mute_depth(c);
  return cs;
}

// The angle stacks, by convolution whatever the survey method (seismic/convolution.h).
void write_angle_stacks(Context& c, H5Writer& w) {
  const seismic::ConvolutionSurvey cs = convolution_survey(c);
  for (std::size_t k = 0; k < c.models->size(); ++k) {
    const auto& m = (*c.models)[k];
    for (double a : c.s.survey.angles) {
      Section st = seismic::convolutional_section(m.vp.grid, m.vp.data, m.vs.data, m.rho.data, cs, a);
      apply_datum_static(st, datum_static(c, k, st.grid));
      w.write(step_group(k) + "/" + angle_name(a), st);
      if (c.s.outputs.segy) seismic::write_segy(c.file(segy_name(angle_name(a), k)), st);
    }
  }
}

std::string shots_segy_name(const std::string& component, std::size_t k) { return segy_name("shots_" + component, k); }

// The shots survey (apps/shots.h): /step_<k>/shots/<component> (traces x samples, shot-major)
// with the positions per trace, and one SEG-Y per component and step.
void write_shots(Context& c, H5Writer& w) {
  if (c.s.survey.type != "shots") return;
  Progress prog("seismic: shot gathers", 1, c.verbose);
  const ShotGathers g = model_shot_gathers(c.s, *c.models, [&prog](long done, long total) {
    prog.set_total(total);
    prog.update(done);
  });
  prog.done();
  say(c, fmt::format("  seismic: {} shots x {} receivers for each of {} models, {} (dt {:.4g} ms, output every {:g} ms): {}", g.n_shots,
                     g.n_receivers, c.models->size(), g.solver, g.fd_dt * 1e3, g.dt * 1e3, g.why));
  for (const std::string& n : g.notes) say(c, "  seismic: warning: " + n);
  const std::vector<seismic::TraceHeader> headers = shot_trace_headers(g);
  const std::size_t nt = static_cast<std::size_t>(g.n_traces());
  for (std::size_t k = 0; k < c.models->size(); ++k) {
    const std::string grp = step_group(k) + "/shots";
    for (std::size_t q = 0; q < g.components.size(); ++q) {
      const std::string ds = grp + "/" + g.components[q];
      w.write_array(ds, g.data[k][q], nt, static_cast<std::size_t>(g.n_samples), g.components[q] == "p" ? "Pa" : "m/s");
      w.number_attribute(ds, "dt", g.dt);
      w.number_attribute(ds, "t0", 0.0);
      w.attribute(ds, "solver", g.solver);
      if (c.s.outputs.segy) seismic::write_segy_gathers(c.file(shots_segy_name(g.components[q], k)), shot_section(g, k, q), headers);
    }
    w.write_array(grp + "/source_x", g.source_x, nt, 0, "m");
    w.write_array(grp + "/source_z", g.source_z, nt, 0, "m");
    w.write_array(grp + "/receiver_x", g.receiver_x, nt, 0, "m");
    w.write_array(grp + "/receiver_z", g.receiver_z, nt, 0, "m");
    w.write_array(grp + "/offset", g.offset, nt, 0, "m");
    w.write_array(grp + "/shot", g.shot, nt, 0, "1");
  }
  w.root_attribute("shots_solver", g.solver);
}

// The convolutional fast path (seismic/convolution.h): zero offset and the angle stacks.
void run_convolution(Context& c, const std::string& hash) {
  const seismic::ConvolutionSurvey cs = convolution_survey(c);
  std::vector<Section> out;
  H5Writer w(c.file("seismic.h5"));
  w.root_attribute("input_hash", hash);
  w.root_attribute("method", "convolution");
  for (std::size_t k = 0; k < c.models->size(); ++k) {
    const auto& m = (*c.models)[k];
    out.push_back(seismic::convolutional_section(m.vp.grid, m.vp.data, m.vs.data, m.rho.data, cs, 0.0));
    apply_datum_static(out.back(), datum_static(c, k, out.back().grid));
    w.write(step_group(k) + "/zero_offset", out.back());
    if (c.s.outputs.segy) seismic::write_segy(c.file(segy_name("zero_offset", k)), out.back());
  }
  write_angle_stacks(c, w);
  say(c, fmt::format("  seismic: convolution ({}) for {} models{}", c.s.survey.reflectivity, c.models->size(),
                     c.s.survey.angles.empty() ? "" : fmt::format(", zero offset and {} angle stacks", c.s.survey.angles.size())));
  c.sections = std::move(out);
  write_shots(c, w);
  w.commit();
}

void run_seismic(Context& c, const std::string& hash) {
  load_geomech(c);  // the datum static needs the surface displacement
  load_rockphys(c);
  if (scene::survey_method(c.s) == "convolution") return run_convolution(c, hash);
  seismic::ZeroOffsetSurvey survey;
  survey.f_peak = c.s.survey.f_peak;
  survey.trace_spacing = c.s.survey.trace_spacing;
  survey.record_length = c.s.survey.record_length;
  survey.sample_interval = c.s.survey.sample_interval;
  survey.free_surface = c.s.survey.free_surface;
  survey.mute_depth = seabed_mute_depth(c);
  // One FD step for all surveys, so the scheme's phase error cancels in the time shifts.
  survey.fd_dt = survey.sample_interval;
  for (const auto& m : *c.models)
    survey.fd_dt = std::min(survey.fd_dt, seismic::exploding_reflector_dt(m.vp.grid, m.vp.data, survey));
  std::vector<Section> out;
  for (std::size_t k = 0; k < c.models->size(); ++k) {
    const auto& m = (*c.models)[k];
    Progress prog(fmt::format("seismic: exploding reflector, step {}", k), 1, c.verbose);
    out.push_back(seismic::exploding_reflector(m.vp.grid, m.vp.data, m.rho.data, survey,
                                               [&prog](long done, long total) {
                                                 prog.set_total(total);
                                                 prog.update(done);
                                               }));
    prog.done();
    apply_datum_static(out.back(), datum_static(c, k, out.back().grid));
  }
  c.sections = std::move(out);
  H5Writer w(c.file("seismic.h5"));
  w.root_attribute("input_hash", hash);
  for (std::size_t k = 0; k < c.sections->size(); ++k) w.write(step_group(k) + "/zero_offset", (*c.sections)[k]);
  if (c.s.outputs.segy)
    for (std::size_t k = 0; k < c.sections->size(); ++k)
      seismic::write_segy(c.file(segy_name("zero_offset", k)), (*c.sections)[k]);
  if (!c.s.survey.angles.empty()) {
    write_angle_stacks(c, w);
    say(c, fmt::format("  seismic: {} angle stacks per model by convolution ({})", c.s.survey.angles.size(), c.s.survey.reflectivity));
  }
  write_shots(c, w);
  w.commit();
}

void load_seismic(Context& c) {
  if (c.sections) return;
  std::vector<Section> out;
  for (std::size_t k = 0; k < c.n_steps(); ++k)
    out.push_back(convert<float>(read_field(c.file("seismic.h5"), step_group(k) + "/zero_offset")));
  c.sections = std::move(out);
}

// ---------------------------------------------------------------- attributes
// The displacement on the seismic grid, clamped at the reporting grid's edges: the sea above
// the seabed (z < 0) moves with it, as in the velocity builder, so that timeshift_true at the
// seabed is its 2 u / v_w, not an interpolation between a still sea and a moved seabed (in the
// water, where nothing reflects, it is that value too).
Field uz_on_grid(const geomech::StepState& st, const Grid2D& g) {
  Field f(g, "m");
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) f(k, i) = interpolate(st.uz, g.x(i), g.z(k));
  return f;
}

}  // namespace

std::string surface_words(double uz) {
  if (uz == 0) return "surface displacement 0 m";
  return fmt::format("surface {} {:.4g} m", uz > 0 ? "subsidence" : "uplift", std::abs(uz));
}

std::string compaction_words(double c) {
  if (c == 0) return "reservoir thickness change 0 m";
  return fmt::format("reservoir {} {:.4g} m", c > 0 ? "compaction" : "expansion", std::abs(c));
}

const char* shift_word(double dt) { return dt > 0 ? "slowdown" : dt < 0 ? "speed-up" : "no change"; }

seismic::TimeshiftSettings timeshift_settings(const scene::Scene& s) {
  seismic::TimeshiftSettings o;
  o.method = seismic::parse_timeshift_method(s.timeshift.method, s.path + " timeshift.method");
  o.window = s.timeshift.window;
  o.max_shift = s.timeshift.max_shift;
  o.min_correlation = s.timeshift.min_correlation;
  o.max_strain = s.timeshift.max_strain;
  o.smoothing = s.timeshift.smoothing;
  o.lateral_smoothing = s.timeshift.lateral_smoothing;
  o.strain_smoothing = s.timeshift.strain_smoothing;
  o.min_quality = s.timeshift.min_quality;
  return o;
}

namespace {

// The depth of the scene's AVO horizon at x in the base geometry; false where x misses it.
bool avo_horizon_depth(const scene::Scene& s, double x, double& z) {
  double top = 0, bottom = 0;
  if (s.survey.avo_horizon == "reservoir_top" || s.survey.avo_horizon == "reservoir_base") {
    if (!polygon_vertical_extent(s.reservoir.polygon, x, top, bottom)) return false;
    z = s.survey.avo_horizon == "reservoir_top" ? top : bottom;
    return true;
  }
  const int n = s.survey.avo_layer;
  if (n < 1 || n >= static_cast<int>(s.layers.size()) || s.layers[n - 1].base.empty())
    throw InputError(fmt::format("{}: survey.avo_horizon = \"{}\": the scene has layers 1 to {} with a base horizon "
                                 "(the last layer has none)", s.path, s.survey.avo_horizon, s.layers.size() - 1));
  z = scene::horizon_depth(s.layers[n - 1].base, x);
  return true;
}

// AVO intercept and gradient (seismic/avo.h) on the horizon, per step: each model's angle
// stacks and convolutional zero-offset section, the event at the horizon's two-way time in that model (its
// depth moved by the step's displacement).
std::vector<std::pair<Profile, Profile>> compute_avo(Context& c) {
  std::vector<std::pair<Profile, Profile>> out;
  std::vector<double> theta{0.0};
  for (double a : c.s.survey.angles) theta.push_back(a);
  for (std::size_t k = 0; k < c.n_steps(); ++k) {
    // Zero offset from the same (convolutional) modelling as the angle stacks: an FD section's
    // amplitudes carry its dispersion and transmission, which the stacks do not.
    std::vector<Section> stacks;
    if (scene::survey_method(c.s) == "convolution") {
      stacks.push_back((*c.sections)[k]);
    } else {
      const auto& m = (*c.models)[k];
      stacks.push_back(seismic::convolutional_section(m.vp.grid, m.vp.data, m.vs.data, m.rho.data, convolution_survey(c), 0.0));
      apply_datum_static(stacks.back(), datum_static(c, k, stacks.back().grid));
    }
    for (double a : c.s.survey.angles)
      stacks.push_back(convert<float>(read_field(c.file("seismic.h5"), step_group(k) + "/" + angle_name(a))));
    const Grid2D& g = stacks[0].grid;
    const Field& vp = (*c.models)[k].vp;
    const std::vector<double> statics = datum_static(c, k, g);
    Profile r0{g.x0, g.dx, std::vector<double>(g.nx, NAN), "1"}, gr{g.x0, g.dx, std::vector<double>(g.nx, NAN), "1"};
    for (int j = 0; j < g.nx; ++j) {
      const double x = g.x(j);
      double z = 0;
      if (!avo_horizon_depth(c.s, x, z)) continue;
      const double uz = k == 0 ? 0.0 : interpolate(c.geo->steps[k].uz, x, z);
      const int col = std::clamp(static_cast<int>(std::lround((x - vp.grid.x0) / vp.grid.dx)), 0, vp.grid.nx - 1);
      const double t = seismic::two_way_time(vp, col, z + uz) - statics[j];
      std::vector<double> amp;
      for (const Section& st : stacks) amp.push_back(seismic::event_amplitude(st, j, t, 0.25 / c.s.survey.f_peak));
      const seismic::AvoFit f = seismic::fit_avo(theta, amp);
      r0.values[j] = f.r0;
      gr.values[j] = f.g;
    }
    out.emplace_back(std::move(r0), std::move(gr));
  }
  return out;
}

// Lags of the predictability: the time-shift search range, at most half its window.
double predictability_lag(const seismic::TimeshiftSettings& o, const Grid2D& g) {
  return std::min(o.max_shift, std::floor(0.5 * o.window / g.dz) * g.dz);
}

void run_attributes(Context& c, const std::string& hash) {
  load_geomech(c);
  load_rockphys(c);
  load_seismic(c);
  const seismic::TimeshiftSettings opt = timeshift_settings(c.s);
  std::vector<Field> ts, tt, q, strain, nr, pr;
  for (std::size_t k = 1; k < c.n_steps(); ++k) {
    const Section& b = (*c.sections)[0];
    const Section& mo = (*c.sections)[k];
    nr.push_back(seismic::nrms(b, mo, opt.window));
    pr.push_back(seismic::predictability(b, mo, opt.window, predictability_lag(opt, b.grid)));
    seismic::TimeshiftMeasurement m = seismic::measure_timeshift(b, mo, opt);
    ts.push_back(std::move(m.dt));
    q.push_back(std::move(m.quality));
    strain.push_back(std::move(m.strain));
    const Field uz = uz_on_grid(c.geo->steps[k], (*c.models)[0].vp.grid);
    tt.push_back(seismic::vertical_timeshift((*c.models)[0].vp, (*c.models)[k].vp, uz, (*c.sections)[0].grid));
    const std::vector<double> a = datum_static(c, k, tt.back().grid);
    for (int i = 0; i < tt.back().grid.nz; ++i)
      for (int j = 0; j < tt.back().grid.nx; ++j) tt.back()(i, j) -= a[j];
  }
  c.timeshift = std::move(ts);
  c.timeshift_true = std::move(tt);
  c.quality = std::move(q);
  c.timestrain = std::move(strain);
  c.nrms = std::move(nr);
  c.predictability = std::move(pr);
  if (!c.s.survey.angles.empty()) c.avo = compute_avo(c);
  H5Writer w(c.file("attributes.h5"));
  if (c.avo) {
    const std::string h = c.s.survey.avo_horizon;
    for (std::size_t k = 0; k < c.n_steps(); ++k) {
      const std::string gname = step_group(k) + "/avo/" + h;
      w.write(gname + "/r0", (*c.avo)[k].first);
      w.write(gname + "/g", (*c.avo)[k].second);
      if (k == 0) continue;
      Profile d0 = (*c.avo)[k].first, dg = (*c.avo)[k].second;
      for (std::size_t j = 0; j < d0.values.size(); ++j) {
        d0.values[j] -= (*c.avo)[0].first.values[j];
        dg.values[j] -= (*c.avo)[0].second.values[j];
      }
      w.write(gname + "/d_r0", d0);
      w.write(gname + "/d_g", dg);
    }
  }
  w.root_attribute("input_hash", hash);
  w.root_attribute("timeshift_method", seismic::to_string(opt.method));
  w.root_attribute("timeshift_settings", seismic::describe(opt));
  for (std::size_t k = 1; k < c.n_steps(); ++k) {
    w.write(step_group(k) + "/timeshift", (*c.timeshift)[k - 1]);
    w.write(step_group(k) + "/timeshift_quality", (*c.quality)[k - 1]);
    w.write(step_group(k) + "/timestrain", (*c.timestrain)[k - 1]);
    w.write(step_group(k) + "/timeshift_true", (*c.timeshift_true)[k - 1]);
    w.write(step_group(k) + "/nrms", (*c.nrms)[k - 1]);
    w.write(step_group(k) + "/predictability", (*c.predictability)[k - 1]);
    if (c.s.outputs.segy) {
      seismic::write_segy(c.file(segy_name("timeshift", k)), convert<float>((*c.timeshift)[k - 1]));
      seismic::write_segy(c.file(segy_name("timestrain", k)), convert<float>((*c.timestrain)[k - 1]));
    }
  }
  w.commit();
}

void load_attributes(Context& c) {
  if (c.timeshift) return;
  std::vector<Field> ts, tt, q, strain, nr, pr;
  for (std::size_t k = 1; k < c.n_steps(); ++k) {
    nr.push_back(read_field(c.file("attributes.h5"), step_group(k) + "/nrms"));
    pr.push_back(read_field(c.file("attributes.h5"), step_group(k) + "/predictability"));
    ts.push_back(read_field(c.file("attributes.h5"), step_group(k) + "/timeshift"));
    tt.push_back(read_field(c.file("attributes.h5"), step_group(k) + "/timeshift_true"));
    q.push_back(read_field(c.file("attributes.h5"), step_group(k) + "/timeshift_quality"));
    strain.push_back(read_field(c.file("attributes.h5"), step_group(k) + "/timestrain"));
  }
  c.timeshift = std::move(ts);
  c.timeshift_true = std::move(tt);
  c.quality = std::move(q);
  c.timestrain = std::move(strain);
  c.nrms = std::move(nr);
  c.predictability = std::move(pr);
  if (!c.s.survey.angles.empty()) {
    std::vector<std::pair<Profile, Profile>> avo;
    for (std::size_t k = 0; k < c.n_steps(); ++k) {
      const std::string gname = step_group(k) + "/avo/" + c.s.survey.avo_horizon;
      avo.emplace_back(read_profile(c.file("attributes.h5"), gname + "/r0"), read_profile(c.file("attributes.h5"), gname + "/g"));
    }
    c.avo = std::move(avo);
  }
}

// ---------------------------------------------------------------- comparison
std::vector<std::string> run_compare_stage(Context& c) {
  std::vector<std::string> extra;
  const scene::Compare& cp = *c.s.compare;
  const std::size_t last = c.n_steps() - 1;
  CompareArgs a;
  a.out_dir = c.dir;
  if (cp.what == "timeshift" || cp.what == "timestrain") {
    a.synthetic.path = c.file("attributes.h5");
    a.synthetic.dataset = step_group(last) + "/" + cp.what;
  } else {
    // A section: the monitor, or monitor minus base, written beside the others for the tool.
    load_seismic(c);
    Section d = (*c.sections)[last];
    if (cp.what == "difference")
      for (std::size_t i = 0; i < d.data.size(); ++i) d.data[i] -= (*c.sections)[0].data[i];
    H5Writer w(c.file("compare_synthetic.h5"));
    w.write("/synthetic", d);
    w.commit();
    a.synthetic.path = c.file("compare_synthetic.h5");
    a.synthetic.dataset = "/synthetic";
    extra.push_back("compare_synthetic.h5");
  }
  if (cp.what == "timestrain") a.label = "time strain (%)", a.display_scale = 100;
  if (cp.what == "monitor" || cp.what == "difference") a.label = "amplitude", a.display_scale = 1;
  a.field.path = cp.field;
  a.field.dataset = cp.dataset;
  a.field.scale = cp.field_scale;
  if (!cp.png_box.empty()) {
    PictureSection p;
    for (int q = 0; q < 4; ++q) p.box[q] = static_cast<int>(std::lround(cp.png_box[q]));
    for (int q = 0; q < 4; ++q) p.colorbar[q] = static_cast<int>(std::lround(cp.png_colorbar[q]));
    p.extent = {cp.numbers.at("png_x_left"), cp.numbers.at("png_x_right"), cp.numbers.at("png_top"), cp.numbers.at("png_bottom")};
    p.vmin = cp.png_range[0];
    p.vmax = cp.png_range[1];
    a.field.picture = p;
  }
  auto n = [&](const char* k, double fallback) { return cp.numbers.count(k) ? cp.numbers.at(k) : fallback; };
  a.options.t_min = n("t_min", -1e300);
  a.options.t_max = n("t_max", 1e300);
  a.options.x_min = n("x_min", -1e300);
  a.options.x_max = n("x_max", 1e300);
  a.options.align = cp.align;
  a.options.max_time_shift = cp.max_time_shift;
  a.options.max_trace_lag = cp.max_trace_lag;
  std::ostringstream log;
  run_compare(a, log);
  if (c.verbose) fmt::print("{}", log.str());
  return extra;
}

void read_compare_numbers(Context& c) {
  std::ifstream f(c.file("compare.json"));
  if (!f) return;
  const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
  if (j.is_discarded()) return;
  KeyNumbers& kn = c.result.numbers;
  auto number = [&](const char* k) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN; };
  kn.compare_pearson = number("pearson");
  kn.compare_sign_agreement = number("sign_agreement");
  kn.compare_nrms = number("nrms_percent");
  kn.compare_l2 = number("l2_misfit");
  kn.compared = true;
}

// ---------------------------------------------------------------- key numbers
// The trace nearest the centre of the reservoir's x-range.
int centre_trace(const scene::Scene& s, const Grid2D& section) {
  double xmin = 1e300, xmax = -1e300;
  for (const auto& v : s.reservoir.polygon) xmin = std::min(xmin, v[0]), xmax = std::max(xmax, v[0]);
  return std::clamp(static_cast<int>(std::lround((0.5 * (xmin + xmax) - section.x0) / section.dx)), 0, section.nx - 1);
}

// R-factor per layer from time strain (seismic::fit_r_factor): the layers bounded above and
// below by horizons inside the seismic model (the first layer's top is the datum z = 0 and the
// last layer's base the section's bottom, neither a reflector: they are left out), on the
// traces where the layer does not contain the reservoir, and the reservoir itself between its
// top and base.
void r_factors(Context& c, const Field& ts) {
  KeyNumbers& kn = c.result.numbers;
  const geomech::StepState& st = c.geo->steps.back();
  const Field& vp0 = (*c.models)[0].vp;
  const Field& vp1 = c.models->back().vp;
  const Grid2D& g = ts.grid;
  auto value_at = [&](const Field& f, int j, double t) -> double {
    const double u = (t - g.z0) / g.dz;
    if (!(u >= 0 && u <= g.nz - 1)) return NAN;
    const int i0 = std::min(static_cast<int>(u), g.nz - 2);
    return (1 - (u - i0)) * f(i0, j) + (u - i0) * f(i0 + 1, j);
  };
  struct Interval {
    std::string name, material;
    double scene;
    std::function<bool(double, double&, double&)> extent;  // x -> top, base
  };
  std::vector<Interval> intervals;
  const auto& layers = c.s.layers;
  // The last layer reaches the section's bottom, which is no reflector.
  for (std::size_t l = 1; l + 1 < layers.size(); ++l) {
    if (layers[l].base.empty()) continue;
    const auto& m = c.s.materials.at(layers[l].material);
    const bool r_model = m.stress_model == "r_factor" || (m.stress_model == "auto" && m.fluid == "none");
    intervals.push_back({fmt::format("layer {}", l + 1), layers[l].material, r_model ? m.r_factor : NAN,
                         [&, l](double x, double& top, double& base) {
                           top = scene::horizon_depth(layers[l - 1].base, x);
                           base = scene::horizon_depth(layers[l].base, x);
                           double rt = 0, rb = 0;
                           for (const auto& r : c.s.reservoirs)
                             if (polygon_vertical_extent(r.polygon, x, rt, rb) && rb > top && rt < base) return false;
                           return base > top;
                         }});
  }
  intervals.push_back({"reservoir", c.s.reservoir.material, NAN, [&](double x, double& top, double& base) {
                         return polygon_vertical_extent(c.s.reservoir.polygon, x, top, base) && base > top;
                       }});
  for (const Interval& iv : intervals) {
    std::vector<seismic::RFactorSample> meas, truth;
    double max_eps = 0;
    for (int j = 0; j < g.nx; ++j) {
      const double x = g.x(j);
      double top = 0, base = 0;
      if (!iv.extent(x, top, base)) continue;
      if (base >= vp0.grid.z0 + (vp0.grid.nz - 0.5) * vp0.grid.dz) continue;  // below the seismic model
      const int col = std::clamp(static_cast<int>(std::lround((x - vp0.grid.x0) / vp0.grid.dx)), 0, vp0.grid.nx - 1);
      const double t_top = seismic::two_way_time(vp0, col, top), t_base = seismic::two_way_time(vp0, col, base);
      const double eps = (interpolate(st.uz, x, base) - interpolate(st.uz, x, top)) / (base - top);
      const double T = t_base - t_top;
      meas.push_back({value_at(ts, j, t_base) - value_at(ts, j, t_top), T, eps});
      // The models' own shift at the two depths, exactly (sampled timeshift_true would mix in
      // the slope of a neighbouring interval within a sample of a kink).
      const double uzt = interpolate(st.uz, x, top), uzb = interpolate(st.uz, x, base);
      const double dt_top = seismic::two_way_time(vp1, col, top + uzt) - t_top;
      const double dt_base = seismic::two_way_time(vp1, col, base + uzb) - t_base;
      truth.push_back({dt_base - dt_top, T, eps});
      if (std::isfinite(eps)) max_eps = std::max(max_eps, std::abs(eps));
    }
    const seismic::RFactorFit fm = seismic::fit_r_factor(meas), ft = seismic::fit_r_factor(truth);
    if (fm.n == 0) continue;
    kn.r_factors.push_back({iv.name, iv.material, iv.scene, fm.r, fm.standard_error, ft.r, fm.n, max_eps});
  }
}

// The R each material's velocity change implies against the geomechanical vertical strain.
void implied_r(Context& c) {
  KeyNumbers& kn = c.result.numbers;
  const auto& m0 = (*c.models)[0];
  const auto& mk = c.models->back();
  const Grid2D& g = m0.vp.grid;
  const MaterialMap map = map_materials(c.s, g);
  const geomech::StepState& st = c.geo->steps.back();
  struct Sums {
    double ve = 0, ee = 0;
    long n = 0;
  };
  std::map<std::pair<std::string, bool>, Sums> sums;
  // Interior cells: a reporting-grid cell (the strain's interpolation stencil) from any other
  // material or region, so no cell mixes in a neighbour's strain.
  const Grid2D& rg = st.ezz.grid;
  const int bx = std::max(2, static_cast<int>(std::ceil(rg.dx / g.dx))), bz = std::max(2, static_cast<int>(std::ceil(rg.dz / g.dz)));
  for (int k = bz; k + bz < g.nz; ++k)
    for (int i = bx; i + bx < g.nx; ++i) {
      const std::size_t cidx = g.index(k, i);
      const scene::Material* mat = map.material[cidx];
      if (mat == &c.s.water_material) continue;  // the sea: no strain, no change
      bool interior = true;
      for (int dk = -bz; dk <= bz && interior; dk += 1)
        for (int di = -bx; di <= bx && interior; di += std::max(1, bx / 2))
          interior = map.material[g.index(k + dk, i + di)] == mat && map.reservoir[g.index(k + dk, i + di)] == map.reservoir[cidx];
      if (!interior) continue;
      const double eps = interpolate(st.ezz, g.x(i), g.z(k));
      const double dv = (mk.vp.data[cidx] - m0.vp.data[cidx]) / m0.vp.data[cidx];
      if (!std::isfinite(eps) || !std::isfinite(dv)) continue;
      Sums& q = sums[{mat->name, map.reservoir[cidx] != 0}];
      q.ve += dv * eps, q.ee += eps * eps, ++q.n;
    }
  for (const auto& [key, q] : sums)
    if (q.ee > 0) kn.implied_r.push_back({key.first, key.second, -q.ve / q.ee, q.n});
}

void key_numbers(Context& c) {
  load_geomech(c);
  KeyNumbers& kn = c.result.numbers;
  const std::size_t last = c.n_steps() - 1;
  for (double v : c.geo->steps[last].surface_uz.values)
    if (std::isfinite(v) && std::abs(v) > kn.max_subsidence) kn.max_subsidence = std::abs(v), kn.surface_uz_extreme = v;
  for (double v : c.geo->steps[last].compaction.values)
    if (std::isfinite(v) && std::abs(v) > kn.max_compaction) kn.max_compaction = std::abs(v), kn.compaction_extreme = v;
  load_rockphys(c);
  implied_r(c);
  if (!c.s.outputs.timeshift) return;
  load_seismic(c);
  load_attributes(c);
  const Field& ts = c.timeshift->back();
  const Field& tt = c.timeshift_true->back();
  const Section& base = (*c.sections)[0];
  const Field& vp0 = (*c.models)[0].vp;
  std::vector<double> t_top_of(ts.grid.nx, NAN);
  for (int j = 0; j < ts.grid.nx; ++j) {
    const double x = ts.grid.x(j);
    double top = 0, bottom = 0;
    if (!polygon_vertical_extent(c.s.reservoir.polygon, x, top, bottom)) continue;
    const int col = std::clamp(static_cast<int>(std::lround((x - vp0.grid.x0) / vp0.grid.dx)), 0, vp0.grid.nx - 1);
    const double t_top = seismic::two_way_time(vp0, col, top);
    const double t_bot = seismic::two_way_time(vp0, col, bottom);
    t_top_of[j] = t_top;
    for (int k = 0; k < ts.grid.nz; ++k) {
      const double t = ts.grid.z(k);
      if (!std::isfinite(ts(k, j))) continue;
      // "Above the reservoir": windows that end before the reservoir-top reflection begins
      // (the Ricker wavelet falls below 1e-3 of its peak beyond 1 / f_peak), so the measured
      // shift there comes from overburden reflections only.
      const bool above = t <= t_top - 0.5 * c.s.timeshift.window - 1.0 / c.s.survey.f_peak;
      if (above) {
        kn.max_timeshift_above = std::max(kn.max_timeshift_above, std::abs(ts(k, j)));
        if (std::isfinite(tt(k, j))) kn.max_timeshift_true_above = std::max(kn.max_timeshift_true_above, std::abs(tt(k, j)));
      }
      if (t > t_bot) kn.max_timeshift_below = std::max(kn.max_timeshift_below, std::abs(ts(k, j)));
    }
  }
  // Agreement at the events of the model's reflectors (seismic::shift_errors_at_reflectors),
  // on every trace; "above": the events over the reservoir before its top reflection.
  seismic::ShiftErrorOptions eo;
  eo.search = 0.25 / c.s.survey.f_peak;
  const std::vector<seismic::EventError> ev =
      seismic::shift_errors_at_reflectors(base, ts, tt, vp0, (*c.models)[0].rho, eo);
  std::vector<seismic::EventError> ev_above;
  for (const auto& e : ev)
    if (std::isfinite(t_top_of[e.trace]) && e.t_r < t_top_of[e.trace] - 0.25 / c.s.survey.f_peak) ev_above.push_back(e);
  const seismic::ShiftError all = seismic::summarise(ev), above = seismic::summarise(ev_above);
  kn.events = all.events;
  kn.rms_timeshift_error = all.rms;
  kn.p99_timeshift_error = all.p99;
  kn.max_timeshift_error = all.max_abs;
  kn.max_timeshift_true_events = all.max_abs_true;
  kn.rms_timeshift_error_above = above.rms;
  kn.largest_jump = seismic::largest_jump(ts);
  kn.nrms = seismic::nrms_total(base, (*c.sections)[last]);
  r_factors(c, ts);
  // The centre trace.
  const int jc = centre_trace(c.s, ts.grid);
  double top = 0, bottom = 0;
  if (!polygon_vertical_extent(c.s.reservoir.polygon, ts.grid.x(jc), top, bottom)) return;
  const int col = std::clamp(static_cast<int>(std::lround((ts.grid.x(jc) - vp0.grid.x0) / vp0.grid.dx)), 0, vp0.grid.nx - 1);
  auto sample = [&](double t) { return std::clamp(static_cast<int>(std::floor(t / ts.grid.dz)), 0, ts.grid.nz - 1); };
  const int k_top = sample(seismic::two_way_time(vp0, col, top));
  const int k_below = sample(seismic::two_way_time(vp0, col, bottom) + 1.0 / c.s.survey.f_peak);
  kn.centre_x = ts.grid.x(jc);
  if (c.avo) {
    kn.avo_horizon = c.s.survey.avo_horizon;
    kn.avo_r0_base = (*c.avo)[0].first.values[jc];
    kn.avo_g_base = (*c.avo)[0].second.values[jc];
    kn.avo_r0_monitor = c.avo->back().first.values[jc];
    kn.avo_g_monitor = c.avo->back().second.values[jc];
  }
  kn.centre_top_measured = ts(k_top, jc);
  kn.centre_top_true = tt(k_top, jc);
  kn.centre_below_measured = ts(k_below, jc);
  kn.centre_below_true = tt(k_below, jc);
}

// ---------------------------------------------------------------- pictures and report
// The crack density (1.88) of step k on the reporting grid.
template <typename Add>
void render_crack_density(Context& c, std::size_t k, Add add) {
  render::ImageOptions f;
  f.title = fmt::format("Crack density (1.88), {}", c.s.schedule[k - 1].name);
  f.colorbar_label = "crack density (-)";
  render::field_png(c.file(fmt::format("crack_density_step_{}.png", k)), c.geo->steps[k].crack_density, f);
  add(fmt::format("crack_density_step_{}.png", k), "Crack density per reporting cell, sum L^2 / (8 A_cell) of the cracks in it "
                                                   "(penny cracks of the trace length's diameter; docs/geomech.md).");
}


// The failed clusters (tensile yellow, shear red, as thesis Fig 4.15) and their cracks over
// the mesh, around the failed region; and the crack density on the reporting grid.
template <typename Add>
void render_cracks(Context& c, const geomech::MeshData& md, std::size_t k, Add add) {
  const geomech::MeshStep& mk = md.steps[k];
  const geomech::StepState& st = c.geo->steps[k];
  const std::size_t n_cracks = st.cracks.size() / 6;
  // The window: the failed clusters' bounding box, widened by half its size (at least 10 % of
  // the section); the reservoirs' when nothing failed.
  double x0 = 1e300, x1 = -1e300, z0 = 1e300, z1 = -1e300;
  bool any = false;
  for (std::size_t e = 0; e < mk.cluster_failure.size(); ++e) {
    if (mk.cluster_failure[e] == 0) continue;
    const auto p = md.mesh.centroid(e);
    x0 = std::min(x0, p[0]), x1 = std::max(x1, p[0]), z0 = std::min(z0, p[1]), z1 = std::max(z1, p[1]);
    any = true;
  }
  if (!any)
    for (const auto& r : c.s.reservoirs)
      for (const auto& v : r.polygon) x0 = std::min(x0, v[0]), x1 = std::max(x1, v[0]), z0 = std::min(z0, v[1]), z1 = std::max(z1, v[1]);
  const double xc = 0.5 * (x0 + x1), zc = 0.5 * (z0 + z1);
  const double wx = 0.6 * (x1 - x0) + 0.02 * c.s.width, wz = std::max(0.6 * (z1 - z0) + 0.02 * c.s.width, 0.2 * wx);
  render::MeshImageOptions o;
  o.window = std::array<double, 4>{std::max(0.0, xc - wx), std::min(c.s.width, xc + wx), std::max(0.0, zc - wz),
                                   std::min(c.s.depth, zc + wz)};
  std::size_t n_t = 0, n_s = 0;
  for (double v : mk.cluster_failure) n_t += v == 1, n_s += v == 2;
  std::size_t c_t = 0;
  for (std::size_t i = 0; i < n_cracks; ++i) c_t += st.cracks[6 * i + 3] == 1;
  o.title = fmt::format("{}: {} clusters failed ({} tensile), {} cracks ({} tensile)", c.s.schedule[k - 1].name, n_t + n_s, n_t,
                        n_cracks, c_t);
  o.category_names = {"intact", "failed in tension", "failed in shear"};
  o.category_colours = {{{225, 225, 225}}, {{255, 236, 140}}, {{255, 190, 190}}};
  o.colorbar_label = "cluster";
  o.x_label = "x (m)";
  o.y_label = "z (m)";
  o.axis_scale = 1;
  o.draw_edges = true;
  for (std::size_t i = 0; i < n_cracks; ++i) {
    const double* r = &st.cracks[6 * i];
    // The crack lies perpendicular to its normal (r[2]).
    const double tx = -std::sin(r[2]), tz = std::cos(r[2]), h = 0.5 * r[5];
    o.segments.push_back({r[0] - h * tx, r[1] - h * tz, r[0] + h * tx, r[1] + h * tz,
                          r[3] == 1 ? std::array<unsigned char, 3>{200, 150, 0} : std::array<unsigned char, 3>{200, 0, 0}});
  }
  const std::string name = fmt::format("cracks_step_{}.png", k);
  render::mesh_png(c.file(name), md.mesh, mk.cluster_failure, o);
  add(name, "Failed clusters (tensile yellow, shear red) and the cracks of their contacts (dark yellow: opened, tensile; "
            "red: sliding, shear), thesis Figs 4.15 and 5.3.");
  render_crack_density(c, k, add);
}

// The cracks of an engine without a mesh (the particle engine's broken bonds, thesis Figs 2.9,
// 2.10: tensile dark yellow, shear red) over the section around them, and the crack density.
template <typename Add>
void render_particle_cracks(Context& c, std::size_t k, Add add) {
  const geomech::StepState& st = c.geo->steps[k];
  const std::size_t n_cracks = st.cracks.size() / 6;
  double x0 = 1e300, x1 = -1e300, z0 = 1e300, z1 = -1e300;
  for (std::size_t i = 0; i < n_cracks; ++i)
    x0 = std::min(x0, st.cracks[6 * i]), x1 = std::max(x1, st.cracks[6 * i]), z0 = std::min(z0, st.cracks[6 * i + 1]),
    z1 = std::max(z1, st.cracks[6 * i + 1]);
  for (const auto& r : c.s.reservoirs)
    for (const auto& v : r.polygon) x0 = std::min(x0, v[0]), x1 = std::max(x1, v[0]), z0 = std::min(z0, v[1]), z1 = std::max(z1, v[1]);
  if (!(x1 > x0)) x0 = 0, x1 = c.s.width;
  if (!(z1 > z0)) z0 = 0, z1 = c.s.depth;
  const double xc = 0.5 * (x0 + x1), zc = 0.5 * (z0 + z1);
  const double wx = 0.6 * (x1 - x0) + 0.02 * c.s.width, wz = std::max(0.6 * (z1 - z0) + 0.02 * c.s.width, 0.2 * wx);
  render::MeshImageOptions o;
  o.window = std::array<double, 4>{std::max(0.0, xc - wx), std::min(c.s.width, xc + wx), std::max(0.0, zc - wz),
                                   std::min(c.s.depth, zc + wz)};
  std::size_t c_t = 0;
  for (std::size_t i = 0; i < n_cracks; ++i) c_t += st.cracks[6 * i + 3] == 1;
  o.title = fmt::format("{}: {} broken bonds ({} tensile, {} shear)", c.s.schedule[k - 1].name, n_cracks, c_t, n_cracks - c_t);
  // the canvas: the section as two triangles, one category (the reservoirs' outlines drawn as segments)
  geomech::TriMesh canvas;
  canvas.nodes = {{0, 0}, {c.s.width, 0}, {c.s.width, c.s.depth}, {0, c.s.depth}};
  canvas.triangles = {{0, 3, 2}, {0, 2, 1}};
  canvas.material = {0, 0};
  canvas.compartment = {-1, -1};
  o.category_names = {"rock"};
  o.category_colours = {{{235, 235, 235}}};
  o.colorbar_label = "bonded particles";
  o.draw_edges = false;  // the canvas's own diagonal
  o.x_label = "x (m)";
  o.y_label = "z (m)";
  o.axis_scale = 1;
  for (const auto& r : c.s.reservoirs)
    for (std::size_t v = 0; v < r.polygon.size(); ++v) {
      const auto& a = r.polygon[v];
      const auto& b = r.polygon[(v + 1) % r.polygon.size()];
      o.segments.push_back({a[0], a[1], b[0], b[1], std::array<unsigned char, 3>{90, 90, 90}});
    }
  for (std::size_t i = 0; i < n_cracks; ++i) {
    const double* r = &st.cracks[6 * i];
    const double tx = -std::sin(r[2]), tz = std::cos(r[2]), h = 0.5 * r[5];  // the crack lies across its normal r[2]
    o.segments.push_back({r[0] - h * tx, r[1] - h * tz, r[0] + h * tx, r[1] + h * tz,
                          r[3] == 1 ? std::array<unsigned char, 3>{200, 150, 0} : std::array<unsigned char, 3>{200, 0, 0}});
  }
  const std::string name = fmt::format("cracks_step_{}.png", k);
  render::mesh_png(c.file(name), canvas, {0.0, 0.0}, o);
  add(name, "Broken bonds of the particle engine (dark yellow: tensile, mode 1; red: shear, mode 2), each drawn across its "
            "contact's normal, one disk diameter long; reservoir outlines grey (thesis Figs 2.9, 2.10).");
  render_crack_density(c, k, add);
}

// The middle shot's gather of the base and each monitor's difference from it (vz for the
// elastic solver, p for the acoustic), on one colour scale, with a gain of t (s) so that the
// deep reflections show beside the direct wave.
template <class Add>
void render_shot_gathers(Context& c, Add add) {
  const scene::Shots& sh = c.s.survey.shots;
  const std::string comp = shots_elastic(c.s) ? "vz" : "p";
  const std::vector<double> xs = sh.shot_x(), h = sh.offsets();
  const std::size_t nr = h.size(), mid = xs.size() / 2;
  std::vector<Section> g;
  for (std::size_t k = 0; k < c.n_steps(); ++k) {
    std::size_t rows = 0, cols = 0;
    const std::string ds = step_group(k) + "/shots/" + comp;
    const std::vector<double> d = read_array(c.file("seismic.h5"), ds, &rows, &cols);
    const double dt = read_dataset_number(c.file("seismic.h5"), ds, "dt");
    Grid2D tg;
    tg.vertical = VerticalAxis::time;
    tg.nx = static_cast<int>(nr), tg.nz = static_cast<int>(cols), tg.x0 = h.front(), tg.dx = nr > 1 ? h[1] - h[0] : 1, tg.z0 = 0, tg.dz = dt;
    Section s(tg, comp == "p" ? "Pa" : "m/s");
    for (std::size_t r = 0; r < nr; ++r)
      for (std::size_t n = 0; n < cols; ++n) s(static_cast<int>(n), static_cast<int>(r)) = static_cast<float>(d[(mid * nr + r) * cols + n] * (n * dt));
    g.push_back(std::move(s));
  }
  std::vector<float> mag;
  for (float v : g[0].data) mag.push_back(std::abs(v));
  std::nth_element(mag.begin(), mag.begin() + static_cast<long>(0.995 * (mag.size() - 1)), mag.end());
  const double clip = std::max(static_cast<double>(mag[static_cast<std::size_t>(0.995 * (mag.size() - 1))]), 1e-30);
  for (std::size_t k = 0; k < g.size(); ++k) {
    render::ImageOptions o;
    o.seismic_gray = true;
    o.x_label = "offset (km)";
    o.vmin = -clip, o.vmax = clip;
    o.colorbar_label = fmt::format("{} x t ({} s)", comp, comp == "p" ? "Pa" : "m/s");
    Section shown = g[k];
    if (k == 0) {
      o.title = fmt::format("Base shot gather at x = {:g} km, {}", xs[mid] * 1e-3, comp);
    } else {
      for (std::size_t q = 0; q < shown.data.size(); ++q) shown.data[q] -= g[0].data[q];
      o.title = fmt::format("Monitor - base, shot at x = {:g} km, {} ({}; base's scale)", xs[mid] * 1e-3, comp, c.s.schedule[k - 1].name);
    }
    const std::string name = fmt::format("shot_gather_step_{}.png", k);
    render::section_png(c.file(name), shown, o);
    add(name, k == 0 ? fmt::format("Base prestack shot gather of the middle shot ({} of {}), gain t.", mid + 1, xs.size())
                     : "Difference of the monitor's gather from the base's on the base's colour scale: the 4D signal at offset.");
  }
}

std::vector<Figure> render_all(Context& c) {
  load_geomech(c);
  load_rockphys(c);
  std::vector<Figure> figs;
  const scene::Scene& s = c.s;
  auto add = [&](const std::string& name, const std::string& caption) { figs.push_back({name, caption}); };
  {
    render::ImageOptions o;
    o.title = "Baseline P-wave velocity";
    o.colorbar_label = "Vp (m/s)";
    render::field_png(c.file("vp_base.png"), (*c.models)[0].vp, o);
    add("vp_base.png", "Baseline P-wave velocity model (seismic grid).");
  }
  std::vector<render::Curve> subs, comp;
  for (std::size_t k = 1; k < c.n_steps(); ++k) {
    const std::string label = s.schedule[k - 1].name;
    const auto& m0 = (*c.models)[0];
    const auto& mk = (*c.models)[k];
    Field dv(m0.vp.grid, "%");
    for (std::size_t n = 0; n < dv.data.size(); ++n) dv.data[n] = 100.0 * (mk.vp.data[n] - m0.vp.data[n]) / m0.vp.data[n];
    render::ImageOptions o;
    o.title = fmt::format("Vp change, {} (dp = {:g} MPa)", label, s.schedule[k - 1].dp * 1e-6);
    o.colorbar_label = "dVp/Vp (%), + faster";
    o.diverging = true;
    render::field_png(c.file(fmt::format("dvp_step_{}.png", k)), dv, o);
    add(fmt::format("dvp_step_{}.png", k), "Relative P-velocity change on the deformed geometry, from each material's stress model and fluid (default: Hertz-Mindlin in the reservoir, R-factor outside).");
    if (h5_has(c.file("rockphys.h5"), step_group(k) + "/vp_no_cracks")) {
      const Field nc = read_field(c.file("rockphys.h5"), step_group(k) + "/vp_no_cracks");
      Field dc(m0.vp.grid, "%");
      for (std::size_t n = 0; n < dc.data.size(); ++n) dc.data[n] = 100.0 * (mk.vp.data[n] - nc.data[n]) / m0.vp.data[n];
      render::ImageOptions oc = o;
      oc.title = fmt::format("The cracks' part of the Vp change, {}", label);
      const std::string name = fmt::format("dvp_cracks_step_{}.png", k);
      render::field_png(c.file(name), dc, oc);
      add(name, "Vp with the engine's cracks minus Vp without them (the same stress and fluid change), over the baseline: what "
                "the fractures do to the velocity (the materials' crack_model).");
    }
    {
      // The overburden and sideburden on their own scale: limits from the cells outside every
      // reservoir compartment (the reservoir's change, 10-100 times larger, saturates).
      std::vector<double> outside;
      const Grid2D& vg = dv.grid;
      for (int kz = 0; kz < vg.nz; ++kz)
        for (int ix = 0; ix < vg.nx; ++ix) {
          double top = 0, bottom = 0;
          bool inside = false;
          for (const auto& r : s.reservoirs)
            inside = inside || (polygon_vertical_extent(r.polygon, vg.x(ix), top, bottom) && vg.z(kz) >= top && vg.z(kz) <= bottom);
          if (!inside && std::isfinite(dv(kz, ix))) outside.push_back(std::abs(dv(kz, ix)));
        }
      if (!outside.empty()) {
        std::sort(outside.begin(), outside.end());
        const double lim = outside[static_cast<std::size_t>(0.995 * (outside.size() - 1))];
        if (lim > 0) {
          render::ImageOptions ob = o;
          ob.title = fmt::format("Vp change outside the reservoir, {} (+/-{:.2g} %, the reservoir saturates)", label, lim);
          ob.vmax = lim;
          render::field_png(c.file(fmt::format("dvp_overburden_step_{}.png", k)), dv, ob);
          add(fmt::format("dvp_overburden_step_{}.png", k), "The velocity change of the overburden and sideburden on their own scale (99.5th percentile of |dVp/Vp| outside the reservoir): the R-factor slowdown where the rock stretches, the speed-up where it is compressed.");
        }
      }
    }

    const auto& g0 = c.geo->steps[0];
    const auto& gk = c.geo->steps[k];
    Field dse(gk.szz.grid, "Pa");
    for (std::size_t n = 0; n < dse.data.size(); ++n)
      dse.data[n] = (gk.szz.data[n] - g0.szz.data[n]) -
                    (c.geo->biot_field.data.empty() ? c.geo->biot : c.geo->biot_field.data[n]) * (gk.pp.data[n] - g0.pp.data[n]);
    o.title = fmt::format("Effective vertical stress change, {}", label);
    o.colorbar_label = "d sigma'_zz (MPa)";
    o.value_scale = 1e-6;
    render::field_png(c.file(fmt::format("dsigma_zz_eff_step_{}.png", k)), dse, o);
    add(fmt::format("dsigma_zz_eff_step_{}.png", k), "Change of vertical effective stress (compression positive), reporting grid.");
    {
      // Mean effective stress change (the average of the horizontal and vertical effective
      // stresses, as the thesis's Figs 3.8-3.9) through the reservoir centre against depth,
      // and along the reservoir's mid-horizon against x (stress arching toward the edges).
      const Grid2D& rg = gk.szz.grid;
      auto dmean = [&](int kz, int ix) {
        const std::size_t n = rg.index(kz, ix);
        const double biot = c.geo->biot_field.data.empty() ? c.geo->biot : c.geo->biot_field.data[n];
        const double dpp = gk.pp.data[n] - g0.pp.data[n];
        return 0.5 * ((gk.sxx.data[n] - g0.sxx.data[n]) + (gk.szz.data[n] - g0.szz.data[n])) - biot * dpp;
      };
      double xmin = 1e300, xmax = -1e300;
      for (const auto& v : s.reservoir.polygon) xmin = std::min(xmin, v[0]), xmax = std::max(xmax, v[0]);
      const double xc = 0.5 * (xmin + xmax);
      const int ic = std::clamp(static_cast<int>(std::lround((xc - rg.x0) / rg.dx)), 0, rg.nx - 1);
      render::Curve depth_curve{"through the reservoir centre", {}, {}};
      for (int kz = 0; kz < rg.nz; ++kz) depth_curve.x.push_back(rg.z(kz)), depth_curve.y.push_back(dmean(kz, ic) * 1e-6);
      render::CurveOptions dc;
      dc.title = fmt::format("Mean effective stress change at x = {:.3g} km (reservoir centre), {}", rg.x(ic) * 1e-3, label);
      dc.x_label = "z (km)";
      dc.y_label = "d sigma'_mean (MPa), compression +";
      render::curves_png(c.file(fmt::format("dsigma_mean_depth_step_{}.png", k)), {depth_curve}, dc);
      add(fmt::format("dsigma_mean_depth_step_{}.png", k), "Change of the mean effective stress ((sigma'_xx + sigma'_zz) / 2) against depth through the reservoir centre (thesis Fig 3.8).");
      double top = 0, bottom = 0;
      if (polygon_vertical_extent(s.reservoir.polygon, xc, top, bottom)) {
        const int kc = std::clamp(static_cast<int>(std::lround((0.5 * (top + bottom) - rg.z0) / rg.dz)), 0, rg.nz - 1);
        render::Curve along{"along the reservoir mid-horizon", {}, {}};
        for (int ix = 0; ix < rg.nx; ++ix) along.x.push_back(rg.x(ix)), along.y.push_back(dmean(kc, ix) * 1e-6);
        dc.title = fmt::format("Mean effective stress change at z = {:.4g} km (mid-reservoir), {}", rg.z(kc) * 1e-3, label);
        dc.x_label = "x (km)";
        render::curves_png(c.file(fmt::format("dsigma_mean_horizon_step_{}.png", k)), {along}, dc);
        add(fmt::format("dsigma_mean_horizon_step_{}.png", k), "Change of the mean effective stress along the reservoir's mid-depth (thesis Fig 3.9): stress arching raises it toward the reservoir's edges.");
      }
    }

    auto curve = [](const std::string& lab, const Profile& p, double scale) {
      render::Curve cv;
      cv.label = lab;
      for (std::size_t i = 0; i < p.values.size(); ++i) {
        cv.x.push_back(p.x0 + i * p.dx);
        cv.y.push_back(p.values[i] * scale);
      }
      return cv;
    };
    subs.push_back(curve("surface, " + label, gk.surface_uz, 100.0));
    subs.push_back(curve("reservoir top, " + label, gk.reservoir_top_uz, 100.0));
    comp.push_back(curve("compaction, " + label, gk.compaction, 100.0));
  }
  render::CurveOptions co;
  co.title = "Vertical displacement (down positive: subsidence; negative: uplift)";
  co.y_label = "uz (cm)";
  co.invert_y = true;
  render::curves_png(c.file("subsidence.png"), subs, co);
  add("subsidence.png", "Surface subsidence and displacement of the reservoir top (thesis Fig 2.4).");
  co.title = "Reservoir compaction (positive) or expansion (negative): top minus bottom displacement";
  co.y_label = "compaction (cm)";
  co.invert_y = false;
  render::curves_png(c.file("compaction.png"), comp, co);
  add("compaction.png", "Reservoir compaction along x.");

  if (!c.geo->mesh)  // engines that crack without a mesh (particles with strengths)
    for (std::size_t k = 1; k < c.geo->steps.size(); ++k)
      if (!c.geo->steps[k].crack_density.data.empty()) render_particle_cracks(c, k, add);
  if (c.geo->mesh) {  // mesh-based engines: the mesh and its results on the clusters
    const geomech::MeshData& md = *c.geo->mesh;
    render::MeshImageOptions mo;
    mo.title = fmt::format("Mesh quality: smallest angle per triangle ({} triangles, {} obtuse)", md.mesh.triangles.size(),
                           md.quality.n_obtuse);
    mo.colorbar_label = "min angle (deg)";
    render::mesh_png(c.file("mesh_quality.png"), md.mesh, md.quality.min_angle_per_triangle, mo);
    add("mesh_quality.png", fmt::format("Modified-DEM mesh coloured by each triangle's smallest angle (overall {:.1f} deg; "
                                        "obtuse triangles carry an imaginary cluster edge, thesis Fig 4.7).",
                                        md.quality.min_angle_deg));
    render::MeshImageOptions mm;
    mm.title = "Mesh by material";
    mm.category_names = md.material_names;
    std::vector<double> mat(md.mesh.material.begin(), md.mesh.material.end());
    render::mesh_png(c.file("mesh_material.png"), md.mesh, mat, mm);
    add("mesh_material.png", "Modified-DEM clusters by material: horizons, units and reservoir outlines are mesh edges.");
    for (std::size_t k = 1; k < md.steps.size(); ++k) {
      const geomech::MeshStep& m0 = md.steps[0];
      const geomech::MeshStep& mk = md.steps[k];
      std::vector<double> dszz(mk.cluster_szz.size());
      for (std::size_t e = 0; e < dszz.size(); ++e) dszz[e] = mk.cluster_szz[e] - m0.cluster_szz[e];
      render::MeshImageOptions ms;
      ms.title = fmt::format("Total vertical stress change on the clusters, {}", s.schedule[k - 1].name);
      ms.colorbar_label = "d sigma_zz (MPa)";
      ms.value_scale = 1e-6;
      ms.diverging = true;
      // Displacement vectors on a sparse subset of nodes (about 400).
      const std::size_t stride = std::max<std::size_t>(1, mk.node_ux.size() / 400);
      for (std::size_t i = 0; i < mk.node_ux.size(); i += stride)
        ms.arrows.push_back({md.mesh.nodes[i][0], md.mesh.nodes[i][1], mk.node_ux[i], mk.node_uz[i]});
      double umax = 0;
      for (std::size_t i = 0; i < mk.node_ux.size(); ++i) umax = std::max(umax, std::hypot(mk.node_ux[i], mk.node_uz[i]));
      ms.arrow_label = fmt::format("displacement (largest {:.3g} cm)", umax * 100);
      const std::string name = fmt::format("mesh_dszz_step_{}.png", k);
      render::mesh_png(c.file(name), md.mesh, dszz, ms);
      add(name, "Total vertical stress change per cluster (compression positive) and nodal displacement vectors.");
      if (!mk.cluster_failure.empty()) render_cracks(c, md, k, add);
    }
  }
  if (s.outputs.seismic) {
    load_seismic(c);
    for (std::size_t k = 0; k < c.n_steps(); ++k) {
      render::ImageOptions o;
      o.title = k == 0 ? "Base zero-offset section" : fmt::format("Monitor zero-offset section, {}", s.schedule[k - 1].name);
      o.colorbar_label = "amplitude";
      o.seismic_gray = true;
      render::section_png(c.file(fmt::format("section_step_{}.png", k)), (*c.sections)[k], o);
      add(fmt::format("section_step_{}.png", k), k == 0 ? "Base exploding-reflector section." : "Monitor exploding-reflector section.");
    }
    if (s.survey.type == "shots") render_shot_gathers(c, add);
  }
  if (s.outputs.timeshift) {
    load_attributes(c);
    for (std::size_t k = 1; k < c.n_steps(); ++k) {
      render::ImageOptions o;
      o.title = fmt::format("Time shift (monitor - base: + slowdown, - speed-up), {}", s.schedule[k - 1].name);
      o.colorbar_label = "dt (ms)";
      o.value_scale = 1e3;
      o.diverging = true;
      const seismic::TimeshiftSettings tso = timeshift_settings(s);
      const std::string method = tso.method == seismic::TimeshiftMethod::dw ? "dynamic warping" : "cross-correlation";
      load_seismic(c);
      o.wiggle = &(*c.sections)[0];  // the base section's reflectors over the shifts
      render::field_png(c.file(fmt::format("timeshift_step_{}.png", k)), (*c.timeshift)[k - 1], o);
      {
        // Two scales side by side: the overburden's fraction of a millisecond saturates the
        // reservoir's tens of ms on the left; the full range on the right.
        const double over = c.result.numbers.max_timeshift_true_above;
        if (over > 0) {
          render::ImageOptions left = o;
          left.title = fmt::format("Time shift, overburden scale (+/-{:.2g} ms, saturated beyond)", 2 * over * 1e3);
          left.vmax = 2 * over * 1e3;
          render::ImageOptions right = o;
          right.title = "Time shift, full scale";
          const std::string l = c.file(".timeshift_left.png"), r = c.file(".timeshift_right.png");
          render::field_png(l, (*c.timeshift)[k - 1], left);
          render::field_png(r, (*c.timeshift)[k - 1], right);
          render::join_horizontally(l, r, c.file(fmt::format("timeshift_panels_step_{}.png", k)));
          fs::remove(l);
          fs::remove(r);
          add(fmt::format("timeshift_panels_step_{}.png", k), "The measured time shift on two colour scales: the overburden's (left, twice its largest true shift; the reservoir saturates) and the full range (right); the base section's traces drawn over both.");
        }
      }
      add(fmt::format("timeshift_step_{}.png", k), fmt::format("Measured time shift by {}; positive = monitor later (slowdown). {}.", method, seismic::describe(tso)));
      {
        // Masked by quality: grey where the aligned base and monitor correlate below 0.5 or
        // carry no energy (the shift there is interpolated, not measured).
        Field masked = (*c.timeshift)[k - 1];
        const Field& q = (*c.quality)[k - 1];
        for (std::size_t i = 0; i < masked.data.size(); ++i)
          if (!(q.data[i] >= tso.min_quality)) masked.data[i] = NAN;
        o.title = fmt::format("Time shift where measured (quality >= {:g}), {}", tso.min_quality, s.schedule[k - 1].name);
        o.wiggle = nullptr;
        render::field_png(c.file(fmt::format("timeshift_masked_step_{}.png", k)), masked, o);
        add(fmt::format("timeshift_masked_step_{}.png", k), fmt::format("The measured time shift where the data determine it: grey where the quality (local correlation of base and aligned monitor, Hann window {:g} ms) is below {:g} or the window is silent; between events the shift is interpolated.", tso.window * 1e3, tso.min_quality));
        render::ImageOptions qo;
        qo.title = fmt::format("Time-shift quality, {}", s.schedule[k - 1].name);
        qo.colorbar_label = "correlation after alignment";
        qo.vmin = -1;
        qo.vmax = 1;
        render::field_png(c.file(fmt::format("timeshift_quality_step_{}.png", k)), q, qo);
        add(fmt::format("timeshift_quality_step_{}.png", k), "Quality per estimate: normalised correlation of the base and the monitor aligned by the measured shift (0 where silent).");
        render::ImageOptions so;
        so.title = fmt::format("Time strain d(dt)/dt, {}", s.schedule[k - 1].name);
        so.colorbar_label = "time strain (%)";
        so.value_scale = 100;
        so.diverging = true;
        so.wiggle = &(*c.sections)[0];
        render::field_png(c.file(fmt::format("timestrain_step_{}.png", k)), (*c.timestrain)[k - 1], so);
        add(fmt::format("timestrain_step_{}.png", k), fmt::format("Time strain from the measured shift (smoothed +/-{:g} ms, central differences); positive = slowdown.", tso.strain_smoothing * 1e3));
      }
      {
        render::ImageOptions no;
        no.title = fmt::format("NRMS (monitor vs base, {:g} ms windows), {}", tso.window * 1e3, s.schedule[k - 1].name);
        no.colorbar_label = "NRMS (%)";
        no.vmin = 0;
        no.vmax = 200;
        render::field_png(c.file(fmt::format("nrms_step_{}.png", k)), (*c.nrms)[k - 1], no);
        add(fmt::format("nrms_step_{}.png", k), "NRMS = 200 RMS(m - b) / (RMS(m) + RMS(b)) in windows along each trace: 0 identical, 141 uncorrelated; grey where silent.");
        no.title = fmt::format("Predictability (lags up to {:g} ms), {}", predictability_lag(tso, (*c.nrms)[k - 1].grid) * 1e3, s.schedule[k - 1].name);
        no.colorbar_label = "predictability (%)";
        no.vmax = 100;
        render::field_png(c.file(fmt::format("predictability_step_{}.png", k)), (*c.predictability)[k - 1], no);
        add(fmt::format("predictability_step_{}.png", k), "Predictability (Kragh & Christie 2002): 100 where the monitor is the base shifted within the lag range, low where the waveforms differ.");
      }
      if (c.avo) {
        const auto& [r0b, gb] = (*c.avo)[0];
        const auto& [r0m, gm] = (*c.avo)[k];
        render::Curve pts{"traces on the horizon", {}, {}};
        for (std::size_t j = 0; j < r0b.values.size(); ++j) {
          const double d0 = r0m.values[j] - r0b.values[j], dg = gm.values[j] - gb.values[j];
          if (!std::isfinite(d0) || !std::isfinite(dg)) continue;
          pts.x.push_back(d0);
          pts.y.push_back(dg);
          pts.x.push_back(NAN);  // a point each: a scatter plot
          pts.y.push_back(NAN);
        }
        if (!pts.x.empty()) {
          render::CurveOptions co;
          co.title = fmt::format("AVO change at the {}, {}: gradient against intercept", s.survey.avo_horizon, s.schedule[k - 1].name);
          co.x_label = "d R0 (monitor - base)";
          co.y_label = "d G";
          co.x_scale = 1.0;
          render::curves_png(c.file(fmt::format("avo_crossplot_step_{}.png", k)), {pts}, co);
          add(fmt::format("avo_crossplot_step_{}.png", k), "AVO intercept change against gradient change (R = R0 + G sin^2 theta fitted to the zero-offset and angle stacks per trace).");
        }
        render::CurveOptions po;
        po.title = fmt::format("AVO intercept and gradient along the {}, {}", s.survey.avo_horizon, s.schedule[k - 1].name);
        po.y_label = "R0, G";
        auto profile = [](const std::string& label, const Profile& p) {
          render::Curve cv{label, {}, {}};
          for (std::size_t j = 0; j < p.values.size(); ++j) cv.x.push_back(p.x0 + j * p.dx), cv.y.push_back(p.values[j]);
          return cv;
        };
        try {
          render::curves_png(c.file(fmt::format("avo_profiles_step_{}.png", k)),
                             {profile("R0 base", r0b), profile("R0 monitor", r0m), profile("G base", gb), profile("G monitor", gm)}, po);
          add(fmt::format("avo_profiles_step_{}.png", k), "AVO intercept R0 and gradient G of the horizon along x, base and monitor.");
        } catch (const InputError&) {
          // no trace crosses the horizon: nothing to draw
        }
      }
      o.title = fmt::format("Vertical-incidence time shift from the models, {}", s.schedule[k - 1].name);
      render::field_png(c.file(fmt::format("timeshift_true_step_{}.png", k)), (*c.timeshift_true)[k - 1], o);
      add(fmt::format("timeshift_true_step_{}.png", k), "timeshift_true: two-way vertical traveltime change computed from base and monitor models.");
      // Time shift down the trace over the reservoir centre: the overburden's fraction of a
      // millisecond is invisible on the section's colour scale.
      const Field& ts = (*c.timeshift)[k - 1];
      const Field& tt = (*c.timeshift_true)[k - 1];
      const int j = centre_trace(s, ts.grid);
      render::Curve measured{"timeshift (" + method + ")", {}, {}}, truth{"timeshift_true (vertical, from the models)", {}, {}};
      for (int r = 0; r < ts.grid.nz; ++r) {
        measured.x.push_back(ts.grid.z(r));
        measured.y.push_back(ts(r, j) * 1e3);
        truth.x.push_back(ts.grid.z(r));
        truth.y.push_back(tt(r, j) * 1e3);
      }
      render::CurveOptions tco;
      tco.title = fmt::format("Time shift at x = {:.3g} km (reservoir centre), {}", ts.grid.x(j) * 1e-3, s.schedule[k - 1].name);
      tco.x_label = "t (s)";
      tco.x_scale = 1.0;
      tco.y_label = "dt (ms)";
      render::curves_png(c.file(fmt::format("timeshift_trace_step_{}.png", k)), {measured, truth}, tco);
      add(fmt::format("timeshift_trace_step_{}.png", k), "Measured and model time shift down the centre trace.");
      // The overburden part alone, on its own scale.
      render::Curve m_above{"timeshift (" + method + ")", {}, {}}, t_above{"timeshift_true", {}, {}};
      const Field& vp0 = (*c.models)[0].vp;
      double top = 0, bottom = 0;
      if (!polygon_vertical_extent(s.reservoir.polygon, ts.grid.x(j), top, bottom)) continue;  // trace misses a non-convex reservoir
      const int col = std::clamp(static_cast<int>(std::lround((ts.grid.x(j) - vp0.grid.x0) / vp0.grid.dx)), 0, vp0.grid.nx - 1);
      const double t_top = seismic::two_way_time(vp0, col, top);
      for (int r = 0; r < ts.grid.nz && ts.grid.z(r) <= t_top; ++r) {
        m_above.x.push_back(ts.grid.z(r));
        m_above.y.push_back(ts(r, j) * 1e3);
        t_above.x.push_back(ts.grid.z(r));
        t_above.y.push_back(tt(r, j) * 1e3);
      }
      tco.title = fmt::format("Overburden time shift at x = {:.3g} km, down to the reservoir top", ts.grid.x(j) * 1e-3);
      render::curves_png(c.file(fmt::format("timeshift_overburden_step_{}.png", k)), {m_above, t_above}, tco);
      add(fmt::format("timeshift_overburden_step_{}.png", k), "The overburden time shift (stretch and R-factor slowdown) down to the reservoir-top reflection; measured values between reflectors are interpolated.");
    }
  }
  // Relative shear displacement along the faults, the last step (thesis Figs 2.14, 5.13).
  if (!c.geo->faults.empty() && c.n_steps() > 1) {
    std::vector<render::Curve> cv;
    for (const auto& f : c.geo->faults) {
      render::Curve k{f.name, {}, f.z};
      for (double v : f.rsd.back()) k.x.push_back(v);
      cv.push_back(std::move(k));
    }
    render::CurveOptions o;
    o.title = fmt::format("Relative shear displacement along the faults, {}", s.schedule.back().name);
    o.x_label = "RSD (mm), along the fault from its first point";
    o.x_scale = 1e3;
    o.y_label = "z (m)";
    o.invert_y = true;
    render::curves_png(c.file("fault_rsd.png"), cv, o);
    add("fault_rsd.png", c.s.geomech.engine == "particles"
                             ? "Relative shear displacement across each fault (the mean displacement along the fault of the two "
                               "lattice lines of disks either side of its band, from step 0) against depth: how far it slid "
                               "(docs/geomech.md \"Faults of particles\")."
                             : "Relative shear displacement across each fault (the displacement 1.5 mesh sizes either side, along "
                               "the fault) against depth: how far it slid (docs/geomech.md \"Faults\").");
  }
  // The analytic failure regimes of the reservoir (thesis §5.2-5.3; `fourd regime`).
  for (const Figure& f : render_regime(regime_report(s), c.dir)) figs.push_back(f);
  return figs;
}

// The program is part of every stage's inputs: a rebuilt binary may compute differently, so
// its modification time enters the hashes (an unchanged binary and scene reuse everything).
std::string program_identity() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "unknown";
  const auto t = fs::last_write_time(exe, ec);
  if (ec) return exe.string();
  return fmt::format("{}@{}", exe.string(), t.time_since_epoch().count());
}

}  // namespace

namespace {

// FourD's own output names (the stage files, the SEG-Y, VTU and figure names the stages write).
bool fourd_output_name(const std::string& name) {
  static const std::regex pattern(
      "(geomech|rockphys|seismic|attributes)\\.h5|report\\.html|render\\.hash|"
      "(zero_offset|timeshift|timestrain|angle_[0-9.]+|shots_(vx|vz|p))_step_[0-9]+\\.sgy|mesh_step_[0-9]+\\.vtu|(particles|contacts)_step_[0-9]+\\.vtp|"
      "(vp_base|subsidence|compaction|mesh_quality|mesh_material|regime_tensile|regime_envelope_h|regime_shear|fault_rsd)\\.png|"
      "(dvp|dsigma_zz_eff|mesh_dszz|section|timeshift|timeshift_true|timeshift_trace|timeshift_overburden|"
      "timeshift_masked|timeshift_quality|timestrain|nrms|predictability|avo_crossplot|avo_profiles|timeshift_panels|"
      "dvp_overburden|dsigma_mean_depth|dsigma_mean_horizon|cracks|crack_density|dvp_cracks|shot_gather)_step_[0-9]+\\.png|"
      "compare\\.json|compare_synthetic\\.h5|compare_side_by_side\\.png|compare_difference\\.png");
  return std::regex_match(name, pattern);
}

// Outputs that no stage of this run vouches for, left by another scene or by options since
// turned off, are removed, so that the directory holds this scene's outputs only. Only in a
// FourD output directory (one that had DIR/.fourd before this run), and only files that an
// earlier manifest listed or that carry FourD's own output names: a user's base.sgy or
// figures elsewhere in the folder are left alone. Removals are reported (also with --quiet).
void remove_foreign_outputs(Context& c, const std::set<std::string>& listed_before) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(c.dir, ec)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (c.produced.count(name) || !(listed_before.count(name) || fourd_output_name(name))) continue;
    std::error_code rm;
    fs::remove(entry.path(), rm);
    if (rm) fmt::print(stderr, "warning: {}: could not remove {} ({}), which this scene does not produce\n", c.dir, name, rm.message());
    else fmt::print(stderr, "removed {}: not an output of this scene\n", (fs::path(c.dir) / name).string());
  }
}

// Every file name the manifests in DIR/.fourd list (empty when DIR is not a FourD output yet).
std::set<std::string> listed_in_manifests(const std::string& dir, bool& is_fourd_dir) {
  std::set<std::string> names;
  is_fourd_dir = fs::is_directory(fs::path(dir) / ".fourd");
  for (const char* st : {"geomech", "rockphys", "seismic", "attributes", "render"})
    if (const auto m = read_manifest(dir, st))
      for (const auto& e : m->files) names.insert(e.name);
  return names;
}

RunResult run_stages(const scene::Scene& s, const RunOptions& opt) {
  Context c{s, opt.out_dir, opt.verbose, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  say(c, fmt::format("fourd run {} -> {}", s.path, opt.out_dir));
  // Which static moduli each material got, and from where (issue 9).
  for (const auto& [n, m] : s.materials) {
    const double E = m.E.value_or(s.geomech.E), nu = m.nu.value_or(s.geomech.nu);
    say(c, fmt::format("  moduli of {}: static E {:.3g} GPa ({}), nu {:.3g} ({}); dynamic E {:.3g} GPa, nu {:.3g} (Vp {:g}, "
                       "Vs {:g} m/s, rho {:g} kg/m^3)", n, E * 1e-9, m.E_source, nu, m.nu_source,
                       m.vs > 0 ? scene::dynamic_young(m.vp, m.vs, m.rho) * 1e-9 : 0.0,
                       m.vs > 0 ? scene::dynamic_poisson(m.vp, m.vs) : 0.5, m.vp, m.vs, m.rho));
  }
  // Where t = 0 is, and the water column.
  if (s.water.cells > 0) {
    const double d = s.water.modelled_depth(s.seismic_grid.dx);
    say(c, fmt::format("  datum: sea level; water {:g} m ({} cells), {:.1f} m/s, {:.1f} kg/m^3 ({}), two-way time {:.1f} ms; "
                       "seabed reflection {}", d, s.water.cells, s.water.velocity, s.water.density, s.water.source,
                       2e3 * d / s.water.velocity, s.water.seabed_reflection ? "modelled" : "muted"));
  } else {
    say(c, fmt::format("  datum: {}; t = 0 is the {}{}", s.survey.datum, s.survey.datum == "ground" ? "ground" : "seabed",
                       s.survey.datum == "sea_level" ? fmt::format(" (no water column: the water filling its subsidence, {:.1f} m/s, "
                                                                   "is a static per trace)", s.water.velocity)
                                                     : ""));
  }
  if (opt.verbose)
    for (const auto& w : scene::warnings(s)) fmt::print(stderr, "warning: {}\n", w);  // not with --quiet
  bool fourd_dir = false;
  const std::set<std::string> listed_before = listed_in_manifests(c.dir, fourd_dir);
  const std::string program = program_identity() + "|";
  const std::string hg = hash_hex(program + scene::geomech_inputs(s));
  const std::string hr = hash_hex(program + scene::rockphys_inputs(s));
  const std::string hs = hash_hex(program + scene::seismic_inputs(s));
  const std::string ha = hash_hex(program + scene::attributes_inputs(s));
  const std::string hrender = hash_hex(program + scene::attributes_inputs(s) + scene::strength_inputs(s) +
      fmt::format("render v2 {} {} {} {}", s.outputs.seismic, s.outputs.timeshift, s.outputs.png, s.outputs.report));

  using Names = std::vector<std::string>;
  Names geo_files{"geomech.h5"};
  if (s.geomech.engine == "mdem")
    for (std::size_t k = 0; k < c.n_steps(); ++k) geo_files.push_back(fmt::format("mesh_step_{}.vtu", k));
  if (s.geomech.engine == "particles")
    for (std::size_t k = 0; k < c.n_steps(); ++k)
      for (const char* what : {"particles", "contacts"}) geo_files.push_back(fmt::format("{}_step_{}.vtp", what, k));
  stage(c, "geomech", hg, geo_files, true, "", [&] { return run_geomech(c, hg); });
  stage(c, "rockphys", hr, {"rockphys.h5"}, true, "", [&] { run_rockphys(c, hr); return Names{}; });
  Names seis_files{"seismic.h5"};
  if (s.outputs.segy)
    for (std::size_t k = 0; k < c.n_steps(); ++k) {
      seis_files.push_back(segy_name("zero_offset", k));
      for (double a : s.survey.angles) seis_files.push_back(segy_name(angle_name(a), k));
      if (s.survey.type == "shots")
        for (const std::string& q : shot_components(s)) seis_files.push_back(shots_segy_name(q, k));
    }
  stage(c, "seismic", hs, seis_files, s.outputs.seismic, "outputs.seismic = false", [&] { run_seismic(c, hs); return Names{}; });
  Names attr_files{"attributes.h5"};
  if (s.outputs.segy)
    for (std::size_t k = 1; k < c.n_steps(); ++k) {
      attr_files.push_back(segy_name("timeshift", k));
      attr_files.push_back(segy_name("timestrain", k));
    }
  stage(c, "attributes", ha, attr_files, s.outputs.timeshift, "outputs.timeshift = false",
        [&] { run_attributes(c, ha); return Names{}; });

  // Comparison with a field section, when the scene names one (apps/compare.h).
  std::string hcompare;
  if (s.compare) {
    const scene::Compare& cp = *s.compare;
    std::string key = fmt::format("compare v1|{}|{}|{}|{}|{:.17g}|{}|{:.17g}|{}|", cp.field, file_checksum(cp.field),
                                  cp.what, cp.dataset, cp.field_scale, cp.align, cp.max_time_shift, cp.max_trace_lag);
    for (const auto& [k, v] : cp.numbers) key += fmt::format("{}={:.17g}|", k, v);
    for (const auto* l : {&cp.png_box, &cp.png_colorbar, &cp.png_range})
      for (double v : *l) key += fmt::format("{:.17g},", v);
    hcompare = hash_hex(program + scene::attributes_inputs(s) + key);
  }
  const bool compare_possible = s.compare && (s.compare->what == "monitor" || s.compare->what == "difference" ? s.outputs.seismic
                                                                                                             : s.outputs.timeshift);
  stage(c, "compare", hcompare, {"compare.json", "compare_side_by_side.png", "compare_difference.png"}, compare_possible,
        s.compare ? "the synthetic it compares is not computed" : "no [compare] field section", [&] {
          return run_compare_stage(c);
        });
  if (s.compare && compare_possible) read_compare_numbers(c);

  // Render and report: a stage like the others, whose file list is known once it has run.
  key_numbers(c);
  const auto t0 = Clock::now();
  StageReport rep{"render", "", "", 0};
  stage(c, "render", hrender, s.outputs.report ? Names{"report.html"} : Names{}, s.outputs.png, "outputs.png = false", [&] {
    const std::vector<Figure> figs = render_all(c);
    Names names;
    for (const Figure& f : figs) names.push_back(f.file);
    rep.status = "ran";
    rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    c.result.stages.push_back(rep);  // the report lists the render stage too
    std::vector<Figure> report_figs = figs;
    if (c.result.numbers.compared) {
      report_figs.push_back({"compare_side_by_side.png", fmt::format("The synthetic ({}) beside the field section {} on one colour scale.", s.compare->what, s.compare->field)});
      report_figs.push_back({"compare_difference.png", "Synthetic minus field on the same scale."});
    }
    if (s.outputs.report) write_report(c.file("report.html"), s, c.result, report_figs);
    c.result.stages.pop_back();
    return names;
  }, true);
  if (fourd_dir) remove_foreign_outputs(c, listed_before);
  if (s.outputs.report) c.result.report_path = c.file("report.html");
  const KeyNumbers& kn = c.result.numbers;
  say(c, fmt::format("largest {}, largest {}", surface_words(kn.surface_uz_extreme), compaction_words(kn.compaction_extreme)));
  if (s.outputs.timeshift)
  {
    say(c, fmt::format("max |time shift| above the reservoir {:.3g} ms (true {:.3g} ms), below it {:.3g} ms ({})",
                       kn.max_timeshift_above * 1e3, kn.max_timeshift_true_above * 1e3, kn.max_timeshift_below * 1e3,
                       s.timeshift.method));
    say(c, fmt::format("timeshift - timeshift_true at {} reflector events: RMS {:.3g} ms ({:.2g} % of the largest "
                       "true shift there, {:.3g} ms), 99th percentile {:.3g} ms, largest {:.3g} ms, {:.3g} ms above the "
                       "reservoir; largest jump between samples {:.3g} ms",
                       kn.events, kn.rms_timeshift_error * 1e3,
                       kn.max_timeshift_true_events > 0 ? 100 * kn.rms_timeshift_error / kn.max_timeshift_true_events : 0.0,
                       kn.max_timeshift_true_events * 1e3, kn.p99_timeshift_error * 1e3, kn.max_timeshift_error * 1e3,
                       kn.rms_timeshift_error_above * 1e3, kn.largest_jump * 1e3));
    say(c, fmt::format("NRMS between base and monitor over the whole section {:.3g} %", kn.nrms));
    for (const auto& r : kn.r_factors)
      say(c, fmt::format("R-factor of {} ({}): measured {:.3g} +/- {:.2g}, from timeshift_true {:.3g}, scene {} "
                         "({} traces, |mean strain| up to {:.2g})",
                         r.layer, r.material, r.measured, r.measured_error, r.from_truth,
                         std::isfinite(r.scene) ? fmt::format("{:g}", r.scene) : std::string("- (stress model)"), r.traces,
                         r.max_strain));
  }
  for (const auto& r : kn.implied_r)
    say(c, fmt::format("R implied by the models in {} {} the reservoir: {:.3g} ({} cells)", r.material,
                       r.in_reservoir ? "inside" : "outside", r.r, r.cells));
  if (!kn.avo_horizon.empty())
    say(c, fmt::format("AVO at the {} on the centre trace: R0 {:.4f} -> {:.4f} (dR0 {:+.4f}), G {:.4f} -> {:.4f} (dG {:+.4f})",
                       kn.avo_horizon, kn.avo_r0_base, kn.avo_r0_monitor, kn.avo_r0_monitor - kn.avo_r0_base, kn.avo_g_base,
                       kn.avo_g_monitor, kn.avo_g_monitor - kn.avo_g_base));
  if (kn.compared)
    say(c, fmt::format("against the field section {}: Pearson {:.3f}, sign agreement {:.3f}, NRMS {:.3g} %, L2 misfit {:.3f}",
                       s.compare->field, kn.compare_pearson, kn.compare_sign_agreement, kn.compare_nrms, kn.compare_l2));
  if (s.outputs.timeshift && std::isfinite(kn.centre_x))
    say(c, fmt::format("centre trace x = {:.4g} km: time shift at the reservoir top {:.3g} ms, a {} (true {:.3g} ms), "
                       "below the reservoir {:.3g} ms, a {} (true {:.3g} ms)",
                       kn.centre_x * 1e-3, kn.centre_top_measured * 1e3, shift_word(kn.centre_top_measured),
                       kn.centre_top_true * 1e3, kn.centre_below_measured * 1e3, shift_word(kn.centre_below_measured),
                       kn.centre_below_true * 1e3));
  return c.result;
}

}  // namespace

RunResult run_scene(const scene::Scene& s, const RunOptions& opt) {
  // Memory before work: refused up front, nothing written.
  const RunEstimate est = estimate_run(s);
  if (const std::string p = memory_problem(est, physical_memory_bytes()); !p.empty())
    throw InputError(fmt::format("{}: {}", s.path, p));
  if (opt.verbose) {
    std::string parts;
    for (const auto& st : est.stages) parts += fmt::format("{}{} {}", parts.empty() ? "" : ", ", st.stage, format_bytes(st.bytes));
    fmt::print("estimate: {} of memory ({}){}\n", format_bytes(est.peak_bytes), parts,
               est.fd_cell_updates > 0 ? fmt::format("; FD {:.2g} cell updates{}", est.fd_cell_updates,
                                                     est.fd_steps > 0 ? fmt::format(", {:.0f} steps per model", est.fd_steps) : "")
                                       : "");
  }
  // A run that fails before its first stage is written leaves no output directory behind
  // (stages write atomically, so a failed stage leaves nothing of itself either).
  const bool existed = fs::exists(opt.out_dir);
  fs::create_directories(opt.out_dir);
  try {
    return run_stages(s, opt);
  } catch (...) {
    std::error_code ec;
    if (!existed && fs::is_empty(opt.out_dir, ec) && !ec) fs::remove(opt.out_dir, ec);
    throw;
  }
}

}  // namespace fourd::apps
