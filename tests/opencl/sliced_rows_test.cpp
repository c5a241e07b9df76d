// The sliced layout of the smoothing kernels' rows (host/opencl/runtime/sliced_rows.hpp) against
// the CSR rows it comes from: every entry where the kernels read it, padding that stays in range,
// and each slice as wide as its longest row. No device is needed.
#include "opencl/runtime/sliced_rows.hpp"

#include <gtest/gtest.h>

#include <random>

#include "lidar_refine/error.hpp"

namespace lidar_refine::opencl {
namespace {

// Rows 0 .. count-1 of random lengths 0 .. 20 (a few empty), ids anywhere in the cloud.
NeighbourLists random_rows(std::size_t count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> length(0, 20), id(0, static_cast<int>(count) - 1);
    NeighbourLists lists;
    for (std::size_t i = 0; i < count; ++i) {
        const int n = i % 17 == 3 ? 0 : length(rng);
        for (int k = 0; k < n; ++k) lists.indices.push_back(id(rng));
        lists.offsets.push_back(static_cast<std::int32_t>(lists.indices.size()));
    }
    return lists;
}

void expect_layout_of(const NeighbourLists& lists, std::size_t slice) {
    const SlicedRows sliced = slice_rows(lists, slice);
    const std::size_t rows = lists.point_count();
    const std::size_t slices = (rows + slice - 1) / slice;
    ASSERT_EQ(sliced.slice, slice);
    ASSERT_EQ(sliced.lengths.size(), slices * slice);
    ASSERT_EQ(sliced.slice_width.size(), slices);
    std::size_t start = 0;
    for (std::size_t s = 0; s < slices; ++s) {
        EXPECT_EQ(static_cast<std::size_t>(sliced.slice_start[s]), start) << "slice " << s;
        std::int32_t widest = 0;
        for (std::size_t lane = 0; lane < slice; ++lane) {
            const std::size_t row = s * slice + lane;
            const std::int32_t length =
                row < rows ? lists.offsets[row + 1] - lists.offsets[row] : 0;
            EXPECT_EQ(sliced.lengths[row], length) << "row " << row;
            widest = std::max(widest, length);
        }
        ASSERT_EQ(sliced.slice_width[s], widest) << "slice " << s;
        for (std::size_t lane = 0; lane < slice; ++lane) {
            const std::size_t row = s * slice + lane;
            const auto own = static_cast<std::int32_t>(std::min(row, rows - 1));
            for (std::int32_t k = 0; k < widest; ++k) {
                const std::int32_t entry =
                    sliced.indices[start + static_cast<std::size_t>(k) * slice + lane];
                if (row < rows && k < sliced.lengths[row]) {
                    EXPECT_EQ(entry, lists.begin(row)[k]) << "row " << row << " entry " << k;
                } else {
                    EXPECT_EQ(entry, own) << "padding of row " << row << " entry " << k;
                }
            }
        }
        start += static_cast<std::size_t>(widest) * slice;
    }
    EXPECT_EQ(sliced.indices.size(), start);
}

TEST(SlicedRows, EveryEntryLiesWhereTheKernelsReadIt) {
    // A count that is no multiple of the slice, so the last slice has padding rows.
    for (const std::size_t slice : {1u, 16u, 64u, 256u}) {
        expect_layout_of(random_rows(1000, 5), slice);
        expect_layout_of(random_rows(37, 6), slice);
    }
}

// Rows of wildly different lengths side by side would pad each slice to its longest: there the
// rows go one to a slice (no padding), elsewhere in slices of the work-group size.
TEST(SlicedRows, RowsThatWouldPadTooMuchGoOneToASlice) {
    EXPECT_EQ(slice_for(random_rows(1000, 5), 64), 64u);
    NeighbourLists uneven;
    for (std::size_t i = 0; i < 6400; ++i) {
        const int n = i % 64 == 0 ? 1000 : 1;
        for (int k = 0; k < n; ++k) uneven.indices.push_back(static_cast<std::int32_t>(i));
        uneven.offsets.push_back(static_cast<std::int32_t>(uneven.indices.size()));
    }
    EXPECT_EQ(slice_for(uneven, 64), 1u);
    const SlicedRows alone = slice_rows(uneven, 1);
    EXPECT_EQ(alone.indices.size(), uneven.indices.size());
    expect_layout_of(uneven, 1);
    // A tiny cloud pads a lot, and cheaply: it keeps its slices.
    EXPECT_EQ(slice_for(random_rows(3, 2), 64), 64u);
}

TEST(SlicedRows, NoRowsGiveNoSlicesAndASliceNeedsARow) {
    const SlicedRows none = slice_rows(NeighbourLists{}, 64);
    EXPECT_TRUE(none.lengths.empty());
    EXPECT_TRUE(none.slice_width.empty());
    EXPECT_TRUE(none.indices.empty());
    EXPECT_THROW(slice_rows(random_rows(10, 1), 0), InvalidParameter);
}

}  // namespace
}  // namespace lidar_refine::opencl
