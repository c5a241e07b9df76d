// The OpenCL engine against the serial reference (algorithm.md section 4, "Validation"), on PoCL.
//
// Tolerances, and why:
// - Positions within 1e-4 * s. The kernels compute in float32 (relative precision 6e-8) on
//   offsets between nearby points, accurate to float precision of the offset itself because
//   positions travel as hi/lo float pairs (kernels/common.clh); displacements come back as floats
//   and are added to the double positions on the host. A move of at most about s thus carries an
//   error near 1e-6 s; 1e-4 s leaves room for the weights' exp() and a few passes, and is still
//   far below anything the metrics of docs/results.md could see (noise is 0.01 - 0.25 s).
// - Normals and boundary directions within 0.05 degrees (8.7e-4 rad): float32 PCA and
//   normalisation carry about 1e-6 rad; an eigenvector's error grows as 1 / (relative eigen-gap),
//   so 0.05 degrees covers gaps down to about 1e-3 of the largest eigenvalue. Directions are
//   compared as lines (sign-free, algorithm.md 2.3). Normals are compared as vectors, except that a
//   normal with |n_z| < 1e-4 in the reference is compared as a line: its orientation rule
//   (n_z >= 0) is a decision on a value within rounding of its threshold. The normal estimation
//   also decides: each point takes the best fitting plane among its own and its neighbours'
//   (lowest residual + squared distance). Where a rival plane with a different normal scores
//   within 1e-6 s^2 of the winner (float32 scores carry about 1e-7 s^2; exact ties are common
//   on the symmetric ridges of the synthetic roofs), the choice is a tie and the point is
//   excluded by rule; that statistic is computed apart from both backends, in double
//   (cli/equivalence_rules.hpp, which `lidar-refine validate` applies too).
// - Boundary labels identical, except points whose decision statistic lies within 1e-4 of its
//   threshold as the reference reports it (BoundaryDetection): largest gap within 1e-4 rad of
//   theta_c, or centroid offset within 1e-4 of its threshold when that test is on. The float
//   angles carry about 1e-6 rad, so no other point may differ. The neighbourhood sizes (kept
//   counts) must match exactly.
// - The interior follow-up is a decision too (|q - b| < |v_b| and <v_b, q - b> > 0): a point
//   whose margin in either test is within 1e-4 s (times |v_b|) may go either way, so it is
//   excluded by that rule, computed here from the double inputs.
//
// Each stage gets the same input on both backends (the reference's output of the previous
// stage), so one borderline label cannot cascade; then the whole step runs end to end.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "cli/equivalence_rules.hpp"
#include "kernels/shared_types.h"
#include "lidar_refine/refine.hpp"
#include "neighbours/stage_lists.hpp"
#include "pipeline/compute_backend.hpp"
#include "pipeline/equivalence_tolerances.hpp"
#include "support/opencl_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

using testing::NamedCloud;

// The numbers live in pipeline/equivalence_tolerances.hpp, shared with `lidar-refine validate`.
using equivalence::kAngleToleranceDeg;
using equivalence::kDecisionBand;
using equivalence::kHorizontalNormalZ;
using equivalence::kPlaneScoreBand;
using equivalence::kPositionTolerance;

// Largest deviation of one stage and how many points exceed the tolerance.
struct Deviation {
    double worst = 0.0;
    std::size_t worst_index = 0;
    std::size_t failures = 0;
    std::size_t excluded = 0;

    void add(std::size_t i, double value, double tolerance) {
        if (value > worst) {
            worst = value;
            worst_index = i;
        }
        if (!(value <= tolerance)) ++failures;
    }
    std::string describe(const std::string& what) const {
        std::ostringstream out;
        out << what << ": worst " << worst << " at point " << worst_index << ", " << failures
            << " over tolerance, " << excluded << " excluded by rule";
        return out.str();
    }
};

Deviation compare_positions(const std::vector<Eigen::Vector3d>& reference,
                            const std::vector<Eigen::Vector3d>& opencl, double s) {
    Deviation d;
    EXPECT_EQ(reference.size(), opencl.size());
    for (std::size_t i = 0; i < std::min(reference.size(), opencl.size()); ++i) {
        d.add(i, (reference[i] - opencl[i]).norm() / s, kPositionTolerance);
    }
    return d;
}

Deviation compare_normals(const std::vector<Eigen::Vector3d>& reference,
                          const std::vector<Eigen::Vector3d>& opencl,
                          const std::vector<bool>& excluded = {}) {
    Deviation d;
    EXPECT_EQ(reference.size(), opencl.size());
    for (std::size_t i = 0; i < std::min(reference.size(), opencl.size()); ++i) {
        if (!excluded.empty() && excluded[i]) {
            ++d.excluded;
            continue;
        }
        const bool ambiguous = std::abs(reference[i].z()) < kHorizontalNormalZ;
        d.add(i,
              ambiguous ? cli::line_angle_between_deg(reference[i], opencl[i])
                        : cli::angle_between_deg(reference[i], opencl[i]),
              kAngleToleranceDeg);
    }
    return d;
}

Deviation compare_lines(const std::vector<Eigen::Vector3d>& reference,
                        const std::vector<Eigen::Vector3d>& opencl) {
    Deviation d;
    EXPECT_EQ(reference.size(), opencl.size());
    for (std::size_t i = 0; i < std::min(reference.size(), opencl.size()); ++i) {
        const bool both_zero = reference[i].isZero(0.0) && opencl[i].isZero(0.0);
        d.add(i, both_zero ? 0.0 : cli::line_angle_between_deg(reference[i], opencl[i]),
              kAngleToleranceDeg);
    }
    return d;
}

// Boundary labels: identical except where the reference's statistic is within the band.
Deviation compare_detection(const BoundaryDetection& reference, const BoundaryDetection& opencl,
                            const BoundaryParams& params) {
    Deviation d;
    EXPECT_EQ(reference.flags.size(), opencl.flags.size());
    for (std::size_t i = 0; i < std::min(reference.flags.size(), opencl.flags.size()); ++i) {
        EXPECT_EQ(reference.kept_count[i], opencl.kept_count[i]) << "point " << i;
        if (cli::boundary_decision_is_borderline(reference, params, i)) {
            ++d.excluded;
            continue;
        }
        d.add(i, reference.flags[i] == opencl.flags[i] ? 0.0 : 1.0, 0.0);
        if (reference.kept_count[i] == opencl.kept_count[i]) {
            EXPECT_NEAR(reference.largest_gap[i], opencl.largest_gap[i], kDecisionBand)
                << "point " << i;
        }
    }
    return d;
}

void expect_within(const Deviation& d, const std::string& what) {
    EXPECT_EQ(d.failures, 0u) << d.describe(what);
    std::printf("    %s\n", d.describe(what).c_str());
}

class StageEquivalence {
  public:
    explicit StageEquivalence(PointCloud input)
        : base_(std::move(input)),
          reference_(make_reference_backend()),
          opencl_(testing::shared_opencl_backend()) {
        s_ = estimate_spacing(base_, SpacingParams{}).spacing;
        params_ = RefineParams{}.resolve(s_);
    }

    void run() {
        base_.normals.clear();
        check_normals();
        check_boundary();
        check_normal_smoothing();
        check_position_smoothing();
        check_boundary_directions();
        check_boundary_positions();
    }

  private:
    PointCloud base_;
    std::unique_ptr<Backend> reference_;
    Backend& opencl_;
    double s_ = 0.0;
    RefineParams params_;
    std::vector<Eigen::Vector3d> directions_;

    // Both backends get the lists refine.cpp builds for this stage.
    void check_normals() {
        const NeighbourLists lists = radius_or_knn_lists(
            base_.positions, params_.normals.radius, static_cast<std::size_t>(params_.normals.k));
        std::vector<Eigen::Vector3d> ref, ocl;
        passes_of(*reference_).estimate_normals(base_.positions, lists, ref);
        passes_of(opencl_).estimate_normals(base_.positions, lists, ocl);
        const std::vector<bool> ties = cli::plane_choice_ties(
            base_.positions, lists, kPlaneScoreBand * s_ * s_, kAngleToleranceDeg);
        expect_within(compare_normals(ref, ocl, ties), "normals (deg)");
        base_.normals = ref;
    }

    void check_boundary() {
        compute_roof_blocks(base_, params_.boundary);
        PointCloud ref = base_, ocl = base_;
        const BoundaryDetection r = detect_boundary(ref, params_.boundary, *reference_);
        const BoundaryDetection o = detect_boundary(ocl, params_.boundary, opencl_);
        expect_within(compare_detection(r, o, params_.boundary), "boundary labels");
        base_.labels = ref.labels;
    }

    void check_normal_smoothing() {
        PointCloud ref = base_, ocl = base_;
        smooth_normals(ref, params_.normal_smoothing, *reference_);
        smooth_normals(ocl, params_.normal_smoothing, opencl_);
        expect_within(compare_normals(ref.normals, ocl.normals), "normal smoothing (deg)");
        base_.normals = ref.normals;
    }

    void check_position_smoothing() {
        PointCloud ref = base_, ocl = base_;
        smooth_positions(ref, params_.position_smoothing, *reference_);
        smooth_positions(ocl, params_.position_smoothing, opencl_);
        expect_within(compare_positions(ref.positions, ocl.positions, s_),
                      "position smoothing (s)");
        base_.positions = ref.positions;
    }

    void check_boundary_directions() {
        const auto ref =
            estimate_boundary_directions(base_, params_.boundary_direction, *reference_);
        const auto ocl = estimate_boundary_directions(base_, params_.boundary_direction, opencl_);
        expect_within(compare_lines(ref, ocl), "boundary directions (deg)");
        auto ref_smoothed = ref, ocl_smoothed = ref;
        smooth_boundary_directions(base_, ref_smoothed, params_.boundary_direction_smoothing,
                                   *reference_);
        smooth_boundary_directions(base_, ocl_smoothed, params_.boundary_direction_smoothing,
                                   opencl_);
        expect_within(compare_lines(ref_smoothed, ocl_smoothed),
                      "boundary direction smoothing (deg)");
        directions_ = ref_smoothed;
    }

    void check_boundary_positions() {
        PointCloud ref = base_, ocl = base_;
        InteriorFollowParams no_follow = params_.interior_follow;
        no_follow.enabled = false;
        smooth_boundary_positions(ref, directions_, params_.boundary_position_smoothing, no_follow,
                                  *reference_);
        smooth_boundary_positions(ocl, directions_, params_.boundary_position_smoothing, no_follow,
                                  opencl_);
        expect_within(compare_positions(ref.positions, ocl.positions, s_),
                      "boundary position smoothing (s)");
        check_follow(base_.positions, ref.positions);
    }

    // One follow-up pass on the same (before, after) pair.
    void check_follow(const std::vector<Eigen::Vector3d>& before,
                      const std::vector<Eigen::Vector3d>& after) {
        std::vector<std::uint8_t> flags(base_.size());
        for (std::size_t i = 0; i < base_.size(); ++i) flags[i] = is_boundary(base_.labels[i]);
        const NeighbourLists lists =
            interior_to_boundary_lists(before, flags, params_.interior_follow.radius);
        std::vector<Eigen::Vector3d> ref_out, ocl_out;
        std::vector<std::uint8_t> ref_followed, ocl_followed;
        passes_of(*reference_).follow_interior(before, after, lists, ref_out, ref_followed);
        passes_of(opencl_).follow_interior(before, after, lists, ocl_out, ocl_followed);
        Deviation d;
        std::size_t followed = 0;
        for (std::size_t q = 0; q < before.size(); ++q) {
            followed += ref_followed[q];
            if (cli::follow_decision_is_borderline(before, after, lists, q,
                                                   kPositionTolerance * s_)) {
                ++d.excluded;
                continue;
            }
            d.add(q, (ref_out[q] - ocl_out[q]).norm() / s_, kPositionTolerance);
            d.add(q, ref_followed[q] == ocl_followed[q] ? 0.0 : 1.0, kPositionTolerance);
        }
        expect_within(d, "interior follow-up (s), " + std::to_string(followed) + " followed");
    }
};

class SyntheticEquivalence : public ::testing::TestWithParam<std::size_t> {};

TEST_P(SyntheticEquivalence, EveryStageMatchesTheReference) {
    NamedCloud input = testing::synthetic_inputs().at(GetParam());
    SCOPED_TRACE(input.name);
    std::printf("  %s (%zu points)\n", input.name.c_str(), input.cloud.size());
    StageEquivalence(std::move(input.cloud)).run();
}

INSTANTIATE_TEST_SUITE_P(Scenes, SyntheticEquivalence, ::testing::Range<std::size_t>(0, 8));

class RealBuildingEquivalence : public ::testing::TestWithParam<std::size_t> {};

TEST_P(RealBuildingEquivalence, EveryStageMatchesTheReference) {
    std::vector<NamedCloud> inputs = testing::real_building_inputs();
    ASSERT_EQ(inputs.size(), 12u) << "expected the 12 buildings of " LIDAR_REFINE_DATA_DIR;
    NamedCloud& input = inputs.at(GetParam());
    SCOPED_TRACE(input.name);
    std::printf("  %s (%zu points)\n", input.name.c_str(), input.cloud.size());
    StageEquivalence(std::move(input.cloud)).run();
}

INSTANTIATE_TEST_SUITE_P(Buildings, RealBuildingEquivalence, ::testing::Range<std::size_t>(0, 12));

class RandomCloudEquivalence : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(RandomCloudEquivalence, EveryStageMatchesTheReference) {
    NamedCloud input = testing::random_cloud(6000, GetParam());
    SCOPED_TRACE(input.name);  // the seed is in the name
    std::printf("  %s\n", input.name.c_str());
    StageEquivalence(std::move(input.cloud)).run();
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomCloudEquivalence, ::testing::Values(1u, 2u, 3u));

// More kept neighbours than the private sort holds (LR_BOUNDARY_SORT_CAP) takes the kernel's
// O(k^2) path; it must agree with the reference as the sorted path does.
TEST(BoundaryEquivalence, NeighbourhoodsAboveTheSortCapMatch) {
    NamedCloud input = testing::random_cloud(3000, 11);
    PointCloud cloud = std::move(input.cloud);
    const double s = estimate_spacing(cloud, SpacingParams{}).spacing;
    RefineParams params;
    params.boundary.min_neighbours = LR_BOUNDARY_SORT_CAP + 36;
    // Metres: keep the sloped and the farther neighbours too, so most rows pass the cap.
    params.boundary.height_tolerance = 10.0;
    params.boundary.max_radius = 10.0;
    const RefineParams p = params.resolve(s);
    auto reference = make_reference_backend();
    estimate_normals(cloud, p.normals, *reference);
    PointCloud ref = cloud, ocl = cloud;
    const BoundaryDetection r = detect_boundary(ref, p.boundary, *reference);
    const BoundaryDetection o = detect_boundary(ocl, p.boundary, testing::shared_opencl_backend());
    std::size_t above_cap = 0;
    for (const std::int32_t kept : r.kept_count) above_cap += kept > LR_BOUNDARY_SORT_CAP;
    EXPECT_GT(above_cap, cloud.size() / 2) << "the case must exercise the unsorted path";
    expect_within(compare_detection(r, o, p.boundary), "boundary labels above the sort cap");
}

// Boundary points moved by up to 0.8 s push many interior points: the follow-up decides the
// same for every point outside the decision band, and moves them by the same vectors.
TEST(FollowEquivalence, LargeBoundaryMovesPushTheSameInteriorPoints) {
    NamedCloud input = testing::random_cloud(5000, 21);
    const std::vector<Eigen::Vector3d>& before = input.cloud.positions;
    std::vector<Eigen::Vector3d> after = before;
    std::vector<std::uint8_t> boundary(before.size(), 0);
    std::mt19937_64 rng(21);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const double s = estimate_spacing(input.cloud, SpacingParams{}).spacing;
    for (std::size_t i = 0; i < before.size(); ++i) {
        if (i % 7 != 0) continue;
        boundary[i] = 1;
        after[i] += 0.8 * s * Eigen::Vector3d(unit(rng), unit(rng), 0.2 * unit(rng));
    }
    const NeighbourLists lists = interior_to_boundary_lists(before, boundary, 2.0 * s);
    std::vector<Eigen::Vector3d> ref_out, ocl_out;
    std::vector<std::uint8_t> ref_followed, ocl_followed;
    passes_of(*make_reference_backend())
        .follow_interior(before, after, lists, ref_out, ref_followed);
    passes_of(testing::shared_opencl_backend())
        .follow_interior(before, after, lists, ocl_out, ocl_followed);
    std::size_t followed = 0, mismatched = 0;
    for (std::size_t q = 0; q < before.size(); ++q) {
        followed += ref_followed[q];
        if (ref_followed[q] != ocl_followed[q]) ++mismatched;
        EXPECT_LE((ref_out[q] - ocl_out[q]).norm(), kPositionTolerance * s) << "point " << q;
    }
    EXPECT_GT(followed, before.size() / 20) << "the case must push many interior points";
    EXPECT_EQ(mismatched, 0u);
}

// The whole smoothing step, from the raw cloud: both backends run every stage on their own
// results, so labels must agree without help. The scenes carry noise: on noise-free symmetric
// roofs exact ties of the plane choice are decided by rounding in both backends, and a whole
// run cannot exclude them (the stage tests above do, by rule).
class EndToEndEquivalence : public ::testing::TestWithParam<std::size_t> {};

TEST_P(EndToEndEquivalence, WholeStepMatchesTheReference) {
    NamedCloud input = testing::noisy_synthetic_inputs().at(GetParam());
    SCOPED_TRACE(input.name);
    PointCloud ref = input.cloud, ocl = input.cloud;
    const SmoothingReport r = refine_point_cloud(ref, RefineParams{}, *make_reference_backend(),
                                                 RefineSteps::smoothing_only())
                                  .smoothing;
    const SmoothingReport o =
        refine_point_cloud(ocl, RefineParams{}, testing::shared_opencl_backend(),
                           RefineSteps::smoothing_only())
            .smoothing;
    EXPECT_EQ(r.boundary_points, o.boundary_points);
    EXPECT_EQ(r.roof_blocks, o.roof_blocks);
    EXPECT_EQ(ref.labels, ocl.labels);
    expect_within(compare_positions(ref.positions, ocl.positions, r.spacing),
                  input.name + " end to end positions (s)");
    expect_within(compare_normals(ref.normals, ocl.normals), input.name + " end to end normals");
}

INSTANTIATE_TEST_SUITE_P(Scenes, EndToEndEquivalence, ::testing::Range<std::size_t>(0, 7));

// algorithm.md D1: UTM-size coordinates are shifted to a local frame on load, so the engine gives
// the same result at (5e5, 4e6) as at the origin.
TEST(UtmEquivalence, SameResultAtUtmOffsetsAsAtTheOrigin) {
    SceneOptions at_origin;
    at_origin.sampling = Sampling::kJitter;
    at_origin.noise_sigma = 0.05;
    at_origin.target_points = 8000;
    SceneOptions at_utm = at_origin;
    at_utm.offset = Eigen::Vector3d(5.0e5, 4.0e6, 0.0);
    PointCloud origin = make_scene("tile", at_origin).cloud;
    PointCloud utm = make_scene("tile", at_utm).cloud;
    ASSERT_EQ(origin.size(), utm.size());
    Backend& opencl = testing::shared_opencl_backend();
    const SmoothingReport a =
        refine_point_cloud(origin, RefineParams{}, opencl, RefineSteps::smoothing_only()).smoothing;
    const SmoothingReport b =
        refine_point_cloud(utm, RefineParams{}, opencl, RefineSteps::smoothing_only()).smoothing;
    EXPECT_EQ(origin.labels, utm.labels);
    EXPECT_GT(a.boundary_points, 0u);
    std::vector<Eigen::Vector3d> world_origin(origin.size()), world_utm(utm.size());
    for (std::size_t i = 0; i < origin.size(); ++i) {
        world_origin[i] = origin.world(i) + at_utm.offset;
        world_utm[i] = utm.world(i);
    }
    expect_within(compare_positions(world_origin, world_utm, a.spacing), "UTM positions (s)");
    expect_within(compare_normals(origin.normals, utm.normals), "UTM normals (deg)");
    EXPECT_NEAR(a.spacing, b.spacing, 1e-9 * a.spacing);
}

}  // namespace
}  // namespace lidar_refine
