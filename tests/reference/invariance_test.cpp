// The smoothing step does not depend on point order or on where the cloud sits in the world.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "lidar_refine/refine.hpp"
#include "support/reference_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

SyntheticScene noisy_scene(const char* name, const Eigen::Vector3d& offset, std::uint64_t seed) {
    SceneOptions options;
    options.seed = seed;
    options.sampling = Sampling::kJitter;  // no exact distance ties between neighbours
    options.offset = offset;
    return make_scene(name, options);
}

struct Result {
    PointCloud cloud;
    SmoothingReport report;
    std::vector<Eigen::Vector3d> directions;
};

Result smooth(PointCloud cloud) {
    Result r;
    auto backend = make_reference_backend();
    r.report = refine_point_cloud(cloud, RefineParams{}, *backend, RefineSteps::smoothing_only(),
                                  {}, &r.directions)
                   .smoothing;
    r.cloud = std::move(cloud);
    return r;
}

// Sign-free directions compare up to sign.
double direction_difference(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::min((a - b).norm(), (a + b).norm());
}

// Shuffled input: every output of every point agrees to 1e-9 relative (positions relative to
// the scene size, unit vectors absolutely); labels and roof blocks agree exactly.
TEST(InvarianceTest, PointOrderChangesNothing) {
    for (const char* name : {"two-blocks", "square-hole"}) {
        const std::uint64_t seed = 17;
        SCOPED_TRACE(std::string(name) + ", jitter, paper noise, seed 17, shuffle seed 4242");
        const SyntheticScene scene = noisy_scene(name, Eigen::Vector3d::Zero(), seed);
        PointCloud shuffled = scene.cloud;
        const std::vector<std::size_t> perm = testing::shuffle_points(shuffled, 4242);
        const Result a = smooth(scene.cloud);
        const Result b = smooth(shuffled);
        EXPECT_DOUBLE_EQ(a.report.spacing, b.report.spacing);
        EXPECT_EQ(a.report.boundary_points, b.report.boundary_points);
        EXPECT_EQ(a.report.roof_blocks, b.report.roof_blocks);
        const double scale = 50.0;  // metres, the scenes' extent
        for (std::size_t i = 0; i < perm.size(); ++i) {
            const std::size_t j = perm[i];
            ASSERT_EQ(b.cloud.labels[i], a.cloud.labels[j]) << "point " << j;
            EXPECT_EQ(b.cloud.roof_blocks[i], a.cloud.roof_blocks[j]);
            EXPECT_LE((b.cloud.positions[i] - a.cloud.positions[j]).norm(), 1e-9 * scale);
            EXPECT_LE((b.cloud.normals[i] - a.cloud.normals[j]).norm(), 1e-9);
            EXPECT_LE(direction_difference(b.directions[i], a.directions[j]), 1e-9);
        }
    }
}

// UTM-size coordinates: the cloud is shifted to a local frame on creation (D1), so moving the
// scene by (5e5, 4e6, 0) changes no world output by more than 1e-6 m.
TEST(InvarianceTest, TranslationToUtmCoordinatesChangesNothing) {
    const Eigen::Vector3d utm(5e5, 4e6, 0.0);
    for (const char* name : {"two-blocks", "wedge"}) {
        SCOPED_TRACE(std::string(name) + ", jitter, paper noise, seed 9");
        const Result a = smooth(noisy_scene(name, Eigen::Vector3d::Zero(), 9).cloud);
        const Result b = smooth(noisy_scene(name, utm, 9).cloud);
        ASSERT_EQ(a.cloud.size(), b.cloud.size());
        EXPECT_NEAR(a.report.spacing, b.report.spacing, 1e-9);
        for (std::size_t i = 0; i < a.cloud.size(); ++i) {
            ASSERT_EQ(a.cloud.labels[i], b.cloud.labels[i]) << "point " << i;
            EXPECT_LE((b.cloud.world(i) - utm - a.cloud.world(i)).norm(), 1e-6);
            EXPECT_LE((b.cloud.normals[i] - a.cloud.normals[i]).norm(), 1e-6);
        }
    }
}

// Jacobi passes write only their own point and lists are built in fixed chunks, so the result is
// bit-identical for any thread count.
TEST(InvarianceTest, ThreadCountChangesNoBit) {
    // 15,625 points: enough for parallel_for_chunks to split the work (2048 per thread).
    const SyntheticScene scene = noisy_scene("wedge", Eigen::Vector3d::Zero(), 5);
    const char* saved = std::getenv("LIDAR_REFINE_THREADS");
    const std::string restore = saved ? saved : "";
    setenv("LIDAR_REFINE_THREADS", "1", 1);
    const Result one = smooth(scene.cloud);
    setenv("LIDAR_REFINE_THREADS", "3", 1);
    const Result three = smooth(scene.cloud);
    if (saved) {
        setenv("LIDAR_REFINE_THREADS", restore.c_str(), 1);
    } else {
        unsetenv("LIDAR_REFINE_THREADS");
    }
    EXPECT_EQ(one.cloud.positions, three.cloud.positions);
    EXPECT_EQ(one.cloud.normals, three.cloud.normals);
    EXPECT_EQ(one.cloud.labels, three.cloud.labels);
    EXPECT_EQ(one.directions, three.directions);
}

}  // namespace
}  // namespace lidar_refine
