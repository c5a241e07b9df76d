// PointSubset: the members in input order, their fields gathered and written back, their rows
// renumbered, and a row that reads outside the subset refused.
#include "pipeline/point_subset.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace lidar_refine {
namespace {

NeighbourLists lists_of(const std::vector<std::vector<std::int32_t>>& rows) {
    NeighbourLists lists;
    for (const auto& row : rows) {
        lists.indices.insert(lists.indices.end(), row.begin(), row.end());
        lists.offsets.push_back(static_cast<std::int32_t>(lists.indices.size()));
    }
    return lists;
}

TEST(PointSubset, GathersAndScattersTheMembersInInputOrder) {
    const PointSubset subset({0, 1, 0, 1, 1, 0});
    EXPECT_EQ(subset.members(), (std::vector<std::uint32_t>{1, 3, 4}));
    const std::vector<int> whole{10, 11, 12, 13, 14, 15};
    EXPECT_EQ(subset.gather(whole), (std::vector<int>{11, 13, 14}));
    std::vector<int> written = whole;
    subset.scatter(std::vector<int>{-1, -3, -4}, written);
    EXPECT_EQ(written, (std::vector<int>{10, -1, 12, -3, -4, 15}));
}

TEST(PointSubset, RenumbersTheMembersRowsKeepingTheirOrder) {
    const PointSubset subset({0, 1, 0, 1, 1, 0});
    // Rows of points 0, 2 and 5 are not members' rows: they may read anything.
    const NeighbourLists whole = lists_of({{5, 2}, {4, 1, 3}, {0}, {}, {3, 1}, {2}});
    const NeighbourLists part = subset.restrict(whole);
    ASSERT_EQ(part.point_count(), 3u);
    EXPECT_EQ(part.offsets, (std::vector<std::int32_t>{0, 3, 3, 5}));
    EXPECT_EQ(part.indices, (std::vector<std::int32_t>{2, 0, 1, 1, 0}));
}

TEST(PointSubset, RefusesARowThatReadsOutsideTheSubset) {
    const PointSubset subset({1, 0, 1});
    EXPECT_THROW(subset.restrict(lists_of({{2}, {}, {1}})), std::logic_error);
    EXPECT_THROW(subset.restrict(lists_of({{2}, {}})), std::logic_error) << "wrong point count";
}

TEST(PointSubset, AnEmptySubsetHasNoRows) {
    const PointSubset subset({0, 0});
    EXPECT_EQ(subset.size(), 0u);
    EXPECT_EQ(subset.restrict(lists_of({{1}, {0}})).point_count(), 0u);
}

}  // namespace
}  // namespace lidar_refine
