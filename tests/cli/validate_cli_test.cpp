// `lidar-refine validate` as a user runs it: on a small synthetic file it passes (exit 0) and
// writes a JSON report with one entry per stage; a missing file, or a build without the OpenCL
// engine, is an error (exit 1) with a message saying why.

#include <gtest/gtest.h>

#include <string>

#include "support/cli_runner.hpp"

namespace lidar_refine {
namespace {

using testing::run_cli;
using testing::TempDir;

bool has(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

std::size_t count_of(const std::string& text, const std::string& part) {
    std::size_t count = 0;
    for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++count;
    return count;
}

TEST(CliValidate, HelpNamesTheOptions) {
    const auto help = run_cli("validate --help");
    EXPECT_EQ(help.exit_code, 0);
    for (const char* flag : {"--device", "--report", "--classes", "--quiet", "--spacing"}) {
        EXPECT_TRUE(has(help.out, flag)) << flag << "\n" << help.out;
    }
    EXPECT_FALSE(has(help.out, "--backend")) << "validate always compares with the engine";
}

TEST(CliValidate, ASmallSyntheticFilePassesAndIsReported) {
    TempDir dir("cli_validate");
    ASSERT_EQ(run_cli("synth gable " + dir.file("g.ply") + " --points 3000 --seed 3").exit_code, 0);
    const auto run = run_cli("validate " + dir.file("g.ply") + " --report " + dir.file("v.json"));
    if (!LIDAR_REFINE_WITH_OPENCL) {
        EXPECT_EQ(run.exit_code, 1) << run.out;
        EXPECT_TRUE(has(run.err, "LIDAR_REFINE_WITH_OPENCL=OFF")) << run.err;
        EXPECT_FALSE(testing::file_exists(dir.file("v.json")));
        return;
    }
    ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
    for (const char* stage :
         {"normal_estimation", "boundary_detection", "position_smoothing",
          "boundary_direction_smoothing", "interior_follow", "feature_enhancing"}) {
        EXPECT_TRUE(has(run.out, std::string("\n") + stage + " ")) << stage << "\n" << run.out;
    }
    EXPECT_TRUE(has(run.out, "every stage within tolerance")) << run.out;
    const std::string report = testing::read_file_bytes(dir.file("v.json"));
    // 2 host stages (spacing, roof blocks), 8 compared smoothing stages, 3 up-sampling passes.
    EXPECT_EQ(count_of(report, "\"name\": "), 13u) << report;
    EXPECT_TRUE(has(report, "\"passed\": true")) << report;
    EXPECT_TRUE(has(report, "\"name\": \"position_smoothing\"")) << report;
    EXPECT_TRUE(has(report, "\"position_mm_p999\"")) << report;

    const auto quiet = run_cli("validate " + dir.file("g.ply") + " --steps smooth --quiet");
    EXPECT_EQ(quiet.exit_code, 0) << quiet.err;
    EXPECT_EQ(quiet.out, "");
}

TEST(CliValidate, MissingInputIsAnError) {
    TempDir dir("cli_validate_missing");
    const auto run = run_cli("validate " + dir.file("none.las"));
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_FALSE(run.err.empty());
    EXPECT_EQ(run_cli("validate").exit_code, 2);
    EXPECT_EQ(run_cli("validate a.las b.las").exit_code, 2);
    EXPECT_EQ(run_cli("validate a.las --bogus").exit_code, 2);
}

}  // namespace
}  // namespace lidar_refine
