// lidar_refine/opencl.hpp in a build configured with LIDAR_REFINE_WITH_OPENCL=OFF: no device
// exists, asking for the engine is a clear error, and `--backend auto` falls back to the serial
// reference (backend_choice.cpp).
#include <memory>
#include <string>
#include <vector>

#include "lidar_refine/backend.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/opencl.hpp"

namespace lidar_refine {
namespace {

const char* const kNoEngine =
    "opencl: this build has no OpenCL engine (configured with LIDAR_REFINE_WITH_OPENCL=OFF)";

}  // namespace

std::vector<OpenClDeviceInfo> list_opencl_devices() { return {}; }

bool opencl_kernel_binaries_kept() { return false; }

OpenClDeviceInfo select_opencl_device(const OpenClOptions&) { throw NoDeviceError(kNoEngine); }

std::unique_ptr<Backend> make_opencl_backend(const OpenClOptions&) {
    throw NoDeviceError(kNoEngine);
}

}  // namespace lidar_refine
