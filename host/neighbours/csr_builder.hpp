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

}  // namespace lidar_refine
