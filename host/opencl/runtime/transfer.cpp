#include "opencl/runtime/transfer.hpp"

#include <algorithm>
#include <atomic>

#include "core/discard_pages.hpp"
#include "core/parallel.hpp"
#include "lidar_refine/error.hpp"
#include "opencl/runtime/sliced_rows.hpp"

namespace lidar_refine::opencl {

void upload_positions(cl_command_queue queue, const std::vector<Eigen::Vector3d>& positions,
                      PointField& field) {
    const std::size_t n = positions.size();
    field.write_mapped(queue, n, [&](float* const* parts) {
        parallel_for_each_point(n, [&](std::size_t i) {
            for (std::size_t c = 0; c < 3; ++c) {
                const double value = positions[i][static_cast<Eigen::Index>(c)];
                const auto hi = static_cast<float>(value);
                parts[c][i] = hi;
                parts[c + 3][i] = static_cast<float>(value - static_cast<double>(hi));
            }
        });
    });
}

void upload_vectors(cl_command_queue queue, const std::vector<Eigen::Vector3d>& vectors,
                    PointField& field) {
    const std::size_t n = vectors.size();
    field.write_mapped(queue, n, [&](float* const* parts) {
        parallel_for_each_point(n, [&](std::size_t i) {
            for (std::size_t c = 0; c < 3; ++c) {
                parts[c][i] = static_cast<float>(vectors[i][static_cast<Eigen::Index>(c)]);
            }
        });
    });
}

void download_vectors(cl_command_queue queue, const PointField& field,
                      std::vector<Eigen::Vector3d>& out) {
    const std::size_t n = field.size();
    out.resize(n);
    field.read_mapped(queue, [&](const float* const* parts) {
        parallel_for_each_point(n, [&](std::size_t i) {
            out[i] = Eigen::Vector3d(parts[0][i], parts[1][i], parts[2][i]);
        });
    });
}

namespace {

// The checks of upload_lists: one row per point, well-formed offsets, ids in range.
void check_lists(const NeighbourLists& lists, std::size_t point_count, const std::string& what) {
    require_size(what + " rows", lists.point_count(), point_count);
    if (lists.offsets.front() != 0 ||
        static_cast<std::size_t>(lists.offsets.back()) != lists.indices.size()) {
        throw InputError("opencl: " + what + " offsets span [" +
                         std::to_string(lists.offsets.front()) + ", " +
                         std::to_string(lists.offsets.back()) + "] but hold " +
                         std::to_string(lists.indices.size()) + " ids");
    }
    // The first bad row by index, so the message does not depend on the thread count.
    std::atomic<std::size_t> bad_row{point_count};
    parallel_for_each_point(point_count, [&](std::size_t i) {
        bool bad = lists.offsets[i] > lists.offsets[i + 1];
        for (std::int32_t k = lists.offsets[i]; !bad && k < lists.offsets[i + 1]; ++k) {
            const std::int32_t id = lists.indices[static_cast<std::size_t>(k)];
            bad = id < 0 || static_cast<std::size_t>(id) >= point_count;
        }
        if (bad) {
            std::size_t seen = bad_row.load();
            while (i < seen && !bad_row.compare_exchange_weak(seen, i)) {
            }
        }
    });
    if (bad_row.load() < point_count) {
        const std::size_t row = bad_row.load();
        throw InputError("opencl: " + what + " row " + std::to_string(row) +
                         " has decreasing offsets or an id outside [0, " +
                         std::to_string(point_count) + ")");
    }
}

}  // namespace

void upload_lists(cl_command_queue queue, const NeighbourLists& lists, std::size_t point_count,
                  const std::string& what, DeviceLists& out) {
    check_lists(lists, point_count, what);
    out.offsets.upload(queue, lists.offsets);
    out.indices.upload(queue, lists.indices);
}

void upload_sliced_lists(cl_command_queue queue, const NeighbourLists& lists,
                         std::size_t point_count, std::size_t preferred, const std::string& what,
                         DeviceSlicedLists& out) {
    check_lists(lists, point_count, what);
    const SlicedRows rows = slice_rows(lists, slice_for(lists, preferred));
    out.slice = rows.slice;
    out.lengths.upload(queue, rows.lengths);
    out.slice_start.upload(queue, rows.slice_start);
    out.slice_width.upload(queue, rows.slice_width);
    out.indices.upload(queue, rows.indices);
}

void upload_lists_releasing(cl_command_queue queue, NeighbourLists&& lists, std::size_t point_count,
                            const std::string& what, DeviceLists& out) {
    check_lists(lists, point_count, what);
    out.offsets.upload(queue, lists.offsets);
    // 16 MiB slices: few enough writes, little held twice.
    constexpr std::size_t kSlice = std::size_t{1} << 22;
    const std::size_t total = lists.indices.size();
    out.indices.discard_and_resize(total);
    for (std::size_t first = 0; first < total; first += kSlice) {
        const std::size_t count = std::min(kSlice, total - first);
        out.indices.write(queue, lists.indices.data() + first, count, first);
        discard_pages(lists.indices.data() + first, count * sizeof(std::int32_t));
    }
    lists = NeighbourLists{};
}

void require_size(const std::string& what, std::size_t actual, std::size_t expected) {
    if (actual != expected) {
        throw InputError("opencl: " + what + " has " + std::to_string(actual) + " entries for " +
                         std::to_string(expected) + " points");
    }
}

}  // namespace lidar_refine::opencl
