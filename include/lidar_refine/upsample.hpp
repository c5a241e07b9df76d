#pragma once
/// @file upsample.hpp
/// The up-sampling step (SPEC section 3, paper section 5) and the whole refinement
/// (smoothing, up-sampling, feature enhancing) as one call.
///
/// The up-sampling functions run the serial reference algorithm of the paper on the host, in
/// double precision: points are visited in index order and every inserted point enters the
/// search structure at once, so the result is deterministic and serves as the yardstick of a
/// parallel batched version. Inserted points are appended after the existing ones with a unit
/// normal, a label (kInsertedInterior, kInsertedBoundary, kInsertedFeature) and, through
/// append_inserted_point, the source record, class and roof block of the nearest original point
/// (so LAS output copies its attributes); points inserted along a boundary take the roof block
/// of the boundary point that inserted them. Positions are metres in the cloud's local frame.
///
/// Stage functions take resolved parameters (RefineParams::resolve: lengths in metres, > 0)
/// and throw InvalidParameter otherwise; refine_point_cloud resolves them itself.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "lidar_refine/backend.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/params.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "lidar_refine/refine.hpp"

namespace lidar_refine {

/// What one up-sampling pass did.
struct UpsamplingReport {
    std::string name;              ///< "interior_upsampling", "boundary_upsampling", ...
    std::size_t visited = 0;       ///< points whose neighbourhood was examined
    std::size_t inserted = 0;      ///< points appended
    std::size_t capped = 0;        ///< visited points that reached max_insertions_per_point
    std::size_t skipped_gaps = 0;  ///< open gaps left open: no acceptable end point
    double seconds = 0.0;          ///< wall-clock time, search structures included
};

/// SPEC 3.1 (paper 5.1): interior gap filling. One pass over the interior points (label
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
UpsamplingReport upsample_interior(PointCloud& cloud, const UpsamplingParams& params);

/// SPEC 3.2 (paper 5.2): boundary gap filling along the boundary lines, in 1D. One pass over
/// the boundary points (label kBoundary, then inserted ones as they are appended) in index
/// order; only boundary points of the same roof block within gamma_max (3D) take part. A side
/// (+d_b, then -d_b) is open when none of them lies on it (within theta_c / 2 of the side's
/// direction) at most gamma along d_b; the end point q is the nearest one on that side farther
/// than gamma along d_b; the base point b + min(1/2, gamma / t_q) (q - b) (t_q: q's distance
/// along d_b) moves onto the bilaterally averaged boundary line under d_b when that move is no
/// longer than under d_q, and is inserted unless a point lies within gamma / 2 (label
/// kInsertedBoundary, normal n_b, direction d_b, b's roof block). docs/decisions.md, "Boundary
/// gap filling: the 1D rule", records the rule and why.
///
/// `directions` holds the boundary direction of each point (smooth_point_cloud's out-parameter:
/// unit for boundary points, (0, 0, 0) otherwise); it may be shorter than the cloud (points
/// inserted since have none) and on return has one entry per point. Needs normals, labels and
/// roof blocks (InputError), and throws InputError when `directions` is longer than the cloud
/// or holds a non-finite entry; InvalidParameter as upsample_interior.
/// Differs from the paper: the paper reuses the 2D angular detector on boundary neighbours,
/// which on a line always sees a gap of pi; the 1D side rule is SPEC's restatement.
UpsamplingReport upsample_boundary(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                                   const UpsamplingParams& params);

/// What feature enhancing did.
struct EnhanceReport {
    std::size_t interior_features = 0;  ///< points found next to a normal discontinuity
    std::size_t boundary_features = 0;  ///< boundary points found next to a boundary feature
    UpsamplingReport interior;          ///< filling around the interior feature points
    UpsamplingReport boundary;          ///< filling along the boundary feature points
    double seconds = 0.0;               ///< detection and both fillings
};

/// SPEC 3.3 (paper 5.3): feature enhancing, after gap filling. Interior (non-boundary) point p
/// is next to a feature when its same-normal interior neighbourhood within gamma (interior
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
EnhanceReport enhance_features(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                               const UpsamplingParams& params, const FeatureEnhanceParams& enhance);

/// Which steps refine_point_cloud runs (SPEC sections 2, 3.1-3.2, 3.3).
struct RefineSteps {
    bool smooth = true;    ///< smooth_point_cloud
    bool upsample = true;  ///< upsample_interior then upsample_boundary
    bool enhance = true;   ///< enhance_features (when params.enhance.enabled)
};

/// What refine_point_cloud did: the paper's Table 3 columns and each step's details.
struct RefineReport {
    std::size_t input_points = 0;      ///< IP-N
    std::size_t upsampled_points = 0;  ///< US-N: points after up-sampling
    std::size_t output_points = 0;     ///< OP-N: points after enhancing
    double smoothing_seconds = 0.0;    ///< SM-T (preparation stages when smooth is off)
    double upsampling_seconds = 0.0;   ///< US-T: interior + boundary up-sampling
    double enhancing_seconds = 0.0;    ///< EU-T
    double total_seconds = 0.0;
    bool smoothed = false;   ///< the smooth step ran
    bool upsampled = false;  ///< the upsample step ran
    bool enhanced = false;   ///< the enhance step ran
    /// smooth_point_cloud's report; when the smooth step is off and a later step runs, the
    /// preparation it needs (spacing, normals if missing, roof blocks, boundary detection,
    /// boundary directions) with the same stage names.
    SmoothingReport smoothing;
    RefineParams params;  ///< resolved parameters (unresolved if spacing is 0)
    UpsamplingReport interior_upsampling;
    UpsamplingReport boundary_upsampling;
    EnhanceReport enhancing;
};

/// Smoothing, then up-sampling, then feature enhancing, as `steps` selects, on `cloud`
/// (positions, normals, labels and roof blocks are updated; inserted points appended).
/// Validates `params` once and resolves them from the spacing (estimated unless given).
/// Smoothing runs on `backend`; up-sampling and enhancing always run on the serial host
/// reference. A cloud with fewer than 2 distinct points gets only the smoothing step's labels.
/// `progress` receives each step's stage names with fractions 0 and 1. Throws InvalidParameter
/// (bad parameters, no step selected) and InputError (malformed cloud).
RefineReport refine_point_cloud(PointCloud& cloud, const RefineParams& params, Backend& backend,
                                const RefineSteps& steps = {}, const ProgressSink& progress = {});

}  // namespace lidar_refine
