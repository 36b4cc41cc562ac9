#pragma once
// Named tolerances of the modified-DEM tests (clusters, FEM, explicit relaxation), each with
// the reason for its size (STYLE.md "Named tolerances").
namespace fourd::geomech::test {

// Small dense algebra (3 x 3 inverses, products) on entries spanning ~10 orders of magnitude
// (N/m stiffnesses ~1e10 times lengths ~1e2): relative to the largest entry, rounding is
// ~1e-15 times the condition number of M (<= ~1e3 for the obtuse triangles used).
constexpr double kDenseAlgebra = 1e-11;
// For ill-conditioned clusters (nearly flat triangles): the cluster algebra inverts M twice,
// so the rounding is ~1e-16 * cond(M)^2; 1e-14 leaves a factor 100 for the few operations.
constexpr double kRoundingPerCondition2 = 1e-14;

// A sparse Cholesky solve of a well-conditioned FEM system (condition ~ (L / h)^2 ~ 1e4):
// rounding ~1e-16 * 1e4 relative, with a margin.
constexpr double kSparseSolve = 1e-9;

// The requirement for the explicit relaxation against the FEM on the same mesh:
// relative 1e-3 in displacement (max-norm error over the max-norm of the FEM answer).
constexpr double kExplicitVsFem = 1e-3;

}  // namespace fourd::geomech::test
