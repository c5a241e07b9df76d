#include "neighbours/shared_lists.hpp"

#include <algorithm>
#include <string>

#include "lidar_refine/error.hpp"
#include "neighbours/csr_builder.hpp"
#include "neighbours/stage_lists.hpp"

namespace lidar_refine {
namespace {

// The pipeline derives at most four radii (boundary, both smoothings, normals).
constexpr std::size_t kMaxDistinctRadii = 8;

// How far (in outer radii) the grid looks for a sparse point's k nearest before the k-d tree is
// built for it: a point that far from k others is an outlier, and rare.
constexpr double kSparseReach = 16.0;

}  // namespace

SharedNeighbourLists::SharedNeighbourLists(const std::vector<Eigen::Vector3d>& positions,
                                           const SharedListRadii& radii, RowSearch search)
    : positions_(positions), radii_(radii) {
    const std::size_t n = positions.size();
    double keep = radii.boundary_radius;
    for (const double r : radii.radii) keep = std::max(keep, r);
    const std::size_t minimum = radii.boundary_minimum;
    // The same outer radius as radius_lists_with_minimum, widened to every derived radius.
    const double outer = std::max(keep, minimum > 0 ? radii.boundary_max_radius : keep);
    outer_ = outer;
    if (search == RowSearch::kGrid && outer > 0.0 && GridIndex::fits(positions, outer)) {
        grid_ = std::make_unique<GridIndex>(positions, outer);
    }
    const double keep_sq = keep * keep;
    const double boundary_sq = radii.boundary_radius * radii.boundary_radius;
    const double boundary_outer = std::max(
        radii.boundary_radius, minimum > 0 ? radii.boundary_max_radius : radii.boundary_radius);
    const double boundary_outer_sq = boundary_outer * boundary_outer;
    // The derived radii are often all one value (the defaults): each distinct one is counted
    // once and its count shared.
    std::vector<double> distinct_sq;
    radius_slot_.clear();
    for (const double r : radii.radii) {
        const auto at = std::find(distinct_sq.begin(), distinct_sq.end(), r * r);
        radius_slot_.push_back(static_cast<std::size_t>(at - distinct_sq.begin()));
        if (at == distinct_sq.end()) distinct_sq.push_back(r * r);
    }
    if (distinct_sq.size() > kMaxDistinctRadii) {
        throw InvalidParameter("refine: more than " + std::to_string(kMaxDistinctRadii) +
                               " distinct radii for the shared neighbour lists");
    }
    self_slot_.assign(n, 0);
    boundary_length_.assign(n, 0);
    within_.assign(distinct_sq.size(), std::vector<std::int32_t>(n, 0));
    rows_ = build_rows(n, [&](std::size_t i, std::vector<std::int32_t>& row) {
        thread_local std::vector<Neighbour> found;
        if (grid_) {
            grid_->radius_search(positions[i], outer, found);
        } else {
            tree().radius_search(positions[i], outer, found);
        }
        // Counted in locals: stores into the per-point arrays inside the loop cost as much as
        // the query's sorting.
        std::int32_t counts[kMaxDistinctRadii] = {};
        std::int32_t boundary_count = 0;
        bool boundary_open = true;
        row.reserve(found.size());
        for (const Neighbour& nb : found) {
            if (nb.index == i) {
                self_slot_[i] = static_cast<std::int32_t>(row.size());
                continue;
            }
            const double d = nb.distance_sq;
            // The row is a prefix of the (distance, index) order: every point within `keep`,
            // then more until the boundary minimum is reached.
            if (d > keep_sq && row.size() >= minimum) break;
            // The rule of radius_lists_with_minimum: its candidates are a prefix of this row.
            boundary_open = boundary_open && d <= boundary_outer_sq &&
                            (d <= boundary_sq || row.size() < minimum);
            boundary_count += boundary_open ? 1 : 0;
            for (std::size_t r = 0; r < distinct_sq.size(); ++r) {
                counts[r] += d <= distinct_sq[r] ? 1 : 0;
            }
            row.push_back(static_cast<std::int32_t>(nb.index));
        }
        boundary_length_[i] = boundary_count;
        for (std::size_t r = 0; r < distinct_sq.size(); ++r) within_[r][i] = counts[r];
    });
}

const PointIndex& SharedNeighbourLists::tree() const {
    std::call_once(tree_once_,
                   [&] { tree_ = std::make_unique<PointIndex>(positions_, SearchSpace::k3d); });
    return *tree_;
}

const std::vector<std::int32_t>& SharedNeighbourLists::within(double radius) const {
    for (std::size_t r = 0; r < radii_.radii.size(); ++r) {
        if (radii_.radii[r] == radius) return within_[radius_slot_[r]];
    }
    throw InvalidParameter("refine: radius " + std::to_string(radius) +
                           " is not one of the shared neighbour lists' radii");
}

NeighbourLists SharedNeighbourLists::radius_lists_with_self(double radius) const {
    const std::vector<std::int32_t>& counts = within(radius);
    std::vector<std::int32_t> lengths(counts.size());
    for (std::size_t i = 0; i < counts.size(); ++i) lengths[i] = counts[i] + 1;
    return build_sized_rows(lengths, [&](std::size_t i, std::int32_t* out) {
        // The point itself sorts before every neighbour at a larger distance, so its slot lies
        // inside any radius prefix.
        const std::int32_t* first = rows_.begin(i);
        out = std::copy(first, first + self_slot_[i], out);
        *out++ = static_cast<std::int32_t>(i);
        std::copy(first + self_slot_[i], first + counts[i], out);
    });
}

NeighbourLists SharedNeighbourLists::radius_or_knn_lists(double radius, std::size_t k) const {
    const std::vector<std::int32_t>& counts = within(radius);
    const std::size_t n = positions_.size();
    // Each row is a prefix of the point's shared row: N_r(p) with the point holds counts[i] + 1
    // points, the k+1 nearest min(k+1, n), and the longer is the answer; where the shared row
    // is shorter than both (a sparse point) the row takes a search of its own.
    std::vector<std::int32_t> lengths(n);
    std::vector<std::uint32_t> sparse;
    for (std::size_t i = 0; i < n; ++i) {
        if (n >= k + 1 && static_cast<std::size_t>(counts[i]) >= k) {
            lengths[i] = counts[i];
        } else if (n >= k + 1 && rows_.count(i) >= k) {
            // The k+1 nearest less the point itself (or the k nearest others when duplicates
            // crowd it out) are the first k others of the (distance, index) order.
            lengths[i] = static_cast<std::int32_t>(k);
        } else {
            sparse.push_back(static_cast<std::uint32_t>(i));
        }
    }
    const NeighbourLists sparse_rows =
        build_rows(sparse.size(), [&](std::size_t m, std::vector<std::int32_t>& row) {
            append_sparse_row(sparse[m], radius, k, row);
        });
    std::vector<std::int32_t> sparse_slot(sparse.empty() ? 0 : n, -1);
    for (std::size_t m = 0; m < sparse.size(); ++m) {
        sparse_slot[sparse[m]] = static_cast<std::int32_t>(m);
        lengths[sparse[m]] = static_cast<std::int32_t>(sparse_rows.count(m));
    }
    return build_sized_rows(lengths, [&](std::size_t i, std::int32_t* out) {
        const bool own_search = !sparse_slot.empty() && sparse_slot[i] >= 0;
        const std::int32_t* first =
            own_search ? sparse_rows.begin(static_cast<std::size_t>(sparse_slot[i]))
                       : rows_.begin(i);
        std::copy(first, first + lengths[i], out);
    });
}

void SharedNeighbourLists::append_sparse_row(std::size_t i, double radius, std::size_t k,
                                             std::vector<std::int32_t>& row) const {
    // The answer of append_radius_or_knn_row: the points within `radius` when they are at least
    // k + 1 with the point itself, else the k + 1 nearest, less the point. A wider grid query
    // holding k + 1 points has both as prefixes of its (distance, index) order.
    if (grid_) {
        thread_local std::vector<Neighbour> found;
        const double radius_sq = radius * radius;
        for (double reach = 2.0 * outer_; reach <= kSparseReach * outer_; reach *= 2.0) {
            grid_->radius_search(positions_[i], std::max(reach, radius), found);
            if (found.size() < k + 1) continue;
            std::size_t within = 0;
            while (within < found.size() && found[within].distance_sq <= radius_sq) ++within;
            const std::size_t take = within >= k + 1 ? within : k + 1;
            for (std::size_t m = 0, kept = 0; m < take; ++m) {
                if (found[m].index == i) continue;
                if (within < k + 1 && kept == k) break;
                row.push_back(static_cast<std::int32_t>(found[m].index));
                ++kept;
            }
            return;
        }
    }
    append_radius_or_knn_row(tree(), positions_[i], i, radius, k, row);
}

NeighbourLists SharedNeighbourLists::release_boundary_candidates() {
    const std::size_t n = positions_.size();
    bool whole_rows = true;
    for (std::size_t i = 0; i < n && whole_rows; ++i) {
        whole_rows = static_cast<std::size_t>(boundary_length_[i]) == rows_.count(i);
    }
    NeighbourLists candidates;
    if (whole_rows) {
        candidates = std::move(rows_);
    } else {
        candidates = build_rows(n, [&](std::size_t i, std::vector<std::int32_t>& row) {
            row.insert(row.end(), rows_.begin(i), rows_.begin(i) + boundary_length_[i]);
        });
    }
    rows_ = NeighbourLists{};
    rows_.offsets.assign(n + 1, 0);
    std::fill(self_slot_.begin(), self_slot_.end(), 0);
    for (auto& counts : within_) std::fill(counts.begin(), counts.end(), 0);
    std::fill(boundary_length_.begin(), boundary_length_.end(), 0);
    return candidates;
}

}  // namespace lidar_refine
