// `lidar-refine merge MANIFEST OUTPUT.las`: the refined tiles of a manifest into one file
// (host/tiles/tile_merge.hpp).
#include <chrono>
#include <cstdio>
#include <string>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "cli/tile_parameters.hpp"
#include "core/timing.hpp"
#include "lidar_refine/io.hpp"
#include "tiles/tile_merge.hpp"

namespace lidar_refine::cli {

int run_merge(const std::vector<std::string>& args) {
    bool quiet = false;
    const std::vector<OptionSpec> table = {
        {"--quiet", {}, "print nothing on success", store_true(quiet)},
    };
    if (has_help_flag(args)) {
        std::printf("usage: lidar-refine merge MANIFEST OUTPUT.las [options]\n\noptions:\n%s",
                    format_option_help(table).c_str());
        return 0;
    }
    const auto positional = parse_arguments(args, table, "merge");
    if (positional.size() != 2) {
        throw UsageError("merge: expected MANIFEST OUTPUT.las, got " +
                         std::to_string(positional.size()) + " arguments");
    }
    check_output_writable(positional[1]);
    const auto start = std::chrono::steady_clock::now();
    const tiles::TileManifest manifest = tiles::read_manifest(positional[0]);
    const tiles::MergeSummary summary =
        tiles::merge_tiles(manifest, tiles::manifest_folder(positional[0]), positional[1],
                           manifest_seam_rules(manifest));
    if (!quiet) {
        std::printf(
            "merge: %zu tiles -> %llu points (%llu of the inputs, %llu inserted; %llu "
            "inserted twice at tile edges left out) -> %s (%.1f s)\n",
            summary.tiles, static_cast<unsigned long long>(summary.points),
            static_cast<unsigned long long>(summary.original_points),
            static_cast<unsigned long long>(summary.points - summary.original_points),
            static_cast<unsigned long long>(summary.seam_duplicates), positional[1].c_str(),
            seconds_since(start));
    }
    return 0;
}

}  // namespace lidar_refine::cli
