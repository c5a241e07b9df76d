// `lidar-refine render` as a user meets it: the same PNG bytes on every run, pictures of
// synthetic roofs read back with libpng and their pixels checked, --compare/--diff, and the
// errors (exit 1 for input, exit 2 for usage) with nothing left behind.
#include <gtest/gtest.h>
#include <png.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"

namespace lidar_refine {
namespace {

using testing::file_exists;
using testing::read_file_bytes;
using testing::run_cli;
using testing::TempDir;

struct Decoded {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;
    std::uint32_t at(int x, int y) const {
        const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
        return (rgb[i] << 16) | (rgb[i + 1] << 8) | rgb[i + 2];
    }
};

// Reads a PNG with libpng's simplified API, independently of the writer's code.
Decoded decode_png(const std::string& bytes) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    Decoded out;
    if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) return out;
    image.format = PNG_FORMAT_RGB;
    out.rgb.resize(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) return {};
    out.width = static_cast<int>(image.width);
    out.height = static_cast<int>(image.height);
    return out;
}

constexpr std::uint32_t kWhite = 0xffffff;

// Counts of each non-background colour in rows [y0, y1).
std::map<std::uint32_t, int> colour_counts(const Decoded& png, int y0, int y1) {
    std::map<std::uint32_t, int> counts;
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < png.width; ++x) {
            if (png.at(x, y) != kWhite) ++counts[png.at(x, y)];
        }
    }
    return counts;
}

// The commonest colour and its share of the counted pixels.
std::pair<std::uint32_t, double> dominant(const std::map<std::uint32_t, int>& counts) {
    std::pair<std::uint32_t, int> best{0, 0};
    int total = 0;
    for (const auto& [colour, count] : counts) {
        total += count;
        if (count > best.second) best = {colour, count};
    }
    return {best.first, total > 0 ? static_cast<double>(best.second) / total : 0.0};
}

void expect_error(const testing::CliResult& r, int code, const std::string& fragment) {
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err;
    EXPECT_NE(r.err.find("lidar-refine: error: "), std::string::npos) << r.err;
}

TEST(RenderCli, SameInputGivesSamePngBytes) {
    TempDir dir("render_same");
    ASSERT_EQ(run_cli("synth gable " + dir.file("gable.ply")).exit_code, 0);
    const auto first = run_cli("render " + dir.file("gable.ply") + " " + dir.file("a.png"));
    ASSERT_EQ(first.exit_code, 0) << first.err;
    const auto second = run_cli("render " + dir.file("gable.ply") + " " + dir.file("b.png"));
    ASSERT_EQ(second.exit_code, 0) << second.err;
    const std::string a = read_file_bytes(dir.file("a.png"));
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, read_file_bytes(dir.file("b.png")));
    EXPECT_EQ(decode_png(a).width, 1024);
    EXPECT_NE(first.out.find("normals estimated"), std::string::npos) << first.out;
}

TEST(RenderCli, FlatRoofByHeightIsOneColour) {
    TempDir dir("render_flat");
    ASSERT_EQ(run_cli("synth plane " + dir.file("plane.ply")).exit_code, 0);
    const auto r = run_cli("render " + dir.file("plane.ply") + " " + dir.file("plane.png") +
                           " --view top --width 300");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Decoded png = decode_png(read_file_bytes(dir.file("plane.png")));
    ASSERT_EQ(png.width, 300);
    const auto counts = colour_counts(png, 0, png.height);
    ASSERT_EQ(counts.size(), 1u) << "one height, one (estimated) normal, one shade";
    EXPECT_GT(counts.begin()->second, png.width * png.height / 2);
}

TEST(RenderCli, GableRoofByNormalShowsTwoColoursSplitAtTheRidge) {
    // synth's gable has its ridge along x at mid-depth: in the top view (north up) the north
    // face fills the upper half and the south face the lower half.
    TempDir dir("render_gable");
    ASSERT_EQ(run_cli("synth gable " + dir.file("gable.ply")).exit_code, 0);
    const auto r = run_cli("render " + dir.file("gable.ply") + " " + dir.file("gable.png") +
                           " --view top --colour normal --width 400");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Decoded png = decode_png(read_file_bytes(dir.file("gable.png")));
    ASSERT_GT(png.height, 40);
    const int band = png.height / 3;
    const auto north = dominant(colour_counts(png, 0, band));
    const auto south = dominant(colour_counts(png, png.height - band, png.height));
    EXPECT_GT(north.second, 0.98);
    EXPECT_GT(south.second, 0.98);
    EXPECT_NE(north.first, south.first);
    // Unshaded, the colours are (n + 1) / 2 of the faces' normals (0, +-sin 30, cos 30).
    const auto flat = run_cli("render " + dir.file("gable.ply") + " " + dir.file("flat.png") +
                              " --view top --colour normal --width 400 --no-shading");
    ASSERT_EQ(flat.exit_code, 0) << flat.err;
    const Decoded unshaded = decode_png(read_file_bytes(dir.file("flat.png")));
    // 127.5 * (1 + 0.5) = 191.25 and 127.5 * (1 + 0.866) = 237.9, rounded.
    EXPECT_EQ(dominant(colour_counts(unshaded, 0, band)).first, 0x80bfeeu);
    EXPECT_EQ(dominant(colour_counts(unshaded, unshaded.height - band, unshaded.height)).first,
              0x8040eeu);
}

TEST(RenderCli, CompareWithDiffPrintsTheScaleAndDrawsTwoPanels) {
    TempDir dir("render_diff");
    ASSERT_EQ(run_cli("synth gable " + dir.file("a.ply")).exit_code, 0);
    ASSERT_EQ(run_cli("synth gable " + dir.file("b.ply") + " --noise 0.05 --seed 3").exit_code, 0);
    const auto r = run_cli("render " + dir.file("a.ply") + " " + dir.file("d.png") + " --compare " +
                           dir.file("b.ply") + " --diff --width 600");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("diff: distance"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("95th percentile"), std::string::npos) << r.out;
    const Decoded png = decode_png(read_file_bytes(dir.file("d.png")));
    EXPECT_EQ(png.width, 600);
    const auto labels = run_cli("render " + dir.file("a.ply") + " " + dir.file("l.png") +
                                " --compare " + dir.file("b.ply") + " --colour label --view top");
    EXPECT_EQ(labels.exit_code, 0) << labels.err;
}

TEST(RenderCli, OnePointAndIdenticalPointsRender) {
    TempDir dir("render_point");
    std::ofstream(dir.file("one.xyz")) << "100000.5 400000.25 12.0\n";
    std::ofstream same(dir.file("same.xyz"));
    for (int i = 0; i < 20; ++i) same << "5 6 7\n";
    same.close();
    for (const std::string name : {"one", "same"}) {
        const auto r = run_cli("render " + dir.file(name + ".xyz") + " " + dir.file(name + ".png"));
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_TRUE(file_exists(dir.file(name + ".png")));
    }
    expect_error(
        run_cli("render " + dir.file("one.xyz") + " " + dir.file("n.png") + " --colour normal"), 1,
        "no normals");
}

TEST(RenderCli, BadInputAndOptionsAreClearErrors) {
    TempDir dir("render_errors");
    ASSERT_EQ(run_cli("synth plane " + dir.file("p.ply")).exit_code, 0);
    const std::string in = dir.file("p.ply");
    const std::string out = dir.file("o.png");
    expect_error(run_cli("render " + dir.file("absent.las") + " " + out), 1, "absent.las");
    expect_error(run_cli("render " + in + " " + out + " --view sideways"), 2, "--view 'sideways'");
    expect_error(run_cli("render " + in + " " + out + " --colour rainbow"), 2, "rainbow");
    expect_error(run_cli("render " + in + " " + out + " --width 10"), 2, "--width");
    expect_error(run_cli("render " + in + " " + out + " --elevation 0"), 2, "--elevation");
    expect_error(run_cli("render " + in + " " + out + " --view top --azimuth 10"), 2, "--azimuth");
    expect_error(run_cli("render " + in + " " + out + " --diff"), 2, "--compare");
    expect_error(run_cli("render " + in + " " + dir.file("o.jpg")), 2, ".png");
    expect_error(run_cli("render " + in), 2, "expected INPUT OUTPUT.png");
    expect_error(run_cli("render " + in + " " + dir.file("no/such/dir/o.png")), 1, "o.png");
    expect_error(run_cli("render " + in + " " + out + " --colour intensity"), 1, "intensity");
    std::ofstream(dir.file("empty.xyz")).close();
    expect_error(run_cli("render " + dir.file("empty.xyz") + " " + out), 1, "empty.xyz");
    EXPECT_FALSE(file_exists(out));
    EXPECT_EQ(dir.listing(), "empty.xyz\np.ply\n") << "no output or temporary left";
    const auto help = run_cli("render --help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.out.find("--compare"), std::string::npos);
}

}  // namespace
}  // namespace lidar_refine
