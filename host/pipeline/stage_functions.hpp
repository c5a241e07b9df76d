#pragma once
// The stage functions of stages.hpp on neighbour lists built by the caller: the smoothing step
// builds the lists of the stages that read the input positions once (shared_lists.hpp) and
// hands each stage its own. Each list must equal the one the public function builds (its
// comment names the builder of stage_lists.hpp). Unlike the public functions these check
// nothing: the caller has validated and resolved the parameters and the cloud.

#include "lidar_refine/stages.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine {

/// estimate_normals; `lists` = radius_or_knn_lists(positions, params.radius, params.k), taken
/// over and freed as soon as the backend allows (ComputeBackend::estimate_normals_consuming).
void estimate_normals_with_lists(PointCloud& cloud, Backend& backend, NeighbourLists lists);

/// compute_roof_blocks; `lists` = radius_lists_with_minimum(positions, params.radius,
/// params.max_radius, 2 * params.min_neighbours), the candidates of detect_boundary. Needs normals.
std::size_t compute_roof_blocks_with_lists(PointCloud& cloud, const BoundaryParams& params,
                                           const NeighbourLists& lists);

/// detect_boundary; `lists` = radius_lists_with_minimum(positions, params.radius,
/// params.max_radius, 2 * params.min_neighbours), taken over and freed as soon as the backend
/// allows (ComputeBackend::detect_boundary_consuming).
BoundaryDetection detect_boundary_with_lists(PointCloud& cloud, const BoundaryParams& params,
                                             Backend& backend, NeighbourLists lists);

/// smooth_normals; `lists` = radius_lists_with_self(positions, params.radius).
void smooth_normals_with_lists(PointCloud& cloud, const NormalSmoothingParams& params,
                               Backend& backend, const NeighbourLists& lists);

/// smooth_positions; `lists` = radius_lists_with_self(positions, params.radius).
std::size_t smooth_positions_with_lists(PointCloud& cloud, const PositionSmoothingParams& params,
                                        Backend& backend, const NeighbourLists& lists);

/// The minimum candidate count of boundary detection (twice the minimum leaves room for
/// candidates the height filter drops).
inline std::size_t boundary_candidate_minimum(const BoundaryParams& params) {
    return 2 * static_cast<std::size_t>(params.min_neighbours);
}

}  // namespace lidar_refine
