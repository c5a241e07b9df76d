#pragma once
// The refine parameters of a tiled run: given to `tile`, recorded in the manifest, and read
// back by `refine --manifest` and `merge`, so that every tile is refined alike wherever it runs.

#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/refine_job.hpp"
#include "cli/refine_options.hpp"
#include "tiles/tile_manifest.hpp"
#include "tiles/tile_merge.hpp"
#include "tiles/tiling.hpp"

namespace lidar_refine::cli {

/// Flags of refine_option_table that say how a run goes, not what it computes: a tiled run
/// takes them from its own command line, never from the manifest.
bool is_run_time_flag(const std::string& flag);

/// Flags as given: each entry the flag, then its values.
using GivenFlags = std::vector<std::vector<std::string>>;

/// `table` with each option that is applied also appended, with its values, to `given`.
std::vector<OptionSpec> recording(std::vector<OptionSpec> table, GivenFlags& given);

/// refine_option_table without the run-time flags, recording into `given`.
std::vector<OptionSpec> recorded_parameter_table(RefineCommandOptions& options, GivenFlags& given);

/// The parameters a manifest records from flags given to `tile` or `refine --tiled`: all but
/// the run-time flags and --spacing, --force and --classes (the manifest settles those itself).
std::vector<std::string> manifest_parameters(const GivenFlags& given);

/// What `tile` is asked for by a command line: its inputs and folder, the grid's size and halo
/// (0 and negative: the defaults), the parsed refine options and the flags given.
tiles::TilingRequest make_tiling_request(const std::vector<std::string>& inputs,
                                         const std::string& output_dir, double size, double halo,
                                         const RefineCommandOptions& options,
                                         const CheckedRefineOptions& checked,
                                         const GivenFlags& given);

/// Whether `given` holds a flag that is not a run-time flag.
bool gives_parameters(const GivenFlags& given);

/// The options a tile of `manifest` is refined with: its refine_arguments parsed, then the
/// run-time options of `run_time` (backend, device, quiet) on top. Throws InputError when the
/// manifest's arguments do not parse.
RefineCommandOptions manifest_refine_options(const tiles::TileManifest& manifest,
                                             const RefineCommandOptions& run_time);

/// check_refine_options for a tile: a tile without a point of the classes passes through.
CheckedRefineOptions check_tile_options(const RefineCommandOptions& options);

/// The seam rules of `manifest`'s parameters resolved at its spacing.
tiles::SeamRules manifest_seam_rules(const tiles::TileManifest& manifest);

}  // namespace lidar_refine::cli
