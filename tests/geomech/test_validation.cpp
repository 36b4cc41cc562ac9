// The geomech validation cases (geomech/validation.h), the same that `fourd validate` runs:
// every figure within its tolerance. The figures, references and tolerances (with their
// reasons) are in the cases; docs/validation.md quotes them.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include "geomech/validation.h"

using namespace fourd;

TEST_CASE("every geomech validation case passes (fourd validate mdem.)", "[geomech][validation]") {
  for (const validation::Case& c : geomech::validation_cases()) {
    const validation::Result r = c.run();
    REQUIRE_FALSE(r.figures.empty());
    for (const validation::Figure& f : r.figures) {
      INFO(fmt::format("{}: {} = {:.6g}, reference {:.6g}, {} {:.3g}", c.name, f.name, f.measured, f.reference,
                       validation::compare_name(f.compare), f.tolerance));
      CHECK(f.pass());
    }
  }
}

TEST_CASE("a validation figure fails on a non-finite value and on each comparison's bound", "[core]") {
  using validation::Compare;
  CHECK(validation::Figure{"x", 1.05, 1.0, 0.1, Compare::relative, "1"}.pass());
  CHECK_FALSE(validation::Figure{"x", 1.2, 1.0, 0.1, Compare::relative, "1"}.pass());
  CHECK_FALSE(validation::Figure{"x", -1.05, -1.0, 0.01, Compare::absolute, "1"}.pass());
  CHECK(validation::Figure{"x", 1e-4, 0.0, 1e-3, Compare::at_most, "1"}.pass());
  CHECK_FALSE(validation::Figure{"x", NAN, 0.0, 1e-3, Compare::at_most, "1"}.pass());
  CHECK_FALSE(validation::Result{}.pass());
}
