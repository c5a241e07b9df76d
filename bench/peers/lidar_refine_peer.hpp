#pragma once
// lidar-refine itself in the peer comparison: the whole refinement with default parameters.

#include <string>

#include "lidar_refine/backend.hpp"
#include "peers/peer_run.hpp"

namespace lidar_refine::peers {

/// refine_point_cloud with RefineParams{} and every step, on the input as generated (classes
/// kept, spacing estimated); `backend` is made by the caller, outside the timing.
PeerRun run_lidar_refine(const PointCloud& input, Backend& backend);

/// One line for the table's notes.
std::string describe_lidar_refine(const Backend& backend);

}  // namespace lidar_refine::peers
