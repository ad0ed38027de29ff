#pragma once
// The largest magnitude of a length an input file may give (a coordinate or a radius, in m). The
// method squares lengths and multiplies them by moduli and densities (up to about 1e12), so every
// product of a scene's numbers stays far from a double's overflow below this bound, and no physical
// scene comes near it. A finite value beyond it (1e308) would overflow in 2 r or r^2 and reach the
// solvers as Inf or NaN.
namespace cdem {

inline constexpr double kMaxLength = 1e100;
// The smallest radius an input may give (m): below it the reciprocals the contact search takes
// (1 / cell, of a few radii) overflow to Inf, and 0 * Inf is a NaN cell count
// (fuzz/regressions/particles/radius_denormal_nan_cells.csv).
inline constexpr double kMinRadius = 1e-100;

}  // namespace cdem
