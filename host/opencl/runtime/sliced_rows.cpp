#include "opencl/runtime/sliced_rows.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "core/parallel.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine::opencl {

std::size_t slice_for(const NeighbourLists& lists, std::size_t preferred) {
    const std::size_t rows = lists.point_count();
    if (preferred <= 1 || rows == 0) return std::max<std::size_t>(preferred, 1);
    const std::size_t slices = (rows + preferred - 1) / preferred;
    std::vector<std::size_t> padded(slices, 0);
    parallel_for_each_point(slices, [&](std::size_t s) {
        std::int32_t widest = 0;
        for (std::size_t row = s * preferred; row < std::min(rows, (s + 1) * preferred); ++row) {
            widest = std::max(widest, lists.offsets[row + 1] - lists.offsets[row]);
        }
        padded[s] = static_cast<std::size_t>(widest) * preferred;
    });
    double total = 0.0;
    for (const std::size_t entries : padded) total += static_cast<double>(entries);
    // A slice's worth of padding is allowed whatever the rows: tiny clouds pad a lot, and cheaply.
    const double allowed = kMostSlicedGrowth * static_cast<double>(lists.indices.size()) +
                           static_cast<double>(preferred * preferred);
    return total <= allowed ? preferred : 1;
}

SlicedRows slice_rows(const NeighbourLists& lists, std::size_t slice) {
    const std::size_t rows = lists.point_count();
    if (slice == 0) throw InvalidParameter("opencl: sliced rows need at least one row per slice");
    SlicedRows out;
    out.slice = slice;
    if (rows == 0) return out;
    const std::size_t slices = (rows + slice - 1) / slice;
    out.lengths.assign(slices * slice, 0);
    out.slice_start.assign(slices, 0);
    out.slice_width.assign(slices, 0);
    parallel_for_each_point(
        rows, [&](std::size_t i) { out.lengths[i] = lists.offsets[i + 1] - lists.offsets[i]; });
    parallel_for_each_point(slices, [&](std::size_t s) {
        const auto first = out.lengths.begin() + static_cast<std::ptrdiff_t>(s * slice);
        out.slice_width[s] = *std::max_element(first, first + static_cast<std::ptrdiff_t>(slice));
    });
    std::size_t total = 0;
    for (std::size_t s = 0; s < slices; ++s) {
        if (total > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) break;
        out.slice_start[s] = static_cast<std::int32_t>(total);
        total += static_cast<std::size_t>(out.slice_width[s]) * slice;
    }
    if (total > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
        throw InputError("opencl: sliced neighbour lists exceed the int32 index range (" +
                         std::to_string(total) + " entries)");
    }
    out.indices.resize(total);
    parallel_for_each_point(slices, [&](std::size_t s) {
        const auto width = static_cast<std::size_t>(out.slice_width[s]);
        std::int32_t* block = out.indices.data() + out.slice_start[s];
        for (std::size_t lane = 0; lane < slice; ++lane) {
            const std::size_t row = s * slice + lane;
            const auto own = static_cast<std::int32_t>(std::min(row, rows - 1));
            const std::size_t length = row < rows ? static_cast<std::size_t>(out.lengths[row]) : 0;
            const std::int32_t* entries = row < rows ? lists.begin(row) : nullptr;
            for (std::size_t k = 0; k < width; ++k) {
                block[k * slice + lane] = k < length ? entries[k] : own;
            }
        }
    });
    return out;
}

}  // namespace lidar_refine::opencl
