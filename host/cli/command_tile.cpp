// `lidar-refine tile INPUT... --output-dir DIR [--size M] [--halo M] [refine parameters]`:
// LAS inputs into tiles with a halo and a manifest (host/tiles/tiling.hpp), for
// `refine --manifest` and `merge`.
#include <chrono>
#include <cstdio>
#include <string>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "cli/tile_parameters.hpp"
#include "core/timing.hpp"
#include "tiles/tiling.hpp"

namespace lidar_refine::cli {
namespace {

struct TileCommandOptions {
    std::string output_dir;
    double size = 0.0;
    double halo = -1.0;
    std::uint64_t spacing_sample = 4000000;
    bool quiet = false;
};

std::vector<OptionSpec> tile_option_table(TileCommandOptions& o) {
    return {
        {"--output-dir",
         {"DIR"},
         "where the tiles (DIR/tiles/) and DIR/manifest.json go (required)",
         store_string(o.output_dir)},
        {"--size",
         {"METRES"},
         "side of a tile's core (default: about 2,000,000 points a tile at the inputs' density, "
         "a multiple of 10 m)",
         store_double(o.size, "--size")},
        {"--halo",
         {"METRES"},
         "points around each core a tile also holds, as context (default: how far the pipeline "
         "reaches with the parameters, printed)",
         store_double(o.halo, "--halo")},
        {"--spacing-sample",
         {"N"},
         "estimate the spacing from at most about N points of the refined classes (default "
         "4000000; 0 = all): above it, from an even share of 100 m blocks, bounding memory",
         [&o](const std::vector<std::string>& v) {
             const long long n = parse_integer("--spacing-sample", v.at(0));
             if (n < 0) throw UsageError("--spacing-sample: expected a count >= 0");
             o.spacing_sample = static_cast<std::uint64_t>(n);
         }},
        {"--quiet", {}, "print nothing on success", store_true(o.quiet)},
    };
}

}  // namespace

void print_tiling_summary(const tiles::TileManifest& m, const std::string& folder, double seconds) {
    std::uint64_t halo_points = 0;
    for (const auto& t : m.tiles) halo_points += t.halo_points;
    std::printf("tile: %zu inputs, %llu points -> %zu tiles of %s m in %s (%.1f s)\n",
                m.inputs.size(), static_cast<unsigned long long>(m.points), m.tiles.size(),
                tiles::exact_number(m.size).c_str(), folder.c_str(), seconds);
    std::printf(
        "halo %s m (the pipeline reaches %.1f m with these parameters); %llu halo points "
        "(%.1f%% more than the cores)\n",
        tiles::exact_number(m.halo).c_str(), m.reach, static_cast<unsigned long long>(halo_points),
        m.points > 0 ? 100.0 * static_cast<double>(halo_points) / static_cast<double>(m.points)
                     : 0.0);
    if (m.spacing_estimated) {
        std::printf("spacing %.4g m, estimated once from %llu points of classes %s\n", m.spacing,
                    static_cast<unsigned long long>(m.spacing_points), m.classes.c_str());
    } else {
        std::printf("spacing %.4g m (given); classes %s\n", m.spacing, m.classes.c_str());
    }
    std::printf("manifest %s\n", tiles::manifest_path(folder).c_str());
}

int run_tile(const std::vector<std::string>& args) {
    TileCommandOptions tile;
    RefineCommandOptions refine;
    GivenFlags given;
    auto table = tile_option_table(tile);
    const auto parameters = recorded_parameter_table(refine, given);
    if (has_help_flag(args)) {
        std::printf(
            "usage: lidar-refine tile INPUT.las... --output-dir DIR [options] [refine "
            "parameters]\n\noptions:\n%s\nrefine parameters (recorded in the manifest; every "
            "tile is refined with them):\n%s",
            format_option_help(table).c_str(), format_option_help(parameters).c_str());
        return 0;
    }
    table.insert(table.end(), parameters.begin(), parameters.end());
    const auto inputs = parse_arguments(args, table, "tile");
    if (inputs.empty()) throw UsageError("tile: expected INPUT.las... --output-dir DIR");
    if (tile.output_dir.empty()) throw UsageError("tile: --output-dir DIR is required");
    const CheckedRefineOptions checked = check_refine_options(refine);

    const auto start = std::chrono::steady_clock::now();
    tiles::TilingRequest request =
        make_tiling_request(inputs, tile.output_dir, tile.size, tile.halo, refine, checked, given);
    request.spacing_sample = tile.spacing_sample;
    const tiles::TileManifest manifest = tiles::tile_inputs(request);
    if (!tile.quiet) print_tiling_summary(manifest, tile.output_dir, seconds_since(start));
    return 0;
}

}  // namespace lidar_refine::cli
