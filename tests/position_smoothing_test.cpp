// Position smoothing (SPEC 2.2) on the paper's scenes: interior noise drops by half, ridges
// keep their place.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "lidar_refine/refine.hpp"
#include "lidar_refine/synth.hpp"
#include "support/reference_fixtures.hpp"

namespace lidar_refine {
namespace {

struct SceneCase {
    const char* name;
    double noise_spacings;  // isotropic Gaussian sigma per axis, in spacings; < 0 = paper noise
    double keep;            // keep_fraction
    std::uint64_t seed;
};

std::string describe(const SceneCase& c) {
    return std::string(c.name) + ", noise " + std::to_string(c.noise_spacings) + " s, keep " +
           std::to_string(c.keep) + ", seed " + std::to_string(c.seed);
}

SyntheticScene make(const SceneCase& c) {
    SceneOptions options;
    options.noise_sigma = c.noise_spacings < 0.0 ? -1.0 : c.noise_spacings * 0.5;
    options.keep_fraction = c.keep;
    options.seed = c.seed;
    return make_scene(c.name, options);
}

// Interior mean distance to the true surface, before (input positions, labels from the run)
// and after the whole smoothing step with the default parameters.
// Measured (seed 3): Fig. 3 0.240 -> 0.102 m; Fig. 9 at the paper's 50% / 100% noise
// 0.112 -> 0.027 / 0.221 -> 0.078 m; Fig. 10 at 5% density 0.685 -> 0.246 m. At 100% and 20%
// density the wedge's noise (0.89 m) is 1.8 s and 0.8 s: r = 2 s cannot average across it
// (docs/results.md), so those densities are not asserted here.
TEST(PositionSmoothingTest, HalvesTheInteriorDistanceOnThePaperScenes) {
    const double paper_50 = 0.5 / std::sqrt(3.0), paper_100 = 1.0 / std::sqrt(3.0);
    for (const SceneCase& c :
         {SceneCase{"two-blocks", -1.0, 1.0, 3}, SceneCase{"square-hole", paper_50, 1.0, 3},
          SceneCase{"square-hole", paper_100, 1.0, 3}, SceneCase{"wedge", -1.0, 0.05, 3}}) {
        SCOPED_TRACE(describe(c));
        const SyntheticScene scene = make(c);
        PointCloud cloud = scene.cloud;
        auto backend = make_reference_backend();
        smooth_point_cloud(cloud, RefineParams{}, *backend);
        PointCloud before = scene.cloud;
        before.labels = cloud.labels;
        const SceneMetrics m0 = evaluate_scene(*scene.truth, before, scene.nominal_spacing);
        const SceneMetrics m1 = evaluate_scene(*scene.truth, cloud, scene.nominal_spacing);
        std::printf("%s: interior mean %.4f -> %.4f m (%.0f%% lower)\n", describe(c).c_str(),
                    m0.interior_mean, m1.interior_mean,
                    100.0 * (1.0 - m1.interior_mean / m0.interior_mean));
        EXPECT_GT(m0.interior_count, 0.6 * static_cast<double>(cloud.size()));
        EXPECT_LE(m1.interior_mean, 0.5 * m0.interior_mean);
        EXPECT_LT(m1.interior_stddev, m0.interior_stddev);
    }
}

// Points within two spacings of a ridge (by their noise-free position): their mean distance to
// the true surface does not grow, so smoothing does not round the ridge.
TEST(PositionSmoothingTest, RidgePointsDoNotMoveAwayFromTheSurface) {
    struct RidgeCase {
        SceneCase scene;
        bool ridge_along_x;
        double ridge;  // the ridge's y (along x) or x (along y), scene coordinates
    };
    for (const RidgeCase& c : {RidgeCase{{"gable", 0.25, 1.0, 3}, true, 6.0},
                               RidgeCase{{"gable", 0.5, 1.0, 5}, true, 6.0},
                               RidgeCase{{"two-blocks", -1.0, 1.0, 3}, false, 22.0}}) {
        SCOPED_TRACE(describe(c.scene));
        const SyntheticScene scene = make(c.scene);
        SceneCase clean_case = c.scene;
        clean_case.noise_spacings = 0.0;
        const SyntheticScene clean = make(clean_case);
        ASSERT_EQ(clean.cloud.size(), scene.cloud.size());
        PointCloud cloud = scene.cloud;
        auto backend = make_reference_backend();
        smooth_point_cloud(cloud, RefineParams{}, *backend);
        double before = 0.0, after = 0.0;
        std::size_t count = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const Eigen::Vector3d w = clean.cloud.world(i);
            const double across = c.ridge_along_x ? w.y() : w.x();
            if (std::abs(across - c.ridge) > 2.0 * scene.nominal_spacing) continue;
            ++count;
            before += scene.truth->distance_to_surface(scene.cloud.world(i));
            after += scene.truth->distance_to_surface(cloud.world(i));
        }
        ASSERT_GT(count, 50u);
        std::printf("%s: near-ridge mean %.4f -> %.4f m over %zu points\n",
                    describe(c.scene).c_str(), before / static_cast<double>(count),
                    after / static_cast<double>(count), count);
        EXPECT_LE(after, before);
    }
}

// A clean plane and a clean gable are fixed points: nothing moves off the surface.
TEST(PositionSmoothingTest, CleanSurfacesStayOnTheSurface) {
    for (const char* name : {"plane", "gable"}) {
        SCOPED_TRACE(name);
        SceneOptions options;
        options.noise_sigma = 0.0;
        const SyntheticScene scene = make_scene(name, options);
        PointCloud cloud = scene.cloud;
        auto backend = make_reference_backend();
        const SmoothingReport report = smooth_point_cloud(cloud, RefineParams{}, *backend);
        const SceneMetrics m = evaluate_scene(*scene.truth, cloud, scene.nominal_spacing);
        EXPECT_LT(m.interior_mean, 1e-9);
        EXPECT_GT(report.boundary_points, 0u);
    }
}

}  // namespace
}  // namespace lidar_refine
