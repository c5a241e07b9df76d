// The wall table of docs/results.md: how straight the refined boundary runs along real walls.
// The Delft AHN3 crop's building points (class 6) are refined on the serial reference with
// default parameters, and the boundary points near each edge of the official BGT footprints
// (same RD New frame, EPSG:28992) are compared with the edge's line. The spread (standard
// deviation of the signed distance) says how straight they run, the robust spread (from the
// median absolute deviation) how straight the points along the wall run without the boundary
// points of holes, dormers and inner rows that share the band, the offset (mean absolute
// distance) how far from the wall they lie, the outward mean on which side. Positions: the input
// positions of the points the smoothing step labels boundary ("raw"), their smoothed positions,
// and every boundary point after the whole pipeline, inserted ones included. Markdown on stdout;
// deterministic.
//
//   build/tools/wall_spread_table [folder of the real samples] [--push FRACTION]

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "footprint_walls.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/refine.hpp"

namespace lr = lidar_refine;
using lr::tools::Footprint;
using lr::tools::kMinWallLength;
using lr::tools::read_footprints;
using lr::tools::Wall;
using lr::tools::walls_of;

namespace {

constexpr double kBand = 1.0;          // metres either side of the wall line
constexpr double kCornerMargin = 0.5;  // metres kept clear of each end, so corners stay out
constexpr std::size_t kMinWallPoints = 10;
constexpr double kFarInside = 0.25;  // metres inside the wall: off the outline's row
constexpr std::size_t kTopBuildings = 4;

// Signed distances (positive outside the footprint) of the points near one wall.
struct WallStats {
    std::vector<double> distances;  // metres

    std::size_t count() const { return distances.size(); }
    void add(double d) { distances.push_back(d); }
    double sum() const { return std::accumulate(distances.begin(), distances.end(), 0.0); }
    double mean() const { return sum() / static_cast<double>(count()); }
    double sum_abs() const {
        double total = 0.0;
        for (const double d : distances) total += std::abs(d);
        return total;
    }
    double spread() const {
        const double m = mean();
        double sum_sq = 0.0;
        for (const double d : distances) sum_sq += (d - m) * (d - m);
        return std::sqrt(sum_sq / static_cast<double>(count()));
    }
    // 1.4826 x the median absolute deviation from the median: the standard deviation of the
    // points that run along the wall, not moved by the boundary points of holes, steps and inner
    // rows that also lie in the band (a normal distribution's sigma).
    double robust_spread() const {
        std::vector<double> d = distances;
        const double median = median_of(d);
        for (double& x : d) x = std::abs(x - median);
        return 1.4826 * median_of(d);
    }

  private:
    static double median_of(std::vector<double>& values) {
        const std::size_t half = values.size() / 2;
        std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(half),
                         values.end());
        const double upper = values[half];
        if (values.size() % 2 == 1) return upper;
        return 0.5 *
               (upper + *std::max_element(values.begin(),
                                          values.begin() + static_cast<std::ptrdiff_t>(half)));
    }
};

std::vector<WallStats> measure(const std::vector<Wall>& walls,
                               const std::vector<Eigen::Vector2d>& points) {
    std::vector<WallStats> stats(walls.size());
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const Wall& wall = walls[w];
        for (const Eigen::Vector2d& p : points) {
            const Eigen::Vector2d q = p - wall.start;
            const double t = q.dot(wall.along);
            const double d = q.dot(wall.outward);
            if (t >= kCornerMargin && t <= wall.length - kCornerMargin && std::abs(d) <= kBand) {
                stats[w].add(d);
            }
        }
    }
    return stats;
}

// Weighted by point count over the selected walls.
struct Summary {
    std::size_t walls = 0, points = 0;
    double spread = 0.0, robust_spread = 0.0, offset = 0.0, outward = 0.0;  // metres
    double far_inside = 0.0;  // share of the points more than kFarInside inside the wall
};

Summary summarise(const std::vector<WallStats>& stats, const std::vector<bool>& selected) {
    Summary s;
    double spread_sum = 0.0, robust_sum = 0.0, abs_sum = 0.0, signed_sum = 0.0;
    std::size_t far_inside = 0;
    for (std::size_t w = 0; w < stats.size(); ++w) {
        if (!selected[w]) continue;
        ++s.walls;
        const auto count = static_cast<double>(stats[w].count());
        s.points += stats[w].count();
        spread_sum += stats[w].spread() * count;
        robust_sum += stats[w].robust_spread() * count;
        abs_sum += stats[w].sum_abs();
        signed_sum += stats[w].sum();
        for (const double d : stats[w].distances) far_inside += d < -kFarInside ? 1 : 0;
    }
    if (s.points > 0) {
        const double n = static_cast<double>(s.points);
        s.spread = spread_sum / n;
        s.robust_spread = robust_sum / n;
        s.offset = abs_sum / n;
        s.outward = signed_sum / n;
        s.far_inside = static_cast<double>(far_inside) / n;
    }
    return s;
}

lr::PointCloud building_points(const lr::PointCloud& all) {
    std::vector<std::uint32_t> indices;
    for (std::size_t i = 0; i < all.size(); ++i) {
        if (!all.classification.empty() && all.classification[i] == 6) {
            indices.push_back(static_cast<std::uint32_t>(i));
        }
    }
    return lr::select_points(all, indices);
}

// The tables pair point i of the input with point i of the output: check the order held.
void require_input_order(const lr::PointCloud& input, const lr::PointCloud& output) {
    bool same = output.original_count == input.size() && output.size() >= input.size() &&
                output.source_index.size() == output.size();
    for (std::size_t i = 0; same && i < input.size(); ++i) {
        same = output.source_index[i] == input.source_index[i];
    }
    if (!same) throw std::runtime_error("refine: original points did not keep the input order");
}

std::vector<Eigen::Vector2d> xy_of(const lr::PointCloud& cloud,
                                   const std::vector<std::size_t>& indices) {
    std::vector<Eigen::Vector2d> xy;
    for (const std::size_t i : indices) xy.push_back(cloud.world(i).head<2>());
    return xy;
}

std::vector<std::size_t> boundary_indices(const lr::PointCloud& cloud, std::size_t end) {
    std::vector<std::size_t> indices;
    for (std::size_t i = 0; i < end; ++i) {
        if (lr::is_boundary(cloud.labels[i])) indices.push_back(i);
    }
    return indices;
}

// How many footprints lie inside, across and outside the crop's x-y bounds.
void print_coverage(const lr::PointCloud& all, const std::vector<Footprint>& footprints) {
    Eigen::Vector2d lo = all.world(0).head<2>(), hi = lo;
    for (std::size_t i = 1; i < all.size(); ++i) {
        lo = lo.cwiseMin(all.world(i).head<2>());
        hi = hi.cwiseMax(all.world(i).head<2>());
    }
    std::size_t inside = 0, across = 0;
    for (const Footprint& f : footprints) {
        std::size_t in = 0;
        for (const Eigen::Vector2d& v : f.rings.front()) {
            in += (v.array() >= lo.array()).all() && (v.array() <= hi.array()).all() ? 1 : 0;
        }
        inside += in == f.rings.front().size() ? 1 : 0;
        across += in > 0 && in < f.rings.front().size() ? 1 : 0;
    }
    std::printf(
        "Crop x %.1f - %.1f, y %.1f - %.1f. Footprints: %zu, %zu inside the crop, %zu across "
        "its edge, %zu outside.\n",
        lo.x(), hi.x(), lo.y(), hi.y(), footprints.size(), inside, across,
        footprints.size() - inside - across);
}

// The three columns' statistics per wall, and what the runs labelled.
struct Measured {
    std::vector<WallStats> raw, smoothed, pipeline;
    std::vector<bool> used;  // walls with enough points in every column, so that they compare
    double spacing = 0.0;    // metres
    std::size_t boundary_smoothed = 0, boundary_pipeline = 0, output_points = 0;
};

Measured refine_and_measure(const lr::PointCloud& input, const std::vector<Wall>& walls,
                            double push) {
    lr::RefineParams params;
    params.boundary_push.fraction = push;
    const auto backend = lr::make_reference_backend();
    lr::PointCloud smoothed = input;
    const lr::RefineReport report =
        lr::refine_point_cloud(smoothed, params, *backend, lr::RefineSteps::smoothing_only());
    lr::PointCloud refined = input;
    lr::refine_point_cloud(refined, params, *backend);
    require_input_order(input, smoothed);
    require_input_order(input, refined);

    const std::vector<std::size_t> labelled = boundary_indices(smoothed, input.size());
    const std::vector<std::size_t> refined_boundary = boundary_indices(refined, refined.size());
    Measured m;
    m.raw = measure(walls, xy_of(input, labelled));
    m.smoothed = measure(walls, xy_of(smoothed, labelled));
    m.pipeline = measure(walls, xy_of(refined, refined_boundary));
    m.used.resize(walls.size());
    for (std::size_t w = 0; w < walls.size(); ++w) {
        m.used[w] = std::min({m.raw[w].count(), m.smoothed[w].count(), m.pipeline[w].count()}) >=
                    kMinWallPoints;
    }
    m.spacing = report.smoothing.spacing;
    m.boundary_smoothed = labelled.size();
    m.boundary_pipeline = refined_boundary.size();
    m.output_points = refined.size();
    return m;
}

void print_overall(const std::vector<Wall>& walls, const Measured& m) {
    std::printf(
        "| walls | positions | walls | points | spread (m) | robust spread (m) | offset (m) | "
        "outward (m) | more than %.2f m inside |\n",
        kFarInside);
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (const char* kind : {"all", "outer", "shared"}) {
        std::vector<bool> selected = m.used;
        for (std::size_t w = 0; w < walls.size(); ++w) {
            if (kind[0] == 'o' && walls[w].shared) selected[w] = false;
            if (kind[0] == 's' && !walls[w].shared) selected[w] = false;
        }
        const std::pair<const char*, const std::vector<WallStats>*> columns[] = {
            {"raw", &m.raw}, {"smoothed", &m.smoothed}, {"pipeline", &m.pipeline}};
        for (const auto& [name, stats] : columns) {
            const Summary s = summarise(*stats, selected);
            std::printf("| %s | %s | %zu | %zu | %.3f | %.3f | %.3f | %+.3f | %.1f%% |\n", kind,
                        name, s.walls, s.points, s.spread, s.robust_spread, s.offset, s.outward,
                        100.0 * s.far_inside);
        }
    }
}

void print_buildings(const std::vector<Footprint>& footprints, const std::vector<Wall>& walls,
                     const Measured& m) {
    std::vector<std::vector<bool>> per_footprint(footprints.size(),
                                                 std::vector<bool>(walls.size(), false));
    std::vector<std::size_t> order(footprints.size());
    for (std::size_t f = 0; f < footprints.size(); ++f) order[f] = f;
    for (std::size_t w = 0; w < walls.size(); ++w) per_footprint[walls[w].footprint][w] = m.used[w];
    const auto raw_points = [&](std::size_t f) {
        return summarise(m.raw, per_footprint[f]).points;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return raw_points(a) > raw_points(b); });
    std::printf(
        "| bag_pand_id | walls | points raw / smoothed / pipeline | spread raw | smoothed | "
        "pipeline | offset raw | smoothed | pipeline |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (std::size_t k = 0; k < std::min(kTopBuildings, order.size()); ++k) {
        const std::vector<bool>& selected = per_footprint[order[k]];
        const Summary r = summarise(m.raw, selected), s = summarise(m.smoothed, selected),
                      p = summarise(m.pipeline, selected);
        std::printf("| %s | %zu | %zu / %zu / %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
                    footprints[order[k]].id.c_str(), r.walls, r.points, s.points, p.points,
                    r.spread, s.spread, p.spread, r.offset, s.offset, p.offset);
    }
}

int run(const std::string& folder, double push) {
    const lr::PointCloud all = lr::read_point_cloud(folder + "/delft_ahn3_crop.las");
    const std::vector<Footprint> footprints =
        read_footprints(folder + "/delft_bgt_pand_footprints.csv");
    const std::vector<Wall> walls = walls_of(footprints);
    const lr::PointCloud input = building_points(all);
    const Measured m = refine_and_measure(input, walls, push);
    const auto shared =
        std::count_if(walls.begin(), walls.end(), [](const Wall& w) { return w.shared; });

    std::printf("# Boundary along BGT walls, Delft AHN3 crop, boundary push fraction %.2f\n\n",
                push);
    print_coverage(all, footprints);
    std::printf(
        "Building points (class 6): %zu, spacing %.3f m; boundary after smoothing: %zu, after "
        "the pipeline: %zu of %zu points. Walls (edges of at least %.0f m): %zu, %zu shared "
        "with another footprint. A wall is used when every column has at least %zu points "
        "within %.1f m of it, %.1f m clear of its ends. Spread: standard deviation of the "
        "signed distance; offset: mean absolute distance; outward: mean signed distance, "
        "positive outside the footprint; all weighted by points.\n\n",
        input.size(), m.spacing, m.boundary_smoothed, m.boundary_pipeline, m.output_points,
        kMinWallLength, walls.size(), static_cast<std::size_t>(shared), kMinWallPoints, kBand,
        kCornerMargin);
    print_overall(walls, m);
    std::printf("\nThe %zu buildings with the most wall points (raw):\n\n", kTopBuildings);
    print_buildings(footprints, walls, m);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::string folder = LIDAR_REFINE_DATA_DIR;
    double push = lr::BoundaryPushParams{}.fraction;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--push" && i + 1 < argc) {
            char* end = nullptr;
            push = std::strtod(argv[++i], &end);
            if (*end != '\0') {
                std::fprintf(stderr, "wall_spread_table: --push needs a number\n");
                return 2;
            }
        } else if (arg.rfind("--", 0) == 0) {
            std::fprintf(stderr, "usage: wall_spread_table [folder] [--push FRACTION]\n");
            return 2;
        } else {
            folder = arg;
        }
    }
    try {
        return run(folder, push);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "wall_spread_table: %s\n", e.what());
        return 1;
    }
}
