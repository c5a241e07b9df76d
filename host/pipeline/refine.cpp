// refine_point_cloud: smoothing, up-sampling and feature enhancing as one call, with the
// paper's Table 3 columns (points after each step, seconds per step).

#include "lidar_refine/refine.hpp"

#include "core/timing.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"
#include "pipeline/duplicate_collapse.hpp"
#include "pipeline/smoothing_step.hpp"
#include "pipeline/stage_timer.hpp"

namespace lidar_refine {

RefineReport refine_point_cloud(PointCloud& cloud, const RefineParams& params, Backend& backend,
                                const RefineSteps& steps, const ProgressSink& progress,
                                std::vector<Eigen::Vector3d>* boundary_directions) {
    params.validate();
    if (!steps.smooth && !steps.upsample && !steps.enhance) {
        throw InvalidParameter("refine: no step selected (smooth, upsample, enhance)");
    }
    validate_point_cloud(cloud, "refine");
    require_plausible_extent(cloud, "refine");
    const auto start = Clock::now();
    RefineReport report;
    report.input_points = cloud.size();
    report.params = params;
    const DuplicateCollapse collapse(cloud);
    if (collapse.duplicates() > 0) {
        log_warning("refine: " + std::to_string(collapse.duplicates()) +
                    " points repeat the exact position of an earlier point; each position is "
                    "refined once and its copies follow it");
    }
    std::vector<Eigen::Vector3d> directions;
    report.smoothing =
        run_smoothing_step(cloud, params, backend, steps.smooth, progress, directions);
    report.smoothing.duplicates += collapse.duplicates();
    report.smoothed = steps.smooth;
    report.smoothing_seconds = seconds_since(start);
    report.upsampled_points = cloud.size();
    if (report.smoothing.spacing > 0.0) {
        const RefineParams p = params.resolve(report.smoothing.spacing);
        report.params = p;
        if (steps.upsample) {
            report.interior_upsampling = announced(progress, "interior_upsampling", [&] {
                return upsample_interior(cloud, p.upsampling, backend, progress);
            });
            report.boundary_upsampling = announced(progress, "boundary_upsampling", [&] {
                return upsample_boundary(cloud, directions, p.upsampling, backend, progress);
            });
            report.upsampling_seconds =
                report.interior_upsampling.seconds + report.boundary_upsampling.seconds;
            report.upsampled = true;
        }
        report.upsampled_points = cloud.size();
        if (steps.enhance && p.enhance.enabled) {
            report.enhancing = announced(progress, "feature_enhancing", [&] {
                return enhance_features(cloud, directions, p.upsampling, p.enhance, backend,
                                        progress);
            });
            report.enhancing_seconds = report.enhancing.seconds;
            report.enhanced = true;
        }
    }
    // The copies of duplicates come back: the counts cover every point of the input.
    collapse.expand(cloud, directions);
    report.upsampled_points += collapse.duplicates();
    report.output_points = cloud.size();
    report.total_seconds = seconds_since(start);
    if (boundary_directions) *boundary_directions = std::move(directions);
    return report;
}

}  // namespace lidar_refine
