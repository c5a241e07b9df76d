#pragma once
// `lidar-refine tile`: LAS inputs streamed a block at a time into the tiles of a TileGrid, each
// tile a LAS file of the inputs' format holding its core points first and its halo points
// after, with a manifest (tile_manifest.hpp). Memory is bounded by the block, the write
// buffers and the spacing's sample (none when --spacing is given).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "lidar_refine/params.hpp"
#include "lidar_refine/refine.hpp"
#include "tiles/tile_manifest.hpp"

namespace lidar_refine::tiles {

/// A tile holds about this many points when the size is left to the default: a refined tile of
/// the generated city peaks near 0.8 GB at this size, and its halo of the default width adds
/// about 12% to a core (20% at 1,000,000, docs/scaling.md).
inline constexpr double kDefaultTilePoints = 2.0e6;

struct TilingRequest {
    std::vector<std::string> inputs;  ///< LAS files, all of one point format and record length
    std::string output_dir;           ///< gets manifest.json, tiles/ (and later refined/)
    double size = 0.0;                ///< metres; 0 = about kDefaultTilePoints points a tile
    double halo = -1.0;               ///< metres; negative = the pipeline's reach
    RefineParams params;              ///< as parsed (spacing 0 = estimate it)
    RefineSteps steps;
    std::vector<std::uint8_t> classes;  ///< empty: every point, or the default rule
    bool classes_given = false;
    std::vector<std::string> parameters;  ///< the refine flags, recorded in the manifest
    /// Most refined-class points the spacing is estimated from (24 bytes each, twice, while
    /// it is): above it, from those in an even share of 100 m blocks. 0 = every point.
    std::uint64_t spacing_sample = 4000000;
    std::size_t block_points = std::size_t{1} << 20;   ///< records read at once
    std::size_t buffer_bytes = std::size_t{64} << 20;  ///< tile records held before a flush
};

/// Tiles the inputs into request.output_dir (created when missing) and writes its manifest
/// last, replacing the tiles of an earlier manifest there. Returns the manifest. Throws
/// InputError / IoError naming the file (unreadable or mismatched inputs, no point of the
/// refined classes), InvalidParameter for a size or halo out of range.
TileManifest tile_inputs(const TilingRequest& request);

/// A file's modification time, ns since the epoch (0 when it cannot be read): what the
/// manifest records to tell a changed input.
std::int64_t file_modified_ns(const std::string& path);

/// The manifest's text for a list of classes: "all" for none, else the codes comma separated.
std::string class_list_text(const std::vector<std::uint8_t>& classes);

/// Removes what `manifest` in `folder` lists: its tiles, its refined tiles and the manifest.
void remove_tiling(const TileManifest& manifest, const std::string& folder);

/// The manifest's path in `output_dir`.
std::string manifest_path(const std::string& output_dir);

}  // namespace lidar_refine::tiles
