// Degenerate inputs: defined results, finite numbers, no crash.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"
#include "support/backend_params.hpp"
#include "support/reference_fixtures.hpp"

namespace lidar_refine {
namespace {

SmoothingReport smooth(PointCloud& cloud, Backend& backend) {
    return refine_point_cloud(cloud, RefineParams{}, backend, RefineSteps::smoothing_only())
        .smoothing;
}

class EdgeCasesTest : public testing::BackendTest {};

void expect_finite(const PointCloud& cloud, double unit_tolerance) {
    ASSERT_EQ(cloud.normals.size(), cloud.size());
    ASSERT_EQ(cloud.labels.size(), cloud.size());
    ASSERT_EQ(cloud.roof_blocks.size(), cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        EXPECT_TRUE(cloud.positions[i].allFinite()) << "position " << i;
        EXPECT_TRUE(cloud.normals[i].allFinite()) << "normal " << i;
        EXPECT_NEAR(cloud.normals[i].norm(), 1.0, unit_tolerance) << "normal " << i;
    }
}

TEST_P(EdgeCasesTest, EmptyCloud) {
    PointCloud cloud;
    const SmoothingReport report = smooth(cloud, backend());
    EXPECT_EQ(report.point_count, 0u);
    EXPECT_EQ(report.spacing, 0.0);
    EXPECT_EQ(report.boundary_points, 0u);
    EXPECT_EQ(report.roof_blocks, 0u);
    EXPECT_TRUE(cloud.labels.empty());
}

// One point: no spacing, so nothing is smoothed; it is a boundary point (D5) with an upward
// normal.
TEST_P(EdgeCasesTest, OnePoint) {
    PointCloud cloud;
    cloud.positions.emplace_back(1.0, 2.0, 3.0);
    const SmoothingReport report = smooth(cloud, backend());
    expect_finite(cloud, tolerance(1e-9));
    EXPECT_EQ(report.spacing, 0.0);
    EXPECT_EQ(cloud.positions[0], Eigen::Vector3d(1.0, 2.0, 3.0));
    EXPECT_EQ(cloud.normals[0], Eigen::Vector3d::UnitZ());
    EXPECT_EQ(cloud.labels[0], PointLabel::kBoundary);
    EXPECT_TRUE(report.normals_estimated);
}

// Two points 0.7 m apart: s = 0.7 (points on an axis-aligned line), both boundary (D5), normal
// perpendicular to the line and closest to +z, positions unchanged (each sees one neighbour,
// its projection leaves the point where it is).
TEST_P(EdgeCasesTest, TwoPoints) {
    PointCloud cloud;
    cloud.positions = {{0.0, 0.0, 0.0}, {0.7, 0.0, 0.0}};
    const SmoothingReport report = smooth(cloud, backend());
    expect_finite(cloud, tolerance(1e-9));
    EXPECT_NEAR(report.spacing, 0.7, 1e-12);
    EXPECT_EQ(report.boundary_points, 2u);
    EXPECT_EQ(report.roof_blocks, 1u);
    for (const auto& n : cloud.normals) EXPECT_NEAR(n.z(), 1.0, 1e-12);
    EXPECT_TRUE(cloud.positions[0].isApprox(Eigen::Vector3d(0.0, 0.0, 0.0), 1e-12));
    EXPECT_NEAR(cloud.positions[1].x(), 0.7, 1e-12);
}

// Points on a sloping line (a wire, a single scan line): finite results, every point a boundary
// point (all neighbours lie in two opposite directions: gap pi).
TEST_P(EdgeCasesTest, CollinearPoints) {
    PointCloud cloud;
    for (int i = 0; i < 60; ++i) cloud.positions.emplace_back(0.4 * i, 0.3 * i, 0.1 * i);
    const SmoothingReport report = smooth(cloud, backend());
    expect_finite(cloud, tolerance(1e-9));
    EXPECT_GT(report.spacing, 0.0);
    EXPECT_EQ(report.boundary_points, cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const double t = static_cast<double>(i);
        const Eigen::Vector3d start(0.4 * t, 0.3 * t, 0.1 * t);
        EXPECT_LT((cloud.positions[i] - start).norm(), 0.5) << "point " << i;
    }
}

// Every point five times: duplicates are reported, the spacing is that of the distinct points,
// and nothing becomes NaN (coincident neighbours have no direction and are skipped).
TEST_P(EdgeCasesTest, ManyExactDuplicates) {
    PointCloud grid = testing::grid_cloud(20, 20, 0.5);
    PointCloud cloud;
    for (int copy = 0; copy < 5; ++copy) {
        cloud.positions.insert(cloud.positions.end(), grid.positions.begin(), grid.positions.end());
    }
    const SmoothingReport report = smooth(cloud, backend());
    expect_finite(cloud, tolerance(1e-9));
    EXPECT_EQ(report.duplicates, 4u * grid.size());
    PointCloud single = grid;
    const SmoothingReport reference = smooth(single, backend());
    EXPECT_DOUBLE_EQ(report.spacing, reference.spacing);
    // Copies of a point end identical: same neighbourhood, same computation.
    for (std::size_t i = 0; i < grid.size(); ++i) {
        EXPECT_EQ(cloud.labels[i], cloud.labels[i + grid.size()]);
        EXPECT_LE((cloud.positions[i] - cloud.positions[i + grid.size()]).norm(), 1e-12);
    }

    PointCloud stacked;
    stacked.positions.assign(50, Eigen::Vector3d(4.0, 5.0, 6.0));
    stacked.original_count = stacked.size();
    const SmoothingReport same = smooth(stacked, backend());
    expect_finite(stacked, tolerance(1e-9));
    EXPECT_EQ(same.spacing, 0.0);
    EXPECT_EQ(same.duplicates, 49u);
}

// Copies are refined as one point (D2a): every point of a roof doubled gives, for the first
// copies, bit for bit the result of the roof alone, inserted points included, and every copy
// ends where its original does. 20,000 points at two positions (rows of 10,000 neighbours and
// gigabytes of lists before) finish at once.
TEST_P(EdgeCasesTest, CopiesAreRefinedOnceAndFollowTheirOriginal) {
    PointCloud single = testing::grid_cloud(24, 24, 0.5);
    testing::add_noise(single, 0.03, 7);
    PointCloud doubled = single;
    for (std::size_t i = 0; i < single.size(); i += 2) {
        doubled.positions.push_back(single.positions[i]);
    }
    doubled.original_count = doubled.size();
    const std::size_t n = single.size();
    const RefineReport alone = refine_point_cloud(single, RefineParams{}, backend());
    const RefineReport twice = refine_point_cloud(doubled, RefineParams{}, backend());
    EXPECT_EQ(twice.smoothing.duplicates, (n + 1) / 2);
    EXPECT_EQ(twice.input_points, n + (n + 1) / 2);
    ASSERT_EQ(doubled.size(), single.size() + (n + 1) / 2);
    ASSERT_EQ(twice.output_points, doubled.size());
    EXPECT_EQ(doubled.original_count, n + (n + 1) / 2);
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(doubled.positions[i], single.positions[i]) << i;
        EXPECT_EQ(doubled.labels[i], single.labels[i]) << i;
    }
    for (std::size_t k = 0; k < (n + 1) / 2; ++k) {
        EXPECT_EQ(doubled.positions[n + k], doubled.positions[2 * k]) << k;
        EXPECT_EQ(doubled.normals[n + k], doubled.normals[2 * k]) << k;
        EXPECT_EQ(doubled.labels[n + k], doubled.labels[2 * k]) << k;
    }
    for (std::size_t k = n; k < single.size(); ++k) {  // the inserted points, in order
        EXPECT_EQ(doubled.positions[k + (n + 1) / 2], single.positions[k]) << k;
    }

    PointCloud two_positions;
    for (int i = 0; i < 20000; ++i) {
        two_positions.positions.emplace_back(i % 2 == 0 ? 0.0 : 1.0, 0.0, 3.0);
    }
    two_positions.original_count = two_positions.size();
    const RefineReport stacked =
        refine_point_cloud(two_positions, RefineParams{}, backend(), RefineSteps::smoothing_only());
    EXPECT_EQ(stacked.smoothing.duplicates, 19998u);
    ASSERT_EQ(two_positions.size(), 20000u);
    expect_finite(two_positions, tolerance(1e-9));
    for (std::size_t i = 2; i < two_positions.size(); ++i) {
        EXPECT_EQ(two_positions.positions[i], two_positions.positions[i % 2]) << i;
    }
}

TEST_P(EdgeCasesTest, BadInputIsRejectedWithAClearMessage) {
    PointCloud cloud = testing::grid_cloud(5, 5, 1.0);
    cloud.positions[3].x() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(smooth(cloud, backend()), InputError);
    PointCloud ok = testing::grid_cloud(5, 5, 1.0);
    RefineParams params;
    params.boundary.theta_c_deg = -5.0;
    Backend& backend = this->backend();
    EXPECT_THROW(refine_point_cloud(ok, params, backend, RefineSteps::smoothing_only()).smoothing,
                 InvalidParameter);
}

// Input normals are made usable before any stage runs, the same way for both backends: a
// normal of length 2 or 1e30 is normalised (the result equals that of the unit normal), a zero
// normal is estimated from the points and the others are kept; the report counts both.
TEST_P(EdgeCasesTest, NonUnitAndZeroInputNormalsAreRepaired) {
    PointCloud unit = testing::grid_cloud(20, 20, 0.5);
    unit.normals.assign(unit.size(), Eigen::Vector3d::UnitZ());
    PointCloud scaled = unit;
    scaled.normals[3] *= 2.0;
    scaled.normals[7] *= 1e30;
    PointCloud zeroed = unit;
    zeroed.normals[5] = Eigen::Vector3d::Zero();
    zeroed.normals[9] = Eigen::Vector3d::Zero();

    const SmoothingReport reference = smooth(unit, backend());
    EXPECT_EQ(reference.normals_normalised, 0u);
    EXPECT_EQ(reference.normals_reestimated, 0u);
    const SmoothingReport normalised = smooth(scaled, backend());
    EXPECT_EQ(normalised.normals_normalised, 2u);
    EXPECT_EQ(scaled.positions, unit.positions);
    EXPECT_EQ(scaled.normals, unit.normals);
    const SmoothingReport estimated = smooth(zeroed, backend());
    EXPECT_EQ(estimated.normals_reestimated, 2u);
    EXPECT_FALSE(estimated.normals_estimated);  // the input had normals
    expect_finite(zeroed, tolerance(1e-9));
    // A flat grid's estimated normal is (0, 0, 1), as the kept ones are.
    EXPECT_NEAR(zeroed.normals[5].z(), 1.0, tolerance(1e-9));
    EXPECT_NEAR(zeroed.normals[9].z(), 1.0, tolerance(1e-9));
}

INSTANTIATE_BACKEND_TESTS(EdgeCasesTest);

}  // namespace
}  // namespace lidar_refine
