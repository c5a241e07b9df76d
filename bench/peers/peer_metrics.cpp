// measure_output: every per-point distance is computed in parallel into its own slot and summed
// afterwards in index order, so the scores do not depend on the thread count.
#include "peers/peer_metrics.hpp"

#include <cstdint>
#include <vector>

#include "core/parallel.hpp"
#include "lidar_refine/refine.hpp"
#include "neighbours/neighbours.hpp"
#include "peers/peer_run.hpp"

namespace lidar_refine::peers {
namespace {

enum class RoofZone : std::uint8_t { kNotRoof, kInterior, kNearFeature, kNearOutline };

struct Zoned {
    std::vector<RoofZone> zones;
    std::vector<double> surface_distance;  // metres, roof points only (0 elsewhere)
};

Zoned zone_points(const SceneTruth& truth, const PointCloud& output, double spacing) {
    const double reach = 2.0 * spacing;
    Zoned z;
    z.zones.assign(output.size(), RoofZone::kNotRoof);
    z.surface_distance.assign(output.size(), 0.0);
    parallel_for_each_point(output.size(), [&](std::size_t i) {
        const Eigen::Vector3d w = output.world(i);
        if (!truth.inside_footprint(w)) return;
        const double surface = truth.distance_to_surface(w);
        if (!(surface < truth.distance_to_ground(w))) return;
        z.surface_distance[i] = surface;
        if (truth.distance_to_feature(w) <= reach) {
            z.zones[i] = RoofZone::kNearFeature;
        } else if (truth.distance_to_outline(w) > reach) {
            z.zones[i] = RoofZone::kInterior;
        } else {
            z.zones[i] = RoofZone::kNearOutline;
        }
    });
    return z;
}

// Runs the stages that label boundary points on the roof points, as tools/roof_blocks_table
// does, and scores the labelled ones near the outline.
void score_outline(const SceneTruth& truth, PointCloud roof, double spacing, PeerMetrics& m) {
    const auto backend = make_reference_backend();
    m.detector_spacing = estimate_spacing(roof, SpacingParams{}).spacing;
    if (!(m.detector_spacing > 0.0)) return;
    const RefineParams p = RefineParams{}.resolve(m.detector_spacing);
    estimate_normals(roof, p.normals, *backend);
    compute_roof_blocks(roof, p.boundary);
    detect_boundary(roof, p.boundary, *backend);
    m.boundary_radius = p.boundary.radius;
    std::vector<Eigen::Vector3d> labelled;
    for (std::size_t i = 0; i < roof.size(); ++i) {
        if (is_boundary(roof.labels[i])) labelled.push_back(roof.world(i));
    }
    const OutlineError error = near_outline_error(truth, labelled, 2.0 * m.boundary_radius);
    m.boundary_count = error.count;
    m.boundary_error = error.mean;
    m.fixed_reach = 2.0 * BoundaryParams{}.beta * spacing;
    const OutlineError fixed = near_outline_error(truth, labelled, m.fixed_reach);
    m.fixed_reach_count = fixed.count;
    m.fixed_reach_error = fixed.mean;
}

double uncovered_fraction(const SceneTruth& truth, const PointCloud& output, double spacing) {
    const std::vector<Eigen::Vector3d> samples = truth.sample_surface(0.25 * spacing);
    if (samples.empty()) return 0.0;
    if (output.empty()) return 1.0;
    const PointIndex index(output.positions, SearchSpace::k3d);
    std::vector<std::uint8_t> far(samples.size(), 0);
    parallel_for_each_point(samples.size(), [&](std::size_t i) {
        thread_local std::vector<Neighbour> nearest;
        index.knn_search(samples[i] - output.origin, 1, nearest);
        far[i] = nearest.front().distance_sq > spacing * spacing ? 1 : 0;
    });
    std::size_t count = 0;
    for (const std::uint8_t f : far) count += f;
    return static_cast<double>(count) / static_cast<double>(samples.size());
}

}  // namespace

PeerMetrics measure_output(const SceneTruth& truth, const PointCloud& output, double spacing) {
    PeerMetrics m;
    m.point_count = output.size();
    const Zoned z = zone_points(truth, output, spacing);
    double interior_sum = 0.0, feature_sum = 0.0;
    std::vector<Eigen::Vector3d> roof_positions;
    for (std::size_t i = 0; i < output.size(); ++i) {
        if (z.zones[i] == RoofZone::kNotRoof) continue;
        roof_positions.push_back(output.positions[i]);
        if (z.zones[i] == RoofZone::kInterior) {
            ++m.interior_count;
            interior_sum += z.surface_distance[i];
        } else if (z.zones[i] == RoofZone::kNearFeature) {
            ++m.feature_count;
            feature_sum += z.surface_distance[i];
        }
    }
    m.roof_count = roof_positions.size();
    if (m.interior_count > 0)
        m.interior_error = interior_sum / static_cast<double>(m.interior_count);
    if (m.feature_count > 0) m.feature_error = feature_sum / static_cast<double>(m.feature_count);
    score_outline(truth, cloud_of_positions(output.origin, std::move(roof_positions)), spacing, m);
    m.uncovered_fraction = uncovered_fraction(truth, output, spacing);
    return m;
}

}  // namespace lidar_refine::peers
