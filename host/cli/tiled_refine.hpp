#pragma once
// `refine` over tiles: `refine --manifest MANIFEST [--tile NAME]...` refines the tiles of a
// manifest (each into the manifest's refined/ folder, a batch: progress, --jobs, --skip-existing),
// and `refine INPUT... OUTPUT.las --tiled` tiles, refines and merges in one command, resuming
// where an interrupted run of the same command stopped.

#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/batch_options.hpp"
#include "cli/refine_options.hpp"
#include "cli/tile_parameters.hpp"

namespace lidar_refine::cli {

struct TiledOptions {
    std::string manifest;            ///< --manifest: refine this manifest's tiles
    std::vector<std::string> tiles;  ///< --tile: only these (default: every tile)
    bool tiled = false;              ///< --tiled
    double tile_size = 0.0;          ///< --tile-size; 0 = tile's default
    double halo = -1.0;              ///< --halo; negative = tile's default
    std::string work_dir;            ///< --work-dir; empty = OUTPUT.tiles
    bool keep_tiles = false;         ///< --keep-tiles

    bool active() const { return tiled || !manifest.empty(); }
};

/// The table for `options`; the lambdas write into it, so it must outlive the table.
std::vector<OptionSpec> tiled_option_table(TiledOptions& options);

/// `refine --manifest`: `options` holds the command line's run-time flags, `given` every refine
/// flag given (a parameter among them is a UsageError: they come from the manifest).
int run_refine_manifest(const TiledOptions& tiled, const RefineCommandOptions& options,
                        const GivenFlags& given, const BatchOptions& batch);

/// `refine INPUT... OUTPUT --tiled`.
int run_refine_tiled(const std::vector<std::string>& positional, const TiledOptions& tiled,
                     const RefineCommandOptions& options, const GivenFlags& given,
                     const BatchOptions& batch);

/// What `tile` prints on success.
void print_tiling_summary(const tiles::TileManifest& manifest, const std::string& folder,
                          double seconds);

}  // namespace lidar_refine::cli
