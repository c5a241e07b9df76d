// The search structures of the serial up-sampling passes, updated by every insertion.

#include "reference/upsampling/insertion_state.hpp"

#include <algorithm>

#include "core/validation.hpp"

namespace lidar_refine::reference {
namespace {

std::vector<Eigen::Vector3d> original_positions(const PointCloud& cloud) {
    require_original_points(cloud, "upsample");
    return {cloud.positions.begin(),
            cloud.positions.begin() + static_cast<std::ptrdiff_t>(cloud.original_count)};
}

// The boundary points, reported by their cloud indices.
InsertableGrid boundary_grid(const PointCloud& cloud, double query_radius) {
    std::vector<Eigen::Vector3d> positions;
    std::vector<std::uint32_t> ids;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!is_boundary(cloud.labels[i])) continue;
        ids.push_back(static_cast<std::uint32_t>(i));
        positions.push_back(cloud.positions[i]);
    }
    return InsertableGrid(positions, ids, query_radius);
}

}  // namespace

InsertionState::InsertionState(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                               double query_radius)
    : cloud_(cloud),
      directions_(directions),
      all_(cloud.positions, {}, query_radius),
      originals_(original_positions(cloud), SearchSpace::k3d),
      boundary_(boundary_grid(cloud, query_radius)) {
    directions_.resize(cloud.size(), Eigen::Vector3d::Zero());
}

void InsertionState::neighbours(const Eigen::Vector3d& centre, double radius,
                                std::vector<Neighbour>& out) const {
    all_.radius_search(centre, radius, out);
}

bool InsertionState::has_point_within(const Eigen::Vector3d& centre, double radius) const {
    if (!(radius > 0.0)) return false;
    return all_.any_within(centre, radius);
}

bool InsertionState::has_point_in_cylinder(const Eigen::Vector3d& centre,
                                           const Eigen::Vector3d& axis, double radius,
                                           double half_height) const {
    if (!(radius > 0.0)) return false;
    return all_.any_within_cylinder(centre, axis, radius, half_height);
}

void InsertionState::boundary_neighbours(const Eigen::Vector3d& centre, double radius,
                                         std::int32_t block, std::vector<Neighbour>& out) const {
    boundary_.radius_search(centre, radius, out);
    if (cloud_.roof_blocks.empty()) return;
    out.erase(
        std::remove_if(out.begin(), out.end(),
                       [&](const Neighbour& nb) { return cloud_.roof_blocks[nb.index] != block; }),
        out.end());
}

std::size_t InsertionState::insert(const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                                   const Eigen::Vector3d& direction, PointLabel label,
                                   std::int32_t block, bool on_boundary) {
    originals_.knn_search(position, 1, scratch_);
    const std::size_t nearest = scratch_.front().index;
    append_inserted_point(cloud_, position, normal, label, nearest);
    if (block >= 0 && !cloud_.roof_blocks.empty()) cloud_.roof_blocks.back() = block;
    directions_.push_back(direction);
    const auto index = static_cast<std::uint32_t>(cloud_.size() - 1);
    all_.insert(position, index);
    if (on_boundary) boundary_.insert(position, index);
    return index;
}

}  // namespace lidar_refine::reference
