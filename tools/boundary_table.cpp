// The boundary table of docs/results.md: how far the points labelled boundary lie from the true
// outline, before and after refinement, on scenes with analytic truth in aerial scan lines.
// Of the original points labelled boundary (labels 1 and 3 after the run) whose input position
// lies within 2 r of the true outline: the mean x-y distance to it at their input and at their
// output positions (after the smoothing step), and, after the whole pipeline, the same mean over
// every point labelled boundary, inserted ones too; and the farthest any point lies outside the
// true footprint (the largest over the seeds). Markdown on stdout; deterministic.
//
//   build/tools/boundary_table

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "lidar_refine/refine.hpp"
#include "synth/synth.hpp"

namespace lr = lidar_refine;

namespace {

constexpr int kSeeds = 3;

struct Row {
    double input = 0.0, smoothed = 0.0, refined = 0.0;
    // Farthest outside the footprint, metres.
    double outside_input = 0.0, outside_smoothed = 0.0, outside_refined = 0.0;
};

// The farthest x-y distance outside the true footprint of any point of `cloud`, metres.
double farthest_outside(const lr::SceneTruth& truth, const lr::PointCloud& cloud) {
    double farthest = 0.0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d w = cloud.world(i);
        if (!truth.inside_footprint(w)) farthest = std::max(farthest, truth.distance_to_outline(w));
    }
    return farthest;
}

lr::SyntheticScene scene_of(const std::string& name, double scan_degrees, int seed) {
    return lr::make_scene(name,
                          lr::aerial_scan_options(static_cast<std::uint64_t>(seed), scan_degrees));
}

// Input and output world positions of the original points labelled boundary in `cloud`.
void boundary_positions(const lr::PointCloud& input, const lr::PointCloud& output,
                        std::vector<Eigen::Vector3d>& before, std::vector<Eigen::Vector3d>& after) {
    for (std::size_t i = 0; i < output.original_count; ++i) {
        if (!lr::is_boundary(output.labels[i])) continue;
        before.push_back(input.world(i));
        after.push_back(output.world(i));
    }
}

Row measure(const std::string& name, double scan_degrees, int seed,
            const lr::RefineParams& params) {
    const lr::SyntheticScene scene = scene_of(name, scan_degrees, seed);
    const auto backend = lr::make_reference_backend();
    lr::PointCloud smoothed = scene.cloud;
    const lr::RefineReport report =
        lr::refine_point_cloud(smoothed, params, *backend, lr::RefineSteps::smoothing_only());
    const double reach = 2.0 * report.params.boundary.radius;
    std::vector<Eigen::Vector3d> before, after;
    boundary_positions(scene.cloud, smoothed, before, after);
    // The same points at both positions: those whose input lies near the outline.
    std::vector<Eigen::Vector3d> near_before, near_after;
    for (std::size_t k = 0; k < before.size(); ++k) {
        if (scene.truth->distance_to_outline(before[k]) > reach) continue;
        near_before.push_back(before[k]);
        near_after.push_back(after[k]);
    }
    Row row;
    row.input = lr::near_outline_error(*scene.truth, near_before, reach).mean;
    row.smoothed =
        lr::near_outline_error(*scene.truth, near_after, std::numeric_limits<double>::infinity())
            .mean;
    row.outside_input = farthest_outside(*scene.truth, scene.cloud);
    row.outside_smoothed = farthest_outside(*scene.truth, smoothed);

    lr::PointCloud refined = scene.cloud;
    lr::refine_point_cloud(refined, params, *backend);
    std::vector<Eigen::Vector3d> labelled;
    for (std::size_t i = 0; i < refined.size(); ++i) {
        if (lr::is_boundary(refined.labels[i])) labelled.push_back(refined.world(i));
    }
    row.refined = lr::near_outline_error(*scene.truth, labelled, reach).mean;
    row.outside_refined = farthest_outside(*scene.truth, refined);
    return row;
}

}  // namespace

int main(int argc, char** argv) {
    lr::RefineParams params;
    if (argc == 3 && std::string(argv[1]) == "--push") {
        params.boundary_push.fraction = std::stod(argv[2]);
    } else if (argc != 1) {
        std::fprintf(stderr, "usage: boundary_table [--push FRACTION]\n");
        return 2;
    }
    std::printf("boundary push %.2f\n\n", params.boundary_push.fraction);
    std::printf(
        "| scene (scan lines, 25 pts/m^2, noise 0.25 s, 2 holes; mean of seeds 1-%d) | input (m) "
        "| after smoothing (m) | ratio | after the pipeline (m) | ratio | farthest outside: input, "
        "smoothed, refined (m) |\n",
        kSeeds);
    std::printf("|---|---|---|---|---|---|---|\n");
    // The scenes with the scan lines 7 degrees off x, then steeper angles and a curved
    // outline.
    const std::vector<std::pair<std::string, double>> scenes = {
        {"hip", 7.0},   {"l-shape", 7.0},  {"two-blocks", 7.0}, {"square-hole", 7.0},
        {"gable", 7.0}, {"round", 7.0},    {"hip", 45.0},       {"l-shape", 45.0},
        {"hip", 80.0},  {"l-shape", 80.0},
    };
    for (const auto& [name, degrees] : scenes) {
        Row mean;
        for (int seed = 1; seed <= kSeeds; ++seed) {
            const Row r = measure(name, degrees, seed, params);
            mean.input += r.input / kSeeds;
            mean.smoothed += r.smoothed / kSeeds;
            mean.refined += r.refined / kSeeds;
            mean.outside_input = std::max(mean.outside_input, r.outside_input);
            mean.outside_smoothed = std::max(mean.outside_smoothed, r.outside_smoothed);
            mean.outside_refined = std::max(mean.outside_refined, r.outside_refined);
        }
        std::printf(
            "| %s, lines %.0f deg | %.3f | %.3f | %.2f | %.3f | %.2f | %.3f, %.3f, %.3f |\n",
            name.c_str(), degrees, mean.input, mean.smoothed, mean.smoothed / mean.input,
            mean.refined, mean.refined / mean.input, mean.outside_input, mean.outside_smoothed,
            mean.outside_refined);
    }
    return 0;
}
