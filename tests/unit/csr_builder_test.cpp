// The CSR builders that skip build_rows' per-point calls and copies (neighbours/
// csr_builder.hpp) give build_rows' lists: rows for some points only, rows of known lengths.

#include "neighbours/csr_builder.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

TEST(BuildMemberRows, EqualsBuildRowsWithEmptyRowsForTheOthers) {
    const std::size_t n = 5000;
    std::vector<std::uint32_t> members;
    for (std::uint32_t i = 3; i < n; i += 7) members.push_back(i);
    members.push_back(static_cast<std::uint32_t>(n - 1));
    const auto row = [](std::size_t i, std::vector<std::int32_t>& out) {
        for (std::size_t m = 0; m < i % 5; ++m) out.push_back(static_cast<std::int32_t>(i + m));
    };
    std::vector<std::uint8_t> is_member(n, 0);
    for (const std::uint32_t m : members) is_member[m] = 1;
    const NeighbourLists expected =
        build_rows(n, [&](std::size_t i, std::vector<std::int32_t>& out) {
            if (is_member[i] != 0) row(i, out);
        });
    const NeighbourLists got = build_member_rows(n, members, row);
    EXPECT_EQ(got.offsets, expected.offsets);
    EXPECT_EQ(got.indices, expected.indices);
    EXPECT_GT(got.indices.size(), 0u);

    const NeighbourLists none = build_member_rows(n, {}, row);
    EXPECT_EQ(none.offsets, std::vector<std::int32_t>(n + 1, 0));
    EXPECT_TRUE(none.indices.empty());
}

TEST(BuildMemberRows, RejectsMembersOutOfOrderOrRange) {
    const auto row = [](std::size_t, std::vector<std::int32_t>&) {};
    EXPECT_THROW(build_member_rows(10, {4, 2}, row), InvalidParameter);
    EXPECT_THROW(build_member_rows(10, {4, 4}, row), InvalidParameter);
    EXPECT_THROW(build_member_rows(10, {10}, row), InvalidParameter);
}

TEST(BuildSizedRows, EqualsBuildRowsOfTheSameRows) {
    const std::size_t n = 7000;
    const auto row = [](std::size_t i, std::vector<std::int32_t>& out) {
        for (std::size_t m = 0; m < (i * 7) % 13; ++m)
            out.push_back(static_cast<std::int32_t>(i ^ m));
    };
    const NeighbourLists expected = build_rows(n, row);
    std::vector<std::int32_t> lengths(n);
    for (std::size_t i = 0; i < n; ++i) lengths[i] = static_cast<std::int32_t>(expected.count(i));
    const NeighbourLists got = build_sized_rows(lengths, [&](std::size_t i, std::int32_t* out) {
        std::vector<std::int32_t> ids;
        row(i, ids);
        for (const std::int32_t id : ids) *out++ = id;
    });
    EXPECT_EQ(got.offsets, expected.offsets);
    EXPECT_EQ(got.indices, expected.indices);
    EXPECT_GT(got.indices.size(), 0u);

    const NeighbourLists empty = build_sized_rows({}, [](std::size_t, std::int32_t*) {});
    EXPECT_EQ(empty.offsets, std::vector<std::int32_t>{0});
    EXPECT_TRUE(empty.indices.empty());
}

}  // namespace
}  // namespace lidar_refine
