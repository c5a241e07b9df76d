// Roof blocks (algorithm.md D4): connected components of "in each other's detection
// neighbourhood and within h of each other's tangent plane".

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <set>
#include <string>

#include "core/parallel.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"
#include "support/reference_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

BoundaryParams resolved_boundary(double s) { return RefineParams{}.resolve(s).boundary; }

// The blocks of `cloud` with normals estimated first (the pipeline's order), at spacing s.
std::size_t blocks_with_normals(PointCloud& cloud, double s) {
    const RefineParams p = RefineParams{}.resolve(s);
    estimate_normals(cloud, p.normals, *make_reference_backend());
    return compute_roof_blocks(cloud, p.boundary);
}

// r = h = 1 m at s = 0.5: a 0.3 m stair step is one roof, a 3 m step (with the points 1 m
// apart across it) is two.
TEST(RoofBlocksTest, StepsLargerThanHSplitBlocks) {
    PointCloud stairs = testing::grid_cloud(
        40, 10, 0.5, [](double x, double) { return 0.3 * std::floor(x / 2.0); });
    EXPECT_EQ(blocks_with_normals(stairs, 0.5), 1u);

    PointCloud step =
        testing::grid_cloud(40, 10, 0.5, [](double x, double) { return x >= 10.0 ? 3.0 : 0.0; });
    ASSERT_EQ(blocks_with_normals(step, 0.5), 2u);
    for (std::size_t i = 0; i < step.size(); ++i) {
        // Blocks are numbered by their smallest (x, y, z): the low block starts at x = 0.
        EXPECT_EQ(step.roof_blocks[i], step.positions[i].x() >= 10.0 ? 1 : 0);
    }
}

// A plane of 60 degrees sampled at 10 points/m^2 in x-y (s = 0.316 m): along the slope the 3D
// spacing is 2 s = r and noise pushes half the pairs beyond it, and neighbours 2 s away in x-y
// differ by 3.5 s > h in z, so the paper's test (N_r and |dz| <= h) cut it into strips. The
// tangent-plane test over the detection neighbourhood keeps it whole.
TEST(RoofBlocksTest, SteepDensePlaneIsOneBlock) {
    const double s = 1.0 / std::sqrt(10.0);
    const double slope = std::tan(60.0 * 3.14159265358979 / 180.0);
    PointCloud steep = testing::grid_cloud(48, 48, s, [&](double x, double) { return slope * x; });
    testing::add_noise(steep, 0.05 * s, 11);
    EXPECT_EQ(blocks_with_normals(steep, s), 1u);
}

// The same density on flat ground with a 1 m step: the step (1.6 s, above h = 2 s = 0.63 m)
// still separates, although the upper edge's 24 nearest points reach down to the lower roof.
TEST(RoofBlocksTest, OneMetreStepAtTenPointsPerSquareMetreSeparates) {
    const double s = 1.0 / std::sqrt(10.0);
    PointCloud step =
        testing::grid_cloud(64, 32, s, [](double x, double) { return x >= 10.0 ? 1.0 : 0.0; });
    testing::add_noise(step, 0.05 * s, 12);
    ASSERT_EQ(blocks_with_normals(step, s), 2u);
    for (std::size_t i = 0; i < step.size(); ++i) {
        EXPECT_EQ(step.roof_blocks[i], step.positions[i].z() > 0.5 ? 1 : 0);
    }
}

TEST(RoofBlocksTest, LabelsDoNotDependOnPointOrder) {
    SceneOptions options;
    options.seed = 8;
    options.holes = 3;
    SyntheticScene scene = make_scene("two-blocks", options);
    PointCloud shuffled = scene.cloud;
    const std::vector<std::size_t> perm = testing::shuffle_points(shuffled, 1234);
    const std::size_t count = blocks_with_normals(scene.cloud, scene.nominal_spacing);
    ASSERT_EQ(blocks_with_normals(shuffled, scene.nominal_spacing), count);
    for (std::size_t i = 0; i < perm.size(); ++i) {
        EXPECT_EQ(shuffled.roof_blocks[i], scene.cloud.roof_blocks[perm[i]]);
    }
}

// The unions run on every host thread at once: the blocks are the graph's components whatever
// the order of the unions, so 1 thread and 8 (more than the cores: more interleaving) give the
// same labels. A city tile: ground and buildings, their blocks joined from every chunk.
TEST(RoofBlocksTest, LabelsDoNotDependOnTheThreadCount) {
    SceneOptions options;
    options.seed = 3;
    options.holes = 5;
    options.target_points = 30000;
    SyntheticScene scene = make_scene("tile", options);
    PointCloud one_thread = scene.cloud;
    std::size_t count = 0;
    {
        ScopedHostThreadLimit single(1);
        count = blocks_with_normals(one_thread, scene.nominal_spacing);
    }
    const char* configured = std::getenv("LIDAR_REFINE_THREADS");
    const std::string restore = configured ? configured : "";
    ::setenv("LIDAR_REFINE_THREADS", "8", 1);
    for (int round = 0; round < 3; ++round) {
        PointCloud many_threads = scene.cloud;
        EXPECT_EQ(blocks_with_normals(many_threads, scene.nominal_spacing), count);
        EXPECT_EQ(many_threads.roof_blocks, one_thread.roof_blocks) << "round " << round;
    }
    if (configured) {
        ::setenv("LIDAR_REFINE_THREADS", restore.c_str(), 1);
    } else {
        ::unsetenv("LIDAR_REFINE_THREADS");
    }
    EXPECT_GE(count, 3u);
}

// The paper's Fig. 3 building: the flat block (z = 6) and the wedge whose eave (z = 10) sits
// above the block's edge are two roof blocks, even with the paper's noise (1% of the diagonal,
// 0.31 m) because the 4 m step is far above h = 2 s = 1 m.
TEST(RoofBlocksTest, PaperFigure3BuildingHasTwoBlocks) {
    SceneOptions options;
    options.seed = 3;
    SCOPED_TRACE("two-blocks, paper noise, seed 3");
    SyntheticScene scene = make_scene("two-blocks", options);
    ASSERT_EQ(blocks_with_normals(scene.cloud, scene.nominal_spacing), 2u);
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
    for (const double x : {9.0, 0.0, 3.0}) {
        cloud.positions.emplace_back(x, 0.0, 0.0);
        cloud.normals.emplace_back(0.0, 0.0, 1.0);
    }
    EXPECT_EQ(compute_roof_blocks(cloud, resolved_boundary(0.5)), 3u);
    EXPECT_EQ(cloud.roof_blocks, (std::vector<std::int32_t>{2, 0, 1}));
    PointCloud empty;
    EXPECT_EQ(compute_roof_blocks(empty, resolved_boundary(0.5)), 0u);
    EXPECT_TRUE(empty.roof_blocks.empty());
}

TEST(RoofBlocksTest, NeedNormals) {
    PointCloud cloud = testing::grid_cloud(4, 4, 0.5);
    EXPECT_THROW(compute_roof_blocks(cloud, resolved_boundary(0.5)), InputError);
}

}  // namespace
}  // namespace lidar_refine
