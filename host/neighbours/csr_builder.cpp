#include "neighbours/csr_builder.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "core/discard_pages.hpp"
#include "core/parallel.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine {

NeighbourLists build_rows(std::size_t count,
                          const std::function<void(std::size_t, std::vector<std::int32_t>&)>& row) {
    if (count > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
        throw InputError("neighbours: too many points for int32 neighbour lists (" +
                         std::to_string(count) + ")");
    }
    // Fixed chunking, independent of the thread count, concatenated in order.
    const std::size_t chunks =
        std::max<std::size_t>(1, std::min<std::size_t>(count / 1024 + 1, 64));
    std::vector<std::vector<std::int32_t>> chunk_indices(chunks);
    std::vector<std::size_t> counts(count, 0);
    // One task per chunk: parallel_for_chunks would keep these few dozen on one thread.
    parallel_for_tasks(chunks, [&](std::size_t c) {
        std::vector<std::int32_t> found;
        for (std::size_t i = count * c / chunks; i < count * (c + 1) / chunks; ++i) {
            found.clear();
            row(i, found);
            counts[i] = found.size();
            chunk_indices[c].insert(chunk_indices[c].end(), found.begin(), found.end());
        }
    });
    NeighbourLists lists;
    lists.offsets.assign(count + 1, 0);
    std::size_t total = 0;
    for (std::size_t i = 0; i < count; ++i) {
        total += counts[i];
        if (total > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
            throw InputError("neighbours: neighbour lists exceed the int32 index range");
        }
        lists.offsets[i + 1] = static_cast<std::int32_t>(total);
    }
    // Each chunk is copied to its place in parallel and freed once copied.
    lists.indices.resize(total);
    parallel_for_tasks(chunks, [&](std::size_t c) {
        std::vector<std::int32_t>& part = chunk_indices[c];
        std::copy(part.begin(), part.end(),
                  lists.indices.begin() + lists.offsets[count * c / chunks]);
        // Freed chunks of a few megabytes stay in the heap; their pages go back at once.
        discard_pages(part.data(), part.size() * sizeof(std::int32_t));
        std::vector<std::int32_t>().swap(part);
    });
    return lists;
}

NeighbourLists build_member_rows(
    std::size_t count, const std::vector<std::uint32_t>& members,
    const std::function<void(std::size_t, std::vector<std::int32_t>&)>& row) {
    if (count > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
        throw InputError("neighbours: too many points for int32 neighbour lists (" +
                         std::to_string(count) + ")");
    }
    for (std::size_t k = 0; k < members.size(); ++k) {
        if (members[k] >= count || (k > 0 && members[k] <= members[k - 1])) {
            throw InvalidParameter("neighbours: row members must ascend below the point count");
        }
    }
    NeighbourLists compact =
        build_rows(members.size(),
                   [&](std::size_t k, std::vector<std::int32_t>& out) { row(members[k], out); });
    NeighbourLists lists;
    lists.offsets.assign(count + 1, 0);
    std::size_t k = 0;
    for (std::size_t i = 0; i < count; ++i) {
        if (k < members.size() && members[k] == i) ++k;
        lists.offsets[i + 1] = compact.offsets[k];
    }
    lists.indices = std::move(compact.indices);
    return lists;
}

std::vector<std::int32_t> offsets_of_lengths(std::size_t count,
                                             const std::vector<std::int32_t>& lengths) {
    if (count > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
        throw InputError("neighbours: too many points for int32 neighbour lists (" +
                         std::to_string(count) + ")");
    }
    std::vector<std::int32_t> offsets(count + 1, 0);
    std::size_t total = 0;
    for (std::size_t i = 0; i < count; ++i) {
        total += static_cast<std::size_t>(lengths[i]);
        if (total > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
            throw InputError("neighbours: neighbour lists exceed the int32 index range");
        }
        offsets[i + 1] = static_cast<std::int32_t>(total);
    }
    return offsets;
}

}  // namespace lidar_refine
