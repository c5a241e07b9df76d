#pragma once
// Z-order (Morton) ordering of points by x-y (SPEC section 4): consecutive points of the order
// are near each other, so neighbour reads of consecutive work-items hit the same cache lines.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace lidar_refine {

/// A permutation of [0, n): order[k] is the input index of the k-th point along the Morton curve
/// of the x-y bounding box (16 bits per axis). Points in the same cell keep input order, so the
/// permutation is a pure function of the positions.
std::vector<std::uint32_t> morton_order(const std::vector<Eigen::Vector3d>& positions);

/// The inverse permutation: inverse[order[k]] = k.
std::vector<std::uint32_t> invert_permutation(const std::vector<std::uint32_t>& order);

}  // namespace lidar_refine
