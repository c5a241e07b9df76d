// Runs lidar-refine and its peers (CGAL bilateral smoothing and EAR up-sampling, PCL moving
// least squares with local-plane up-sampling) on one generated city tile and scores every
// output against the tile's analytic truth with the same rules. Markdown table on stdout,
// progress on stderr; the scores are deterministic, the seconds wall-clock.
//
//   build-peers/bench/peer_comparison [--points N] [--seed N] [--backend serial|opencl]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/parallel.hpp"
#include "lidar_refine/opencl.hpp"
#include "peers/cgal_peers.hpp"
#include "peers/lidar_refine_peer.hpp"
#include "peers/pcl_mls_peer.hpp"
#include "peers/peer_metrics.hpp"
#include "synth/synth.hpp"

namespace lr = lidar_refine;

namespace {

constexpr double kDensity = 25.0;  // points per m^2: s = 0.2 m
constexpr double kNoiseInSpacings = 0.25;
constexpr int kHoles = 50;

struct Options {
    std::size_t points = 1090000;
    std::uint64_t seed = 1;
    std::string backend = "serial";
};

[[noreturn]] void usage(int status) {
    std::fprintf(status == 0 ? stdout : stderr,
                 "usage: peer_comparison [--points N] [--seed N] [--backend serial|opencl]\n"
                 "  --points N   points of the generated tile (default 1090000)\n"
                 "  --seed N     seed of the tile (default 1)\n"
                 "  --backend B  lidar-refine's backend: serial (the reference, default) or "
                 "opencl\n");
    std::exit(status);
}

Options parse_options(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        if (flag == "--help" || flag == "-h") usage(0);
        if (i + 1 >= argc) usage(2);
        const char* value = argv[++i];
        if (flag == "--points") {
            o.points = std::strtoull(value, nullptr, 10);
        } else if (flag == "--seed") {
            o.seed = std::strtoull(value, nullptr, 10);
        } else if (flag == "--backend") {
            o.backend = value;
        } else {
            usage(2);
        }
    }
    if (o.points == 0 || (o.backend != "serial" && o.backend != "opencl")) usage(2);
    return o;
}

lr::SyntheticScene make_tile(const Options& o) {
    lr::SceneOptions scene;
    scene.sampling = lr::Sampling::kScanlines;
    scene.density = kDensity;
    scene.noise_sigma = kNoiseInSpacings / std::sqrt(kDensity);
    scene.holes = kHoles;
    scene.target_points = o.points;
    scene.seed = o.seed;
    return lr::make_scene("tile", scene);
}

struct Column {
    std::string name;
    lr::peers::PeerMetrics metrics;
    double seconds = 0.0;
};

using Row = std::function<std::string(const Column&)>;

std::string format(const char* pattern, double value) {
    char cell[64];
    std::snprintf(cell, sizeof cell, pattern, value);
    return cell;
}

void print_table(const std::vector<Column>& columns) {
    const std::vector<std::pair<std::string, Row>> rows = {
        {"interior error (mm)",
         [](const Column& c) { return format("%.1f", 1e3 * c.metrics.interior_error); }},
        {"error within 2 s of ridges/steps (mm)",
         [](const Column& c) { return format("%.1f", 1e3 * c.metrics.feature_error); }},
        {"near-outline boundary error (m)",
         [](const Column& c) { return format("%.3f", c.metrics.boundary_error); }},
        {"truth surface farther than s from any point",
         [](const Column& c) { return format("%.2f%%", 100.0 * c.metrics.uncovered_fraction); }},
        {"output points", [](const Column& c) { return std::to_string(c.metrics.point_count); }},
        {"seconds", [](const Column& c) { return format("%.1f", c.seconds); }},
    };
    std::printf("| metric |");
    for (const Column& c : columns) std::printf(" %s |", c.name.c_str());
    std::printf("\n|---|");
    for (std::size_t k = 0; k < columns.size(); ++k) std::printf("---|");
    std::printf("\n");
    for (const auto& [label, cell] : rows) {
        std::printf("| %s |", label.c_str());
        for (const Column& c : columns) std::printf(" %s |", cell(c).c_str());
        std::printf("\n");
    }
}

// What the outline detector saw per output: it estimates its own spacing, so r differs.
void print_detector_notes(const std::vector<Column>& columns) {
    std::printf(
        "\nOutline detector per output (roof points; s estimated, r = 2 s; labelled "
        "boundary points within 2 r scored, and within one fixed reach for all):\n\n");
    for (const Column& c : columns) {
        const lr::peers::PeerMetrics& m = c.metrics;
        std::printf(
            "- %s: %zu roof points (%zu interior, %zu near ridges/steps); s = %.3f m, "
            "r = %.3f m, %zu scored within 2 r; within %.2f m: %zu points, %.3f m\n",
            c.name.c_str(), m.roof_count, m.interior_count, m.feature_count, m.detector_spacing,
            m.boundary_radius, m.boundary_count, m.fixed_reach, m.fixed_reach_count,
            m.fixed_reach_error);
    }
}

std::unique_ptr<lr::Backend> make_backend(const std::string& name) {
    return name == "opencl" ? lr::make_opencl_backend(lr::OpenClOptions{})
                            : lr::make_reference_backend();
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const Options o = parse_options(argc, argv);
        std::fprintf(stderr, "peer_comparison: generating the tile (%zu points, seed %llu)\n",
                     o.points, static_cast<unsigned long long>(o.seed));
        const lr::SyntheticScene scene = make_tile(o);
        const double s = scene.nominal_spacing;
        const auto backend = make_backend(o.backend);
        const lr::peers::CgalParams cgal;
        const lr::peers::PclMlsParams mls;
        const std::vector<std::pair<std::string, std::function<lr::peers::PeerRun()>>> methods = {
            {"input",
             [&] {
                 return lr::peers::PeerRun{scene.cloud, 0.0};
             }},
            {"CGAL bilateral", [&] { return lr::peers::run_cgal_bilateral(scene.cloud, cgal); }},
            {"CGAL EAR", [&] { return lr::peers::run_cgal_ear(scene.cloud, cgal, s); }},
            {"PCL MLS + SLP", [&] { return lr::peers::run_pcl_mls(scene.cloud, mls, s); }},
            {"lidar-refine", [&] { return lr::peers::run_lidar_refine(scene.cloud, *backend); }},
        };
        std::vector<Column> columns;
        for (const auto& [name, run] : methods) {
            std::fprintf(stderr, "peer_comparison: %s ...\n", name.c_str());
            const lr::peers::PeerRun output = run();
            std::fprintf(stderr, "peer_comparison: %s took %.1f s, %zu points; scoring\n",
                         name.c_str(), output.seconds, output.cloud.size());
            columns.push_back(
                {name, lr::peers::measure_output(*scene.truth, output.cloud, s), output.seconds});
        }
        std::printf(
            "Tile: %zu points (seed %llu), scan lines, %g points/m^2 (s = %g m), noise "
            "%g s, %d holes; %zu host threads.\n\n",
            scene.cloud.size(), static_cast<unsigned long long>(o.seed), kDensity, s,
            kNoiseInSpacings, kHoles, lr::host_thread_count());
        print_table(columns);
        print_detector_notes(columns);
        std::printf("\nParameters:\n\n- %s\n- %s\n- %s\n- %s\n",
                    lr::peers::describe_cgal_bilateral(cgal).c_str(),
                    lr::peers::describe_cgal_ear(cgal, s).c_str(),
                    lr::peers::describe_pcl_mls(mls, s).c_str(),
                    lr::peers::describe_lidar_refine(*backend).c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "peer_comparison: %s\n", e.what());
        return 1;
    }
}
