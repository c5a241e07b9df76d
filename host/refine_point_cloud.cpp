// refine_point_cloud: smoothing, up-sampling and feature enhancing as one call, with the
// paper's Table 3 columns (points after each step, seconds per step).

#include <chrono>
#include <functional>

#include "lidar_refine/error.hpp"
#include "lidar_refine/upsample.hpp"

namespace lidar_refine {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// Runs `body` as a stage of `report`, timed and announced to the progress sink.
void run_stage(SmoothingReport& report, const ProgressSink& progress, const std::string& name,
               const std::function<std::size_t()>& body) {
    if (progress) progress(name, 0.0);
    const auto start = Clock::now();
    StageReport stage;
    stage.name = name;
    stage.iterations = 1;
    stage.points = report.point_count;
    stage.changed = body();
    stage.seconds = seconds_since(start);
    report.total_seconds += stage.seconds;
    report.stages.push_back(stage);
    if (progress) progress(name, 1.0);
}

// What up-sampling needs when the smooth step is off: the smoothing step's preparation
// (SPEC sections 0-1) and unsmoothed boundary directions (2.3).
SmoothingReport prepare(PointCloud& cloud, const RefineParams& params, Backend& backend,
                        const ProgressSink& progress, std::vector<Eigen::Vector3d>& directions) {
    validate_point_cloud(cloud, "refine");
    SmoothingReport report;
    report.backend = backend.name();
    report.point_count = cloud.size();
    SpacingEstimate spacing;
    run_stage(report, progress, "spacing", [&] {
        spacing = estimate_spacing(cloud, params.spacing);
        return std::size_t{0};
    });
    report.spacing = spacing.spacing;
    report.spacing_estimated = !(params.spacing.spacing > 0.0);
    report.duplicates = spacing.duplicates;
    report.normals_estimated = !cloud.has_normals();
    directions.assign(cloud.size(), Eigen::Vector3d::Zero());
    if (!(spacing.spacing > 0.0)) {
        // As smooth_point_cloud: no neighbourhoods, every point a boundary point of block 0.
        if (!cloud.has_normals()) cloud.normals.assign(cloud.size(), Eigen::Vector3d::UnitZ());
        cloud.roof_blocks.assign(cloud.size(), 0);
        cloud.labels.assign(cloud.size(), PointLabel::kBoundary);
        report.roof_blocks = cloud.empty() ? 0 : 1;
        report.boundary_points = cloud.size();
        return report;
    }
    const RefineParams p = params.resolve(spacing.spacing);
    if (report.normals_estimated) {
        run_stage(report, progress, "normal_estimation", [&] {
            estimate_normals(cloud, p.normals, backend);
            return cloud.size();
        });
    }
    run_stage(report, progress, "roof_blocks", [&] {
        report.roof_blocks = compute_roof_blocks(cloud, p.boundary);
        return report.roof_blocks;
    });
    run_stage(report, progress, "boundary_detection", [&] {
        const BoundaryDetection detection = detect_boundary(cloud, p.boundary, backend);
        for (const std::uint8_t flag : detection.flags) report.boundary_points += flag != 0;
        return report.boundary_points;
    });
    run_stage(report, progress, "boundary_direction_estimation", [&] {
        directions = estimate_boundary_directions(cloud, p.boundary_direction, backend);
        return report.boundary_points;
    });
    return report;
}

// Runs `body`, announcing `name` to the progress sink.
template <class Body>
auto announced(const ProgressSink& progress, const std::string& name, Body&& body) {
    if (progress) progress(name, 0.0);
    auto result = body();
    if (progress) progress(name, 1.0);
    return result;
}

}  // namespace

RefineReport refine_point_cloud(PointCloud& cloud, const RefineParams& params, Backend& backend,
                                const RefineSteps& steps, const ProgressSink& progress) {
    params.validate();
    if (!steps.smooth && !steps.upsample && !steps.enhance) {
        throw InvalidParameter("refine: no step selected (smooth, upsample, enhance)");
    }
    const auto start = Clock::now();
    RefineReport report;
    report.input_points = cloud.size();
    report.params = params;
    std::vector<Eigen::Vector3d> directions;
    if (steps.smooth) {
        report.smoothing = smooth_point_cloud(cloud, params, backend, progress, &directions);
        report.smoothed = true;
    } else {
        report.smoothing = prepare(cloud, params, backend, progress, directions);
    }
    report.smoothing_seconds = seconds_since(start);
    report.upsampled_points = cloud.size();
    report.output_points = cloud.size();
    if (!(report.smoothing.spacing > 0.0)) {
        report.total_seconds = seconds_since(start);
        return report;
    }
    const RefineParams p = params.resolve(report.smoothing.spacing);
    report.params = p;
    if (steps.upsample) {
        report.interior_upsampling = announced(progress, "interior_upsampling", [&] {
            return upsample_interior(cloud, p.upsampling);
        });
        report.boundary_upsampling = announced(progress, "boundary_upsampling", [&] {
            return upsample_boundary(cloud, directions, p.upsampling);
        });
        report.upsampling_seconds =
            report.interior_upsampling.seconds + report.boundary_upsampling.seconds;
        report.upsampled = true;
    }
    report.upsampled_points = cloud.size();
    if (steps.enhance && p.enhance.enabled) {
        report.enhancing = announced(progress, "feature_enhancing", [&] {
            return enhance_features(cloud, directions, p.upsampling, p.enhance);
        });
        report.enhancing_seconds = report.enhancing.seconds;
        report.enhanced = true;
    }
    report.output_points = cloud.size();
    report.total_seconds = seconds_since(start);
    return report;
}

}  // namespace lidar_refine
