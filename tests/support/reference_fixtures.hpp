#pragma once
// Hand-built clouds and measurements for the reference backend's tests: grids with holes and
// steps, noisy planes and gables whose truth is known in closed form.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "lidar_refine/params.hpp"
#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine::testing {

/// A regular grid of nx * ny points `spacing` apart from (0, 0), height z(x, y); points where
/// keep(x, y) is false are left out.
PointCloud grid_cloud(int nx, int ny, double spacing,
                      const std::function<double(double, double)>& z = {},
                      const std::function<bool(double, double)>& keep = {});

/// Adds isotropic Gaussian noise of std-dev `sigma` (metres) to every position.
void add_noise(PointCloud& cloud, double sigma, std::uint64_t seed);

/// Reorders the points by a random permutation; returns perm with new[i] = old[perm[i]].
std::vector<std::size_t> shuffle_points(PointCloud& cloud, std::uint64_t seed);

/// Mean angle in degrees between the cloud's normals and truth(position) over `indices`
/// (all points when empty). Sign-free.
double mean_angle_deg(const PointCloud& cloud,
                      const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& truth,
                      const std::vector<std::size_t>& indices = {});

/// RefineParams resolved for spacing s with the library defaults.
RefineParams resolved_defaults(double s);

/// "(x, y, z)" with millimetre precision, for SCOPED_TRACE.
std::string describe_point(const Eigen::Vector3d& p);

/// Indices of the points labelled boundary.
std::vector<std::size_t> boundary_indices(const PointCloud& cloud);

}  // namespace lidar_refine::testing
