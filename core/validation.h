#pragma once
// Built-in validation cases (DESIGN.md: "the physics and its validation cases live in the
// module"; `fourd validate` runs them, the tests run the same cases). A case computes figures,
// each a measured value beside its reference and a tolerance whose size the case justifies,
// and optionally tables (convergence studies, parameter sweeps) a user reads alongside.
#include <functional>
#include <string>
#include <vector>

namespace fourd::validation {

// How a figure passes:
//   absolute:  |measured - reference| <= tolerance
//   relative:  |measured - reference| <= tolerance * |reference|
//   at_most:   measured <= tolerance (an error or misfit; reference is what it is measured
//              against, printed for context, usually 0)
enum class Compare { absolute, relative, at_most };

struct Figure {
  std::string name;   // what is measured, e.g. "surface subsidence, max error / max"
  double measured = 0, reference = 0, tolerance = 0;
  Compare compare = Compare::absolute;
  std::string unit;   // of measured and reference ("1" for dimensionless)
  bool pass() const;  // false for a non-finite measured value
};

struct Table {
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

// A line plot a case asks for (apps renders it to DIR/<case>_<name>.png with axes and a
// legend). x and y in the plotted units.
struct Plot {
  std::string name;  // file-name part, [a-z0-9_]
  std::string title, x_label, y_label;
  struct Curve {
    std::string label;
    std::vector<double> x, y;
  };
  std::vector<Curve> curves;
};

struct Result {
  std::vector<Figure> figures;
  std::vector<Table> tables;
  std::vector<Plot> plots;
  std::vector<std::string> notes;  // what was run (mesh sizes, solver logs)
  bool pass() const;               // every figure passes, and there is at least one
};

struct Case {
  std::string name;         // "module.case", e.g. "mdem.explicit_vs_fem"
  std::string description;  // one line: the setting and the reference
  std::function<Result()> run;
};

const char* compare_name(Compare c);  // "abs", "rel", "at most"

}  // namespace fourd::validation
