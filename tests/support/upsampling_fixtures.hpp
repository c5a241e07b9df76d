#pragma once
// Helpers of the up-sampling tests: preparing a cloud the way refine does, and measuring
// spacing, coverage and bands around features.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "lidar_refine/backend.hpp"
#include "lidar_refine/params.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "lidar_refine/refine.hpp"

namespace lidar_refine::testing {

/// Runs refine_point_cloud on `backend` (default: the reference) with spacing `s` (metres)
/// fixed and the given steps; `tune` may change the parameters first.
RefineReport refine_with(PointCloud& cloud, double s, const RefineSteps& steps,
                         const std::function<void(RefineParams&)>& tune = {},
                         Backend* backend = nullptr);

/// Each point's distance to its nearest other point (3D, metres; 0 for duplicates).
std::vector<double> nearest_neighbour_distances(const std::vector<Eigen::Vector3d>& points);

/// The q-quantile (q in [0, 1]) of `values` by the nearest-rank rule.
double quantile(std::vector<double> values, double q);

/// Standard deviation / mean of `values` (population).
double coefficient_of_variation(const std::vector<double>& values);

/// Largest distance from any of `samples` to its nearest point of `cloud` (metres).
double largest_gap_to(const std::vector<Eigen::Vector3d>& samples,
                      const std::vector<Eigen::Vector3d>& cloud);

/// Positions (local frame) of the points [from, to) of `cloud`.
std::vector<Eigen::Vector3d> positions_between(const PointCloud& cloud, std::size_t from,
                                               std::size_t to);

/// Points [from, to) of `cloud` in world coordinates for which `keep(world)` holds, counted.
std::size_t count_world(const PointCloud& cloud, std::size_t from, std::size_t to,
                        const std::function<bool(const Eigen::Vector3d&)>& keep);

/// A horizontal grid like grid_cloud, prepared by hand for the boundary passes: normals
/// (0, 0, 1), one roof block, labels from `boundary(x, y)`, direction (1, 0, 0) for boundary
/// points. `directions` receives the directions.
PointCloud labelled_grid(int nx, int ny, double spacing,
                         const std::function<bool(double, double)>& keep,
                         const std::function<bool(double, double)>& boundary,
                         std::vector<Eigen::Vector3d>& directions);

}  // namespace lidar_refine::testing
