// VTK XML UnstructuredGrid writer; see vtu.h for the axes and the contract.
#include "geomech/vtu.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <system_error>
#include <utility>

#include "core/error.h"

namespace fourd::geomech {
namespace {

namespace fs = std::filesystem;

constexpr int kVtkTriangle = 5;        // VTK_TRIANGLE, vtkCellType.h
constexpr std::size_t kValuesPerLine = 12;

// Name="..." must not break the XML attribute.
std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void check_fields(const std::string& path, const std::vector<VtuField>& fields,
                  const char* where, std::size_t n_entities, const char* entity,
                  std::set<std::string>& names) {
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const VtuField& field = fields[f];
    const std::string item = fmt::format("{}[{}] \"{}\"", where, f, field.name);
    if (field.name.empty()) {
      throw InputError(fmt::format("cannot write {}: {} has an empty name; name every field",
                                   path, item));
    }
    if (!names.insert(field.name).second) {
      throw InputError(fmt::format(
          "cannot write {}: {}: the name is used twice (\"material\" and \"compartment\" are "
          "reserved for the mesh's cell arrays); give each field its own name",
          path, item));
    }
    if (field.components != 1 && field.components != 2) {
      throw InputError(fmt::format(
          "cannot write {}: {} has components = {}; use 1 (scalar) or 2 (vector (ux, uz), z "
          "down)",
          path, item, field.components));
    }
    const std::size_t expected = static_cast<std::size_t>(field.components) * n_entities;
    if (field.values.size() != expected) {
      throw InputError(fmt::format(
          "cannot write {}: {} has {} values; {} component(s) x {} {}s needs {}", path, item,
          field.values.size(), field.components, n_entities, entity, expected));
    }
    for (std::size_t n = 0; n < field.values.size(); ++n) {
      if (!std::isfinite(field.values[n])) {
        throw InputError(fmt::format(
            "cannot write {}: {} value {} (at {} {}) is {}; VTK's ASCII reader cannot read "
            "non-finite values, so replace them (e.g. by 0 with a separate mask field)",
            path, item, n, entity, n / static_cast<std::size_t>(field.components),
            field.values[n]));
      }
    }
  }
}

void check_mesh(const std::string& path, const TriMesh& mesh) {
  const std::size_t n_triangles = mesh.triangles.size();
  if (mesh.material.size() != n_triangles || mesh.compartment.size() != n_triangles) {
    throw InputError(fmt::format(
        "cannot write {}: the mesh has {} triangles but {} material and {} compartment "
        "entries; it needs one of each per triangle",
        path, n_triangles, mesh.material.size(), mesh.compartment.size()));
  }
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
    if (!std::isfinite(mesh.nodes[n][0]) || !std::isfinite(mesh.nodes[n][1])) {
      throw InputError(fmt::format("cannot write {}: node {} is at ({}, {}); coordinates must "
                                   "be finite",
                                   path, n, mesh.nodes[n][0], mesh.nodes[n][1]));
    }
  }
  const auto n_nodes = static_cast<long long>(mesh.nodes.size());
  for (std::size_t t = 0; t < n_triangles; ++t) {
    for (int node : mesh.triangles[t]) {
      if (node < 0 || node >= n_nodes) {
        throw InputError(fmt::format(
            "cannot write {}: triangle {} refers to node {}; the mesh has nodes 0 .. {}", path,
            t, node, n_nodes - 1));
      }
    }
  }
}

using Buffer = fmt::memory_buffer;

template <typename... Args>
void put(Buffer& out, fmt::format_string<Args...> format, Args&&... args) {
  fmt::format_to(std::back_inserter(out), format, std::forward<Args>(args)...);
}

// Values separated by spaces, kValuesPerLine per line, each line indented.
template <typename Range>
void put_values(Buffer& out, const Range& values) {
  std::size_t n = 0;
  for (const auto& v : values) {
    if (n % kValuesPerLine == 0) fmt::format_to(std::back_inserter(out), "\n          ");
    else out.push_back(' ');
    fmt::format_to(std::back_inserter(out), "{}", v);
    ++n;
  }
  fmt::format_to(std::back_inserter(out), "\n        ");
}

// A field in VTK's axes: scalars as given, (ux, uz) as (ux, -uz, 0). "+ 0.0" turns -0 into 0.
void put_field(Buffer& out, const VtuField& field) {
  const int n_components = field.components == 2 ? 3 : 1;
  fmt::format_to(std::back_inserter(out),
                 "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" "
                 "format=\"ascii\">",
                 xml_escaped(field.name), n_components);
  if (field.components == 1) {
    put_values(out, field.values);
  } else {
    std::vector<double> turned;
    turned.reserve(field.values.size() / 2 * 3);
    for (std::size_t n = 0; n + 1 < field.values.size(); n += 2) {
      turned.push_back(field.values[n]);
      turned.push_back(-field.values[n + 1] + 0.0);
      turned.push_back(0.0);
    }
    put_values(out, turned);
  }
  fmt::format_to(std::back_inserter(out), "</DataArray>\n");
}

void put_int_array(Buffer& out, const char* type, const char* name,
                   const std::vector<long long>& values) {
  fmt::format_to(std::back_inserter(out),
                 "        <DataArray type=\"{}\" Name=\"{}\" format=\"ascii\">", type, name);
  put_values(out, values);
  fmt::format_to(std::back_inserter(out), "</DataArray>\n");
}

void write_atomically(const std::string& path, const Buffer& text) {
  const fs::path target(path);
  const fs::path dir = target.parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    throw InputError(fmt::format(
        "cannot write {}: directory {} does not exist; create it or choose another path", path,
        dir.string()));
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream file(tmp, std::ios::binary | std::ios::trunc);
    if (file) file.write(text.data(), static_cast<std::streamsize>(text.size()));
    file.close();
    if (!file) {
      fs::remove(tmp, ec);
      throw InputError(fmt::format(
          "cannot write {}: writing {} failed; check that the directory is writable and the "
          "disk is not full",
          path, tmp));
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(fmt::format("cannot write {}: renaming {} to it failed ({})", path, tmp,
                                 ec.message()));
  }
}

}  // namespace

void write_vtu(const std::string& path, const TriMesh& mesh,
               const std::vector<VtuField>& point_fields,
               const std::vector<VtuField>& cell_fields) {
  check_mesh(path, mesh);
  std::set<std::string> names{"material", "compartment"};
  check_fields(path, point_fields, "point_fields", mesh.nodes.size(), "node", names);
  check_fields(path, cell_fields, "cell_fields", mesh.triangles.size(), "triangle", names);

  const std::size_t n_triangles = mesh.triangles.size();
  Buffer out;
  put(out, "<?xml version=\"1.0\"?>\n");
  put(out, "<!-- FourD mesh: points are (x, -z, 0) m (z down in FourD, y up here); vectors "
      "(ux, uz) are written as (ux, -uz, 0) -->\n");
  put(out, "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
  put(out, "  <UnstructuredGrid>\n");
  put(out, "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", mesh.nodes.size(),
      n_triangles);

  put(out, "      <PointData>\n");
  for (const VtuField& field : point_fields) put_field(out, field);
  put(out, "      </PointData>\n");

  put(out, "      <CellData>\n");
  put_int_array(out, "Int32", "material",
                std::vector<long long>(mesh.material.begin(), mesh.material.end()));
  put_int_array(out, "Int32", "compartment",
                std::vector<long long>(mesh.compartment.begin(), mesh.compartment.end()));
  for (const VtuField& field : cell_fields) put_field(out, field);
  put(out, "      </CellData>\n");

  std::vector<double> points;
  points.reserve(3 * mesh.nodes.size());
  for (const Point2& node : mesh.nodes) {
    points.push_back(node[0]);
    points.push_back(-node[1] + 0.0);  // z down -> y up; + 0.0 writes the surface as 0, not -0
    points.push_back(0.0);
  }
  put(out, "      <Points>\n");
  put(out, "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" "
      "format=\"ascii\">");
  put_values(out, points);
  put(out, "</DataArray>\n");
  put(out, "      </Points>\n");

  std::vector<long long> connectivity, offsets, types;
  connectivity.reserve(3 * n_triangles);
  offsets.reserve(n_triangles);
  types.assign(n_triangles, kVtkTriangle);
  for (std::size_t t = 0; t < n_triangles; ++t) {
    const auto& tri = mesh.triangles[t];
    connectivity.push_back(tri[0]);  // (n0, n2, n1): counter-clockwise after z -> -z
    connectivity.push_back(tri[2]);
    connectivity.push_back(tri[1]);
    offsets.push_back(static_cast<long long>(3 * (t + 1)));
  }
  put(out, "      <Cells>\n");
  put_int_array(out, "Int64", "connectivity", connectivity);
  put_int_array(out, "Int64", "offsets", offsets);
  put_int_array(out, "UInt8", "types", types);
  put(out, "      </Cells>\n");
  put(out, "    </Piece>\n");
  put(out, "  </UnstructuredGrid>\n");
  put(out, "</VTKFile>\n");

  write_atomically(path, out);
}

void write_vtp(const std::string& path, const std::vector<Point2>& points,
               const std::vector<VtuField>& point_fields,
               const std::vector<std::array<std::uint32_t, 2>>& lines,
               const std::vector<VtuField>& cell_fields) {
  for (std::size_t n = 0; n < points.size(); ++n)
    if (!std::isfinite(points[n][0]) || !std::isfinite(points[n][1]))
      throw InputError(fmt::format("cannot write {}: point {} is at ({}, {}); coordinates must be finite", path, n,
                                   points[n][0], points[n][1]));
  for (std::size_t l = 0; l < lines.size(); ++l)
    for (std::uint32_t e : lines[l])
      if (e >= points.size())
        throw InputError(fmt::format("cannot write {}: line {} ends at point {}; there are {} points", path, l, e,
                                     points.size()));
  if (lines.empty() && !cell_fields.empty())
    throw InputError(fmt::format("cannot write {}: cell fields need lines (the vertices carry point fields only)", path));
  std::set<std::string> names;
  check_fields(path, point_fields, "point_fields", points.size(), "point", names);
  check_fields(path, cell_fields, "cell_fields", lines.size(), "line", names);

  const bool as_vertices = lines.empty();
  Buffer out;
  put(out, "<?xml version=\"1.0\"?>\n");
  put(out, "<!-- FourD particles: points are (x, -z, 0) m (z down in FourD, y up here); vectors "
      "(ux, uz) are written as (ux, -uz, 0) -->\n");
  put(out, "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
  put(out, "  <PolyData>\n");
  put(out, "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"0\">\n",
      points.size(), as_vertices ? points.size() : 0, lines.size());
  put(out, "      <PointData>\n");
  for (const VtuField& field : point_fields) put_field(out, field);
  put(out, "      </PointData>\n");
  put(out, "      <CellData>\n");
  for (const VtuField& field : cell_fields) put_field(out, field);
  put(out, "      </CellData>\n");
  std::vector<double> xyz;
  xyz.reserve(3 * points.size());
  for (const Point2& p : points) {
    xyz.push_back(p[0]);
    xyz.push_back(-p[1] + 0.0);
    xyz.push_back(0.0);
  }
  put(out, "      <Points>\n");
  put(out, "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">");
  put_values(out, xyz);
  put(out, "</DataArray>\n");
  put(out, "      </Points>\n");
  std::vector<long long> connectivity, offsets;
  if (as_vertices) {
    for (std::size_t n = 0; n < points.size(); ++n) {
      connectivity.push_back(static_cast<long long>(n));
      offsets.push_back(static_cast<long long>(n + 1));
    }
  } else {
    for (std::size_t l = 0; l < lines.size(); ++l) {
      connectivity.push_back(lines[l][0]);
      connectivity.push_back(lines[l][1]);
      offsets.push_back(static_cast<long long>(2 * (l + 1)));
    }
  }
  if (as_vertices) put(out, "      <Verts>\n");
  else put(out, "      <Lines>\n");
  put_int_array(out, "Int64", "connectivity", connectivity);
  put_int_array(out, "Int64", "offsets", offsets);
  if (as_vertices) put(out, "      </Verts>\n");
  else put(out, "      </Lines>\n");
  put(out, "    </Piece>\n");
  put(out, "  </PolyData>\n");
  put(out, "</VTKFile>\n");
  write_atomically(path, out);
}

}  // namespace fourd::geomech
