// evaluate_scene and metrics_to_json on hand-built clouds whose metric values are derived in
// the comments. The truth is the "plane" scene: the square [0, 20]^2 at z = 10.
#include <gtest/gtest.h>

#include <cmath>

#include "lidar_refine/error.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

std::shared_ptr<const SceneTruth> plane_truth() {
    SceneOptions options;
    return make_scene("plane", options).truth;
}

PointCloud cloud_of(const std::vector<Eigen::Vector3d>& world) { return make_point_cloud(world); }

TEST(MetricsTest, InteriorDistancesOfFourPoints) {
    // Heights 10.1, 9.8, 10.3, 10.4: distances 0.1, 0.2, 0.3, 0.4; mean 0.25; deviations
    // +-0.15, +-0.05, so the population std-dev is sqrt((2 * 0.0225 + 2 * 0.0025) / 4).
    const auto truth = plane_truth();
    const PointCloud cloud =
        cloud_of({{5.0, 5.0, 10.1}, {6.0, 5.0, 9.8}, {5.0, 6.0, 10.3}, {6.0, 6.0, 10.4}});
    const SceneMetrics m = evaluate_scene(*truth, cloud, 0.5);
    EXPECT_EQ(m.point_count, 4u);
    EXPECT_EQ(m.interior_count, 4u);
    EXPECT_EQ(m.boundary_count, 0u);
    EXPECT_NEAR(m.interior_mean, 0.25, 1e-12);
    EXPECT_NEAR(m.interior_stddev, std::sqrt(0.0125), 1e-12);
    EXPECT_EQ(m.boundary_mean, 0.0);
    EXPECT_EQ(m.outside_fraction, 0.0);
}

TEST(MetricsTest, BoundaryDistancesToTheEdge) {
    // Boundary-labelled points 0.3 m inside, 0.1 m outside and on the edge x = 0: x-y
    // distances 0.3, 0.1, 0 (mean 0.4 / 3); the interior points are 0.5 and 0.1 m off the
    // plane. One point in five (the one at x = -0.1) lies outside the footprint.
    const auto truth = plane_truth();
    PointCloud cloud = cloud_of({{0.3, 5.0, 10.0},
                                 {-0.1, 8.0, 10.2},
                                 {0.0, 12.0, 10.0},
                                 {10.0, 10.0, 10.5},
                                 {12.0, 10.0, 9.9}});
    cloud.labels = {PointLabel::kBoundary, PointLabel::kInsertedBoundary, PointLabel::kBoundary,
                    PointLabel::kInterior, PointLabel::kInsertedInterior};
    const SceneMetrics m = evaluate_scene(*truth, cloud, 0.5);
    EXPECT_EQ(m.boundary_count, 3u);
    EXPECT_EQ(m.interior_count, 2u);
    const double mean = 0.4 / 3.0;
    EXPECT_NEAR(m.boundary_mean, mean, 1e-12);
    const double var = (std::pow(0.3 - mean, 2) + std::pow(0.1 - mean, 2) + mean * mean) / 3.0;
    EXPECT_NEAR(m.boundary_stddev, std::sqrt(var), 1e-12);
    EXPECT_NEAR(m.interior_mean, 0.3, 1e-12);
    EXPECT_NEAR(m.interior_stddev, 0.2, 1e-12);
    EXPECT_NEAR(m.outside_fraction, 0.2, 1e-15);
}

TEST(MetricsTest, NearOutlineErrorKeepsPointsWithinReach) {
    // The plane's outline is the square [0, 20]^2. Distances 0.3, 0.1 (outside), 0 and 2.5:
    // with a reach of 1 m the last is left out, mean 0.4 / 3; with 3 m all four count.
    const auto truth = plane_truth();
    const std::vector<Eigen::Vector3d> world = {
        {0.3, 5.0, 10.0}, {-0.1, 8.0, 10.0}, {20.0, 12.0, 10.0}, {10.0, 17.5, 10.0}};
    const OutlineError near = near_outline_error(*truth, world, 1.0);
    EXPECT_EQ(near.count, 3u);
    EXPECT_NEAR(near.mean, 0.4 / 3.0, 1e-12);
    const OutlineError all = near_outline_error(*truth, world, 3.0);
    EXPECT_EQ(all.count, 4u);
    EXPECT_NEAR(all.mean, 2.9 / 4.0, 1e-12);
    EXPECT_EQ(near_outline_error(*truth, {}, 1.0).count, 0u);
}

TEST(MetricsTest, OutsideToleranceIsOneNanometre) {
    const auto truth = plane_truth();
    const PointCloud cloud = cloud_of({{20.0, 5.0, 10.0},
                                       {20.0 + 1e-12, 6.0, 10.0},
                                       {20.0 + 1e-6, 7.0, 10.0},
                                       {25.0, 5.0, 10.0}});
    EXPECT_NEAR(evaluate_scene(*truth, cloud, 0.5).outside_fraction, 0.5, 1e-15);
}

TEST(MetricsTest, HalfASquareLeavesHalfUncovered) {
    // Lattice with 0.5 m steps over x in [0, 10] only. A sample at x > 10 is covered when
    // (x - 10)^2 + dy^2 <= 0.75^2 with dy (in [0, 0.25]) its offset from the nearest lattice
    // row: up to x = 10 + 0.743 on average, so (10 - 0.743) / 20 = 0.463 is uncovered.
    const auto truth = plane_truth();
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i <= 20; ++i) {
        for (int j = 0; j <= 40; ++j) points.emplace_back(0.5 * i, 0.5 * j, 10.0);
    }
    const SceneMetrics m = evaluate_scene(*truth, cloud_of(points), 0.75);
    EXPECT_NEAR(m.uncovered_fraction, 0.463, 0.01);
    EXPECT_EQ(m.spacing_cv, 0.0);  // every nearest neighbour is exactly 0.5 m away
    // The full square is covered; so is nothing when the cloud is far above it.
    for (auto& p : points) p.x() += 10.0;
    std::vector<Eigen::Vector3d> both = points;
    for (const auto& p : points) both.emplace_back(p.x() - 10.0, p.y(), p.z());
    EXPECT_EQ(evaluate_scene(*truth, cloud_of(both), 0.75).uncovered_fraction, 0.0);
    for (auto& p : both) p.z() += 5.0;
    EXPECT_EQ(evaluate_scene(*truth, cloud_of(both), 0.75).uncovered_fraction, 1.0);
}

TEST(MetricsTest, SpacingVariationByHand) {
    const auto truth = plane_truth();
    // Points at x = 0, 1, 3: nearest distances 1, 1, 2; mean 4/3, std-dev sqrt(2) / 3, so the
    // coefficient of variation is sqrt(2) / 4.
    const SceneMetrics a = evaluate_scene(
        *truth, cloud_of({{1.0, 1.0, 10.0}, {2.0, 1.0, 10.0}, {4.0, 1.0, 10.0}}), 0.5);
    EXPECT_NEAR(a.spacing_cv, std::sqrt(2.0) / 4.0, 1e-12);
    // Duplicates count as 0: distances 0, 0, 2; mean 2/3, std-dev sqrt(8) / 3: cv sqrt(2).
    const SceneMetrics b = evaluate_scene(
        *truth, cloud_of({{1.0, 1.0, 10.0}, {1.0, 1.0, 10.0}, {3.0, 1.0, 10.0}}), 0.5);
    EXPECT_NEAR(b.spacing_cv, std::sqrt(2.0), 1e-12);
}

TEST(MetricsTest, TileScoresRoofAndGroundSeparately) {
    SceneOptions options;
    options.target_points = 7000;
    const SyntheticScene tile = make_scene("tile", options);
    std::size_t roof_index = 0;
    while (tile.cloud.classification[roof_index] != 6) ++roof_index;
    // One roof point on its surface, one ground point 0.2 m above the street corner (lots keep
    // 6 m streets, so (0.5, 0.5) is ground) and one ground point 0.1 m below the ground.
    PointCloud cloud = cloud_of({tile.cloud.world(roof_index), {0.5, 0.5, 0.2}, {1.0, 0.5, -0.1}});
    cloud.classification = {6, 2, 2};
    const SceneMetrics m = evaluate_scene(*tile.truth, cloud, 0.5);
    EXPECT_EQ(m.point_count, 3u);
    EXPECT_EQ(m.interior_count, 1u);
    EXPECT_LT(m.interior_mean, 1e-9);
    EXPECT_EQ(m.outside_fraction, 0.0);  // ground points are not held to the footprint
    EXPECT_EQ(m.ground_count, 2u);
    EXPECT_NEAR(m.ground_mean, 0.15, 1e-12);
    EXPECT_NEAR(m.ground_stddev, 0.05, 1e-12);
    // The whole generated tile scores 0 on every error.
    const SceneMetrics whole = evaluate_scene(*tile.truth, tile.cloud, 0.75);
    EXPECT_LT(whole.interior_mean, 1e-9);
    EXPECT_EQ(whole.ground_mean, 0.0);
    EXPECT_EQ(whole.outside_fraction, 0.0);
    EXPECT_LT(whole.uncovered_fraction, 1e-3);
}

TEST(MetricsTest, EmptyCloud) {
    const SceneMetrics m = evaluate_scene(*plane_truth(), PointCloud{}, 0.5);
    EXPECT_EQ(m.point_count, 0u);
    EXPECT_EQ(m.interior_mean, 0.0);
    EXPECT_EQ(m.uncovered_fraction, 1.0);
    EXPECT_EQ(m.spacing_cv, 0.0);
}

TEST(MetricsTest, BadInput) {
    const auto truth = plane_truth();
    const PointCloud cloud = cloud_of({{1.0, 1.0, 10.0}});
    try {
        evaluate_scene(*truth, cloud, 0.0);
        FAIL() << "no exception";
    } catch (const InvalidParameter& e) {
        EXPECT_NE(std::string(e.what()).find("eval: spacing 0"), std::string::npos) << e.what();
    }
    EXPECT_THROW(evaluate_scene(*truth, cloud, std::nan("")), InvalidParameter);
    PointCloud bad = cloud;
    bad.positions[0].z() = std::nan("");
    EXPECT_THROW(evaluate_scene(*truth, bad, 0.5), InputError);
}

TEST(MetricsTest, JsonHasEveryFieldInOrder) {
    SceneMetrics m;
    m.point_count = 4;
    m.interior_count = 3;
    m.boundary_count = 1;
    m.interior_mean = 0.25;
    m.interior_stddev = 1.0 / 3.0;
    m.boundary_mean = 1e-7;
    m.boundary_stddev = 0.0;
    m.uncovered_fraction = 0.5;
    m.spacing_cv = 0.125;
    m.outside_fraction = 0.0;
    m.ground_count = 0;
    m.ground_mean = std::nan("");
    m.ground_stddev = 2.0;
    EXPECT_EQ(metrics_to_json(m),
              "{\"point_count\": 4, \"interior_count\": 3, \"boundary_count\": 1, "
              "\"interior_mean\": 0.25, \"interior_stddev\": 0.3333333333, "
              "\"boundary_mean\": 1e-07, \"boundary_stddev\": 0, \"uncovered_fraction\": 0.5, "
              "\"spacing_cv\": 0.125, \"outside_fraction\": 0, \"ground_count\": 0, "
              "\"ground_mean\": null, \"ground_stddev\": 2}");
}

}  // namespace
}  // namespace lidar_refine
