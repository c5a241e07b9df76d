#pragma once
// The manifest of a tiled input (`lidar-refine tile`): a JSON file beside the tiles that says
// what each tile holds and how every tile is refined, so that tiles can be refined anywhere
// (another process, another machine, a Dask or Slurm task) and merged back. Paths of tiles are
// relative to the manifest's folder, so the folder can move as a whole. The format is an
// interface: README "Tiles" documents every key.

#include <cstdint>
#include <string>
#include <vector>

#include "tiles/tile_grid.hpp"

namespace lidar_refine::tiles {

inline constexpr int kManifestVersion = 1;
inline constexpr const char* kManifestFormat = "lidar-refine tiles";

/// One input file as it was when tiled: a later run can tell whether it changed.
struct ManifestInput {
    std::string path;  ///< absolute
    std::uint64_t points = 0;
    std::uint64_t bytes = 0;
    std::int64_t modified_ns = 0;  ///< modification time, ns since the epoch
};

struct TileEntry {
    TileKey key;
    std::string name;          ///< tile_name(key)
    std::string file;          ///< the tile's points, relative to the manifest's folder
    std::string refined_file;  ///< where `refine --manifest` writes it, relative likewise
    TileBox core;
    TileBox extended;
    std::uint64_t core_points = 0;      ///< the first records of `file`: the points this tile keeps
    std::uint64_t halo_points = 0;      ///< the records after them: context only
    std::uint64_t selected_points = 0;  ///< of core and halo, those of the refined classes
};

struct TileManifest {
    std::vector<ManifestInput> inputs;
    double size = 0.0;
    double halo = 0.0;
    double reach = 0.0;  ///< how far the pipeline reaches with these parameters (the safe halo)
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
    double spacing = 0.0;  ///< s of the whole input, estimated once (or given)
    bool spacing_estimated = true;
    std::uint64_t spacing_points = 0;     ///< the points s was estimated from
    std::string classes;                  ///< the refined classes, explicit: "6", "2,6" or "all"
    std::vector<std::string> parameters;  ///< `refine` flags as given to `tile`
    /// What `refine` of one tile is given: the parameters, then --spacing, --force, --classes.
    std::vector<std::string> refine_arguments;
    std::uint64_t points = 0;  ///< of every input; the cores hold each exactly once
    std::vector<TileEntry> tiles;

    TileGrid grid() const { return TileGrid(size, halo, origin); }
};

/// The manifest as JSON text (keys in a fixed order; numbers round-trip exactly).
std::string format_manifest(const TileManifest& manifest);

/// Reads and checks a manifest. Throws InputError naming `path` and the problem (not JSON, a
/// missing key, another format or version, tiles that overlap).
TileManifest read_manifest(const std::string& path);

/// The folder holding the manifest at `manifest_path` ("." for a bare name).
std::string manifest_folder(const std::string& manifest_path);

/// `relative` (a tile's file) resolved against `folder`.
std::string resolve_in(const std::string& folder, const std::string& relative);

/// Shortest text that reads back as exactly `value`.
std::string exact_number(double value);

}  // namespace lidar_refine::tiles
