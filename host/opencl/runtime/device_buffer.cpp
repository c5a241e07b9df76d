#include "opencl/runtime/device_buffer.hpp"

#include <algorithm>

namespace lidar_refine::opencl {

DeviceBuffer::DeviceBuffer(cl_context context, std::size_t element_size)
    : context_(context), element_size_(element_size) {
    allocate(1);
}

void DeviceBuffer::allocate(std::size_t capacity) {
    cl_int code = CL_SUCCESS;
    MemHandle fresh(
        clCreateBuffer(context_, CL_MEM_READ_WRITE, capacity * element_size_, nullptr, &code));
    check(code, "clCreateBuffer");
    mem_ = std::move(fresh);
    capacity_ = capacity;
}

void DeviceBuffer::resize(cl_command_queue queue, std::size_t count) {
    if (count > capacity_) {
        const std::size_t grown = std::max(count, capacity_ + capacity_ / 2);
        if (size_ == 0) {
            allocate(grown);
        } else {
            cl_int code = CL_SUCCESS;
            MemHandle fresh(
                clCreateBuffer(context_, CL_MEM_READ_WRITE, grown * element_size_, nullptr, &code));
            check(code, "clCreateBuffer");
            check(clEnqueueCopyBuffer(queue, mem_.get(), fresh.get(), 0, 0, size_ * element_size_,
                                      0, nullptr, nullptr),
                  "clEnqueueCopyBuffer");
            // Releasing the old buffer now is safe: OpenCL keeps it until the copy has run.
            mem_ = std::move(fresh);
            capacity_ = grown;
        }
    }
    size_ = count;
}

void DeviceBuffer::discard_and_resize(std::size_t count) {
    if (count > capacity_) {
        mem_ = MemHandle();  // released before the new one is made
        size_ = 0;
        capacity_ = 0;
        allocate(count);
    }
    size_ = count;
}

void DeviceBuffer::release() {
    mem_ = MemHandle();
    size_ = 0;
    capacity_ = 0;
    allocate(1);
}

void DeviceBuffer::write(cl_command_queue queue, const void* data, std::size_t count,
                         std::size_t offset) {
    if (count == 0) return;
    check(clEnqueueWriteBuffer(queue, mem_.get(), CL_TRUE, offset * element_size_,
                               count * element_size_, data, 0, nullptr, nullptr),
          "clEnqueueWriteBuffer");
}

void DeviceBuffer::read(cl_command_queue queue, void* data, std::size_t count,
                        std::size_t offset) const {
    if (count == 0) return;
    check(clEnqueueReadBuffer(queue, mem_.get(), CL_TRUE, offset * element_size_,
                              count * element_size_, data, 0, nullptr, nullptr),
          "clEnqueueReadBuffer");
}

void* DeviceBuffer::map_for_write(cl_command_queue queue, std::size_t offset, std::size_t count) {
    cl_int code = CL_SUCCESS;
    void* mapped = clEnqueueMapBuffer(queue, mem_.get(), CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION,
                                      offset * element_size_, count * element_size_, 0, nullptr,
                                      nullptr, &code);
    check(code, "clEnqueueMapBuffer");
    return mapped;
}

const void* DeviceBuffer::map_for_read(cl_command_queue queue, std::size_t offset,
                                       std::size_t count) const {
    cl_int code = CL_SUCCESS;
    const void* mapped =
        clEnqueueMapBuffer(queue, mem_.get(), CL_TRUE, CL_MAP_READ, offset * element_size_,
                           count * element_size_, 0, nullptr, nullptr, &code);
    check(code, "clEnqueueMapBuffer");
    return mapped;
}

void DeviceBuffer::unmap(cl_command_queue queue, const void* mapped) const {
    check(
        clEnqueueUnmapMemObject(queue, mem_.get(), const_cast<void*>(mapped), 0, nullptr, nullptr),
        "clEnqueueUnmapMemObject");
}

}  // namespace lidar_refine::opencl
