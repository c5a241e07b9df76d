#include "cli/refine_job.hpp"

#include <sstream>

#include "cli/arguments.hpp"
#include "cli/class_selection.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/opencl.hpp"

namespace lidar_refine::cli {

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

namespace {

OpenClOptions opencl_options(const RefineCommandOptions& options) {
    OpenClOptions cl;
    cl.device = options.device;
    return cl;
}

}  // namespace

std::unique_ptr<Backend> make_backend(const RefineCommandOptions& options,
                                      std::size_t point_count) {
    const OpenClOptions cl = opencl_options(options);
    if (options.backend == "serial") return make_reference_backend();
    if (options.backend == "opencl") return make_opencl_backend(cl);
    if (options.backend == "auto") return make_auto_backend(cl, point_count);
    throw UsageError("--backend: '" + options.backend + "' is not one of auto, serial, opencl");
}

std::unique_ptr<Backend> open_device_for_many_clouds(const RefineCommandOptions& options) {
    const OpenClOptions cl = opencl_options(options);
    if (options.backend == "opencl") return make_opencl_backend(cl);
    if (options.backend != "auto") return nullptr;
    try {
        return make_opencl_backend(cl);
    } catch (const Error&) {
        return nullptr;  // each cloud's own auto backend says why, as for one cloud
    }
}

CheckedRefineOptions check_refine_options(const RefineCommandOptions& options) {
    CheckedRefineOptions checked;
    checked.steps = parse_steps(options.steps);
    options.params.validate();
    checked.classes_given = !options.classes.empty();
    if (checked.classes_given) checked.classes = parse_class_list(options.classes);
    return checked;
}

PointCloud refine_selected_points(const PointCloud& input, const RefineCommandOptions& options,
                                  const CheckedRefineOptions& checked, const ProgressSink& progress,
                                  RefineRun& run) {
    if (input.empty()) {
        throw InputError(run.input_path + ": the cloud has no points; there is nothing to refine");
    }
    const auto selected = select_points_by_class(input, checked.classes, checked.classes_given);
    PointCloud work = select_points(input, selected);
    auto backend = make_backend(options, work.size());
    run.auto_chose_reference =
        options.backend == "auto" && auto_prefers_reference(opencl_options(options), work.size());
    run.input_points = input.size();
    run.selected_points = selected.size();
    run.refine = refine_point_cloud(work, options.params, *backend, checked.steps, progress);
    PointCloud output = merge_refined(input, selected, work);
    run.output_points = output.size();
    return output;
}

}  // namespace lidar_refine::cli
