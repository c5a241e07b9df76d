#pragma once
// Fixed-radius neighbour search with cell lists: points sorted by the x-y cell of a uniform grid
// (cells half as wide as the largest query radius), so a query reads the 5 x 5 cells around it:
// 6.25 r^2 of area against 9 r^2 for cells of width r, a third fewer candidates. This
// is what 2.5D aerial points do best: a roof is wide in x-y and thin in z, every cell holds a
// handful of points, and building and querying are linear in the point count. The k-d tree of
// PointIndex stays for what a grid does badly (k nearest in sparse areas).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <utility>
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

    /// The points within 3D distance `radius` (inclusive) of `query`, sorted by (distance,
    /// index): the same answer as PointIndex::radius_search, bit for bit (the squared distance
    /// is summed over x, y, z in that order, as nanoflann does). Up to max_radius a query reads
    /// the 5 x 5 cells around it; a wider one (the rare sparse point) reads as many as it spans.
    /// Throws InvalidParameter for an infinite radius.
    void radius_search(const Eigen::Vector3d& query, double radius,
                       std::vector<Neighbour>& out) const;

    /// The nearest point within 3D distance `radius` (inclusive) of `query` by
    /// (distance, index): the first of radius_search's answer, and PointIndex::knn_search's
    /// with k = 1 when that lies within `radius`. False when no point does.
    bool nearest(const Eigen::Vector3d& query, double radius, Neighbour& out) const;

  private:
    using Span = std::pair<std::uint32_t, std::uint32_t>;

    // The rows of sorted points a query of `radius` at `query` reads, into `spans`; returns how
    // many (0: none, the query lies beyond the points).
    std::size_t query_spans(const Eigen::Vector3d& query, double radius,
                            std::vector<Span>& spans) const;

    // The sorted points [begin, end) of the cells x0..x1 of grid row y: consecutive cells of a
    // row are consecutive in the sorted order.
    std::pair<std::uint32_t, std::uint32_t> row_span(std::int64_t y, std::int64_t x0,
                                                     std::int64_t x1) const;

    // Squared distance from `query` to sorted point `s`, as nanoflann sums it.
    double distance_sq_to(const Eigen::Vector3d& query, std::uint32_t s) const;

    double cell_size_ = 0.0;
    double min_x_ = 0.0;
    double min_y_ = 0.0;
    std::int64_t columns_ = 0;
    std::int64_t rows_ = 0;
    // Dense table (grids of at most a few cells per point): first sorted point of every cell,
    // columns * rows + 1 entries. Otherwise the occupied cells alone: their keys (y * columns
    // + x, ascending) and first sorted points (keys_.size() + 1 entries).
    std::vector<std::uint32_t> cell_start_;
    std::vector<std::int64_t> keys_;
    std::vector<std::uint32_t> starts_;
    std::vector<double> x_, y_, z_;        // points in cell order, coordinate by coordinate
    std::vector<std::uint32_t> index_of_;  // input index of each sorted point
};

}  // namespace lidar_refine
