#include "render/local_spacing.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/constants.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine::render {

std::vector<double> local_spacings(const PointCloud& cloud, double spacing) {
    if (!(spacing > 0.0)) return {};
    const PointIndex index(cloud.positions, SearchSpace::k3d);
    const double to_spacing = std::sqrt(kPi / kLocalSpacingNeighbours);
    std::vector<double> spacings(cloud.size());
    std::vector<Neighbour> nearest;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        // The point itself comes first (distance 0), then its neighbours.
        index.knn_search(cloud.positions[i], kLocalSpacingNeighbours + 1, nearest);
        const double farthest = nearest.empty() ? 0.0 : std::sqrt(nearest.back().distance_sq);
        spacings[i] = std::clamp(farthest * to_spacing, kMinLocalSpacing * spacing,
                                 kMaxLocalSpacing * spacing);
    }
    return spacings;
}

}  // namespace lidar_refine::render
