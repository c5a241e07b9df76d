// The smoothing step (algorithm.md sections 0-2), or only the preparation the up-sampling
// needs, as stages with a report: the first half of refine_point_cloud.

#include "pipeline/smoothing_step.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "core/morton_order.hpp"
#include "lidar_refine/log.hpp"
#include "neighbours/shared_lists.hpp"
#include "pipeline/compute_backend.hpp"
#include "pipeline/memory_estimate.hpp"
#include "pipeline/stage_functions.hpp"
#include "pipeline/stage_timer.hpp"

namespace lidar_refine {
namespace {

// The input's normals made usable before any stage reads them, so both backends see the same
// data: non-unit normals are normalised (a normal of length 1e30 overflowed the float kernels),
// zero ones are marked for estimation. Non-finite ones were refused by validate_point_cloud.
struct NormalRepair {
    std::size_t normalised = 0;
    std::size_t zero_count = 0;
};

// Whether an input normal of this length must be estimated instead.
bool is_zero_length(double length) { return !(length > 1e-12); }

// stableNorm: no overflow for components near 1e300.
bool is_zero_normal(const Eigen::Vector3d& n) { return is_zero_length(n.stableNorm()); }

NormalRepair repair_input_normals(PointCloud& cloud) {
    NormalRepair repair;
    if (!cloud.has_normals()) return repair;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        Eigen::Vector3d& n = cloud.normals[i];
        const double length = n.stableNorm();
        if (is_zero_length(length)) {
            ++repair.zero_count;
        } else if (std::abs(length - 1.0) > 1e-5) {  // float32 files are unit to ~1e-7
            n /= length;
            ++repair.normalised;
        }
    }
    if (repair.normalised > 0) {
        log_warning("refine: " + std::to_string(repair.normalised) +
                    " input normals were not of unit length; they were normalised");
    }
    if (repair.zero_count > 0) {
        log_warning("refine: " + std::to_string(repair.zero_count) +
                    " input normals were zero; they are estimated from the points");
    }
    return repair;
}

// Fewer than 2 distinct points: no spacing, no neighbourhoods; every point is a boundary
// point (D5: fewer than 3 neighbours) of block 0 with an upward normal unless it has one.
void label_degenerate(PointCloud& cloud) {
    if (!cloud.has_normals()) cloud.normals.assign(cloud.size(), Eigen::Vector3d::UnitZ());
    for (Eigen::Vector3d& n : cloud.normals) {
        if (is_zero_normal(n)) n = Eigen::Vector3d::UnitZ();
    }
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
    NeighbourLists boundary;   // boundary detection's and the roof blocks' candidates
};

InputPositionLists build_input_position_lists(const PointCloud& cloud, const RefineParams& p,
                                              bool estimate_normals, bool smooth,
                                              RowSearch search) {
    SharedListRadii radii;
    if (smooth) {
        radii.radii.push_back(p.normal_smoothing.radius);
        radii.radii.push_back(p.position_smoothing.radius);
    }
    if (estimate_normals) radii.radii.push_back(p.normals.radius);
    radii.boundary_radius = p.boundary.radius;
    radii.boundary_max_radius = p.boundary.max_radius;
    radii.boundary_minimum = boundary_candidate_minimum(p.boundary);
    SharedNeighbourLists shared(cloud.positions, radii, search);
    InputPositionLists lists;
    if (estimate_normals) {
        lists.normals =
            shared.radius_or_knn_lists(p.normals.radius, static_cast<std::size_t>(p.normals.k));
    }
    if (smooth) {
        lists.smoothing = shared.radius_lists_with_self(p.normal_smoothing.radius);
        if (p.position_smoothing.radius != p.normal_smoothing.radius) {
            lists.positions = shared.radius_lists_with_self(p.position_smoothing.radius);
        }
    }
    lists.boundary = shared.release_boundary_candidates();
    return lists;
}

const NeighbourLists& position_lists(const InputPositionLists& lists, const RefineParams& p) {
    return p.position_smoothing.radius == p.normal_smoothing.radius ? lists.smoothing
                                                                    : lists.positions;
}

}  // namespace

SmoothingReport run_smoothing_step(PointCloud& cloud, const RefineParams& params, Backend& backend,
                                   bool smooth, const ProgressSink& progress,
                                   std::vector<Eigen::Vector3d>& directions) {
    SmoothingReport report;
    report.backend = backend.name();
    report.point_count = cloud.size();
    StageTimer stages(report, progress);
    const NormalRepair repair = repair_input_normals(cloud);
    report.normals_normalised = repair.normalised;
    report.normals_reestimated = repair.zero_count;

    SpacingEstimate spacing;
    stages.run("spacing", 1, [&] {
        spacing = estimate_spacing(cloud, params.spacing);
        return std::size_t{0};
    });
    report.spacing = spacing.spacing;
    report.spacing_estimated = !(params.spacing.spacing > 0.0);
    report.duplicates = spacing.duplicates;
    directions.assign(cloud.size(), Eigen::Vector3d::Zero());
    if (!(spacing.spacing > 0.0)) {
        report.normals_estimated = !cloud.has_normals();
        label_degenerate(cloud);
        report.roof_blocks = cloud.empty() ? 0 : 1;
        report.boundary_points = cloud.size();
        return report;
    }
    const RefineParams p = params.resolve(spacing.spacing);
    require_memory_within_limit(cloud.size(), p);

    std::optional<MortonScope> morton;
    stages.run("morton_sort", 1, [&] {
        morton.emplace(cloud);
        return std::size_t{0};
    });
    // Normal estimation, roof blocks, boundary detection and normal smoothing move no point, so
    // they and position smoothing read the same positions: one search serves all of them.
    const bool estimate = !cloud.has_normals() || repair.zero_count > 0;
    InputPositionLists lists;
    stages.run("neighbour_lists", 1, [&] {
        lists =
            build_input_position_lists(cloud, p, estimate, smooth, passes_of(backend).row_search());
        return std::size_t{0};
    });
    if (estimate) {
        report.normals_estimated = !cloud.has_normals();
        stages.run("normal_estimation", 1, [&] {
            // Estimated for every point; the input's usable normals are put back (in the
            // Morton order the cloud is in now).
            const std::vector<Eigen::Vector3d> input = std::move(cloud.normals);
            estimate_normals_with_lists(cloud, backend, std::move(lists.normals));
            for (std::size_t i = 0; i < input.size(); ++i) {
                if (!is_zero_normal(input[i])) cloud.normals[i] = input[i];
            }
            return report.normals_estimated ? cloud.size() : repair.zero_count;
        });
    }
    stages.run("roof_blocks", 1, [&] {
        report.roof_blocks = compute_roof_blocks_with_lists(cloud, p.boundary, lists.boundary);
        return report.roof_blocks;
    });
    stages.run("boundary_detection", 1, [&] {
        const BoundaryDetection detection =
            detect_boundary_with_lists(cloud, p.boundary, backend, std::move(lists.boundary));
        report.boundary_points = 0;
        for (const std::uint8_t flag : detection.flags) report.boundary_points += flag != 0;
        return report.boundary_points;
    });
    if (smooth) {
        // Both smoothings read the same rows unless their radii differ: held across the two
        // stages, a device keeps them from one stage to the next.
        const HeldInputs smoothing_rows(passes_of(backend), {&lists.smoothing});
        stages.run("normal_smoothing", p.normal_smoothing.iterations, [&] {
            smooth_normals_with_lists(cloud, p.normal_smoothing, backend, lists.smoothing);
            return cloud.size();
        });
        stages.run("position_smoothing", p.position_smoothing.iterations, [&] {
            return smooth_positions_with_lists(cloud, p.position_smoothing, backend,
                                               position_lists(lists, p));
        });
    }
    lists = InputPositionLists{};
    stages.run("boundary_direction_estimation", 1, [&] {
        directions = estimate_boundary_directions(cloud, p.boundary_direction, backend);
        return report.boundary_points;
    });
    if (smooth) {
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
        if (p.boundary_push.fraction > 0.0) {
            stages.run("boundary_push", 1, [&] {
                report.boundary_pushed = push_boundary_outward(cloud, directions, p.boundary_push);
                return report.boundary_pushed;
            });
        }
    }
    stages.run("morton_restore", 1, [&] {
        morton->restore(directions);
        morton.reset();
        return std::size_t{0};
    });
    return report;
}

}  // namespace lidar_refine
