#include "lidar_refine/point_cloud.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "kernels/shared_types.h"
#include "lidar_refine/error.hpp"

namespace lidar_refine {

// The public label values are the kernels' constants: one file format for both.
static_assert(static_cast<int>(PointLabel::kInterior) == LR_LABEL_INTERIOR);
static_assert(static_cast<int>(PointLabel::kBoundary) == LR_LABEL_BOUNDARY);
static_assert(static_cast<int>(PointLabel::kInsertedInterior) == LR_LABEL_INSERTED_INTERIOR);
static_assert(static_cast<int>(PointLabel::kInsertedBoundary) == LR_LABEL_INSERTED_BOUNDARY);
static_assert(static_cast<int>(PointLabel::kInsertedFeature) == LR_LABEL_INSERTED_FEATURE);

Eigen::Vector3d choose_local_origin(const std::vector<Eigen::Vector3d>& world_positions) {
    if (world_positions.empty()) return Eigen::Vector3d::Zero();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (const auto& p : world_positions) {
        if (!p.allFinite()) continue;
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    if (!lo.allFinite()) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d centre = 0.5 * (lo + hi);
    return Eigen::Vector3d(std::round(centre.x()), std::round(centre.y()), std::round(centre.z()));
}

PointCloud make_point_cloud(std::vector<Eigen::Vector3d> world_positions) {
    PointCloud cloud;
    cloud.origin = choose_local_origin(world_positions);
    for (auto& p : world_positions) p -= cloud.origin;
    cloud.positions = std::move(world_positions);
    cloud.original_count = cloud.positions.size();
    return cloud;
}

namespace {

// Finite but absurd coordinates (a LAS scale of 1e300, values near 1e308) would overflow the
// spacing estimate and every squared distance; no survey in metres spans this far.
constexpr double kMaxExtent = 1e7;  // metres, 10,000 km

void check_size(std::size_t actual, std::size_t expected, const char* what,
                const std::string& context) {
    if (actual != 0 && actual != expected) {
        throw InputError(context + ": " + what + " has " + std::to_string(actual) +
                         " entries for " + std::to_string(expected) + " points");
    }
}

}  // namespace

void validate_point_cloud(const PointCloud& cloud, const std::string& context) {
    const std::size_t n = cloud.size();
    check_size(cloud.normals.size(), n, "normals", context);
    check_size(cloud.labels.size(), n, "labels", context);
    check_size(cloud.roof_blocks.size(), n, "roof blocks", context);
    check_size(cloud.classification.size(), n, "classification", context);
    if (cloud.records) {
        if (cloud.source_index.size() != n) {
            throw InputError(context + ": source_index must have one entry per point");
        }
        for (std::size_t i = 0; i < n; ++i) {
            if (cloud.source_index[i] >= cloud.records->count()) {
                throw InputError(context + ": point " + std::to_string(i) +
                                 " refers to a missing attribute record");
            }
        }
    }
    if (cloud.original_count > n) {
        throw InputError(context + ": original_count exceeds the point count");
    }
    if (!cloud.origin.allFinite()) throw InputError(context + ": origin is not finite");
    for (std::size_t i = 0; i < n; ++i) {
        if (!cloud.positions[i].allFinite()) {
            throw InputError(context + ": point " + std::to_string(i) +
                             " has a non-finite coordinate");
        }
    }
    for (std::size_t i = 0; i < cloud.normals.size(); ++i) {
        if (!cloud.normals[i].allFinite()) {
            throw InputError(context + ": point " + std::to_string(i) + " has a non-finite normal");
        }
    }
}

void require_plausible_extent(const PointCloud& cloud, const std::string& context) {
    if (cloud.empty()) return;
    Eigen::Vector3d lo = cloud.positions.front(), hi = lo;
    for (const Eigen::Vector3d& p : cloud.positions) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const char* const axes[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
        const double span = hi[a] - lo[a];
        if (!(span <= kMaxExtent)) {
            char range[160];
            std::snprintf(range, sizeof range, "%g m along %s (from %g to %g)", span, axes[a],
                          cloud.origin[a] + lo[a], cloud.origin[a] + hi[a]);
            throw InputError(context + ": the points span " + range +
                             ", more than 10,000 km: check the file's coordinates (LAS scale "
                             "and offset)");
        }
    }
}

void append_inserted_point(PointCloud& cloud, const Eigen::Vector3d& position,
                           const Eigen::Vector3d& normal, PointLabel label,
                           std::size_t nearest_original) {
    const std::size_t n = cloud.size();
    cloud.positions.push_back(position);
    if (cloud.has_normals() || n == 0) cloud.normals.push_back(normal);
    if (cloud.has_labels() || n == 0) cloud.labels.push_back(label);
    if (!cloud.roof_blocks.empty())
        cloud.roof_blocks.push_back(cloud.roof_blocks[nearest_original]);
    if (!cloud.classification.empty()) {
        cloud.classification.push_back(cloud.classification[nearest_original]);
    }
    if (cloud.records) cloud.source_index.push_back(cloud.source_index[nearest_original]);
}

PointCloud select_points(const PointCloud& full, const std::vector<std::uint32_t>& indices) {
    PointCloud sub;
    sub.origin = full.origin;
    sub.records = full.records;
    sub.original_count = indices.size();
    sub.positions.reserve(indices.size());
    for (const auto i : indices) {
        if (i >= full.original_count) {
            throw InputError("select_points: index " + std::to_string(i) +
                             " is not an original point");
        }
        sub.positions.push_back(full.positions[i]);
        if (full.has_normals()) sub.normals.push_back(full.normals[i]);
        if (full.has_labels()) sub.labels.push_back(full.labels[i]);
        if (!full.roof_blocks.empty()) sub.roof_blocks.push_back(full.roof_blocks[i]);
        if (!full.classification.empty()) sub.classification.push_back(full.classification[i]);
        if (full.records) sub.source_index.push_back(full.source_index[i]);
    }
    return sub;
}

PointCloud merge_refined(const PointCloud& full, const std::vector<std::uint32_t>& indices,
                         const PointCloud& refined) {
    if (refined.original_count != indices.size()) {
        throw InputError("merge_refined: refined cloud does not match the selection");
    }
    PointCloud out = full;
    out.positions.resize(full.original_count);
    out.original_count = full.original_count;
    const Eigen::Vector3d shift = refined.origin - full.origin;
    const std::size_t n = full.original_count;
    if (refined.has_normals()) {
        // Unselected points have no normal of their own; up is the honest default for 2.5D data.
        if (out.normals.size() != n) out.normals.assign(n, Eigen::Vector3d::UnitZ());
        out.normals.resize(n);
    }
    if (refined.has_labels()) out.labels.assign(n, PointLabel::kInterior);
    out.roof_blocks.clear();
    out.classification.resize(full.classification.empty() ? 0 : n);
    out.source_index.resize(full.records ? n : 0);
    for (std::size_t k = 0; k < indices.size(); ++k) {
        const std::size_t i = indices[k];
        out.positions[i] = refined.positions[k] + shift;
        if (refined.has_normals()) out.normals[i] = refined.normals[k];
        if (refined.has_labels()) out.labels[i] = refined.labels[k];
    }
    for (std::size_t k = refined.original_count; k < refined.size(); ++k) {
        out.positions.push_back(refined.positions[k] + shift);
        if (refined.has_normals()) out.normals.push_back(refined.normals[k]);
        if (refined.has_labels()) out.labels.push_back(refined.labels[k]);
        if (!refined.classification.empty()) {
            out.classification.push_back(refined.classification[k]);
        }
        if (full.records) out.source_index.push_back(refined.source_index[k]);
    }
    if (!out.classification.empty() && out.classification.size() != out.size()) {
        out.classification.clear();
    }
    return out;
}

}  // namespace lidar_refine
