// discard_pages gives back only the whole pages inside the range: bytes in the partial pages at
// either end (which may belong to another allocation) keep their values.
#include "core/discard_pages.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <vector>

namespace lidar_refine {
namespace {

TEST(DiscardPages, KeepsThePartialPagesAtBothEnds) {
    const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    std::vector<std::uint8_t> buffer(64 * page, 7);
    // A range starting and ending inside pages.
    std::uint8_t* begin = buffer.data() + page / 2 + 3;
    const std::size_t bytes = 40 * page + 5;
    discard_pages(begin, bytes);
    const auto start = reinterpret_cast<std::uintptr_t>(begin);
    const std::uintptr_t first = (start + page - 1) / page * page;
    const std::uintptr_t last = (start + bytes) / page * page;
    std::size_t kept = 0, zeroed = 0;
    for (std::size_t k = 0; k < buffer.size(); ++k) {
        const auto at = reinterpret_cast<std::uintptr_t>(buffer.data() + k);
        if (at >= first && at < last) {
#if defined(__linux__)
            zeroed += buffer[k] == 0 ? 1 : 0;
#endif
        } else {
            kept += buffer[k] == 7 ? 1 : 0;
        }
    }
    EXPECT_EQ(kept, buffer.size() - (last - first));
#if defined(__linux__)
    EXPECT_EQ(zeroed, last - first) << "the whole pages inside are given back";
#endif
    discard_pages(begin, 0);         // nothing
    discard_pages(begin, page / 4);  // no whole page: nothing
    EXPECT_EQ(buffer.front(), 7);
}

}  // namespace
}  // namespace lidar_refine
