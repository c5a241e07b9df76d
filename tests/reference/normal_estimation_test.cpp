// Normal estimation (algorithm.md D3 + the ridge-preserving plane choice of docs/decisions.md).

#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"
#include "support/backend_params.hpp"
#include "support/reference_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

void estimate(PointCloud& cloud, double s, Backend& backend) {
    estimate_normals(cloud, RefineParams{}.resolve(s).normals, backend);
}

class NormalsTest : public testing::BackendTest {};

// Points of an exact plane z = 0.3 x - 0.2 y + 1 give its normal (0.3, -0.2, -1) flipped up,
// to rounding, unit length.
TEST_P(NormalsTest, ExactPlaneGivesItsNormalOrientedUp) {
    PointCloud cloud = testing::grid_cloud(
        15, 15, 0.5, [](double x, double y) { return 0.3 * x - 0.2 * y + 1.0; });
    estimate(cloud, 0.5, backend());
    const Eigen::Vector3d truth = Eigen::Vector3d(-0.3, 0.2, 1.0).normalized();
    for (const Eigen::Vector3d& n : cloud.normals) {
        EXPECT_NEAR(n.norm(), 1.0, tolerance(1e-12));
        EXPECT_GT(n.z(), 0.0);
        EXPECT_NEAR(n.dot(truth), 1.0, tolerance(1e-12));
    }
}

// Gaussian noise of 0.1 s on a flat roof: PCA over 16 neighbours tilts normals by a couple
// of degrees (measured 1.0 degrees on average), never by 20.
TEST_P(NormalsTest, NoisyPlaneNormalsStayClose) {
    SceneOptions options;
    options.noise_sigma = 0.05;
    options.seed = 21;
    SCOPED_TRACE("plane, noise 0.05 m, seed 21");
    SyntheticScene scene = make_scene("plane", options);
    estimate(scene.cloud, scene.nominal_spacing, backend());
    const double mean = testing::mean_angle_deg(
        scene.cloud, [](const Eigen::Vector3d&) { return Eigen::Vector3d::UnitZ(); });
    EXPECT_LT(mean, 3.0);
    for (const Eigen::Vector3d& n : scene.cloud.normals) EXPECT_GT(n.z(), std::cos(20 * kPi / 180));
}

// A clean 30-degree gable: plain PCA tilts the points within one spacing of the ridge 11.6
// degrees towards the other plane (the ridge line itself 30); choosing the best-fitting
// neighbouring plane gives each point its own plane exactly. Points on the ridge line belong to
// both planes.
TEST_P(NormalsTest, PointsBesideARidgeTakeTheirOwnPlane) {
    const double slope = std::tan(30 * kPi / 180);
    PointCloud cloud = testing::grid_cloud(
        30, 25, 0.5, [&](double, double y) { return 10.0 + slope * (6.0 - std::abs(y - 6.0)); });
    estimate(cloud, 0.5, backend());
    const Eigen::Vector3d south(0.0, -0.5, std::sqrt(0.75)), north(0.0, 0.5, std::sqrt(0.75));
    std::size_t beside = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const double y = cloud.positions[i].y();
        const Eigen::Vector3d& n = cloud.normals[i];
        SCOPED_TRACE(testing::describe_point(cloud.positions[i]));
        if (std::abs(y - 6.0) < 1e-9) {
            EXPECT_NEAR(std::max(n.dot(south), n.dot(north)), 1.0, tolerance(1e-9));
        } else {
            EXPECT_NEAR(n.dot(y < 6.0 ? south : north), 1.0, tolerance(1e-9));
            beside += std::abs(y - 6.0) <= 1.0 ? 1 : 0;
        }
    }
    EXPECT_EQ(beside, 4u * 30u);
}

// Degenerate neighbourhoods give the documented normals, never NaN.
TEST_P(NormalsTest, DegenerateNeighbourhoodsHaveDefinedNormals) {
    PointCloud line = testing::grid_cloud(20, 1, 0.5);
    estimate(line, 0.5, backend());
    for (const Eigen::Vector3d& n : line.normals) EXPECT_NEAR(n.z(), 1.0, 1e-12);

    PointCloud vertical;
    for (int i = 0; i < 10; ++i) vertical.positions.emplace_back(1.0, 2.0, 0.5 * i);
    estimate(vertical, 0.5, backend());
    for (const Eigen::Vector3d& n : vertical.normals) EXPECT_NEAR(n.x(), 1.0, 1e-12);

    PointCloud stacked;
    stacked.positions.assign(6, Eigen::Vector3d(3.0, 4.0, 5.0));
    estimate(stacked, 0.5, backend());
    for (const Eigen::Vector3d& n : stacked.normals) EXPECT_EQ(n, Eigen::Vector3d::UnitZ());

    PointCloud one;
    one.positions.emplace_back(0.0, 0.0, 0.0);
    estimate(one, 0.5, backend());
    ASSERT_EQ(one.normals.size(), 1u);
    EXPECT_EQ(one.normals[0], Eigen::Vector3d::UnitZ());
}

TEST_P(NormalsTest, RejectsBadParameters) {
    PointCloud cloud = testing::grid_cloud(4, 4, 1.0);
    Backend& backend = this->backend();
    NormalParams params = RefineParams{}.resolve(1.0).normals;
    params.k = 2;
    try {
        estimate_normals(cloud, params, backend);
        FAIL() << "k = 2 accepted";
    } catch (const InvalidParameter& e) {
        EXPECT_NE(std::string(e.what()).find("normals.k = 2"), std::string::npos) << e.what();
    }
    EXPECT_THROW(estimate_normals(cloud, NormalParams{}, backend), InvalidParameter);
}

INSTANTIATE_BACKEND_TESTS(NormalsTest);

}  // namespace
}  // namespace lidar_refine
