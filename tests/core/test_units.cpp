#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/units.h"

using namespace fourd;
using Catch::Matchers::Contains;

TEST_CASE("quantities with units convert to SI once", "[core][units]") {
  CHECK(parse_quantity("30 GPa", Dimension::pressure) == 30e9);
  CHECK(parse_quantity("-10 MPa", Dimension::pressure) == -10e6);
  CHECK(parse_quantity("20 m", Dimension::length) == 20.0);
  CHECK(parse_quantity("4.3 km", Dimension::length) == 4300.0);
  CHECK(parse_quantity("2 ms", Dimension::time) == Approx(0.002));
  CHECK(parse_quantity("1 mD", Dimension::permeability) == Approx(9.869233e-16));
  CHECK(parse_quantity("24 GN/m", Dimension::contact_stiffness) == Approx(24e9));
  CHECK_THROWS_AS(parse_quantity("24 GPa", Dimension::contact_stiffness), InputError);
  CHECK(parse_quantity("60 degC", Dimension::temperature) == Approx(333.15));
  CHECK(parse_quantity("2.1 g/cm^3", Dimension::density) == Approx(2100.0));
  CHECK(parse_quantity("1500", Dimension::velocity) == 1500.0);  // bare number is SI
}

TEST_CASE("unknown or mismatched units are errors naming the unit and the accepted ones", "[core][units]") {
  REQUIRE_THROWS_AS(parse_quantity("3 furlongs", Dimension::length), InputError);
  REQUIRE_THROWS_WITH(parse_quantity("3 furlongs", Dimension::length), Contains("unknown unit \"furlongs\"") && Contains("km"));
  REQUIRE_THROWS_WITH(parse_quantity("3 MPa", Dimension::length), Contains("is a pressure, expected a length"));
  REQUIRE_THROWS_WITH(parse_quantity("GPa", Dimension::pressure), Contains("not a number"));
}
