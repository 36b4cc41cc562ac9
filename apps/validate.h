#pragma once
// `fourd validate [CASE...] [--list] [--out DIR]`: the modules' built-in validation cases
// (core/validation.h) run and printed as a table of case, figure, measured, reference,
// tolerance and PASS/FAIL, with each case's tables; DIR/summary.json holds the same.
#include <ostream>
#include <string>
#include <vector>

#include "core/validation.h"

namespace fourd::apps {

// Every module's cases, in a stable order.
std::vector<validation::Case> all_validation_cases();

// Runs the cases named (all when `names` is empty; a name may also be a prefix ending in '.',
// e.g. "mdem."), prints to `out` and writes `out_dir`/summary.json. Returns the exit status:
// 0 when every figure of every case passes, 1 otherwise. Throws InputError for an unknown
// name, listing the known ones, before anything runs or is written.
int run_validation(const std::vector<std::string>& names, const std::string& out_dir, std::ostream& out);

// Runs the given cases as run_validation does (a case that throws fails, with the message as
// a note, and the others still run).
int run_cases(const std::vector<validation::Case>& cases, const std::string& out_dir, std::ostream& out);

// The case list, one line each: name and description.
void list_validation_cases(std::ostream& out);

}  // namespace fourd::apps
