// `lidar-refine synth SCENE OUTPUT` and `lidar-refine eval SCENE CLOUD`: synthetic scenes with
// analytic truth, and metrics of any cloud against that truth.
#include <cstdio>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "lidar_refine/io.hpp"
#include "synth/synth.hpp"

namespace lidar_refine::cli {
namespace {

Sampling parse_sampling(const std::string& text) {
    if (text == "grid") return Sampling::kGrid;
    if (text == "jitter") return Sampling::kJitter;
    if (text == "random") return Sampling::kRandom;
    if (text == "scanlines") return Sampling::kScanlines;
    throw UsageError("--sampling: '" + text + "' is not one of grid, jitter, random, scanlines");
}

std::vector<OptionSpec> scene_options(SceneOptions& options) {
    return {
        {"--density",
         {"PTS_PER_M2"},
         "points per square metre on the roofs (default: scene's own)",
         store_double(options.density, "--density")},
        {"--sampling",
         {"MODE"},
         "grid, jitter, random or scanlines (aerial pattern)",
         [&options](const std::vector<std::string>& v) {
             options.sampling = parse_sampling(v[0]);
         }},
        {"--scan-degrees",
         {"DEGREES"},
         "angle of the scan lines off the x axis, in (0, 90) (default 7; --sampling scanlines)",
         store_double(options.scanline_degrees, "--scan-degrees")},
        {"--noise",
         {"SIGMA_M"},
         "Gaussian noise standard deviation, metres",
         store_double(options.noise_sigma, "--noise")},
        {"--seed",
         {"N"},
         "random seed (default 1)",
         [&options](const std::vector<std::string>& v) {
             const long long seed = parse_integer("--seed", v[0]);
             if (seed < 0) throw UsageError("--seed: must be non-negative, got " + v[0]);
             options.seed = static_cast<std::uint64_t>(seed);
         }},
        {"--keep",
         {"FRACTION"},
         "random fraction of the samples kept, in (0, 1]",
         store_double(options.keep_fraction, "--keep")},
        {"--holes",
         {"K"},
         "cut K random circular holes into the roofs",
         store_int(options.holes, "--holes")},
        {"--offset",
         {"X", "Y", "Z"},
         "added to every coordinate, metres (e.g. 500000 4000000 0)",
         [&options](const std::vector<std::string>& v) {
             options.offset = {parse_double("--offset", v[0]), parse_double("--offset", v[1]),
                               parse_double("--offset", v[2])};
         }},
        {"--points",
         {"N"},
         "scenes that scale (tile): about N points",
         [&options](const std::vector<std::string>& v) {
             const long long n = parse_integer("--points", v[0]);
             if (n < 0) throw UsageError("--points: must be non-negative, got " + v[0]);
             options.target_points = static_cast<std::size_t>(n);
         }},
    };
}

std::string scene_list() {
    std::string text;
    for (const auto& [name, description] : scene_catalogue()) {
        text += "  " + name + std::string(name.size() < 20 ? 20 - name.size() : 1, ' ') +
                description + "\n";
    }
    return text;
}

}  // namespace

std::vector<OptionSpec> scene_option_table(SceneOptions& options) { return scene_options(options); }

void parse_scene_flags(const std::vector<std::string>& flags, SceneOptions& options) {
    options.noise_sigma = -1.0;  // the scene's own default unless --noise is given
    const auto positional = parse_arguments(flags, scene_options(options), "synth");
    if (!positional.empty()) {
        throw UsageError("synth: unexpected argument '" + positional[0] + "'");
    }
}

int run_synth(const std::vector<std::string>& args) {
    SceneOptions options;
    options.noise_sigma = -1.0;  // the scene's own default unless --noise is given
    bool quiet = false;
    auto table = scene_options(options);
    table.push_back({"--quiet", {}, "print nothing on success", store_true(quiet)});
    if (has_help_flag(args)) {
        std::printf("usage: lidar-refine synth SCENE OUTPUT [options]\n\nscenes:\n%s\noptions:\n%s",
                    scene_list().c_str(), format_option_help(table).c_str());
        return 0;
    }
    const auto positional = parse_arguments(args, table, "synth");
    if (positional.size() != 2) {
        throw UsageError("synth: expected SCENE OUTPUT, got " + std::to_string(positional.size()) +
                         " arguments (see lidar-refine synth --help)");
    }
    check_point_cloud_output(positional[1]);
    const SyntheticScene scene = make_scene(positional[0], options);
    write_point_cloud(positional[1], scene.cloud);
    if (!quiet) {
        std::printf("synth: %s: %zu points, nominal spacing %.4g m -> %s\n", scene.name.c_str(),
                    scene.cloud.size(), scene.nominal_spacing, positional[1].c_str());
    }
    return 0;
}

int run_eval(const std::vector<std::string>& args) {
    SceneOptions options;
    options.noise_sigma = -1.0;
    double spacing = 0.0;
    auto table = scene_options(options);
    table.push_back({"--spacing",
                     {"METRES"},
                     "coverage threshold, metres (default: the scene's nominal spacing)",
                     store_double(spacing, "--spacing")});
    if (has_help_flag(args)) {
        std::printf(
            "usage: lidar-refine eval SCENE CLOUD [options]\n\nPrints JSON metrics of CLOUD "
            "against the analytic truth of SCENE, regenerated from the same options as synth.\n\n"
            "scenes:\n%s\noptions:\n%s",
            scene_list().c_str(), format_option_help(table).c_str());
        return 0;
    }
    const auto positional = parse_arguments(args, table, "eval");
    if (positional.size() != 2) {
        throw UsageError("eval: expected SCENE CLOUD, got " + std::to_string(positional.size()) +
                         " arguments (see lidar-refine eval --help)");
    }
    if (spacing < 0.0)
        throw UsageError("--spacing: must be positive, got " + std::to_string(spacing));
    const SyntheticScene scene = make_scene(positional[0], options);
    const PointCloud cloud = read_point_cloud(positional[1]);
    if (spacing == 0.0) spacing = scene.nominal_spacing;
    std::printf("%s\n", metrics_to_json(evaluate_scene(*scene.truth, cloud, spacing)).c_str());
    return 0;
}

}  // namespace lidar_refine::cli
