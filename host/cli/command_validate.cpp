// `lidar-refine validate INPUT [options]`: what a user runs on a new GPU, driver or PoCL version
// before trusting it. Every stage runs on the serial reference and on the OpenCL device with the
// same input (the reference's output of the stage before), and the outputs are held to the
// tolerances of the equivalence test; exit 0 when every stage is within them, 1 otherwise.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/class_selection.hpp"
#include "cli/commands.hpp"
#include "cli/refine_job.hpp"
#include "cli/stage_validation.hpp"
#include "cli/validation_report.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/opencl.hpp"
#include "lidar_refine/refine.hpp"

namespace lidar_refine::cli {
namespace {

// refine's table less what only concerns writing a refined cloud or choosing a backend (validate
// always compares the reference with the OpenCL engine), with --report saying what it writes.
std::vector<OptionSpec> validate_option_table(RefineCommandOptions& options) {
    std::vector<OptionSpec> table;
    for (OptionSpec& spec : refine_option_table(options)) {
        if (spec.flag == "--backend" || spec.flag == "--ply-ascii" || spec.flag == "--las-1.4") {
            continue;
        }
        if (spec.flag == "--report") {
            spec.help = "also write the comparison as JSON (one entry per stage)";
        }
        if (spec.flag == "--quiet") spec.help = "print only the failures";
        table.push_back(std::move(spec));
    }
    return table;
}

std::string describe_selection(const RefineCommandOptions& options, std::size_t selected,
                               std::size_t total) {
    if (!options.classes.empty()) return "classes " + options.classes;
    if (selected == total) return "all points";
    return "class 6, the default";
}

// The engine on the chosen device; a missing device is an error, never a fallback.
std::unique_ptr<Backend> make_candidate(const RefineCommandOptions& options) {
    OpenClOptions cl;
    cl.device = options.device;
    cl.require = true;
    try {
        return make_opencl_backend(cl);
    } catch (const NoDeviceError& e) {
        throw NoDeviceError(std::string("validate: needs an OpenCL device to compare with the "
                                        "reference: ") +
                            e.what());
    }
}

// The engine's first passes build and compile its kernels (PoCL also compiles a kernel again
// for each new launch size); one smoothing step on the same cloud first, as `bench` does, so the
// seconds of the table are the passes alone.
double warm_up_engine(const PointCloud& cloud, const RefineParams& params, Backend& engine) {
    const auto start = std::chrono::steady_clock::now();
    PointCloud warm = cloud;
    refine_point_cloud(warm, params, engine, RefineSteps::smoothing_only());
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int run_validate(const std::vector<std::string>& args) {
    RefineCommandOptions options;
    const auto table = validate_option_table(options);
    if (has_help_flag(args)) {
        std::printf(
            "usage: lidar-refine validate INPUT [options]\n\n"
            "Runs every stage on the serial reference and on the OpenCL device with the same "
            "input\n"
            "(the reference's output of the stage before) and compares them: positions (mm),\n"
            "normals and boundary directions (degrees), boundary labels, seconds on each side.\n"
            "Exit 0 when every stage is within the equivalence tolerances, 1 otherwise, naming\n"
            "the worst points.\n\noptions:\n%s",
            format_option_help(table).c_str());
        return 0;
    }
    const auto positional = parse_arguments(args, table, "validate");
    if (positional.size() != 1) {
        throw UsageError("validate: expected INPUT, got " + std::to_string(positional.size()) +
                         " arguments");
    }
    const CheckedRefineOptions checked = check_refine_options(options);
    if (!options.report_path.empty()) check_output_writable(options.report_path);
    // Before the input is read: a build or machine without a device fails at once.
    const std::unique_ptr<Backend> candidate = make_candidate(options);
    const std::unique_ptr<Backend> reference = make_reference_backend();

    const std::string& path = positional[0];
    const PointCloud input = read_point_cloud(path);
    validate_point_cloud(input, path);
    require_plausible_extent(input, path);
    if (input.empty())
        throw InputError(path + ": the cloud has no points; there is nothing to compare");
    ValidationInput described;
    described.path = path;
    described.file_points = input.size();
    described.file_index = select_points_by_class(input, checked.classes, checked.classes_given);
    const PointCloud selected = select_points(input, described.file_index);
    described.classes = describe_selection(options, selected.size(), input.size());
    if (!options.quiet) {
        std::printf("validate: %s on %s ...\n", path.c_str(), candidate->name().c_str());
        std::fflush(stdout);
    }
    const double warm_up = warm_up_engine(selected, options.params, *candidate);
    if (!options.quiet) {
        std::printf("warm-up %.2f s (context, kernels and one smoothing step; not in the table)\n",
                    warm_up);
    }

    const ValidationResult result = validate_stages(selected, options.params, checked.steps,
                                                    passes_of(*reference), passes_of(*candidate));
    if (!options.quiet) print_validation_table(stdout, described, result);
    if (!options.report_path.empty()) {
        write_file_atomically(options.report_path, format_validation_report(described, result));
    }
    if (result.passed()) {
        if (!options.quiet) std::printf("\nvalidate: every stage within tolerance\n");
        return 0;
    }
    std::printf("\n");
    print_validation_failures(stdout, described, result);
    return 1;
}

}  // namespace lidar_refine::cli
