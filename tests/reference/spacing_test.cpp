// Spacing estimate (algorithm.md D2): s = sqrt(A / N) over occupied grid cells, duplicates counted.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"
#include "pipeline/spacing_check.hpp"
#include "support/reference_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

// Every sampling pattern of the synthetic scenes at 4 points/m^2 (s = 0.5 m): the estimate is
// the sampler's nominal spacing within 5% on a 20 x 20 m roof. The mean nearest-neighbour
// distance would read 0.29 m on the scan lines and about 0.25 m on random points.
TEST(SpacingTest, MatchesTheNominalSpacingOfEverySampling) {
    for (const Sampling sampling :
         {Sampling::kGrid, Sampling::kJitter, Sampling::kRandom, Sampling::kScanlines}) {
        SceneOptions options;
        options.sampling = sampling;
        options.seed = 11;
        SCOPED_TRACE("sampling " + std::to_string(static_cast<int>(sampling)) + ", seed 11");
        const SyntheticScene scene = make_scene("plane", options);
        const SpacingEstimate estimate = estimate_spacing(scene.cloud, SpacingParams{});
        EXPECT_NEAR(estimate.spacing, scene.nominal_spacing, 0.05 * scene.nominal_spacing);
        EXPECT_EQ(estimate.duplicates, 0u);
        EXPECT_EQ(estimate.distinct, scene.cloud.size());
        EXPECT_NEAR(estimate.area,
                    estimate.spacing * estimate.spacing * static_cast<double>(scene.cloud.size()),
                    1e-6 * estimate.area);
    }
}

// Duplicates are counted and add no sampling: a cloud with every point doubled has the same
// spacing.
TEST(SpacingTest, CountsDuplicatesAndIgnoresThemInTheEstimate) {
    PointCloud cloud = testing::grid_cloud(40, 40, 0.5);
    const SpacingEstimate single = estimate_spacing(cloud, SpacingParams{});
    const std::size_t n = cloud.size();
    for (std::size_t i = 0; i < n; i += 2) cloud.positions.push_back(cloud.positions[i]);
    cloud.positions.push_back(cloud.positions[0]);
    const SpacingEstimate doubled = estimate_spacing(cloud, SpacingParams{});
    EXPECT_EQ(doubled.duplicates, n / 2 + 1);
    EXPECT_EQ(doubled.distinct, n);
    EXPECT_DOUBLE_EQ(doubled.spacing, single.spacing);
}

TEST(SpacingTest, OverrideIsReturnedAsGiven) {
    PointCloud cloud = testing::grid_cloud(10, 10, 0.5);
    SpacingParams params;
    params.spacing = 1.25;
    EXPECT_DOUBLE_EQ(estimate_spacing(cloud, params).spacing, 1.25);
}

// Degenerate clouds: nothing to measure gives 0; points on an axis-aligned line give the gap.
TEST(SpacingTest, DegenerateCloudsHaveDefinedSpacing) {
    PointCloud empty;
    EXPECT_EQ(estimate_spacing(empty, SpacingParams{}).spacing, 0.0);
    PointCloud one = testing::grid_cloud(1, 1, 1.0);
    EXPECT_EQ(estimate_spacing(one, SpacingParams{}).spacing, 0.0);
    PointCloud same = testing::grid_cloud(1, 1, 1.0);
    same.positions.assign(5, Eigen::Vector3d(1.0, 2.0, 3.0));
    const SpacingEstimate stacked = estimate_spacing(same, SpacingParams{});
    EXPECT_EQ(stacked.spacing, 0.0);
    EXPECT_EQ(stacked.duplicates, 4u);
    PointCloud line = testing::grid_cloud(11, 1, 0.3);
    EXPECT_NEAR(estimate_spacing(line, SpacingParams{}).spacing, 0.3, 1e-12);
    // A diagonal line has a bounding box with area; the estimate is finite and positive.
    PointCloud diagonal;
    for (int i = 0; i < 50; ++i) diagonal.positions.emplace_back(0.4 * i, 0.4 * i, 0.0);
    const double s = estimate_spacing(diagonal, SpacingParams{}).spacing;
    EXPECT_TRUE(std::isfinite(s));
    EXPECT_GT(s, 0.0);
}

// A vertical wall sampled every `step` metres in x (or along a diagonal) and z.
PointCloud wall(int columns, int rows, double step, bool diagonal) {
    PointCloud cloud;
    for (int c = 0; c < columns; ++c) {
        for (int r = 0; r < rows; ++r) {
            const double along = step * c;
            cloud.positions.emplace_back(diagonal ? along / std::sqrt(2.0) : along,
                                         diagonal ? along / std::sqrt(2.0) : 0.0, step * r);
        }
    }
    cloud.original_count = cloud.size();
    return cloud;
}

// Shapes the x-y area cannot measure (walls seen from above, a handful of points) and far
// outliers: the neighbour-distance check of D2 keeps the estimate within 1.5x of the true
// spacing, where the area alone gave 0.006 m, 1e-21 m or 5e8 m.
TEST(SpacingTest, DegenerateFootprintsAndOutliersGiveTheTrueSpacing) {
    const auto within = [](const SpacingEstimate& e, double truth) {
        EXPECT_GT(e.spacing, truth / 1.5);
        EXPECT_LT(e.spacing, truth * 1.5);
    };
    SCOPED_TRACE("axis-aligned wall");
    const SpacingEstimate straight = estimate_spacing(wall(58, 25, 0.25, false), SpacingParams{});
    within(straight, 0.25);
    EXPECT_TRUE(straight.from_neighbours);
    SCOPED_TRACE("diagonal wall");
    within(estimate_spacing(wall(58, 25, 0.25, true), SpacingParams{}), 0.25);
    SCOPED_TRACE("1 m triangle");
    PointCloud triangle;
    triangle.positions = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.5, std::sqrt(0.75), 0.0}};
    within(estimate_spacing(triangle, SpacingParams{}), 1.0);

    SCOPED_TRACE("wall with an outlier 20 km away");
    PointCloud far_wall = wall(58, 25, 0.25, false);
    const double alone = estimate_spacing(far_wall, SpacingParams{}).spacing;
    far_wall.positions.emplace_back(20000.0, 15.0, 3.0);
    const SpacingEstimate with_outlier = estimate_spacing(far_wall, SpacingParams{});
    within(with_outlier, 0.25);
    EXPECT_NEAR(with_outlier.spacing, alone, 0.01 * alone);

    SCOPED_TRACE("roof with an outlier 20 km away");
    PointCloud roof = testing::grid_cloud(80, 80, 0.5);
    const SpacingEstimate clean = estimate_spacing(roof, SpacingParams{});
    EXPECT_FALSE(clean.from_neighbours);
    roof.positions.emplace_back(20000.0, 20000.0, 500.0);
    const SpacingEstimate outlier = estimate_spacing(roof, SpacingParams{});
    EXPECT_NEAR(outlier.spacing, clean.spacing, 0.01 * clean.spacing);
}

// On roofs the points cover an area (no check needed), and the check would agree with the area
// estimate anyway: within 1.3x, far inside the 3x that discards the area estimate.
TEST(SpacingTest, TheNeighbourCheckAgreesOnEverySampling) {
    for (const char* scene : {"gable", "hip", "square-hole", "tile"}) {
        for (const Sampling sampling :
             {Sampling::kGrid, Sampling::kJitter, Sampling::kRandom, Sampling::kScanlines}) {
            SceneOptions options;
            options.sampling = sampling;
            options.target_points = 20000;
            SCOPED_TRACE(std::string(scene) + ", sampling " +
                         std::to_string(static_cast<int>(sampling)));
            const PointCloud cloud = make_scene(scene, options).cloud;
            const SpacingEstimate e = estimate_spacing(cloud, {});
            EXPECT_FALSE(e.from_neighbours);
            EXPECT_GE(e.inner_fraction, 0.5);
            const double check = neighbour_spacing(cloud.positions);
            EXPECT_GT(check, e.spacing / 1.3);
            EXPECT_LT(check, e.spacing * 1.3);
        }
    }
}

TEST(SpacingTest, DoesNotDependOnPointOrder) {
    SceneOptions options;
    options.sampling = Sampling::kRandom;
    options.seed = 5;
    const SyntheticScene scene = make_scene("square-hole", options);
    PointCloud shuffled = scene.cloud;
    testing::shuffle_points(shuffled, 99);
    EXPECT_DOUBLE_EQ(estimate_spacing(shuffled, SpacingParams{}).spacing,
                     estimate_spacing(scene.cloud, SpacingParams{}).spacing);
}

TEST(SpacingTest, RejectsBadParameters) {
    PointCloud cloud = testing::grid_cloud(3, 3, 1.0);
    SpacingParams params;
    params.spacing = -1.0;
    try {
        estimate_spacing(cloud, params);
        FAIL() << "negative spacing accepted";
    } catch (const InvalidParameter& e) {
        EXPECT_NE(std::string(e.what()).find("spacing.spacing = -1"), std::string::npos)
            << e.what();
    }
    params = SpacingParams{};
    params.cell_factor = 0.5;
    EXPECT_THROW(estimate_spacing(cloud, params), InvalidParameter);
    EXPECT_THROW(RefineParams{}.resolve(0.0), InvalidParameter);
    EXPECT_THROW(RefineParams{}.resolve(std::nan("")), InvalidParameter);
}

// resolve() derives every length from s the way the paper does.
TEST(SpacingTest, ResolveDerivesLengthsFromTheSpacing) {
    const RefineParams p = RefineParams{}.resolve(0.5);
    EXPECT_DOUBLE_EQ(p.boundary.radius, 1.0);            // r = beta s
    EXPECT_DOUBLE_EQ(p.boundary.height_tolerance, 1.0);  // h = 2 s
    EXPECT_DOUBLE_EQ(p.boundary.max_radius, 2.0);
    EXPECT_DOUBLE_EQ(p.normal_smoothing.sigma_f, 0.5);  // sigma_f = r / 2
    EXPECT_DOUBLE_EQ(p.upsampling.gamma, 0.5);
    EXPECT_DOUBLE_EQ(p.upsampling.gamma_max, 1.0);
    EXPECT_DOUBLE_EQ(p.enhance.gamma_enhance, 0.25);
    RefineParams custom;
    custom.boundary.beta = 1.5;
    custom.boundary_position_smoothing.radius = 3.0;
    const RefineParams q = custom.resolve(2.0);
    EXPECT_DOUBLE_EQ(q.position_smoothing.radius, 3.0);
    EXPECT_DOUBLE_EQ(q.boundary_position_smoothing.radius, 3.0);
    EXPECT_DOUBLE_EQ(q.boundary_position_smoothing.sigma_f, 1.5);
}

}  // namespace
}  // namespace lidar_refine
