#include "core/units.h"

#include <fmt/format.h>

#include <cctype>
#include <cstdlib>
#include <cmath>

#include "core/error.h"

namespace fourd {
namespace {

struct UnitDef {
  const char* name;
  Dimension dim;
  double factor;  // SI = value * factor + offset
  double offset;
};

constexpr double kPi = 3.14159265358979323846;

const UnitDef kUnits[] = {
    {"m", Dimension::length, 1.0, 0},        {"km", Dimension::length, 1e3, 0},
    {"cm", Dimension::length, 1e-2, 0},      {"mm", Dimension::length, 1e-3, 0},
    {"ft", Dimension::length, 0.3048, 0},    {"s", Dimension::time, 1.0, 0},
    {"ms", Dimension::time, 1e-3, 0},        {"us", Dimension::time, 1e-6, 0},
    {"Hz", Dimension::frequency, 1.0, 0},    {"kHz", Dimension::frequency, 1e3, 0},
    {"Pa", Dimension::pressure, 1.0, 0},     {"kPa", Dimension::pressure, 1e3, 0},
    {"MPa", Dimension::pressure, 1e6, 0},    {"GPa", Dimension::pressure, 1e9, 0},
    {"bar", Dimension::pressure, 1e5, 0},    {"psi", Dimension::pressure, 6894.757293168, 0},
    {"kg/m^3", Dimension::density, 1.0, 0},  {"kg/m3", Dimension::density, 1.0, 0},
    {"g/cm^3", Dimension::density, 1e3, 0},  {"g/cc", Dimension::density, 1e3, 0},
    {"m/s", Dimension::velocity, 1.0, 0},    {"km/s", Dimension::velocity, 1e3, 0},
    {"ft/s", Dimension::velocity, 0.3048, 0},
    {"Pa/m", Dimension::pressure_gradient, 1.0, 0},
    {"kPa/m", Dimension::pressure_gradient, 1e3, 0},
    {"MPa/km", Dimension::pressure_gradient, 1e3, 0},
    {"psi/ft", Dimension::pressure_gradient, 6894.757293168 / 0.3048, 0},
    {"K", Dimension::temperature, 1.0, 0},   {"degC", Dimension::temperature, 1.0, 273.15},
    {"deg", Dimension::angle, kPi / 180.0, 0}, {"rad", Dimension::angle, 1.0, 0},
    {"m^2", Dimension::permeability, 1.0, 0}, {"D", Dimension::permeability, 9.869233e-13, 0},
    {"mD", Dimension::permeability, 9.869233e-16, 0},
    {"N/m", Dimension::contact_stiffness, 1.0, 0}, {"kN/m", Dimension::contact_stiffness, 1e3, 0},
    {"MN/m", Dimension::contact_stiffness, 1e6, 0}, {"GN/m", Dimension::contact_stiffness, 1e9, 0},
};

}  // namespace

const char* dimension_name(Dimension d) {
  switch (d) {
    case Dimension::dimensionless: return "dimensionless";
    case Dimension::length: return "length";
    case Dimension::time: return "time";
    case Dimension::frequency: return "frequency";
    case Dimension::pressure: return "pressure";
    case Dimension::density: return "density";
    case Dimension::velocity: return "velocity";
    case Dimension::pressure_gradient: return "pressure gradient";
    case Dimension::temperature: return "temperature";
    case Dimension::angle: return "angle";
    case Dimension::permeability: return "permeability";
    case Dimension::contact_stiffness: return "contact stiffness";
  }
  return "?";
}

const char* si_unit(Dimension d) {
  switch (d) {
    case Dimension::dimensionless: return "1";
    case Dimension::length: return "m";
    case Dimension::time: return "s";
    case Dimension::frequency: return "Hz";
    case Dimension::pressure: return "Pa";
    case Dimension::density: return "kg/m^3";
    case Dimension::velocity: return "m/s";
    case Dimension::pressure_gradient: return "Pa/m";
    case Dimension::temperature: return "K";
    case Dimension::angle: return "rad";
    case Dimension::permeability: return "m^2";
    case Dimension::contact_stiffness: return "N/m";
  }
  return "?";
}

std::string accepted_units(Dimension d) {
  std::string out;
  for (const auto& u : kUnits) {
    if (u.dim != d) continue;
    if (!out.empty()) out += ", ";
    out += u.name;
  }
  return out.empty() ? std::string("a bare number") : out;
}

double parse_quantity(const std::string& text, Dimension expected) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(value)) {
    throw InputError(fmt::format("\"{}\" is not a number with a unit (expected a {} such as \"{}\")",
                                 text, dimension_name(expected),
                                 expected == Dimension::dimensionless ? "0.5"
                                     : std::string("1 ") + si_unit(expected)));
  }
  std::string unit(end);
  while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.front()))) unit.erase(0, 1);
  while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.back()))) unit.pop_back();
  if (unit.empty()) return value;  // bare number: SI
  for (const auto& u : kUnits) {
    if (unit != u.name) continue;
    if (u.dim != expected) {
      throw InputError(fmt::format("\"{}\": unit \"{}\" is a {}, expected a {} ({})", text, unit,
                                   dimension_name(u.dim), dimension_name(expected),
                                   accepted_units(expected)));
    }
    return value * u.factor + u.offset;
  }
  throw InputError(fmt::format("\"{}\": unknown unit \"{}\" (a {} takes {})", text, unit,
                               dimension_name(expected), accepted_units(expected)));
}

}  // namespace fourd
