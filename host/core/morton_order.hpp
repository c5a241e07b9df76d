#pragma once
// Z-order (Morton) ordering of points by x-y (algorithm.md section 4): consecutive points of the
// order are near each other, so neighbour reads of consecutive work-items (and of consecutive k-d
// tree queries) hit the same cache lines. Measured on the 1M-point tile (docs/performance.md): the
// kernels run 2x faster than in generation order and 5-10x faster than in random order, and the
// host's neighbour lists 1.5x faster; the sort itself takes 0.08 s.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {

/// A permutation of [0, n): order[k] is the input index of the k-th point along the Morton curve
/// of the x-y bounding box (16 bits per axis, square cells). Points in the same cell are ordered
/// by (x, y, z), exact duplicates by input index, so the sorted positions do not depend on the
/// input order.
std::vector<std::uint32_t> morton_order(const std::vector<Eigen::Vector3d>& positions);

/// The inverse permutation: inverse[order[k]] = k.
std::vector<std::uint32_t> invert_permutation(const std::vector<std::uint32_t>& order);

/// Reorders every per-point array of `cloud` (positions, normals, labels, roof_blocks,
/// classification, source_index) along the Morton curve of its points and returns the order
/// applied (order[k] = index before the sort of the point now at k). original_count, origin and
/// records stay as they are, so the cloud must hold original points only (InputError else).
std::vector<std::uint32_t> sort_along_morton_curve(PointCloud& cloud);

/// Undoes sort_along_morton_curve: the point at k goes back to index order[k]. Points appended
/// after the sort (indices >= order.size()) stay after the originals, in their order.
void restore_input_order(PointCloud& cloud, const std::vector<std::uint32_t>& order);

/// The same for one per-point array (e.g. boundary directions computed on the sorted cloud).
template <class T>
void restore_input_order(std::vector<T>& values, const std::vector<std::uint32_t>& order) {
    if (values.size() < order.size()) return;
    std::vector<T> restored(values.size());
    for (std::size_t k = 0; k < order.size(); ++k) restored[order[k]] = values[k];
    for (std::size_t k = order.size(); k < values.size(); ++k) restored[k] = values[k];
    values.swap(restored);
}

}  // namespace lidar_refine
