// The feature enhancing table of docs/decisions.md ("Feature enhancing"): on scenes with
// analytic truth in aerial scan lines (25 pts/m^2, noise 0.25 s, two holes), how many points
// enhancing inserts, where they land, and whether the points at ridges and steps get closer to
// the surface or farther. Columns, as means over seeds 1-3: points after up-sampling and after
// enhancing; the mean distance to the true surface of the points within 2 s (x-y) of a true
// ridge or step, after up-sampling and after enhancing, and the largest rise of it on one
// seed; the share of the points enhancing inserted (label kInsertedFeature) that lie within
// 2 s of a ridge or step or within 1.4 s of the outline, where enhancing is meant to work, and
// its lowest seed. Then the rows every rule of docs/decisions.md is compared on (the clean
// gable's ridge and rim densities, two-blocks with the paper's noise), and the growth on a real
// AHN3 crop (whole file, default parameters, the serial reference) and its seconds. Markdown
// on stdout; the counts and errors are deterministic, the seconds are wall-clock.
//
//   build/tools/enhancing_table [--no-delft] [folder of the real samples]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/refine.hpp"
#include "synth/synth.hpp"

namespace lr = lidar_refine;

namespace {

constexpr int kSeeds = 3;
constexpr double kFeatureBand = 2.0;  // spacings (x-y) from a ridge or step
constexpr double kOutlineBand = 1.4;  // spacings (x-y) from the outline

struct Row {
    double upsampled = 0.0, enhanced = 0.0;              // points
    double error_upsampled = 0.0, error_enhanced = 0.0;  // metres
    double near_share = 0.0;                             // of the inserted enhancing points
};

lr::SyntheticScene scene_of(const std::string& name, int seed) {
    return lr::make_scene(name, lr::aerial_scan_options(static_cast<std::uint64_t>(seed)));
}

// Mean distance to the surface of the points within the feature band; the up-sampled cloud
// leaves the enhancing points out (enhancing only appends, and labels what it appends).
struct BandError {
    double sum = 0.0;
    std::size_t count = 0;
    double mean() const { return count > 0 ? sum / static_cast<double>(count) : 0.0; }
};

Row measure(const std::string& name, int seed) {
    const lr::SyntheticScene scene = scene_of(name, seed);
    const lr::SceneTruth& truth = *scene.truth;
    const double s = scene.nominal_spacing;
    const auto backend = lr::make_reference_backend();
    lr::PointCloud cloud = scene.cloud;
    const lr::RefineReport report = lr::refine_point_cloud(cloud, lr::RefineParams{}, *backend);
    BandError before, after;
    std::size_t inserted = 0, near = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d w = cloud.world(i);
        const bool enhancing = cloud.labels[i] == lr::PointLabel::kInsertedFeature;
        const bool at_feature = truth.distance_to_feature(w) < kFeatureBand * s;
        if (at_feature) {
            const double error = truth.distance_to_surface(w);
            after.sum += error;
            ++after.count;
            if (!enhancing) {
                before.sum += error;
                ++before.count;
            }
        }
        if (!enhancing) continue;
        ++inserted;
        if (at_feature || truth.distance_to_outline(w) < kOutlineBand * s) ++near;
    }
    Row row;
    row.upsampled = static_cast<double>(report.upsampled_points);
    row.enhanced = static_cast<double>(report.output_points);
    row.error_upsampled = before.mean();
    row.error_enhanced = after.mean();
    row.near_share = inserted > 0 ? static_cast<double>(near) / static_cast<double>(inserted) : 1.0;
    return row;
}

void print_synthetic() {
    std::printf(
        "| scene (scan lines, 25 pts/m^2, noise 0.25 s, 2 holes; mean of seeds 1-%d) | US-N | "
        "OP-N | growth | ridge/step error after US (mm) | after enhancing (mm) | largest change "
        "of a seed (mm) | inserted near a feature or outline | lowest seed |\n",
        kSeeds);
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (const char* name : {"hip", "two-blocks", "l-shape", "gable", "square-hole"}) {
        Row mean;
        double lowest_share = 1.0, worst_change = -1e9;  // over the seeds
        for (int seed = 1; seed <= kSeeds; ++seed) {
            const Row r = measure(name, seed);
            lowest_share = std::min(lowest_share, r.near_share);
            worst_change = std::max(worst_change, r.error_enhanced - r.error_upsampled);
            mean.upsampled += r.upsampled / kSeeds;
            mean.enhanced += r.enhanced / kSeeds;
            mean.error_upsampled += r.error_upsampled / kSeeds;
            mean.error_enhanced += r.error_enhanced / kSeeds;
            mean.near_share += r.near_share / kSeeds;
        }
        std::printf("| %s | %.0f | %.0f | %.2f | %.1f | %.1f | %+.2f | %.2f | %.2f |\n", name,
                    mean.upsampled, mean.enhanced, mean.enhanced / mean.upsampled,
                    1e3 * mean.error_upsampled, 1e3 * mean.error_enhanced, 1e3 * worst_change,
                    mean.near_share, lowest_share);
    }
}

// The rows docs/decisions.md keeps for every rule: on the clean gable (grid, s = 0.5 m; ridge
// along x at y = 6 m, outline 20 x 12 m) the density within 2 s of the ridge and of the
// outline over the density of the rest after enhancing, and the rest's point count, which
// enhancing must not change; on two-blocks with the paper's 1% noise, the points after
// enhancing.
void print_reference_rows() {
    const lr::SyntheticScene gable = lr::make_scene("gable", lr::SceneOptions{});
    const double b = kFeatureBand * gable.nominal_spacing;
    const auto backend = lr::make_reference_backend();
    lr::PointCloud cloud = gable.cloud;
    const lr::RefineReport report = lr::refine_point_cloud(cloud, lr::RefineParams{}, *backend);
    std::size_t ridge = 0, rims = 0, far = 0, far_before = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d w = cloud.world(i);
        if (gable.truth->distance_to_outline(w) < b) {
            ++rims;
        } else if (std::abs(w.y() - 6.0) < b) {
            ++ridge;
        } else {
            ++far;
            if (i < report.upsampled_points) ++far_before;
        }
    }
    // Band areas in closed form (x-y), as in tests/reference/feature_enhancing_test.cpp.
    const double rim_area = 20.0 * 12.0 - (20.0 - 2 * b) * (12.0 - 2 * b);
    const double ridge_area = (20.0 - 2 * b) * 2 * b;
    const double far_density = static_cast<double>(far) / (20.0 * 12.0 - rim_area - ridge_area);
    lr::SceneOptions noisy;
    noisy.noise_sigma = -1.0;  // the scene's default: 1% of the bounding-box diagonal
    lr::PointCloud blocks = lr::make_scene("two-blocks", noisy).cloud;
    const lr::RefineReport blocks_report =
        lr::refine_point_cloud(blocks, lr::RefineParams{}, *backend);
    std::printf(
        "\n| gable ridge / rim ratio | gable far points | two-blocks (1%% noise) points |\n");
    std::printf("|---|---|---|\n");
    std::printf("| %.2f / %.2f | %zu -> %zu | %zu |\n",
                static_cast<double>(ridge) / ridge_area / far_density,
                static_cast<double>(rims) / rim_area / far_density, far_before, far,
                blocks_report.output_points);
}

void print_delft(const std::string& folder) {
    const std::string path = folder + "/delft_ahn3_crop.las";
    lr::PointCloud cloud;
    try {
        cloud = lr::read_point_cloud(path);
    } catch (const lr::Error& e) {
        std::printf("\ndelft_ahn3_crop not read: %s\n", e.what());
        return;
    }
    const auto backend = lr::make_reference_backend();
    const lr::RefineReport r = lr::refine_point_cloud(cloud, lr::RefineParams{}, *backend);
    std::printf("\n| delft_ahn3_crop.las (serial) | US-N | OP-N | growth | EU-T (s) |\n");
    std::printf("|---|---|---|---|---|\n");
    std::printf("| whole file, default parameters | %zu | %zu | %.2f | %.1f |\n",
                r.upsampled_points, r.output_points,
                static_cast<double>(r.output_points) / static_cast<double>(r.upsampled_points),
                r.enhancing_seconds);
}

}  // namespace

int main(int argc, char** argv) {
    bool delft = true;
    std::string folder = LIDAR_REFINE_DATA_DIR;
    for (int a = 1; a < argc; ++a) {
        if (std::strcmp(argv[a], "--no-delft") == 0) {
            delft = false;
        } else {
            folder = argv[a];
        }
    }
    print_synthetic();
    print_reference_rows();
    if (delft) print_delft(folder);
    return 0;
}
