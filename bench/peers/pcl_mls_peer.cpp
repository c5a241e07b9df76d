#include "peers/pcl_mls_peer.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "core/parallel.hpp"
#include "core/timing.hpp"

namespace lidar_refine::peers {
namespace {

using Mls = pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointXYZ>;

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const PointCloud& input) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->reserve(input.size());
    for (const Eigen::Vector3d& p : input.positions) {
        cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                       static_cast<float>(p.z())));
    }
    return cloud;
}

bool lexicographic(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    return a.z() < b.z();
}

}  // namespace

PeerRun run_pcl_mls(const PointCloud& input, const PclMlsParams& params, double spacing) {
    const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = to_pcl(input);
    Mls mls;
    mls.setInputCloud(cloud);
    mls.setSearchMethod(
        pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    mls.setSearchRadius(params.search_radius_factor * spacing);
    mls.setPolynomialOrder(params.polynomial_order);
    mls.setComputeNormals(false);
    mls.setUpsamplingMethod(Mls::SAMPLE_LOCAL_PLANE);
    mls.setUpsamplingRadius(params.upsampling_radius_factor * spacing);
    mls.setUpsamplingStepSize(params.upsampling_step_factor * spacing);
    mls.setNumberOfThreads(static_cast<unsigned int>(host_thread_count()));
    pcl::PointCloud<pcl::PointXYZ> output;
    const Clock::time_point start = Clock::now();
    mls.process(output);
    const double seconds = seconds_since(start);

    std::vector<Eigen::Vector3d> positions;
    positions.reserve(output.size());
    for (const pcl::PointXYZ& p : output) positions.emplace_back(p.x, p.y, p.z);
    std::sort(positions.begin(), positions.end(), lexicographic);
    return {cloud_of_positions(input.origin, std::move(positions)), seconds};
}

std::string describe_pcl_mls(const PclMlsParams& params, double spacing) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "PCL MLS + SLP: MovingLeastSquares<PointXYZ, PointXYZ>, search radius %g s = "
                  "%g m (k-d tree), polynomial order %d, SAMPLE_LOCAL_PLANE with upsampling "
                  "radius %g s = %g m and step %g s = %g m",
                  params.search_radius_factor, params.search_radius_factor * spacing,
                  params.polynomial_order, params.upsampling_radius_factor,
                  params.upsampling_radius_factor * spacing, params.upsampling_step_factor,
                  params.upsampling_step_factor * spacing);
    return line;
}

}  // namespace lidar_refine::peers
