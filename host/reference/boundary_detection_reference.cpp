// algorithm.md section 1 + D5: boundary detection by the largest angular gap of the tangent-plane
// projections, with the robust centroid test of docs/decisions.md. The serial reference.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "kernels/shared_types.h"
#include "reference/reference_backend.hpp"

namespace lidar_refine::reference {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

// algorithm.md section 1: u = projection of the x-axis onto the tangent plane (the y-axis where n
// is nearly along x), v = n x u.
void tangent_frame(const Eigen::Vector3d& n, Eigen::Vector3d& u, Eigen::Vector3d& v) {
    const Eigen::Vector3d axis =
        std::abs(n.x()) > 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
    u = (axis - axis.dot(n) * n).normalized();
    v = n.cross(u);
}

struct PointResult {
    bool boundary = true;
    double largest_gap = kTwoPi;
    double centroid_offset = 0.0;
    std::int32_t kept = 0;
};

double largest_gap_of(std::vector<double>& angles) {
    if (angles.size() < 2) return kTwoPi;
    std::sort(angles.begin(), angles.end());
    double gap = angles.front() + kTwoPi - angles.back();
    for (std::size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
    return gap;
}

PointResult classify(const std::vector<Eigen::Vector3d>& positions,
                     const std::vector<Eigen::Vector3d>& normals, const NeighbourLists& neighbours,
                     const BoundaryParams& params, std::size_t i,
                     std::vector<Eigen::Vector2d>& projected, std::vector<double>& angles) {
    const Eigen::Vector3d& p = positions[i];
    const Eigen::Vector3d& n = normals[i];
    Eigen::Vector3d u, v;
    tangent_frame(n, u, v);
    const double r_sq = params.radius * params.radius;
    const double coincident_sq = 1e-18 * r_sq;
    projected.clear();
    std::size_t within_radius = 0;
    for (const std::int32_t* j = neighbours.begin(i); j != neighbours.end(i); ++j) {
        const Eigen::Vector3d d = positions[static_cast<std::size_t>(*j)] - p;
        // Within h in z or above p's tangent plane: a steep roof plane keeps its neighbours, and
        // a tilted noisy normal on a flat roof does not drop them.
        if (std::abs(d.z()) > params.height_tolerance &&
            std::abs(d.dot(n)) > params.height_tolerance)
            continue;
        const Eigen::Vector2d q(d.dot(u), d.dot(v));
        if (q.squaredNorm() <= coincident_sq) continue;  // duplicates have no direction
        projected.push_back(q);
        if (d.squaredNorm() <= r_sq) within_radius = projected.size();
    }
    // Candidates are sorted by distance, so those within r are a prefix.
    const std::size_t minimum = static_cast<std::size_t>(params.min_neighbours);
    const std::size_t used = std::max(within_radius, std::min(minimum, projected.size()));
    projected.resize(used);

    PointResult result;
    result.kept = static_cast<std::int32_t>(used);
    angles.clear();
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    double mean_distance = 0.0;
    for (const Eigen::Vector2d& q : projected) {
        angles.push_back(std::atan2(q.y(), q.x()));
        centroid += q;
        mean_distance += q.norm();
    }
    result.largest_gap = largest_gap_of(angles);
    if (used > 0) result.centroid_offset = centroid.norm() / mean_distance;
    const bool gap_open = result.largest_gap > params.theta_c();
    const bool off_centre =
        params.centroid_offset <= 0.0 || result.centroid_offset > params.centroid_offset;
    result.boundary = used < 3 || (gap_open && off_centre);  // D5
    return result;
}

}  // namespace

void ReferenceBackend::detect_boundary(const std::vector<Eigen::Vector3d>& positions,
                                       const std::vector<Eigen::Vector3d>& normals,
                                       const NeighbourLists& neighbours,
                                       const BoundaryParams& params, BoundaryDetection& out) {
    const std::size_t n = positions.size();
    out.flags.assign(n, 0);
    out.largest_gap.assign(n, 0.0);
    out.centroid_offset.assign(n, 0.0);
    out.kept_count.assign(n, 0);
    parallel_for_chunks(n, [&](std::size_t begin, std::size_t end) {
        std::vector<Eigen::Vector2d> projected;
        std::vector<double> angles;
        for (std::size_t i = begin; i < end; ++i) {
            const PointResult r =
                classify(positions, normals, neighbours, params, i, projected, angles);
            out.flags[i] = r.boundary ? static_cast<std::uint8_t>(LR_FLAG_BOUNDARY) : 0;
            out.largest_gap[i] = r.largest_gap;
            out.centroid_offset[i] = r.centroid_offset;
            out.kept_count[i] = r.kept;
        }
    });
}

}  // namespace lidar_refine::reference
