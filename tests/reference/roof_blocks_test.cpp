// Roof blocks (algorithm.md D4): connected components of "within r and |dz| <= h".

#include <gtest/gtest.h>

#include <set>

#include "lidar_refine/refine.hpp"
#include "support/reference_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

BoundaryParams resolved_boundary(double s) { return RefineParams{}.resolve(s).boundary; }

// r = h = 1 m at s = 0.5: a 0.3 m stair step is one roof, a 3 m step (with the points 1 m
// apart across it) is two.
TEST(RoofBlocksTest, StepsLargerThanHSplitBlocks) {
    PointCloud stairs = testing::grid_cloud(
        40, 10, 0.5, [](double x, double) { return 0.3 * std::floor(x / 2.0); });
    EXPECT_EQ(compute_roof_blocks(stairs, resolved_boundary(0.5)), 1u);

    PointCloud step =
        testing::grid_cloud(40, 10, 0.5, [](double x, double) { return x >= 10.0 ? 3.0 : 0.0; });
    ASSERT_EQ(compute_roof_blocks(step, resolved_boundary(0.5)), 2u);
    for (std::size_t i = 0; i < step.size(); ++i) {
        // Blocks are numbered by their smallest (x, y, z): the low block starts at x = 0.
        EXPECT_EQ(step.roof_blocks[i], step.positions[i].x() >= 10.0 ? 1 : 0);
    }
}

TEST(RoofBlocksTest, LabelsDoNotDependOnPointOrder) {
    SceneOptions options;
    options.seed = 8;
    options.holes = 3;
    SyntheticScene scene = make_scene("two-blocks", options);
    PointCloud shuffled = scene.cloud;
    const std::vector<std::size_t> perm = testing::shuffle_points(shuffled, 1234);
    const BoundaryParams params = resolved_boundary(scene.nominal_spacing);
    const std::size_t count = compute_roof_blocks(scene.cloud, params);
    ASSERT_EQ(compute_roof_blocks(shuffled, params), count);
    for (std::size_t i = 0; i < perm.size(); ++i) {
        EXPECT_EQ(shuffled.roof_blocks[i], scene.cloud.roof_blocks[perm[i]]);
    }
}

// The paper's Fig. 3 building: the flat block (z = 6) and the wedge whose eave (z = 10) sits
// above the block's edge are two roof blocks, even with the paper's noise (1% of the diagonal,
// 0.31 m) because the 4 m step is far above h = 2 s = 1 m.
TEST(RoofBlocksTest, PaperFigure3BuildingHasTwoBlocks) {
    SceneOptions options;
    options.seed = 3;
    SCOPED_TRACE("two-blocks, paper noise, seed 3");
    SyntheticScene scene = make_scene("two-blocks", options);
    ASSERT_EQ(compute_roof_blocks(scene.cloud, resolved_boundary(scene.nominal_spacing)), 2u);
    // The flat block lies at z = 6, the wedge at z >= 10; noise moves z by 1 m at most.
    std::set<std::int32_t> flat, wedge;
    for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
        (scene.cloud.world(i).z() < 8.0 ? flat : wedge).insert(scene.cloud.roof_blocks[i]);
    }
    EXPECT_EQ(flat.size(), 1u);
    EXPECT_EQ(wedge.size(), 1u);
    EXPECT_NE(*flat.begin(), *wedge.begin());
}

TEST(RoofBlocksTest, IsolatedPointsAreTheirOwnBlocks) {
    PointCloud cloud;
    for (const double x : {9.0, 0.0, 3.0}) cloud.positions.emplace_back(x, 0.0, 0.0);
    EXPECT_EQ(compute_roof_blocks(cloud, resolved_boundary(0.5)), 3u);
    EXPECT_EQ(cloud.roof_blocks, (std::vector<std::int32_t>{2, 0, 1}));
    PointCloud empty;
    EXPECT_EQ(compute_roof_blocks(empty, resolved_boundary(0.5)), 0u);
    EXPECT_TRUE(empty.roof_blocks.empty());
}

}  // namespace
}  // namespace lidar_refine
