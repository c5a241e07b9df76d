#pragma once
// The benchmark tile: buildings of several shapes on a grid of lots, with ground between.
// Private to host/synth.

#include <cstddef>
#include <vector>

#include "synth/roof_geometry.hpp"
#include "synth/sampling.hpp"
#include "synth/scene_truth.hpp"

namespace lidar_refine::synth {

/// Default number of points of the tile when SceneOptions::target_points is 0.
constexpr std::size_t kDefaultTilePoints = 100000;

/// Width of one building lot, metres (the building plus half a street on each side); lots
/// stretch in depth between 24 m and about 60 m to fit the target point count.
constexpr double kTileLotSize = 40.0;

struct TileLayout {
    std::vector<Roof> roofs;  ///< scene coordinates, ground at z = 0
    Ground ground;
};

/// Lays out lots over a rectangle of target_points / density m^2 (at least 40 x 24 m), one
/// building per lot, shapes and sizes drawn from `rng`.
TileLayout make_tile_layout(double density, std::size_t target_points, Rng& rng);

/// Samples the whole tile with one pattern: a sample inside a building outline lands on its
/// roof (class 6; dropped inside a hole), any other sample on the ground (class 2).
void sample_tile(const TileLayout& layout, double spacing, const SamplePattern& pattern, Rng& rng,
                 std::vector<Eigen::Vector3d>& points, std::vector<std::uint8_t>& classes);

}  // namespace lidar_refine::synth
