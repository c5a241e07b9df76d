#pragma once
/// @file version.hpp

namespace lidar_refine {

inline constexpr const char* kVersion = "0.1.0";

}  // namespace lidar_refine
