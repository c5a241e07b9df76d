#pragma once
// The option table of `lidar-refine refine`: one place maps each flag to its parameter field,
// and the same strings feed parsing, --help, error messages and the README's parameter table.

#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "lidar_refine/params.hpp"

namespace lidar_refine::cli {

/// Everything `refine` accepts besides the two paths.
struct RefineCommandOptions {
    RefineParams params;
    std::string steps = "smooth,upsample,enhance";
    std::string backend = "auto";
    std::string device;
    std::string classes;  ///< empty = the default rule (6 when present, else all)
    std::string report_path;
    bool quiet = false;
    bool ply_ascii = false;
    bool las_1_4 = false;
    /// Normals and labels into outputs that can hold them. Off for the tiles of a LAS 1.0-1.2
    /// input (which cannot), so that a tiled run says so once, not once a tile.
    bool write_normals_and_labels = true;
};

/// The table for `options`; the lambdas write into it, so it must outlive the table.
std::vector<OptionSpec> refine_option_table(RefineCommandOptions& options);

}  // namespace lidar_refine::cli
