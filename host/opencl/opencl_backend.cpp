// The OpenCL backend's construction, its name and the factories of lidar_refine/opencl.hpp.
#include "opencl/opencl_backend.hpp"

#include <cmath>
#include <memory>
#include <string>

#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"

namespace lidar_refine {
namespace opencl {

OpenClBackend::OpenClBackend(const OpenClOptions& options)
    : session_(options), workspace_(session_.context()) {}

std::string OpenClBackend::name() const { return "opencl (" + session_.device().info().name + ")"; }

PassCounts OpenClBackend::upsample_interior(PointCloud& cloud, const GapFillRule& rule) {
    return host_upsampling_.upsample_interior(cloud, rule);
}

PassCounts OpenClBackend::upsample_boundary(PointCloud& cloud,
                                            std::vector<Eigen::Vector3d>& directions,
                                            const GapFillRule& rule) {
    return host_upsampling_.upsample_boundary(cloud, directions, rule);
}

FeatureCounts OpenClBackend::enhance_features(PointCloud& cloud,
                                              std::vector<Eigen::Vector3d>& directions,
                                              double detect_radius, double sigma_g,
                                              const GapFillRule& interior,
                                              const GapFillRule& boundary) {
    return host_upsampling_.enhance_features(cloud, directions, detect_radius, sigma_g, interior,
                                             boundary);
}

float inverse_square(double sigma) { return static_cast<float>(1.0 / (sigma * sigma)); }

float inverse_influence_scale(double sigma_g_deg) {
    return static_cast<float>(1.0 / (1.0 - std::cos(degrees_to_radians(sigma_g_deg))));
}

}  // namespace opencl

std::unique_ptr<Backend> make_opencl_backend(const OpenClOptions& options) {
    return std::make_unique<opencl::OpenClBackend>(options);
}

}  // namespace lidar_refine
