// `lidar-refine refine INPUT OUTPUT [options]`: reads, selects the points to refine by class,
// runs the chosen steps on the chosen backend, merges the result back and writes it atomically.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include "cli/arguments.hpp"
#include "cli/class_selection.hpp"
#include "cli/commands.hpp"
#include "cli/refine_options.hpp"
#include "cli/refine_report.hpp"
#include "lidar_refine/backend.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/opencl.hpp"
#include "lidar_refine/refine.hpp"

namespace lidar_refine::cli {
namespace {

RefineSteps parse_steps(const std::string& text) {
    RefineSteps steps{false, false, false};
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ',')) {
        if (item == "smooth") {
            steps.smooth = true;
        } else if (item == "upsample") {
            steps.upsample = true;
        } else if (item == "enhance") {
            steps.enhance = true;
        } else {
            throw UsageError("--steps: '" + item + "' is not one of smooth, upsample, enhance");
        }
    }
    if (!steps.smooth && !steps.upsample && !steps.enhance) {
        throw UsageError("--steps: no step given (use a comma list of smooth, upsample, enhance)");
    }
    return steps;
}

std::unique_ptr<Backend> make_backend(const RefineCommandOptions& options) {
    OpenClOptions cl;
    cl.device = options.device;
    if (options.backend == "serial") return make_reference_backend();
    if (options.backend == "opencl") return make_opencl_backend(cl);
    if (options.backend == "auto") return make_auto_backend(cl);
    throw UsageError("--backend: '" + options.backend + "' is not one of auto, serial, opencl");
}

// Progress on stderr, only when a person is watching a terminal.
ProgressSink make_progress(bool quiet) {
    if (quiet || !::isatty(STDERR_FILENO)) return {};
    return [](const std::string& stage, double fraction) {
        std::fprintf(stderr, "\r%-32s %3d%%", stage.c_str(), static_cast<int>(100.0 * fraction));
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
    const RefineSteps steps = parse_steps(options.steps);
    options.params.validate();
    const bool classes_given = !options.classes.empty();
    const auto classes =
        classes_given ? parse_class_list(options.classes) : std::vector<std::uint8_t>{};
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
    const auto selected = select_points_by_class(input, classes, classes_given);
    PointCloud work = select_points(input, selected);

    auto backend = make_backend(options);
    RefineRun run;
    run.input_path = positional[0];
    run.output_path = positional[1];
    run.input_points = input.size();
    run.selected_points = selected.size();
    run.read_seconds = read_seconds;
    run.refine =
        refine_point_cloud(work, options.params, *backend, steps, make_progress(options.quiet));
    const PointCloud output = merge_refined(input, selected, work);
    WriteOptions write;
    write.ply_binary = !options.ply_ascii;
    write.las_upgrade_to_1_4 = options.las_1_4;
    const auto write_start = std::chrono::steady_clock::now();
    write_point_cloud(positional[1], output, write);
    run.write_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count();
    run.output_points = output.size();
    if (!options.report_path.empty()) write_refine_report(options.report_path, run);
    if (!options.quiet) print_refine_summary(run);
    return 0;
}

}  // namespace lidar_refine::cli
