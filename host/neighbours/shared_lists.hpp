#pragma once
// One neighbour search per point for every stage that reads the input positions (normal
// estimation, roof blocks, boundary detection, normal and position smoothing: none of them moves
// a point before position smoothing has read its lists). Each stage's list is a prefix of the
// shared row, because every row is sorted by (distance, index); a stage that needs more than the
// row holds (k nearest of a sparse point) queries for that point alone. The lists handed out are
// identical to those of the per-stage builders in stage_lists.hpp.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "neighbours/grid_index.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine {

/// What the shared rows must cover.
struct SharedListRadii {
    std::vector<double> radii;         ///< radii of the N_r lists to be derived (3D)
    double boundary_radius = 0.0;      ///< boundary detection: all within this radius
    double boundary_max_radius = 0.0;  ///< or the `boundary_minimum` nearest within this one
    std::size_t boundary_minimum = 0;  ///< 0: no minimum
};

/// How the rows are searched. Both give identical rows; the serial reference keeps the k-d tree
/// (the oracle's own lists), the OpenCL engine takes the grid (docs/performance.md).
enum class RowSearch {
    kTree,  ///< PointIndex (nanoflann k-d tree)
    kGrid,  ///< GridIndex (cell lists); the k-d tree only for a k-nearest query the grid's
            ///< widened queries do not answer (points over 16 outer radii from k others)
};

class SharedNeighbourLists {
  public:
    /// Builds the rows (one radius query per point). `positions` must outlive this object. A
    /// grid that does not fit the points' extent (GridIndex::fits) falls back to the tree.
    SharedNeighbourLists(const std::vector<Eigen::Vector3d>& positions,
                         const SharedListRadii& radii, RowSearch search = RowSearch::kTree);

    /// radius_lists_with_self of stage_lists.hpp; `radius` must be one of radii.radii.
    NeighbourLists radius_lists_with_self(double radius) const;

    /// radius_or_knn_lists of stage_lists.hpp; `radius` must be one of radii.radii.
    NeighbourLists radius_or_knn_lists(double radius, std::size_t k) const;

    /// radius_lists_with_minimum of stage_lists.hpp with the boundary radii given at build. Hands
    /// the rows over (moved, not copied, when they are exactly the candidates): call it last;
    /// the object holds no neighbours afterwards, so derive the other lists first.
    NeighbourLists release_boundary_candidates();

  private:
    const std::vector<std::int32_t>& within(double radius) const;
    // The k-d tree, built on first use when the rows come from the grid (from any thread).
    const PointIndex& tree() const;
    // Row i of radius_or_knn_lists for a point whose shared row is too short (fewer than k
    // others within the outer radius): on the grid at growing radii, the tree beyond.
    void append_sparse_row(std::size_t i, double radius, std::size_t k,
                           std::vector<std::int32_t>& row) const;

    const std::vector<Eigen::Vector3d>& positions_;
    std::unique_ptr<GridIndex> grid_;
    double outer_ = 0.0;  // the rows' query radius
    mutable std::unique_ptr<PointIndex> tree_;
    mutable std::once_flag tree_once_;
    SharedListRadii radii_;
    NeighbourLists rows_;                            // excluding the point itself
    std::vector<std::int32_t> self_slot_;            // where the point itself sorts in its row
    std::vector<std::size_t> radius_slot_;           // per radius: its slot in within_
    std::vector<std::vector<std::int32_t>> within_;  // per distinct radius: row prefix within it
    std::vector<std::int32_t> boundary_length_;      // row prefix of boundary candidates
};

}  // namespace lidar_refine
