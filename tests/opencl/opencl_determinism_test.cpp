// The OpenCL engine's output is byte-identical for two runs, for PoCL limited to one thread and
// to two, and for different work-group sizes (algorithm.md section 4: "the same input gives the
// same points on any device and work-group size"). Each smoothing kernel writes only its own
// point, with no atomics and no cross-item reductions, and the up-sampling kernel's work-items of
// one launch touch disjoint cells, so scheduling cannot change a bit; these tests catch a kernel
// that breaks that rule (or a compiler that contracts differently per work-group size). The runs
// include up-sampling and feature enhancing, so the colour passes are held to the same bytes.
//
// POCL_MAX_PTHREAD_COUNT is read when the platform initialises, so the thread-count runs are
// child processes of this test binary: the child runs TwoRunsAreByteIdentical, which writes its
// output to the file named by LIDAR_REFINE_DETERMINISM_OUT.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "lidar_refine/refine.hpp"
#include "lidar_refine/stages.hpp"
#include "neighbours/stage_lists.hpp"
#include "pipeline/compute_backend.hpp"
#include "pipeline/stage_functions.hpp"
#include "support/cli_runner.hpp"
#include "support/opencl_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

// The whole smoothing step on a noisy scan-line tile with holes: every kernel runs, and the
// boundary stages see corners, steps and holes.
PointCloud input_cloud() {
    SceneOptions options;
    options.target_points = 12000;
    options.sampling = Sampling::kScanlines;
    options.noise_sigma = 0.06;
    options.holes = 3;
    options.seed = 5;
    return make_scene("tile", options).cloud;
}

std::string refine_bytes(Backend& backend) {
    PointCloud cloud = input_cloud();
    std::vector<Eigen::Vector3d> directions;
    const RefineReport refined =
        refine_point_cloud(cloud, RefineParams{}, backend, RefineSteps{}, {}, &directions);
    EXPECT_GT(refined.smoothing.boundary_points, 0u);
    EXPECT_GT(refined.smoothing.boundary_moved, 0u);
    EXPECT_GT(refined.upsampled_points, refined.input_points);
    EXPECT_GT(refined.output_points, refined.upsampled_points);
    PointCloud with_directions;
    with_directions.positions = directions;
    return testing::cloud_bytes(cloud) + testing::cloud_bytes(with_directions);
}

std::string self_path() {
    char buffer[4096];
    const ssize_t length = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
    if (length <= 0) return {};
    return std::string(buffer, static_cast<std::size_t>(length));
}

// Runs this binary's TwoRunsAreByteIdentical in a child with PoCL limited to `threads` and
// returns the bytes it wrote.
std::string child_bytes(int threads, const testing::TempDir& dir) {
    const std::string out = dir.file("threads_" + std::to_string(threads) + ".bin");
    const std::string command = "POCL_MAX_PTHREAD_COUNT=" + std::to_string(threads) +
                                " LIDAR_REFINE_DETERMINISM_OUT='" + out + "' '" + self_path() +
                                "' --gtest_filter=OpenClDeterminism.TwoRunsAreByteIdentical" +
                                " > '" + out + ".log' 2>&1";
    const int status = std::system(command.c_str());
    EXPECT_EQ(status, 0) << command << "\n" << testing::read_file_bytes(out + ".log");
    return testing::read_file_bytes(out);
}

TEST(OpenClDeterminism, TwoRunsAreByteIdentical) {
    const std::string first = refine_bytes(testing::shared_opencl_backend());
    const auto fresh = testing::make_test_opencl_backend();
    const std::string second = refine_bytes(*fresh);
    ASSERT_FALSE(first.empty());
    EXPECT_TRUE(first == second) << "two runs differ";
    if (const char* out = std::getenv("LIDAR_REFINE_DETERMINISM_OUT")) {
        std::ofstream(out, std::ios::binary) << first;
    }
}

TEST(OpenClDeterminism, OneAndTwoPoclThreadsGiveTheSameBytes) {
    testing::TempDir dir("opencl_determinism");
    const std::string one = child_bytes(1, dir);
    const std::string two = child_bytes(2, dir);
    const std::string here = refine_bytes(testing::shared_opencl_backend());
    ASSERT_FALSE(one.empty());
    EXPECT_EQ(one.size(), here.size());
    EXPECT_TRUE(one == two) << "1 and 2 PoCL threads differ";
    EXPECT_TRUE(one == here) << "a child and this process differ";
}

TEST(OpenClDeterminism, WorkGroupSizesGiveTheSameBytes) {
    const std::string reference_bytes = refine_bytes(*testing::make_test_opencl_backend(64));
    for (const std::size_t size : {std::size_t{16}, std::size_t{128}, std::size_t{1}}) {
        SCOPED_TRACE(size);
        EXPECT_TRUE(refine_bytes(*testing::make_test_opencl_backend(size)) == reference_bytes)
            << "work-group size " << size << " differs from 64";
    }
}

// Inputs held on the device during one stage (hold_inputs) never leak into the next: a backend
// that has just refined another cloud of the same size (whose arrays the allocator may well put
// at the same addresses) gives the bytes of a fresh backend.
TEST(OpenClDeterminism, HeldInputsDoNotOutliveTheirStage) {
    const std::string fresh = refine_bytes(*testing::make_test_opencl_backend());
    const auto reused = testing::make_test_opencl_backend();
    PointCloud other = input_cloud();
    for (Eigen::Vector3d& p : other.positions) p.z() += 0.3 * std::sin(p.x());
    refine_point_cloud(other, RefineParams{}, *reused, RefineSteps{});
    EXPECT_EQ(refine_bytes(*reused), fresh);
    EXPECT_EQ(refine_bytes(*reused), fresh);
}

// Holds nest (the smoothing step holds the smoothing rows across both smoothings, each stage
// its own inputs inside): what only the inner hold named is uploaded again after it ends, so
// positions changed in place between two inner holds are read as they are now, and rows the
// outer hold keeps serve both. Each pass equals the same pass on a fresh backend.
TEST(OpenClDeterminism, NestedHoldsKeepOnlyWhatAHoldStillNames) {
    PointCloud cloud = input_cloud();
    const RefineParams p =
        RefineParams{}.resolve(estimate_spacing(cloud, RefineParams{}.spacing).spacing);
    const auto backend = testing::make_test_opencl_backend();
    estimate_normals(cloud, p.normals, *backend);
    const NeighbourLists rows = radius_lists_with_self(cloud.positions, p.normal_smoothing.radius);
    const auto pass_on_fresh_backend = [&] {
        std::vector<Eigen::Vector3d> out;
        passes_of(*testing::make_test_opencl_backend())
            .smooth_normals(cloud.positions, cloud.normals, rows, p.normal_smoothing, out);
        return out;
    };
    ComputeBackend& passes = passes_of(*backend);
    const HeldInputs outer(passes, {&rows});
    std::vector<Eigen::Vector3d> first, second;
    {
        const HeldInputs inner(passes, {&cloud.positions, &rows});
        passes.smooth_normals(cloud.positions, cloud.normals, rows, p.normal_smoothing, first);
    }
    EXPECT_EQ(first, pass_on_fresh_backend());
    for (Eigen::Vector3d& q : cloud.positions) q.z() += 0.2 * std::sin(3.0 * q.x());
    {
        const HeldInputs inner(passes, {&cloud.positions, &rows});
        passes.smooth_normals(cloud.positions, cloud.normals, rows, p.normal_smoothing, second);
    }
    EXPECT_EQ(second, pass_on_fresh_backend());
    EXPECT_NE(second, first);
}

// Boundary detection on lists it may free (the smoothing step's largest: freed on the host once
// on the device, and on the device after the pass) finds exactly what it finds on lists it only
// reads, and a later pass on the same backend still gets what it asks for.
TEST(OpenClDeterminism, ConsumedCandidateListsDetectTheSame) {
    PointCloud cloud = input_cloud();
    const auto backend = testing::make_test_opencl_backend();
    const RefineParams p =
        RefineParams{}.resolve(estimate_spacing(cloud, RefineParams{}.spacing).spacing);
    estimate_normals(cloud, p.normals, *backend);
    compute_roof_blocks(cloud, p.boundary);
    const NeighbourLists lists =
        radius_lists_with_minimum(cloud.positions, p.boundary.radius, p.boundary.max_radius,
                                  boundary_candidate_minimum(p.boundary));
    BoundaryDetection read_only, consumed;
    passes_of(*backend).detect_boundary(cloud.positions, cloud.normals, lists, p.boundary,
                                        read_only);
    NeighbourLists given = lists;
    passes_of(*backend).detect_boundary_consuming(cloud.positions, cloud.normals, std::move(given),
                                                  p.boundary, consumed);
    EXPECT_TRUE(given.indices.empty());
    EXPECT_EQ(consumed.flags, read_only.flags);
    EXPECT_EQ(consumed.largest_gap, read_only.largest_gap);
    EXPECT_EQ(consumed.centroid_offset, read_only.centroid_offset);
    EXPECT_EQ(consumed.kept_count, read_only.kept_count);
    BoundaryDetection again;
    passes_of(*backend).detect_boundary(cloud.positions, cloud.normals, lists, p.boundary, again);
    EXPECT_EQ(again.flags, read_only.flags);
    EXPECT_EQ(again.kept_count, read_only.kept_count);
}

}  // namespace
}  // namespace lidar_refine
