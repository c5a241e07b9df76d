// smooth_point_cloud: the whole smoothing step (SPEC sections 0-2) as one call with a report.

#include <chrono>
#include <functional>

#include "lidar_refine/refine.hpp"

namespace lidar_refine {
namespace {

// Runs one stage, timing it, announcing it to the progress sink and appending its report.
class StageRunner {
  public:
    StageRunner(SmoothingReport& report, const ProgressSink& progress)
        : report_(report), progress_(progress) {}

    // `body` returns the stage's changed-point count.
    void run(const std::string& name, int iterations, const std::function<std::size_t()>& body) {
        if (progress_) progress_(name, 0.0);
        const auto start = std::chrono::steady_clock::now();
        StageReport stage;
        stage.name = name;
        stage.iterations = iterations;
        stage.points = report_.point_count;
        stage.changed = body();
        stage.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        report_.total_seconds += stage.seconds;
        report_.stages.push_back(stage);
        if (progress_) progress_(name, 1.0);
    }

  private:
    SmoothingReport& report_;
    const ProgressSink& progress_;
};

// Fewer than 2 distinct points: no spacing, no neighbourhoods; every point is a boundary
// point (D5: fewer than 3 neighbours) of block 0 with an upward normal unless it has one.
void label_degenerate(PointCloud& cloud) {
    if (!cloud.has_normals()) cloud.normals.assign(cloud.size(), Eigen::Vector3d::UnitZ());
    cloud.roof_blocks.assign(cloud.size(), 0);
    cloud.labels.assign(cloud.size(), PointLabel::kBoundary);
}

}  // namespace

SmoothingReport smooth_point_cloud(PointCloud& cloud, const RefineParams& params, Backend& backend,
                                   const ProgressSink& progress,
                                   std::vector<Eigen::Vector3d>* boundary_directions) {
    params.validate();
    validate_point_cloud(cloud, "refine");
    SmoothingReport report;
    report.backend = backend.name();
    report.point_count = cloud.size();
    StageRunner stages(report, progress);

    SpacingEstimate spacing;
    stages.run("spacing", 1, [&] {
        spacing = estimate_spacing(cloud, params.spacing);
        return std::size_t{0};
    });
    report.spacing = spacing.spacing;
    report.spacing_estimated = !(params.spacing.spacing > 0.0);
    report.duplicates = spacing.duplicates;
    std::vector<Eigen::Vector3d> directions(cloud.size(), Eigen::Vector3d::Zero());
    if (!(spacing.spacing > 0.0)) {
        report.normals_estimated = !cloud.has_normals();
        label_degenerate(cloud);
        report.roof_blocks = cloud.empty() ? 0 : 1;
        report.boundary_points = cloud.size();
        if (boundary_directions) *boundary_directions = directions;
        return report;
    }
    const RefineParams p = params.resolve(spacing.spacing);

    if (!cloud.has_normals()) {
        report.normals_estimated = true;
        stages.run("normal_estimation", 1, [&] {
            estimate_normals(cloud, p.normals, backend);
            return cloud.size();
        });
    }
    stages.run("roof_blocks", 1, [&] {
        report.roof_blocks = compute_roof_blocks(cloud, p.boundary);
        return report.roof_blocks;
    });
    stages.run("boundary_detection", 1, [&] {
        const BoundaryDetection detection = detect_boundary(cloud, p.boundary, backend);
        report.boundary_points = 0;
        for (const std::uint8_t flag : detection.flags) report.boundary_points += flag != 0;
        return report.boundary_points;
    });
    stages.run("normal_smoothing", p.normal_smoothing.iterations, [&] {
        smooth_normals(cloud, p.normal_smoothing, backend);
        return cloud.size();
    });
    stages.run("position_smoothing", p.position_smoothing.iterations,
               [&] { return smooth_positions(cloud, p.position_smoothing, backend); });
    stages.run("boundary_direction_estimation", 1, [&] {
        directions = estimate_boundary_directions(cloud, p.boundary_direction, backend);
        return report.boundary_points;
    });
    stages.run("boundary_direction_smoothing", p.boundary_direction_smoothing.iterations, [&] {
        smooth_boundary_directions(cloud, directions, p.boundary_direction_smoothing, backend);
        return report.boundary_points;
    });
    stages.run("boundary_position_smoothing", p.boundary_position_smoothing.iterations, [&] {
        const BoundarySmoothingCounts counts = smooth_boundary_positions(
            cloud, directions, p.boundary_position_smoothing, p.interior_follow, backend);
        report.boundary_moved = counts.boundary_moved;
        report.interior_followed = counts.interior_followed;
        return counts.boundary_moved + counts.interior_followed;
    });
    if (boundary_directions) *boundary_directions = std::move(directions);
    return report;
}

}  // namespace lidar_refine
