#pragma once
// Builders of the roof shapes the scenes are made of. Private to host/synth.
// Coordinates in metres; pitches in degrees; every outline is counter-clockwise.

#include <Eigen/Core>
#include <vector>

#include "synth/roof_geometry.hpp"

namespace lidar_refine::synth {

/// Axis-aligned rectangle [lo, hi] as a counter-clockwise polygon.
std::vector<Eigen::Vector2d> rectangle(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

/// A flat roof over a simple polygon at height z.
Roof make_flat_roof(std::vector<Eigen::Vector2d> outline, double z);

/// A gable (wedge) roof over the rectangle [lo, hi]: two planes rising from the eaves at
/// `eave_z` with `pitch_degrees` and meeting at a ridge through the middle, along x when
/// `ridge_along_x`, else along y.
Roof make_gable_roof(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double eave_z,
                     double pitch_degrees, bool ridge_along_x);

/// A hip roof over the rectangle [lo, hi]: four planes of `pitch_degrees` rising from eaves at
/// `eave_z`, two trapezoids along the longer side and two triangles at the ends.
Roof make_hip_roof(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double eave_z,
                   double pitch_degrees);

/// A flat L-shaped roof: the rectangle [lo, hi] without the corner rectangle of size `cut` at
/// its high-x, high-y corner.
Roof make_l_roof(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Eigen::Vector2d& cut,
                 double z);

/// Highest point of a roof surface (the largest vertex height of its faces), metres.
double roof_top(const Roof& roof);

}  // namespace lidar_refine::synth
