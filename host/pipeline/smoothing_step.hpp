#pragma once
// The first half of refine_point_cloud: the smoothing step, or (smooth = false) only the
// preparation the up-sampling needs.

#include <Eigen/Core>
#include <vector>

#include "lidar_refine/refine.hpp"

namespace lidar_refine {

/// Spacing, Morton order, the shared neighbour lists, normals when the input has none, roof
/// blocks, boundary detection and boundary directions; with `smooth` also normal and position
/// smoothing, boundary direction smoothing and boundary position smoothing with the interior
/// follow-up. `params` validated, not yet resolved (the spacing resolves them). `directions`
/// receives the boundary direction of every point ((0, 0, 0) for interior points). A cloud with
/// spacing 0 (fewer than 2 distinct points) only gets default normals (0, 0, 1), roof block 0
/// and boundary labels.
SmoothingReport run_smoothing_step(PointCloud& cloud, const RefineParams& params, Backend& backend,
                                   bool smooth, const ProgressSink& progress,
                                   std::vector<Eigen::Vector3d>& directions);

}  // namespace lidar_refine
