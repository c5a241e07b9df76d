#pragma once
// The device buffers one OpenCL backend reuses across passes, so repeated passes allocate
// nothing.

#include <CL/cl.h>

#include <cstddef>

#include "opencl/runtime/device_buffer.hpp"
#include "opencl/runtime/point_field.hpp"
#include "opencl/runtime/transfer.hpp"

namespace lidar_refine::opencl {

/// Device buffers reused by every pass of one backend, so repeated passes allocate nothing.
/// All point fields share one capacity, hence one stride for the kernels.
struct Workspace {
    explicit Workspace(cl_context context);

    /// Gives every point field room for `count` points (the same stride for all) and sets
    /// their sizes to `count`.
    void prepare(cl_command_queue queue, std::size_t count);
    int stride() const { return positions.stride(); }

    PointField positions;  ///< 6 components: hi/lo positions (kernels/common.clh)
    PointField vectors_a;  ///< 3 components: normals or directions (input)
    PointField vectors_b;  ///< 3 components: a second input (directions, boundary moves)
    PointField vectors_out;
    DeviceLists lists_a;
    DeviceLists lists_b;
    DeviceLists lists_c;  ///< the interior follow-up's, so boundary smoothing's stay resident
    DeviceSlicedLists sliced_a;  ///< the smoothing passes' rows, in slices
    Buffer<cl_int> ints_in;      ///< per-point int input
    Buffer<cl_int> ints_out;     ///< per-point int output
    Buffer<float> floats_a;      ///< per-point float output
    Buffer<float> floats_b;      ///< per-point float output
    Buffer<cl_uchar> flags;      ///< per-point flag output
};

}  // namespace lidar_refine::opencl
