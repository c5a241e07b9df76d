#pragma once
// The check every search structure's test makes against the k-d tree: the same neighbours, the
// same squared distances bit for bit, in the same (distance, index) order.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "neighbours/neighbours.hpp"

namespace lidar_refine::testing {

inline void expect_same_neighbours(const std::vector<Neighbour>& got,
                                   const std::vector<Neighbour>& want, const std::string& what) {
    ASSERT_EQ(got.size(), want.size()) << what;
    for (std::size_t k = 0; k < got.size(); ++k) {
        EXPECT_EQ(got[k].index, want[k].index) << what << ", neighbour " << k;
        EXPECT_EQ(got[k].distance_sq, want[k].distance_sq) << what << ", neighbour " << k;
    }
}

}  // namespace lidar_refine::testing
