#include "cli/tile_parameters.hpp"

#include <algorithm>

#include "lidar_refine/error.hpp"

namespace lidar_refine::cli {

bool is_run_time_flag(const std::string& flag) {
    return flag == "--backend" || flag == "--device" || flag == "--report" || flag == "--quiet";
}

std::vector<OptionSpec> recording(std::vector<OptionSpec> table, GivenFlags& given) {
    for (OptionSpec& spec : table) {
        auto apply = spec.apply;
        spec.apply = [apply, flag = spec.flag, &given](const std::vector<std::string>& v) {
            apply(v);
            std::vector<std::string> entry{flag};
            entry.insert(entry.end(), v.begin(), v.end());
            given.push_back(std::move(entry));
        };
    }
    return table;
}

std::vector<OptionSpec> recorded_parameter_table(RefineCommandOptions& options, GivenFlags& given) {
    std::vector<OptionSpec> table = refine_option_table(options);
    table.erase(std::remove_if(table.begin(), table.end(),
                               [](const OptionSpec& spec) { return is_run_time_flag(spec.flag); }),
                table.end());
    return recording(std::move(table), given);
}

std::vector<std::string> manifest_parameters(const GivenFlags& given) {
    std::vector<std::string> parameters;
    for (const auto& entry : given) {
        const std::string& flag = entry.front();
        if (is_run_time_flag(flag) || flag == "--spacing" || flag == "--force" ||
            flag == "--classes") {
            continue;
        }
        parameters.insert(parameters.end(), entry.begin(), entry.end());
    }
    return parameters;
}

tiles::TilingRequest make_tiling_request(const std::vector<std::string>& inputs,
                                         const std::string& output_dir, double size, double halo,
                                         const RefineCommandOptions& options,
                                         const CheckedRefineOptions& checked,
                                         const GivenFlags& given) {
    tiles::TilingRequest request;
    request.inputs = inputs;
    request.output_dir = output_dir;
    request.size = size;
    request.halo = halo;
    request.params = options.params;
    request.steps = checked.steps;
    request.classes = checked.classes;
    request.classes_given = checked.classes_given;
    request.parameters = manifest_parameters(given);
    return request;
}

bool gives_parameters(const GivenFlags& given) {
    return std::any_of(given.begin(), given.end(),
                       [](const auto& entry) { return !is_run_time_flag(entry.front()); });
}

RefineCommandOptions manifest_refine_options(const tiles::TileManifest& manifest,
                                             const RefineCommandOptions& run_time) {
    RefineCommandOptions options;
    GivenFlags ignored;
    const auto table = recorded_parameter_table(options, ignored);
    try {
        const auto positional = parse_arguments(manifest.refine_arguments, table, "refine");
        if (!positional.empty()) throw UsageError("'" + positional.front() + "' is no option");
    } catch (const UsageError& e) {
        throw InputError(std::string("manifest: refine_arguments: ") + e.what());
    }
    options.backend = run_time.backend;
    options.device = run_time.device;
    options.quiet = run_time.quiet;
    return options;
}

CheckedRefineOptions check_tile_options(const RefineCommandOptions& options) {
    CheckedRefineOptions checked = check_refine_options(options);
    checked.unselected_passes_through = true;
    return checked;
}

tiles::SeamRules manifest_seam_rules(const tiles::TileManifest& manifest) {
    const RefineCommandOptions options = manifest_refine_options(manifest, {});
    const RefineParams p = options.params.resolve(manifest.spacing);
    tiles::SeamRules rules;
    rules.separation = p.upsampling.min_separation * p.upsampling.gamma;
    rules.feature_separation = p.enhance.min_separation * p.enhance.gamma_enhance;
    return rules;
}

}  // namespace lidar_refine::cli
