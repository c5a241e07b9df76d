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

namespace {

void refine_work(PointCloud& work, const RefineCommandOptions& options,
                 const CheckedRefineOptions& checked, const ProgressSink& progress,
                 RefineRun& run) {
    auto backend = make_backend(options, work.size());
    run.auto_chose_reference =
        options.backend == "auto" && auto_prefers_reference(opencl_options(options), work.size());
    run.refine = refine_point_cloud(work, options.params, *backend, checked.steps, progress);
}

void require_points(const PointCloud& input, const RefineRun& run) {
    if (input.empty()) {
        throw InputError(run.input_path + ": the cloud has no points; there is nothing to refine");
    }
}

// What merge_refined(input, every index, refined) gives, without the input: refine_point_cloud
// sets normals, labels and roof blocks of every point, so the merge keeps refined's arrays but
// the roof blocks and expresses the positions in the input's frame (the same additions).
PointCloud as_merged_whole(PointCloud refined, const Eigen::Vector3d& input_origin) {
    if (!refined.has_normals() || !refined.has_labels()) {
        throw InputError("refine: the refined cloud lacks normals or labels");
    }
    const Eigen::Vector3d shift = refined.origin - input_origin;
    for (auto& position : refined.positions) position = position + shift;
    refined.origin = input_origin;
    refined.roof_blocks.clear();
    refined.roof_blocks.shrink_to_fit();
    return refined;
}

// Whether `checked` selects no point of `input` and says to pass such a cloud through.
bool passes_through(const PointCloud& input, const CheckedRefineOptions& checked) {
    if (!checked.unselected_passes_through || !checked.classes_given || checked.classes.empty()) {
        return false;
    }
    const std::vector<std::size_t> counts = count_classes(input);
    for (const std::uint8_t c : checked.classes) {
        if (counts[c] > 0) return false;
    }
    return true;
}

// What merge_refined gives the unselected points of a refined cloud, for every point.
PointCloud unrefined_whole(PointCloud input, RefineRun& run) {
    const std::size_t n = input.original_count;
    if (input.normals.size() != n) input.normals.assign(n, Eigen::Vector3d::UnitZ());
    input.labels.assign(n, PointLabel::kInterior);
    input.roof_blocks.clear();
    run.input_points = n;
    run.selected_points = 0;
    run.output_points = n;
    return input;
}

}  // namespace

PointCloud refine_selected_points(const PointCloud& input, const RefineCommandOptions& options,
                                  const CheckedRefineOptions& checked, const ProgressSink& progress,
                                  RefineRun& run) {
    require_points(input, run);
    if (passes_through(input, checked)) return unrefined_whole(input, run);
    const auto selected = select_points_by_class(input, checked.classes, checked.classes_given);
    PointCloud work = select_points(input, selected);
    run.input_points = input.size();
    run.selected_points = selected.size();
    refine_work(work, options, checked, progress, run);
    PointCloud output = merge_refined(input, selected, work);
    run.output_points = output.size();
    return output;
}

PointCloud refine_selected_points(PointCloud&& input, const RefineCommandOptions& options,
                                  const CheckedRefineOptions& checked, const ProgressSink& progress,
                                  RefineRun& run) {
    require_points(input, run);
    if (passes_through(input, checked)) return unrefined_whole(std::move(input), run);
    std::vector<std::uint32_t> selected =
        select_points_by_class(input, checked.classes, checked.classes_given);
    if (selected.size() != input.size()) {
        return refine_selected_points(static_cast<const PointCloud&>(input), options, checked,
                                      progress, run);
    }
    // Every point selected (in order: the selection is sorted and has no repeats): the input
    // itself is refined, so the cloud is held once, not as input and working copy.
    selected = {};
    run.input_points = input.size();
    run.selected_points = input.size();
    const Eigen::Vector3d origin = input.origin;
    PointCloud work = std::move(input);
    refine_work(work, options, checked, progress, run);
    PointCloud output = as_merged_whole(std::move(work), origin);
    run.output_points = output.size();
    return output;
}

}  // namespace lidar_refine::cli
