#include "opencl/runtime/point_field.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "lidar_refine/error.hpp"

namespace lidar_refine::opencl {

PointField::PointField(cl_context context, int components)
    : components_(components), buffer_(context) {}

namespace {

// Kernels index component c of point i as c * stride + i in int.
constexpr std::size_t kMaxPoints = static_cast<std::size_t>(std::numeric_limits<int>::max() / 8);

}  // namespace

void PointField::reserve(cl_command_queue queue, std::size_t capacity) {
    if (capacity > kMaxPoints) {
        throw InputError("opencl: " + std::to_string(capacity) + " points exceed the engine's " +
                         std::to_string(kMaxPoints) + "-point limit");
    }
    if (capacity <= capacity_ && buffer_.size() > 0) return;
    capacity = std::max(capacity, capacity_);
    Buffer<float> fresh(buffer_.context());
    fresh.resize(queue, capacity * static_cast<std::size_t>(components_));
    for (int c = 0; c < components_ && size_ > 0; ++c) {
        check(clEnqueueCopyBuffer(queue, buffer_.get(), fresh.get(), c * capacity_ * sizeof(float),
                                  c * capacity * sizeof(float), size_ * sizeof(float), 0, nullptr,
                                  nullptr),
              "clEnqueueCopyBuffer");
    }
    buffer_ = std::move(fresh);
    capacity_ = capacity;
}

void PointField::resize(cl_command_queue queue, std::size_t count) {
    if (count > capacity_) {
        reserve(queue, std::min(kMaxPoints, std::max(count, capacity_ + capacity_ / 2)));
        if (count > capacity_) reserve(queue, count);
    } else {
        reserve(queue, capacity_);
    }
    size_ = count;
}

void PointField::upload(cl_command_queue queue, const std::vector<float>& soa, std::size_t count) {
    size_ = 0;
    resize(queue, count);
    write_points(queue, soa, count, 0);
}

void PointField::append(cl_command_queue queue, const std::vector<float>& soa, std::size_t count) {
    const std::size_t first = size_;
    resize(queue, first + count);
    write_points(queue, soa, count, first);
}

void PointField::write_points(cl_command_queue queue, const std::vector<float>& soa,
                              std::size_t count, std::size_t first) {
    for (int c = 0; c < components_; ++c) {
        buffer_.write(queue, soa.data() + c * count, count, c * capacity_ + first);
    }
}

std::vector<float> PointField::download(cl_command_queue queue) const {
    std::vector<float> soa(static_cast<std::size_t>(components_) * size_);
    for (int c = 0; c < components_; ++c) {
        buffer_.read(queue, soa.data() + c * size_, size_, c * capacity_);
    }
    return soa;
}

PointField::Mapped::Mapped(const PointField& field_, cl_command_queue queue_, std::size_t count,
                           bool write)
    : field(field_), queue(queue_) {
    // Only write_mapped, a non-const member, asks to write.
    auto& buffer = const_cast<Buffer<float>&>(field.buffer_);
    try {
        for (int c = 0; c < field.components_; ++c) {
            const std::size_t offset = static_cast<std::size_t>(c) * field.capacity_;
            parts.push_back(write ? static_cast<float*>(buffer.map_for_write(queue, offset, count))
                                  : const_cast<float*>(static_cast<const float*>(
                                        buffer.map_for_read(queue, offset, count))));
        }
    } catch (...) {
        release_unchecked();
        throw;
    }
}

void PointField::Mapped::release_unchecked() {
    for (float* part : parts) {
        clEnqueueUnmapMemObject(queue, field.buffer_.get(), part, 0, nullptr, nullptr);
    }
    parts.clear();
}

void PointField::Mapped::unmap() {
    // One at a time, so that parts a failed unmap leaves are still released by the destructor.
    while (!parts.empty()) {
        float* part = parts.back();
        parts.pop_back();
        field.buffer_.unmap(queue, part);
    }
}

PointField::Mapped::~Mapped() { release_unchecked(); }

}  // namespace lidar_refine::opencl
