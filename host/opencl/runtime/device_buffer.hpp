#pragma once
// Owning, growable device buffers. A buffer keeps a capacity above its size, so points can be
// appended between kernel rounds (the batched up-sampling of algorithm.md section 4) without moving
// the whole array each time; growth copies the old content on the device.

#include <CL/cl.h>

#include <cstddef>
#include <vector>

#include "opencl/runtime/cl_handle.hpp"

namespace lidar_refine::opencl {

/// An untyped device array of `size()` elements of `element_size` bytes.
class DeviceBuffer {
  public:
    DeviceBuffer(cl_context context, std::size_t element_size);

    cl_context context() const { return context_; }
    std::size_t size() const { return size_; }
    std::size_t capacity() const { return capacity_; }
    /// Never null: a buffer of size 0 still holds one element, since OpenCL has no empty buffer.
    cl_mem get() const { return mem_.get(); }

    /// Sets the size; growing past the capacity reallocates (by at least half) and keeps the
    /// first size() elements. Elements past the old size are unspecified.
    void resize(cl_command_queue queue, std::size_t count);
    /// Sets the size with every element unspecified: growing past the capacity frees the old
    /// buffer before allocating exactly `count`, so that the two are never held together.
    void discard_and_resize(std::size_t count);
    /// Frees the memory: size 0, capacity 1 (OpenCL has no empty buffer).
    void release();
    /// Writes `count` elements from host memory at element `offset` (blocking).
    void write(cl_command_queue queue, const void* data, std::size_t count, std::size_t offset);
    /// Reads `count` elements at element `offset` into host memory (blocking).
    void read(cl_command_queue queue, void* data, std::size_t count, std::size_t offset) const;
    /// Maps `count` (> 0) elements at element `offset` into host memory (blocking) for the host
    /// to write, their old content discarded, or to read: on a CPU device the buffer's own
    /// memory, so no staging copy is made. unmap() hands it back before a kernel uses it.
    void* map_for_write(cl_command_queue queue, std::size_t offset, std::size_t count);
    const void* map_for_read(cl_command_queue queue, std::size_t offset, std::size_t count) const;
    void unmap(cl_command_queue queue, const void* mapped) const;
    /// Calls `body(mapped)` on `count` elements at `offset` mapped for writing (map_for_write),
    /// then unmaps them, also when `body` throws.
    template <class Body>
    void write_mapped(cl_command_queue queue, std::size_t offset, std::size_t count,
                      const Body& body) {
        if (count == 0) return;
        void* mapped = map_for_write(queue, offset, count);
        try {
            body(mapped);
        } catch (...) {
            clEnqueueUnmapMemObject(queue, mem_.get(), mapped, 0, nullptr, nullptr);
            throw;
        }
        unmap(queue, mapped);
    }
    /// The same for reading (map_for_read).
    template <class Body>
    void read_mapped(cl_command_queue queue, std::size_t offset, std::size_t count,
                     const Body& body) const {
        if (count == 0) return;
        const void* mapped = map_for_read(queue, offset, count);
        try {
            body(mapped);
        } catch (...) {
            clEnqueueUnmapMemObject(queue, mem_.get(), const_cast<void*>(mapped), 0, nullptr,
                                    nullptr);
            throw;
        }
        unmap(queue, mapped);
    }

  private:
    cl_context context_;
    std::size_t element_size_;
    std::size_t size_ = 0;
    std::size_t capacity_ = 0;
    MemHandle mem_;

    void allocate(std::size_t capacity);
};

/// A typed DeviceBuffer of trivially copyable T (float, cl_int, ...).
template <class T>
class Buffer : public DeviceBuffer {
  public:
    explicit Buffer(cl_context context) : DeviceBuffer(context, sizeof(T)) {}

    /// Replaces the content with `values`.
    void upload(cl_command_queue queue, const std::vector<T>& values) {
        discard_and_resize(values.size());
        write(queue, values.data(), values.size(), 0);
    }
    /// Appends `values` after the current content.
    void append(cl_command_queue queue, const std::vector<T>& values) {
        const std::size_t old = size();
        resize(queue, old + values.size());
        write(queue, values.data(), values.size(), old);
    }
    /// The whole content.
    std::vector<T> download(cl_command_queue queue) const {
        std::vector<T> values(size());
        read(queue, values.data(), values.size(), 0);
        return values;
    }
};

}  // namespace lidar_refine::opencl
