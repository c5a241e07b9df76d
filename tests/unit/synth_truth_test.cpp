// Analytic truth of the synthetic scenes: distances to faces, ridges, edges and hole rims,
// footprints and outlines, checked against hand-derived values and a dense-sampling oracle.
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "lidar_refine/error.hpp"
#include "neighbours/neighbours.hpp"
#include "synth/roof_geometry.hpp"
#include "synth/roof_shapes.hpp"
#include "synth/sampling.hpp"
#include "synth/scene_truth.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

const double kTan30 = std::tan(kPi / 6.0);

SceneOptions clean() {
    SceneOptions options;
    options.noise_sigma = 0.0;
    return options;
}

TEST(SynthTruthTest, SquareHoleTruthByHand) {
    const SyntheticScene scene = make_scene("square-hole", clean());
    const SceneTruth& truth = *scene.truth;
    // Roof [0, 20]^2 at z = 10; hole of radius 5 around (10, 10).
    EXPECT_FALSE(truth.inside_footprint({10.0, 10.0, 10.0}));
    EXPECT_TRUE(truth.inside_footprint({2.0, 2.0, 10.0}));
    EXPECT_NEAR(truth.distance_to_outline({10.0, 10.0, 10.0}), 5.0, 1e-12);
    EXPECT_NEAR(truth.distance_to_outline({0.0, 5.0, 10.0}), 0.0, 1e-12);  // on the edge
    // 1 m inside the edge x = 0; the hole rim is sqrt(9^2 + 5^2) - 5 = 5.3 m away.
    EXPECT_NEAR(truth.distance_to_outline({1.0, 5.0, 10.0}), 1.0, 1e-12);
    EXPECT_NEAR(truth.distance_to_outline({10.0, 13.0, 10.0}), 2.0, 1e-12);  // inside the hole
    // Over the hole centre the nearest surface point is on the rim: sqrt(5^2 + 3^2).
    EXPECT_NEAR(truth.distance_to_surface({10.0, 10.0, 13.0}), std::sqrt(34.0), 1e-9);
    // Beyond the edge x = 0: 3 m out and 4 m up, so 5 m to the edge line.
    EXPECT_NEAR(truth.distance_to_surface({-3.0, 5.0, 14.0}), 5.0, 1e-12);
    EXPECT_NEAR(truth.distance_to_surface({4.0, 4.0, 10.25}), 0.25, 1e-12);
    // No sample lies in the hole: 21 x 21 lattice points minus those with |p - c| < 5.
    for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
        const Eigen::Vector3d w = scene.cloud.world(i);
        EXPECT_GE((w.head<2>() - Eigen::Vector2d(10.0, 10.0)).norm(), 5.0);
    }
    EXPECT_EQ(scene.cloud.size(), 41u * 41u - 305u);  // 305 lattice points with i^2+j^2 < 100
}

TEST(SynthTruthTest, GableTruthByHand) {
    const SyntheticScene scene = make_scene("gable", clean());
    const SceneTruth& truth = *scene.truth;
    // Ridge along x at y = 6, z = 10 + 6 tan 30; south face z = 10 + y tan 30.
    const double ridge_z = 10.0 + 6.0 * kTan30;
    const Eigen::Vector3d south_normal(0.0, -0.5, std::sqrt(3.0) / 2.0);
    EXPECT_LT((truth.surface_normal({5.0, 2.0, 12.0}) - south_normal).norm(), 1e-12);
    // 1 m straight above the face is cos 30 deg from it.
    EXPECT_NEAR(truth.distance_to_surface({5.0, 3.0, 10.0 + 3.0 * kTan30 + 1.0}),
                std::sqrt(3.0) / 2.0, 1e-12);
    // Above the ridge both feet fall off their faces: the ridge line is nearest.
    EXPECT_NEAR(truth.distance_to_surface({5.0, 6.0, ridge_z + 2.0}), 2.0, 1e-12);
    // The ridge is no outline.
    EXPECT_NEAR(truth.distance_to_outline({5.0, 6.0, ridge_z}), 5.0, 1e-12);
    const auto outline = truth.sample_outline(0.5);
    EXPECT_EQ(outline.size(), 40u + 24u + 40u + 24u);  // perimeter 64 m in 0.5 m steps
    // Eaves at 10 m; the gable ends rise to the ridge.
    for (const auto& p : outline) {
        EXPECT_NEAR(p.z(), 10.0 + (6.0 - std::abs(p.y() - 6.0)) * kTan30, 1e-12);
    }
}

TEST(SynthTruthTest, HoleOnSlopedFaceUsesTheArc) {
    using namespace synth;
    Roof roof = make_gable_roof({0.0, 0.0}, {20.0, 12.0}, 10.0, 30.0, true);
    roof.holes.push_back(Circle{{5.0, 3.0}, 1.0});
    const Plane& south = roof.faces.front().plane;
    // From the hole centre on the plane, the rim point at angle t is
    // sqrt(1 + sin^2 t tan^2 30) away: nearest at t = 0, distance 1.
    const Eigen::Vector3d centre = south.lift({5.0, 3.0});
    EXPECT_NEAR(roof_surface_distance(roof, centre), 1.0, 1e-12);
    // Half a metre along the normal adds in quadrature.
    EXPECT_NEAR(roof_surface_distance(roof, centre + 0.5 * south.normal()), std::sqrt(1.25), 1e-12);
    EXPECT_FALSE(roof_contains(roof, {5.0, 3.0}));
    EXPECT_TRUE(roof_contains(roof, {6.0, 3.0}));  // the rim belongs to the roof
}

TEST(SynthTruthTest, SurfaceDistanceMatchesDenseSamples) {
    // Oracle: the distance to the nearest of the truth's own surface samples (step 0.02 m)
    // overestimates the exact distance by at most about one step. The gable carries a hole
    // across its ridge and one near an eave, so face borders, ridge and arcs all take part.
    using namespace synth;
    Roof roof = make_gable_roof({0.0, 0.0}, {20.0, 12.0}, 10.0, 30.0, true);
    roof.holes.push_back(Circle{{10.0, 6.0}, 1.5});
    roof.holes.push_back(Circle{{4.0, 2.0}, 1.0});
    const RoofSceneTruth truth({roof});
    constexpr double kStep = 0.02;
    const auto samples = truth.sample_surface(kStep);
    const PointIndex index(samples, SearchSpace::k3d);
    Rng rng(7, 1);
    std::vector<Neighbour> found;
    for (int k = 0; k < 400; ++k) {
        // Queries around the hole over the ridge and the whole roof, 2 m beyond its edges.
        const Eigen::Vector3d q =
            k < 200 ? Eigen::Vector3d(rng.uniform(8.0, 12.0), rng.uniform(4.0, 8.0),
                                      rng.uniform(12.0, 15.0))
                    : Eigen::Vector3d(rng.uniform(-2.0, 22.0), rng.uniform(-2.0, 14.0),
                                      rng.uniform(8.0, 16.0));
        index.knn_search(q, 1, found);
        const double dense = std::sqrt(found[0].distance_sq);
        const double exact = truth.distance_to_surface(q);
        EXPECT_LE(exact, dense + 1e-12) << "query " << k;
        EXPECT_GE(exact, dense - kStep) << "query " << k;
    }
}

TEST(SynthTruthTest, HoleRimDistanceForManyCircles) {
    // From a point h above a hole's centre on a flat roof, every rim point is sqrt(r^2 + h^2)
    // away. Centres and radii that are not round numbers put computed rim points on either
    // side of the circle by rounding; the rim must count as the roof's border all the same.
    using namespace synth;
    for (int k = 0; k < 200; ++k) {
        Roof roof = make_flat_roof(rectangle({0.0, 0.0}, {20.0, 20.0}), 5.0);
        const Eigen::Vector2d centre(3.0 + 0.0731 * k, 17.0 - 0.0617 * k);
        const double radius = 0.5 + 0.00913 * k;
        roof.holes.push_back(Circle{centre, radius});
        const Eigen::Vector3d above(centre.x(), centre.y(), 5.0 + 0.3);
        EXPECT_NEAR(roof_surface_distance(roof, above), std::hypot(radius, 0.3), 1e-9)
            << "hole " << k;
    }
}

TEST(SynthTruthTest, RandomHolesAreKnownToTheTruth) {
    SceneOptions options = clean();
    const SyntheticScene full = make_scene("plane", options);
    options.holes = 4;
    const SyntheticScene holed = make_scene("plane", options);
    // Footprint area by counting a 0.05 m raster: 400 m^2 minus four disks of radius in
    // [s, 3 s] = [0.5, 1.5] m, so between 4 pi 0.25 and 4 pi 2.25 m^2 are lost.
    double lost = 0.0;
    for (double x = 0.025; x < 20.0; x += 0.05) {
        for (double y = 0.025; y < 20.0; y += 0.05) {
            if (!holed.truth->inside_footprint({x, y, 10.0})) lost += 0.0025;
        }
    }
    EXPECT_GT(lost, 4.0 * kPi * 0.25 * 0.95);
    EXPECT_LT(lost, 4.0 * kPi * 2.25 * 1.05);
    // Points go with the footprint: about `lost` m^2 times 4 per m^2.
    const double missing = static_cast<double>(full.cloud.size() - holed.cloud.size());
    EXPECT_NEAR(missing, 4.0 * lost, 0.25 * 4.0 * lost + 4.0);
    const SceneMetrics m = evaluate_scene(*holed.truth, holed.cloud, 0.75);
    EXPECT_EQ(m.outside_fraction, 0.0);
    EXPECT_LT(m.uncovered_fraction, 1e-3);
    // Each hole circle adds to the outline: more than the 80 m perimeter in 0.5 m steps.
    EXPECT_GT(holed.truth->sample_outline(0.5).size(), 160u + 4u * 6u);
}

TEST(SynthTruthTest, TooManyHolesIsAnError) {
    SceneOptions options = clean();
    options.holes = 1000;
    EXPECT_THROW(make_scene("plane", options), InvalidParameter);
}

}  // namespace
}  // namespace lidar_refine
