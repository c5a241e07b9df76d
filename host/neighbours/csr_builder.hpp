#pragma once
// The one builder of CSR neighbour lists: rows from a per-point query, built in parallel in a
// fixed chunking and concatenated in order, so the result does not depend on the thread count.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "neighbours/neighbours.hpp"

namespace lidar_refine {

/// `row(i, out)` appends point i's neighbours to `out` (empty on entry). Throws InputError when
/// the count or the total row length exceeds the int32 index range of the lists.
NeighbourLists build_rows(std::size_t count,
                          const std::function<void(std::size_t, std::vector<std::int32_t>&)>& row);

/// The lists of `count` points of which only `members` (ascending, each below count) have rows:
/// `row(i, out)` is called for those alone, every other row is empty. The same lists as
/// build_rows with a `row` that returns at once for the others, without a call per point.
NeighbourLists build_member_rows(
    std::size_t count, const std::vector<std::uint32_t>& members,
    const std::function<void(std::size_t, std::vector<std::int32_t>&)>& row);

}  // namespace lidar_refine
