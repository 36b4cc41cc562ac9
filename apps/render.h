#pragma once
// PNG figures of fields, seismic sections, triangle meshes and x-profiles (report plots, not
// a plotting library). Drawn with OpenCV (core, imgproc, imgcodecs); nothing here opens a window.
//
// Every figure has a white background, a title, framed axes with outward ticks at "nice"
// steps (1, 2, 5 x 10^n), numeric tick labels and axis labels. Images add a vertical colour
// bar on the right with its own ticks and label. Axes follow CONVENTIONS.md: x to the
// right, the vertical axis (depth z or time t) increasing downwards, origin top-left.
// Grids are cell-centred, so an image spans x0 - dx/2 .. x0 + (nx - 1/2) dx (same for z).
//
// Files are written to path + ".tmp.png" and renamed to path when complete, so a reader
// never sees a half-written figure. Bad input (an empty field, data size not matching the
// grid, a directory that does not exist, a file that cannot be written) throws
// fourd::InputError naming the path.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/grid.h"
#include "geomech/mesh.h"

namespace fourd::render {

struct ImageOptions {
  std::string title;
  std::string colorbar_label;    // e.g. "Vp (m/s)", "dt (ms)"
  std::string x_label = "x (km)";
  std::string y_label;           // empty: "z (km)" / "t (s)" from grid.vertical and y_scale
  double x_scale = 1e-3;         // metres -> tick-label units (km)
  double y_scale = 0;            // 0: 1e-3 for depth (m -> km), 1 for time (s)
  double value_scale = 1.0;      // value multiplier for the colour bar (1e3: s -> ms)
  // Diverging map (blue - white - red), limits symmetric about zero so that 0 is white.
  bool diverging = false;
  // Colour limits in scaled units (value * value_scale). Defaults come from the finite data:
  // min / max for the sequential map; +-(99.5th percentile of |v|) for diverging and
  // seismic_gray. Diverging and seismic_gray keep symmetric limits: a given vmin or vmax
  // sets the half-range max(|vmin|, |vmax|).
  std::optional<double> vmin, vmax;
  int plot_width = 900;          // pixels of the data area
  // Pixels of the data area; 0: from the depth/width aspect ratio of the grid for depth
  // images (true scale), 0.6 * plot_width for time sections; either clamped to [250, 700].
  int plot_height = 0;
  // Grey-scale variable density for seismic sections, symmetric limits: negative white,
  // zero mid grey, positive black. Takes precedence over `diverging`.
  bool seismic_gray = false;
  // Wiggle overlay: traces of this section (on the image's x and vertical axes) drawn as thin
  // dark lines over the colours, every wiggle_every-th trace (0: about 40 across the plot),
  // the 99.5th percentile of |amplitude| (the largest, when that is 0) swinging 0.9 of the
  // spacing between drawn traces.
  // The reflectors show where a time-shift or time-strain value comes from.
  const Section* wiggle = nullptr;
  int wiggle_every = 0;
};

// Image of a depth or time field; values are multiplied by opt.value_scale for the colour
// bar. Non-finite cells are drawn light grey (RGB 210, 210, 210) and ignored by the limits.
// When the grid has more cells than the plot has pixels, each pixel is the mean of the
// finite cells it covers (area averaging, no aliasing); otherwise nearest cell.
void field_png(const std::string& path, const Field& f, const ImageOptions& opt);
void section_png(const std::string& path, const Section& s, const ImageOptions& opt);

// Two PNG files side by side in one (the right one scaled to the left's height), written
// atomically to path; InputError naming path when either cannot be read.
void join_horizontally(const std::string& left, const std::string& right, const std::string& path);

// Options of mesh_png. Colour limits, maps and value_scale as in ImageOptions.
struct MeshImageOptions {
  std::string title;
  std::string colorbar_label;    // colour-bar label, or the legend heading for categories
  std::string x_label = "x (km)";
  std::string y_label = "z (km)";
  double axis_scale = 1e-3;      // metres -> tick-label units on both axes (km)
  double value_scale = 1.0;      // value multiplier for the colour bar (1e-6: Pa -> MPa)
  bool diverging = false;        // blue - white - red, symmetric limits (as ImageOptions)
  std::optional<double> vmin, vmax;  // scaled units; defaults as ImageOptions
  int plot_width = 900;          // pixels of the data area
  // Pixels of the data area; 0: from the depth/width aspect ratio of the mesh's bounding box
  // (true scale, as field_png for depth images), clamped to [250, 700].
  int plot_height = 0;
  // Thin dark grey triangle edges. Unset: drawn when the mesh has fewer than
  // kMeshEdgesMaxTriangles triangles (beyond that the edges hide the colours).
  std::optional<bool> draw_edges;
  // Non-empty: the values are category indices 0 .. category_names.size() - 1 (e.g.
  // materials), each drawn in its own discrete colour, and the colour bar becomes a legend
  // of swatches with these names. value_scale, diverging, vmin and vmax are then unused.
  std::vector<std::string> category_names;
  // Arrows (x, z, ax, az): foot at (x, z) in m, direction and length (ax, az) in any units
  // (e.g. displacement in mm), az positive downward like z. They are scaled so that the
  // longest is kArrowLongestFraction of the plot width; a reference arrow of that length
  // under the x axis is captioned "<arrow_label>, longest arrow = <its length>".
  std::vector<std::array<double, 4>> arrows;
  std::string arrow_label;       // e.g. "u (mm)"
  // Colours (RGB) of the categories, one per name; empty: the default palette.
  std::vector<std::array<unsigned char, 3>> category_colours;
  // Line segments drawn over the mesh (e.g. cracks): ends in m and an RGB colour; thickness 2 px.
  struct Segment {
    double x0, z0, x1, z1;
    std::array<unsigned char, 3> rgb;
  };
  std::vector<Segment> segments;
  // The plotted window [x_min, x_max, z_min, z_max] in m; unset: the mesh's bounding box.
  std::optional<std::array<double, 4>> window;
};

constexpr std::size_t kMeshEdgesMaxTriangles = 20000;
constexpr double kArrowLongestFraction = 0.04;

// Image of a triangle mesh with one value per triangle: each triangle is filled with its
// value's colour (values multiplied by opt.value_scale), on axes spanning the bounding box
// of the nodes (x to the right, z increasing downwards, nice ticks), with a colour bar or,
// for category_names, a legend. Non-finite values are drawn light grey (RGB 210, 210, 210)
// and ignored by the limits; the plot outside the mesh is white. Throws InputError naming
// the path when the mesh is empty or degenerate (zero width or depth), a triangle refers to
// a missing node, cell_values.size() != mesh.triangles.size(), a category value is not an
// integer in range, an arrow is not finite, or the file cannot be written.
void mesh_png(const std::string& path, const geomech::TriMesh& mesh,
              const std::vector<double>& cell_values, const MeshImageOptions& opt);

// One line of a curve plot. x in metres (multiplied by CurveOptions::x_scale for the axis),
// y already in plotted units. Non-finite points break the line. x and y have equal sizes.
struct Curve {
  std::string label;  // legend entry; curves with empty labels are left out of the legend
  std::vector<double> x, y;
};

struct CurveOptions {
  std::string title, x_label = "x (km)", y_label;
  double x_scale = 1e-3;
  bool invert_y = false;  // y increasing downwards (e.g. depth on the vertical axis)
  int plot_width = 900;   // pixels of the data area
  int plot_height = 450;
};

// Line plot of several curves with distinct colours, a legend (in the data area's corner
// that hides least of the curves, top right on ties), light grid lines at the
// ticks. Throws InputError when there are no finite points, or x and y sizes differ.
void curves_png(const std::string& path, const std::vector<Curve>& curves,
                const CurveOptions& opt);

// Tick positions at a "nice" step (1, 2 or 5 x 10^n) inside [lo, hi], the smallest such
// step giving at most `max_count` ticks (max_count >= 2). Exposed for tests and callers
// that label their own axes.
std::vector<double> nice_ticks(double lo, double hi, int max_count);

}  // namespace fourd::render
