#pragma once
// Radius search over a point set that grows: the up-sampling passes insert points one at a time
// and the next query must see each at once (algorithm.md 3.1). Points sit in the x-y cells of a
// uniform grid, each cell a list of slots that insertion appends to, so an insertion is O(1)
// where a dynamic k-d tree rebalances, and a query reads the few cells its radius covers. Aerial
// building points are 2.5D: a cell holds a handful of points whatever their heights.
//
// The answers are PointIndex::radius_search's (3D distance, inclusive, sorted by (distance,
// id)) bit for bit: the squared distance is summed over x, y, z in that order, as nanoflann
// sums it, so a pass gives the same points with either structure.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "neighbours/neighbours.hpp"

namespace lidar_refine {

class InsertableGrid {
  public:
    /// Indexes `points` (finite), point k reported as id `ids[k]` (ids empty: k itself), for
    /// queries of radius about `typical_radius` metres (> 0; any radius is answered).
    InsertableGrid(const std::vector<Eigen::Vector3d>& points,
                   const std::vector<std::uint32_t>& ids, double typical_radius);

    std::size_t size() const { return ids_.size(); }

    /// Adds a point (finite) reported as `id`; ids must grow with each insertion and exceed
    /// every id before, so that sorting by (distance, id) keeps insertion order among equals.
    void insert(const Eigen::Vector3d& point, std::uint32_t id);

    /// Every point within 3D distance `radius` (inclusive) of `query`, sorted by (distance,
    /// id). Empty for a radius that is negative or NaN.
    void radius_search(const Eigen::Vector3d& query, double radius,
                       std::vector<Neighbour>& out) const;

    /// Whether any point lies within 3D distance `radius` (inclusive) of `query`.
    bool any_within(const Eigen::Vector3d& query, double radius) const;

    /// Whether any point lies in the cylinder around `query` along the unit vector `axis`:
    /// within `radius` of the axis and within `half_height` along it (both inclusive).
    bool any_within_cylinder(const Eigen::Vector3d& query, const Eigen::Vector3d& axis,
                             double radius, double half_height) const;

  private:
    using CellKey = std::uint64_t;

    // The cell column (x) or row (y) of a coordinate, clamped so that keys stay exact: a
    // monotone clamp keeps every point within reach of a query in the cells the query reads.
    std::int64_t column_of(double x) const;
    std::int64_t row_of(double y) const;
    const std::vector<std::uint32_t>* cell(std::int64_t column, std::int64_t row) const;
    std::vector<std::uint32_t>& cell_for_insert(std::int64_t column, std::int64_t row);

    // Calls visit(slots) with the slot list of every occupied cell within `radius` of `query`
    // in x-y; stops when visit returns true and returns whether one did.
    template <class Visit>
    bool visit_cells(const Eigen::Vector3d& query, double radius, const Visit& visit) const;

    double cell_size_ = 1.0;
    double min_x_ = 0.0;
    double min_y_ = 0.0;
    // A dense table of columns_ x rows_ cells when it fits (dense_cell_table_fits), otherwise
    // the occupied cells alone, by key.
    bool dense_ = true;
    std::int64_t columns_ = 1;
    std::int64_t rows_ = 1;
    std::vector<std::vector<std::uint32_t>> dense_cells_;
    std::unordered_map<CellKey, std::vector<std::uint32_t>> sparse_cells_;
    std::vector<double> x_, y_, z_;  // by slot
    std::vector<std::uint32_t> ids_;
};

}  // namespace lidar_refine
