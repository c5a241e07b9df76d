#pragma once
// Device discovery behind list_opencl_devices() and select_opencl_device(), keeping the OpenCL
// ids that the public OpenClDeviceInfo leaves out.

#include <CL/cl.h>

#include <vector>

#include "lidar_refine/opencl.hpp"

namespace lidar_refine::opencl {

/// A device with its OpenCL ids.
struct DeviceEntry {
    cl_platform_id platform = nullptr;
    cl_device_id device = nullptr;
    OpenClDeviceInfo info;
};

/// Every device of every platform, in platform then device order; empty without a platform.
std::vector<DeviceEntry> enumerate_devices();

/// The entry `options` selects; throws NoDeviceError naming the selector and what was present.
DeviceEntry find_device(const OpenClOptions& options);

}  // namespace lidar_refine::opencl
