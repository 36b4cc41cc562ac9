#include "core/validation.h"

#include <cmath>

namespace fourd::validation {

bool Figure::pass() const {
  if (!std::isfinite(measured)) return false;
  switch (compare) {
    case Compare::absolute: return std::abs(measured - reference) <= tolerance;
    case Compare::relative: return std::abs(measured - reference) <= tolerance * std::abs(reference);
    case Compare::at_most: return measured <= tolerance;
  }
  return false;
}

bool Result::pass() const {
  if (figures.empty()) return false;
  for (const Figure& f : figures)
    if (!f.pass()) return false;
  return true;
}

const char* compare_name(Compare c) {
  switch (c) {
    case Compare::absolute: return "abs";
    case Compare::relative: return "rel";
    case Compare::at_most: return "at most";
  }
  return "?";
}

}  // namespace fourd::validation
