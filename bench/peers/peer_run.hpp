#pragma once
// What every method of the peer comparison hands back, so that one set of metrics scores them
// all the same way.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine::peers {

/// One method's output on the scene.
struct PeerRun {
    /// The output points, positions in the input's local frame (its origin kept), so that
    /// cloud.world(i) is a world position. Only positions are read by the metrics.
    PointCloud cloud;
    /// Wall-clock seconds of the method's own calls (normals included where it needs them;
    /// copying into and out of the peer's point types excluded).
    double seconds = 0.0;
};

/// A cloud of bare positions (local frame of `origin`), as a peer's output becomes.
inline PointCloud cloud_of_positions(const Eigen::Vector3d& origin,
                                     std::vector<Eigen::Vector3d> positions) {
    PointCloud out;
    out.origin = origin;
    out.positions = std::move(positions);
    out.original_count = out.positions.size();
    return out;
}

}  // namespace lidar_refine::peers
