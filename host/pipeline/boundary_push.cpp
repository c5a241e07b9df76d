// algorithm.md 2.7: the outline push. The outermost samples of a roof lie inside its true edge,
// which falls anywhere in the gap to the next, missing, row: on average half that gap beyond
// them. Straightening a line through them keeps the offset, so each boundary point moves out by
// a share of its own across-edge gap, estimated from the local sampling (scan lines make it
// differ with the edge's direction), on its tangent plane so that eaves keep their height.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "core/parallel.hpp"
#include "core/validation.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/stages.hpp"
#include "neighbours/neighbours.hpp"
#include "neighbours/point_search.hpp"

namespace lidar_refine {
namespace {

// A neighbourhood centroid closer than this share of the window to the point leaves the outward
// side undecided (the points of a half window lie 0.5 R inside on average, an interior point's
// about 0).
constexpr double kMinimumCentroidOffset = 0.15;

// How far from a boundary point its square window of side `window` reaches (the corners).
double window_reach(double window) { return std::sqrt(2.0) * window; }

// The boundary points in x-y (z ignored), to find another block's rim beside a point.
struct BoundaryXy {
    std::vector<std::size_t> indices;  // into the cloud
    PointIndex index;                  // of their positions, SearchSpace::kXy
};

BoundaryXy boundary_xy_index(const PointCloud& cloud) {
    std::vector<std::size_t> indices;
    std::vector<Eigen::Vector3d> positions;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!is_boundary(cloud.labels[i])) continue;
        indices.push_back(i);
        positions.push_back(cloud.positions[i]);
    }
    return {std::move(indices), PointIndex(positions, SearchSpace::kXy)};
}

// Whether another block's boundary lies just beyond b in x-y (within `reach` outward): the
// ground around a building, the lower roof at a step. Those samples bracket the edge, and the
// x-y part of 2.5, which averages over the boundary points of every block, has already put the
// line between them; pushing it out would overshoot.
bool bracketed(const PointCloud& cloud, std::size_t b, const Eigen::Vector3d& across, double reach,
               const BoundaryXy& boundary_xy, std::vector<Neighbour>& found) {
    const Eigen::Vector2d outward = across.head<2>();
    if (!(outward.squaredNorm() > 1e-12)) return false;
    const Eigen::Vector2d unit = outward.normalized();
    boundary_xy.index.radius_search(cloud.positions[b], reach, found);
    for (const Neighbour& q : found) {
        const std::size_t i = boundary_xy.indices[q.index];
        if (cloud.roof_blocks[i] == cloud.roof_blocks[b]) continue;
        const Eigen::Vector2d d = (cloud.positions[i] - cloud.positions[b]).head<2>();
        if (d.dot(unit) > 0.0) return true;
    }
    return false;
}

// The outward move of boundary point b, from the positions before any point moved.
//
// The gap comes from a square window of side R on the roof side of b's line (along the line
// within R / 2 of b, across it from the line to R inside): rows parallel to the edge, c
// apart, put floor(R / c) + 1 rows in it, R / c + 1/2 on average, each holding as many points as
// the boundary row. So c = R / (N / M - 1/2) with N the window's same-block points and M its
// boundary points; the along-edge spacing cancels, and so does the density.
//
// Where the scan lines meet the edge at a shallow angle the outermost samples form a sawtooth:
// each line's last sample comes close to the edge, between them the boundary recedes by up to
// c. The edge then runs along the teeth, not half a gap beyond each point. So b moves to the
// window's envelope (its second outermost boundary point, so that one noisy point does not
// decide) plus `fraction` of the part of the gap its boundary points do not already spread
// over: half a gap for a straight row, nothing beyond the teeth of a sawtooth, and nothing at
// a corner, whose window holds the other edge's points deep inside.
Eigen::Vector3d outward_move(const PointCloud& cloud,
                             const std::vector<Eigen::Vector3d>& directions,
                             const BoundaryPushParams& params, std::size_t b,
                             const PointSearch& index, const BoundaryXy& boundary_xy,
                             std::vector<Neighbour>& found, std::vector<Neighbour>& beside) {
    const Eigen::Vector3d& n = cloud.normals[b];
    const Eigen::Vector3d along_raw = directions[b] - directions[b].dot(n) * n;
    if (!(along_raw.squaredNorm() > 1e-12)) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d along = along_raw.normalized();
    Eigen::Vector3d across = n.cross(along).normalized();
    const Eigen::Vector3d& p = cloud.positions[b];
    const std::int32_t block = cloud.roof_blocks[b];
    const double window = params.window;
    const double half = 0.5 * window;
    index.radius_search(p, window_reach(window), found);
    // The roof's side: where the same-block points within the window's half width lie.
    double offset_sum = 0.0;
    std::size_t count = 0;
    for (const Neighbour& q : found) {
        if (q.index == b || cloud.roof_blocks[q.index] != block) continue;
        const Eigen::Vector3d d = cloud.positions[q.index] - p;
        if (std::abs(d.dot(along)) > half || std::abs(d.dot(across)) > window) continue;
        offset_sum += d.dot(across);
        ++count;
    }
    if (count < 3) return Eigen::Vector3d::Zero();
    const double centroid_offset = offset_sum / static_cast<double>(count);
    if (std::abs(centroid_offset) < kMinimumCentroidOffset * window) return Eigen::Vector3d::Zero();
    if (centroid_offset > 0.0) across = -across;  // the roof lies on the inner side
    if (bracketed(cloud, b, across, half, boundary_xy, beside)) return Eigen::Vector3d::Zero();
    std::size_t in_window = 1;              // b itself is on the line
    std::vector<double> line_offsets{0.0};  // across-line offsets of the window's boundary points
    for (const Neighbour& q : found) {
        if (q.index == b || cloud.roof_blocks[q.index] != block) continue;
        const Eigen::Vector3d d = cloud.positions[q.index] - p;
        const double t = d.dot(across);
        if (std::abs(d.dot(along)) > half || t < -window || t > half) continue;
        ++in_window;
        if (is_boundary(cloud.labels[q.index])) line_offsets.push_back(t);
    }
    const double rows =
        static_cast<double>(in_window) / static_cast<double>(line_offsets.size()) - 0.5;
    if (!(rows > 0.5)) return Eigen::Vector3d::Zero();  // no row inside: not an edge
    const double gap = window / rows;
    const double cap = params.max_share_of_window * window;
    std::sort(line_offsets.begin(), line_offsets.end(), std::greater<double>());
    const double envelope = line_offsets.size() >= 3 ? line_offsets[1] : line_offsets[0];
    const double spread = envelope - line_offsets.back();
    const double move = envelope + params.fraction * std::max(0.0, gap - spread);
    return std::clamp(move, -cap, cap) * across;
}

}  // namespace

std::size_t push_boundary_outward(PointCloud& cloud, const std::vector<Eigen::Vector3d>& directions,
                                  const BoundaryPushParams& params) {
    params.validate();
    if (!(params.window > 0.0)) {
        throw InvalidParameter(
            "params: boundary_push.window must be resolved (RefineParams::resolve), got " +
            std::to_string(params.window));
    }
    require_labels(cloud, "push_boundary_outward");
    require_normals(cloud, "push_boundary_outward");
    require_roof_blocks(cloud, "push_boundary_outward");
    if (directions.size() != cloud.size()) {
        throw InputError("push_boundary_outward: " + std::to_string(directions.size()) +
                         " directions for " + std::to_string(cloud.size()) + " points");
    }
    if (params.fraction == 0.0 || cloud.empty()) return 0;
    if (std::none_of(cloud.labels.begin(), cloud.labels.end(), is_boundary)) return 0;
    const PointSearch index(cloud.positions, window_reach(params.window));
    const BoundaryXy boundary_xy = boundary_xy_index(cloud);
    std::vector<Eigen::Vector3d> moves(cloud.size(), Eigen::Vector3d::Zero());
    parallel_for_chunks(cloud.size(), [&](std::size_t begin, std::size_t end) {
        std::vector<Neighbour> found, beside;
        for (std::size_t i = begin; i < end; ++i) {
            if (is_boundary(cloud.labels[i]))
                moves[i] =
                    outward_move(cloud, directions, params, i, index, boundary_xy, found, beside);
        }
    });
    // Jacobi: every move was measured on the positions before the first one was applied.
    std::size_t moved = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (moves[i].isZero()) continue;
        cloud.positions[i] += moves[i];
        ++moved;
    }
    return moved;
}

}  // namespace lidar_refine
