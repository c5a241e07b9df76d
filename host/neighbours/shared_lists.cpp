#include "neighbours/shared_lists.hpp"

#include <algorithm>
#include <string>

#include "lidar_refine/error.hpp"
#include "neighbours/stage_lists.hpp"

namespace lidar_refine {

SharedNeighbourLists::SharedNeighbourLists(const std::vector<Eigen::Vector3d>& positions,
                                           const SharedListRadii& radii, RowSearch search)
    : positions_(positions), radii_(radii) {
    const std::size_t n = positions.size();
    double keep = radii.boundary_radius;
    for (const double r : radii.radii) keep = std::max(keep, r);
    const std::size_t minimum = radii.boundary_minimum;
    // The same outer radius as radius_lists_with_minimum, widened to every derived radius.
    const double outer = std::max(keep, minimum > 0 ? radii.boundary_max_radius : keep);
    if (search == RowSearch::kGrid && outer > 0.0 && GridIndex::fits(positions, outer)) {
        grid_ = std::make_unique<GridIndex>(positions, outer);
    }
    const double keep_sq = keep * keep;
    const double boundary_sq = radii.boundary_radius * radii.boundary_radius;
    const double boundary_outer = std::max(
        radii.boundary_radius, minimum > 0 ? radii.boundary_max_radius : radii.boundary_radius);
    const double boundary_outer_sq = boundary_outer * boundary_outer;
    std::vector<double> radii_sq;
    for (const double r : radii.radii) radii_sq.push_back(r * r);
    self_slot_.assign(n, 0);
    boundary_length_.assign(n, 0);
    within_.assign(radii.radii.size(), std::vector<std::int32_t>(n, 0));
    rows_ = build_rows(n, [&](std::size_t i, std::vector<std::int32_t>& row) {
        thread_local std::vector<Neighbour> found;
        if (grid_) {
            grid_->radius_search(positions[i], outer, found);
        } else {
            tree().radius_search(positions[i], outer, found);
        }
        bool boundary_open = true;
        for (const Neighbour& nb : found) {
            if (nb.index == i) {
                self_slot_[i] = static_cast<std::int32_t>(row.size());
                continue;
            }
            // The row is a prefix of the (distance, index) order: every point within `keep`,
            // then more until the boundary minimum is reached.
            if (nb.distance_sq > keep_sq && row.size() >= minimum) break;
            // The rule of radius_lists_with_minimum: its candidates are a prefix of this row.
            boundary_open = boundary_open && nb.distance_sq <= boundary_outer_sq &&
                            (nb.distance_sq <= boundary_sq || row.size() < minimum);
            if (boundary_open) ++boundary_length_[i];
            for (std::size_t r = 0; r < radii_sq.size(); ++r) {
                if (nb.distance_sq <= radii_sq[r]) ++within_[r][i];
            }
            row.push_back(static_cast<std::int32_t>(nb.index));
        }
    });
}

const PointIndex& SharedNeighbourLists::tree() const {
    std::call_once(tree_once_,
                   [&] { tree_ = std::make_unique<PointIndex>(positions_, SearchSpace::k3d); });
    return *tree_;
}

const std::vector<std::int32_t>& SharedNeighbourLists::within(double radius) const {
    for (std::size_t r = 0; r < radii_.radii.size(); ++r) {
        if (radii_.radii[r] == radius) return within_[r];
    }
    throw InvalidParameter("refine: radius " + std::to_string(radius) +
                           " is not one of the shared neighbour lists' radii");
}

NeighbourLists SharedNeighbourLists::radius_lists_with_self(double radius) const {
    const std::vector<std::int32_t>& counts = within(radius);
    return build_rows(positions_.size(), [&](std::size_t i, std::vector<std::int32_t>& row) {
        // The point itself sorts before every neighbour at a larger distance, so its slot lies
        // inside any radius prefix.
        const std::int32_t* first = rows_.begin(i);
        row.insert(row.end(), first, first + self_slot_[i]);
        row.push_back(static_cast<std::int32_t>(i));
        row.insert(row.end(), first + self_slot_[i], first + counts[i]);
    });
}

NeighbourLists SharedNeighbourLists::radius_or_knn_lists(double radius, std::size_t k) const {
    const std::vector<std::int32_t>& counts = within(radius);
    const std::size_t n = positions_.size();
    return build_rows(n, [&](std::size_t i, std::vector<std::int32_t>& row) {
        const std::int32_t* first = rows_.begin(i);
        const auto within_count = static_cast<std::size_t>(counts[i]);
        // N_r(p) with the point holds within_count + 1 points, the k+1 nearest min(k+1, n).
        if (n >= k + 1 && within_count >= k) {
            row.insert(row.end(), first, first + within_count);
            return;
        }
        // The k+1 nearest less the point itself (or the k nearest others when duplicates crowd
        // it out) are the first k others of the (distance, index) order.
        if (n >= k + 1 && rows_.count(i) >= k) {
            row.insert(row.end(), first, first + k);
            return;
        }
        // The row is too short (a sparse point): query as radius_or_knn_lists does.
        append_radius_or_knn_row(tree(), positions_[i], i, radius, k, row);
    });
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
