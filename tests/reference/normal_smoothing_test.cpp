// Normal smoothing (algorithm.md 2.1): noise drops, ridges stay sharp, the result is unit length.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/constants.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"
#include "support/backend_params.hpp"
#include "support/reference_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

Eigen::Vector3d up(const Eigen::Vector3d&) { return Eigen::Vector3d::UnitZ(); }

class NormalSmoothingTest : public testing::BackendTest {};

// Noise of 0.25 s (plane) and 0.5 s: PCA normals are 4.6 and 9.6 degrees off on average;
// eight passes bring them to 1.6 and 4.9 degrees (measured, seed 3).
TEST_P(NormalSmoothingTest, HalvesTheAngleErrorOnANoisyPlane) {
    for (const double noise : {0.25, 0.5}) {
        SceneOptions options;
        options.noise_sigma = noise * 0.5;
        options.seed = 3;
        SCOPED_TRACE("plane, noise " + std::to_string(noise) + " s, seed 3");
        SyntheticScene scene = make_scene("plane", options);
        const RefineParams p = RefineParams{}.resolve(scene.nominal_spacing);
        Backend& backend = this->backend();
        estimate_normals(scene.cloud, p.normals, backend);
        const double before = testing::mean_angle_deg(scene.cloud, up);
        smooth_normals(scene.cloud, p.normal_smoothing, backend);
        const double after = testing::mean_angle_deg(scene.cloud, up);
        std::printf("noise %.2f s: mean normal error %.2f -> %.2f degrees\n", noise, before, after);
        EXPECT_LE(after, 0.5 * before + (noise > 0.3 ? 0.1 : 0.0));
        for (const Eigen::Vector3d& n : scene.cloud.normals)
            EXPECT_NEAR(n.norm(), 1.0, tolerance(1e-12));
    }
}

// A 30-degree gable: points within one spacing of the ridge end with the normal of their own
// roof plane (decided by the noise-free position; a point exactly on the ridge may take either),
// so the ridge is not rounded. With plain PCA normals 15 of 78 such points stay over 10 degrees
// at noise 0.1 s (docs/decisions.md). At noise 0.1 s every such point passes; at 0.2 s a point
// whose noise reaches 2.5 sigma lies as close to the other plane as to its own, so 95% is asserted
// (measured 94-98% over 8 seeds before smoothing, 96-100% after).
TEST_P(NormalSmoothingTest, KeepsTheRidgeSharpOnANoisyGable) {
    struct Case {
        double noise;  // in spacings
        std::uint64_t seed;
        double required;  // fraction of near-ridge points within 10 degrees
    };
    for (const Case c :
         {Case{0.1, 3, 1.0}, Case{0.1, 7, 1.0}, Case{0.2, 3, 0.95}, Case{0.2, 7, 0.95}}) {
        const std::uint64_t seed = c.seed;
        SceneOptions options;
        options.noise_sigma = c.noise * 0.5;
        options.seed = seed;
        SCOPED_TRACE("gable, noise " + std::to_string(c.noise) + " s, seed " +
                     std::to_string(seed));
        SyntheticScene scene = make_scene("gable", options);
        options.noise_sigma = 0.0;
        const SyntheticScene clean = make_scene("gable", options);
        ASSERT_EQ(clean.cloud.size(), scene.cloud.size());
        const RefineParams p = RefineParams{}.resolve(scene.nominal_spacing);
        Backend& backend = this->backend();
        estimate_normals(scene.cloud, p.normals, backend);
        smooth_normals(scene.cloud, p.normal_smoothing, backend);

        const double s = scene.nominal_spacing;
        const Eigen::Vector3d south(0.0, -0.5, std::sqrt(0.75)), north(0.0, 0.5, std::sqrt(0.75));
        std::size_t near_ridge = 0, sharp = 0;
        double worst = 0.0;
        for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
            const Eigen::Vector3d w = clean.cloud.world(i);
            const double offset = w.y() - 6.0;  // ridge along x at y = 6
            if (std::abs(offset) > s || w.x() < s || w.x() > 20.0 - s) continue;
            ++near_ridge;
            const Eigen::Vector3d& n = scene.cloud.normals[i];
            const double cosine = std::abs(offset) < 1e-9 ? std::max(n.dot(south), n.dot(north))
                                                          : n.dot(offset < 0.0 ? south : north);
            const double angle = std::acos(std::min(1.0, cosine)) * 180.0 / kPi;
            worst = std::max(worst, angle);
            sharp += angle < 10.0 ? 1 : 0;
        }
        EXPECT_GT(near_ridge, 100u);
        EXPECT_GE(static_cast<double>(sharp), c.required * static_cast<double>(near_ridge));
        std::printf(
            "noise %.1f s, seed %u: %zu of %zu near-ridge normals within 10 degrees, "
            "worst %.1f\n",
            c.noise, static_cast<unsigned>(seed), sharp, near_ridge, worst);
    }
}

// Iterations 0 leaves the normals alone; a plane stays a plane.
TEST_P(NormalSmoothingTest, ExactPlaneIsAFixedPoint) {
    PointCloud cloud = testing::grid_cloud(12, 12, 0.5, [](double x, double) { return 0.5 * x; });
    const RefineParams p = RefineParams{}.resolve(0.5);
    Backend& backend = this->backend();
    estimate_normals(cloud, p.normals, backend);
    const std::vector<Eigen::Vector3d> before = cloud.normals;
    NormalSmoothingParams none = p.normal_smoothing;
    none.iterations = 0;
    smooth_normals(cloud, none, backend);
    EXPECT_EQ(cloud.normals, before);
    smooth_normals(cloud, p.normal_smoothing, backend);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        EXPECT_NEAR(cloud.normals[i].dot(before[i]), 1.0, tolerance(1e-12));
    }
}

TEST_P(NormalSmoothingTest, RejectsBadParametersAndMissingNormals) {
    PointCloud cloud = testing::grid_cloud(4, 4, 1.0);
    Backend& backend = this->backend();
    NormalSmoothingParams params = RefineParams{}.resolve(1.0).normal_smoothing;
    EXPECT_THROW(smooth_normals(cloud, params, backend), InputError);
    cloud.normals.assign(cloud.size(), Eigen::Vector3d::UnitZ());
    params.sigma_g_deg = 95.0;
    try {
        smooth_normals(cloud, params, backend);
        FAIL() << "sigma_g_deg 95 accepted";
    } catch (const InvalidParameter& e) {
        EXPECT_NE(std::string(e.what()).find("normal_smoothing.sigma_g_deg = 95"),
                  std::string::npos)
            << e.what();
    }
}

INSTANTIATE_BACKEND_TESTS(NormalSmoothingTest);

}  // namespace
}  // namespace lidar_refine
