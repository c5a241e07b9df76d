#pragma once
// `lidar-refine merge`: the refined tiles of a manifest streamed into one LAS file. Each tile
// gives its core's original points (the first core_points records of its refined file) and the
// points it inserted inside its core; its halo points are another tile's to give. Two tiles can
// fill the same gap on either side of their common edge: an inserted point closer than the
// minimum separation to one an earlier tile gave is left out.

#include <cstdint>
#include <string>

#include "tiles/tile_manifest.hpp"

namespace lidar_refine::tiles {

/// The closest two inserted points of different tiles may come (metres): interior and
/// boundary points (UpsamplingParams::min_separation x gamma), and where either is a feature
/// point (FeatureEnhanceParams::min_separation x gamma_e), or where the files carry no labels.
struct SeamRules {
    double separation = 0.0;
    double feature_separation = 0.0;
};

struct MergeSummary {
    std::size_t tiles = 0;
    std::uint64_t points = 0;           ///< written
    std::uint64_t original_points = 0;  ///< of them, the inputs' points
    std::uint64_t seam_duplicates = 0;  ///< inserted points left out at the edges
};

/// Merges the refined tiles of `manifest` (its folder `folder`) into `output_path` (a .las
/// file, written completely or not at all). Throws IoError / InputError naming the tile that is
/// missing, of another format, or not a refined copy of its tile.
MergeSummary merge_tiles(const TileManifest& manifest, const std::string& folder,
                         const std::string& output_path, const SeamRules& rules);

}  // namespace lidar_refine::tiles
