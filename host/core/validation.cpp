#include "core/validation.hpp"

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

}  // namespace lidar_refine
