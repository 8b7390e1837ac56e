#pragma once

#include <numbers>

namespace csg {

// A full turn in radians, shared by the primitives' parametrisations and their tessellation.
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace csg
