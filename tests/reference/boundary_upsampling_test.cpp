// Boundary gap filling (algorithm.md 3.2, paper section 5.2; the 1D rule of docs/decisions.md):
// gaps along a boundary line are closed to at most gamma with points on the line, using same-block
// boundary points only.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"
#include "support/backend_params.hpp"
#include "support/reference_fixtures.hpp"
#include "support/upsampling_fixtures.hpp"

namespace lidar_refine {
namespace {

constexpr double kGamma = 0.5;           // gamma = s, metres
constexpr double kStep = 0.75 * kGamma;  // node spacing of the test grids
constexpr int kColumns = 48;
// Steps are compared with this slack: the engine (the opencl instances) computes in float, so a
// point inserted gamma from another lies there to about 1e-7 m.
constexpr double kStepSlack = 1e-6;

// Boundary row y = 0 of a 48-column grid with runs of three missing nodes: each run leaves a
// gap of 4 steps = 3 gamma between the points beside it (4 runs).
bool in_gap(double x) {
    const int i = static_cast<int>(std::lround(x / kStep));
    return i % 12 >= 5 && i % 12 <= 7;
}

UpsamplingParams resolved(double gamma_max_factor) {
    UpsamplingParams params;
    params.gamma = kGamma;
    // q is searched in (gamma, gamma_max]: bridging a gap of 3 gamma needs gamma_max >= 3
    // gamma (the paper's gamma_max = beta s with gamma = s / 2 gives the same ratio).
    params.gamma_max = gamma_max_factor * kGamma;
    return params;
}

std::vector<double> boundary_xs(const PointCloud& cloud, double y, double tolerance) {
    std::vector<double> xs;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (is_boundary(cloud.labels[i]) && std::abs(cloud.positions[i].y() - y) <= tolerance) {
            xs.push_back(cloud.positions[i].x());
        }
    }
    std::sort(xs.begin(), xs.end());
    return xs;
}

class BoundaryUpsampling : public testing::BackendTest {};

double widest_step(const std::vector<double>& xs) {
    double widest = 0.0;
    for (std::size_t k = 1; k < xs.size(); ++k) widest = std::max(widest, xs[k] - xs[k - 1]);
    return widest;
}

TEST_P(BoundaryUpsampling, GapsOfThreeGammaCloseToGammaOnTheLine) {
    std::vector<Eigen::Vector3d> directions;
    // The boundary row wobbles by +-0.05 s, so the projector has a line to average onto.
    PointCloud cloud = testing::labelled_grid(
        kColumns, 6, kStep, [](double x, double y) { return y > 0.0 || !in_gap(x); },
        [](double, double y) { return y == 0.0; }, directions);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.labels[i] == PointLabel::kBoundary) {
            const int k = static_cast<int>(std::lround(cloud.positions[i].x() / kStep));
            cloud.positions[i].y() = (k % 2 == 0 ? 0.05 : -0.05) * kGamma;
        }
    }
    const std::size_t before = cloud.size();
    ASSERT_NEAR(widest_step(boundary_xs(cloud, 0.0, 0.1 * kGamma)), 3.0 * kGamma, 1e-9);
    const UpsamplingReport report = upsample_boundary(cloud, directions, resolved(4.0), backend());

    ASSERT_EQ(directions.size(), cloud.size());
    EXPECT_EQ(report.inserted, 8u);  // 4 gaps, one point from each side
    EXPECT_EQ(cloud.size(), before + report.inserted);
    const std::vector<double> xs = boundary_xs(cloud, 0.0, 0.1 * kGamma);
    EXPECT_EQ(xs.size(), boundary_xs(cloud, 0.0, 1.0).size());
    EXPECT_LE(widest_step(xs), kGamma + kStepSlack);
    for (std::size_t i = before; i < cloud.size(); ++i) {
        SCOPED_TRACE(testing::describe_point(cloud.positions[i]));
        EXPECT_EQ(cloud.labels[i], PointLabel::kInsertedBoundary);
        EXPECT_LE(std::abs(cloud.positions[i].y()), 0.1 * kGamma);
        EXPECT_LE(std::abs(cloud.positions[i].z()), 1e-12);
        EXPECT_NEAR(std::abs(directions[i].x()), 1.0, 1e-12);
        EXPECT_NEAR(cloud.normals[i].z(), 1.0, 1e-12);
        EXPECT_EQ(cloud.roof_blocks[i], 0);
    }
}

// With gamma_max = 2 gamma an end point 3 gamma away is out of reach: the gaps stay (the
// rule never bridges farther than gamma_max).
TEST_P(BoundaryUpsampling, GapsWiderThanGammaMaxStayOpen) {
    std::vector<Eigen::Vector3d> directions;
    PointCloud cloud = testing::labelled_grid(
        kColumns, 6, kStep, [](double x, double y) { return y > 0.0 || !in_gap(x); },
        [](double, double y) { return y == 0.0; }, directions);
    const UpsamplingReport report = upsample_boundary(cloud, directions, resolved(2.0), backend());
    EXPECT_EQ(report.inserted, 0u);
    EXPECT_EQ(report.skipped_gaps, 10u);  // 4 gaps from each side, and the row's two ends
}

// Only boundary points of the same roof block count: a second block's boundary running
// beside the first (0.3 gamma away in x-y, 0.8 gamma higher: within gamma in 3D) neither hides
// its gaps nor serves as end point.
TEST_P(BoundaryUpsampling, UsesSameBlockBoundaryPointsOnly) {
    std::vector<Eigen::Vector3d> directions;
    PointCloud cloud = testing::labelled_grid(
        kColumns, 1, kStep, [](double x, double) { return !in_gap(x); },
        [](double, double) { return true; }, directions);
    const std::size_t first = cloud.size();
    for (int i = 0; i < kColumns; ++i) {
        cloud.positions.emplace_back(i * kStep, 0.3 * kGamma, 0.8 * kGamma);
        cloud.normals.push_back(Eigen::Vector3d::UnitZ());
        cloud.labels.push_back(PointLabel::kBoundary);
        cloud.roof_blocks.push_back(1);
        directions.push_back(Eigen::Vector3d::UnitX());
    }
    cloud.original_count = cloud.size();
    const UpsamplingReport report = upsample_boundary(cloud, directions, resolved(4.0), backend());
    EXPECT_EQ(report.inserted, 8u);
    std::vector<double> xs;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (i >= first && i < cloud.original_count) continue;
        if (cloud.roof_blocks[i] == 0) xs.push_back(cloud.positions[i].x());
        if (i >= cloud.original_count) {
            EXPECT_LE(std::abs(cloud.positions[i].y()), 1e-9);
            EXPECT_LE(std::abs(cloud.positions[i].z()), 1e-9);
        }
    }
    std::sort(xs.begin(), xs.end());
    EXPECT_LE(widest_step(xs), kGamma + kStepSlack);
}

TEST_P(BoundaryUpsampling, NeedsRoofBlocksAndMatchingDirections) {
    std::vector<Eigen::Vector3d> directions;
    PointCloud cloud = testing::labelled_grid(
        5, 5, kStep, {}, [](double, double y) { return y == 0.0; }, directions);
    std::vector<Eigen::Vector3d> too_many(cloud.size() + 1, Eigen::Vector3d::UnitX());
    EXPECT_THROW(upsample_boundary(cloud, too_many, resolved(4.0), backend()), InputError);
    cloud.roof_blocks.clear();
    EXPECT_THROW(upsample_boundary(cloud, directions, resolved(4.0), backend()), InputError);
}

INSTANTIATE_BACKEND_TESTS(BoundaryUpsampling);

}  // namespace
}  // namespace lidar_refine
