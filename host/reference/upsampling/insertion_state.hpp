#pragma once
// What the serial up-sampling passes share while they insert points one at a time: the cloud,
// the per-point boundary directions, and the search structures every insertion updates at
// once (algorithm.md 3.1: "add it to the search structure at once").

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "lidar_refine/point_cloud.hpp"
#include "neighbours/insertable_grid.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine::reference {

class InsertionState {
  public:
    /// `directions` holds one unit boundary direction per point ((0,0,0) for interior points);
    /// entries missing at the end are taken as (0,0,0). Both must outlive the state.
    /// `query_radius` (metres, > 0) is the radius the pass asks most often (gamma_max): it
    /// sizes the search grids' cells and never changes an answer.
    InsertionState(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                   double query_radius);

    const PointCloud& cloud() const { return cloud_; }
    const std::vector<Eigen::Vector3d>& positions() const { return cloud_.positions; }
    const std::vector<Eigen::Vector3d>& normals() const { return cloud_.normals; }
    const std::vector<Eigen::Vector3d>& directions() const { return directions_; }
    std::size_t size() const { return cloud_.size(); }

    /// Every point within 3D distance `radius` of `centre`, sorted by (distance, index).
    void neighbours(const Eigen::Vector3d& centre, double radius,
                    std::vector<Neighbour>& out) const;

    /// Whether any point lies within 3D distance `radius` of `centre`; false for radius <= 0.
    bool has_point_within(const Eigen::Vector3d& centre, double radius) const;

    /// Whether any point lies within `radius` of the line through `centre` along the unit
    /// vector `axis` and within `half_height` of `centre` along it; false for radius <= 0.
    bool has_point_in_cylinder(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                               double radius, double half_height) const;

    /// The boundary points of roof block `block` within 3D distance `radius` of `centre`,
    /// sorted by (distance, index); indices are cloud indices.
    void boundary_neighbours(const Eigen::Vector3d& centre, double radius, std::int32_t block,
                             std::vector<Neighbour>& out) const;

    /// Appends a point with the attributes of the nearest original point (append_inserted_point)
    /// and roof block `block` (-1: the nearest original's), and adds it to the search
    /// structures; `on_boundary` makes it a member of the boundary neighbourhoods (a feature
    /// point inserted along a boundary line is one without a boundary label). Returns its index.
    std::size_t insert(const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                       const Eigen::Vector3d& direction, PointLabel label, std::int32_t block,
                       bool on_boundary);

  private:
    PointCloud& cloud_;
    std::vector<Eigen::Vector3d>& directions_;
    InsertableGrid all_;
    PointIndex originals_;     // the k-d tree's nearest-point query, once an insertion
    InsertableGrid boundary_;  // the boundary points, by cloud index
    mutable std::vector<Neighbour> scratch_;
};

}  // namespace lidar_refine::reference
