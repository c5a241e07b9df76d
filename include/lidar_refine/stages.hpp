#pragma once
/// @file stages.hpp
/// One function per stage of the refinement (docs/algorithm.md sections 0-3), for callers who
/// want a single stage; refine_point_cloud (refine.hpp) runs them all in order.
///
/// Each function validates its parameters once, builds the neighbour lists it needs, owns the
/// iteration loop and double buffers, and runs every pass on `backend`. Parameters must be
/// resolved (RefineParams::resolve: every length in metres and > 0); InvalidParameter
/// otherwise. Positions are metres in the cloud's local frame.
///
/// Up-sampling (section 3) inserts points after the existing ones with a unit normal, a label
/// (kInsertedInterior, kInsertedBoundary, kInsertedFeature) and, through append_inserted_point,
/// the source record, class and roof block of the nearest original point (so LAS output copies
/// its attributes); points inserted along a boundary take the roof block of the boundary point
/// that inserted them. Both backends run the paper's serial algorithm for it today: points are
/// visited in index order and every inserted point is found by the next query at once.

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

/// Per-point result of boundary detection, with the statistics the decision thresholds so an
/// equivalence test can exclude points within epsilon of a threshold.
struct BoundaryDetection {
    /// 1 for a boundary point, else 0, per point.
    std::vector<std::uint8_t> flags;
    /// Largest angular gap between consecutive projected neighbours, radians in [0, 2 pi];
    /// 2 pi when fewer than 2 neighbours remain. Compared with theta_c.
    std::vector<double> largest_gap;
    /// Tangent-plane offset of the neighbourhood centroid from the point divided by the mean
    /// projected neighbour distance, in [0, 1]; 0 when no neighbour remains. Compared with
    /// BoundaryParams::centroid_offset.
    std::vector<double> centroid_offset;
    /// Neighbours kept after the height filter (D5 needs 3), count.
    std::vector<std::int32_t> kept_count;
};

/// Result of the spacing estimate (algorithm.md D2).
struct SpacingEstimate {
    double spacing = 0.0;        ///< s = sqrt(area / distinct_count), metres; 0 if undefined
    double area = 0.0;           ///< occupied x-y area, square metres
    std::size_t duplicates = 0;  ///< points whose position equals an earlier point's exactly
    std::size_t distinct = 0;    ///< point count minus duplicates
    /// Share of the occupied grid cells whose four neighbours are occupied too: near 1 when the
    /// points cover an area, near 0 on a wall or a line seen from above. 0 when not computed.
    double inner_fraction = 0.0;
    /// The spacing the neighbour distances show (median over a sample of distinct points of the
    /// distance to the 8th nearest, times sqrt(pi / 8)), metres; computed only when
    /// inner_fraction < 0.5 (the area estimate is then checked against it), else 0.
    double neighbour_spacing = 0.0;
    /// Whether `spacing` is neighbour_spacing because the area estimate disagreed with it by
    /// more than 3x (a wall or a line in x-y, a handful of points, far outliers); warned.
    bool from_neighbours = false;
};

/// algorithm.md D2: s = sqrt(A / N) with A the area of the occupied cells of an x-y grid of width
/// params.cell_factor * s (a fixed point found by iteration from the bounding box) and N the
/// number of distinct positions. Duplicates add no sampling, so they are counted and left out of
/// N. Clouds with fewer than 2 distinct positions give spacing 0. When params.spacing > 0 it is
/// returned as the spacing (duplicates are still counted), unless it is more than 100x away from
/// the estimate and params.force is false (InvalidParameter). Where the points cover little
/// area (inner_fraction < 0.5), the estimate is checked against the neighbour distances and
/// replaced by them, with a warning, when the two disagree by more than 3x (D2). Does not
/// depend on point order.
SpacingEstimate estimate_spacing(const PointCloud& cloud, const SpacingParams& params);

/// algorithm.md D3: fills cloud.normals by PCA over the k nearest points (N_r(p) when larger); each
/// point then takes the PCA plane of itself or a neighbour that fits it best, so ridges stay
/// sharp (differs from algorithm.md D3, docs/decisions.md). params must be resolved. Replaces
/// existing normals. Throws InvalidParameter for unresolved or out-of-range params.
void estimate_normals(PointCloud& cloud, const NormalParams& params, Backend& backend);

/// algorithm.md D4: fills cloud.roof_blocks with connected components of "q in p's boundary
/// detection neighbourhood and within h of each other in z or of each other's tangent plane". Needs
/// normals (throws InputError without them) and resolved params (InvalidParameter). Labels are
/// 0..count-1, numbered by each block's lexicographically smallest (x, y, z) position, so they do
/// not depend on point order. Returns the block count.
std::size_t compute_roof_blocks(PointCloud& cloud, const BoundaryParams& params);

/// algorithm.md section 1 + D5: fills cloud.labels with kBoundary / kInterior for every point and
/// returns the per-point statistics. Differs from the paper: the neighbourhood holds at least
/// params.min_neighbours points (within params.max_radius), docs/decisions.md. Needs normals
/// (throws InputError without them) and resolved params (InvalidParameter).
BoundaryDetection detect_boundary(PointCloud& cloud, const BoundaryParams& params,
                                  Backend& backend);

/// algorithm.md 2.1: params.iterations Jacobi passes of bilateral normal smoothing on all points.
void smooth_normals(PointCloud& cloud, const NormalSmoothingParams& params, Backend& backend);

/// algorithm.md 2.2: params.iterations passes of position smoothing along the normals. Neighbour
/// lists are built once from the positions at entry. Returns the number of points that moved.
std::size_t smooth_positions(PointCloud& cloud, const PositionSmoothingParams& params,
                             Backend& backend);

/// algorithm.md 2.3: the boundary direction of every boundary point (labels and roof_blocks
/// needed); (0, 0, 0) for interior points.
std::vector<Eigen::Vector3d> estimate_boundary_directions(const PointCloud& cloud,
                                                          const BoundaryDirectionParams& params,
                                                          Backend& backend);

/// algorithm.md 2.4: params.iterations passes of boundary direction smoothing, in place.
void smooth_boundary_directions(const PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                                const BoundaryDirectionSmoothingParams& params, Backend& backend);

/// Counts of one boundary position smoothing run.
struct BoundarySmoothingCounts {
    std::size_t boundary_moved = 0;     ///< boundary points that moved
    std::size_t interior_followed = 0;  ///< interior points moved by the follow-up (2.6)
};

/// algorithm.md 2.5 + 2.6: params.iterations passes of boundary position smoothing, each followed
/// by the interior follow-up when follow.enabled. Lists are built once at entry.
BoundarySmoothingCounts smooth_boundary_positions(PointCloud& cloud,
                                                  const std::vector<Eigen::Vector3d>& directions,
                                                  const BoundaryPositionSmoothingParams& params,
                                                  const InteriorFollowParams& follow,
                                                  Backend& backend);

/// algorithm.md 2.7 (a departure): moves every boundary point on its tangent plane, across its
/// direction, to the local envelope of the boundary plus params.fraction of the across-edge
/// sample gap the boundary does not spread over (at most params.max_share_of_window *
/// params.window either way); a point whose outward side is undecided (its same-block
/// neighbourhood's centroid lies on its line) stays. One Jacobi pass. Needs labels,
/// normals, roof blocks and one direction per point (InputError otherwise) and resolved params
/// (InvalidParameter). Returns the number of points moved.
std::size_t push_boundary_outward(PointCloud& cloud, const std::vector<Eigen::Vector3d>& directions,
                                  const BoundaryPushParams& params);

/// One sweep of the engine's colour passes (docs/decisions.md, "Engine up-sampling: colour
/// passes"): 9 launches, one per colour.
struct UpsamplingRound {
    std::size_t launches = 0;  ///< kernel launches
    std::size_t inserted = 0;  ///< points this sweep appended
    double seconds = 0.0;      ///< wall-clock time of the sweep
};

/// What one up-sampling pass did.
struct UpsamplingReport {
    std::string name;              ///< "interior_upsampling", "boundary_upsampling", ...
    std::size_t visited = 0;       ///< points whose neighbourhood was examined
    std::size_t inserted = 0;      ///< points appended
    std::size_t capped = 0;        ///< visited points that reached max_insertions_per_point
    std::size_t skipped_gaps = 0;  ///< open gaps left open: no acceptable end point
    double seconds = 0.0;          ///< wall-clock time, search structures included
    /// The engine's sweeps in order (empty where the pass ran serially); a pass that ran out
    /// of room and ran again reports the sweeps of its last run.
    std::vector<UpsamplingRound> rounds;
};

/// algorithm.md 3.1 (paper 5.1): interior gap filling. One pass over the interior points (label
/// kInterior, then inserted ones as they are appended) in index order. For each point p: project
/// N_gamma(p) (any label) on p's tangent plane; while the largest untried angular gap exceeds
/// theta_c, take the nearest point q of N_gamma_max(p) \ N_gamma(p) whose projected angle lies
/// inside the gap at least theta_min from both edges, move the base point
/// p + min(|q - p| / 2, gamma) (q - p) / |q - p| along n_p by the bilateral projector's d(n_p)
/// when |d(n_p)| <= |d(n_q)| (D9: sigma_f = gamma_max / 2), and insert it (label
/// kInsertedInterior, normal n_p); otherwise try the next q, and leave the gap when none fits.
/// Inserted points are interior points too: the pass reaches them as they are appended. At most
/// params.max_insertions_per_point insertions per visited point (D10).
///
/// Needs normals and labels (InputError without them, or when original_count is 0 for a
/// non-empty cloud); throws InvalidParameter when params are invalid or not resolved.
/// Differs from the paper: a point whose base or projected position lies nearer than
/// params.min_separation * gamma to an existing point is not inserted (docs/decisions.md,
/// "Interior gap filling"; 0 restores the paper's rule); a gap must exceed theta_c by 1e-9 rad (a
/// regular grid's exact 90-degree gaps stay closed); a gap is tried once per point, even when the
/// inserted point lands outside N_gamma(p), so the loop cannot repeat itself.
///
/// `progress`, when set, hears ("interior_upsampling", fraction) a few times a second while the
/// pass runs (fractions in (0, 1), never decreasing; the caller announces 0 and 1).
UpsamplingReport upsample_interior(PointCloud& cloud, const UpsamplingParams& params,
                                   Backend& backend, const ProgressSink& progress = {});

/// algorithm.md 3.2 (paper 5.2): boundary gap filling along the boundary lines, in 1D. One pass
/// over the boundary points (label kBoundary, then inserted ones as they are appended) in index
/// order; only boundary points of the same roof block within gamma_max (3D) take part. A side
/// (+d_b, then -d_b) is open when none of them lies on it (within theta_c / 2 of the side's
/// direction) at most gamma along d_b; the end point q is the nearest one on that side farther
/// than gamma along d_b; the base point b + min(1/2, gamma / t_q) (q - b) (t_q: q's distance
/// along d_b) moves onto the bilaterally averaged boundary line under d_b when that move is no
/// longer than under d_q, and is inserted unless a point lies within gamma / 2 (label
/// kInsertedBoundary, normal n_b, direction d_b, b's roof block). docs/decisions.md, "Boundary
/// gap filling: the 1D rule", records the rule and why.
///
/// `directions` holds the boundary direction of each point (refine_point_cloud's out-parameter:
/// unit for boundary points, (0, 0, 0) otherwise); it may be shorter than the cloud (points
/// inserted since have none) and on return has one entry per point. Needs normals, labels and
/// roof blocks (InputError), and throws InputError when `directions` is longer than the cloud
/// or holds a non-finite entry; InvalidParameter as upsample_interior.
/// Differs from the paper: the paper reuses the 2D angular detector on boundary neighbours,
/// which on a line always sees a gap of pi; the 1D side rule is algorithm.md 3.2.
/// `progress` as in upsample_interior, stage "boundary_upsampling".
UpsamplingReport upsample_boundary(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                                   const UpsamplingParams& params, Backend& backend,
                                   const ProgressSink& progress = {});

/// What feature enhancing did.
struct EnhanceReport {
    std::size_t interior_features = 0;  ///< points found next to a normal discontinuity
    std::size_t boundary_features = 0;  ///< boundary points found next to a boundary feature
    UpsamplingReport interior;          ///< filling around the interior feature points
    UpsamplingReport boundary;          ///< filling along the boundary feature points
    double seconds = 0.0;               ///< detection and both fillings
    double detection_seconds = 0.0;     ///< detection alone (part of interior.seconds)
};

/// algorithm.md 3.3 (paper 5.3): feature enhancing, after gap filling. Interior (non-boundary)
/// point p is next to a feature when its same-normal interior neighbourhood within gamma (interior
/// points with 1 - <n_p, n_i> < 1 - cos sigma_g) shows an angular gap > theta_c that its whole
/// N_gamma(p) does not: a ridge or ravine (normals differ) or a rim (boundary points beyond).
/// Around those points gaps are filled as in upsample_interior with radius gamma_e, end points
/// in (gamma_e, gamma_max] and enhance.min_separation * gamma_e, neighbourhoods drawn from the
/// whole cloud. Boundary points pass the same test with directions instead of normals (a line
/// always leaves a gap of about pi), so every boundary line is then refined as in
/// upsample_boundary at gamma_e. Both sets are found before anything is inserted; an inserted
/// point (label kInsertedFeature; along a boundary it keeps n_b, d_b and b's block) joins its
/// set, and is filled in turn, when it passes the same test within gamma of the feature point
/// its chain started from.
///
/// `directions` as in upsample_boundary. Needs normals, labels and roof blocks (InputError);
/// InvalidParameter when a parameter is invalid or unresolved, or gamma_e >= gamma. Does
/// nothing when enhance.enabled is false.
/// Differs from the paper (docs/decisions.md, "Feature enhancing", has the measurements): the
/// filtered gap must also exceed the unfiltered one (gaps sampling left open are not
/// features), the same-normal neighbourhood leaves boundary points out (so rims are features
/// of the interior too), inserted points join only as said above (joining unconditionally
/// spreads the fine sampling over whole roofs), and new points keep min_separation.
/// `progress` as in upsample_interior, stage "feature_enhancing".
EnhanceReport enhance_features(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                               const UpsamplingParams& params, const FeatureEnhanceParams& enhance,
                               Backend& backend, const ProgressSink& progress = {});

}  // namespace lidar_refine
