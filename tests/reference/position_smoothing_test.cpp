// Position smoothing (algorithm.md 2.2) on the paper's scenes: interior noise drops by half, ridges
// keep their place. Fig. 10 runs its three densities with one parameter set, as the paper does
// (docs/decisions.md, "Fig. 10: one parameter set for all densities").

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "lidar_refine/refine.hpp"
#include "support/backend_params.hpp"
#include "support/reference_fixtures.hpp"
#include "synth/synth.hpp"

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
// and after the whole smoothing step (`smoothed`): it halves and its spread shrinks.
void expect_interior_halved(const std::string& what, const SyntheticScene& scene,
                            const PointCloud& smoothed) {
    PointCloud before = scene.cloud;
    before.labels = smoothed.labels;
    const SceneMetrics m0 = evaluate_scene(*scene.truth, before, scene.nominal_spacing);
    const SceneMetrics m1 = evaluate_scene(*scene.truth, smoothed, scene.nominal_spacing);
    std::printf("%s: interior mean %.4f -> %.4f m (%.0f%% lower)\n", what.c_str(), m0.interior_mean,
                m1.interior_mean, 100.0 * (1.0 - m1.interior_mean / m0.interior_mean));
    EXPECT_GT(m0.interior_count, 0.6 * static_cast<double>(smoothed.size()));
    EXPECT_LE(m1.interior_mean, 0.5 * m0.interior_mean);
    EXPECT_LT(m1.interior_stddev, m0.interior_stddev);
}

// Mean distance to the true surface before and after smoothing of the points whose noise-free
// position lies within `band` metres of a ridge (along x at y = ridge, or along y at x = ridge).
struct RidgeBand {
    double before = 0.0, after = 0.0;
    std::size_t count = 0;
};

RidgeBand ridge_band(const SyntheticScene& scene, const PointCloud& clean, const PointCloud& cloud,
                     bool ridge_along_x, double ridge, double band) {
    RidgeBand r;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d w = clean.world(i);
        const double across = ridge_along_x ? w.y() : w.x();
        if (std::abs(across - ridge) > band) continue;
        ++r.count;
        r.before += scene.truth->distance_to_surface(scene.cloud.world(i));
        r.after += scene.truth->distance_to_surface(cloud.world(i));
    }
    r.before /= static_cast<double>(std::max<std::size_t>(r.count, 1));
    r.after /= static_cast<double>(std::max<std::size_t>(r.count, 1));
    return r;
}

class PositionSmoothingTest : public testing::BackendTest {};

// Default parameters, each scene's spacing estimated from itself.
// Measured (seed 3): Fig. 3 0.240 -> 0.102 m; Fig. 9 at the paper's 50% / 100% noise
// 0.112 -> 0.027 / 0.221 -> 0.078 m.
TEST_P(PositionSmoothingTest, HalvesTheInteriorDistanceOnThePaperScenes) {
    const double paper_50 = 0.5 / std::sqrt(3.0), paper_100 = 1.0 / std::sqrt(3.0);
    for (const SceneCase& c :
         {SceneCase{"two-blocks", -1.0, 1.0, 3}, SceneCase{"square-hole", paper_50, 1.0, 3},
          SceneCase{"square-hole", paper_100, 1.0, 3}}) {
        SCOPED_TRACE(describe(c));
        const SyntheticScene scene = make(c);
        PointCloud cloud = scene.cloud;
        Backend& backend = this->backend();
        refine_point_cloud(cloud, RefineParams{}, backend, RefineSteps::smoothing_only());
        expect_interior_halved(describe(c), scene, cloud);
    }
}

// Fig. 10 as the paper runs it: "Same parameters are applied" to the wedge at 100%, 20% and 5%
// density, here the spacing estimated on the 5% cloud of the same seed (2.340 m for seed 3;
// nominal 2.236 m), passed as SpacingParams::spacing. The noise (0.89 m) is then 0.4 of that
// spacing at every density. Measured (seed 3), interior mean: 100% 0.719 -> 0.093 m, 20%
// 0.708 -> 0.165 m, 5% 0.685 -> 0.246 m; points within two shared spacings (4.68 m) of the
// ridge: 0.712 -> 0.296, 0.701 -> 0.323, 0.647 -> 0.352 m. With each density's own spacing
// the 100% and 20% clouds lose only 2% and 32% (docs/results.md, Table 2).
TEST_P(PositionSmoothingTest, Fig10OneParameterSetHalvesTheInteriorAtEveryDensity) {
    constexpr std::uint64_t kSeed = 3;
    const double shared =
        estimate_spacing(make(SceneCase{"wedge", -1.0, 0.05, kSeed}).cloud, SpacingParams{})
            .spacing;
    std::printf("Fig. 10 shared spacing (5%% cloud, seed %d): %.4f m\n", static_cast<int>(kSeed),
                shared);
    ASSERT_GT(shared, 2.1);  // nominal 0.5 m / sqrt(0.05) = 2.236 m
    ASSERT_LT(shared, 2.5);
    RefineParams params;
    params.spacing.spacing = shared;
    for (const double keep : {1.0, 0.2, 0.05}) {
        const SceneCase c{"wedge", -1.0, keep, kSeed};
        SCOPED_TRACE(describe(c));
        const SyntheticScene scene = make(c);
        PointCloud cloud = scene.cloud;
        Backend& backend = this->backend();
        const SmoothingReport report =
            refine_point_cloud(cloud, params, backend, RefineSteps::smoothing_only()).smoothing;
        EXPECT_FALSE(report.spacing_estimated);
        EXPECT_DOUBLE_EQ(report.spacing, shared);
        expect_interior_halved(describe(c) + ", shared s", scene, cloud);

        SceneCase clean_case = c;
        clean_case.noise_spacings = 0.0;
        const SyntheticScene clean = make(clean_case);
        ASSERT_EQ(clean.cloud.size(), scene.cloud.size());
        // The wedge's ridge runs along y at x = 31 (62 m wide).
        const RidgeBand r = ridge_band(scene, clean.cloud, cloud, false, 31.0, 2.0 * shared);
        std::printf("%s, shared s: near-ridge mean %.4f -> %.4f m over %zu points\n",
                    describe(c).c_str(), r.before, r.after, r.count);
        ASSERT_GT(r.count, 50u);
        EXPECT_LE(r.after, r.before);
    }
}

// Points within two spacings of a ridge (by their noise-free position): their mean distance to
// the true surface does not grow, so smoothing does not round the ridge.
TEST_P(PositionSmoothingTest, RidgePointsDoNotMoveAwayFromTheSurface) {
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
        Backend& backend = this->backend();
        refine_point_cloud(cloud, RefineParams{}, backend, RefineSteps::smoothing_only());
        const RidgeBand r = ridge_band(scene, clean.cloud, cloud, c.ridge_along_x, c.ridge,
                                       2.0 * scene.nominal_spacing);
        ASSERT_GT(r.count, 50u);
        std::printf("%s: near-ridge mean %.4f -> %.4f m over %zu points\n",
                    describe(c.scene).c_str(), r.before, r.after, r.count);
        EXPECT_LE(r.after, r.before);
    }
}

// A clean plane and a clean gable are fixed points: nothing moves off the surface.
TEST_P(PositionSmoothingTest, CleanSurfacesStayOnTheSurface) {
    for (const char* name : {"plane", "gable"}) {
        SCOPED_TRACE(name);
        SceneOptions options;
        options.noise_sigma = 0.0;
        const SyntheticScene scene = make_scene(name, options);
        PointCloud cloud = scene.cloud;
        Backend& backend = this->backend();
        const SmoothingReport report =
            refine_point_cloud(cloud, RefineParams{}, backend, RefineSteps::smoothing_only())
                .smoothing;
        const SceneMetrics m = evaluate_scene(*scene.truth, cloud, scene.nominal_spacing);
        EXPECT_LT(m.interior_mean, tolerance(1e-9));
        EXPECT_GT(report.boundary_points, 0u);
    }
}

INSTANTIATE_BACKEND_TESTS(PositionSmoothingTest);

}  // namespace
}  // namespace lidar_refine
