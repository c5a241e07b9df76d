// `lidar-refine refine INPUT... --output-dir DIR`: a batch refines every file it can, reports
// the ones it cannot without stopping, writes each output whole, resumes with --skip-existing,
// and gives the bytes a single-file refine gives, on any number of jobs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli_runner.hpp"

namespace lidar_refine {
namespace {

using testing::file_exists;
using testing::read_file_bytes;
using testing::run_cli;
using testing::TempDir;

const char* const kSmooth = " --steps smooth --backend serial";

void synth(const std::string& scene, const std::string& path, const std::string& seed) {
    ASSERT_EQ(run_cli("synth " + scene + " " + path + " --seed " + seed + " --quiet").exit_code, 0)
        << path;
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

std::size_t count_of(const std::string& text, const std::string& fragment) {
    std::size_t count = 0;
    for (auto at = text.find(fragment); at != std::string::npos; at = text.find(fragment, at + 1)) {
        ++count;
    }
    return count;
}

// A folder of three clouds, the middle one (by name) corrupt.
class BatchFolder : public ::testing::Test {
  protected:
    void SetUp() override {
        std::filesystem::create_directory(dir_.file("in"));
        synth("gable", in("a.ply"), "1");
        write_text(in("b.las"), "LASF but not really a LAS file");
        synth("plane", in("c.las"), "3");
        write_text(in("notes.txt"), "a survey note, not a cloud: folders skip .txt");
    }
    std::string in(const std::string& name) const { return dir_.file("in/" + name); }
    std::string out(const std::string& name) const { return dir_.file("out/" + name); }
    TempDir dir_{"cli_batch"};
};

TEST_F(BatchFolder, RefinesTheGoodFilesReportsTheBadOneAndResumes) {
    const std::string batch = "refine " + dir_.file("in") + " --output-dir " + dir_.file("out") +
                              kSmooth + " --report " + dir_.file("batch.json");
    const auto first = run_cli(batch);
    EXPECT_EQ(first.exit_code, 1) << "one file failed: the status must say so\n" << first.err;
    EXPECT_NE(first.err.find("[2/3] " + in("b.las")), std::string::npos) << first.err;
    EXPECT_EQ(count_of(first.err, "lidar-refine: error:"), 1u) << first.err;
    EXPECT_NE(first.out.find("1 failed"), std::string::npos) << first.out;
    ASSERT_TRUE(file_exists(out("a.ply")));
    ASSERT_TRUE(file_exists(out("c.las")));
    EXPECT_FALSE(file_exists(out("b.las")));
    std::size_t entries = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir_.file("out"))) {
        (void)entry;
        ++entries;
    }
    EXPECT_EQ(entries, 2u) << "nothing but the two outputs (no temporaries, no partial file)";

    // Each output is what refining that file alone gives.
    ASSERT_EQ(run_cli("refine " + in("a.ply") + " " + dir_.file("alone.ply") + kSmooth + " --quiet")
                  .exit_code,
              0);
    EXPECT_TRUE(read_file_bytes(out("a.ply")) == read_file_bytes(dir_.file("alone.ply")));

    const std::string report = read_file_bytes(dir_.file("batch.json"));
    EXPECT_EQ(count_of(report, "\"status\": \"refined\""), 2u) << report;
    EXPECT_EQ(count_of(report, "\"status\": \"failed\""), 1u) << report;
    EXPECT_LT(report.find("a.ply"), report.find("b.las")) << "entries in the batch's order";
    EXPECT_LT(report.find("b.las"), report.find("c.las"));
    EXPECT_NE(report.find("\"normal_smoothing\""), std::string::npos)
        << "each refined entry carries its single-file report";

    // The rerun redoes nothing that is done: the outputs are left as they are.
    const auto written = std::filesystem::last_write_time(out("a.ply"));
    const auto again = run_cli(batch + " --skip-existing");
    EXPECT_EQ(again.exit_code, 1) << again.err;
    EXPECT_EQ(count_of(again.out, ": skipped,"), 2u) << again.out;
    EXPECT_EQ(std::filesystem::last_write_time(out("a.ply")), written);
    const std::string second_report = read_file_bytes(dir_.file("batch.json"));
    EXPECT_EQ(count_of(second_report, "\"status\": \"skipped\""), 2u) << second_report;
}

TEST_F(BatchFolder, JobsAndThreadCountsGiveTheSameBytes) {
    // The good files only, named one by one and through a list, as two jobs.
    write_text(dir_.file("list.txt"), "# the plane\n\n  " + in("c.las") + "  \n");
    const auto parallel =
        run_cli("refine " + in("a.ply") + " --input-list " + dir_.file("list.txt") +
                " --output-dir " + dir_.file("two") + kSmooth + " --jobs 2 --quiet");
    ASSERT_EQ(parallel.exit_code, 0) << parallel.err;
    EXPECT_TRUE(parallel.out.empty()) << parallel.out;
    const auto serial = run_cli("refine " + in("a.ply") + " " + in("c.las") + " --output-dir " +
                                    dir_.file("one") + kSmooth + " --quiet",
                                "LIDAR_REFINE_THREADS=1");
    ASSERT_EQ(serial.exit_code, 0) << serial.err;
    for (const char* name : {"a.ply", "c.las"}) {
        const std::string one = read_file_bytes(dir_.file("one/") + name);
        ASSERT_FALSE(one.empty()) << name;
        EXPECT_TRUE(one == read_file_bytes(dir_.file("two/") + name)) << name;
    }
}

#if LIDAR_REFINE_WITH_OPENCL
TEST_F(BatchFolder, TwoJobsShareTheDeviceAndGiveOneJobsBytes) {
    // Both jobs start a backend at once: the device's discovery must bear it (PoCL's does not
    // on its own).
    const std::string files = "refine " + in("a.ply") + " " + in("c.las") + " --steps smooth " +
                              "--backend opencl --quiet --output-dir ";
    for (int run = 0; run < 3; ++run) {
        const std::string two = dir_.file("two" + std::to_string(run));
        const auto r = run_cli(files + two + " --jobs 2");
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    ASSERT_EQ(run_cli(files + dir_.file("one")).exit_code, 0);
    for (const char* name : {"a.ply", "c.las"}) {
        const std::string one = read_file_bytes(dir_.file("one/") + name);
        ASSERT_FALSE(one.empty()) << name;
        for (int run = 0; run < 3; ++run) {
            EXPECT_TRUE(one == read_file_bytes(dir_.file("two" + std::to_string(run) + "/") + name))
                << name;
        }
    }
}
#endif

TEST_F(BatchFolder, WarningsNameTheirFile) {
    // A grid with one point written twice: refine warns that it repeats.
    std::string xyz;
    for (int x = 0; x < 30; ++x) {
        for (int y = 0; y < 30; ++y) {
            xyz += std::to_string(0.5 * x) + " " + std::to_string(0.5 * y) + " 10\n";
        }
    }
    write_text(in("twice.xyz"), xyz + "1 1 10\n");
    const auto r =
        run_cli("refine " + in("twice.xyz") + " --output-dir " + dir_.file("out") + kSmooth);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("lidar-refine: warning: [1/1] " + in("twice.xyz") + ": refine: 1 points"),
              std::string::npos)
        << r.err;
}

TEST_F(BatchFolder, SuffixAndFormatNameTheOutputs) {
    const auto r = run_cli("refine " + in("a.ply") + " " + in("c.las") + " --output-dir " +
                           dir_.file("in") + " --suffix _refined --output-format las" + kSmooth);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(file_exists(in("a_refined.las")));
    EXPECT_TRUE(file_exists(in("c_refined.las")));
    EXPECT_NE(r.out.find("2 refined, 0 skipped, 0 failed"), std::string::npos) << r.out;
}

TEST_F(BatchFolder, AMissingListedFileFailsAloneAndAMissingListIsAnError) {
    write_text(dir_.file("list.txt"), in("gone.las") + "\n" + in("c.las") + "\n");
    const auto r = run_cli("refine --input-list " + dir_.file("list.txt") + " --output-dir " +
                           dir_.file("out") + kSmooth);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("gone.las"), std::string::npos) << r.err;
    EXPECT_TRUE(file_exists(out("c.las")));
    const auto no_list = run_cli("refine --input-list " + dir_.file("nosuch.txt") +
                                 " --output-dir " + dir_.file("out"));
    EXPECT_EQ(no_list.exit_code, 1);
    EXPECT_NE(no_list.err.find("nosuch.txt"), std::string::npos) << no_list.err;
}

TEST_F(BatchFolder, MistakesThatWouldSpoilTheBatchAreRefusedBeforeAnyWork) {
    std::filesystem::create_directory(dir_.file("other"));
    synth("plane", dir_.file("other/c.las"), "4");
    const std::string to_out = " --output-dir " + dir_.file("out");
    struct Case {
        std::string args;
        std::string message;
    };
    const Case cases[] = {
        {in("c.las") + " " + dir_.file("other/c.las") + to_out, "would both be written"},
        {in("c.las") + " --output-dir " + dir_.file("in"), "would overwrite it"},
        {in("c.las") + to_out + " --jobs 0", "--jobs"},
        {in("c.las") + to_out + " --output-format laz", "--output-format"},
        {in("c.las") + to_out + " --suffix a/b", "--suffix"},
        {to_out, "at least one input"},
        {in("c.las") + " " + dir_.file("x.las") + " --skip-existing", "belong to a batch"},
        {in("a.ply") + " " + in("c.las") + " " + dir_.file("x.las"), "--output-dir"},
    };
    for (const Case& c : cases) {
        const auto r = run_cli("refine " + c.args);
        EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    }
    EXPECT_FALSE(file_exists(dir_.file("out/c.las")));
    write_text(dir_.file("blocker"), "a file where the folder should go");
    const auto blocked = run_cli("refine " + in("c.las") + " --output-dir " + dir_.file("blocker"));
    EXPECT_EQ(blocked.exit_code, 1);
    EXPECT_NE(blocked.err.find("output folder"), std::string::npos) << blocked.err;
}

}  // namespace
}  // namespace lidar_refine
