#pragma once
// Neighbour rows laid out in slices, for the kernels that PoCL vectorises across work-items
// (docs/performance.md, "Smoothing kernels on rows in slices"): the rows of one work-group side by
// side, entry k of every row of the group in consecutive ints, each group as wide as its longest
// row. A loop over a group's width then has the same trip count in every work-item, which a CSR row
// of its own length does not, and PoCL's work-group loops turn it into vector code.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "neighbours/neighbours.hpp"

namespace lidar_refine::opencl {

struct SlicedRows {
    std::size_t slice = 0;                  ///< rows per slice: the launch's work-group size
    std::vector<std::int32_t> lengths;      ///< per row; 0 for the rows that pad the last slice
    std::vector<std::int32_t> slice_start;  ///< per slice: where its entries begin in `indices`
    std::vector<std::int32_t> slice_width;  ///< per slice: its longest row
    /// Entry k of row `lane` of slice s at indices[slice_start[s] + k * slice + lane]; past a
    /// row's length the row's own index (the last row's for padding rows), so that every read a
    /// kernel makes stays in range.
    std::vector<std::int32_t> indices;
};

/// Slices of `preferred` rows (the work-group size) unless they would hold more than
/// kMostSlicedGrowth times the rows' entries, else 1 (every row alone: no padding, and no vector
/// lanes). Morton-ordered clouds pad by 1.25-1.7x; rows of wildly different lengths side by
/// side could pad by up to `preferred` times.
constexpr double kMostSlicedGrowth = 4.0;
std::size_t slice_for(const NeighbourLists& lists, std::size_t preferred);

/// The rows of `lists` in slices of `slice` rows (no slice for no rows). Throws InvalidParameter
/// for a slice of 0 rows, InputError when the sliced entries exceed the int32 range.
SlicedRows slice_rows(const NeighbourLists& lists, std::size_t slice);

}  // namespace lidar_refine::opencl
