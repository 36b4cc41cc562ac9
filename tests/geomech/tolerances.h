#pragma once
// Named tolerances of the geomech tests (STYLE.md "Named tolerances"), each with the reason
// for its size. Relative unless the name says otherwise.
namespace fourd::geomech::test {

// Closed form against closed form, or an exact identity of the closed forms: rounding only.
// The edge sums cancel terms ~ L ln(r) against a result ~ A / r (about 4-5 digits at the
// distances used), so 1e-10 leaves room above ~1e-16 * 1e5.
constexpr double kRounding = 1e-10;

// Second-order finite differences: the measured order between steps h and h/2 must be
// 2 within this (the next term is O(h^4), so at h/L ~ 1e-3 the order is 2 +- 1e-5 before
// rounding; 0.1 allows the rounding floor to start showing at the finest step).
constexpr double kOrderTolerance = 0.1;

// Brute-force sums: the engine must agree with the Richardson-extrapolated midpoint sum to
// this many times the sum's own error estimate |f(n) - f(2n)| / 3 (the estimate is
// asymptotic; 2 covers the O(h^4) remainder at the resolutions used).
constexpr double kBruteForceEstimateFactor = 2.0;

// Mesh node coordinates, relative to the section size: Gmsh places nodes on OpenCASCADE
// curves by evaluating their parametrisation (rounding ~1e-16 relative, a few ulps after
// fragmenting); 1e-9 leaves room and is far below any element size (>= 1e-2 of the section).
constexpr double kMeshCoordinate = 1e-9;

// Mean edge length against the requested size: Gmsh's Delaunay mesher aims at edges of
// length h and accepts edges in [h / sqrt(2), h * sqrt(2)]; the mean over hundreds of
// triangles is within a factor 1.3 of h (measured 0.88 h inside a reservoir, 0.93 h far out).
constexpr double kMeshMeanSizeFactor = 1.3;

// Longest edge of a triangle against h(d) = size_reservoir + (growth - 1) d at its
// centroid: sqrt(2) is the longest edge Gmsh accepts against the local size, and the size
// at the far end of an edge is up to (growth - 1) * h / 2 larger than at the centroid, so
// sqrt(2) * (1 + 0.2 / 2) = 1.56 at growth 1.2; 1.6 rounds it up (measured: 1.42).
constexpr double kMeshLongestEdgeFactor = 1.6;

// Degrees: a mesh cannot have a smaller angle than a wedge between two constrained edges;
// the wedge's own angle is reproduced to rounding, 1e-6 deg leaves room.
constexpr double kMeshAngleDeg = 1e-6;

// Reach of a sharp geometric wedge, in background element sizes: the wedge's sides are
// divided at about size_background, so the triangles squeezed by it lie within the first
// two rows of elements from its apex.
constexpr double kMeshWedgeReach = 2.0;

}  // namespace fourd::geomech::test
