#pragma once
// The colours of `lidar-refine render`: continuous ramps for values scaled to [0, 1] and fixed
// palettes for the point labels and the LAS classes.

#include <Eigen/Core>
#include <cstdint>

#include "lidar_refine/point_cloud.hpp"
#include "render/image.hpp"

namespace lidar_refine::render {

/// Heights: viridis (dark blue low, yellow high), readable on white and dark backgrounds and
/// in grey print. `t` is clamped to [0, 1].
Rgb height_ramp(double t);

/// Distances in a --diff: blue (0) through pale yellow to dark red (the top of the scale), so
/// points that did not move read as calm and the ones that moved stand out.
Rgb distance_ramp(double t);

/// Intensity: black (0) to white (1).
Rgb grey_ramp(double t);

/// The paper's normal colouring: each unit-normal component n mapped to (n + 1) / 2, after
/// turning the normal upward (a PCA normal's sign is arbitrary), so that roof planes of
/// different orientation get different colours and a plane gets one.
Rgb normal_colour(const Eigen::Vector3d& normal);

/// Original points grey, original boundary red, inserted interior blue, inserted boundary
/// orange, inserted feature green.
Rgb label_colour(PointLabel label);

/// The usual ASPRS class colours (ground brown, vegetation greens, building red, water blue,
/// noise magenta); classes without one of their own grey.
Rgb classification_colour(std::uint8_t las_class);

/// Rounds `value` to a multiple of 1e-6, so that rounding noise does not reach a colour byte.
double snap_to_micro(double value);

/// `colour` with each channel multiplied by `factor` (snapped, clamped to [0, 1]), rounded.
Rgb scale_brightness(Rgb colour, double factor);

}  // namespace lidar_refine::render
