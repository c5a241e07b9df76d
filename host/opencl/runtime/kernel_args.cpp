#include "opencl/runtime/kernel_args.hpp"

#include <cmath>

#include "lidar_refine/params.hpp"
#include "opencl/runtime/cl_handle.hpp"

namespace lidar_refine::opencl {

KernelArgs& KernelArgs::buffer(const DeviceBuffer& buffer) {
    const cl_mem mem = buffer.get();
    check(clSetKernelArg(kernel_, next_++, sizeof(cl_mem), &mem), "clSetKernelArg");
    return *this;
}

KernelArgs& KernelArgs::value(std::int32_t value) {
    const cl_int v = value;
    check(clSetKernelArg(kernel_, next_++, sizeof(cl_int), &v), "clSetKernelArg");
    return *this;
}

KernelArgs& KernelArgs::value(float value) {
    check(clSetKernelArg(kernel_, next_++, sizeof(float), &value), "clSetKernelArg");
    return *this;
}

KernelArgs& KernelArgs::points(const PointField& positions, std::size_t count) {
    return field(positions).value(positions.stride()).value(static_cast<std::int32_t>(count));
}

KernelArgs& KernelArgs::lists(const DeviceLists& lists) {
    return buffer(lists.offsets).buffer(lists.indices);
}

KernelArgs& KernelArgs::sliced_lists(const DeviceSlicedLists& lists) {
    return buffer(lists.lengths)
        .buffer(lists.slice_start)
        .buffer(lists.slice_width)
        .buffer(lists.indices);
}

KernelArgs& KernelArgs::bilateral_weights(double sigma_f, double sigma_g_deg) {
    const double influence = 1.0 - std::cos(degrees_to_radians(sigma_g_deg));
    return value(static_cast<float>(1.0 / (sigma_f * sigma_f)))
        .value(static_cast<float>(1.0 / influence));
}

}  // namespace lidar_refine::opencl
