#pragma once
// What an up-sampling pass did to a cloud, measured without regard to the order it visited the
// points in: the engine's colour passes (docs/decisions.md, "Engine up-sampling: colour passes")
// insert other points than the serial reference, so the two are compared by outcome
// (algorithm.md section 4, validation), by `validate` and by the equivalence tests alike.

#include <cstddef>
#include <string>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {

struct UpsamplingOutcome {
    std::size_t inserted = 0;
    /// The smallest distance from an inserted point to any other point, metres (infinity when
    /// nothing was inserted).
    double closest_pair = 0.0;
    /// The largest distance from an inserted point to its nearest original point, metres (0
    /// when nothing was inserted).
    double farthest_from_original = 0.0;
};

/// The outcome of the pass that turned the first `before` points of `cloud` into all of them.
UpsamplingOutcome measure_upsampling_outcome(const PointCloud& cloud, std::size_t before);

/// Why `candidate` is not an acceptable outcome where `reference` is (empty when it is): point
/// count within 5%, no two points closer than `min_separation` (metres; 0 = not checked), no
/// inserted point farther from the originals than max(`reach`, the reference's farthest).
std::string compare_upsampling_outcomes(const UpsamplingOutcome& reference,
                                        const UpsamplingOutcome& candidate, double min_separation,
                                        double reach);

}  // namespace lidar_refine
