// The smoothing step's memory estimate (pipeline/memory_estimate.hpp): its size per point at the
// defaults against what the 1M-point tile measures, its growth with the radii, and the limit.

#include "pipeline/memory_estimate.hpp"

#include <gtest/gtest.h>

#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

RefineParams resolved(double beta, double max_memory_gb = 0.0) {
    RefineParams p;
    p.boundary.beta = beta;
    p.max_memory_gb = max_memory_gb;
    return p.resolve(0.5);
}

// At the defaults: 593 MB (serial) to 868 MB (OpenCL) peak for 1,000,004 points were measured
// (docs/performance.md); the estimate must cover that without being far above it.
TEST(MemoryEstimate, MatchesTheMeasuredPeakAtTheDefaults) {
    const double per_point = estimated_smoothing_bytes(1000000, resolved(2.0)) / 1e6;
    EXPECT_GT(per_point, 868.0);
    EXPECT_LT(per_point, 1300.0);
}

// Rows hold the points of a disc: 5x the radius, about 23x the entries (15x the bytes with
// the fixed per-point part).
TEST(MemoryEstimate, GrowsWithTheAreaOfTheNeighbourhoods) {
    const double small = estimated_smoothing_bytes(1000, resolved(2.0));
    const double large = estimated_smoothing_bytes(1000, resolved(10.0));
    EXPECT_GT(large / small, 12.0);
    EXPECT_LT(large / small, 30.0);
    EXPECT_DOUBLE_EQ(estimated_smoothing_bytes(2000, resolved(2.0)), 2.0 * small);
}

TEST(MemoryEstimate, TheLimitIsGivenOrMostOfThePhysicalMemory) {
    EXPECT_DOUBLE_EQ(memory_limit_bytes(resolved(2.0, 3.0)), 3e9);
    EXPECT_GT(memory_limit_bytes(resolved(2.0)), 1e8);
    EXPECT_NO_THROW(require_memory_within_limit(1000000, resolved(2.0, 2.0)));
    EXPECT_THROW(require_memory_within_limit(1000000, resolved(2.0, 0.5)), InputError);
}

}  // namespace
}  // namespace lidar_refine
