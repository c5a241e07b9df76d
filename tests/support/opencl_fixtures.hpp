#pragma once
// Shared pieces of the OpenCL tests: the backend under test (a missing device fails the test,
// it never skips), the inputs the equivalence and determinism tests run on, and comparisons.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lidar_refine/backend.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine::testing {

/// The OpenCL backend on the default device (or LIDAR_REFINE_OPENCL_DEVICE). Throws
/// NoDeviceError when there is none, which fails the calling test.
std::unique_ptr<Backend> make_test_opencl_backend(std::size_t work_group_size = 0);

/// One backend per test process, so kernels are built once per process.
Backend& shared_opencl_backend();

/// An input cloud with a name for failure messages.
struct NamedCloud {
    std::string name;
    PointCloud cloud;
};

/// The paper's synthetic scenes (synth.hpp) at their defaults, a scan-line variant with noise,
/// and a small tile.
std::vector<NamedCloud> synthetic_inputs();

/// The same scenes with jittered sampling and 3 cm of noise, and the tile: no exact ties of the
/// plane choice or the boundary rule, so a whole run can be compared end to end.
std::vector<NamedCloud> noisy_synthetic_inputs();

/// The real single buildings of LIDAR_REFINE_DATA_DIR/buildings/*.xyz, sorted by name.
std::vector<NamedCloud> real_building_inputs();

/// A cloud of `count` uniformly random x-y positions over a 2.5D surface with two roof planes,
/// a step and Gaussian noise; deterministic for `seed`.
NamedCloud random_cloud(std::size_t count, std::uint64_t seed);

/// Angle between two vectors in degrees (0 when both are zero, 180 when only one is).
double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Angle between the lines along a and b in degrees (sign-free).
double line_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Per point, whether the plane choice of the normal estimation (algorithm.md D3 as the reference
/// does it: the PCA plane of the point or of a neighbour with the lowest residual plus squared
/// distance) is a near tie: some plane whose normal differs from the winner's by more than
/// `angle_deg` scores within `band` (square metres) of it. Computed here in double, on its own,
/// as the decision statistic the equivalence test excludes by rule.
std::vector<bool> ambiguous_plane_choices(const std::vector<Eigen::Vector3d>& positions,
                                          const NeighbourLists& lists, double band,
                                          double angle_deg);

/// The bytes of a cloud's positions and normals, for byte-identical comparisons.
std::string cloud_bytes(const PointCloud& cloud);

}  // namespace lidar_refine::testing
