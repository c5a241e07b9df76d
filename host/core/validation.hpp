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

}  // namespace lidar_refine
