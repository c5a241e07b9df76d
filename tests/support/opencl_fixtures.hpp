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
#include "opencl/runtime/cl_handle.hpp"
#include "opencl/runtime/session.hpp"

namespace lidar_refine::testing {

/// The OpenCL backend on the default device (or LIDAR_REFINE_OPENCL_DEVICE). Throws
/// NoDeviceError when there is none, which fails the calling test.
std::unique_ptr<Backend> make_test_opencl_backend(std::size_t work_group_size = 0);

/// One backend per test process, so kernels are built once per process.
Backend& shared_opencl_backend();

/// Kernel `name` of the OpenCL C `snippet`, compiled after kernels/`header` (with what that
/// includes) and `options`: the tests that hold a kernel helper to the code it stands for.
/// Fails the calling test when the kernel cannot be made.
opencl::KernelHandle build_snippet_kernel(opencl::Session& session, const std::string& header,
                                          const std::string& snippet, const std::string& name,
                                          const std::string& options = "");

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

/// The bytes of a cloud's positions and normals, for byte-identical comparisons.
std::string cloud_bytes(const PointCloud& cloud);

}  // namespace lidar_refine::testing
