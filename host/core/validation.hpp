#pragma once
// The checks every public stage function makes before it runs, with one wording each, so a
// message names the same thing the same way whichever stage finds it.

#include <string>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {

/// A parameter value as messages print it: up to 10 significant digits.
std::string format_value(double value);

/// Throws InvalidParameter unless `value` > 0: stage functions take lengths resolved to metres.
void require_resolved(const std::string& field, double value);

/// Throws InputError unless the cloud has one normal per point.
void require_normals(const PointCloud& cloud, const std::string& stage);

/// Throws InputError unless the cloud has a label per point.
void require_labels(const PointCloud& cloud, const std::string& stage);

/// Throws InputError unless the cloud has a roof block per point.
void require_roof_blocks(const PointCloud& cloud, const std::string& stage);

/// Throws InputError unless the cloud's original points are at least one and at most all of
/// them (the up-sampling passes copy attributes from the nearest original).
void require_original_points(const PointCloud& cloud, const std::string& stage);

/// Whether a normal or direction is usable: finite and of unit length within 1e-6.
bool is_unit_vector(const Eigen::Vector3d& v);

}  // namespace lidar_refine
