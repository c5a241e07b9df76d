// The shared neighbour lists must hand every stage exactly the list its own builder gives, or
// the smoothing step would stop matching the stage functions.

#include "neighbours/shared_lists.hpp"

#include <gtest/gtest.h>

#include <tuple>

#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"
#include "neighbours/stage_lists.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

void expect_same(const NeighbourLists& got, const NeighbourLists& want, const char* what) {
    EXPECT_EQ(got.offsets, want.offsets) << what;
    EXPECT_EQ(got.indices, want.indices) << what;
    EXPECT_GT(want.indices.size(), 0u) << what;
}

struct Case {
    PointCloud cloud;
    RefineParams params;
};

// Noisy scan lines, an exact grid with duplicate points (ties everywhere), a sparse cloud
// (rows shorter than k: the k-nearest fallback) and radii that differ per stage.
Case make_case(int variant) {
    SceneOptions options;
    options.target_points = 6000;
    options.sampling = Sampling::kScanlines;
    options.noise_sigma = 0.05;
    if (variant == 1) {
        options.sampling = Sampling::kGrid;
        options.noise_sigma = 0.0;
    }
    if (variant == 2) options.keep_fraction = 0.05;
    Case c;
    c.cloud = make_scene("tile", options).cloud;
    if (variant == 1) {
        for (int d = 0; d < 20; ++d) c.cloud.positions.push_back(c.cloud.positions[7]);
    }
    c.params = RefineParams{}.resolve(estimate_spacing(c.cloud, SpacingParams{}).spacing);
    if (variant == 3) {
        c.params.normals.radius *= 0.8;
        c.params.normal_smoothing.radius *= 1.3;
        c.params.position_smoothing.radius *= 0.7;
        c.params.boundary.max_radius *= 0.9;
    }
    return c;
}

class SharedListsTest : public ::testing::TestWithParam<std::tuple<int, RowSearch>> {};

TEST_P(SharedListsTest, EveryDerivedListEqualsItsOwnBuilder) {
    const Case c = make_case(std::get<0>(GetParam()));
    const auto& positions = c.cloud.positions;
    const RefineParams& p = c.params;
    const auto minimum = 2 * static_cast<std::size_t>(p.boundary.min_neighbours);
    const auto k = static_cast<std::size_t>(p.normals.k);
    SharedListRadii radii;
    radii.radii = {p.boundary.radius, p.normal_smoothing.radius, p.position_smoothing.radius,
                   p.normals.radius};
    radii.boundary_radius = p.boundary.radius;
    radii.boundary_max_radius = p.boundary.max_radius;
    radii.boundary_minimum = minimum;
    SharedNeighbourLists shared(positions, radii, std::get<1>(GetParam()));
    expect_same(shared.radius_or_knn_lists(p.normals.radius, k),
                radius_or_knn_lists(positions, p.normals.radius, k), "normals");
    for (const double r : radii.radii) {
        expect_same(shared.radius_lists_with_self(r), radius_lists_with_self(positions, r),
                    "N_r with self");
    }
    expect_same(
        shared.release_boundary_candidates(),
        radius_lists_with_minimum(positions, p.boundary.radius, p.boundary.max_radius, minimum),
        "boundary candidates");
}

// The k-d tree (the reference's) and the grid (the engine's) must both give every builder's list.
INSTANTIATE_TEST_SUITE_P(Scenes, SharedListsTest,
                         ::testing::Combine(::testing::Values(0, 1, 2, 3),
                                            ::testing::Values(RowSearch::kTree, RowSearch::kGrid)));

TEST(SharedLists, UnknownRadiusIsRejected) {
    const Case c = make_case(0);
    SharedListRadii radii;
    radii.radii = {c.params.boundary.radius};
    radii.boundary_radius = c.params.boundary.radius;
    const SharedNeighbourLists shared(c.cloud.positions, radii);
    EXPECT_THROW(shared.radius_lists_with_self(2.0 * c.params.boundary.radius), InvalidParameter);
}

}  // namespace
}  // namespace lidar_refine
