#pragma once
// Numeric constants of the host code (the kernels' own are in kernels/shared_types.h).

namespace lidar_refine {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace lidar_refine
