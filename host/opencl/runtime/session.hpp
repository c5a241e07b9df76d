#pragma once
// What one OpenCL backend object owns: the device's shared context, its own in-order command
// queue, the kernels it has created from the cached programs, and the launch geometry.

#include <CL/cl.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "lidar_refine/opencl.hpp"
#include "opencl/runtime/cl_handle.hpp"
#include "opencl/runtime/device_buffer.hpp"
#include "opencl/runtime/device_context.hpp"

namespace lidar_refine::opencl {

class Session {
  public:
    /// Opens the device `options` selects. Throws NoDeviceError, InvalidParameter (work-group
    /// size above the device limit) or OpenClError.
    explicit Session(const OpenClOptions& options);

    cl_context context() const { return device_->context(); }
    cl_command_queue queue() const { return queue_.get(); }
    DeviceContext& device() const { return *device_; }
    std::size_t work_group_size() const { return work_group_size_; }

    /// The kernel named after kernels/`name`.cl, from the program cache (built on first use);
    /// `options` are extra build options (`-D` limits), part of the cache key.
    cl_kernel kernel(const std::string& name, const std::string& options = "");

    /// Enqueues `kernel` over `count` work-items, one per point: the global size is `count`
    /// rounded up to the work-group size, and kernels return early for ids >= count.
    void enqueue(cl_kernel kernel, std::size_t count);
    /// The same with work-groups of `local` (> 0, at most the work-group size) work-items: the
    /// kernels on rows in slices run with the slice their rows were laid out in.
    void enqueue(cl_kernel kernel, std::size_t count, std::size_t local);

    /// Blocks until every enqueued command has finished.
    void finish();

  private:
    std::shared_ptr<DeviceContext> device_;
    QueueHandle queue_;
    std::size_t work_group_size_;
    std::map<std::pair<std::string, std::string>, KernelHandle> kernels_;
};

}  // namespace lidar_refine::opencl
