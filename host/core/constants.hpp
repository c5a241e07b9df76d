#pragma once
// Numeric constants of the host code (the kernels' own are in kernels/shared_types.h).

namespace lidar_refine {

inline constexpr double kPi = 3.14159265358979323846;

/// gamma_max's default, in gamma: the paper's beta s at beta = 2. The bilateral projector and
/// feature enhancing keep at most this reach when gamma_max is set wider (algorithm.md 3.1).
inline constexpr double kDefaultReachInGamma = 2.0;

}  // namespace lidar_refine
