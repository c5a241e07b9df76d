// Boundary detection (algorithm.md section 1, D5, and the robust minimum neighbourhood of
// docs/decisions.md) on grids whose boundary is known exactly, and on aerial scan-line data.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <tuple>

#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"
#include "support/backend_params.hpp"
#include "support/reference_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

constexpr double kSpacing = 0.5;

BoundaryDetection detect(PointCloud& cloud, const BoundaryParams& boundary, double s,
                         Backend& backend) {
    RefineParams params;
    params.boundary = boundary;
    const RefineParams resolved = params.resolve(s);
    estimate_normals(cloud, resolved.normals, backend);
    return detect_boundary(cloud, resolved.boundary, backend);
}

bool on_outer_ring(const Eigen::Vector3d& p, int n) {
    const double last = (n - 1) * kSpacing;
    return p.x() < 1e-9 || p.y() < 1e-9 || p.x() > last - 1e-9 || p.y() > last - 1e-9;
}

// The literal (0) and the robust (24) minimum neighbourhood, on every backend.
class BoundaryRuleTest : public ::testing::TestWithParam<std::tuple<int, testing::BackendKind>> {
  protected:
    BoundaryParams rule() const {
        BoundaryParams params;
        params.min_neighbours = std::get<0>(GetParam());
        return params;
    }
    Backend& backend() { return testing::backend_of(std::get<1>(GetParam()), reference_); }
    /// How far a gap may be off its exact value, radians: double, or the kernels' float32 (whose
    /// decisions keep a margin of LR_GAP_TIE_MARGIN = 1e-5 rad from theta_c).
    double angle_tolerance() const {
        return std::get<1>(GetParam()) == testing::BackendKind::kReference ? 1e-9 : 1e-5;
    }

  private:
    std::unique_ptr<Backend> reference_;
};

// An edge point of a grid sees neighbours in a half-plane only (gap 180 degrees); a point one
// row in already has the edge row on its outer side, so its largest gap is 45 or 90 degrees,
// not more than theta_c. Exactly the outer ring is flagged.
TEST_P(BoundaryRuleTest, GridSquareFlagsExactlyTheOuterRing) {
    constexpr int kN = 30;
    PointCloud cloud = testing::grid_cloud(kN, kN, kSpacing);
    const BoundaryDetection detection = detect(cloud, rule(), kSpacing, backend());
    std::size_t flagged = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        SCOPED_TRACE(i);
        EXPECT_EQ(is_boundary(cloud.labels[i]), on_outer_ring(cloud.positions[i], kN));
        EXPECT_EQ(detection.flags[i] != 0, is_boundary(cloud.labels[i]));
        flagged += detection.flags[i];
        // The reported statistic: pi on an edge, at most pi/2 inside, 3pi/2 at a corner.
        if (on_outer_ring(cloud.positions[i], kN)) {
            EXPECT_GE(detection.largest_gap[i], 3.14159265 - angle_tolerance());
        } else {
            EXPECT_LE(detection.largest_gap[i], 3.14159265 / 2 + angle_tolerance());
        }
    }
    EXPECT_EQ(flagged, 4u * (kN - 1));
}

// Around a circular hole of radius R a grid point at distance delta from the circle sees the
// hole under the angle 2 asin(R / (R + delta)); with the grid's discrete neighbours the points
// within about 0.75 spacings of the circle open a gap > 90 degrees and those farther than one
// spacing do not (neighbours beside them close it). So: outer ring and a one-spacing rim.
TEST_P(BoundaryRuleTest, SquareWithHoleFlagsOuterRingAndRimOnly) {
    constexpr int kN = 40;
    for (const double radius : {1.6, 2.5, 4.0}) {
        SCOPED_TRACE(radius);
        const Eigen::Vector2d centre(9.88, 9.82);
        PointCloud cloud = testing::grid_cloud(kN, kN, kSpacing, {}, [&](double x, double y) {
            return (Eigen::Vector2d(x, y) - centre).norm() >= radius;
        });
        detect(cloud, rule(), kSpacing, backend());
        std::size_t rim = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const Eigen::Vector3d& p = cloud.positions[i];
            const double delta = (p.head<2>() - centre).norm() - radius;
            const bool flagged = is_boundary(cloud.labels[i]);
            SCOPED_TRACE(testing::describe_point(p));
            if (on_outer_ring(p, kN)) {
                EXPECT_TRUE(flagged);
            } else if (delta < 0.7 * kSpacing) {
                EXPECT_TRUE(flagged) << "rim point not flagged, delta/s " << delta / kSpacing;
                ++rim;
            } else if (delta > kSpacing) {
                EXPECT_FALSE(flagged) << "interior point flagged, delta/s " << delta / kSpacing;
            }
        }
        // The band delta < 0.7 s holds about 0.7 * 2 pi R / s grid points: a closed ring.
        EXPECT_GE(static_cast<double>(rim), 0.5 * 2.0 * 3.14159 * radius / kSpacing);
    }
}

// Two blocks side by side, the right one 3 m higher, spacing 1 m, r = 4 m, h = 2 m. The lower
// block's last column (x = 9) has the higher block's first columns within r (3D distance
// sqrt(1 + 9) = 3.2 m): without the height filter they close its gap and hide the rim.
TEST_P(BoundaryRuleTest, HeightToleranceKeepsTheHigherBlockFromHidingTheLowerRim) {
    constexpr int kNx = 20, kNy = 12;
    const auto height = [](double x, double) { return x >= 10.0 ? 3.0 : 0.0; };
    BoundaryParams params = rule();
    params.radius = 4.0;
    params.height_tolerance = 2.0;
    PointCloud cloud = testing::grid_cloud(kNx, kNy, 1.0, height);
    detect(cloud, params, 1.0, backend());
    auto flagged_at = [&](const PointCloud& c, double x, double y) {
        for (std::size_t i = 0; i < c.size(); ++i) {
            if (c.positions[i].x() == x && c.positions[i].y() == y) return is_boundary(c.labels[i]);
        }
        ADD_FAILURE() << "no point at " << x << ", " << y;
        return false;
    };
    for (int j = 1; j < kNy - 1; ++j) {
        SCOPED_TRACE(j);
        const double y = j;
        EXPECT_TRUE(flagged_at(cloud, 9.0, y)) << "lower block rim";
        EXPECT_TRUE(flagged_at(cloud, 10.0, y)) << "higher block rim";
        EXPECT_FALSE(flagged_at(cloud, 5.0, y));
        EXPECT_FALSE(flagged_at(cloud, 8.0, y));
        EXPECT_FALSE(flagged_at(cloud, 11.0, y));
        EXPECT_FALSE(flagged_at(cloud, 15.0, y));
    }
    // Without the filter (h larger than the step) the step's rims disappear.
    params.height_tolerance = 10.0;
    PointCloud unfiltered = testing::grid_cloud(kNx, kNy, 1.0, height);
    detect(unfiltered, params, 1.0, backend());
    for (int j = 2; j < kNy - 2; ++j) {
        EXPECT_FALSE(flagged_at(unfiltered, 9.0, j));
        EXPECT_FALSE(flagged_at(unfiltered, 10.0, j));
    }
    // Roof blocks see the same step.
    RefineParams resolved_params;
    resolved_params.boundary.radius = 4.0;
    resolved_params.boundary.height_tolerance = 2.0;
    EXPECT_EQ(compute_roof_blocks(cloud, resolved_params.resolve(1.0).boundary), 2u);
}

// D5: a point with fewer than 3 neighbours left is a boundary point, whatever its gaps.
TEST_P(BoundaryRuleTest, IsolatedPointsAreBoundary) {
    PointCloud cloud = testing::grid_cloud(10, 10, kSpacing);
    for (const double x : {20.0, 40.0}) {
        cloud.positions.emplace_back(x, 0.0, 0.0);
        cloud.positions.emplace_back(x + kSpacing, 0.0, 0.0);
    }
    cloud.original_count = cloud.size();
    const BoundaryDetection detection = detect(cloud, rule(), kSpacing, backend());
    for (std::size_t i = cloud.size() - 4; i < cloud.size(); ++i) {
        EXPECT_TRUE(is_boundary(cloud.labels[i]));
        EXPECT_EQ(detection.kept_count[i], 1);
        EXPECT_NEAR(detection.largest_gap[i], 2.0 * 3.14159265358979323846, angle_tolerance());
    }
}

struct ScanlineScores {
    double deep_labelled = 0.0;     // fraction of deep interior points labelled boundary
    double outline_coverage = 0.0;  // covered outline samples with a labelled point near
    std::size_t deep_points = 0;
};

// The paper's Fig. 3 building sampled in aerial scan lines (along-track spacing three times
// finer than across-track) with Gaussian noise of 0.25 s.
ScanlineScores score_scanline_detection(int min_neighbours, std::uint64_t seed) {
    SceneOptions options;
    options.sampling = Sampling::kScanlines;
    options.noise_sigma = 0.25 * 0.5;
    options.seed = seed;
    SyntheticScene scene = make_scene("two-blocks", options);
    BoundaryParams params;
    params.min_neighbours = min_neighbours;
    const double s = scene.nominal_spacing;
    detect(scene.cloud, params, s, *make_reference_backend());
    const double r = params.beta * s;

    ScanlineScores scores;
    std::size_t deep_labelled = 0;
    for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
        const Eigen::Vector3d w = scene.cloud.world(i);
        const bool boundary = is_boundary(scene.cloud.labels[i]);
        if (scene.truth->inside_footprint(w) && scene.truth->distance_to_outline(w) > 2.0 * r) {
            ++scores.deep_points;
            deep_labelled += boundary ? 1 : 0;
        }
    }
    scores.deep_labelled =
        static_cast<double>(deep_labelled) / static_cast<double>(scores.deep_points);
    scores.outline_coverage = outline_coverage(*scene.truth, scene.cloud, s);
    return scores;
}

// algorithm.md section 1, measured weakness: the literal criterion labels about a quarter of the
// deep interior of noisy scan-line data; the minimum neighbourhood of 24 labels almost none there
// and still marks the whole outline (docs/decisions.md: 27% vs 0.0% on a 30 x 30 m roof).
TEST(BoundaryScanlineTest, RobustRuleKeepsNoisyScanlineInteriorsInterior) {
    for (const std::uint64_t seed : {3u, 4u}) {
        SCOPED_TRACE("two-blocks, scan lines, noise 0.25 s, seed " + std::to_string(seed));
        const ScanlineScores literal = score_scanline_detection(0, seed);
        const ScanlineScores robust =
            score_scanline_detection(BoundaryParams{}.min_neighbours, seed);
        EXPECT_GT(robust.deep_points, 300u);
        EXPECT_GT(literal.deep_labelled, 0.10) << "the literal criterion's weakness is gone?";
        EXPECT_LE(robust.deep_labelled, 0.03);
        EXPECT_GE(robust.outline_coverage, 0.90);
        std::printf(
            "seed %u: literal labels %.1f%% of the deep interior, robust %.2f%%; "
            "outline coverage %.1f%%\n",
            static_cast<unsigned>(seed), 100.0 * literal.deep_labelled,
            100.0 * robust.deep_labelled, 100.0 * robust.outline_coverage);
    }
}

TEST(BoundaryParamsTest, RejectsOutOfRangeValuesNamingTheField) {
    BoundaryParams params;
    params.theta_c_deg = 400.0;
    try {
        params.validate();
        FAIL() << "theta_c_deg 400 accepted";
    } catch (const InvalidParameter& e) {
        EXPECT_NE(std::string(e.what()).find("boundary.theta_c_deg = 400"), std::string::npos)
            << e.what();
    }
    params = BoundaryParams{};
    params.min_neighbours = -1;
    EXPECT_THROW(params.validate(), InvalidParameter);
    params = BoundaryParams{};
    params.beta = 0.0;
    EXPECT_THROW(params.validate(), InvalidParameter);
    // Unresolved radius (0) is rejected by the stage itself.
    PointCloud cloud = testing::grid_cloud(5, 5, kSpacing);
    cloud.normals.assign(cloud.size(), Eigen::Vector3d::UnitZ());
    auto backend = make_reference_backend();
    EXPECT_THROW(detect_boundary(cloud, BoundaryParams{}, *backend), InvalidParameter);
}

INSTANTIATE_TEST_SUITE_P(
    LiteralAndRobust, BoundaryRuleTest,
    ::testing::Combine(::testing::Values(0, 24), ::testing::ValuesIn(testing::backend_kinds())),
    [](const ::testing::TestParamInfo<BoundaryRuleTest::ParamType>& param_info) {
        const int minimum = std::get<0>(param_info.param);
        const std::string rule =
            minimum == 0 ? std::string("literal") : "min_neighbours_" + std::to_string(minimum);
        return rule + "_" +
               (std::get<1>(param_info.param) == testing::BackendKind::kReference ? "reference"
                                                                                  : "opencl");
    });

}  // namespace
}  // namespace lidar_refine
