#pragma once
/// @file classes.hpp
/// Which points of a classified cloud are refined (the CLI's --classes).

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {

/// ASPRS class code of building points.
inline constexpr std::uint8_t kBuildingClass = 6;

/// Parses a --classes value: a comma list of ASPRS codes 0-255, or "all" (returns empty = all).
/// Throws InvalidParameter on anything else.
std::vector<std::uint8_t> parse_class_list(const std::string& text);

/// Indices of the original points to refine, in input order. `classes` empty means the default
/// rule: class 6 (building) when any point has it, otherwise every point. A non-empty list on a
/// cloud without classification, or one that matches no point, throws InputError naming the
/// classes present.
std::vector<std::uint32_t> select_points_by_class(const PointCloud& cloud,
                                                  const std::vector<std::uint8_t>& classes,
                                                  bool classes_given);

/// Point count per class code (256 entries) of the original points.
std::vector<std::size_t> count_classes(const PointCloud& cloud);

}  // namespace lidar_refine
