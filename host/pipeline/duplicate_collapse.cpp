#include "pipeline/duplicate_collapse.hpp"

#include <algorithm>
#include <numeric>
#include <utility>

#include "core/parallel.hpp"

namespace lidar_refine {
namespace {

bool same_position(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return a.x() == b.x() && a.y() == b.y() && a.z() == b.z();
}

// Copies the per-point values of point `from` of `source` onto the end of `target`.
void append_point(const PointCloud& source, std::size_t from, PointCloud& target) {
    target.positions.push_back(source.positions[from]);
    if (source.has_normals()) target.normals.push_back(source.normals[from]);
    if (source.has_labels()) target.labels.push_back(source.labels[from]);
    if (!source.roof_blocks.empty()) target.roof_blocks.push_back(source.roof_blocks[from]);
    if (!source.classification.empty()) {
        target.classification.push_back(source.classification[from]);
    }
    if (!source.source_index.empty()) target.source_index.push_back(source.source_index[from]);
}

PointCloud empty_like(const PointCloud& cloud) {
    PointCloud out;
    out.origin = cloud.origin;
    out.records = cloud.records;
    return out;
}

}  // namespace

DuplicateCollapse::DuplicateCollapse(PointCloud& cloud) {
    const std::size_t n = cloud.size();
    if (n < 2 || cloud.original_count != n) return;
    // By position, then by index: the first of each run of equal positions is the copy that
    // comes first in the input.
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    const auto& p = cloud.positions;
    parallel_sort(order, [&](std::uint32_t a, std::uint32_t b) {
        if (p[a].x() != p[b].x()) return p[a].x() < p[b].x();
        if (p[a].y() != p[b].y()) return p[a].y() < p[b].y();
        if (p[a].z() != p[b].z()) return p[a].z() < p[b].z();
        return a < b;
    });
    std::vector<std::uint32_t> first(n);
    for (std::size_t k = 0; k < n; ++k) {
        const bool repeats = k > 0 && same_position(p[order[k]], p[order[k - 1]]);
        first[order[k]] = repeats ? first[order[k - 1]] : order[k];
        if (repeats) ++duplicates_;
    }
    if (duplicates_ == 0) return;
    PointCloud representatives = empty_like(cloud);
    slot_of_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        if (first[i] == i) {
            slot_of_[i] = static_cast<std::uint32_t>(representatives.size());
            append_point(cloud, i, representatives);
        } else {
            slot_of_[i] = slot_of_[first[i]];
        }
    }
    representatives.original_count = representatives.size();
    full_ = std::move(cloud);
    cloud = std::move(representatives);
}

std::vector<std::size_t> DuplicateCollapse::representative_inputs() const {
    // Representatives take slots in input order, so an input point is one exactly when its slot
    // is the next one.
    std::vector<std::size_t> inputs;
    for (std::size_t i = 0; i < slot_of_.size(); ++i) {
        if (slot_of_[i] == inputs.size()) inputs.push_back(i);
    }
    return inputs;
}

void DuplicateCollapse::expand(PointCloud& refined,
                               std::vector<Eigen::Vector3d>& directions) const {
    if (duplicates_ == 0) return;
    const std::size_t n = full_.size();
    PointCloud out = empty_like(refined);
    std::vector<Eigen::Vector3d> expanded;
    for (std::size_t i = 0; i < n; ++i) {
        append_point(refined, slot_of_[i], out);
        // A copy keeps what is its own: its class and its attribute record.
        if (!full_.classification.empty()) out.classification.back() = full_.classification[i];
        if (!full_.source_index.empty()) out.source_index.back() = full_.source_index[i];
        if (!directions.empty()) expanded.push_back(directions[slot_of_[i]]);
    }
    for (std::size_t k = refined.original_count; k < refined.size(); ++k) {
        append_point(refined, k, out);
        if (!directions.empty()) expanded.push_back(directions[k]);
    }
    out.original_count = n;
    refined = std::move(out);
    if (!directions.empty()) directions = std::move(expanded);
}

}  // namespace lidar_refine
