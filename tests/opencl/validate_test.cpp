// `lidar-refine validate`'s comparison (cli/stage_validation.hpp) on PoCL: every stage of the
// synthetic scenes and of a real building sample is within the equivalence tolerances, and a
// stage whose candidate output a test perturbs fails, naming that stage and the altered point.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "cli/class_selection.hpp"
#include "cli/stage_validation.hpp"
#include "cli/validation_report.hpp"
#include "lidar_refine/io.hpp"
#include "support/opencl_fixtures.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

using cli::StageComparison;
using cli::ValidationResult;

ValidationResult validate(const PointCloud& cloud, const RefineSteps& steps,
                          const cli::StagePerturbation& perturb = {}) {
    const auto reference = make_reference_backend();
    return cli::validate_stages(cloud, RefineParams{}, steps, passes_of(*reference),
                                passes_of(testing::shared_opencl_backend()), perturb);
}

const StageComparison& stage_named(const ValidationResult& result, const std::string& name) {
    for (const auto& stage : result.stages) {
        if (stage.name == name) return stage;
    }
    throw std::runtime_error("no stage " + name);
}

std::string describe(const ValidationResult& result) {
    std::string text;
    for (const auto& stage : result.stages) {
        text += stage.name + (stage.passed ? " ok" : " FAIL") + " pos " +
                std::to_string(stage.positions.max) + " mm, nrm " +
                std::to_string(stage.normals.max) + " deg, dir " +
                std::to_string(stage.directions.max) + " deg, labels " +
                std::to_string(stage.label_disagreements) + " " + stage.note + "\n";
    }
    return text;
}

void expect_every_stage_passes(const ValidationResult& result) {
    EXPECT_TRUE(result.passed()) << describe(result);
    for (const auto& stage : result.stages) EXPECT_GT(stage.points, 0u) << stage.name;
}

TEST(ValidateStages, SyntheticScenesPassEveryStage) {
    for (const char* name : {"gable", "square-hole", "two-blocks"}) {
        SCOPED_TRACE(name);
        const PointCloud cloud = make_scene(name, SceneOptions{}).cloud;
        const ValidationResult result = validate(cloud, RefineSteps{});
        expect_every_stage_passes(result);
        // Smoothing, boundary and follow-up stages, then the three up-sampling passes.
        EXPECT_EQ(result.stages.size(), 11u) << describe(result);
        EXPECT_EQ(result.points, cloud.size());
    }
}

TEST(ValidateStages, NoisyTilePassesTheSmoothingStages) {
    SceneOptions options;
    options.target_points = 8000;
    options.sampling = Sampling::kJitter;
    options.noise_sigma = 0.05;
    const PointCloud cloud = make_scene("tile", options).cloud;
    const ValidationResult result = validate(cloud, RefineSteps::smoothing_only());
    expect_every_stage_passes(result);
    EXPECT_EQ(result.stages.size(), 8u) << describe(result);
}

// The smallest real LAS sample's building points (class 6, the command's default rule), read
// from the file as a user's would be.
TEST(ValidateStages, RealHouseSamplePassesEveryStage) {
    const PointCloud file =
        read_point_cloud(std::string(LIDAR_REFINE_DATA_DIR) + "/house_lastools.las");
    const PointCloud building = select_points(file, select_points_by_class(file, {}, false));
    ASSERT_GT(building.size(), 5000u);
    expect_every_stage_passes(validate(building, RefineSteps{}));
}

// Two single buildings cut from the other samples (delft: AHN3, 8 points/m^2; zurich: 26
// points/m^2), smoothing stages only to keep the suite quick.
TEST(ValidateStages, RealBuildingsPassTheSmoothingStages) {
    for (const char* name : {"delft_ahn3_1.xyz", "zurich_1.xyz"}) {
        SCOPED_TRACE(name);
        const PointCloud cloud =
            read_point_cloud(std::string(LIDAR_REFINE_DATA_DIR) + "/buildings/" + name);
        expect_every_stage_passes(validate(cloud, RefineSteps::smoothing_only()));
    }
}

TEST(ValidateStages, APointMovedAfterPositionSmoothingFailsThatStage) {
    const PointCloud cloud = make_scene("gable", SceneOptions{}).cloud;
    const std::size_t moved = cloud.size() / 3;
    const auto perturb = [&](const std::string& stage, PointCloud& candidate,
                             std::vector<Eigen::Vector3d>&) {
        if (stage == "position_smoothing") candidate.positions[moved].z() += 0.05;
    };
    const ValidationResult result = validate(cloud, RefineSteps::smoothing_only(), perturb);
    EXPECT_FALSE(result.passed());
    for (const auto& stage : result.stages) {
        EXPECT_EQ(stage.passed, stage.name != "position_smoothing") << describe(result);
    }
    const StageComparison& failed = stage_named(result, "position_smoothing");
    EXPECT_EQ(failed.positions.over_tolerance, 1u);
    EXPECT_NEAR(failed.positions.max, 50.0, 1e-3);
    ASSERT_FALSE(failed.worst.empty());
    EXPECT_EQ(failed.worst.front().index, moved);
    EXPECT_EQ(failed.worst.front().quantity, cli::Quantity::kPosition);
    EXPECT_NEAR(failed.worst.front().candidate.z() - failed.worst.front().reference.z(), 0.05,
                1e-6);
}

// What the command prints for a failing stage: its name, and the worst point by index with the
// values on each side.
TEST(ValidateStages, TheFailureReportNamesTheStageAndThePoint) {
    const PointCloud cloud = make_scene("plane", SceneOptions{}).cloud;
    const auto perturb = [&](const std::string& stage, PointCloud& candidate,
                             std::vector<Eigen::Vector3d>&) {
        if (stage == "normal_smoothing") candidate.normals[42] = Eigen::Vector3d(0.0, 0.6, 0.8);
    };
    const ValidationResult result = validate(cloud, RefineSteps::smoothing_only(), perturb);
    cli::ValidationInput input;
    input.path = "plane";
    input.file_points = cloud.size();
    std::FILE* out = std::tmpfile();
    ASSERT_NE(out, nullptr);
    cli::print_validation_failures(out, input, result);
    std::rewind(out);
    std::string text(4096, '\0');
    text.resize(std::fread(&text[0], 1, text.size(), out));
    std::fclose(out);
    std::printf("%s", text.c_str());
    EXPECT_EQ(text.rfind("FAIL normal_smoothing: 0 positions, 1 normals", 0), 0u) << text;
    EXPECT_NE(text.find("point 42 at ("), std::string::npos) << text;
    EXPECT_NE(text.find("normal 36.8699 deg"), std::string::npos) << text;
    EXPECT_EQ(text.find("FAIL", 1), std::string::npos) << "one stage fails:\n" << text;
    const std::string json = cli::format_validation_report(input, result);
    EXPECT_NE(json.find("\"passed\": false"), std::string::npos) << json;
}

TEST(ValidateStages, AFlippedBoundaryLabelFailsBoundaryDetection) {
    const PointCloud cloud = make_scene("square-hole", SceneOptions{}).cloud;
    const std::size_t flipped = 7;
    const auto perturb = [&](const std::string& stage, PointCloud& candidate,
                             std::vector<Eigen::Vector3d>&) {
        if (stage != "boundary_detection") return;
        PointLabel& label = candidate.labels[flipped];
        label = is_boundary(label) ? PointLabel::kInterior : PointLabel::kBoundary;
    };
    const ValidationResult result = validate(cloud, RefineSteps::smoothing_only(), perturb);
    EXPECT_FALSE(result.passed());
    const StageComparison& failed = stage_named(result, "boundary_detection");
    EXPECT_FALSE(failed.passed);
    EXPECT_EQ(failed.label_disagreements, 1u);
    ASSERT_FALSE(failed.worst.empty());
    EXPECT_EQ(failed.worst.front().index, flipped);
    EXPECT_TRUE(stage_named(result, "normal_smoothing").passed)
        << "the chain takes the reference's";
}

TEST(ValidateStages, ATurnedDirectionFailsDirectionSmoothing) {
    const PointCloud cloud = make_scene("two-blocks", SceneOptions{}).cloud;
    std::size_t turned = 0;
    const auto perturb = [&](const std::string& stage, PointCloud&,
                             std::vector<Eigen::Vector3d>& directions) {
        if (stage != "boundary_direction_smoothing") return;
        const auto it = std::find_if(directions.begin(), directions.end(),
                                     [](const Eigen::Vector3d& d) { return !d.isZero(0.0); });
        turned = static_cast<std::size_t>(it - directions.begin());
        *it = Eigen::Vector3d(-it->y(), it->x(), it->z()).normalized();
    };
    const ValidationResult result = validate(cloud, RefineSteps::smoothing_only(), perturb);
    const StageComparison& failed = stage_named(result, "boundary_direction_smoothing");
    EXPECT_FALSE(failed.passed);
    EXPECT_EQ(failed.directions.over_tolerance, 1u);
    ASSERT_FALSE(failed.worst.empty());
    EXPECT_EQ(failed.worst.front().index, turned);
    EXPECT_TRUE(stage_named(result, "boundary_direction_estimation").passed);
}

}  // namespace
}  // namespace lidar_refine
