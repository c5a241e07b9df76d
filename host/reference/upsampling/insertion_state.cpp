// The search structures of the serial up-sampling passes, updated by every insertion.

#include "reference/upsampling/insertion_state.hpp"

#include "lidar_refine/error.hpp"

namespace lidar_refine::reference {
namespace {

std::vector<Eigen::Vector3d> original_positions(const PointCloud& cloud) {
    if (cloud.original_count == 0 || cloud.original_count > cloud.size()) {
        throw InputError("upsample: the cloud claims " + std::to_string(cloud.original_count) +
                         " original points of " + std::to_string(cloud.size()) +
                         " (needs at least one)");
    }
    return {cloud.positions.begin(),
            cloud.positions.begin() + static_cast<std::ptrdiff_t>(cloud.original_count)};
}

std::vector<Eigen::Vector3d> boundary_positions(const PointCloud& cloud,
                                                std::vector<std::uint32_t>& ids) {
    std::vector<Eigen::Vector3d> out;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!is_boundary(cloud.labels[i])) continue;
        ids.push_back(static_cast<std::uint32_t>(i));
        out.push_back(cloud.positions[i]);
    }
    return out;
}

}  // namespace

InsertionState::InsertionState(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions)
    : cloud_(cloud),
      directions_(directions),
      all_(cloud.positions, SearchSpace::k3d),
      originals_(original_positions(cloud), SearchSpace::k3d),
      boundary_(boundary_positions(cloud, boundary_ids_), SearchSpace::k3d) {
    directions_.resize(cloud.size(), Eigen::Vector3d::Zero());
}

void InsertionState::neighbours(const Eigen::Vector3d& centre, double radius,
                                std::vector<Neighbour>& out) const {
    all_.radius_search(centre, radius, out);
}

bool InsertionState::has_point_within(const Eigen::Vector3d& centre, double radius) const {
    if (!(radius > 0.0)) return false;
    all_.radius_search(centre, radius, scratch_);
    return !scratch_.empty();
}

void InsertionState::boundary_neighbours(const Eigen::Vector3d& centre, double radius,
                                         std::int32_t block, std::vector<Neighbour>& out) const {
    boundary_.radius_search(centre, radius, scratch_);
    out.clear();
    // boundary_ids_ grows with the cloud index, so (distance, index) order is kept.
    for (const Neighbour& nb : scratch_) {
        const std::uint32_t id = boundary_ids_[nb.index];
        if (cloud_.roof_blocks.empty() || cloud_.roof_blocks[id] == block)
            out.push_back({id, nb.distance_sq});
    }
}

std::size_t InsertionState::insert(const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                                   const Eigen::Vector3d& direction, PointLabel label,
                                   std::int32_t block, bool on_boundary) {
    originals_.knn_search(position, 1, scratch_);
    const std::size_t nearest = scratch_.front().index;
    append_inserted_point(cloud_, position, normal, label, nearest);
    if (block >= 0 && !cloud_.roof_blocks.empty()) cloud_.roof_blocks.back() = block;
    directions_.push_back(direction);
    const std::size_t index = all_.add_point(position);
    if (on_boundary) {
        boundary_.add_point(position);
        boundary_ids_.push_back(static_cast<std::uint32_t>(index));
    }
    return index;
}

}  // namespace lidar_refine::reference
