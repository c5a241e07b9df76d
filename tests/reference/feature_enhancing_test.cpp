// Feature enhancing (algorithm.md 3.3, paper section 5.3): with gamma_e = gamma / 2 the sampling
// near the ridge and the rims of a gable roof becomes denser, and stays as it was elsewhere.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"
#include "support/backend_params.hpp"
#include "support/reference_fixtures.hpp"
#include "support/upsampling_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

// The gable scene: 20 x 12 m, ridge along x at y = 6, outline the rectangle; s = 0.5 m.
constexpr double kRidgeY = 6.0;
constexpr double kBand = 2.0;  // "within two spacings", in spacings

struct Bands {
    double ridge = 0.0;  // points within the band of the ridge (and not of a rim), per m^2
    double rims = 0.0;   // points within the band of the outline, per m^2
    double far = 0.0;    // the rest of the roof, per m^2
    std::size_t far_count = 0;
};

class FeatureEnhance : public testing::BackendTest {};

// Band areas in closed form (x-y): the rim band is the rectangle minus its inset by b; the
// ridge band is 2b wide across the inset.
Bands measure(const PointCloud& cloud, std::size_t count, const SceneTruth& truth, double s) {
    const double b = kBand * s;
    const double rim_area = 20.0 * 12.0 - (20.0 - 2 * b) * (12.0 - 2 * b);
    const double ridge_area = (20.0 - 2 * b) * 2 * b;
    const double far_area = 20.0 * 12.0 - rim_area - ridge_area;
    Bands out;
    std::size_t ridge = 0, rims = 0;
    for (std::size_t i = 0; i < count; ++i) {
        const Eigen::Vector3d w = cloud.world(i);
        if (truth.distance_to_outline(w) < b) {
            ++rims;
        } else if (std::abs(w.y() - kRidgeY) < b) {
            ++ridge;
        } else {
            ++out.far_count;
        }
    }
    out.ridge = static_cast<double>(ridge) / ridge_area;
    out.rims = static_cast<double>(rims) / rim_area;
    out.far = static_cast<double>(out.far_count) / far_area;
    return out;
}

TEST_P(FeatureEnhance, RidgeAndRimsBecomeDenserAndTheRestStays) {
    SyntheticScene scene = make_scene("gable", SceneOptions{});
    const double s = scene.nominal_spacing;
    PointCloud& cloud = scene.cloud;
    const RefineReport report = testing::refine_with(cloud, s, RefineSteps{}, {}, &backend());
    ASSERT_DOUBLE_EQ(report.params.enhance.gamma_enhance, report.params.upsampling.gamma / 2.0);
    ASSERT_TRUE(report.enhanced);
    EXPECT_GT(report.enhancing.interior_features, 0u);
    EXPECT_EQ(report.output_points - report.upsampled_points,
              report.enhancing.interior.inserted + report.enhancing.boundary.inserted);

    const Bands before = measure(cloud, report.upsampled_points, *scene.truth, s);
    const Bands after = measure(cloud, cloud.size(), *scene.truth, s);
    EXPECT_GE(after.ridge, 1.5 * after.far) << "before: " << before.ridge / before.far;
    EXPECT_GE(after.rims, 1.5 * after.far) << "before: " << before.rims / before.far;
    // Away from features the enhancing step inserts nothing.
    EXPECT_EQ(after.far_count, before.far_count);
    // New points lie on the surface as well as the smoothed points around the ridge do.
    double worst_original = 0.0;
    for (std::size_t i = 0; i < report.input_points; ++i) {
        worst_original = std::max(worst_original, scene.truth->distance_to_surface(cloud.world(i)));
    }
    for (std::size_t i = report.upsampled_points; i < cloud.size(); ++i) {
        EXPECT_EQ(cloud.labels[i], PointLabel::kInsertedFeature);
        EXPECT_NEAR(cloud.normals[i].norm(), 1.0, tolerance(1e-9));
        EXPECT_LE(scene.truth->distance_to_surface(cloud.world(i)), worst_original + 0.01 * s);
    }
}

// A flat roof has no normal discontinuity: the enhancing step only works along the outline.
TEST_P(FeatureEnhance, FlatRoofGainsPointsOnlyNearTheOutline) {
    SyntheticScene scene = make_scene("plane", SceneOptions{});
    const double s = scene.nominal_spacing;
    const RefineReport report = testing::refine_with(scene.cloud, s, RefineSteps{}, {}, &backend());
    EXPECT_GT(report.output_points, report.upsampled_points);
    for (std::size_t i = report.upsampled_points; i < scene.cloud.size(); ++i) {
        const Eigen::Vector3d w = scene.cloud.world(i);
        EXPECT_LT(scene.truth->distance_to_outline(w), kBand * s) << testing::describe_point(w);
    }
}

// Boundary points are the position-discontinuous features: every one of them is a feature
// point, and boundary enhancing inserts along the outline, on it. (Interior enhancing, which
// runs first as in the paper, has already filled much of the band inside the rim.)
TEST_P(FeatureEnhance, BoundaryEnhancingInsertsOnTheOutline) {
    SyntheticScene scene = make_scene("plane", SceneOptions{});
    const double s = scene.nominal_spacing;
    // The grid's outermost samples lie on the outline: the outline push (algorithm.md 2.7),
    // which assumes the edge lies beyond them as in a scan, is off.
    const RefineReport report = testing::refine_with(
        scene.cloud, s, RefineSteps{}, [](RefineParams& p) { p.boundary_push.fraction = 0.0; },
        &backend());
    EXPECT_EQ(report.enhancing.boundary_features,
              report.smoothing.boundary_points + report.boundary_upsampling.inserted);
    EXPECT_GT(report.enhancing.boundary.inserted, 20u);
    const std::size_t first = report.upsampled_points + report.enhancing.interior.inserted;
    ASSERT_EQ(first + report.enhancing.boundary.inserted, scene.cloud.size());
    // As close to the outline as the (smoothed, corner-rounding) boundary points they refine.
    double worst_boundary = 0.0;
    for (std::size_t i = 0; i < report.upsampled_points; ++i) {
        if (!is_boundary(scene.cloud.labels[i])) continue;
        worst_boundary =
            std::max(worst_boundary, scene.truth->distance_to_outline(scene.cloud.world(i)));
    }
    EXPECT_LT(worst_boundary, 0.25 * s);
    for (std::size_t i = first; i < scene.cloud.size(); ++i) {
        const Eigen::Vector3d w = scene.cloud.world(i);
        EXPECT_LE(scene.truth->distance_to_outline(w), worst_boundary + 0.01 * s)
            << testing::describe_point(w);
        EXPECT_EQ(scene.cloud.labels[i], PointLabel::kInsertedFeature);
    }
}

// Aerial scan lines (25 pts/m^2, s = 0.2 m), noise 0.25 s, two holes: the conditions under
// which smoothed normals stray enough to open gaps anywhere.
SyntheticScene scan_line_scene(const std::string& name, int seed) {
    return make_scene(name, aerial_scan_options(static_cast<std::uint64_t>(seed)));
}

// Where enhancing is meant to work: within 2 s (x-y) of a ridge or step, or 1.4 s of the
// outline.
bool near_feature(const SceneTruth& truth, const Eigen::Vector3d& world, double s) {
    return truth.distance_to_feature(world) < kBand * s ||
           truth.distance_to_outline(world) < 1.4 * s;
}

// On noisy scan lines the points enhancing inserts stay at ridges, steps and rims: the planes
// around a feature point must confirm what its normals suggest.
TEST_P(FeatureEnhance, InsertedPointsStayAtFeaturesOnNoisyScanLines) {
    for (const char* name : {"hip", "l-shape"}) {
        for (int seed = 1; seed <= 3; ++seed) {
            SyntheticScene scene = scan_line_scene(name, seed);
            const double s = scene.nominal_spacing;
            const RefineReport report = refine_point_cloud(scene.cloud, RefineParams{}, backend());
            ASSERT_TRUE(report.enhanced);
            std::size_t inserted = 0, near = 0;
            for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
                if (scene.cloud.labels[i] != PointLabel::kInsertedFeature) continue;
                ++inserted;
                if (near_feature(*scene.truth, scene.cloud.world(i), s)) ++near;
            }
            ASSERT_GT(inserted, 0u) << name << " seed " << seed;
            EXPECT_GE(static_cast<double>(near), 0.85 * static_cast<double>(inserted))
                << name << " seed " << seed << ": " << near << " of " << inserted;
        }
    }
}

// Enhancing places its points on the fitted faces, on their own side of the crease: the
// points within 2 s of the hip roof's ridge and hips end no farther from the true surface, on
// average, than after up-sampling.
TEST_P(FeatureEnhance, RidgeStaysAsCloseToTheSurfaceOnNoisyScanLines) {
    for (int seed = 1; seed <= 3; ++seed) {
        SyntheticScene scene = scan_line_scene("hip", seed);
        const double s = scene.nominal_spacing;
        const RefineReport report = refine_point_cloud(scene.cloud, RefineParams{}, backend());
        ASSERT_TRUE(report.enhanced);
        double before = 0.0, after = 0.0;
        std::size_t before_count = 0, after_count = 0;
        for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
            const Eigen::Vector3d w = scene.cloud.world(i);
            if (!(scene.truth->distance_to_feature(w) < kBand * s)) continue;
            const double error = scene.truth->distance_to_surface(w);
            after += error;
            ++after_count;
            if (scene.cloud.labels[i] == PointLabel::kInsertedFeature) continue;
            before += error;
            ++before_count;
        }
        ASSERT_GT(after_count, before_count) << "seed " << seed;
        EXPECT_LE(after / static_cast<double>(after_count),
                  before / static_cast<double>(before_count))
            << "seed " << seed;
    }
}

TEST_P(FeatureEnhance, RejectsGammaEnhanceNotBelowGamma) {
    SyntheticScene scene = make_scene("plane", SceneOptions{});
    PointCloud& cloud = scene.cloud;
    RefineParams params;
    params.spacing.spacing = scene.nominal_spacing;
    Backend& backend = this->backend();
    std::vector<Eigen::Vector3d> directions;
    refine_point_cloud(cloud, params, backend, RefineSteps::smoothing_only(), {}, &directions);
    RefineParams resolved = params.resolve(scene.nominal_spacing);
    resolved.enhance.gamma_enhance = resolved.upsampling.gamma;
    try {
        enhance_features(cloud, directions, resolved.upsampling, resolved.enhance, backend);
        FAIL() << "expected InvalidParameter";
    } catch (const InvalidParameter& e) {
        EXPECT_NE(std::string(e.what()).find("enhance.gamma_enhance"), std::string::npos);
    }
    resolved.enhance.gamma_enhance = 0.0;
    EXPECT_THROW(
        enhance_features(cloud, directions, resolved.upsampling, resolved.enhance, backend),
        InvalidParameter);
}

INSTANTIATE_BACKEND_TESTS(FeatureEnhance);

}  // namespace
}  // namespace lidar_refine
