// Tile layout: one building per 40 m lot, shapes cycling through flat, gable, hip, L-shape and
// two-level at random, so a tile exercises every roof feature the refinement handles.
#include "synth/tile.hpp"

#include <algorithm>
#include <cmath>

#include "synth/roof_shapes.hpp"

namespace lidar_refine::synth {
namespace {

constexpr double kStreetHalfWidth = 6.0;  // metres kept free on each side of a lot
constexpr double kMinLotDepth = 24.0;     // metres: room for a 10 m building and streets
constexpr double kCoordinateStep = 0.5;   // building corners on a 0.5 m raster
constexpr std::uint8_t kClassGround = 2;
constexpr std::uint8_t kClassBuilding = 6;

enum class Shape { kFlat, kGable, kHip, kLShape, kTwoLevel };
constexpr int kShapeCount = 5;

double snap(double v) { return std::round(v / kCoordinateStep) * kCoordinateStep; }

void add_building(const Eigen::Vector2d& lot_lo, const Eigen::Vector2d& lot_size, Rng& rng,
                  std::vector<Roof>& roofs) {
    const auto shape = static_cast<Shape>(rng.below(kShapeCount));
    const Eigen::Vector2d room = lot_size - Eigen::Vector2d::Constant(2.0 * kStreetHalfWidth);
    const Eigen::Vector2d size(snap(room.x() * rng.uniform(0.55, 1.0)),
                               snap(room.y() * rng.uniform(0.55, 1.0)));
    // Anywhere in the lot that keeps the streets clear.
    const Eigen::Vector2d slack = room - size;
    const Eigen::Vector2d lo(snap(lot_lo.x() + kStreetHalfWidth + rng.uniform(0.0, slack.x())),
                             snap(lot_lo.y() + kStreetHalfWidth + rng.uniform(0.0, slack.y())));
    const Eigen::Vector2d hi = lo + size;
    const double eave = snap(rng.uniform(4.0, 12.0));
    switch (shape) {
        case Shape::kFlat:
            roofs.push_back(make_flat_roof(rectangle(lo, hi), eave));
            break;
        case Shape::kGable:
            roofs.push_back(
                make_gable_roof(lo, hi, eave, rng.uniform(20.0, 40.0), size.x() >= size.y()));
            break;
        case Shape::kHip:
            roofs.push_back(make_hip_roof(lo, hi, eave, rng.uniform(20.0, 35.0)));
            break;
        case Shape::kLShape: {
            const Eigen::Vector2d cut(snap(size.x() * rng.uniform(0.35, 0.6)),
                                      snap(size.y() * rng.uniform(0.35, 0.6)));
            roofs.push_back(make_l_roof(lo, hi, cut, eave));
            break;
        }
        case Shape::kTwoLevel: {
            // Two flat blocks sharing a wall; the step (>= 3 m) separates their roof blocks.
            const double split = snap(lo.x() + size.x() * rng.uniform(0.4, 0.6));
            const double upper = eave + snap(rng.uniform(3.0, 6.0));
            roofs.push_back(make_flat_roof(rectangle(lo, {split, hi.y()}), eave));
            roofs.push_back(make_flat_roof(rectangle({split, lo.y()}, hi), upper));
            break;
        }
    }
}

}  // namespace

TileLayout make_tile_layout(double density, std::size_t target_points, Rng& rng) {
    // Rows and columns of lots about kTileLotSize square; the lots then stretch along y so
    // that the tile's area, and so its point count, matches the target.
    const double area = static_cast<double>(target_points) / density;
    const double rows = std::max(1.0, std::round(std::sqrt(area) / kTileLotSize));
    const double columns = std::max(1.0, std::round(area / (rows * kTileLotSize * kTileLotSize)));
    const double width = columns * kTileLotSize;
    const double height = std::max(area / width, rows * kMinLotDepth);
    const Eigen::Vector2d lot(kTileLotSize, height / rows);
    TileLayout layout;
    layout.ground.lo = Eigen::Vector2d::Zero();
    layout.ground.hi = Eigen::Vector2d(width, height);
    layout.ground.z = 0.0;
    for (double row = 0; row < rows; row += 1.0) {
        for (double column = 0; column < columns; column += 1.0) {
            add_building(Eigen::Vector2d(column * lot.x(), row * lot.y()), lot, rng, layout.roofs);
        }
    }
    return layout;
}

void sample_tile(const TileLayout& layout, double spacing, const SamplePattern& pattern, Rng& rng,
                 std::vector<Eigen::Vector3d>& points, std::vector<std::uint8_t>& classes) {
    const RoofSceneTruth lookup(layout.roofs);
    const auto samples =
        sample_rectangle(layout.ground.lo, layout.ground.hi, spacing, pattern, rng);
    points.reserve(samples.size());
    classes.reserve(samples.size());
    for (const auto& p : samples) {
        const int r = lookup.outline_at(p);
        if (r < 0) {
            points.emplace_back(p.x(), p.y(), layout.ground.z);
            classes.push_back(kClassGround);
            continue;
        }
        const Roof& roof = layout.roofs[static_cast<std::size_t>(r)];
        if (in_any_hole(roof.holes, p)) continue;  // a hole is missing data, not ground
        points.emplace_back(p.x(), p.y(), roof_height(roof, p));
        classes.push_back(kClassBuilding);
    }
}

}  // namespace lidar_refine::synth
