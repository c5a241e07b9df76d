#include "peers/lidar_refine_peer.hpp"

#include "core/timing.hpp"
#include "lidar_refine/refine.hpp"

namespace lidar_refine::peers {

PeerRun run_lidar_refine(const PointCloud& input, Backend& backend) {
    PeerRun run;
    run.cloud = input;
    const Clock::time_point start = Clock::now();
    refine_point_cloud(run.cloud, RefineParams{}, backend);
    run.seconds = seconds_since(start);
    return run;
}

std::string describe_lidar_refine(const Backend& backend) {
    return "lidar-refine: refine_point_cloud with default parameters (smoothing, up-sampling, "
           "feature enhancing; s estimated), backend " +
           backend.name();
}

}  // namespace lidar_refine::peers
