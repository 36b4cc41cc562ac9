// VTK XML (.vtu) output of triangle meshes: the file is read back as text and its arrays
// parsed, so a wrong count, ordering or sign shows. Values are written in shortest
// round-trip form, so they compare exactly.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "geomech/vtu.h"

using namespace fourd;
using namespace fourd::geomech;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// Unit square 100 m wide from z = 1000 m to z = 1100 m, split along a diagonal into two
// triangles, both counter-clockwise in (x, z).
TriMesh two_triangles() {
  TriMesh mesh;
  mesh.nodes = {{0.0, 1000.0}, {100.0, 1000.0}, {100.0, 1100.0}, {0.0, 1100.0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh.material = {3, 7};
  mesh.compartment = {-1, 0};
  return mesh;
}

std::string temp_vtu(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "fourd_test_vtu";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  fs::remove(path);
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The opening tag of the DataArray named `name` and the numbers inside it.
struct ParsedArray {
  std::string tag;
  std::vector<double> values;
};

std::optional<ParsedArray> data_array(const std::string& text, const std::string& name) {
  const std::regex pattern("<DataArray([^>]*Name=\"" + name + "\"[^>]*)>([^<]*)</DataArray>");
  std::smatch m;
  if (!std::regex_search(text, m, pattern)) return std::nullopt;
  ParsedArray out{m[1].str(), {}};
  std::istringstream in(m[2].str());
  double v = 0;
  while (in >> v) out.values.push_back(v);
  if (!in.eof()) return std::nullopt;  // a token that is not a number
  return out;
}

std::string attribute(const std::string& text, const std::string& name) {
  const std::regex pattern(name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(text, m, pattern) ? m[1].str() : std::string();
}

}  // namespace

TEST_CASE("a two-triangle mesh is written as a VTK unstructured grid in ParaView's axes",
          "[geomech]") {
  const std::string path = temp_vtu("two.vtu");
  const TriMesh mesh = two_triangles();
  // Per node: pressure (scalar) and displacement (ux, uz), uz positive downward.
  const VtuField pressure{"dp", 1, {-1.0e6, -2.0e6, -3.0e6, -4.0e6}};
  const VtuField displacement{"u", 2, {0.01, 0.5, -0.02, -0.25, 0.0, 0.125, 0.03, 0.0}};
  const VtuField cell_stress{"szz", 1, {2.5e7, 2.75e7}};
  write_vtu(path, mesh, {pressure, displacement}, {cell_stress});
  REQUIRE(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".tmp"));
  const std::string text = slurp(path);

  CHECK(text.find("<VTKFile type=\"UnstructuredGrid\"") != std::string::npos);
  CHECK(attribute(text, "NumberOfPoints") == "4");
  CHECK(attribute(text, "NumberOfCells") == "2");

  // Points (x, -z, 0).
  const auto points = data_array(text, "Points");
  REQUIRE(points);
  CHECK(points->tag.find("NumberOfComponents=\"3\"") != std::string::npos);
  CHECK(points->values ==
        std::vector<double>{0, -1000, 0, 100, -1000, 0, 100, -1100, 0, 0, -1100, 0});

  // Triangles as (n0, n2, n1): counter-clockwise once z is turned into y = -z.
  const auto connectivity = data_array(text, "connectivity");
  const auto offsets = data_array(text, "offsets");
  const auto types = data_array(text, "types");
  REQUIRE(connectivity);
  REQUIRE(offsets);
  REQUIRE(types);
  CHECK(connectivity->values == std::vector<double>{0, 2, 1, 0, 3, 2});
  CHECK(offsets->values == std::vector<double>{3, 6});
  CHECK(types->values == std::vector<double>{5, 5});  // VTK_TRIANGLE
  for (std::size_t t = 0; t < 2; ++t) {
    const auto xy = [&](int k) {
      const int node = static_cast<int>(connectivity->values[3 * t + k]);
      return std::array<double, 2>{points->values[3 * node], points->values[3 * node + 1]};
    };
    const auto a = xy(0), b = xy(1), c = xy(2);
    const double signed_area =
        0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
    INFO("triangle " << t);
    CHECK(signed_area > 0);
  }

  // Scalars as given; vectors (ux, uz) as (ux, -uz, 0).
  const auto dp = data_array(text, "dp");
  REQUIRE(dp);
  CHECK(dp->tag.find("NumberOfComponents=\"1\"") != std::string::npos);
  CHECK(dp->values == pressure.values);
  const auto u = data_array(text, "u");
  REQUIRE(u);
  CHECK(u->tag.find("NumberOfComponents=\"3\"") != std::string::npos);
  CHECK(u->values == std::vector<double>{0.01, -0.5, 0, -0.02, 0.25, 0, 0, -0.125, 0, 0.03, 0, 0});
  CHECK(u->values[7] == -0.125);

  // Cell arrays: material and compartment always, then the caller's.
  const auto material = data_array(text, "material");
  const auto compartment = data_array(text, "compartment");
  const auto szz = data_array(text, "szz");
  REQUIRE(material);
  REQUIRE(compartment);
  REQUIRE(szz);
  CHECK(material->tag.find("Int32") != std::string::npos);
  CHECK(material->values == std::vector<double>{3, 7});
  CHECK(compartment->values == std::vector<double>{-1, 0});
  CHECK(szz->values == cell_stress.values);
  // The point arrays come before </PointData>, the cell arrays after <CellData>.
  const auto point_data_end = text.find("</PointData>");
  const auto cell_data_begin = text.find("<CellData>");
  REQUIRE(point_data_end != std::string::npos);
  REQUIRE(cell_data_begin != std::string::npos);
  CHECK(text.find("Name=\"u\"") < point_data_end);
  CHECK(text.find("Name=\"szz\"") > cell_data_begin);
  CHECK(text.find("Name=\"material\"") > cell_data_begin);
}

TEST_CASE("a field whose size does not match the mesh is refused, naming the field",
          "[geomech]") {
  const std::string path = temp_vtu("bad.vtu");
  const TriMesh mesh = two_triangles();
  // 3 scalars for 4 nodes.
  REQUIRE_THROWS_AS(write_vtu(path, mesh, {{"dp", 1, {1, 2, 3}}}, {}), InputError);
  REQUIRE_THROWS_WITH(write_vtu(path, mesh, {{"dp", 1, {1, 2, 3}}}, {}),
                      Contains(path) && Contains("\"dp\"") && Contains("3 values") &&
                          Contains("needs 4"));
  // A vector needs 2 values per node.
  REQUIRE_THROWS_WITH(write_vtu(path, mesh, {{"u", 2, {1, 2, 3, 4}}}, {}),
                      Contains("\"u\"") && Contains("needs 8"));
  // Cell fields are per triangle.
  REQUIRE_THROWS_WITH(write_vtu(path, mesh, {}, {{"szz", 1, {1, 2, 3, 4}}}),
                      Contains("cell_fields[0] \"szz\"") && Contains("needs 2"));
  REQUIRE_THROWS_WITH(write_vtu(path, mesh, {}, {{"material", 1, {1, 2}}}),
                      Contains("\"material\"") && Contains("reserved"));
  REQUIRE_THROWS_WITH(write_vtu(path, mesh, {{"t", 3, std::vector<double>(12)}}, {}),
                      Contains("\"t\"") && Contains("components = 3"));
  REQUIRE_THROWS_WITH(write_vtu(path, mesh, {{"dp", 1, {1, 2, std::nan(""), 4}}}, {}),
                      Contains("\"dp\"") && Contains("value 2"));
  TriMesh broken = mesh;
  broken.triangles[1][2] = 4;
  REQUIRE_THROWS_WITH(write_vtu(path, broken, {}, {}),
                      Contains("triangle 1") && Contains("node 4"));
  broken = mesh;
  broken.material.pop_back();
  REQUIRE_THROWS_WITH(write_vtu(path, broken, {}, {}), Contains("1 material"));
  CHECK_FALSE(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".tmp"));
}

TEST_CASE("writing a mesh into a missing directory throws naming the path", "[geomech]") {
  const std::string path = "/nonexistent_fourd_dir/sub/mesh.vtu";
  REQUIRE_THROWS_WITH(write_vtu(path, two_triangles(), {}, {}),
                      Contains(path) && Contains("does not exist"));
}

TEST_CASE("disks are written as VTK poly-data vertices and their contacts as lines, in ParaView's axes", "[geomech]") {
  const std::vector<Point2> centres{{0.0, 20.0}, {40.0, 20.0}, {20.0, 54.64}};
  const std::string disks = temp_vtu("disks.vtp");
  write_vtp(disks, centres, {{"radius", 1, {20, 20, 20}}, {"displacement", 2, {0.1, 0.2, 0.0, -0.5, 1.5, 0.0}}}, {}, {});
  const std::string d = slurp(disks);
  CHECK(attribute(d, "type") == "PolyData");
  CHECK(attribute(d, "NumberOfVerts") == "3");
  CHECK(attribute(d, "NumberOfLines") == "0");
  const auto points = data_array(d, "Points");
  REQUIRE(points);
  CHECK(points->values == std::vector<double>{0, -20, 0, 40, -20, 0, 20, -54.64, 0});
  const auto u = data_array(d, "displacement");
  REQUIRE(u);
  CHECK(u->values == std::vector<double>{0.1, -0.2, 0, 0, 0.5, 0, 1.5, 0, 0});  // uz down -> -y
  CHECK(data_array(d, "connectivity")->values == std::vector<double>{0, 1, 2});
  CHECK(data_array(d, "offsets")->values == std::vector<double>{1, 2, 3});

  const std::string contacts = temp_vtu("contacts.vtp");
  write_vtp(contacts, centres, {}, {{{0, 1}}, {{1, 2}}}, {{"normal_force", 1, {1e6, -2e5}}});
  const std::string c = slurp(contacts);
  CHECK(attribute(c, "NumberOfVerts") == "0");
  CHECK(attribute(c, "NumberOfLines") == "2");
  CHECK(data_array(c, "connectivity")->values == std::vector<double>{0, 1, 1, 2});
  CHECK(data_array(c, "offsets")->values == std::vector<double>{2, 4});
  CHECK(data_array(c, "normal_force")->values == std::vector<double>{1e6, -2e5});
  // refused: a line's end that is not a disk, a cell field of the wrong size, cell fields without lines
  CHECK_THROWS_WITH(write_vtp(contacts, centres, {}, {{{0, 3}}}, {}), Contains("line 0 ends at point 3"));
  CHECK_THROWS_WITH(write_vtp(contacts, centres, {}, {{{0, 1}}}, {{"normal_force", 1, {1, 2}}}),
                    Contains("normal_force") && Contains("2 values"));
  CHECK_THROWS_AS(write_vtp(contacts, centres, {}, {}, {{"normal_force", 1, {1, 2, 3}}}), InputError);
}
