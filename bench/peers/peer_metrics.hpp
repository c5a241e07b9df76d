#pragma once
// The scores of the peer comparison: one set of rules for every method's output, computed
// against the scene's analytic truth in world coordinates.

#include <cstddef>

#include "lidar_refine/point_cloud.hpp"
#include "synth/synth.hpp"

namespace lidar_refine::peers {

/// Scores of one output. A point is a roof point when its x-y position lies inside the true
/// footprint and it is nearer the true roof surface than the true ground: peers drop the class
/// attribute, so the rule looks at positions alone.
struct PeerMetrics {
    std::size_t point_count = 0;
    std::size_t roof_count = 0;
    /// Roof points more than 2 s (x-y) from the outline and from every crease or step.
    std::size_t interior_count = 0;
    double interior_error = 0.0;  ///< their mean distance to the true surface, metres
    /// Roof points within 2 s (x-y) of a crease or step.
    std::size_t feature_count = 0;
    double feature_error = 0.0;  ///< their mean distance to the true surface, metres
    /// The outline detector (lidar-refine's spacing, normals, roof blocks and boundary
    /// detection, serial reference, default parameters) on the roof points: r resolved from the
    /// spacing it estimated, and the points it labelled boundary within 2 r of the true outline.
    double detector_spacing = 0.0;  ///< metres
    double boundary_radius = 0.0;   ///< r, metres
    std::size_t boundary_count = 0;
    double boundary_error = 0.0;  ///< their mean x-y distance to the true outline, metres
    /// The same labelled points within one reach for every output, 2 r at the nominal s
    /// (2 beta s): 2 r above shrinks with the spacing an up-sampled output shows.
    double fixed_reach = 0.0;  ///< metres
    std::size_t fixed_reach_count = 0;
    double fixed_reach_error = 0.0;  ///< metres
    /// Share of true roof surface samples (s / 4 apart) with no output point within s (3D).
    double uncovered_fraction = 0.0;
};

/// Scores `output` (positions and origin read) against `truth`; `spacing` is the scene's
/// nominal s, metres. Uses all host threads; the result does not depend on their count.
PeerMetrics measure_output(const SceneTruth& truth, const PointCloud& output, double spacing);

}  // namespace lidar_refine::peers
