#pragma once
// Per-point spacing for the disc sizes: a refined cloud is dense where points were inserted and
// as sparse as the input elsewhere, so discs sized by the mean spacing alone leave pinholes in
// the sparse parts, and discs sized by the sparsest parts blur the dense ones.

#include <vector>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine::render {

/// Neighbours the local spacing is measured over (besides the point itself), as in
/// estimate_spacing's neighbour check (algorithm.md D2).
inline constexpr int kLocalSpacingNeighbours = 8;

/// The local spacing may range over [kMinLocalSpacing, kMaxLocalSpacing] times the cloud's
/// spacing: wider, an isolated point would become a blot; narrower, a cluster of duplicates
/// would vanish.
inline constexpr double kMinLocalSpacing = 0.5;
inline constexpr double kMaxLocalSpacing = 2.0;

/// For every point, the spacing its neighbourhood shows (metres): the 3D distance to its 8th
/// nearest other point times sqrt(pi / 8), the spacing of a uniform sampling with that
/// neighbour distance, clamped to [0.5, 2] x `spacing` (the cloud's estimate_spacing, > 0).
/// Empty when `spacing` is 0. Does not depend on point order beyond ties broken by index.
std::vector<double> local_spacings(const PointCloud& cloud, double spacing);

}  // namespace lidar_refine::render
