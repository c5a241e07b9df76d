#pragma once
/// @file refine.hpp
/// The public refinement functions: one per stage (SPEC sections 0-2) and the smoothing
/// pipeline. Each validates its parameters once, builds the neighbour lists it needs, owns the
/// iteration loop and double buffers, and calls the backend once per pass.
///
/// Stage functions take resolved parameters (RefineParams::resolve: lengths in metres, > 0)
/// and throw InvalidParameter otherwise; smooth_point_cloud resolves them itself.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "lidar_refine/backend.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/params.hpp"
#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {

/// Result of the spacing estimate (SPEC D2).
struct SpacingEstimate {
    double spacing = 0.0;        ///< s = sqrt(area / distinct_count), metres; 0 if undefined
    double area = 0.0;           ///< occupied x-y area, square metres
    std::size_t duplicates = 0;  ///< points whose position equals an earlier point's exactly
    std::size_t distinct = 0;    ///< point count minus duplicates
};

/// SPEC D2: s = sqrt(A / N) with A the area of the occupied cells of an x-y grid of width
/// params.cell_factor * s (a fixed point found by iteration from the bounding box) and N the
/// number of distinct positions. Duplicates add no sampling, so they are counted and left out of
/// N. Clouds with fewer than 2 distinct positions give spacing 0. When params.spacing > 0 it is
/// returned as the spacing (duplicates are still counted). Does not depend on point order.
SpacingEstimate estimate_spacing(const PointCloud& cloud, const SpacingParams& params);

/// SPEC D3: fills cloud.normals by PCA over the k nearest points (N_r(p) when larger); each
/// point then takes the PCA plane of itself or a neighbour that fits it best, so ridges stay
/// sharp (differs from SPEC D3, docs/decisions.md). params must be resolved. Replaces existing
/// normals. Throws InvalidParameter for unresolved or out-of-range params.
void estimate_normals(PointCloud& cloud, const NormalParams& params, Backend& backend);

/// SPEC D4: fills cloud.roof_blocks with connected components of "q in N_r(p) and
/// |z_q - z_p| <= h". Labels are 0..count-1, numbered by each block's lexicographically smallest
/// (x, y, z) position, so they do not depend on point order. Returns the block count.
std::size_t compute_roof_blocks(PointCloud& cloud, const BoundaryParams& params);

/// SPEC section 1 + D5: fills cloud.labels with kBoundary / kInterior for every point and
/// returns the per-point statistics. Differs from the paper: the neighbourhood holds at least
/// params.min_neighbours points (within params.max_radius), docs/decisions.md. Needs normals
/// (throws InputError without them) and resolved params (InvalidParameter).
BoundaryDetection detect_boundary(PointCloud& cloud, const BoundaryParams& params,
                                  Backend& backend);

/// SPEC 2.1: params.iterations Jacobi passes of bilateral normal smoothing on all points.
void smooth_normals(PointCloud& cloud, const NormalSmoothingParams& params, Backend& backend);

/// SPEC 2.2: params.iterations passes of position smoothing along the normals. Neighbour lists
/// are built once from the positions at entry. Returns the number of points that moved.
std::size_t smooth_positions(PointCloud& cloud, const PositionSmoothingParams& params,
                             Backend& backend);

/// SPEC 2.3: the boundary direction of every boundary point (labels and roof_blocks needed);
/// (0, 0, 0) for interior points.
std::vector<Eigen::Vector3d> estimate_boundary_directions(const PointCloud& cloud,
                                                          const BoundaryDirectionParams& params,
                                                          Backend& backend);

/// SPEC 2.4: params.iterations passes of boundary direction smoothing, in place.
void smooth_boundary_directions(const PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                                const BoundaryDirectionSmoothingParams& params, Backend& backend);

/// Counts of one boundary position smoothing run.
struct BoundarySmoothingCounts {
    std::size_t boundary_moved = 0;     ///< boundary points that moved
    std::size_t interior_followed = 0;  ///< interior points moved by the follow-up (2.6)
};

/// SPEC 2.5 + 2.6: params.iterations passes of boundary position smoothing, each followed by
/// the interior follow-up when follow.enabled. Lists are built once at entry.
BoundarySmoothingCounts smooth_boundary_positions(PointCloud& cloud,
                                                  const std::vector<Eigen::Vector3d>& directions,
                                                  const BoundaryPositionSmoothingParams& params,
                                                  const InteriorFollowParams& follow,
                                                  Backend& backend);

/// One stage of a report.
struct StageReport {
    std::string name;         ///< e.g. "normal_smoothing"
    double seconds = 0.0;     ///< wall-clock time of the stage, lists included
    int iterations = 0;       ///< passes run (1 for single-pass stages, 0 when skipped)
    std::size_t points = 0;   ///< points the stage works on
    std::size_t changed = 0;  ///< points labelled boundary, moved or followed, per stage
};

/// What smooth_point_cloud did; the CLI's JSON report is filled from it.
struct SmoothingReport {
    std::string backend;  ///< Backend::name()
    std::size_t point_count = 0;
    double spacing = 0.0;            ///< s used, metres
    bool spacing_estimated = false;  ///< true when s came from estimate_spacing
    std::size_t duplicates = 0;      ///< exact duplicate positions
    bool normals_estimated = false;  ///< true when the input had no normals
    std::size_t roof_blocks = 0;
    std::size_t boundary_points = 0;
    std::size_t boundary_moved = 0;
    std::size_t interior_followed = 0;
    std::vector<StageReport> stages;  ///< in execution order
    double total_seconds = 0.0;
};

/// The whole smoothing step (SPEC sections 0-2): spacing, normals when the input has none,
/// roof blocks, boundary detection, normal and position smoothing, boundary directions and
/// their smoothing, boundary position smoothing with the interior follow-up. Updates positions,
/// normals, labels and roof_blocks of `cloud`; when `boundary_directions` is given it receives
/// the smoothed direction per point ((0, 0, 0) for interior points). Validates `params` once
/// (InvalidParameter). A cloud with spacing 0 (fewer than 2 distinct points) only gets default
/// normals (0, 0, 1), roof block 0 and boundary labels. `progress` receives each stage's name
/// with fraction 0 and 1.
SmoothingReport smooth_point_cloud(PointCloud& cloud, const RefineParams& params, Backend& backend,
                                   const ProgressSink& progress = {},
                                   std::vector<Eigen::Vector3d>* boundary_directions = nullptr);

}  // namespace lidar_refine
