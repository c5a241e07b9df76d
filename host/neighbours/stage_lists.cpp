#include "neighbours/stage_lists.hpp"

#include <algorithm>
#include <limits>
#include <map>

#include "core/parallel.hpp"
#include "lidar_refine/error.hpp"
#include "neighbours/point_search.hpp"

namespace lidar_refine {
namespace {

std::vector<Eigen::Vector3d> gather(const std::vector<Eigen::Vector3d>& positions,
                                    const std::vector<std::uint32_t>& members) {
    std::vector<Eigen::Vector3d> out;
    out.reserve(members.size());
    for (const std::uint32_t m : members) out.push_back(positions[m]);
    return out;
}

std::vector<Eigen::Vector3d> flattened(const std::vector<Eigen::Vector3d>& positions,
                                       const std::vector<std::uint32_t>& members) {
    std::vector<Eigen::Vector3d> out;
    out.reserve(members.size());
    for (const std::uint32_t m : members) out.emplace_back(positions[m].x(), positions[m].y(), 0.0);
    return out;
}

std::vector<std::uint32_t> boundary_members(const std::vector<std::uint8_t>& boundary) {
    std::vector<std::uint32_t> members;
    for (std::size_t i = 0; i < boundary.size(); ++i) {
        if (boundary[i] != 0) members.push_back(static_cast<std::uint32_t>(i));
    }
    return members;
}

}  // namespace

void append_radius_or_knn_row(const PointIndex& index, const Eigen::Vector3d& point, std::size_t i,
                              double radius, std::size_t k, std::vector<std::int32_t>& row) {
    thread_local std::vector<Neighbour> within, nearest;
    index.radius_search(point, radius, within);
    index.knn_search(point, k + 1, nearest);
    const auto& longer = within.size() >= nearest.size() ? within : nearest;
    std::size_t kept = 0;
    for (const Neighbour& nb : longer) {
        if (nb.index == i) continue;
        // The knn list asked for one extra to make room for the point itself.
        if (&longer == &nearest && kept == k) break;
        row.push_back(static_cast<std::int32_t>(nb.index));
        ++kept;
    }
}

NeighbourLists radius_or_knn_lists(const std::vector<Eigen::Vector3d>& positions, double radius,
                                   std::size_t k) {
    const PointIndex index(positions, SearchSpace::k3d);
    return build_rows(positions.size(), [&](std::size_t i, std::vector<std::int32_t>& row) {
        append_radius_or_knn_row(index, positions[i], i, radius, k, row);
    });
}

NeighbourLists radius_lists_with_minimum(const std::vector<Eigen::Vector3d>& positions,
                                         double radius, double max_radius, std::size_t minimum) {
    const PointIndex index(positions, SearchSpace::k3d);
    const double radius_sq = radius * radius;
    // One query at the larger radius replaces a radius query plus a k-nearest query.
    const double outer = std::max(radius, minimum > 0 ? max_radius : radius);
    return build_rows(positions.size(), [&](std::size_t i, std::vector<std::int32_t>& row) {
        thread_local std::vector<Neighbour> found;
        index.radius_search(positions[i], outer, found);
        for (const Neighbour& nb : found) {
            if (nb.index == i) continue;
            if (nb.distance_sq > radius_sq && row.size() >= minimum) break;
            row.push_back(static_cast<std::int32_t>(nb.index));
        }
    });
}

NeighbourLists radius_lists_with_self(const std::vector<Eigen::Vector3d>& positions,
                                      double radius) {
    const PointIndex index(positions, SearchSpace::k3d);
    return build_radius_lists(index, radius, SelfPolicy::kInclude);
}

BoundaryLists build_boundary_lists(const std::vector<Eigen::Vector3d>& positions,
                                   const std::vector<std::uint8_t>& boundary,
                                   const std::vector<std::int32_t>& blocks, std::size_t knn_k,
                                   double radius) {
    const std::size_t n = positions.size();
    const std::vector<std::uint32_t> members = boundary_members(boundary);
    BoundaryLists lists;
    auto block_of = [&](std::size_t i) { return blocks.empty() ? 0 : blocks[i]; };

    if (knn_k > 0) {
        // One tree per roof block over its boundary points, so N^Bs_k never runs short because
        // another block's points are nearer.
        std::map<std::int32_t, std::vector<std::uint32_t>> per_block;
        for (const std::uint32_t m : members) per_block[block_of(m)].push_back(m);
        std::map<std::int32_t, PointIndex> trees;
        for (const auto& [block, ids] : per_block) {
            trees.emplace(block, PointIndex(gather(positions, ids), SearchSpace::k3d));
        }
        lists.block_knn =
            build_member_rows(n, members, [&](std::size_t i, std::vector<std::int32_t>& row) {
                thread_local std::vector<Neighbour> found;
                const auto& ids = per_block.at(block_of(i));
                trees.at(block_of(i)).knn_search(positions[i], knn_k + 1, found);
                bool has_self = false;
                for (const Neighbour& nb : found) has_self |= ids[nb.index] == i;
                // Duplicates of b may crowd b itself out of its k+1 nearest: put b first.
                row.push_back(static_cast<std::int32_t>(i));
                for (const Neighbour& nb : found) {
                    if (ids[nb.index] == i) continue;
                    if (!has_self && row.size() == knn_k + 1) break;
                    row.push_back(static_cast<std::int32_t>(ids[nb.index]));
                }
            });
    }
    if (radius > 0.0) {
        // x-y distances as 3D ones of the points laid flat: the grid's answer, and the k-d
        // tree's where no grid fits, are then those of an x-y search bit for bit (a zero
        // height difference adds an exact 0 to the sum).
        const std::vector<Eigen::Vector3d> flat = flattened(positions, members);
        const PointSearch xy_index(flat, radius);
        lists.xy_radius =
            build_member_rows(n, members, [&](std::size_t i, std::vector<std::int32_t>& row) {
                thread_local std::vector<Neighbour> found;
                xy_index.radius_search(Eigen::Vector3d(positions[i].x(), positions[i].y(), 0.0),
                                       radius, found);
                for (const Neighbour& nb : found)
                    row.push_back(static_cast<std::int32_t>(members[nb.index]));
            });
        lists.block_xy_radius =
            build_member_rows(n, members, [&](std::size_t i, std::vector<std::int32_t>& row) {
                for (const std::int32_t* j = lists.xy_radius.begin(i); j != lists.xy_radius.end(i);
                     ++j) {
                    if (block_of(static_cast<std::size_t>(*j)) == block_of(i)) row.push_back(*j);
                }
            });
    }
    return lists;
}

NeighbourLists interior_to_boundary_lists(const std::vector<Eigen::Vector3d>& positions,
                                          const std::vector<std::uint8_t>& boundary,
                                          double radius) {
    const std::vector<std::uint32_t> members = boundary_members(boundary);
    const PointIndex index(gather(positions, members), SearchSpace::k3d);
    return build_rows(positions.size(), [&](std::size_t i, std::vector<std::int32_t>& row) {
        if (boundary[i] != 0 || members.empty()) return;
        thread_local std::vector<Neighbour> found;
        index.radius_search(positions[i], radius, found);
        for (const Neighbour& nb : found)
            row.push_back(static_cast<std::int32_t>(members[nb.index]));
    });
}

}  // namespace lidar_refine
