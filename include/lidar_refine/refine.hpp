#pragma once
/// @file refine.hpp
/// The whole refinement as one call: the entry the command line, the tiles and the Python
/// package share. Smoothing (docs/algorithm.md sections 0-2), then up-sampling (3.1, 3.2),
/// then feature enhancing (3.3), each as RefineSteps selects, with a report of every stage.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "lidar_refine/backend.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/params.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "lidar_refine/stages.hpp"

namespace lidar_refine {

/// One stage of a report.
struct StageReport {
    std::string name;         ///< e.g. "normal_smoothing"
    double seconds = 0.0;     ///< wall-clock time of the stage, lists included
    int iterations = 0;       ///< passes run (1 for single-pass stages, 0 when skipped)
    std::size_t points = 0;   ///< points the stage works on
    std::size_t changed = 0;  ///< points labelled boundary, moved or followed, per stage
};

/// What the smoothing step did (or, when it is off, the preparation the later steps need);
/// the CLI's JSON report is filled from it.
struct SmoothingReport {
    std::string backend;  ///< Backend::name()
    std::size_t point_count = 0;
    double spacing = 0.0;                 ///< s used, metres
    bool spacing_estimated = false;       ///< true when s came from estimate_spacing
    std::size_t duplicates = 0;           ///< exact duplicate positions
    bool normals_estimated = false;       ///< true when the input had no normals
    std::size_t normals_normalised = 0;   ///< input normals not of unit length, normalised
    std::size_t normals_reestimated = 0;  ///< input normals of length 0, estimated instead
    std::size_t roof_blocks = 0;
    std::size_t boundary_points = 0;
    std::size_t boundary_moved = 0;
    std::size_t interior_followed = 0;
    std::size_t boundary_pushed = 0;  ///< boundary points moved out by the outline push (2.7)
    std::vector<StageReport> stages;  ///< in execution order
    double total_seconds = 0.0;
};

/// Which steps refine_point_cloud runs (algorithm.md sections 2, 3.1-3.2, 3.3).
struct RefineSteps {
    bool smooth = true;    ///< the smoothing stages of sections 2.1-2.6
    bool upsample = true;  ///< upsample_interior then upsample_boundary
    bool enhance = true;   ///< enhance_features (when params.enhance.enabled)

    /// The smoothing step alone.
    static RefineSteps smoothing_only() { return {true, false, false}; }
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
    /// The smoothing step's stages; when the smooth step is off, the preparation the later
    /// steps need (spacing, Morton order, lists, normals if missing, roof blocks, boundary
    /// detection, boundary directions) with the same stage names.
    SmoothingReport smoothing;
    RefineParams params;  ///< resolved parameters (unresolved if spacing is 0)
    UpsamplingReport interior_upsampling;
    UpsamplingReport boundary_upsampling;
    EnhanceReport enhancing;
};

/// Smoothing, then up-sampling, then feature enhancing, as `steps` selects, on `cloud`
/// (positions, normals, labels and roof blocks are updated; inserted points appended).
/// Validates `params` once and resolves them from the spacing (estimated unless given). Every
/// stage runs on `backend` (the OpenCL engine runs up-sampling and enhancing with the serial
/// algorithm on the host for now). A cloud with fewer than 2 distinct points gets default
/// normals (0, 0, 1), roof block 0 and boundary labels, and nothing else. `progress` receives
/// each stage's name with fractions 0 and 1. When `boundary_directions` is given it receives
/// the boundary direction of every output point ((0, 0, 0) off the boundary). Throws
/// InvalidParameter (bad parameters, no step selected) and InputError (malformed cloud).
RefineReport refine_point_cloud(PointCloud& cloud, const RefineParams& params, Backend& backend,
                                const RefineSteps& steps = {}, const ProgressSink& progress = {},
                                std::vector<Eigen::Vector3d>* boundary_directions = nullptr);

}  // namespace lidar_refine
