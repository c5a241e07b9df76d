// The wall table of docs/results.md: how straight the refined boundary runs along real walls.
// The Delft AHN3 crop's building points (class 6) are refined on the serial reference with
// default parameters, and the boundary points near each edge of the official BGT footprints
// (same RD New frame, EPSG:28992) are compared with the edge's line. The spread (standard
// deviation of the signed distance) says how straight they run, the offset (mean absolute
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
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_refine/io.hpp"
#include "lidar_refine/refine.hpp"

namespace lr = lidar_refine;

namespace {

constexpr double kMinWallLength = 4.0;  // metres: shorter edges are bays and offsets, not walls
constexpr double kBand = 1.0;           // metres either side of the wall line
constexpr double kCornerMargin = 0.5;   // metres kept clear of each end, so corners stay out
constexpr std::size_t kMinWallPoints = 10;
constexpr double kSharedDistance = 0.2;  // metres: edges of two footprints closer are one wall
constexpr std::size_t kTopBuildings = 4;

using Ring = std::vector<Eigen::Vector2d>;

struct Footprint {
    std::string id;           // bag_pand_id
    std::vector<Ring> rings;  // outer ring first, then courtyards; world x-y, metres
};

struct Wall {
    std::size_t footprint = 0;
    Eigen::Vector2d start;    // world x-y, metres
    Eigen::Vector2d along;    // unit
    Eigen::Vector2d outward;  // unit, away from the building
    double length = 0.0;      // metres
    // Coincides with edges of another footprint (a party wall between attached houses): the
    // roof there may run on, so a boundary point marks a roof step, not the wall.
    bool shared = false;
};

std::vector<std::string> split(const std::string& line, char separator) {
    std::vector<std::string> fields;
    std::istringstream in(line);
    std::string field;
    while (std::getline(in, field, separator)) fields.push_back(field);
    return fields;
}

Ring parse_ring(const std::string& text) {
    Ring ring;
    for (const std::string& pair : split(text, ',')) {
        std::istringstream xy(pair);
        double x = 0.0, y = 0.0;
        if (!(xy >> x >> y)) throw std::runtime_error("footprints: bad vertex '" + pair + "'");
        ring.emplace_back(x, y);
    }
    if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    return ring;
}

std::vector<Ring> parse_polygon(const std::string& wkt) {
    const std::string prefix = "POLYGON((";
    if (wkt.compare(0, prefix.size(), prefix) != 0 || wkt.size() < prefix.size() + 2 ||
        wkt.compare(wkt.size() - 2, 2, "))") != 0) {
        throw std::runtime_error("footprints: not a WKT POLYGON: " + wkt.substr(0, 40));
    }
    std::vector<Ring> rings;
    std::size_t begin = prefix.size();
    while (begin < wkt.size()) {
        const std::size_t end = wkt.find(')', begin);
        rings.push_back(parse_ring(wkt.substr(begin, end - begin)));
        const std::size_t next = wkt.find('(', end);
        if (next == std::string::npos) break;
        begin = next + 1;
    }
    return rings;
}

std::vector<Footprint> read_footprints(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("footprints: cannot open " + path);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split(line, ';');
    const auto column = [&](const std::string& name) {
        const auto it = std::find(header.begin(), header.end(), name);
        if (it == header.end()) throw std::runtime_error("footprints: no column " + name);
        return static_cast<std::size_t>(it - header.begin());
    };
    const std::size_t id_column = column("bag_pand_id");
    const std::size_t wkt_column = column("wkt_epsg28992");
    std::vector<Footprint> footprints;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        const std::vector<std::string> fields = split(line, ';');
        if (fields.size() <= std::max(id_column, wkt_column)) {
            throw std::runtime_error("footprints: short line '" + line.substr(0, 40) + "'");
        }
        footprints.push_back({fields[id_column], parse_polygon(fields[wkt_column])});
    }
    return footprints;
}

double signed_area(const Ring& ring) {
    double twice = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const Eigen::Vector2d& a = ring[i];
        const Eigen::Vector2d& b = ring[(i + 1) % ring.size()];
        twice += a.x() * b.y() - b.x() * a.y();
    }
    return 0.5 * twice;
}

// Length of `other` lying within kSharedDistance of `wall`'s segment, measured along `wall`.
double overlap_along(const Wall& wall, const Wall& other) {
    if (std::abs(wall.along.dot(other.along)) < std::cos(lr::degrees_to_radians(5.0))) return 0.0;
    const Eigen::Vector2d other_end = other.start + other.length * other.along;
    if (std::abs((other.start - wall.start).dot(wall.outward)) > kSharedDistance ||
        std::abs((other_end - wall.start).dot(wall.outward)) > kSharedDistance) {
        return 0.0;
    }
    const double t0 = (other.start - wall.start).dot(wall.along);
    const double t1 = (other_end - wall.start).dot(wall.along);
    return std::max(0.0, std::min(wall.length, std::max(t0, t1)) - std::max(0.0, std::min(t0, t1)));
}

void mark_shared_walls(std::vector<Wall>& walls) {
    for (Wall& wall : walls) {
        double covered = 0.0;
        for (const Wall& other : walls) {
            if (other.footprint != wall.footprint) covered += overlap_along(wall, other);
        }
        wall.shared = covered >= 0.5 * wall.length;
    }
}

std::vector<Wall> walls_of(const std::vector<Footprint>& footprints) {
    std::vector<Wall> walls;
    for (std::size_t f = 0; f < footprints.size(); ++f) {
        for (std::size_t r = 0; r < footprints[f].rings.size(); ++r) {
            const Ring& ring = footprints[f].rings[r];
            // The building lies left of a counter-clockwise outer ring and right of a
            // counter-clockwise courtyard ring.
            const bool left_inside = (signed_area(ring) > 0.0) == (r == 0);
            for (std::size_t i = 0; i < ring.size(); ++i) {
                const Eigen::Vector2d edge = ring[(i + 1) % ring.size()] - ring[i];
                if (edge.norm() < kMinWallLength) continue;
                Wall wall;
                wall.footprint = f;
                wall.start = ring[i];
                wall.length = edge.norm();
                wall.along = edge / wall.length;
                const Eigen::Vector2d right(wall.along.y(), -wall.along.x());
                wall.outward = left_inside ? right : Eigen::Vector2d(-right);
                walls.push_back(wall);
            }
        }
    }
    mark_shared_walls(walls);
    return walls;
}

// Signed distances (positive outside the footprint) of the points near one wall.
struct WallStats {
    std::size_t count = 0;
    double sum = 0.0, sum_sq = 0.0, sum_abs = 0.0;  // metres, square metres, metres

    void add(double d) {
        ++count;
        sum += d;
        sum_sq += d * d;
        sum_abs += std::abs(d);
    }
    double spread() const {
        const double mean = sum / static_cast<double>(count);
        return std::sqrt(std::max(0.0, sum_sq / static_cast<double>(count) - mean * mean));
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
    double spread = 0.0, offset = 0.0, outward = 0.0;  // metres
};

Summary summarise(const std::vector<WallStats>& stats, const std::vector<bool>& selected) {
    Summary s;
    double spread_sum = 0.0, abs_sum = 0.0, signed_sum = 0.0;
    for (std::size_t w = 0; w < stats.size(); ++w) {
        if (!selected[w]) continue;
        ++s.walls;
        s.points += stats[w].count;
        spread_sum += stats[w].spread() * static_cast<double>(stats[w].count);
        abs_sum += stats[w].sum_abs;
        signed_sum += stats[w].sum;
    }
    if (s.points > 0) {
        const double n = static_cast<double>(s.points);
        s.spread = spread_sum / n;
        s.offset = abs_sum / n;
        s.outward = signed_sum / n;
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
        m.used[w] =
            std::min({m.raw[w].count, m.smoothed[w].count, m.pipeline[w].count}) >= kMinWallPoints;
    }
    m.spacing = report.smoothing.spacing;
    m.boundary_smoothed = labelled.size();
    m.boundary_pipeline = refined_boundary.size();
    m.output_points = refined.size();
    return m;
}

void print_overall(const std::vector<Wall>& walls, const Measured& m) {
    std::printf("| walls | positions | walls | points | spread (m) | offset (m) | outward (m) |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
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
            std::printf("| %s | %s | %zu | %zu | %.3f | %.3f | %+.3f |\n", kind, name, s.walls,
                        s.points, s.spread, s.offset, s.outward);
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
