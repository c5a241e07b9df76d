// smooth_point_cloud: the whole smoothing step (SPEC sections 0-2) as one call with a report.

#include <chrono>
#include <functional>
#include <optional>

#include "lidar_refine/refine.hpp"
#include "morton_order.hpp"
#include "shared_lists.hpp"
#include "stage_functions.hpp"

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

// Sorts the cloud along the Morton curve for the stages (neighbour reads of consecutive points
// then share cache lines: 1.5 - 2x faster lists and passes, docs/performance.md) and puts every
// point back in input order when the step ends, also when a stage throws.
class MortonScope {
  public:
    explicit MortonScope(PointCloud& cloud) : cloud_(cloud) {
        // Up-sampled clouds (inserted points after the originals) are smoothed as they are.
        if (cloud.original_count == cloud.size()) order_ = sort_along_morton_curve(cloud);
    }
    MortonScope(const MortonScope&) = delete;
    MortonScope& operator=(const MortonScope&) = delete;
    ~MortonScope() {
        if (!order_.empty()) restore_input_order(cloud_, order_);
    }
    // Per-point values computed on the sorted cloud, back in input order.
    void restore(std::vector<Eigen::Vector3d>& values) const {
        if (!order_.empty()) restore_input_order(values, order_);
    }

  private:
    PointCloud& cloud_;
    std::vector<std::uint32_t> order_;
};

// The lists of the stages that read the input positions, from one shared search.
struct InputPositionLists {
    NeighbourLists normals;    // empty unless normals are estimated
    NeighbourLists smoothing;  // N_r with the point, normal smoothing radius
    NeighbourLists positions;  // position smoothing, when its radius differs
    NeighbourLists roof;       // roof blocks, when boundary.radius differs from both
    NeighbourLists boundary;   // boundary detection's candidates
};

InputPositionLists build_input_position_lists(const PointCloud& cloud, const RefineParams& p,
                                              bool estimate_normals) {
    SharedListRadii radii;
    radii.radii = {p.boundary.radius, p.normal_smoothing.radius, p.position_smoothing.radius};
    if (estimate_normals) radii.radii.push_back(p.normals.radius);
    radii.boundary_radius = p.boundary.radius;
    radii.boundary_max_radius = p.boundary.max_radius;
    radii.boundary_minimum = boundary_candidate_minimum(p.boundary);
    SharedNeighbourLists shared(cloud.positions, radii);
    InputPositionLists lists;
    if (estimate_normals) {
        lists.normals =
            shared.radius_or_knn_lists(p.normals.radius, static_cast<std::size_t>(p.normals.k));
    }
    lists.smoothing = shared.radius_lists_with_self(p.normal_smoothing.radius);
    if (p.position_smoothing.radius != p.normal_smoothing.radius) {
        lists.positions = shared.radius_lists_with_self(p.position_smoothing.radius);
    }
    if (p.boundary.radius != p.normal_smoothing.radius &&
        p.boundary.radius != p.position_smoothing.radius) {
        lists.roof = shared.radius_lists_with_self(p.boundary.radius);
    }
    lists.boundary = shared.release_boundary_candidates();
    return lists;
}

const NeighbourLists& position_lists(const InputPositionLists& lists, const RefineParams& p) {
    return p.position_smoothing.radius == p.normal_smoothing.radius ? lists.smoothing
                                                                    : lists.positions;
}

const NeighbourLists& roof_lists(const InputPositionLists& lists, const RefineParams& p) {
    if (p.boundary.radius == p.normal_smoothing.radius) return lists.smoothing;
    if (p.boundary.radius == p.position_smoothing.radius) return position_lists(lists, p);
    return lists.roof;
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

    std::optional<MortonScope> morton;
    stages.run("morton_sort", 1, [&] {
        morton.emplace(cloud);
        return std::size_t{0};
    });
    // Normal estimation, roof blocks, boundary detection and normal smoothing move no point, so
    // they and position smoothing read the same positions: one search serves all of them.
    const bool estimate = !cloud.has_normals();
    InputPositionLists lists;
    stages.run("neighbour_lists", 1, [&] {
        lists = build_input_position_lists(cloud, p, estimate);
        return std::size_t{0};
    });
    if (estimate) {
        report.normals_estimated = true;
        stages.run("normal_estimation", 1, [&] {
            estimate_normals_with_lists(cloud, p.normals, backend, lists.normals);
            lists.normals = NeighbourLists{};
            return cloud.size();
        });
    }
    stages.run("roof_blocks", 1, [&] {
        report.roof_blocks =
            compute_roof_blocks_with_lists(cloud, p.boundary, roof_lists(lists, p));
        lists.roof = NeighbourLists{};
        return report.roof_blocks;
    });
    stages.run("boundary_detection", 1, [&] {
        const BoundaryDetection detection =
            detect_boundary_with_lists(cloud, p.boundary, backend, lists.boundary);
        lists.boundary = NeighbourLists{};
        report.boundary_points = 0;
        for (const std::uint8_t flag : detection.flags) report.boundary_points += flag != 0;
        return report.boundary_points;
    });
    stages.run("normal_smoothing", p.normal_smoothing.iterations, [&] {
        smooth_normals_with_lists(cloud, p.normal_smoothing, backend, lists.smoothing);
        return cloud.size();
    });
    stages.run("position_smoothing", p.position_smoothing.iterations, [&] {
        return smooth_positions_with_lists(cloud, p.position_smoothing, backend,
                                           position_lists(lists, p));
    });
    lists = InputPositionLists{};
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
    stages.run("morton_restore", 1, [&] {
        morton->restore(directions);
        morton.reset();
        return std::size_t{0};
    });
    if (boundary_directions) *boundary_directions = std::move(directions);
    return report;
}

}  // namespace lidar_refine
