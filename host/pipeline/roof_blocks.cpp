// algorithm.md D4: roof blocks as connected components of "within r and |dz| <= h".

#include <algorithm>
#include <numeric>

#include "lidar_refine/error.hpp"
#include "lidar_refine/stages.hpp"
#include "neighbours/stage_lists.hpp"
#include "pipeline/stage_functions.hpp"

namespace lidar_refine {
namespace {

class DisjointSets {
  public:
    explicit DisjointSets(std::size_t n) : parent_(n) {
        std::iota(parent_.begin(), parent_.end(), std::size_t{0});
    }
    std::size_t find(std::size_t i) {
        while (parent_[i] != i) {
            parent_[i] = parent_[parent_[i]];
            i = parent_[i];
        }
        return i;
    }
    void unite(std::size_t a, std::size_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent_[std::max(a, b)] = std::min(a, b);
    }

  private:
    std::vector<std::size_t> parent_;
};

bool position_less(const Eigen::Vector3d& a, std::size_t ia, const Eigen::Vector3d& b,
                   std::size_t ib) {
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    if (a.z() != b.z()) return a.z() < b.z();
    return ia < ib;
}

}  // namespace

std::size_t compute_roof_blocks(PointCloud& cloud, const BoundaryParams& params) {
    params.validate();
    if (!(params.radius > 0.0) || !(params.height_tolerance > 0.0)) {
        throw InvalidParameter(
            "params: boundary.radius and boundary.height_tolerance must be "
            "resolved (RefineParams::resolve), got " +
            std::to_string(params.radius) + " and " + std::to_string(params.height_tolerance));
    }
    return compute_roof_blocks_with_lists(cloud, params,
                                          radius_lists_with_self(cloud.positions, params.radius));
}

std::size_t compute_roof_blocks_with_lists(PointCloud& cloud, const BoundaryParams& params,
                                           const NeighbourLists& lists) {
    const std::size_t n = cloud.size();
    if (lists.point_count() != n) {
        throw InputError("roof_blocks: neighbour lists for " + std::to_string(lists.point_count()) +
                         " points, the cloud has " + std::to_string(n));
    }
    DisjointSets sets(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (const std::int32_t* j = lists.begin(i); j != lists.end(i); ++j) {
            const auto k = static_cast<std::size_t>(*j);
            if (std::abs(cloud.positions[k].z() - cloud.positions[i].z()) <=
                params.height_tolerance) {
                sets.unite(i, k);
            }
        }
    }
    // Number blocks by their lexicographically smallest point, so labels survive reordering.
    std::vector<std::size_t> representative(n, n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t root = sets.find(i);
        std::size_t& best = representative[root];
        if (best == n || position_less(cloud.positions[i], i, cloud.positions[best], best))
            best = i;
    }
    std::vector<std::size_t> roots;
    for (std::size_t i = 0; i < n; ++i) {
        if (representative[i] != n) roots.push_back(i);
    }
    std::sort(roots.begin(), roots.end(), [&](std::size_t a, std::size_t b) {
        const std::size_t ra = representative[a], rb = representative[b];
        return position_less(cloud.positions[ra], ra, cloud.positions[rb], rb);
    });
    std::vector<std::int32_t> label_of_root(n, -1);
    for (std::size_t l = 0; l < roots.size(); ++l)
        label_of_root[roots[l]] = static_cast<std::int32_t>(l);
    cloud.roof_blocks.resize(n);
    for (std::size_t i = 0; i < n; ++i) cloud.roof_blocks[i] = label_of_root[sets.find(i)];
    return roots.size();
}

}  // namespace lidar_refine
