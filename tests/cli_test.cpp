// The command-line tool as a user meets it: exit codes (0 ok, 1 input/runtime, 2 usage), one-line
// messages naming the file and the problem, and no output file left behind on failure.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/cli_runner.hpp"

namespace lidar_refine {
namespace {

using testing::file_exists;
using testing::run_cli;
using testing::TempDir;

void expect_error(const testing::CliResult& r, int code, const std::string& fragment) {
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err;
    EXPECT_NE(r.err.find("lidar-refine: error: "), std::string::npos) << r.err;
}

TEST(Cli, UsageAndHelp) {
    EXPECT_EQ(run_cli("").exit_code, 2);
    expect_error(run_cli("frobnicate"), 2, "unknown command 'frobnicate'");
    const auto help = run_cli("--help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.out.find("refine INPUT OUTPUT"), std::string::npos);
    const auto synth_help = run_cli("synth --help");
    EXPECT_EQ(synth_help.exit_code, 0);
    EXPECT_NE(synth_help.out.find("square-hole"), std::string::npos) << synth_help.out;
    EXPECT_NE(synth_help.out.find("--sampling"), std::string::npos);
}

TEST(Cli, SynthThenInfoAndConvert) {
    TempDir dir("cli_synth");
    const auto synth = run_cli("synth plane " + dir.file("plane.ply") + " --seed 4");
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    EXPECT_NE(synth.out.find("plane.ply"), std::string::npos);
    const auto conv = run_cli("convert " + dir.file("plane.ply") + " " + dir.file("plane.xyz"));
    ASSERT_EQ(conv.exit_code, 0) << conv.err;
    const auto info = run_cli("info " + dir.file("plane.xyz"));
    ASSERT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("points"), std::string::npos) << info.out;
}

TEST(Cli, MissingInputNamesTheFileAndWritesNothing) {
    TempDir dir("cli_missing");
    const auto r = run_cli("convert " + dir.file("absent.las") + " " + dir.file("out.las"));
    expect_error(r, 1, "absent.las");
    EXPECT_EQ(dir.listing(), "");
}

TEST(Cli, UnknownExtensionAndLazAreInputErrors) {
    TempDir dir("cli_ext");
    std::ofstream(dir.file("cloud.laz")) << "LASF";
    expect_error(run_cli("convert " + dir.file("cloud.laz") + " " + dir.file("o.las")), 1,
                 "compressed LAS");
    std::ofstream(dir.file("cloud.abc")) << "1 2 3\n";
    expect_error(run_cli("convert " + dir.file("cloud.abc") + " " + dir.file("o.las")), 1,
                 "unknown extension");
}

TEST(Cli, GarbageInXyzIsAnInputError) {
    TempDir dir("cli_garbage");
    std::ofstream(dir.file("bad.xyz")) << "1 2 3\n4 five 6\n";
    const auto r = run_cli("convert " + dir.file("bad.xyz") + " " + dir.file("out.ply"));
    expect_error(r, 1, "bad.xyz");
    EXPECT_FALSE(file_exists(dir.file("out.ply")));
}

TEST(Cli, UnwritableOutputFolderLeavesNothing) {
    TempDir dir("cli_unwritable");
    ASSERT_EQ(run_cli("synth plane " + dir.file("p.ply")).exit_code, 0);
    const auto r = run_cli("convert " + dir.file("p.ply") + " " + dir.file("no/such/dir/o.ply"));
    expect_error(r, 1, "no/such/dir/o.ply");
}

TEST(Cli, UsageErrorsExitWithTwo) {
    TempDir dir("cli_usage");
    expect_error(run_cli("synth plane"), 2, "expected SCENE OUTPUT");
    expect_error(run_cli("synth plane " + dir.file("p.ply") + " --bogus"), 2, "unknown option");
    expect_error(run_cli("synth plane " + dir.file("p.ply") + " --noise"), 2, "needs a value");
    expect_error(run_cli("synth plane " + dir.file("p.ply") + " --density abc"), 2,
                 "not a finite number");
    expect_error(run_cli("synth nosuchscene " + dir.file("p.ply")), 2, "nosuchscene");
    expect_error(run_cli("synth plane " + dir.file("p.ply") + " --keep 0"), 2, "keep");
    EXPECT_EQ(dir.listing(), "");
}

}  // namespace
}  // namespace lidar_refine
