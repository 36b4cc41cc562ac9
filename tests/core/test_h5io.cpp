#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/h5io.h"

using namespace fourd;
using Catch::Matchers::Contains;

TEST_CASE("a field round-trips through HDF5 with its axes and units", "[core][h5io]") {
  const auto dir = std::filesystem::temp_directory_path() / "fourd_test_h5io";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "f.h5").string();
  std::filesystem::remove(path);
  Field f(Grid2D{3, 2, 12.5, 25.0, 5.0, 10.0, VerticalAxis::depth}, "Pa");
  for (std::size_t n = 0; n < f.data.size(); ++n) f.data[n] = 1.5 * n;
  {
    H5Writer w(path);
    w.write("/step_1/sxx", f);
    w.root_attribute("input_hash", "abc");
    CHECK_FALSE(std::filesystem::exists(path));  // only the temporary exists before commit
    w.commit();
  }
  const Field back = read_field(path, "/step_1/sxx");
  CHECK(back.grid == f.grid);
  CHECK(back.data == f.data);
  CHECK(back.units == "Pa");
  CHECK(read_root_attribute(path, "input_hash") == "abc");
  CHECK(read_dataset_number(path, "/step_1/sxx", "z0") == 5.0);
}

TEST_CASE("reading the wrong kind of dataset or a broken file names the file", "[core][h5io]") {
  const auto dir = std::filesystem::temp_directory_path() / "fourd_test_h5io_bad";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "f.h5").string();
  {
    H5Writer w(path);
    w.write("/a", Field(Grid2D{2, 2, 0, 1, 0, 1, VerticalAxis::depth}, "m"));
    w.commit();
  }
  REQUIRE_THROWS_WITH(read_profile(path, "/a"), Contains(path) && Contains("is not a 1D dataset"));
  REQUIRE_THROWS_WITH(read_field(path, "/missing"), Contains(path) && Contains("no dataset /missing"));
  const std::string junk = (dir / "junk.h5").string();
  std::ofstream(junk) << "not hdf5";
  REQUIRE_THROWS_AS(read_field(junk, "/a"), InputError);
  REQUIRE_THROWS_WITH(read_field(junk, "/a"), Contains(junk));
}

TEST_CASE("an uncommitted writer leaves no file behind", "[core][h5io]") {
  const auto dir = std::filesystem::temp_directory_path() / "fourd_test_h5io_abort";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "f.h5").string();
  std::filesystem::remove(path);
  { H5Writer w(path); }
  CHECK_FALSE(std::filesystem::exists(path));
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
}

namespace {

std::string fresh_h5(const std::string& dir_name) {
  const auto dir = std::filesystem::temp_directory_path() / dir_name;
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "a.h5").string();
  std::filesystem::remove(path);
  return path;
}

}  // namespace

TEST_CASE("plain 1D and 2D arrays round-trip with their shape and units", "[core][h5io]") {
  const std::string path = fresh_h5("fourd_test_h5io_arrays");
  const std::vector<double> nodes{0.0, 10.0, 250.5, 10.0, 1e-300, -3.25};  // 3 x 2, row-major
  const std::vector<double> pressure{1.5e6, -2.0e6, 0.0, 7.0};
  const std::vector<int> triangles{0, 1, 2, 2, 1, 3};  // 2 x 3
  const std::vector<int> material{4, -1};
  {
    H5Writer w(path);
    w.write_array("/mesh/nodes", nodes, 3, 2, "m");
    w.write_array("/step_1/dp", pressure, 4, 0, "Pa");
    w.write_array("/mesh/triangles", triangles, 2, 3, "index");
    w.write_array("/mesh/material", material, 2, 0, "index");
    w.write_array("/mesh/none", std::vector<int>{}, 0, 0, "index");
    w.attribute("/mesh/nodes", "axes", "x, z (z down)");
    w.attribute("/mesh", "mesher", "gmsh");
    w.commit();
  }
  std::size_t rows = 99, cols = 99;
  CHECK(read_array(path, "/mesh/nodes", &rows, &cols) == nodes);
  CHECK(rows == 3);
  CHECK(cols == 2);
  CHECK(read_array(path, "/step_1/dp", &rows, &cols) == pressure);
  CHECK(rows == 4);
  CHECK(cols == 0);
  CHECK(read_int_array(path, "/mesh/triangles", &rows, &cols) == triangles);
  CHECK(rows == 2);
  CHECK(cols == 3);
  CHECK(read_int_array(path, "/mesh/material", &rows, &cols) == material);
  CHECK(rows == 2);
  CHECK(cols == 0);
  CHECK(read_int_array(path, "/mesh/none", &rows, &cols).empty());
  CHECK(rows == 0);
  // Integers read as doubles exactly; the shape pointers are optional.
  CHECK(read_array(path, "/mesh/triangles") == std::vector<double>{0, 1, 2, 2, 1, 3});
  CHECK(read_dataset_attribute(path, "/mesh/nodes", "units") == "m");
  CHECK(read_dataset_attribute(path, "/step_1/dp", "units") == "Pa");
  CHECK(read_dataset_attribute(path, "/mesh/triangles", "units") == "index");
  CHECK(read_attribute(path, "/mesh/nodes", "axes") == "x, z (z down)");
  CHECK(read_attribute(path, "/mesh", "mesher") == "gmsh");
  CHECK(read_attribute(path, "/mesh", "absent").empty());
}

TEST_CASE("an attribute set twice keeps the last value", "[core][h5io]") {
  const std::string path = fresh_h5("fourd_test_h5io_attr_twice");
  {
    H5Writer w(path);
    w.write_array("/v", std::vector<double>{1.0}, 1, 0, "1");
    w.attribute("/v", "note", "first");
    w.attribute("/v", "note", "second, longer");
    w.attribute("/", "stage", "fem");
    w.commit();
  }
  CHECK(read_attribute(path, "/v", "note") == "second, longer");
  CHECK(read_root_attribute(path, "stage") == "fem");
}

TEST_CASE("an array whose size does not match its shape is refused, naming the dataset",
          "[core][h5io]") {
  const std::string path = fresh_h5("fourd_test_h5io_mismatch");
  H5Writer w(path);
  REQUIRE_THROWS_AS(w.write_array("/mesh/nodes", std::vector<double>(5), 3, 2, "m"), InputError);
  REQUIRE_THROWS_WITH(w.write_array("/mesh/nodes", std::vector<double>(5), 3, 2, "m"),
                      Contains("/mesh/nodes") && Contains(path + ".tmp") &&
                          Contains("5 values") && Contains("3 x 2"));
  REQUIRE_THROWS_WITH(w.write_array("/mesh/material", std::vector<int>(3), 4, 0, "index"),
                      Contains("/mesh/material") && Contains("3 values") && Contains("(4 values)"));
  REQUIRE_THROWS_WITH(w.attribute("/nowhere/v", "units", "m"),
                      Contains("/nowhere/v") && Contains("no dataset or group"));
  w.write_array("/once", std::vector<double>{1.0, 2.0}, 2, 0, "m");
  REQUIRE_THROWS_WITH(w.write_array("/once", std::vector<double>{1.0, 2.0}, 2, 0, "m"),
                      Contains("/once") && Contains("exists already"));
}

TEST_CASE("reading a missing or wrong-typed array names the file and the dataset",
          "[core][h5io]") {
  const std::string path = fresh_h5("fourd_test_h5io_missing");
  {
    H5Writer w(path);
    w.write_array("/mesh/nodes", std::vector<double>{0.5, 1.5}, 1, 2, "m");
    w.write("/grid", Field(Grid2D{2, 2, 0, 1, 0, 1, VerticalAxis::depth}, "m"));
    w.commit();
  }
  REQUIRE_THROWS_AS(read_array(path, "/mesh/absent"), InputError);
  REQUIRE_THROWS_WITH(read_array(path, "/mesh/absent"),
                      Contains(path) && Contains("no dataset /mesh/absent"));
  REQUIRE_THROWS_WITH(read_int_array(path, "/no_group/absent"),
                      Contains(path) && Contains("no dataset /no_group/absent"));
  REQUIRE_THROWS_WITH(read_int_array(path, "/mesh/nodes"),
                      Contains(path) && Contains("/mesh/nodes") &&
                          Contains("not an integer dataset"));
  const std::string missing_file = path + ".does_not_exist";
  REQUIRE_THROWS_WITH(read_array(missing_file, "/mesh/nodes"), Contains(missing_file));
  // A grid field is a plain 2D array too (nz x nx).
  std::size_t rows = 0, cols = 0;
  CHECK(read_array(path, "/grid", &rows, &cols).size() == 4);
  CHECK(rows == 2);
  CHECK(cols == 2);
}

TEST_CASE("h5_has answers false for a path below a missing group", "[core][h5io]") {
  const std::string path = fresh_h5("fourd_test_h5io_has");
  {
    H5Writer w(path);
    w.write_array("/mesh/nodes", std::vector<double>{0.0, 1.0}, 1, 2, "m");
    w.commit();
  }
  CHECK(h5_has(path, "/mesh"));
  CHECK(h5_has(path, "/mesh/nodes"));
  CHECK_FALSE(h5_has(path, "/mesh/absent"));
  CHECK_FALSE(h5_has(path, "/step_3/crack_density"));
}

TEST_CASE("the same content written a second later is bitwise the same file (no HDF5 time stamps)", "[core][h5io]") {
  const auto dir = std::filesystem::temp_directory_path() / "fourd_test_h5io_times";
  std::filesystem::create_directories(dir);
  Field f(Grid2D{3, 2, 12.5, 25.0, 5.0, 10.0, VerticalAxis::depth}, "Pa");
  auto write = [&](const std::string& name) {
    H5Writer w((dir / name).string());
    w.write("/step_1/sxx", f);
    w.write_array("/mesh/nodes", std::vector<double>{1, 2, 3, 4}, 2, 2, "m");
    w.commit();
    std::ifstream in(dir / name, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string a = write("a.h5");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // object times have 1 s resolution
  CHECK(write("b.h5") == a);
}
