// Regenerates the up-sampling tables of docs/results.md: the paper's Table 3 (points after each
// step, seconds per step) on the synthetic scenes and the single-building samples, and the
// refined columns of Table 2 (Fig. 10 wedge after smoothing, up-sampling and enhancing).
// Markdown on stdout; the counts are deterministic, the seconds are wall-clock.
//
//   build/tools/upsampling_tables [folder of the real samples]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/refine.hpp"
#include "synth/synth.hpp"

namespace lr = lidar_refine;

namespace {

constexpr int kSeeds = 5;  // Table 2: mean over seeds 1..kSeeds, as the smoothing tables

void print_table3_header() {
    std::printf("| Data set | IP-N | SM-T (s) | US-T (s) | US-N | EU-T (s) | OP-N | s (m) |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
}

void print_table3_row(const std::string& name, const lr::RefineReport& r) {
    std::printf("| %s | %zu | %.2f | %.2f | %zu | %.2f | %zu | %.3f |\n", name.c_str(),
                r.input_points, r.smoothing_seconds, r.upsampling_seconds, r.upsampled_points,
                r.enhancing_seconds, r.output_points, r.smoothing.spacing);
}

lr::RefineReport refine(lr::PointCloud& cloud, const lr::RefineParams& params) {
    auto backend = lr::make_reference_backend();
    return lr::refine_point_cloud(cloud, params, *backend);
}

void table3_synthetic() {
    struct Scene {
        const char* name;
        const char* label;
        lr::Sampling sampling;
    };
    const Scene scenes[] = {
        {"two-blocks", "two-blocks (Fig. 3, 6), noise 1%", lr::Sampling::kGrid},
        {"wedge", "wedge (Fig. 10, 100%), noise 1%", lr::Sampling::kGrid},
        {"square-hole", "square-hole (Fig. 9), no noise", lr::Sampling::kGrid},
        {"nonuniform-plane", "nonuniform-plane (Fig. 8)", lr::Sampling::kGrid},
        {"gable", "gable, no noise", lr::Sampling::kGrid},
        {"gable", "gable, scan lines, noise 0.05 m", lr::Sampling::kScanlines},
        {"tile", "tile (~100,000 points), scan lines, noise 0.05 m", lr::Sampling::kScanlines},
    };
    print_table3_header();
    for (const Scene& scene : scenes) {
        lr::SceneOptions options;
        options.sampling = scene.sampling;
        options.noise_sigma = scene.sampling == lr::Sampling::kScanlines ? 0.05 : -1.0;
        lr::SyntheticScene synthetic = lr::make_scene(scene.name, options);
        print_table3_row(scene.label, refine(synthetic.cloud, lr::RefineParams{}));
    }
}

void table3_real(const std::string& folder) {
    const char* files[] = {"delft_ahn3_1", "delft_ahn3_2", "delft_ahn3_3", "delft_ahn3_4",
                           "fusa_1",       "fusa_2",       "fusa_3",       "fusa_4",
                           "house_1",      "zurich_1",     "zurich_2",     "zurich_3"};
    print_table3_header();
    for (const char* name : files) {
        const std::string path = folder + "/buildings/" + name + ".xyz";
        lr::PointCloud cloud;
        try {
            cloud = lr::read_point_cloud(path);
        } catch (const lr::Error& e) {
            std::printf("| %s | not read: %s |\n", name, e.what());
            continue;
        }
        print_table3_row(name, refine(cloud, lr::RefineParams{}));
    }
}

struct Errors {
    double mean = 0.0, stddev = 0.0;
};

// Distance of every point (labels ignored, inserted points included) to the true surface.
Errors surface_errors(const lr::SceneTruth& truth, const lr::PointCloud& cloud) {
    std::vector<double> d;
    for (std::size_t i = 0; i < cloud.size(); ++i)
        d.push_back(truth.distance_to_surface(cloud.world(i)));
    Errors e;
    for (const double v : d) e.mean += v;
    e.mean /= static_cast<double>(d.size());
    for (const double v : d) e.stddev += (v - e.mean) * (v - e.mean);
    e.stddev = std::sqrt(e.stddev / static_cast<double>(d.size()));
    return e;
}

lr::SyntheticScene wedge(double keep, int seed) {
    lr::SceneOptions options;
    options.noise_sigma = -1.0;
    options.keep_fraction = keep;
    options.seed = static_cast<std::uint64_t>(seed);
    return lr::make_scene("wedge", options);
}

void table2_refined() {
    std::printf(
        "| Data set | points | s used (m) | output points | Original MD (m) | Refined MD (m) "
        "| Original SD (m) | Refined SD (m) |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    const double keeps[] = {1.0, 0.2, 0.05};
    for (const bool shared : {true, false}) {
        for (const double keep : keeps) {
            double n = 0, out = 0, s_used = 0;
            Errors before, after;
            for (int seed = 1; seed <= kSeeds; ++seed) {
                lr::RefineParams params;
                if (shared) {
                    // One spacing for all densities: the 5% cloud's estimate (as docs/results.md's
                    // smoothing rows and docs/decisions.md, "Fig. 10").
                    const lr::SyntheticScene sparse = wedge(0.05, seed);
                    params.spacing.spacing = lr::estimate_spacing(sparse.cloud, {}).spacing;
                }
                lr::SyntheticScene scene = wedge(keep, seed);
                const Errors b = surface_errors(*scene.truth, scene.cloud);
                const lr::RefineReport r = refine(scene.cloud, params);
                const Errors a = surface_errors(*scene.truth, scene.cloud);
                n += static_cast<double>(r.input_points);
                out += static_cast<double>(r.output_points);
                s_used += r.smoothing.spacing;
                before.mean += b.mean, before.stddev += b.stddev;
                after.mean += a.mean, after.stddev += a.stddev;
            }
            const double k = kSeeds;
            std::printf("| %g%%, %s | %.0f | %.2f | %.0f | %.4f | %.4f | %.4f | %.4f |\n",
                        100.0 * keep, shared ? "shared s" : "own s (default)", n / k, s_used / k,
                        out / k, before.mean / k, after.mean / k, before.stddev / k,
                        after.stddev / k);
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    const std::string folder = argc > 1 ? argv[1] : LIDAR_REFINE_DATA_DIR;
    std::printf("### Table 3, synthetic scenes (seed 1, default parameters)\n\n");
    table3_synthetic();
    std::printf("\n### Table 3, single buildings (%s/buildings, default parameters)\n\n",
                folder.c_str());
    table3_real(folder);
    std::printf(
        "\n### Table 2, refined (smoothing, up-sampling and enhancing; mean of seeds "
        "1-%d)\n\n",
        kSeeds);
    table2_refined();
    return 0;
}
