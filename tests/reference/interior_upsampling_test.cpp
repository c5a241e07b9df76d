// Interior gap filling (algorithm.md 3.1, paper section 5.1, Fig. 8): gaps are filled, holes whose
// rim is a boundary are kept, and a non-uniform sampling ends near the target spacing gamma.

#include <gtest/gtest.h>

#include <cmath>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/refine.hpp"
#include "neighbours/neighbours.hpp"
#include "support/backend_params.hpp"
#include "support/reference_fixtures.hpp"
#include "support/upsampling_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

constexpr double kSpacing = 0.5;
constexpr int kGrid = 41;  // 20 m x 20 m, nodes every 0.5 m
const Eigen::Vector3d kCentre(10.0, 10.0, 0.0);

RefineSteps smooth_and_upsample() {
    RefineSteps steps;
    steps.enhance = false;
    return steps;
}

PointCloud plane_with_hole(double radius) {
    return testing::grid_cloud(kGrid, kGrid, kSpacing, {}, [&](double x, double y) {
        return (Eigen::Vector2d(x, y) - kCentre.head<2>()).norm() > radius + 1e-9;
    });
}

std::vector<Eigen::Vector3d> plane_samples(double step) {
    std::vector<Eigen::Vector3d> out;
    const int n = static_cast<int>(std::round(20.0 / step));
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) out.emplace_back(i * step, j * step, 0.0);
    }
    return out;
}

// A hole of radius one spacing takes out the node at its centre and its four axis neighbours:
// the centre is then sqrt(2) s from the nearest point, farther than gamma = s, but every rim
// point still sees neighbours all around within the boundary radius 2 s, so nothing is flagged.
TEST(GapsVersusHoles, SmallHoleIsFilledOnThePlane) {
    PointCloud cloud = plane_with_hole(kSpacing);
    ASSERT_EQ(cloud.size(), static_cast<std::size_t>(kGrid * kGrid - 5));
    ASSERT_GT(testing::largest_gap_to({kCentre}, cloud.positions), 1.4 * kSpacing);
    const RefineReport report = testing::refine_with(cloud, kSpacing, smooth_and_upsample());
    for (std::size_t i = 0; i < report.input_points; ++i) {
        if ((cloud.positions[i] - kCentre).norm() < 3.0 * kSpacing) {
            ASSERT_FALSE(is_boundary(cloud.labels[i]))
                << testing::describe_point(cloud.positions[i]);
        }
    }
    EXPECT_GT(report.interior_upsampling.inserted, 0u);
    std::size_t near_hole = 0;
    for (std::size_t i = report.input_points; i < cloud.size(); ++i) {
        SCOPED_TRACE(testing::describe_point(cloud.positions[i]));
        EXPECT_LT(std::abs(cloud.positions[i].z()), 1e-9);
        if ((cloud.positions[i] - kCentre).norm() < 3.0 * kSpacing) {
            EXPECT_EQ(cloud.labels[i], PointLabel::kInsertedInterior);
            ++near_hole;
        } else {
            // Along the outline, where boundary smoothing moved points by a little, gaps of
            // just over gamma open too.
            EXPECT_TRUE(cloud.labels[i] == PointLabel::kInsertedInterior ||
                        cloud.labels[i] == PointLabel::kInsertedBoundary);
        }
    }
    EXPECT_GE(near_hole, 4u);
    const double gamma = report.params.upsampling.gamma;
    EXPECT_DOUBLE_EQ(gamma, kSpacing);
    EXPECT_LE(testing::largest_gap_to(plane_samples(kSpacing / 4.0), cloud.positions),
              gamma + 1e-9);
}

// A hole of radius three spacings has its rim flagged boundary; interior gap filling never
// crosses a boundary point (nothing lies beyond it to act as end point), so the hole stays.
TEST(GapsVersusHoles, LargeHoleIsPreserved) {
    const double radius = 3.0 * kSpacing;
    PointCloud cloud = plane_with_hole(radius);
    // Grid samples on the outline: the outline push is off (see Fig8Test).
    const RefineReport report =
        testing::refine_with(cloud, kSpacing, smooth_and_upsample(),
                             [](RefineParams& p) { p.boundary_push.fraction = 0.0; });
    std::size_t rim_flagged = 0;
    for (std::size_t i = 0; i < report.input_points; ++i) {
        if ((cloud.positions[i] - kCentre).norm() < radius + 0.75 * kSpacing) {
            rim_flagged += is_boundary(cloud.labels[i]) ? 1 : 0;
        }
    }
    EXPECT_GE(rim_flagged, 12u);  // the rim of a radius-3 hole holds about 20 nodes
    EXPECT_GT(report.interior_upsampling.inserted + report.boundary_upsampling.inserted, 0u);
    const double last = (kGrid - 1) * kSpacing;
    for (std::size_t i = report.input_points; i < cloud.size(); ++i) {
        const Eigen::Vector3d& p = cloud.positions[i];
        SCOPED_TRACE(testing::describe_point(p));
        EXPECT_GE((p - kCentre).head<2>().norm(), radius - 0.25 * kSpacing);
        EXPECT_GE(std::min(p.x(), p.y()), -0.25 * kSpacing);
        EXPECT_LE(std::max(p.x(), p.y()), last + 0.25 * kSpacing);
        EXPECT_LT(std::abs(p.z()), 1e-9);
    }
}

// Paper Fig. 8 on the nonuniform-plane scene: 30 x 20 m, hole of radius 4 m, local spacing
// h(x) = s 2^(0.5 - x / 30) from 1.41 s (west) to 0.71 s (east), noise-free lattice.
class Fig8Test : public ::testing::TestWithParam<double> {};

double local_spacing(double x, double s) { return s * std::pow(2.0, 0.5 - x / 30.0); }

TEST_P(Fig8Test, EndsNearGammaAndKeepsBoundaries) {
    const double factor = GetParam();
    SyntheticScene scene = make_scene("nonuniform-plane", SceneOptions{});
    const double s = scene.nominal_spacing;
    PointCloud& cloud = scene.cloud;
    const std::vector<double> before = testing::nearest_neighbour_distances(cloud.positions);
    // The grid's outermost samples lie on the outline, so the outline push (which assumes the
    // edge lies in the gap beyond them, as in a scan) is off: this checks the filling alone.
    const RefineReport report =
        testing::refine_with(cloud, s, smooth_and_upsample(), [&](RefineParams& p) {
            p.upsampling.gamma = factor * s;
            p.boundary_push.fraction = 0.0;
        });
    const double gamma = factor * s;
    const std::vector<double> after = testing::nearest_neighbour_distances(cloud.positions);

    EXPECT_LE(testing::quantile(after, 0.95), 1.1 * gamma);
    const SceneTruth& truth = *scene.truth;
    for (std::size_t i = report.input_points; i < cloud.size(); ++i) {
        const Eigen::Vector3d w = cloud.world(i);
        SCOPED_TRACE(testing::describe_point(w));
        // Inner and outer boundaries are preserved.
        if (!truth.inside_footprint(w)) {
            EXPECT_LE(truth.distance_to_outline(w), 0.25 * s);
        }
        // Regions already denser than gamma (with the 10% margin of the spacing bound), away
        // from the outline whose own sampling is irregular, receive no points.
        if (truth.distance_to_outline(w) >= 2.0 * s) {
            EXPECT_GT(local_spacing(w.x(), s), 0.9 * gamma);
        }
    }
    const double cv_before = testing::coefficient_of_variation(before);
    const double cv_after = testing::coefficient_of_variation(after);
    if (local_spacing(0.0, s) > gamma) {
        EXPECT_GT(report.interior_upsampling.inserted, 100u);
        EXPECT_LT(cv_after, cv_before - 0.02);
    } else {
        // gamma = 2 s: the sparsest sampling (1.41 s) is already denser than gamma, so nothing
        // is inserted away from the outline and the spacing statistics stay where they were.
        EXPECT_LE(cv_after, cv_before + 0.005);
    }
}

INSTANTIATE_TEST_SUITE_P(PaperGammas, Fig8Test, ::testing::Values(2.0, 1.3, 1.0));

// Attribute policy: an inserted point carries the source record (and class) of the original
// point nearest to it, so a LAS writer copies that point's intensity, GPS time and flags.
TEST(UpsampleInterior, InsertedPointsCarryTheNearestOriginalsRecord) {
    const std::string path = ::testing::TempDir() + "upsampling_attributes.las";
    write_point_cloud(path, make_scene("gable", SceneOptions{}).cloud);
    PointCloud cloud = read_point_cloud(path);
    ASSERT_TRUE(cloud.records);
    const RefineReport report = testing::refine_with(cloud, kSpacing, RefineSteps{});
    ASSERT_GT(cloud.size(), report.input_points);
    const PointIndex originals(testing::positions_between(cloud, 0, cloud.original_count),
                               SearchSpace::k3d);
    std::vector<Neighbour> nearest;
    for (std::size_t i = report.input_points; i < cloud.size(); ++i) {
        originals.knn_search(cloud.positions[i], 1, nearest);
        const std::size_t j = nearest.front().index;
        ASSERT_EQ(cloud.source_index[i], cloud.source_index[j]) << i;
        ASSERT_EQ(cloud.classification[i], cloud.classification[j]) << i;
    }
    validate_point_cloud(cloud, "test");
}

TEST(UpsampleInterior, RejectsUnresolvedAndBadParameters) {
    PointCloud cloud = testing::grid_cloud(5, 5, kSpacing);
    cloud.normals.assign(cloud.size(), Eigen::Vector3d::UnitZ());
    cloud.labels.assign(cloud.size(), PointLabel::kInterior);
    UpsamplingParams params;  // gamma = 0: not resolved
    try {
        upsample_interior(cloud, params, *make_reference_backend());
        FAIL() << "expected InvalidParameter";
    } catch (const InvalidParameter& e) {
        EXPECT_NE(std::string(e.what()).find("upsampling.gamma = 0"), std::string::npos)
            << e.what();
    }
    params.gamma = 0.5;
    params.gamma_max = 0.4;
    EXPECT_THROW(upsample_interior(cloud, params, *make_reference_backend()), InvalidParameter);
    params.gamma_max = 1.0;
    params.min_separation = 1.0;
    EXPECT_THROW(upsample_interior(cloud, params, *make_reference_backend()), InvalidParameter);
    params.min_separation = 0.7;
    cloud.labels.clear();
    EXPECT_THROW(upsample_interior(cloud, params, *make_reference_backend()), InputError);
}

class WideReachTest : public testing::BackendTest {};

struct InsertedHeights {
    std::size_t inserted = 0;
    double mean_offset = 0.0;  ///< mean |z - 10| of the inserted points, metres
};

// A flat roof at z = 10 m in scan lines (25 points/m^2, s = 0.2 m) with noise 0.5 s: a slab
// about 2 gamma thick. Smoothing and up-sampling at the given reach and separation height.
InsertedHeights noisy_plane_insertions(Backend& backend, double reach_in_gamma, double height) {
    SceneOptions options;
    options.density = 25.0;
    options.sampling = Sampling::kScanlines;
    options.noise_sigma = 0.1;
    PointCloud cloud = make_scene("plane", options).cloud;
    RefineParams params;
    params.spacing.spacing = 0.2;
    params.upsampling.gamma_max = reach_in_gamma * 0.2;
    params.upsampling.separation_height = height;
    refine_point_cloud(cloud, params, backend, smooth_and_upsample());
    InsertedHeights out;
    for (std::size_t i = cloud.original_count; i < cloud.size(); ++i) {
        out.mean_offset += std::abs(cloud.world(i).z() - 10.0);
        ++out.inserted;
    }
    if (out.inserted > 0) out.mean_offset /= static_cast<double>(out.inserted);
    return out;
}

// A reach of 3 gamma bridges end points across the noisy slab; with a spherical separation
// test the inserted points then stack into layers (reference: 9,442 inserted at a mean 103 mm
// off the roof, against 4,847 at 24 mm with the default reach). Measured across the normal
// with a cylinder one gamma high each way, they keep to the roof as at the default reach
// (5,455 at 25 mm).
TEST_P(WideReachTest, ACylinderSeparationKeepsAWideReachOnANoisyRoof) {
    const InsertedHeights standard = noisy_plane_insertions(backend(), 2.0, 0.0);
    const InsertedHeights sphere = noisy_plane_insertions(backend(), 3.0, 0.0);
    const InsertedHeights cylinder = noisy_plane_insertions(backend(), 3.0, 1.0);
    ASSERT_GT(standard.inserted, 3000u);
    EXPECT_GT(sphere.mean_offset, 2.5 * standard.mean_offset);
    EXPECT_LE(cylinder.mean_offset, 1.15 * standard.mean_offset);
    EXPECT_LE(static_cast<double>(cylinder.inserted),
              1.25 * static_cast<double>(standard.inserted));
    EXPECT_GE(cylinder.inserted, standard.inserted);
}

INSTANTIATE_BACKEND_TESTS(WideReachTest);

}  // namespace
}  // namespace lidar_refine
