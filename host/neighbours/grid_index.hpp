#pragma once
// Fixed-radius neighbour search with cell lists: points sorted by the x-y cell of a uniform grid
// (cells as wide as the largest query radius), so a query reads the 3 x 3 cells around it. This
// is what 2.5D aerial points do best: a roof is wide in x-y and thin in z, every cell holds a
// handful of points, and building and querying are linear in the point count. The k-d tree of
// PointIndex stays for what a grid does badly (k nearest in sparse areas).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "neighbours/neighbours.hpp"

namespace lidar_refine {

class GridIndex {
  public:
    /// Indexes `points` (finite) for queries of radius up to `max_radius` metres (> 0, finite).
    /// Throws InputError for a non-finite point, InvalidParameter for a bad radius.
    GridIndex(const std::vector<Eigen::Vector3d>& points, double max_radius);

    /// Whether a grid fits `points` at `max_radius`: the cell keys of the x-y extent fit 62
    /// bits. False for absurd extents (a point 1e15 cells away), where PointIndex answers.
    static bool fits(const std::vector<Eigen::Vector3d>& points, double max_radius);

    std::size_t size() const { return index_of_.size(); }

    /// The points within 3D distance `radius` (inclusive, <= max_radius) of `query`, sorted by
    /// (distance, index): the same answer as PointIndex::radius_search, bit for bit (the squared
    /// distance is summed over x, y, z in that order, as nanoflann does).
    void radius_search(const Eigen::Vector3d& query, double radius,
                       std::vector<Neighbour>& out) const;

  private:
    std::int64_t cell_x(double x) const;
    std::int64_t cell_y(double y) const;

    double cell_size_ = 0.0;
    double min_x_ = 0.0;
    double min_y_ = 0.0;
    std::int64_t columns_ = 0;
    std::int64_t rows_ = 0;
    std::vector<std::int64_t> keys_;       // occupied cell keys (y * columns + x), ascending
    std::vector<std::uint32_t> starts_;    // keys_.size() + 1 offsets into the sorted points
    std::vector<Eigen::Vector3d> sorted_;  // points in cell order
    std::vector<std::uint32_t> index_of_;  // input index of each sorted point
};

}  // namespace lidar_refine
