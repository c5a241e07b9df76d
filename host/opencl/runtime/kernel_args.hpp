#pragma once
// Sets a kernel's arguments in order: `KernelArgs(kernel).points(positions, n).lists(l)...`.
// The shapes every stage kernel shares have one call each, so a kernel's signature in
// kernels/<stage>.cl reads off the chain: points() is `positions, stride, count`, lists() is
// `offsets, indices`, field() a component-major point field.

#include <CL/cl.h>

#include <cstddef>
#include <cstdint>

#include "opencl/runtime/device_buffer.hpp"
#include "opencl/runtime/point_field.hpp"
#include "opencl/runtime/transfer.hpp"

namespace lidar_refine::opencl {

class KernelArgs {
  public:
    explicit KernelArgs(cl_kernel kernel) : kernel_(kernel) {}
    KernelArgs& buffer(const DeviceBuffer& buffer);
    KernelArgs& value(std::int32_t value);
    KernelArgs& value(float value);

    /// A point field's buffer (its stride is passed separately, once, by points()).
    KernelArgs& field(const PointField& field) { return buffer(field.buffer()); }
    /// The positions field, its stride and the point count: every stage kernel's first three.
    KernelArgs& points(const PointField& positions, std::size_t count);
    /// A CSR neighbour list: offsets, then indices.
    KernelArgs& lists(const DeviceLists& lists);
    /// Neighbour rows in slices: lengths, slice starts, slice widths, then indices.
    KernelArgs& sliced_lists(const DeviceSlicedLists& lists);
    /// The bilateral filter's weights as kernels/common.clh takes them: 1 / sigma_f^2 (sigma_f
    /// in metres) and 1 / (1 - cos sigma_g) (sigma_g in degrees).
    KernelArgs& bilateral_weights(double sigma_f, double sigma_g_deg);

  private:
    cl_kernel kernel_;
    cl_uint next_ = 0;
};

}  // namespace lidar_refine::opencl
