#pragma once
// PCL's moving least squares with local-plane up-sampling (SAMPLE_LOCAL_PLANE) as a peer.

#include <string>

#include "peers/peer_run.hpp"

namespace lidar_refine::peers {

/// Parameters of pcl::MovingLeastSquares, as multiples of the scene's nominal spacing s.
struct PclMlsParams {
    double search_radius_factor = 3.0;      ///< neighbourhood of the fit, x s
    int polynomial_order = 2;               ///< of the height function over the local plane
    double upsampling_radius_factor = 1.0;  ///< disc sampled around each point, x s
    double upsampling_step_factor = 0.5;    ///< grid step of that disc, x s
};

/// MLS on every point, float32 in the input's local frame, on every host thread. The output is
/// sorted by position: PCL's OpenMP threads collect the points of whichever input chunks the
/// dynamic schedule hands them and the lists are joined thread by thread, so its own order
/// changes from run to run.
PeerRun run_pcl_mls(const PointCloud& input, const PclMlsParams& params, double spacing);

/// One line for the table's notes.
std::string describe_pcl_mls(const PclMlsParams& params, double spacing);

}  // namespace lidar_refine::peers
