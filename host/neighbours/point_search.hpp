#pragma once
// Queries over a fixed set of points that a one-radius grid answers best, with the k-d tree for
// the rest: radius queries on GridIndex where the points' extent fits one (the tree's answers
// bit for bit, and far cheaper to build on a large cloud), and the nearest point on the grid
// within max_radius, by PointIndex beyond it. The tree is built only when a query needs it.

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "neighbours/grid_index.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine {

class PointSearch {
  public:
    /// Indexes `points` (finite; kept by reference, so they must outlive this) for queries
    /// that mostly stay within `max_radius` metres. A max_radius that is not > 0 gives no grid.
    PointSearch(const std::vector<Eigen::Vector3d>& points, double max_radius);

    /// The points within 3D distance `radius` of `query`, sorted by (distance, index).
    void radius_search(const Eigen::Vector3d& query, double radius,
                       std::vector<Neighbour>& out) const;

    /// The nearest point by (distance, index): PointIndex::knn_search's first with k = 1.
    /// The points must not be empty. Safe to call from several threads.
    Neighbour nearest(const Eigen::Vector3d& query) const;

  private:
    const PointIndex& tree() const;

    const std::vector<Eigen::Vector3d>& points_;
    double max_radius_ = 0.0;
    std::optional<GridIndex> grid_;
    mutable std::unique_ptr<PointIndex> tree_;
    mutable std::once_flag tree_once_;
};

}  // namespace lidar_refine
