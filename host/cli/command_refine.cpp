// `lidar-refine refine INPUT OUTPUT [options]`: reads, selects the points to refine by class,
// runs the chosen steps on the chosen backend, merges the result back and writes it atomically;
// with --output-dir, the same for many files (batch_run.hpp).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/arguments.hpp"
#include "cli/batch_options.hpp"
#include "cli/batch_plan.hpp"
#include "cli/batch_run.hpp"
#include "cli/commands.hpp"
#include "cli/refine_file.hpp"
#include "cli/tiled_refine.hpp"
#include "lidar_refine/io.hpp"

namespace lidar_refine::cli {
namespace {

// Progress on stderr, only when a person is watching a terminal.
// One line per stage on a terminal, rewritten as the stage goes: its share done, and for a stage
// that reports while it runs (the up-sampling passes), the time left at the rate so far.
ProgressSink make_progress(bool quiet) {
    if (quiet || !::isatty(STDERR_FILENO)) return {};
    auto started = std::make_shared<std::chrono::steady_clock::time_point>();
    return [started](const std::string& stage, double fraction) {
        const auto now = std::chrono::steady_clock::now();
        if (fraction <= 0.0) *started = now;
        const double elapsed = std::chrono::duration<double>(now - *started).count();
        std::string left;
        if (fraction > 0.0 && fraction < 1.0) {
            left = "  " + std::to_string(static_cast<long>(elapsed * (1.0 - fraction) / fraction)) +
                   " s left";
        }
        std::fprintf(stderr, "\r%-32s %3d%%%-16s", stage.c_str(),
                     static_cast<int>(100.0 * fraction), left.c_str());
        if (fraction >= 1.0) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    };
}

}  // namespace

int run_refine(const std::vector<std::string>& args) {
    RefineCommandOptions options;
    BatchOptions batch;
    TiledOptions tiled;
    GivenFlags given;
    auto table = recording(refine_option_table(options), given);
    const auto batch_table = batch_option_table(batch);
    const auto tiled_table = tiled_option_table(tiled);
    const bool markdown = std::find(args.begin(), args.end(), "--help-markdown") != args.end();
    if (markdown || has_help_flag(args)) {
        if (markdown) {
            std::printf("%s", format_option_markdown(table).c_str());
        } else {
            std::printf(
                "usage: lidar-refine refine INPUT OUTPUT [options]\n"
                "       lidar-refine refine INPUT... --output-dir DIR [options]\n"
                "       lidar-refine refine INPUT.las... OUTPUT.las --tiled [options]\n"
                "       lidar-refine refine --manifest MANIFEST [--tile NAME]... [options]\n"
                "\noptions:\n%s\nbatch options (INPUT: files or folders):\n%s"
                "\ntile options (lidar-refine tile --help; docs/scaling.md):\n%s",
                format_option_help(table).c_str(), format_option_help(batch_table).c_str(),
                format_option_help(tiled_table).c_str());
        }
        return 0;
    }
    table.insert(table.end(), batch_table.begin(), batch_table.end());
    table.insert(table.end(), tiled_table.begin(), tiled_table.end());
    const auto positional = parse_arguments(args, table, "refine");
    const CheckedRefineOptions checked = check_refine_options(options);
    if (!tiled.manifest.empty()) {
        if (!positional.empty()) {
            throw UsageError(
                "refine --manifest: takes no INPUT or OUTPUT (the manifest names "
                "them), got '" +
                positional.front() + "'");
        }
        return run_refine_manifest(tiled, options, given, batch);
    }
    if (tiled.tiled) return run_refine_tiled(positional, tiled, options, given, batch);
    if (tiled.active() || tiled.tile_size != 0.0 || tiled.halo >= 0.0 || !tiled.work_dir.empty() ||
        tiled.keep_tiles || !tiled.tiles.empty()) {
        throw UsageError(
            "refine: --tile-size, --halo, --work-dir, --keep-tiles and --tile "
            "belong to --tiled or --manifest");
    }
    if (batch.is_batch()) {
        const std::vector<BatchFile> files = plan_batch(positional, batch);
        if (!options.report_path.empty()) check_output_writable(options.report_path);
        return run_refine_batch(files, options, checked, batch);
    }
    if (positional.size() != 2) {
        throw UsageError("refine: expected INPUT OUTPUT, got " + std::to_string(positional.size()) +
                         " arguments (several inputs need --output-dir)");
    }
    if (!batch.input_lists.empty() || batch.skip_existing || !batch.suffix.empty() ||
        !batch.output_format.empty() || batch.jobs != 1) {
        throw UsageError(
            "refine: --input-list, --skip-existing, --suffix, --output-format and "
            "--jobs belong to a batch (--output-dir)");
    }
    // Fail on an output that cannot be written (unknown format, a folder, no permission) before
    // spending minutes on the input; the report too.
    check_point_cloud_output(positional[1]);
    if (!options.report_path.empty()) check_output_writable(options.report_path);
    const RefineRun run =
        refine_file(positional[0], positional[1], options, checked, make_progress(options.quiet));
    if (!options.report_path.empty()) write_refine_report(options.report_path, run);
    if (!options.quiet) print_refine_summary(run);
    return 0;
}

}  // namespace lidar_refine::cli
