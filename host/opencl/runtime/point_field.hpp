#pragma once
// Per-point vectors on the device in the structure-of-arrays layout of kernels/common.clh:
// component c of point i at [c * stride + i]. The stride is the capacity, so points appended
// between kernel rounds get the next indices and no existing point moves.

#include <CL/cl.h>

#include <cstddef>
#include <vector>

#include "opencl/runtime/device_buffer.hpp"

namespace lidar_refine::opencl {

class PointField {
  public:
    PointField(cl_context context, int components);

    std::size_t size() const { return size_; }
    int components() const { return components_; }
    /// The stride the kernels take: the capacity in points.
    int stride() const { return static_cast<int>(capacity_); }
    const DeviceBuffer& buffer() const { return buffer_; }

    std::size_t capacity() const { return capacity_; }
    /// Gives room for `capacity` points (a larger stride), keeping the content.
    void reserve(cl_command_queue queue, std::size_t capacity);
    /// Sets the point count. Growing past the capacity lays the components out again with a
    /// larger stride (by at least half), keeping the first size() points.
    void resize(cl_command_queue queue, std::size_t count);
    /// Replaces the content: `soa` holds components() * count floats, component-major.
    void upload(cl_command_queue queue, const std::vector<float>& soa, std::size_t count);
    /// Appends `count` points given component-major in `soa`.
    void append(cl_command_queue queue, const std::vector<float>& soa, std::size_t count);
    /// The content, component-major: components() * size() floats.
    std::vector<float> download(cl_command_queue queue) const;
    /// Replaces the content with what `fill(parts)` writes: parts[c][i] is component c of point
    /// i, for `count` points, mapped in the device's memory (no staging copy on a CPU device).
    template <class Fill>
    void write_mapped(cl_command_queue queue, std::size_t count, const Fill& fill) {
        size_ = 0;
        resize(queue, count);
        if (count == 0) return;
        Mapped parts(*this, queue, count, true);
        fill(static_cast<float* const*>(parts.parts.data()));
        parts.unmap();
    }
    /// Calls `read(parts)` with parts[c][i] component c of point i, for the size() points, mapped
    /// from the device's memory.
    template <class Read>
    void read_mapped(cl_command_queue queue, const Read& read) const {
        if (size_ == 0) return;
        Mapped parts(*this, queue, size_, false);
        read(static_cast<const float* const*>(parts.parts.data()));
        parts.unmap();
    }

  private:
    // Every component's first `count` floats mapped; unmapped by unmap(), or on destruction
    // (an exception on the way) without checking.
    struct Mapped {
        Mapped(const PointField& field, cl_command_queue queue, std::size_t count, bool write);
        ~Mapped();
        Mapped(const Mapped&) = delete;
        Mapped& operator=(const Mapped&) = delete;
        void unmap();
        void release_unchecked();
        const PointField& field;
        cl_command_queue queue;
        std::vector<float*> parts;
    };

    int components_;
    std::size_t size_ = 0;
    std::size_t capacity_ = 1;
    Buffer<float> buffer_;

    void write_points(cl_command_queue queue, const std::vector<float>& soa, std::size_t count,
                      std::size_t first);
};

}  // namespace lidar_refine::opencl
