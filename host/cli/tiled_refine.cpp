#include "cli/tiled_refine.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cli/batch_plan.hpp"
#include "cli/batch_run.hpp"
#include "core/timing.hpp"
#include "io/las_stream.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/log.hpp"
#include "tiles/tile_merge.hpp"
#include "tiles/tiling.hpp"

namespace lidar_refine::cli {
namespace {

namespace fs = std::filesystem;

// The batch of a manifest's tiles: each tile file into its refined file.
std::vector<BatchFile> tile_batch(const tiles::TileManifest& manifest, const std::string& folder,
                                  const std::vector<std::string>& names) {
    for (const std::string& name : names) {
        if (std::none_of(manifest.tiles.begin(), manifest.tiles.end(),
                         [&](const tiles::TileEntry& t) { return t.name == name; })) {
            throw UsageError("--tile: the manifest has no tile '" + name + "'");
        }
    }
    std::vector<BatchFile> files;
    for (const tiles::TileEntry& tile : manifest.tiles) {
        if (!names.empty() && std::find(names.begin(), names.end(), tile.name) == names.end()) {
            continue;
        }
        BatchFile file;
        file.input = tiles::resolve_in(folder, tile.file);
        file.output = tiles::resolve_in(folder, tile.refined_file);
        std::error_code error;
        file.input_bytes = fs::file_size(file.input, error);
        if (error) file.input_bytes = 0;
        files.push_back(std::move(file));
    }
    return files;
}

// The minor version of the tiles' LAS headers (they are all of one format), from the first that
// reads; 4 when none does: each broken tile then fails alone in the batch, naming itself.
int las_version_minor(const std::vector<BatchFile>& files) {
    for (const BatchFile& file : files) {
        try {
            return las::LasRecordReader(file.input).format().header.version_minor;
        } catch (const Error&) {
            continue;
        }
    }
    return 4;
}

int refine_tiles(const tiles::TileManifest& manifest, const std::string& folder,
                 const std::vector<std::string>& names, const RefineCommandOptions& run_time,
                 BatchOptions batch) {
    const RefineCommandOptions options = manifest_refine_options(manifest, run_time);
    const CheckedRefineOptions checked = check_tile_options(options);
    const std::vector<BatchFile> files = tile_batch(manifest, folder, names);
    if (files.empty()) return 0;
    batch.output_dir = fs::path(files.front().output).parent_path().string();
    fs::create_directories(batch.output_dir);
    RefineCommandOptions reporting = options;
    reporting.report_path = run_time.report_path;
    if (!options.las_1_4 && las_version_minor(files) < 4) {
        reporting.write_normals_and_labels = false;
        log_warning(
            "tiles of LAS 1.0-1.2: the refined tiles carry no normals and labels "
            "(extra-bytes fields need LAS 1.4; --las-1.4 given to tile upgrades them)");
    }
    return run_refine_batch(files, reporting, checked, batch);
}

// Whether the manifest in a work folder came from the same inputs (unchanged) and the same
// request, so that its tiles and refined tiles can be taken up again.
bool same_request(const tiles::TileManifest& m, const tiles::TilingRequest& request) {
    if (m.inputs.size() != request.inputs.size()) return false;
    for (std::size_t i = 0; i < m.inputs.size(); ++i) {
        const std::string& path = request.inputs[i];
        std::error_code error;
        if (m.inputs[i].path != fs::absolute(path, error).string()) return false;
        if (m.inputs[i].bytes != fs::file_size(path, error) || error) return false;
        if (m.inputs[i].modified_ns != tiles::file_modified_ns(path)) return false;
    }
    if (m.parameters != request.parameters) return false;
    if (request.size > 0.0 && request.size != m.size) return false;
    if (request.halo >= 0.0 && request.halo != m.halo) return false;
    if (request.params.spacing.spacing > 0.0 && request.params.spacing.spacing != m.spacing) {
        return false;
    }
    if (request.classes_given && tiles::class_list_text(request.classes) != m.classes) {
        return false;
    }
    return true;
}

}  // namespace

std::vector<OptionSpec> tiled_option_table(TiledOptions& o) {
    return {
        {"--tiled",
         {},
         "tile the inputs, refine each tile, merge into OUTPUT.las (memory bounded by the tile)",
         store_true(o.tiled)},
        {"--tile-size",
         {"METRES"},
         "--tiled: side of a tile's core (default as `tile --size`)",
         store_double(o.tile_size, "--tile-size")},
        {"--halo",
         {"METRES"},
         "--tiled: context around each core (default: the pipeline's reach)",
         store_double(o.halo, "--halo")},
        {"--work-dir",
         {"DIR"},
         "--tiled: where tiles and refined tiles go (default: OUTPUT.tiles, removed at the end)",
         store_string(o.work_dir)},
        {"--keep-tiles", {}, "--tiled: keep the work folder", store_true(o.keep_tiles)},
        {"--manifest",
         {"FILE"},
         "refine the tiles of a manifest written by `tile` into its refined/ folder",
         store_string(o.manifest)},
        {"--tile",
         {"NAME"},
         "--manifest: only this tile (may be repeated; default: every tile)",
         [&o](const std::vector<std::string>& v) { o.tiles.push_back(v.at(0)); }},
    };
}

int run_refine_manifest(const TiledOptions& tiled, const RefineCommandOptions& options,
                        const GivenFlags& given, const BatchOptions& batch) {
    if (gives_parameters(given)) {
        throw UsageError(
            "refine --manifest: the parameters come from the manifest (give them "
            "to `tile`); only --backend, --device, --report and --quiet apply");
    }
    if (tiled.tiled || batch.is_batch() || !batch.input_lists.empty() || !batch.suffix.empty() ||
        !batch.output_format.empty()) {
        throw UsageError(
            "refine --manifest: the tiles and their outputs come from the manifest "
            "(--tiled, --output-dir, --input-list, --suffix and --output-format "
            "do not apply)");
    }
    const tiles::TileManifest manifest = tiles::read_manifest(tiled.manifest);
    return refine_tiles(manifest, tiles::manifest_folder(tiled.manifest), tiled.tiles, options,
                        batch);
}

int run_refine_tiled(const std::vector<std::string>& positional, const TiledOptions& tiled,
                     const RefineCommandOptions& options, const GivenFlags& given,
                     const BatchOptions& batch) {
    if (positional.size() < 2) {
        throw UsageError("refine --tiled: expected INPUT.las... OUTPUT.las");
    }
    if (batch.is_batch() || !batch.input_lists.empty() || !batch.suffix.empty() ||
        !batch.output_format.empty() || !tiled.tiles.empty()) {
        throw UsageError(
            "refine --tiled: one merged OUTPUT.las (--output-dir, --input-list, "
            "--suffix, --output-format and --tile do not apply)");
    }
    const std::vector<std::string> inputs(positional.begin(), positional.end() - 1);
    const std::string& output = positional.back();
    if (format_from_path(output) != FileFormat::kLas) {
        throw UsageError("refine --tiled: '" + output + "': the merged output is a .las file");
    }
    check_output_writable(output);
    if (!options.report_path.empty()) check_output_writable(options.report_path);
    const std::string work = tiled.work_dir.empty() ? output + ".tiles" : tiled.work_dir;
    const CheckedRefineOptions checked = check_refine_options(options);
    const tiles::TilingRequest request =
        make_tiling_request(inputs, work, tiled.tile_size, tiled.halo, options, checked, given);

    const auto start = std::chrono::steady_clock::now();
    tiles::TileManifest manifest;
    bool resumed = false;
    if (fs::exists(tiles::manifest_path(work))) {
        try {
            manifest = tiles::read_manifest(tiles::manifest_path(work));
            resumed = same_request(manifest, request);
        } catch (const Error&) {
            resumed = false;  // tiled again below
        }
    }
    if (!resumed) {
        manifest = tiles::tile_inputs(request);
        if (!options.quiet) print_tiling_summary(manifest, work, seconds_since(start));
    } else if (!options.quiet) {
        std::printf(
            "refine --tiled: taking up the %zu tiles in %s (tiles already refined are "
            "kept)\n",
            manifest.tiles.size(), work.c_str());
    }
    BatchOptions tile_run = batch;
    tile_run.skip_existing = true;  // refined tiles are written whole: one that exists is done
    const int status = refine_tiles(manifest, work, {}, options, tile_run);
    if (status != 0) {
        std::fprintf(stderr,
                     "lidar-refine: error: refine --tiled: some tiles failed; %s keeps the "
                     "tiles done: run the same command again to retry the rest\n",
                     work.c_str());
        return status;
    }
    const tiles::MergeSummary summary =
        tiles::merge_tiles(manifest, work, output, manifest_seam_rules(manifest));
    if (!options.quiet) {
        std::printf(
            "refine --tiled: %zu tiles -> %llu points (%llu inserted; %llu inserted "
            "twice at tile edges left out) -> %s (%.1f s)\n",
            summary.tiles, static_cast<unsigned long long>(summary.points),
            static_cast<unsigned long long>(summary.points - summary.original_points),
            static_cast<unsigned long long>(summary.seam_duplicates), output.c_str(),
            seconds_since(start));
    }
    if (!tiled.keep_tiles) {
        tiles::remove_tiling(manifest, work);
        std::error_code ignored;
        for (const char* folder : {"tiles", "refined"}) {
            fs::remove(tiles::resolve_in(work, folder), ignored);  // only when empty
        }
        fs::remove(work, ignored);  // only when empty: nothing of the user's goes
    }
    return 0;
}

}  // namespace lidar_refine::cli
