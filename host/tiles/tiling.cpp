#include "tiles/tiling.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <unordered_set>

#include "io/las_bytes.hpp"
#include "io/las_stream.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/stages.hpp"
#include "tiles/tile_reach.hpp"

namespace lidar_refine::tiles {
namespace {

namespace fs = std::filesystem;
using las::LasRecordReader;
using las::LasSourceFormat;

constexpr const char* kTilesFolder = "tiles";
constexpr const char* kRefinedFolder = "refined";
// The cells that measure the inputs' density for the default tile size: about a building wide.
constexpr double kDensityCell = 10.0;

// Which classes are refined, settled before the tiles are written (each tile must refine the
// same classes the whole input would: the default rule looks at the whole input).
struct ClassRule {
    std::array<bool, 256> refined{};
    std::string text;  // for --classes: "all" or a comma list
};

ClassRule class_rule(const TilingRequest& request, const std::vector<std::uint64_t>& counts) {
    ClassRule rule;
    std::vector<std::uint8_t> classes = request.classes;
    if (!request.classes_given && counts[6] > 0) classes = {6};
    rule.text = class_list_text(classes);
    if (classes.empty()) rule.refined.fill(true);
    for (const std::uint8_t c : classes) rule.refined[c] = true;
    return rule;
}

// Every input must share the first's record layout; coordinates are re-expressed in the first's
// scale and offset where they differ.
void check_compatible(const LasSourceFormat& first, const LasSourceFormat& other,
                      const std::string& first_path, const std::string& path) {
    if (other.header.point_format != first.header.point_format ||
        other.header.record_length != first.header.record_length) {
        throw InputError(
            "tile: '" + path + "' has point format " + std::to_string(other.header.point_format) +
            " with " + std::to_string(other.header.record_length) + "-byte records, '" +
            first_path + "' point format " + std::to_string(first.header.point_format) + " with " +
            std::to_string(first.header.record_length) +
            "-byte records: tile them apart, or convert them to one format");
    }
}

bool same_frame(const las::LasHeader& a, const las::LasHeader& b) {
    return a.scale == b.scale && a.offset == b.offset;
}

// Re-expresses a record's X, Y, Z in `to`'s scale and offset.
void requantise(const las::LasHeader& from, const las::LasHeader& to, std::uint8_t* record,
                const std::string& path) {
    const Eigen::Vector3d p = las::record_position(from, record);
    for (int a = 0; a < 3; ++a) {
        const double q = std::round((p[a] - to.offset[a]) / to.scale[a]);
        if (!(q >= std::numeric_limits<std::int32_t>::min() &&
              q <= std::numeric_limits<std::int32_t>::max())) {
            throw InputError("tile: '" + path + "': a coordinate " + exact_number(p[a]) +
                             " does not fit the first input's scale and offset");
        }
        las::store_i32(record + 4 * a, static_cast<std::int32_t>(q));
    }
}

// What the first pass learns from the inputs.
struct Survey {
    std::vector<ManifestInput> inputs;
    std::vector<std::uint64_t> class_counts = std::vector<std::uint64_t>(256, 0);
    std::uint64_t points = 0;
    std::size_t occupied_cells = 0;
};

// Coordinates past this are no survey's (the grid's columns and rows would overflow).
constexpr double kFarthestCoordinate = 1.0e10;

void require_plausible(const Eigen::Vector3d& p, const std::string& path) {
    if (std::abs(p.x()) <= kFarthestCoordinate && std::abs(p.y()) <= kFarthestCoordinate) return;
    throw InputError("tile: '" + path + "': a point lies at x " + exact_number(p.x()) + ", y " +
                     exact_number(p.y()) + " m, beyond any survey (a wrong scale or offset?)");
}

template <class Visit>
void for_each_record(const std::vector<std::string>& inputs, std::size_t block_points,
                     const std::shared_ptr<const LasSourceFormat>& first, Visit&& visit) {
    std::vector<std::uint8_t> block;
    for (const std::string& path : inputs) {
        LasRecordReader reader(path);
        check_compatible(*first, reader.format(), inputs.front(), path);
        const las::LasHeader& header = reader.format().header;
        const bool requantised = !same_frame(header, first->header);
        const std::size_t length = reader.record_length();
        while (const std::size_t count = reader.read(block_points, block)) {
            for (std::size_t i = 0; i < count; ++i) {
                std::uint8_t* record = block.data() + i * length;
                if (requantised) requantise(header, first->header, record, path);
                visit(record, path, reader);
            }
        }
    }
}

Survey survey_inputs(const TilingRequest& request,
                     const std::shared_ptr<const LasSourceFormat>& first) {
    Survey survey;
    std::unordered_set<std::uint64_t> cells;
    const int point_format = first->header.point_format;
    std::string current;
    for_each_record(
        request.inputs, request.block_points, first,
        [&](const std::uint8_t* record, const std::string& path, const LasRecordReader& reader) {
            if (path != current) {
                current = path;
                survey.inputs.push_back({fs::absolute(path).string(), reader.point_count(),
                                         fs::file_size(path), file_modified_ns(path)});
            }
            ++survey.class_counts[las::record_class(point_format, record)];
            ++survey.points;
            const Eigen::Vector3d p = las::record_position(first->header, record);
            require_plausible(p, path);
            const auto cx = static_cast<std::int64_t>(std::floor(p.x() / kDensityCell));
            const auto cy = static_cast<std::int64_t>(std::floor(p.y() / kDensityCell));
            cells.insert((static_cast<std::uint64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy));
        });
    // An input with no points still counts as an input.
    for (const std::string& path : request.inputs) {
        const std::string absolute = fs::absolute(path).string();
        if (std::none_of(survey.inputs.begin(), survey.inputs.end(),
                         [&](const ManifestInput& in) { return in.path == absolute; })) {
            survey.inputs.push_back({absolute, 0, fs::file_size(path), file_modified_ns(path)});
        }
    }
    survey.occupied_cells = cells.size();
    return survey;
}

// Blocks of the spacing sample: wide against a roof and a cell of the estimate (3 s), so that
// the sample's artificial outline (cells at a block's edge) is a few percent of its cells.
constexpr double kSampleBlock = 100.0;

std::uint64_t block_hash(const Eigen::Vector3d& p) {
    // splitmix64 of the block's column and row: blocks taken evenly over the survey.
    std::uint64_t h =
        static_cast<std::uint64_t>(std::floor(p.x() / kSampleBlock)) * 0x9E3779B97F4A7C15ull ^
        static_cast<std::uint64_t>(std::floor(p.y() / kSampleBlock));
    h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
    return h ^ (h >> 31);
}

// s of the refined points of the whole input (D2), as an untiled run would estimate it. Above
// request.spacing_sample points, of those in one residue class of 100 m blocks (the first
// refined point's), so that memory stays bounded: docs/scaling.md, "The grid".
struct GlobalSpacing {
    SpacingEstimate estimate;
    std::uint64_t points = 0;  // estimated from
};

GlobalSpacing estimate_global_spacing(const TilingRequest& request,
                                      const std::shared_ptr<const LasSourceFormat>& first,
                                      const ClassRule& rule, std::uint64_t refined_points) {
    const std::uint64_t classes_of_blocks =
        request.spacing_sample == 0 || refined_points <= request.spacing_sample
            ? 1
            : (refined_points + request.spacing_sample - 1) / request.spacing_sample;
    std::vector<Eigen::Vector3d> positions;
    positions.reserve(static_cast<std::size_t>(refined_points / classes_of_blocks));
    const int point_format = first->header.point_format;
    bool chosen = false;
    std::uint64_t residue = 0;
    for_each_record(request.inputs, request.block_points, first,
                    [&](const std::uint8_t* record, const std::string&, const LasRecordReader&) {
                        if (!rule.refined[las::record_class(point_format, record)]) return;
                        const Eigen::Vector3d p = las::record_position(first->header, record);
                        if (classes_of_blocks > 1) {
                            const std::uint64_t r = block_hash(p) % classes_of_blocks;
                            if (!chosen) residue = r;
                            chosen = true;
                            if (r != residue) return;
                        }
                        positions.push_back(p);
                    });
    GlobalSpacing spacing;
    spacing.points = positions.size();
    PointCloud cloud = make_point_cloud(std::move(positions));
    spacing.estimate = estimate_spacing(cloud, request.params.spacing);
    return spacing;
}

// One tile's records while they are written: core and halo in part files of their own, joined
// into the tile's LAS file at the end.
struct TileSink {
    std::vector<std::uint8_t> core;
    std::vector<std::uint8_t> halo;
    std::uint64_t core_points = 0;
    std::uint64_t halo_points = 0;
    std::uint64_t selected_points = 0;
};

void append_part(const std::string& path, std::vector<std::uint8_t>& bytes) {
    if (bytes.empty()) return;
    std::FILE* file = std::fopen(path.c_str(), "ab");
    if (!file) throw IoError("tile: cannot write '" + path + "': " + std::strerror(errno));
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
    if (std::fclose(file) != 0 || !ok) {
        throw IoError("tile: writing '" + path + "' failed (disk full?)");
    }
    std::vector<std::uint8_t>().swap(bytes);  // the memory goes back, not only the records
}

std::string part_path(const std::string& folder, const TileKey& key, const char* part) {
    return resolve_in(folder, "." + tile_name(key) + "." + part + ".part");
}

void copy_part(const std::string& path, std::size_t record_length, std::size_t block_points,
               las::LasRecordWriter& writer) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (!file) return;  // no records of this part
    std::vector<std::uint8_t> block(block_points * record_length);
    while (const std::size_t bytes = std::fread(block.data(), 1, block.size(), file)) {
        writer.write(block.data(), bytes / record_length);
    }
    std::fclose(file);
}

// Removes what an earlier manifest in `output_dir` listed: its tiles and refined tiles belong
// to another tiling.
void remove_earlier_tiling(const std::string& output_dir) {
    const std::string path = manifest_path(output_dir);
    if (!fs::exists(path)) return;
    TileManifest earlier;
    try {
        earlier = read_manifest(path);
    } catch (const Error& e) {
        throw InputError("tile: '" + output_dir + "' holds a manifest this run would replace " +
                         "but cannot read (" + e.what() + "); remove it or choose another folder");
    }
    remove_tiling(earlier, output_dir);
}

// What an interrupted run can leave in the folders this command owns (DIR/tiles, DIR/refined):
// part files that the next run would append to, and tiles or refined tiles no manifest lists,
// which `refine --manifest --skip-existing` would take for done.
void remove_leftovers(const std::string& output_dir) {
    for (const char* folder : {kTilesFolder, kRefinedFolder}) {
        const fs::path dir = resolve_in(output_dir, folder);
        std::error_code error;
        if (!fs::is_directory(dir, error)) continue;
        std::vector<fs::path> leftovers;
        for (const auto& entry : fs::directory_iterator(dir, error)) {
            const std::string name = entry.path().filename().string();
            const bool part = name.rfind(".tile_", 0) == 0 && entry.path().extension() == ".part";
            const bool tile = name.rfind("tile_", 0) == 0 && entry.path().extension() == ".las";
            if (part || tile) leftovers.push_back(entry.path());
        }
        for (const fs::path& path : leftovers) fs::remove(path, error);
    }
}

// A mistyped --size (0.001 for 1000) would write a file for every few points.
constexpr double kMostTiles = 200000.0;

void require_sensible_tile_count(const Survey& survey, double size) {
    // Each occupied 10 m cell touches at most (10 / size + 1)^2 tiles.
    const double per_cell = std::pow(std::ceil(kDensityCell / size) + 1.0, 2.0);
    const double most = std::min(static_cast<double>(survey.occupied_cells) * per_cell,
                                 static_cast<double>(survey.points));
    if (most <= kMostTiles) return;
    throw InvalidParameter("tile: --size " + exact_number(size) + " m would cut the inputs into " +
                           "up to " + exact_number(std::round(most)) + " tiles (at most " +
                           exact_number(kMostTiles) + "); tiles are meant to hold a million " +
                           "points or more (leave --size out for that)");
}

double default_size(const Survey& survey, double halo) {
    const double area = static_cast<double>(survey.occupied_cells) * kDensityCell * kDensityCell;
    const double density = area > 0.0 ? static_cast<double>(survey.points) / area : 1.0;
    const double side = std::sqrt(kDefaultTilePoints / density);
    // A multiple of 10 m, and wide enough that the halo is a minor share of a tile's points.
    return std::max(std::ceil(side / 10.0) * 10.0, std::ceil(4.0 * halo / 10.0) * 10.0);
}

// Pass 2: every record of the inputs into its core tile's part file and into the part files of
// the halos it lies in; then each tile with a core point joined into its LAS file (core, then
// halo). Returns the tiles in TileKey order.
std::vector<TileEntry> write_tiles(const TilingRequest& request,
                                   const std::shared_ptr<const LasSourceFormat>& first,
                                   const TileGrid& grid, const ClassRule& rule) {
    std::vector<TileEntry> tiles;
    const std::string tiles_folder = resolve_in(request.output_dir, kTilesFolder);
    fs::create_directories(tiles_folder);
    std::map<TileKey, TileSink> sinks;
    std::size_t buffered = 0;
    const auto flush_all = [&] {
        for (auto& [key, sink] : sinks) {
            append_part(part_path(tiles_folder, key, "core"), sink.core);
            append_part(part_path(tiles_folder, key, "halo"), sink.halo);
        }
        buffered = 0;
    };
    const std::size_t length = first->header.record_length;
    const int point_format = first->header.point_format;
    std::vector<TileKey> halo_keys;
    try {
        for_each_record(
            request.inputs, request.block_points, first,
            [&](const std::uint8_t* record, const std::string&, const LasRecordReader&) {
                const Eigen::Vector3d p = las::record_position(first->header, record);
                const bool refined = rule.refined[las::record_class(point_format, record)];
                TileSink& home = sinks[grid.core_tile(p.x(), p.y())];
                home.core.insert(home.core.end(), record, record + length);
                ++home.core_points;
                home.selected_points += refined ? 1 : 0;
                buffered += length;
                grid.halo_tiles(p.x(), p.y(), halo_keys);
                for (const TileKey& key : halo_keys) {
                    TileSink& sink = sinks[key];
                    sink.halo.insert(sink.halo.end(), record, record + length);
                    ++sink.halo_points;
                    sink.selected_points += refined ? 1 : 0;
                    buffered += length;
                }
                if (buffered >= request.buffer_bytes) flush_all();
            });
        flush_all();
        for (auto& [key, sink] : sinks) {
            const std::string core_part = part_path(tiles_folder, key, "core");
            const std::string halo_part = part_path(tiles_folder, key, "halo");
            if (sink.core_points > 0) {
                TileEntry entry;
                entry.key = key;
                entry.name = tile_name(key);
                entry.file = std::string(kTilesFolder) + "/" + entry.name + ".las";
                entry.refined_file = std::string(kRefinedFolder) + "/" + entry.name + ".las";
                entry.core = grid.core(key);
                entry.extended = grid.extended(key);
                entry.core_points = sink.core_points;
                entry.halo_points = sink.halo_points;
                entry.selected_points = sink.selected_points;
                las::LasRecordWriter writer(resolve_in(request.output_dir, entry.file), first);
                copy_part(core_part, length, request.block_points, writer);
                copy_part(halo_part, length, request.block_points, writer);
                writer.commit();
                tiles.push_back(std::move(entry));
            }
            fs::remove(core_part);
            fs::remove(halo_part);
        }
    } catch (...) {
        std::error_code ignored;
        for (const auto& [key, sink] : sinks) {
            fs::remove(part_path(tiles_folder, key, "core"), ignored);
            fs::remove(part_path(tiles_folder, key, "halo"), ignored);
        }
        throw;
    }
    return tiles;
}

}  // namespace

std::int64_t file_modified_ns(const std::string& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) return 0;
    return static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1000000000 + info.st_mtim.tv_nsec;
}

std::string class_list_text(const std::vector<std::uint8_t>& classes) {
    std::string text;
    for (const std::uint8_t c : classes) text += (text.empty() ? "" : ",") + std::to_string(c);
    return text.empty() ? "all" : text;
}

void remove_tiling(const TileManifest& manifest, const std::string& folder) {
    std::error_code ignored;
    for (const TileEntry& t : manifest.tiles) {
        fs::remove(resolve_in(folder, t.file), ignored);
        fs::remove(resolve_in(folder, t.refined_file), ignored);
    }
    fs::remove(manifest_path(folder), ignored);
}

std::string manifest_path(const std::string& output_dir) {
    return resolve_in(output_dir, "manifest.json");
}

TileManifest tile_inputs(const TilingRequest& request) {
    if (request.inputs.empty()) throw InputError("tile: no input given");
    for (const std::string& path : request.inputs) {
        if (format_from_path(path) != FileFormat::kLas) {
            throw InputError("tile: '" + path + "' is not a LAS file (tile reads .las; " +
                             "python -m lidar_refine tile reads .laz too; `lidar-refine " +
                             "convert` turns PLY and XYZ into LAS)");
        }
    }
    for (std::size_t i = 0; i < request.inputs.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
            if (fs::absolute(request.inputs[i]) == fs::absolute(request.inputs[j])) {
                throw InputError("tile: '" + request.inputs[i] +
                                 "' is given twice: its points would be in the tiles twice");
            }
        }
    }
    request.params.validate();
    const std::shared_ptr<const LasSourceFormat> first =
        LasRecordReader(request.inputs.front()).shared_format();
    {
        // Fails before any reading if tiles of this format cannot be written.
        const std::string probe = resolve_in(request.output_dir, ".probe.las");
        fs::create_directories(request.output_dir);
        las::LasRecordWriter writer(probe, first);
    }

    // Pass 1: counts, classes and density; then the rule, the spacing, the halo and the grid.
    const Survey survey = survey_inputs(request, first);
    const ClassRule rule = class_rule(request, survey.class_counts);
    std::uint64_t refined_points = 0;
    for (int c = 0; c < 256; ++c) {
        if (rule.refined[c]) refined_points += survey.class_counts[c];
    }
    if (refined_points == 0) {
        throw InputError("tile: no point of the classes " + rule.text +
                         " in the inputs; nothing to refine");
    }
    TileManifest m;
    m.inputs = survey.inputs;
    m.points = survey.points;
    m.classes = rule.text;
    m.parameters = request.parameters;
    if (request.params.spacing.spacing > 0.0) {
        m.spacing = request.params.spacing.spacing;
        m.spacing_estimated = false;
    } else {
        const GlobalSpacing global = estimate_global_spacing(request, first, rule, refined_points);
        if (!(global.estimate.spacing > 0.0)) {
            throw InputError("tile: the points of the classes " + rule.text +
                             " have fewer than 2 distinct positions; nothing to refine");
        }
        m.spacing = global.estimate.spacing;
        m.spacing_points = global.points;
    }
    const RefineParams resolved = request.params.resolve(m.spacing);
    m.reach = pipeline_reach(resolved, request.steps);
    m.halo = request.halo >= 0.0 ? request.halo : std::ceil(m.reach * 10.0) / 10.0;
    m.size = request.size > 0.0 ? request.size : default_size(survey, m.halo);
    const TileGrid grid = m.grid();  // size and halo checked before the warning
    require_sensible_tile_count(survey, m.size);
    if (m.halo < m.reach) {
        log_warning("tile: --halo " + exact_number(m.halo) + " m is less than the " +
                    exact_number(std::ceil(m.reach * 10.0) / 10.0) +
                    " m the pipeline reaches with these parameters: points near the tile edges " +
                    "will differ from an untiled run (the default halo is safe)");
    }
    m.refine_arguments = request.parameters;
    m.refine_arguments.insert(m.refine_arguments.end(), {"--spacing", exact_number(m.spacing),
                                                         "--force", "--classes", m.classes});

    // Pass 2: every record into its core tile and the halos it lies in.
    remove_earlier_tiling(request.output_dir);
    remove_leftovers(request.output_dir);
    m.tiles = write_tiles(request, first, grid, rule);
    write_file_atomically(manifest_path(request.output_dir), format_manifest(m));
    return m;
}

}  // namespace lidar_refine::tiles
