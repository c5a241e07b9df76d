#pragma once
// The one builder of CSR neighbour lists: rows from a per-point query, built in parallel in a
// fixed chunking and concatenated in order, so the result does not depend on the thread count.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/parallel.hpp"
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

/// Offsets of rows `length(i)` long for i in [0, count); throws InputError past the int32 range.
std::vector<std::int32_t> offsets_of_lengths(std::size_t count,
                                             const std::vector<std::int32_t>& lengths);

/// Lists whose row lengths are known before their ids (rows derived from other rows): offsets
/// from `lengths`, then `fill(i, out)` writes row i's lengths[i] ids at `out`, on all threads in
/// place. The same lists as build_rows with the same rows, without its per-chunk copies.
template <class Fill>
NeighbourLists build_sized_rows(const std::vector<std::int32_t>& lengths, const Fill& fill) {
    NeighbourLists lists;
    lists.offsets = offsets_of_lengths(lengths.size(), lengths);
    lists.indices.resize(static_cast<std::size_t>(lists.offsets.back()));
    parallel_for_each_point(
        lengths.size(), [&](std::size_t i) { fill(i, lists.indices.data() + lists.offsets[i]); });
    return lists;
}

}  // namespace lidar_refine
