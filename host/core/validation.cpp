#include "core/validation.hpp"

#include <cmath>
#include <sstream>

#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

void require_per_point(const PointCloud& cloud, std::size_t count, const std::string& stage,
                       const std::string& what) {
    if (count != cloud.size()) {
        throw InputError(stage + ": the cloud needs " + what + " for its " +
                         std::to_string(cloud.size()) + " points (has " + std::to_string(count) +
                         ")");
    }
}

}  // namespace

std::string format_value(double value) {
    std::ostringstream out;
    out.precision(10);
    out << value;
    return out.str();
}

void require_resolved(const std::string& field, double value) {
    if (!(value > 0.0)) {
        throw InvalidParameter("params: " + field + " = " + format_value(value) +
                               " must be resolved to metres (RefineParams::resolve)");
    }
}

void require_normals(const PointCloud& cloud, const std::string& stage) {
    require_per_point(cloud, cloud.normals.size(), stage, "one normal per point");
}

void require_labels(const PointCloud& cloud, const std::string& stage) {
    require_per_point(cloud, cloud.labels.size(), stage, "boundary labels (detect_boundary)");
}

void require_roof_blocks(const PointCloud& cloud, const std::string& stage) {
    require_per_point(cloud, cloud.roof_blocks.size(), stage, "roof blocks (compute_roof_blocks)");
}

void require_original_points(const PointCloud& cloud, const std::string& stage) {
    if (cloud.original_count == 0 || cloud.original_count > cloud.size()) {
        throw InputError(stage + ": the cloud claims " + std::to_string(cloud.original_count) +
                         " original points of " + std::to_string(cloud.size()) +
                         " (needs at least one)");
    }
}

bool is_unit_vector(const Eigen::Vector3d& v) {
    return v.allFinite() && std::abs(v.squaredNorm() - 1.0) < 1e-6;
}

}  // namespace lidar_refine
