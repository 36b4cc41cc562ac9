#include "apps/validate.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "apps/render.h"
#include "core/error.h"
#include "geomech/validation.h"
#include "seismic/validation.h"
#include "apps/particles_velocity.h"

namespace fs = std::filesystem;

namespace fourd::apps {

std::vector<validation::Case> all_validation_cases() {
  std::vector<validation::Case> cases = geomech::validation_cases();
  for (auto& c : seismic::validation_cases()) cases.push_back(std::move(c));
  cases.push_back({"particles.hertz_mindlin_3_49",
                   "thesis §3.6: contact stiffnesses from each contact's force by Hertz-Mindlin (3.49)-(3.52), (3.14) per "
                   "control volume: a compressed hexagonal cell against the closed form, a random cell under uniaxial strain",
                   particles_hertz_mindlin_3_49});
  return cases;
}

void list_validation_cases(std::ostream& out) {
  for (const auto& c : all_validation_cases()) fmt::print(out, "{:<26} {}\n", c.name, c.description);
}

namespace {

std::vector<validation::Case> select(const std::vector<std::string>& names) {
  const std::vector<validation::Case> all = all_validation_cases();
  if (names.empty()) return all;
  std::vector<validation::Case> picked;
  for (const std::string& n : names) {
    bool found = false;
    for (const auto& c : all) {
      const bool match = c.name == n || (!n.empty() && n.back() == '.' && c.name.rfind(n, 0) == 0);
      if (match) {
        picked.push_back(c);
        found = true;
      }
    }
    if (!found) {
      std::string known;
      for (const auto& c : all) known += "\n  " + c.name;
      throw InputError(fmt::format("validate: no case \"{}\" (fourd validate --list); the cases are:{}", n, known));
    }
  }
  return picked;
}

std::string num(double v) { return fmt::format("{:.4g}", v); }

}  // namespace

int run_validation(const std::vector<std::string>& names, const std::string& out_dir, std::ostream& out) {
  return run_cases(select(names), out_dir, out);
}

int run_cases(const std::vector<validation::Case>& cases, const std::string& out_dir, std::ostream& out) {
  nlohmann::json summary = nlohmann::json::object();
  summary["cases"] = nlohmann::json::array();
  int n_fail = 0, n_figures = 0;
  for (const auto& c : cases) {
    fmt::print(out, "== {}: {}\n", c.name, c.description);
    out.flush();
    const auto t0 = std::chrono::steady_clock::now();
    validation::Result r;
    try {
      r = c.run();
    } catch (const std::exception& e) {  // a case that cannot finish fails, the others still run
      r.figures.push_back({"case ran to completion", 0, 1, 0, validation::Compare::absolute, "1"});
      r.notes.push_back(fmt::format("the case stopped: {}", e.what()));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& t : r.tables) {
      fmt::print(out, "  {}\n", t.title);
      std::vector<std::size_t> w(t.columns.size(), 0);
      for (std::size_t j = 0; j < t.columns.size(); ++j) w[j] = t.columns[j].size();
      for (const auto& row : t.rows)
        for (std::size_t j = 0; j < row.size() && j < w.size(); ++j) w[j] = std::max(w[j], row[j].size());
      auto line = [&](const std::vector<std::string>& cells) {
        std::string s = "   ";
        for (std::size_t j = 0; j < w.size(); ++j) s += fmt::format(" {:>{}}", j < cells.size() ? cells[j] : "", w[j]);
        fmt::print(out, "{}\n", s);
      };
      line(t.columns);
      for (const auto& row : t.rows) line(row);
    }
    fmt::print(out, "  {:<56} {:>11} {:>11} {:>16}  {}\n", "figure", "measured", "reference", "tolerance", "result");
    nlohmann::json jf = nlohmann::json::array();
    for (const auto& f : r.figures) {
      ++n_figures;
      const bool ok = f.pass();
      fmt::print(out, "  {:<56} {:>11} {:>11} {:>16}  {}\n", f.name, num(f.measured), num(f.reference),
                 fmt::format("{} {}", validation::compare_name(f.compare), num(f.tolerance)), ok ? "PASS" : "FAIL");
      jf.push_back({{"name", f.name},
                    {"measured", f.measured},
                    {"reference", f.reference},
                    {"tolerance", f.tolerance},
                    {"compare", validation::compare_name(f.compare)},
                    {"unit", f.unit},
                    {"pass", ok}});
    }
    for (const auto& n : r.notes) fmt::print(out, "  note: {}\n", n);
    nlohmann::json jp = nlohmann::json::array();
    if (!r.plots.empty()) fs::create_directories(out_dir);
    for (const auto& p : r.plots) {
      std::string stem = c.name + "_" + p.name;
      std::replace(stem.begin(), stem.end(), '.', '_');
      const fs::path png = fs::path(out_dir) / (stem + ".png");
      std::vector<render::Curve> curves;
      for (const auto& pc : p.curves) curves.push_back({pc.label, pc.x, pc.y});
      render::CurveOptions o;
      o.title = p.title;
      o.x_label = p.x_label;
      o.y_label = p.y_label;
      o.x_scale = 1.0;
      render::curves_png(png.string(), curves, o);
      fmt::print(out, "  plot: {}\n", png.string());
      jp.push_back(png.filename().string());
    }
    const bool ok = r.pass();
    if (!ok) ++n_fail;
    fmt::print(out, "  {} ({:.1f} s)\n\n", ok ? "PASS" : "FAIL", seconds);
    nlohmann::json jt = nlohmann::json::array();
    for (const auto& t : r.tables) jt.push_back({{"title", t.title}, {"columns", t.columns}, {"rows", t.rows}});
    summary["cases"].push_back({{"name", c.name},
                                {"description", c.description},
                                {"pass", ok},
                                {"seconds", seconds},
                                {"figures", jf},
                                {"tables", jt},
                                {"notes", r.notes},
                                {"plots", jp}});
  }
  summary["pass"] = n_fail == 0;
  fs::create_directories(out_dir);
  const fs::path path = fs::path(out_dir) / "summary.json";
  const fs::path tmp = fs::path(out_dir) / ".summary.json.tmp";
  {
    std::ofstream f(tmp);
    f << summary.dump(2) << "\n";
    if (!f) throw InputError(fmt::format("validate: cannot write {}", tmp.string()));
  }
  fs::rename(tmp, path);
  fmt::print(out, "{} of {} cases passed ({} figures); wrote {}\n", cases.size() - n_fail, cases.size(), n_figures,
             path.string());
  return n_fail == 0 ? 0 : 1;
}

}  // namespace fourd::apps
