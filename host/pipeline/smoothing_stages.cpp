// The public smoothing stage functions (algorithm.md sections 1-2): validate once, build the
// stage's neighbour lists once, run the iteration loop over double buffers, call the backend
// once per pass. The *_with_lists variants are the stages' bodies; the smoothing step calls
// them with lists it built itself and parameters it validated itself. The boundary stages pass
// the backend only the points they read and move (pipeline/point_subset.hpp).

#include <string>
#include <utility>

#include "core/validation.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/stages.hpp"
#include "neighbours/stage_lists.hpp"
#include "pipeline/compute_backend.hpp"
#include "pipeline/point_subset.hpp"
#include "pipeline/stage_functions.hpp"

namespace lidar_refine {
namespace {

void require_boundary_labels(const PointCloud& cloud, const std::string& stage) {
    require_labels(cloud, stage);
    require_roof_blocks(cloud, stage);
}

std::vector<std::uint8_t> boundary_flags(const PointCloud& cloud) {
    std::vector<std::uint8_t> flags(cloud.size(), 0);
    for (std::size_t i = 0; i < cloud.size(); ++i) flags[i] = is_boundary(cloud.labels[i]) ? 1 : 0;
    return flags;
}

std::size_t count_changed(const std::vector<Eigen::Vector3d>& a,
                          const std::vector<Eigen::Vector3d>& b) {
    std::size_t changed = 0;
    for (std::size_t i = 0; i < a.size(); ++i) changed += a[i] != b[i] ? 1 : 0;
    return changed;
}

}  // namespace

void estimate_normals(PointCloud& cloud, const NormalParams& params, Backend& backend) {
    params.validate();
    require_resolved("normals.radius", params.radius);
    estimate_normals_with_lists(
        cloud, backend,
        radius_or_knn_lists(cloud.positions, params.radius, static_cast<std::size_t>(params.k)));
}

void estimate_normals_with_lists(PointCloud& cloud, Backend& backend, NeighbourLists lists) {
    std::vector<Eigen::Vector3d> normals;
    passes_of(backend).estimate_normals_consuming(cloud.positions, std::move(lists), normals);
    cloud.normals = std::move(normals);
}

BoundaryDetection detect_boundary(PointCloud& cloud, const BoundaryParams& params,
                                  Backend& backend) {
    params.validate();
    require_resolved("boundary.radius", params.radius);
    require_resolved("boundary.height_tolerance", params.height_tolerance);
    require_resolved("boundary.max_radius", params.max_radius);
    require_normals(cloud, "detect_boundary");
    return detect_boundary_with_lists(
        cloud, params, backend,
        radius_lists_with_minimum(cloud.positions, params.radius, params.max_radius,
                                  boundary_candidate_minimum(params)));
}

BoundaryDetection detect_boundary_with_lists(PointCloud& cloud, const BoundaryParams& params,
                                             Backend& backend, NeighbourLists lists) {
    BoundaryDetection detection;
    passes_of(backend).detect_boundary_consuming(cloud.positions, cloud.normals, std::move(lists),
                                                 params, detection);
    cloud.labels.resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        cloud.labels[i] = detection.flags[i] != 0 ? PointLabel::kBoundary : PointLabel::kInterior;
    }
    return detection;
}

void smooth_normals(PointCloud& cloud, const NormalSmoothingParams& params, Backend& backend) {
    params.validate();
    require_resolved("normal_smoothing.radius", params.radius);
    require_resolved("normal_smoothing.sigma_f", params.sigma_f);
    require_normals(cloud, "smooth_normals");
    if (params.iterations == 0 || cloud.empty()) return;
    smooth_normals_with_lists(cloud, params, backend,
                              radius_lists_with_self(cloud.positions, params.radius));
}

void smooth_normals_with_lists(PointCloud& cloud, const NormalSmoothingParams& params,
                               Backend& backend, const NeighbourLists& lists) {
    if (params.iterations == 0 || cloud.empty()) return;
    const HeldInputs held(passes_of(backend), {&cloud.positions, &lists});
    passes_of(backend).smooth_normals_repeatedly(cloud.positions, cloud.normals, lists, params,
                                                 params.iterations);
}

std::size_t smooth_positions(PointCloud& cloud, const PositionSmoothingParams& params,
                             Backend& backend) {
    params.validate();
    require_resolved("position_smoothing.radius", params.radius);
    require_resolved("position_smoothing.sigma_f", params.sigma_f);
    require_normals(cloud, "smooth_positions");
    if (params.iterations == 0 || cloud.empty()) return 0;
    return smooth_positions_with_lists(cloud, params, backend,
                                       radius_lists_with_self(cloud.positions, params.radius));
}

std::size_t smooth_positions_with_lists(PointCloud& cloud, const PositionSmoothingParams& params,
                                        Backend& backend, const NeighbourLists& lists) {
    if (params.iterations == 0 || cloud.empty()) return 0;
    const std::vector<Eigen::Vector3d> start = cloud.positions;
    std::vector<Eigen::Vector3d> next;
    const HeldInputs held(passes_of(backend), {&cloud.normals, &lists});
    for (int it = 0; it < params.iterations; ++it) {
        passes_of(backend).smooth_positions(cloud.positions, cloud.normals, lists, params, next);
        cloud.positions.swap(next);
    }
    return count_changed(start, cloud.positions);
}

std::vector<Eigen::Vector3d> estimate_boundary_directions(const PointCloud& cloud,
                                                          const BoundaryDirectionParams& params,
                                                          Backend& backend) {
    params.validate();
    require_boundary_labels(cloud, "estimate_boundary_directions");
    const std::vector<std::uint8_t> flags = boundary_flags(cloud);
    const BoundaryLists lists = build_boundary_lists(cloud.positions, flags, cloud.roof_blocks,
                                                     static_cast<std::size_t>(params.k), 0.0);
    // Interior points have empty rows, for which every backend gives the zero direction.
    std::vector<Eigen::Vector3d> directions(cloud.size(), Eigen::Vector3d::Zero());
    const PointSubset boundary(flags);
    if (boundary.size() == 0) return directions;
    std::vector<Eigen::Vector3d> part;
    passes_of(backend).estimate_boundary_directions(boundary.gather(cloud.positions),
                                                    boundary.restrict(lists.block_knn), part);
    boundary.scatter(part, directions);
    return directions;
}

void smooth_boundary_directions(const PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                                const BoundaryDirectionSmoothingParams& params, Backend& backend) {
    params.validate();
    require_resolved("boundary_direction_smoothing.radius", params.radius);
    require_resolved("boundary_direction_smoothing.sigma_f", params.sigma_f);
    require_boundary_labels(cloud, "smooth_boundary_directions");
    if (directions.size() != cloud.size()) {
        throw InputError("smooth_boundary_directions: " + std::to_string(directions.size()) +
                         " directions for " + std::to_string(cloud.size()) + " points");
    }
    if (params.iterations == 0 || cloud.empty()) return;
    const std::vector<std::uint8_t> flags = boundary_flags(cloud);
    const BoundaryLists lists =
        build_boundary_lists(cloud.positions, flags, cloud.roof_blocks, 0, params.radius);
    // Boundary rows name boundary points only; interior points keep their direction.
    const PointSubset boundary(flags);
    if (boundary.size() == 0) return;
    const std::vector<Eigen::Vector3d> positions = boundary.gather(cloud.positions);
    const NeighbourLists xy_radius = boundary.restrict(lists.xy_radius);
    const NeighbourLists block_xy_radius = boundary.restrict(lists.block_xy_radius);
    std::vector<Eigen::Vector3d> part = boundary.gather(directions), next;
    const HeldInputs held(passes_of(backend), {&positions, &xy_radius, &block_xy_radius});
    for (int it = 0; it < params.iterations; ++it) {
        passes_of(backend).smooth_boundary_directions(positions, part, xy_radius, block_xy_radius,
                                                      params, next);
        part.swap(next);
    }
    boundary.scatter(part, directions);
}

BoundarySmoothingCounts smooth_boundary_positions(PointCloud& cloud,
                                                  const std::vector<Eigen::Vector3d>& directions,
                                                  const BoundaryPositionSmoothingParams& params,
                                                  const InteriorFollowParams& follow,
                                                  Backend& backend) {
    params.validate();
    follow.validate();
    require_resolved("boundary_position_smoothing.radius", params.radius);
    require_resolved("boundary_position_smoothing.sigma_f", params.sigma_f);
    if (follow.enabled) require_resolved("interior_follow.radius", follow.radius);
    require_boundary_labels(cloud, "smooth_boundary_positions");
    require_normals(cloud, "smooth_boundary_positions");
    if (directions.size() != cloud.size()) {
        throw InputError("smooth_boundary_positions: " + std::to_string(directions.size()) +
                         " directions for " + std::to_string(cloud.size()) + " points");
    }
    BoundarySmoothingCounts counts;
    if (params.iterations == 0 || cloud.empty()) return counts;
    const std::vector<std::uint8_t> flags = boundary_flags(cloud);
    const BoundaryLists lists =
        build_boundary_lists(cloud.positions, flags, cloud.roof_blocks, 0, params.radius);
    const NeighbourLists follow_lists =
        follow.enabled ? interior_to_boundary_lists(cloud.positions, flags, follow.radius)
                       : NeighbourLists{};
    // The passes read and move the boundary points and the interior points with a boundary
    // point in follow reach; no other point has a row.
    std::vector<std::uint8_t> touched = flags;
    if (follow.enabled) {
        for (std::size_t i = 0; i < touched.size(); ++i) touched[i] |= follow_lists.count(i) > 0;
    }
    const PointSubset subset(touched);
    if (subset.size() == 0) return counts;
    const std::vector<Eigen::Vector3d> start = subset.gather(cloud.positions);
    const std::vector<Eigen::Vector3d> normals = subset.gather(cloud.normals);
    const std::vector<Eigen::Vector3d> part_directions = subset.gather(directions);
    const NeighbourLists xy_radius = subset.restrict(lists.xy_radius);
    const NeighbourLists block_xy_radius = subset.restrict(lists.block_xy_radius);
    const NeighbourLists follow_rows =
        follow.enabled ? subset.restrict(follow_lists) : NeighbourLists{};
    const std::vector<std::uint8_t> part_flags = subset.gather(flags);
    std::vector<Eigen::Vector3d> positions = start, moved, next;
    std::vector<std::uint8_t> followed_any(subset.size(), 0), followed;
    ComputeBackend& passes = passes_of(backend);
    const HeldInputs held(passes,
                          {&normals, &part_directions, &xy_radius, &block_xy_radius, &follow_rows});
    for (int it = 0; it < params.iterations; ++it) {
        passes.smooth_boundary_positions(positions, normals, part_directions, xy_radius,
                                         block_xy_radius, params, moved);
        if (follow.enabled) {
            passes.follow_interior(positions, moved, follow_rows, next, followed);
            for (std::size_t k = 0; k < followed.size(); ++k) followed_any[k] |= followed[k];
            positions.swap(next);
        } else {
            positions.swap(moved);
        }
    }
    subset.scatter(positions, cloud.positions);
    for (std::size_t k = 0; k < subset.size(); ++k) {
        if (part_flags[k] != 0 && positions[k] != start[k]) ++counts.boundary_moved;
        counts.interior_followed += followed_any[k];
    }
    return counts;
}

}  // namespace lidar_refine
