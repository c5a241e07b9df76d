// Order-free measures of an up-sampling pass and the rule that compares two of them.

#include "pipeline/upsampling_outcome.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/parallel.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine {
namespace {

// Relative slack of the distance rules: the engine computes in float.
constexpr double kDistanceSlack = 1e-4;
// The inserted count may differ from the reference's by this fraction.
constexpr double kCountTolerance = 0.05;

}  // namespace

UpsamplingOutcome measure_upsampling_outcome(const PointCloud& cloud, std::size_t before) {
    UpsamplingOutcome outcome;
    const std::size_t n = cloud.size();
    outcome.inserted = n > before ? n - before : 0;
    outcome.closest_pair = std::numeric_limits<double>::infinity();
    if (outcome.inserted == 0) return outcome;
    const PointIndex all(cloud.positions, SearchSpace::k3d);
    const std::size_t originals = std::min(cloud.original_count, before);
    const PointIndex first(
        {cloud.positions.begin(), cloud.positions.begin() + static_cast<std::ptrdiff_t>(originals)},
        SearchSpace::k3d);
    std::vector<double> closest(outcome.inserted), farthest(outcome.inserted);
    parallel_for_chunks(outcome.inserted, [&](std::size_t begin, std::size_t end) {
        std::vector<Neighbour> found;
        for (std::size_t k = begin; k < end; ++k) {
            const Eigen::Vector3d& p = cloud.positions[before + k];
            all.knn_search(p, 2, found);
            closest[k] = found.size() < 2 ? std::numeric_limits<double>::infinity()
                                          : std::sqrt(found[1].distance_sq);
            first.knn_search(p, 1, found);
            farthest[k] = std::sqrt(found.front().distance_sq);
        }
    });
    outcome.closest_pair = *std::min_element(closest.begin(), closest.end());
    outcome.farthest_from_original = *std::max_element(farthest.begin(), farthest.end());
    return outcome;
}

std::string compare_upsampling_outcomes(const UpsamplingOutcome& reference,
                                        const UpsamplingOutcome& candidate, double min_separation,
                                        double reach) {
    char text[256];
    const double wanted = static_cast<double>(reference.inserted);
    const double got = static_cast<double>(candidate.inserted);
    if (std::abs(got - wanted) > kCountTolerance * std::max(wanted, 1.0) + 1.0) {
        std::snprintf(text, sizeof text, "inserted %zu points where the reference inserted %zu",
                      candidate.inserted, reference.inserted);
        return text;
    }
    if (min_separation > 0.0 && candidate.inserted > 0 &&
        candidate.closest_pair < min_separation * (1.0 - kDistanceSlack)) {
        std::snprintf(text, sizeof text,
                      "an inserted point lies %.6f m from another, under the minimum separation "
                      "%.6f m",
                      candidate.closest_pair, min_separation);
        return text;
    }
    const double limit = std::max(reach, reference.farthest_from_original) * (1.0 + kDistanceSlack);
    if (candidate.farthest_from_original > limit) {
        std::snprintf(text, sizeof text,
                      "an inserted point lies %.4f m from the nearest original (allowed %.4f m)",
                      candidate.farthest_from_original, limit);
        return text;
    }
    return {};
}

}  // namespace lidar_refine
