// Regenerates the measured tables of docs/results.md and docs/decisions.md: the paper's Table 1
// (Fig. 9) and the smoothing part of Table 2 (Fig. 10), the iteration sweeps behind the default
// iteration counts and the boundary-rule comparison. Markdown on stdout; deterministic.
//
//   build/tools/results_tables > docs/results_tables.md

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "lidar_refine/refine.hpp"
#include "synth/synth.hpp"

namespace lr = lidar_refine;

namespace {

constexpr int kSeeds = 5;  // every number is the mean over seeds 1..kSeeds

struct Case {
    std::string scene;
    double noise = -1.0;  // per-axis sigma in metres; < 0 = the scene's paper noise
    double keep = 1.0;
    lr::Sampling sampling = lr::Sampling::kGrid;
};

lr::SyntheticScene make(const Case& c, int seed) {
    lr::SceneOptions options;
    options.noise_sigma = c.noise;
    options.keep_fraction = c.keep;
    options.sampling = c.sampling;
    options.seed = static_cast<std::uint64_t>(seed);
    return lr::make_scene(c.scene, options);
}

struct Run {
    double spacing = 0;                      // s the run used, metres
    lr::SceneMetrics before, after;          // labels of the run on both
    lr::SceneMetrics all_before, all_after;  // every point counted as interior
    double edge_before = 0, edge_after = 0, hole_before = 0, hole_after = 0;  // square-hole only
};

Run run(const Case& c, const lr::RefineParams& params, int seed) {
    const lr::SyntheticScene scene = make(c, seed);
    lr::PointCloud cloud = scene.cloud;
    auto backend = lr::make_reference_backend();
    const lr::SmoothingReport report =
        lr::refine_point_cloud(cloud, params, *backend, lr::RefineSteps::smoothing_only())
            .smoothing;
    lr::PointCloud before = scene.cloud;
    before.labels = cloud.labels;
    Run r;
    r.spacing = report.spacing;
    const double s = scene.nominal_spacing;
    r.before = lr::evaluate_scene(*scene.truth, before, s);
    r.after = lr::evaluate_scene(*scene.truth, cloud, s);
    before.labels.clear();
    lr::PointCloud unlabelled = cloud;
    unlabelled.labels.clear();
    r.all_before = lr::evaluate_scene(*scene.truth, before, s);
    r.all_after = lr::evaluate_scene(*scene.truth, unlabelled, s);
    if (c.scene == "square-hole") {
        std::size_t edge = 0, hole = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (!lr::is_boundary(cloud.labels[i])) continue;
            const Eigen::Vector3d w0 = scene.cloud.world(i), w1 = cloud.world(i);
            const double dx = std::min(w0.x(), 20.0 - w0.x());
            const double dy = std::min(w0.y(), 20.0 - w0.y());
            const double d0 = scene.truth->distance_to_outline(w0);
            const double d1 = scene.truth->distance_to_outline(w1);
            if (std::min(dx, dy) < 2.0 && std::max(dx, dy) >= 2.0) {
                r.edge_before += d0, r.edge_after += d1, ++edge;
            } else if (std::abs((w0.head<2>() - Eigen::Vector2d(10, 10)).norm() - 5.0) < 2.0) {
                r.hole_before += d0, r.hole_after += d1, ++hole;
            }
        }
        r.edge_before /= static_cast<double>(edge), r.edge_after /= static_cast<double>(edge);
        r.hole_before /= static_cast<double>(hole), r.hole_after /= static_cast<double>(hole);
    }
    return r;
}

// Mean of a field over the seeds.
double mean_over_seeds(const Case& c, const lr::RefineParams& params,
                       const std::function<double(const Run&)>& field) {
    double sum = 0.0;
    for (int seed = 1; seed <= kSeeds; ++seed) sum += field(run(c, params, seed));
    return sum / kSeeds;
}

std::vector<Run> runs(const Case& c, const lr::RefineParams& params) {
    std::vector<Run> out;
    for (int seed = 1; seed <= kSeeds; ++seed) out.push_back(run(c, params, seed));
    return out;
}

double mean(const std::vector<Run>& rs, const std::function<double(const Run&)>& field) {
    double sum = 0.0;
    for (const Run& r : rs) sum += field(r);
    return sum / static_cast<double>(rs.size());
}

void table1(double sigma_per_fraction, const char* title) {
    std::printf("\n### %s\n\n", title);
    std::printf(
        "| Data set | Interior MD (m) | Interior SD (m) | Boundary MD (m) | "
        "Boundary SD (m) | edge MD (m) | hole MD (m) |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (const double fraction : {0.5, 1.0}) {
        const Case c{"square-hole", fraction * 0.5 * sigma_per_fraction};
        const std::vector<Run> rs = runs(c, lr::RefineParams{});
        const int percent = static_cast<int>(100 * fraction);
        std::printf("| %d%% noise, original | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f |\n", percent,
                    mean(rs, [](const Run& r) { return r.before.interior_mean; }),
                    mean(rs, [](const Run& r) { return r.before.interior_stddev; }),
                    mean(rs, [](const Run& r) { return r.before.boundary_mean; }),
                    mean(rs, [](const Run& r) { return r.before.boundary_stddev; }),
                    mean(rs, [](const Run& r) { return r.edge_before; }),
                    mean(rs, [](const Run& r) { return r.hole_before; }));
        std::printf("| %d%% noise, smoothed | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f |\n", percent,
                    mean(rs, [](const Run& r) { return r.after.interior_mean; }),
                    mean(rs, [](const Run& r) { return r.after.interior_stddev; }),
                    mean(rs, [](const Run& r) { return r.after.boundary_mean; }),
                    mean(rs, [](const Run& r) { return r.after.boundary_stddev; }),
                    mean(rs, [](const Run& r) { return r.edge_after; }),
                    mean(rs, [](const Run& r) { return r.hole_after; }));
    }
}

// Fig. 10's one parameter set ("Same parameters are applied"): the spacing estimate_spacing
// gives on the 5% wedge of the same seed, used for all three densities (docs/decisions.md,
// "Fig. 10: one parameter set for all densities").
double fig10_shared_spacing(int seed) {
    const lr::SyntheticScene sparsest = make(Case{"wedge", -1.0, 0.05}, seed);
    return lr::estimate_spacing(sparsest.cloud, lr::SpacingParams{}).spacing;
}

// One row set of Table 2: every density with the shared spacing, or with its own estimate
// (the default a user gets without --spacing).
void table2_rows(bool shared) {
    for (const double keep : {1.0, 0.2, 0.05}) {
        const Case c{"wedge", -1.0, keep};
        std::vector<Run> rs;
        for (int seed = 1; seed <= kSeeds; ++seed) {
            lr::RefineParams params;
            if (shared) params.spacing.spacing = fig10_shared_spacing(seed);
            rs.push_back(run(c, params, seed));
        }
        std::printf("| %d%%, %s | %zu | %.2f | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f |\n",
                    static_cast<int>(100 * keep), shared ? "shared s" : "own s (default)",
                    rs.front().before.point_count, mean(rs, [](const Run& r) { return r.spacing; }),
                    mean(rs, [](const Run& r) { return r.all_before.interior_mean; }),
                    mean(rs, [](const Run& r) { return r.all_after.interior_mean; }),
                    mean(rs, [](const Run& r) { return r.all_before.interior_stddev; }),
                    mean(rs, [](const Run& r) { return r.all_after.interior_stddev; }),
                    mean(rs, [](const Run& r) { return r.before.interior_mean; }),
                    mean(rs, [](const Run& r) { return r.after.interior_mean; }));
    }
}

void table2() {
    std::printf(
        "\n### Table 2 (Fig. 10): wedge, noise 1%% of the bounding-box diagonal "
        "(0.89 m)\n\n");
    std::printf(
        "| Data set | points | s used (m) | Original MD (m) | Refined MD (m) | Original SD (m) "
        "| Refined SD (m) | Interior MD, original (m) | Interior MD, refined (m) |\n"
        "|---|---|---|---|---|---|---|---|---|\n");
    table2_rows(true);
    table2_rows(false);
}

void interior_sweep() {
    std::printf(
        "\n### Interior iterations: interior MD after smoothing (m), normal = position "
        "iterations\n\n");
    const std::vector<std::pair<const char*, Case>> cases = {
        {"Fig. 3 two-blocks, paper noise", Case{"two-blocks"}},
        {"Fig. 9, 100% noise", Case{"square-hole", 0.5 / std::sqrt(3.0)}},
        {"Fig. 10 wedge, 5%", Case{"wedge", -1.0, 0.05}},
        {"Fig. 10 wedge, 100%", Case{"wedge", -1.0, 1.0}}};
    std::printf("| iterations |");
    for (const auto& c : cases) std::printf(" %s |", c.first);
    std::printf(" seconds (wedge 100%%) |\n|---|");
    for (std::size_t i = 0; i <= cases.size(); ++i) std::printf("---|");
    std::printf("\n| input |");
    for (const auto& c : cases) {
        std::printf(" %.4f |", mean_over_seeds(c.second, lr::RefineParams{}, [](const Run& r) {
                        return r.before.interior_mean;
                    }));
    }
    std::printf(" |\n");
    for (const int it : {1, 2, 4, 8, 16}) {
        lr::RefineParams params;
        params.normal_smoothing.iterations = it;
        params.position_smoothing.iterations = it;
        std::printf("| %d |", it);
        for (const auto& c : cases) {
            std::printf(" %.4f |", mean_over_seeds(c.second, params, [](const Run& r) {
                            return r.after.interior_mean;
                        }));
        }
        lr::PointCloud cloud = make(cases.back().second, 1).cloud;
        auto backend = lr::make_reference_backend();
        const lr::SmoothingReport report =
            lr::refine_point_cloud(cloud, params, *backend, lr::RefineSteps::smoothing_only())
                .smoothing;
        double seconds = 0.0;
        for (const auto& stage : report.stages) {
            if (stage.name == "normal_smoothing" || stage.name == "position_smoothing") {
                seconds += stage.seconds;
            }
        }
        std::printf(" %.2f |\n", seconds);
    }
}

void boundary_sweep() {
    std::printf("\n### Boundary iterations (Fig. 9): edge / hole MD after smoothing (m)\n\n");
    std::printf(
        "| direction it. | position it. | 50%%: edge | 50%%: hole | 100%%: edge | "
        "100%%: hole |\n|---|---|---|---|---|---|\n");
    const Case half{"square-hole", 0.25 / std::sqrt(3.0)};
    const Case full{"square-hole", 0.5 / std::sqrt(3.0)};
    for (const auto& [d, p] : std::vector<std::pair<int, int>>{
             {0, 0}, {1, 1}, {2, 1}, {2, 2}, {2, 4}, {4, 4}, {2, 8}, {8, 8}}) {
        lr::RefineParams params;
        params.boundary_direction_smoothing.iterations = d;
        params.boundary_position_smoothing.iterations = p;
        const std::vector<Run> a = runs(half, params), b = runs(full, params);
        std::printf("| %d | %d | %.4f | %.4f | %.4f | %.4f |\n", d, p,
                    mean(a, [](const Run& r) { return r.edge_after; }),
                    mean(a, [](const Run& r) { return r.hole_after; }),
                    mean(b, [](const Run& r) { return r.edge_after; }),
                    mean(b, [](const Run& r) { return r.hole_after; }));
    }
}

// algorithm.md section 1, measured weakness: deep-interior labelling and outline coverage on the
// Fig. 3 building in scan lines with noise 0.25 s, for each minimum neighbourhood size.
void boundary_rules() {
    std::printf("\n### Boundary rule on scan lines (Fig. 3, noise 0.25 s)\n\n");
    std::printf(
        "| min_neighbours | deep interior labelled | outline coverage | "
        "boundary points |\n|---|---|---|---|\n");
    for (const int minimum : {0, 12, 16, 20, 24, 32}) {
        double deep_sum = 0.0, coverage_sum = 0.0, boundary_sum = 0.0;
        for (int seed = 1; seed <= kSeeds; ++seed) {
            lr::SyntheticScene scene =
                make(Case{"two-blocks", 0.125, 1.0, lr::Sampling::kScanlines}, seed);
            lr::RefineParams params;
            params.boundary.min_neighbours = minimum;
            const double s = scene.nominal_spacing;
            const lr::RefineParams p = params.resolve(s);
            auto backend = lr::make_reference_backend();
            lr::estimate_normals(scene.cloud, p.normals, *backend);
            lr::detect_boundary(scene.cloud, p.boundary, *backend);
            std::size_t deep = 0, deep_labelled = 0, labelled_count = 0;
            for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
                const Eigen::Vector3d w = scene.cloud.world(i);
                const bool b = lr::is_boundary(scene.cloud.labels[i]);
                if (b) ++labelled_count;
                if (scene.truth->inside_footprint(w) &&
                    scene.truth->distance_to_outline(w) > 2.0 * p.boundary.radius) {
                    ++deep;
                    deep_labelled += b ? 1 : 0;
                }
            }
            deep_sum += static_cast<double>(deep_labelled) / static_cast<double>(deep);
            coverage_sum += lr::outline_coverage(*scene.truth, scene.cloud, s);
            boundary_sum +=
                static_cast<double>(labelled_count) / static_cast<double>(scene.cloud.size());
        }
        std::printf("| %d%s | %.2f%% | %.1f%% | %.1f%% |\n", minimum,
                    minimum == 0 ? " (literal)" : "", 100 * deep_sum / kSeeds,
                    100 * coverage_sum / kSeeds, 100 * boundary_sum / kSeeds);
    }
}

}  // namespace

int main() {
    std::printf("<!-- generated by tools/results_tables.cpp; mean over seeds 1..%d -->\n", kSeeds);
    table1(1.0 / std::sqrt(3.0),
           "Table 1 (Fig. 9): square with a hole, noise of RMS length 50% / 100% of s");
    table1(1.0, "Table 1, variant: per-axis sigma 50% / 100% of s");
    table2();
    interior_sweep();
    boundary_sweep();
    boundary_rules();
    return 0;
}
