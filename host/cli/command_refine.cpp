// `lidar-refine refine INPUT OUTPUT [options]`: reads, selects the points to refine by class,
// runs the chosen steps on the chosen backend, merges the result back and writes it atomically.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "cli/refine_job.hpp"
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
    const auto table = refine_option_table(options);
    const bool markdown = std::find(args.begin(), args.end(), "--help-markdown") != args.end();
    if (markdown || has_help_flag(args)) {
        if (markdown) {
            std::printf("%s", format_option_markdown(table).c_str());
        } else {
            std::printf("usage: lidar-refine refine INPUT OUTPUT [options]\n\noptions:\n%s",
                        format_option_help(table).c_str());
        }
        return 0;
    }
    const auto positional = parse_arguments(args, table, "refine");
    if (positional.size() != 2) {
        throw UsageError("refine: expected INPUT OUTPUT, got " + std::to_string(positional.size()) +
                         " arguments");
    }
    const CheckedRefineOptions checked = check_refine_options(options);
    // Fail on an output that cannot be written (unknown format, a folder, no permission) before
    // spending minutes on the input; the report too.
    check_point_cloud_output(positional[1]);
    if (!options.report_path.empty()) check_output_writable(options.report_path);

    const auto start = std::chrono::steady_clock::now();
    const PointCloud input = read_point_cloud(positional[0]);
    validate_point_cloud(input, positional[0]);
    require_plausible_extent(input, positional[0]);
    const double read_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    RefineRun run;
    run.input_path = positional[0];
    run.output_path = positional[1];
    run.read_seconds = read_seconds;
    const PointCloud output =
        refine_selected_points(input, options, checked, make_progress(options.quiet), run);
    WriteOptions write;
    write.ply_binary = !options.ply_ascii;
    write.las_upgrade_to_1_4 = options.las_1_4;
    const auto write_start = std::chrono::steady_clock::now();
    write_point_cloud(positional[1], output, write);
    run.write_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count();
    if (!options.report_path.empty()) write_refine_report(options.report_path, run);
    if (!options.quiet) print_refine_summary(run);
    return 0;
}

}  // namespace lidar_refine::cli
