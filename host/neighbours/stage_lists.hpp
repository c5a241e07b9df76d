#pragma once
// Neighbour lists of every refinement stage (algorithm.md section 1), built once per stage by the
// host and handed to the backend. Rows are sorted by (distance, index) and index the full cloud.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "neighbours/csr_builder.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine {

/// Appends to `row` point i's neighbours (excluding i) from `index`: the longer of "the k
/// nearest" and "all within radius" of `point`; both are sorted by distance, so the longer
/// contains the shorter.
void append_radius_or_knn_row(const PointIndex& index, const Eigen::Vector3d& point, std::size_t i,
                              double radius, std::size_t k, std::vector<std::int32_t>& row);

/// Per point, the longer of "the k nearest" and "all within radius" (3D, excluding the point):
/// both are sorted by distance, so the longer contains the shorter.
NeighbourLists radius_or_knn_lists(const std::vector<Eigen::Vector3d>& positions, double radius,
                                   std::size_t k);

/// Per point (excluding it), all points within `radius`, or the `minimum` nearest within
/// `max_radius` when those are more (3D, sorted by distance): boundary detection's candidates.
NeighbourLists radius_lists_with_minimum(const std::vector<Eigen::Vector3d>& positions,
                                         double radius, double max_radius, std::size_t minimum);

/// All points within `radius` (3D), including the point itself: the bilateral stages' N_r(p).
NeighbourLists radius_lists_with_self(const std::vector<Eigen::Vector3d>& positions, double radius);

/// The boundary neighbourhoods of algorithm.md section 1. Rows of interior points are empty; rows
/// of a boundary point include the point itself.
struct BoundaryLists {
    NeighbourLists block_knn;        ///< b and N^Bs_k(b): k nearest same-block boundary points (3D)
    NeighbourLists xy_radius;        ///< N^B_r(b): boundary points within x-y distance r, any block
    NeighbourLists block_xy_radius;  ///< N^Bs_r(b): those of xy_radius in b's block
};

/// `boundary` flags and `blocks` labels per point; knn_k = 0 skips block_knn, radius = 0 skips
/// the two radius lists.
BoundaryLists build_boundary_lists(const std::vector<Eigen::Vector3d>& positions,
                                   const std::vector<std::uint8_t>& boundary,
                                   const std::vector<std::int32_t>& blocks, std::size_t knn_k,
                                   double radius);

/// For each interior point, the boundary points within 3D distance `radius` (empty rows for
/// boundary points): the candidates of the interior follow-up (algorithm.md 2.6).
NeighbourLists interior_to_boundary_lists(const std::vector<Eigen::Vector3d>& positions,
                                          const std::vector<std::uint8_t>& boundary, double radius);

}  // namespace lidar_refine
