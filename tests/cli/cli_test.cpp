// The command-line tool as a user meets it: exit codes (0 ok, 1 input/runtime, 2 usage), one-line
// messages naming the file and the problem, and no output file left behind on failure.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli/refine_job.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/opencl.hpp"
#include "support/cli_runner.hpp"
#include "support/las_fixtures.hpp"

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
    // The help names the thresholds `auto` applies, not figures of an older release.
    const auto refine_help = run_cli("refine --help");
    EXPECT_EQ(refine_help.exit_code, 0);
    EXPECT_NE(refine_help.out.find("the reference below " +
                                   std::to_string(kAutoCpuEngineMinimumPoints) + " points"),
              std::string::npos)
        << refine_help.out;
    EXPECT_NE(refine_help.out.find(std::to_string(kAutoCpuEngineMinimumPointsUncached) +
                                   " where no kernel binaries are kept"),
              std::string::npos)
        << refine_help.out;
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

TEST(CliRefine, SmoothingKeepsOtherClassesAndIsDeterministic) {
    TempDir dir("cli_refine");
    // The tile has ground (class 2) and buildings (class 6): only buildings are refined.
    ASSERT_EQ(run_cli("synth tile " + dir.file("tile.las") +
                      " --points 6000 --noise 0.05 --offset 500000 4000000 0 --quiet")
                  .exit_code,
              0);
    const std::string refine = "refine " + dir.file("tile.las") + " ";
    const auto first = run_cli(refine + dir.file("a.las") + " --steps smooth --backend serial " +
                               "--report " + dir.file("report.json"));
    ASSERT_EQ(first.exit_code, 0) << first.err;
    EXPECT_NE(first.out.find("a.las"), std::string::npos) << first.out;
    const auto second =
        run_cli(refine + dir.file("b.las") + " --steps smooth --backend serial" + " --quiet",
                "LIDAR_REFINE_THREADS=1");
    ASSERT_EQ(second.exit_code, 0) << second.err;
    EXPECT_TRUE(second.out.empty()) << second.out;
    const std::string a = testing::read_file_bytes(dir.file("a.las"));
    ASSERT_FALSE(a.empty());
    EXPECT_TRUE(a == testing::read_file_bytes(dir.file("b.las")))
        << "same input, different thread counts: output bytes differ";
    const PointCloud input = read_point_cloud(dir.file("tile.las"));
    const PointCloud output = read_point_cloud(dir.file("a.las"));
    ASSERT_EQ(output.size(), input.size());
    std::size_t ground = 0, moved_buildings = 0;
    for (std::size_t i = 0; i < input.size(); ++i) {
        const double moved = (output.world(i) - input.world(i)).norm();
        if (input.classification[i] == 2) {
            ++ground;
            EXPECT_EQ(moved, 0.0) << "ground point " << i << " moved";
        } else if (moved > 0.0) {
            ++moved_buildings;
        }
    }
    EXPECT_GT(ground, 1000u);
    EXPECT_GT(moved_buildings, 100u);  // noisy roofs are smoothed
    const std::string report = testing::read_file_bytes(dir.file("report.json"));
    for (const char* key : {"\"spacing_m\"", "\"boundary_points\"", "\"stages\"",
                            "\"normal_smoothing\"", "\"seconds\"", "\"theta_c_deg\""}) {
        EXPECT_NE(report.find(key), std::string::npos) << key << " missing in " << report;
    }
}

TEST(CliRefine, DefaultStepsInsertPointsAfterTheOriginals) {
    TempDir dir("cli_all_steps");
    ASSERT_EQ(run_cli("synth two-blocks " + dir.file("in.las") +
                      " --sampling scanlines --noise 0.05 --seed 7 --quiet")
                  .exit_code,
              0);
    const auto r = run_cli("refine " + dir.file("in.las") + " " + dir.file("out.las") +
                           " --backend serial --report " + dir.file("r.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const PointCloud input = read_point_cloud(dir.file("in.las"));
    const PointCloud output = read_point_cloud(dir.file("out.las"));
    ASSERT_GT(output.size(), input.size());
    EXPECT_EQ(output.original_count, output.size());  // a file read back has no inserted points
    ASSERT_EQ(output.labels.size(), output.size());
    for (std::size_t i = 0; i < input.size(); ++i) {
        ASSERT_TRUE(output.labels[i] == PointLabel::kInterior ||
                    output.labels[i] == PointLabel::kBoundary)
            << i;
    }
    for (std::size_t i = input.size(); i < output.size(); ++i) {
        ASSERT_TRUE(output.labels[i] == PointLabel::kInsertedInterior ||
                    output.labels[i] == PointLabel::kInsertedBoundary ||
                    output.labels[i] == PointLabel::kInsertedFeature)
            << i;
    }
    const std::string report = testing::read_file_bytes(dir.file("r.json"));
    EXPECT_NE(report.find("\"points_after_upsampling\""), std::string::npos) << report;
    EXPECT_NE(report.find("\"steps_run\": \"smooth upsample enhance\""), std::string::npos)
        << report;
}

TEST(CliRefine, RefusesBadStepsAndParameters) {
    TempDir dir("cli_refine_bad");
    ASSERT_EQ(run_cli("synth plane " + dir.file("p.ply") + " --quiet").exit_code, 0);
    const std::string refine = "refine " + dir.file("p.ply") + " " + dir.file("o.ply");
    expect_error(run_cli(refine + " --steps smooth,polish"), 2, "polish");
    expect_error(run_cli(refine + " --beta -1 --steps smooth"), 2, "beta");
    expect_error(run_cli(refine + " --spacing nan --steps smooth"), 2, "--spacing");
    expect_error(run_cli(refine + " --backend quantum --steps smooth"), 2, "quantum");
    expect_error(run_cli(refine + " --classes 6 --steps smooth"), 1, "no classification");
    EXPECT_FALSE(file_exists(dir.file("o.ply")));
}

// In-range values that used to explode or do nothing are usage errors naming the range: a
// spacing 2e9 times the data's (every row the whole cloud), gamma 1e-7 (nothing inserted),
// gamma_enhance 0.01 on a 0.5 m roof (minutes). --force accepts a far spacing.
TEST(CliRefine, LengthsFarFromTheSpacingAreRefused) {
    TempDir dir("cli_refine_lengths");
    ASSERT_EQ(run_cli("synth plane " + dir.file("p.ply") + " --density 1 --quiet").exit_code, 0);
    const std::string refine = "refine " + dir.file("p.ply") + " " + dir.file("o.ply");
    const auto far = run_cli(refine + " --spacing 1e9");
    expect_error(far, 2, "params: spacing.spacing = 1000000000 m is ");
    expect_error(far, 2, "a given spacing must be within 100x of the estimate (--force accepts");
    expect_error(run_cli(refine + " --gamma 1e-7"), 2,
                 "params: upsampling.gamma = 1e-07 is outside [0.05 s, 20 s] = [");
    expect_error(run_cli(refine + " --gamma-enhance 0.01"), 2, "enhance.gamma_enhance = 0.01");
    expect_error(run_cli(refine + " --gamma 30"), 2, "upsampling.gamma = 30");
    EXPECT_FALSE(file_exists(dir.file("o.ply")));
    const auto forced =
        run_cli(refine + " --spacing 150 --force --steps smooth --backend serial --quiet");
    EXPECT_EQ(forced.exit_code, 0) << forced.err;
    const auto near = run_cli(refine + " --spacing 1.5 --backend serial --quiet");
    EXPECT_EQ(near.exit_code, 0) << near.err;
}

// A run whose neighbour lists would not fit stops before building them, saying how much it
// needs and what to change; --max-memory sets the limit.
TEST(CliRefine, RunsThatWouldNotFitStopBeforeTheLists) {
    TempDir dir("cli_refine_memory");
    ASSERT_EQ(run_cli("synth plane " + dir.file("p.ply") + " --quiet").exit_code, 0);
    const std::string refine = "refine " + dir.file("p.ply") + " " + dir.file("o.ply");
    const auto r = run_cli(refine + " --spacing 0.5 --max-memory 0.0001 --beta 10");
    expect_error(r, 1, "refine: the smoothing step would need about ");
    expect_error(r, 1,
                 "neighbours per point within 10 m = 20 s); the limit is 0.0001 GB: lower "
                 "--beta, refine the cloud in parts, or raise --max-memory");
    EXPECT_FALSE(file_exists(dir.file("o.ply")));
    expect_error(run_cli(refine + " --max-memory -1"), 2, "max_memory_gb = -1");
    EXPECT_EQ(run_cli(refine + " --max-memory 1 --steps smooth --quiet").exit_code, 0);
}

// A 1,450-point wall with one point 20 km away: the spacing (13.79 m before the neighbour check)
// made `--steps smooth` run 20.7 s; now it is the wall's and the run takes a fraction of a second
// (ctest's timeout holds the bound, not an assertion on the clock).
TEST(CliRefine, AWallWithAFarOutlierSmoothsQuickly) {
    TempDir dir("cli_refine_wall");
    {
        std::ofstream wall(dir.file("wall.xyz"));
        for (int c = 0; c < 58; ++c) {
            for (int r = 0; r < 25; ++r) wall << 0.25 * c << " 0 " << 0.25 * r << "\n";
        }
        wall << "20000 15 3\n";
    }
    const auto r = run_cli("refine " + dir.file("wall.xyz") + " " + dir.file("o.xyz") +
                           " --steps smooth --backend serial");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("the neighbour distances give 0.2216 m"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("spacing 0.2216 m"), std::string::npos) << r.out;
}

TEST(CliRefine, TinyInputsFinishWithDefinedResults) {
    TempDir dir("cli_tiny");
    std::ofstream(dir.file("one.xyz")) << "500000.0 4000000.0 12.0\n";
    std::ofstream(dir.file("dups.xyz")) << "1 1 1\n1 1 1\n1 1 1\n2 1 1\n";
    for (const char* name : {"one", "dups"}) {
        const auto r =
            run_cli("refine " + dir.file(std::string(name) + ".xyz") + " " +
                    dir.file(std::string(name) + "_out.xyz") + " --steps smooth --backend serial");
        EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
        EXPECT_TRUE(file_exists(dir.file(std::string(name) + "_out.xyz"))) << name;
    }
}

}  // namespace
}  // namespace lidar_refine

namespace lidar_refine {
namespace {

// Which backend a user gets, in a build with or without the OpenCL engine.
TEST(Cli, BackendChoiceMatchesTheBuild) {
    testing::TempDir dir("cli_backend_choice");
    ASSERT_EQ(testing::run_cli("synth plane " + dir.file("p.ply") + " --seed 2").exit_code, 0);
    const std::string refine = "refine " + dir.file("p.ply") + " " + dir.file("o.ply") +
                               " --steps smooth --quiet --backend ";
    const auto serial = testing::run_cli(refine + "serial");
    EXPECT_EQ(serial.exit_code, 0) << serial.err;
    if (LIDAR_REFINE_WITH_OPENCL) return;  // the OpenCL tests cover the engine's choice
    std::filesystem::remove(dir.file("o.ply"));
    const auto opencl = testing::run_cli(refine + "opencl");
    EXPECT_EQ(opencl.exit_code, 1) << opencl.err;
    EXPECT_NE(opencl.err.find("LIDAR_REFINE_WITH_OPENCL=OFF"), std::string::npos) << opencl.err;
    EXPECT_FALSE(testing::file_exists(dir.file("o.ply")));
    const auto fallback = testing::run_cli(refine + "auto", "LIDAR_REFINE_REQUIRE_OPENCL=0");
    EXPECT_EQ(fallback.exit_code, 0) << fallback.err;
    EXPECT_NE(fallback.err.find("using the serial reference backend"), std::string::npos)
        << fallback.err;
    const auto devices = testing::run_cli("devices");
    EXPECT_NE(devices.out.find("no OpenCL device"), std::string::npos) << devices.out;
}

}  // namespace
}  // namespace lidar_refine

namespace lidar_refine {
namespace {

using testing::run_cli;
using testing::TempDir;

void expect_failure(const testing::CliResult& r, const std::string& fragment) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err;
}

// Outputs are checked before the input is read: an input that does not exist is never reached.
TEST(CliOutputs, BadOutputsAreRefusedBeforeTheWork) {
    TempDir dir("cli_outputs_first");
    const std::string absent = dir.file("absent.ply");
    expect_failure(run_cli("refine " + absent + " " + dir.file("out.foo")), "'.foo'");
    expect_failure(run_cli("convert " + absent + " " + dir.file("out.foo")), "'.foo'");
    std::filesystem::create_directory(dir.file("folder.ply"));
    expect_failure(run_cli("refine " + absent + " " + dir.file("folder.ply")), "is a folder");
    expect_failure(run_cli("refine " + absent + " " + dir.file("o.ply") + " --report " +
                           dir.file("no/such/dir/r.json")),
                   "r.json");
    ASSERT_EQ(run_cli("synth plane " + dir.file("p.ply") + " --quiet").exit_code, 0);
    // With a readable input too, an unwritable report stops the run before the output exists.
    expect_failure(run_cli("refine " + dir.file("p.ply") + " " + dir.file("o.ply") +
                           " --steps smooth --report " + dir.file("no/such/dir/r.json")),
                   "r.json");
    EXPECT_EQ(dir.listing(), "folder.ply\np.ply\n");
}

// Finite but absurd coordinates (values near 1e308, a LAS scale of 1e300) are refused naming
// the input, instead of overflowing the spacing into "spacing (resolved) = inf".
TEST(CliInputs, AbsurdExtentsAreRefusedNamingTheInput) {
    TempDir dir("cli_absurd_extent");
    std::ofstream(dir.file("huge.xyz")) << "0 0 0\n1 0 0\n0 1 0\n1e300 1 0\n";
    const auto r = run_cli("refine " + dir.file("huge.xyz") + " " + dir.file("out.xyz"));
    expect_failure(r, "huge.xyz: the points span 1e+300 m along x");
    EXPECT_FALSE(testing::file_exists(dir.file("out.xyz")));
}

// A 0-point cloud is a valid file in every format: written by convert, read by info and by
// the readers as 0 points; refine refuses it (nothing to refine) and writes nothing.
TEST(CliInputs, ZeroPointFilesAreValidButNotRefined) {
    TempDir dir("cli_zero_points");
    std::ofstream(dir.file("empty.xyz")) << "# no points\n";
    for (const std::string name : {"zero.las", "zero.ply", "zero.xyz"}) {
        const auto converted = run_cli("convert " + dir.file("empty.xyz") + " " + dir.file(name));
        ASSERT_EQ(converted.exit_code, 0) << name << ": " << converted.err;
        EXPECT_EQ(read_point_cloud(dir.file(name)).size(), 0u) << name;
        const auto info = run_cli("info " + dir.file(name));
        EXPECT_EQ(info.exit_code, 0) << name << ": " << info.err;
        EXPECT_NE(info.out.find("points             0\n"), std::string::npos) << info.out;
        const auto refined = run_cli("refine " + dir.file(name) + " " + dir.file("out_" + name));
        expect_failure(refined, name + ": the cloud has no points; there is nothing to refine");
        EXPECT_FALSE(testing::file_exists(dir.file("out_" + name))) << name;
    }
}

// LAS scales that put the points absurdly far apart are blamed on the input, not the output:
// 1e300 overflows the coordinate range (the reader refuses it), 1e10 gives finite coordinates
// 1e19 m apart (refine refuses them). info describes the second file and says what refine
// would refuse, exit 0.
TEST(CliInputs, HugeLasScalesAreBlamedOnTheInput) {
    TempDir dir("cli_huge_scale");
    for (const double scale : {1e300, 1e10}) {
        test::LasFileBuilder builder(2, 1);
        builder.set_scale(Eigen::Vector3d::Constant(scale));
        builder.add_random_records(20, 5);
        test::write_bytes(dir.file("huge.las"), builder.bytes());
        const auto refined = run_cli("refine " + dir.file("huge.las") + " " + dir.file("out.las"));
        expect_failure(refined, dir.file("huge.las"));
        expect_failure(refined,
                       scale > 1e100 ? "overflow the coordinate range" : "the points span");
        EXPECT_EQ(refined.err.find("out.las"), std::string::npos) << refined.err;
        EXPECT_FALSE(testing::file_exists(dir.file("out.las")));
    }
    const auto info = run_cli("info " + dir.file("huge.las"));
    EXPECT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("spacing (all)      undefined\nproblem            "), std::string::npos)
        << info.out;
    EXPECT_NE(info.out.find("the points span"), std::string::npos) << info.out;
}

TEST(CliInputs, DevicesAndPipesAreNotRead) {
    TempDir dir("cli_devices");
    std::filesystem::create_symlink("/dev/zero", dir.file("zero.xyz"));
    std::filesystem::create_symlink("/dev/zero", dir.file("zero.ply"));
    expect_failure(run_cli("info " + dir.file("zero.xyz")), "zero.xyz' is not a regular file");
    expect_failure(run_cli("info " + dir.file("zero.ply")), "zero.ply' is not a regular file");
}

// A write stopped by the file size limit (SIGXFSZ ignored, EFBIG reported) or by SIGTERM leaves
// no temporary behind.
TEST(CliOutputs, InterruptedWritesLeaveNothingBehind) {
    TempDir dir("cli_interrupted");
    ASSERT_EQ(run_cli("synth tile " + dir.file("big.ply") + " --points 200000 --quiet").exit_code,
              0);
    const auto limited = run_cli("convert " + dir.file("big.ply") + " " + dir.file("o.ply"),
                                 "prlimit --fsize=200000");
    expect_failure(limited, "o.ply");
    EXPECT_EQ(dir.listing(), "big.ply\n");

    // SIGTERM while the temporary exists: poll for it, then stop the process. The script exits
    // 0 only when it saw the temporary and the tool died of the signal.
    std::ofstream(dir.file("stop.sh"))
        << "cd '" << dir.path() << "' || exit 3\n'" << LIDAR_REFINE_CLI_PATH
        << "' synth tile t.ply --points 4000000 --quiet & pid=$!\n"
        << "i=0\n"
        << "while [ ! -e t.ply.tmp-$pid ] && [ $i -lt 6000 ]; do sleep 0.005; i=$((i+1)); done\n"
        << "[ -e t.ply.tmp-$pid ] || exit 4\n"
        << "kill -TERM $pid; wait $pid; [ $? -eq 143 ] || exit 5\n";
    EXPECT_EQ(std::system(("sh '" + dir.file("stop.sh") + "'").c_str()), 0);
    std::filesystem::remove(dir.file("stop.sh"));
    const std::string listing = dir.listing();
    EXPECT_EQ(listing.find(".tmp-"), std::string::npos) << listing;
}

}  // namespace
}  // namespace lidar_refine

namespace lidar_refine {
namespace {

bool has(const std::string& text, const std::string& fragment) {
    return text.find(fragment) != std::string::npos;
}

// `bench` times every stage on the reference and, where a device exists, on the engine, and
// writes the same as JSON; bad flags are usage errors.
TEST(CliBench, TimesEveryStageOnEachBackend) {
    testing::TempDir dir("cli_bench");
    const auto run =
        testing::run_cli("bench --points 3000 --seed 2 --report " + dir.file("b.json"));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    for (const char* stage : {"spacing", "neighbour_lists", "boundary_detection",
                              "position_smoothing", "boundary_position_smoothing", "total"}) {
        EXPECT_TRUE(has(run.out, std::string("\n") + stage + " ")) << stage << "\n" << run.out;
    }
    const std::string report = testing::read_file_bytes(dir.file("b.json"));
    EXPECT_TRUE(has(report, "\"name\": \"neighbour_lists\"")) << report;
    EXPECT_TRUE(has(report, "\"serial_seconds\"")) << report;
    if (LIDAR_REFINE_WITH_OPENCL) {
        EXPECT_TRUE(has(run.out, "serial/opencl")) << run.out;
        EXPECT_TRUE(has(report, "\"opencl_seconds\"")) << report;
    } else {
        EXPECT_TRUE(has(run.out, "device: none")) << run.out;
        EXPECT_FALSE(has(report, "\"opencl_seconds\"")) << report;
    }
    EXPECT_EQ(testing::run_cli("bench --bogus").exit_code, 2);
    EXPECT_EQ(testing::run_cli("bench --points 3000 --steps nope").exit_code, 2);
    EXPECT_EQ(testing::run_cli("bench extra").exit_code, 2);
}

TEST(CliRefineJob, RefiningTheInputInPlaceGivesTheMergedCopysPoints) {
    TempDir dir("cli_refine_in_place");
    ASSERT_EQ(run_cli("synth gable " + dir.file("g.ply") + " --seed 5 --quiet").exit_code, 0);
    const PointCloud input = read_point_cloud(dir.file("g.ply"));
    cli::RefineCommandOptions options;
    options.backend = "serial";
    const cli::CheckedRefineOptions checked = cli::check_refine_options(options);
    cli::RefineRun copied_run;
    const PointCloud copied = cli::refine_selected_points(input, options, checked, {}, copied_run);
    cli::RefineRun in_place_run;
    PointCloud given_up = input;
    const PointCloud in_place =
        cli::refine_selected_points(std::move(given_up), options, checked, {}, in_place_run);
    ASSERT_GT(copied.size(), input.size());  // points were inserted
    EXPECT_EQ(in_place.original_count, copied.original_count);
    EXPECT_TRUE(in_place.origin == copied.origin);
    EXPECT_TRUE(in_place.positions == copied.positions);
    EXPECT_TRUE(in_place.normals == copied.normals);
    EXPECT_TRUE(in_place.labels == copied.labels);
    EXPECT_TRUE(in_place.roof_blocks == copied.roof_blocks);
    EXPECT_TRUE(in_place.classification == copied.classification);
    EXPECT_TRUE(in_place.source_index == copied.source_index);
    EXPECT_EQ(in_place_run.output_points, copied_run.output_points);
    EXPECT_EQ(in_place_run.selected_points, input.size());
}

}  // namespace
}  // namespace lidar_refine
