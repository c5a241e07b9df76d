// Up-sampling on degenerate input (algorithm.md 3.1-3.3 with D10): every loop ends, the insertions
// stay within the per-point cap, and two runs write byte-identical files.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/refine.hpp"
#include "support/reference_fixtures.hpp"
#include "support/upsampling_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

PointCloud from_points(std::vector<Eigen::Vector3d> points) {
    return make_point_cloud(std::move(points));
}

PointCloud random_blobs() {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<Eigen::Vector3d> points;
    const Eigen::Vector3d centres[] = {{0, 0, 0}, {6, 1, 2}, {2, 7, -1}};
    for (const auto& c : centres) {
        for (int i = 0; i < 300; ++i) {
            points.push_back(c + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
        }
    }
    return from_points(points);
}

PointCloud collinear() {  // a tilted 3D line, irregular steps
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> step(0.1, 1.5);
    std::vector<Eigen::Vector3d> points;
    double t = 0.0;
    for (int i = 0; i < 200; ++i, t += step(rng)) {
        points.push_back(t * Eigen::Vector3d(1.0, 2.0, 0.5).normalized());
    }
    return from_points(points);
}

PointCloud duplicates() {  // a grid with every point four times, plus 50 copies of one point
    std::vector<Eigen::Vector3d> points;
    for (int copy = 0; copy < 4; ++copy) {
        for (int j = 0; j < 10; ++j) {
            for (int i = 0; i < 10; ++i) points.emplace_back(0.5 * i, 0.5 * j, 0.0);
        }
    }
    for (int i = 0; i < 50; ++i) points.emplace_back(2.0, 2.0, 0.0);
    return from_points(points);
}

PointCloud single_line() {  // one scan line
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 100; ++i) points.emplace_back(0.5 * i, 0.0, 3.0);
    return from_points(points);
}

PointCloud far_outlier() {
    std::vector<Eigen::Vector3d> points;
    for (int j = 0; j < 20; ++j) {
        for (int i = 0; i < 20; ++i) points.emplace_back(0.5 * i, 0.5 * j, 0.1 * i);
    }
    points.emplace_back(1000.0, 1000.0, 50.0);
    return from_points(points);
}

void expect_bounded(const UpsamplingReport& pass, int cap) {
    SCOPED_TRACE(pass.name);
    EXPECT_LE(pass.inserted, static_cast<std::size_t>(cap) * pass.visited);
    EXPECT_LE(pass.capped, pass.visited);
}

void expect_sane(const PointCloud& cloud, const RefineReport& report, int cap) {
    EXPECT_EQ(report.output_points, cloud.size());
    EXPECT_EQ(report.output_points, report.input_points + report.interior_upsampling.inserted +
                                        report.boundary_upsampling.inserted +
                                        report.enhancing.interior.inserted +
                                        report.enhancing.boundary.inserted);
    expect_bounded(report.interior_upsampling, cap);
    expect_bounded(report.boundary_upsampling, cap);
    expect_bounded(report.enhancing.interior, cap);
    expect_bounded(report.enhancing.boundary, cap);
    ASSERT_EQ(cloud.normals.size(), cloud.size());
    ASSERT_EQ(cloud.labels.size(), cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        ASSERT_TRUE(cloud.positions[i].allFinite()) << i;
        ASSERT_NEAR(cloud.normals[i].norm(), 1.0, 1e-6) << i;
        if (i >= report.input_points) {
            ASSERT_TRUE(cloud.labels[i] == PointLabel::kInsertedInterior ||
                        cloud.labels[i] == PointLabel::kInsertedBoundary ||
                        cloud.labels[i] == PointLabel::kInsertedFeature)
                << i;
        }
    }
}

struct EdgeCase {
    const char* name;
    PointCloud (*make)();
};

class EdgeCaseTest : public ::testing::TestWithParam<EdgeCase> {};

TEST_P(EdgeCaseTest, FinishesWithinTheCap) {
    for (const int cap : {32, 1}) {
        SCOPED_TRACE(cap);
        PointCloud cloud = GetParam().make();
        RefineParams params;
        params.upsampling.max_insertions_per_point = cap;
        auto backend = make_reference_backend();
        const RefineReport report = refine_point_cloud(cloud, params, *backend);
        expect_sane(cloud, report, cap);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Degenerate, EdgeCaseTest,
    ::testing::Values(EdgeCase{"random_blobs", random_blobs}, EdgeCase{"collinear", collinear},
                      EdgeCase{"duplicates", duplicates}, EdgeCase{"single_line", single_line},
                      EdgeCase{"far_outlier", far_outlier}),
    [](const ::testing::TestParamInfo<EdgeCase>& param) { return std::string(param.param.name); });

// The cap binds: a point alone in a sparse lattice would fill all around itself; with a cap of
// 2 it inserts 2, and no visited point inserts more.
TEST(UpsamplingEdgeCases, CapLimitsEachPoint) {
    PointCloud cloud = testing::grid_cloud(9, 9, 1.5);
    cloud.normals.assign(cloud.size(), Eigen::Vector3d::UnitZ());
    cloud.labels.assign(cloud.size(), PointLabel::kInterior);
    UpsamplingParams params;
    params.gamma = 1.0;
    params.gamma_max = 2.0;
    params.max_insertions_per_point = 2;
    const UpsamplingReport report = upsample_interior(cloud, params, *make_reference_backend());
    EXPECT_GT(report.capped, 0u);
    EXPECT_LE(report.inserted, 2 * report.visited);
    EXPECT_EQ(cloud.size(), 81 + report.inserted);
}

TEST(UpsamplingEdgeCases, TinyCloudsAndDegenerateNormals) {
    for (int n = 0; n <= 3; ++n) {
        SCOPED_TRACE(n);
        std::vector<Eigen::Vector3d> points;
        for (int i = 0; i < n; ++i) points.emplace_back(0.7 * i, 0.3 * i, 0.0);
        PointCloud cloud = from_points(points);
        auto backend = make_reference_backend();
        const RefineReport report = refine_point_cloud(cloud, RefineParams{}, *backend);
        EXPECT_EQ(report.output_points, cloud.size());
    }
    // A zero normal (no usable tangent plane) is skipped, not visited.
    PointCloud cloud = testing::grid_cloud(6, 6, 1.5);
    cloud.normals.assign(cloud.size(), Eigen::Vector3d::UnitZ());
    cloud.normals[7] = Eigen::Vector3d::Zero();
    cloud.labels.assign(cloud.size(), PointLabel::kInterior);
    UpsamplingParams params;
    params.gamma = 1.0;
    params.gamma_max = 2.0;
    const UpsamplingReport report = upsample_interior(cloud, params, *make_reference_backend());
    EXPECT_EQ(report.visited, cloud.size() - 1);
    // Non-finite input is refused with the point named.
    cloud.normals[7] = Eigen::Vector3d(std::nan(""), 0.0, 1.0);
    try {
        upsample_interior(cloud, params, *make_reference_backend());
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("point 7"), std::string::npos) << e.what();
    }
}

TEST(UpsamplingEdgeCases, RefuseAnEmptyStepList) {
    PointCloud cloud = single_line();
    auto backend = make_reference_backend();
    RefineSteps none;
    none.smooth = none.upsample = none.enhance = false;
    EXPECT_THROW(refine_point_cloud(cloud, RefineParams{}, *backend, none), InvalidParameter);
}

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Two runs of the whole refinement, on different host thread counts, write identical files.
TEST(UpsamplingDeterminism, TwoRunsWriteByteIdenticalFiles) {
    SceneOptions options;
    options.noise_sigma = -1.0;  // the paper's 1% noise
    options.sampling = Sampling::kScanlines;
    const std::string dir = ::testing::TempDir();
    std::string bytes[2][2];
    for (int run = 0; run < 2; ++run) {
        setenv("LIDAR_REFINE_THREADS", run == 0 ? "1" : "2", 1);
        SyntheticScene scene = make_scene("two-blocks", options);
        auto backend = make_reference_backend();
        const RefineReport report = refine_point_cloud(scene.cloud, RefineParams{}, *backend);
        EXPECT_GT(report.output_points, report.input_points);
        const std::string stem = dir + "upsampling_determinism_" + std::to_string(run);
        write_point_cloud(stem + ".ply", scene.cloud);
        write_point_cloud(stem + ".las", scene.cloud);
        bytes[run][0] = file_bytes(stem + ".ply");
        bytes[run][1] = file_bytes(stem + ".las");
    }
    unsetenv("LIDAR_REFINE_THREADS");
    for (int format = 0; format < 2; ++format) {
        EXPECT_GT(bytes[0][format].size(), 1000u);
        EXPECT_TRUE(bytes[0][format] == bytes[1][format]) << "format " << format;
    }
}

}  // namespace
}  // namespace lidar_refine
