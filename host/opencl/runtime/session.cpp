#include "opencl/runtime/session.hpp"

#include "lidar_refine/error.hpp"

namespace lidar_refine::opencl {
namespace {

// A multiple of every GPU's SIMD width (32, 64), and on PoCL enough work-items per group for
// its work-group loops to amortise the per-group start. Results never depend on it.
constexpr std::size_t kDefaultWorkGroupSize = 64;

}  // namespace

Session::Session(const OpenClOptions& options)
    : device_(DeviceContext::for_device(find_device(options))),
      work_group_size_(options.work_group_size == 0 ? kDefaultWorkGroupSize
                                                    : options.work_group_size) {
    std::size_t item_sizes[3] = {0, 0, 0};
    check(clGetDeviceInfo(device_->device(), CL_DEVICE_MAX_WORK_ITEM_SIZES, sizeof(item_sizes),
                          item_sizes, nullptr),
          "clGetDeviceInfo");
    if (work_group_size_ > item_sizes[0]) {
        throw InvalidParameter("opencl: work-group size " + std::to_string(work_group_size_) +
                               " exceeds the limit " + std::to_string(item_sizes[0]) + " of " +
                               device_->info().full_name());
    }
    cl_int code = CL_SUCCESS;
    queue_ = QueueHandle(clCreateCommandQueue(device_->context(), device_->device(), 0, &code));
    check(code, "clCreateCommandQueue");
}

cl_kernel Session::kernel(const std::string& name, const std::string& options) {
    auto key = std::make_pair(name, options);
    auto found = kernels_.find(key);
    if (found != kernels_.end()) return found->second.get();
    cl_int code = CL_SUCCESS;
    KernelHandle created(clCreateKernel(device_->program(name, options), name.c_str(), &code));
    check(code, "clCreateKernel");
    std::size_t limit = 0;
    check(clGetKernelWorkGroupInfo(created.get(), device_->device(), CL_KERNEL_WORK_GROUP_SIZE,
                                   sizeof(limit), &limit, nullptr),
          "clGetKernelWorkGroupInfo");
    if (work_group_size_ > limit) {
        throw InvalidParameter("opencl: work-group size " + std::to_string(work_group_size_) +
                               " exceeds the limit " + std::to_string(limit) + " of kernel '" +
                               name + "' on " + device_->info().full_name());
    }
    return kernels_.emplace(std::move(key), std::move(created)).first->second.get();
}

void Session::enqueue(cl_kernel kernel, std::size_t count) {
    enqueue(kernel, count, work_group_size_);
}

void Session::enqueue(cl_kernel kernel, std::size_t count, std::size_t local) {
    if (count == 0) return;
    if (local == 0 || local > work_group_size_) {
        throw InvalidParameter("opencl: a launch of " + std::to_string(local) +
                               "-item work-groups, the session's size is " +
                               std::to_string(work_group_size_));
    }
    const std::size_t global = (count + local - 1) / local * local;
    check(clEnqueueNDRangeKernel(queue_.get(), kernel, 1, nullptr, &global, &local, 0, nullptr,
                                 nullptr),
          "clEnqueueNDRangeKernel");
}

void Session::finish() { check(clFinish(queue_.get()), "clFinish"); }

}  // namespace lidar_refine::opencl
