#pragma once
// Quantities with units, converted to SI once, at the edge (CONVENTIONS.md "Units and axes").
// Accepted: a bare number (already SI) or "<number> <unit>", e.g. "30 GPa", "-10 MPa", "2 ms".
#include <string>

namespace fourd {

enum class Dimension {
  dimensionless,
  length,       // m
  time,         // s
  frequency,    // Hz
  pressure,     // Pa (also stress and moduli)
  density,      // kg/m^3
  velocity,     // m/s
  pressure_gradient,  // Pa/m
  temperature,  // K
  angle,        // rad (scene values in degrees)
  permeability, // m^2
  contact_stiffness  // N/m: a 2D DEM contact's force per metre of thickness per metre of overlap
};

const char* dimension_name(Dimension d);
// SI unit name used in messages and HDF5 attributes, e.g. "Pa".
const char* si_unit(Dimension d);
// Comma-separated list of accepted unit strings for d (for error messages).
std::string accepted_units(Dimension d);

// Parses "value unit" into SI. Throws InputError with a message (without location; the
// caller prefixes file:line key) when the unit is unknown or of the wrong dimension.
double parse_quantity(const std::string& text, Dimension expected);

}  // namespace fourd
