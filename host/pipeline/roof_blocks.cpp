// algorithm.md D4: roof blocks as connected components of "in each other's neighbourhood and
// within h of each other in z or of each other's tangent plane"; the neighbourhood is boundary
// detection's (N_r(p), or the min_neighbours nearest within max_radius where N_r(p) holds
// fewer).

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <numeric>

#include "core/parallel.hpp"
#include "core/validation.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/stages.hpp"
#include "neighbours/stage_lists.hpp"
#include "pipeline/stage_functions.hpp"

namespace lidar_refine {
namespace {

// Union-find that threads can share: roots only ever link to a smaller index, by compare and
// swap, so no cycle can form and a lost race retries from the new roots. The sets it ends with
// are the graph's connected components whatever the order of the unions, and the labels are
// drawn from those (by their smallest point), so the schedule never shows in the output.
class ConcurrentDisjointSets {
  public:
    explicit ConcurrentDisjointSets(std::size_t n) : parent_(n) {
        for (std::size_t i = 0; i < n; ++i) parent_[i].store(static_cast<std::uint32_t>(i));
    }
    std::uint32_t find(std::uint32_t i) {
        while (true) {
            std::uint32_t p = parent_[i].load(std::memory_order_acquire);
            if (p == i) return i;
            const std::uint32_t grandparent = parent_[p].load(std::memory_order_acquire);
            // Path halving; a failed exchange only means another thread shortened it first.
            if (grandparent != p) parent_[i].compare_exchange_weak(p, grandparent);
            i = grandparent;
        }
    }
    void unite(std::uint32_t a, std::uint32_t b) {
        while (true) {
            a = find(a);
            b = find(b);
            if (a == b) return;
            if (a < b) std::swap(a, b);
            std::uint32_t expected = a;
            if (parent_[a].compare_exchange_strong(expected, b)) return;
        }
    }

  private:
    std::vector<std::atomic<std::uint32_t>> parent_;
};

// Whether p and q lie within h of each other in z, or each within h of the other's tangent
// plane: a slope of any steepness is one surface, a step higher than h is not, and a noisy
// normal on a flat roof does not cut it (docs/decisions.md, "Roof blocks").
bool same_surface(const PointCloud& cloud, std::size_t p, std::size_t q, double h) {
    const Eigen::Vector3d d = cloud.positions[q] - cloud.positions[p];
    if (std::abs(d.z()) <= h) return true;
    return std::abs(d.dot(cloud.normals[p])) <= h && std::abs(d.dot(cloud.normals[q])) <= h;
}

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
    if (!(params.max_radius > 0.0)) {
        throw InvalidParameter(
            "params: boundary.max_radius must be resolved (RefineParams::resolve), got " +
            std::to_string(params.max_radius));
    }
    require_normals(cloud, "compute_roof_blocks");
    return compute_roof_blocks_with_lists(
        cloud, params,
        radius_lists_with_minimum(cloud.positions, params.radius, params.max_radius,
                                  boundary_candidate_minimum(params)));
}

std::size_t compute_roof_blocks_with_lists(PointCloud& cloud, const BoundaryParams& params,
                                           const NeighbourLists& lists) {
    const std::size_t n = cloud.size();
    if (lists.point_count() != n) {
        throw InputError("roof_blocks: neighbour lists for " + std::to_string(lists.point_count()) +
                         " points, the cloud has " + std::to_string(n));
    }
    if (n >= std::numeric_limits<std::uint32_t>::max()) {
        throw InputError("roof_blocks: too many points for 32-bit indices");
    }
    ConcurrentDisjointSets sets(n);
    const double r_sq = params.radius * params.radius;
    const double past_r_sq = r_sq * (1.0 + 1e-9);
    const auto minimum = static_cast<std::size_t>(params.min_neighbours);
    parallel_for_chunks(n, [&](std::size_t begin, std::size_t end) {
        std::vector<std::uint32_t> kept;
        for (std::size_t i = begin; i < end; ++i) {
            // The neighbourhood boundary detection uses: every kept candidate within r, or the
            // `minimum` nearest kept ones (candidates are sorted by distance).
            kept.clear();
            std::size_t within_radius = 0;
            for (const std::int32_t* j = lists.begin(i); j != lists.end(i); ++j) {
                const auto k = static_cast<std::size_t>(*j);
                const double d_sq = (cloud.positions[k] - cloud.positions[i]).squaredNorm();
                // Past r (with room for the rounding of the rows' own distances, by which they
                // are sorted) with `minimum` kept, no later candidate is used.
                if (d_sq > past_r_sq && kept.size() >= minimum) break;
                if (k == i || !same_surface(cloud, i, k, params.height_tolerance)) continue;
                kept.push_back(static_cast<std::uint32_t>(k));
                if (d_sq <= r_sq) within_radius = kept.size();
            }
            const std::size_t used = std::max(within_radius, std::min(minimum, kept.size()));
            for (std::size_t u = 0; u < used; ++u) {
                sets.unite(static_cast<std::uint32_t>(i), kept[u]);
            }
        }
    });
    // Number blocks by their lexicographically smallest point, so labels survive reordering.
    std::vector<std::size_t> representative(n, n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t root = sets.find(static_cast<std::uint32_t>(i));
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
    for (std::size_t i = 0; i < n; ++i) {
        cloud.roof_blocks[i] = label_of_root[sets.find(static_cast<std::uint32_t>(i))];
    }
    return roots.size();
}

}  // namespace lidar_refine
