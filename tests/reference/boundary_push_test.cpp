// The outline push (algorithm.md 2.7): a known answer on a clean grid, and the boundary's
// distance to the true outline on aerial scan-line scenes with analytic truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"
#include "support/reference_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

// A clean 30 x 20 grid at s = 0.5 m: the rows parallel to the right edge are s apart, so with a
// window of 4.5 s (five rows: N / M = 5, c = 4.5 s / 4.5 = s) every point of that edge away
// from the corners moves out by fraction * s along +x and nothing else moves.
TEST(BoundaryPushTest, GridEdgeMovesOutByHalfTheRowGap) {
    const double s = 0.5;
    PointCloud cloud = testing::grid_cloud(30, 20, s);
    RefineParams params = RefineParams{}.resolve(s);
    params.boundary_push.window = 4.5 * s;
    const auto backend = make_reference_backend();
    estimate_normals(cloud, params.normals, *backend);
    compute_roof_blocks(cloud, params.boundary);
    detect_boundary(cloud, params.boundary, *backend);
    const std::vector<Eigen::Vector3d> directions =
        estimate_boundary_directions(cloud, params.boundary_direction, *backend);
    const std::vector<Eigen::Vector3d> before = cloud.positions;
    push_boundary_outward(cloud, directions, params.boundary_push);
    const double right = 29 * s;
    std::size_t edge_points = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d& p = before[i];
        const Eigen::Vector3d move = cloud.positions[i] - p;
        SCOPED_TRACE(testing::describe_point(p));
        if (!is_boundary(cloud.labels[i])) {
            EXPECT_EQ(move.norm(), 0.0);
            continue;
        }
        if (p.x() == right && p.y() >= 5 * s && p.y() <= 14 * s) {
            ++edge_points;
            EXPECT_NEAR(move.x(), 0.5 * s, 1e-9);
            EXPECT_NEAR(move.y(), 0.0, 1e-9);
            EXPECT_NEAR(move.z(), 0.0, 1e-9);
        }
    }
    EXPECT_EQ(edge_points, 10u);
}

TEST(BoundaryPushTest, FractionZeroMovesNothingAndBadInputIsRefused) {
    PointCloud cloud = testing::grid_cloud(10, 10, 0.5);
    RefineParams params = RefineParams{}.resolve(0.5);
    const auto backend = make_reference_backend();
    estimate_normals(cloud, params.normals, *backend);
    compute_roof_blocks(cloud, params.boundary);
    detect_boundary(cloud, params.boundary, *backend);
    const auto directions =
        estimate_boundary_directions(cloud, params.boundary_direction, *backend);
    params.boundary_push.fraction = 0.0;
    EXPECT_EQ(push_boundary_outward(cloud, directions, params.boundary_push), 0u);
    params.boundary_push.fraction = 1.5;
    EXPECT_THROW(push_boundary_outward(cloud, directions, params.boundary_push), InvalidParameter);
    params.boundary_push.fraction = 0.5;
    EXPECT_THROW(push_boundary_outward(cloud, {}, params.boundary_push), InputError);
    params.boundary_push.window = 0.0;
    EXPECT_THROW(push_boundary_outward(cloud, directions, params.boundary_push), InvalidParameter);
}

struct OutlineScores {
    double input = 0.0, smoothed = 0.0, refined = 0.0;
};

// The near-outline boundary error (docs/results.md, "Boundary error near the true outline"):
// the original points labelled boundary whose input lies within 2 r of the outline, at their
// input and smoothed positions; after the whole pipeline every boundary-labelled point within
// 2 r.
OutlineScores outline_scores(const std::string& name, double scan_degrees, std::uint64_t seed) {
    const SyntheticScene scene = make_scene(name, aerial_scan_options(seed, scan_degrees));
    const auto backend = make_reference_backend();
    PointCloud smoothed = scene.cloud;
    const RefineReport report =
        refine_point_cloud(smoothed, RefineParams{}, *backend, RefineSteps::smoothing_only());
    const double reach = 2.0 * report.params.boundary.radius;
    std::vector<Eigen::Vector3d> before, after, labelled;
    for (std::size_t i = 0; i < smoothed.size(); ++i) {
        if (!is_boundary(smoothed.labels[i])) continue;
        if (scene.truth->distance_to_outline(scene.cloud.world(i)) > reach) continue;
        before.push_back(scene.cloud.world(i));
        after.push_back(smoothed.world(i));
    }
    PointCloud refined = scene.cloud;
    refine_point_cloud(refined, RefineParams{}, *backend);
    for (std::size_t i = 0; i < refined.size(); ++i) {
        if (is_boundary(refined.labels[i])) labelled.push_back(refined.world(i));
    }
    const double unbounded = std::numeric_limits<double>::infinity();
    return {near_outline_error(*scene.truth, before, reach).mean,
            near_outline_error(*scene.truth, after, unbounded).mean,
            near_outline_error(*scene.truth, labelled, reach).mean};
}

// The targets of docs/results.md: after the smoothing step at most 0.7 of the input's error,
// after the pipeline at most 0.6 (docs/decisions.md, "Outline push", says where 0.5 is missed).
TEST(BoundaryPushTest, ScanLineBoundariesMoveTowardTheTrueOutline) {
    const std::vector<std::pair<std::string, double>> scenes = {
        {"hip", 7.0}, {"l-shape", 7.0}, {"round", 7.0}, {"hip", 45.0}, {"l-shape", 80.0}};
    for (const auto& [name, degrees] : scenes) {
        SCOPED_TRACE(name + ", scan lines " + std::to_string(degrees) + " degrees");
        const OutlineScores scores = outline_scores(name, degrees, 2);
        EXPECT_LE(scores.smoothed, 0.7 * scores.input);
        EXPECT_LE(scores.refined, 0.6 * scores.input);
    }
}

struct HeightScores {
    double boundary_input = 0.0, boundary_smoothed = 0.0;
    double interior_input = 0.0, interior_smoothed = 0.0;
};

// Mean distance to the true roof surface of the original points whose input lies within 2 s
// (x-y) of a crease or a step, boundary and interior apart, at their input and smoothed
// positions, pooled over seeds 1-3 (a scene holds only 6-130 such boundary points per seed).
HeightScores height_near_features(const std::string& name) {
    double sums[4] = {0.0, 0.0, 0.0, 0.0};
    std::size_t counts[2] = {0, 0};
    const auto backend = make_reference_backend();
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const SyntheticScene scene = make_scene(name, aerial_scan_options(seed));
        PointCloud smoothed = scene.cloud;
        refine_point_cloud(smoothed, RefineParams{}, *backend, RefineSteps::smoothing_only());
        for (std::size_t i = 0; i < smoothed.original_count; ++i) {
            const Eigen::Vector3d input = scene.cloud.world(i);
            if (!(scene.truth->distance_to_feature(input) <= 2.0 * scene.nominal_spacing)) continue;
            const int kind = is_boundary(smoothed.labels[i]) ? 0 : 1;
            sums[2 * kind] += scene.truth->distance_to_surface(input);
            sums[2 * kind + 1] += scene.truth->distance_to_surface(smoothed.world(i));
            ++counts[kind];
        }
    }
    EXPECT_GT(counts[0], 15u);
    EXPECT_GT(counts[1], 15u);
    const double b = static_cast<double>(std::max<std::size_t>(counts[0], 1));
    const double n = static_cast<double>(std::max<std::size_t>(counts[1], 1));
    return {sums[0] / b, sums[1] / b, sums[2] / n, sums[3] / n};
}

// Ridges and steps are not flattened: where the boundary meets a crease (gable ends, hip
// corners) or runs along a step, the smoothing step (the outline push included, which moves
// points on their tangent planes) leaves the boundary points no farther from the true roof than
// the scan put them, and the interior points there much nearer. Measured (mm, input ->
// smoothed): boundary gable 41.0 -> 32.7, hip 45.7 -> 42.8, l-shape 43.3 -> 25.6, two-blocks
// 41.8 -> 29.3; interior 38.8 -> 21.5, 39.9 -> 22.4, 43.1 -> 11.4, 41.3 -> 17.7.
TEST(BoundaryPushTest, PointsAtRidgesAndStepsKeepToTheTrueRoof) {
    for (const std::string name : {"gable", "hip", "l-shape", "two-blocks"}) {
        SCOPED_TRACE(name);
        const HeightScores scores = height_near_features(name);
        EXPECT_LE(scores.boundary_smoothed, scores.boundary_input);
        EXPECT_LE(scores.interior_smoothed, 0.7 * scores.interior_input);
    }
}

}  // namespace
}  // namespace lidar_refine
