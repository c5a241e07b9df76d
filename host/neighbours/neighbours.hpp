#pragma once
/// @file neighbours.hpp
/// Spatial queries (k nearest, radius) and neighbour lists in CSR form.
/// Every query returns neighbours sorted by (distance, index), so results never depend on the
/// internal layout of the search tree.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace lidar_refine {

/// One neighbour of a query: its index in the indexed point set and its squared distance.
struct Neighbour {
    std::uint32_t index;
    double distance_sq;  ///< metres squared, in the index's search space
};

/// The order of every query's answer: by distance, then by index. A function object, so that
/// std::sort inlines it (a function pointer costs a third of a radius query).
struct NeighbourOrder {
    bool operator()(const Neighbour& a, const Neighbour& b) const {
        return a.distance_sq < b.distance_sq ||
               (a.distance_sq == b.distance_sq && a.index < b.index);
    }
};

/// Which coordinates a PointIndex measures distances in.
enum class SearchSpace {
    k3d,  ///< full 3D Euclidean distance
    kXy,  ///< distance of the x-y projections (z ignored)
};

/// Neighbour lists: the neighbours of point i are indices[offsets[i] .. offsets[i+1]).
struct NeighbourLists {
    std::vector<std::int32_t> offsets{0};  ///< size point_count() + 1
    std::vector<std::int32_t> indices;

    std::size_t point_count() const { return offsets.size() - 1; }
    std::size_t count(std::size_t i) const {
        return static_cast<std::size_t>(offsets[i + 1] - offsets[i]);
    }
    const std::int32_t* begin(std::size_t i) const { return indices.data() + offsets[i]; }
    const std::int32_t* end(std::size_t i) const { return indices.data() + offsets[i + 1]; }
};

/// A k-d tree over a copy of a point set. Points may be appended (for up-sampling, where new
/// points must be found by the next query at once); appended points get the next indices.
class PointIndex {
  public:
    PointIndex(const std::vector<Eigen::Vector3d>& points, SearchSpace space);
    ~PointIndex();
    PointIndex(PointIndex&&) noexcept;
    PointIndex& operator=(PointIndex&&) noexcept;
    PointIndex(const PointIndex&) = delete;
    PointIndex& operator=(const PointIndex&) = delete;

    std::size_t size() const;
    SearchSpace space() const;
    const Eigen::Vector3d& point(std::size_t i) const;

    /// Points within distance `radius` (inclusive) of `query`, sorted by (distance, index).
    void radius_search(const Eigen::Vector3d& query, double radius,
                       std::vector<Neighbour>& out) const;

    /// The `k` nearest points (fewer if the set is smaller), sorted by (distance, index);
    /// ties at the k-th distance are broken by the lower index.
    void knn_search(const Eigen::Vector3d& query, std::size_t k, std::vector<Neighbour>& out) const;

    /// Appends a point; it is found by every later query. Returns its index.
    std::uint32_t add_point(const Eigen::Vector3d& point);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Whether a point's own index appears in its neighbour list.
enum class SelfPolicy { kInclude, kExclude };

/// Radius neighbour lists of every indexed point (inclusive radius, metres). Uses all cores;
/// the result does not depend on the thread count.
NeighbourLists build_radius_lists(const PointIndex& index, double radius, SelfPolicy self);

/// k-nearest neighbour lists of every indexed point (k neighbours besides the point itself when
/// `self` is kExclude; k including itself when kInclude).
NeighbourLists build_knn_lists(const PointIndex& index, std::size_t k, SelfPolicy self);

}  // namespace lidar_refine
