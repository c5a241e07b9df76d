#pragma once
// The neighbour-distance check of the spacing estimate (algorithm.md D2), for its tests.

#include <Eigen/Core>
#include <vector>

namespace lidar_refine {

/// The spacing the neighbour distances of `points` (distinct, at least 2) show: the median, over
/// up to 1,024 of them at a fixed stride, of the distance to the 8th nearest, times
/// sqrt(pi / 8). Metres.
double neighbour_spacing(const std::vector<Eigen::Vector3d>& points);

}  // namespace lidar_refine
