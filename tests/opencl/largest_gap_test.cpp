// kernels/largest_gap.clh (the largest angular gap of the boundary kernel and the feature
// detector, found by buckets) against the sort-and-scan it replaces, computed here in float from
// the same angles: equal bit for bit on random sets of every size the boundary kernel keeps and
// on the sets that stress buckets (one angle, duplicates, equal angles, ties of a regular fan,
// clusters, ranges too small for a finite bucket scale, the extremes of (-pi, pi]).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "kernels/shared_types.h"
#include "opencl/runtime/kernel_args.hpp"
#include "opencl/runtime/session.hpp"
#include "support/float_bits.hpp"
#include "support/opencl_fixtures.hpp"

namespace lidar_refine {
namespace {

constexpr float kTwoPi = 6.28318530717958647692f;
constexpr float kPi = 3.14159265358979323846f;

// The scan the kernel did before: sort, the wrap gap, then every consecutive difference.
float sorted_largest_gap(std::vector<float> angles) {
    std::sort(angles.begin(), angles.end());
    float gap = angles.front() + kTwoPi - angles.back();
    for (std::size_t m = 1; m < angles.size(); ++m) gap = std::max(gap, angles[m] - angles[m - 1]);
    return gap;
}

using testing::bits_of;

// Each set is one work-item: its angles copied into private memory, as the boundary kernel holds
// them, with their extremes.
const char* const kGapKernel =
    "__kernel void gaps(__global const float* angles, __global const int* offsets, const int "
    "count, __global float* out) {\n"
    "    const int s = get_global_id(0);\n"
    "    if (s >= count) return;\n"
    "    float set[LR_BOUNDARY_SORT_CAP];\n"
    "    float lowest = INFINITY, highest = -INFINITY;\n"
    "    const int n = offsets[s + 1] - offsets[s];\n"
    "    for (int m = 0; m < n; ++m) {\n"
    "        set[m] = angles[offsets[s] + m];\n"
    "        lowest = fmin(lowest, set[m]);\n"
    "        highest = fmax(highest, set[m]);\n"
    "    }\n"
    "    float bucket_min[LR_BOUNDARY_SORT_CAP], bucket_max[LR_BOUNDARY_SORT_CAP];\n"
    "    out[s] = largest_gap_of(set, n, lowest, highest, bucket_min, bucket_max);\n"
    "}\n";

std::vector<float> device_gaps(const std::vector<std::vector<float>>& sets) {
    opencl::Session session{OpenClOptions{}};
    const opencl::KernelHandle kernel =
        testing::build_snippet_kernel(session, "largest_gap.clh", kGapKernel, "gaps");
    std::vector<float> flat;
    std::vector<std::int32_t> offsets{0};
    for (const auto& set : sets) {
        flat.insert(flat.end(), set.begin(), set.end());
        offsets.push_back(static_cast<std::int32_t>(flat.size()));
    }
    opencl::Buffer<float> angles(session.context()), out(session.context());
    opencl::Buffer<std::int32_t> starts(session.context());
    angles.upload(session.queue(), flat);
    starts.upload(session.queue(), offsets);
    out.resize(session.queue(), sets.size());
    opencl::KernelArgs(kernel.get())
        .buffer(angles)
        .buffer(starts)
        .value(static_cast<std::int32_t>(sets.size()))
        .buffer(out);
    session.enqueue(kernel.get(), sets.size());
    std::vector<float> result = out.download(session.queue());
    result.resize(sets.size());
    return result;
}

std::vector<std::vector<float>> hard_sets() {
    std::vector<std::vector<float>> sets;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> circle(-kPi, kPi);
    for (int n = 2; n <= LR_BOUNDARY_SORT_CAP; ++n) {
        for (int round = 0; round < 40; ++round) {
            std::vector<float> set(static_cast<std::size_t>(n));
            for (float& a : set) a = circle(rng);
            sets.push_back(set);
        }
        // A half-plane (the boundary case), a narrow cluster, and duplicates of a few values.
        std::uniform_real_distribution<float> half(-0.5f * kPi, 0.5f * kPi);
        std::uniform_real_distribution<float> cluster(1.0f, 1.0001f);
        std::vector<float> a(static_cast<std::size_t>(n)), b(a), c(a);
        for (int m = 0; m < n; ++m) {
            a[m] = half(rng);
            b[m] = cluster(rng);
            c[m] = static_cast<float>(m % 3) * 0.7f - 1.0f;
        }
        sets.push_back(a);
        sets.push_back(b);
        sets.push_back(c);
        // A regular fan: every gap ties with the others in exact arithmetic.
        std::vector<float> fan(static_cast<std::size_t>(n));
        for (int m = 0; m < n; ++m)
            fan[m] = -kPi + kTwoPi * static_cast<float>(m) / static_cast<float>(n);
        sets.push_back(fan);
        // All equal, and a range so small that count / range overflows a float.
        sets.push_back(std::vector<float>(static_cast<std::size_t>(n), 0.25f));
        std::vector<float> tiny(static_cast<std::size_t>(n), 0.0f);
        for (int m = 0; m < n; m += 2) tiny[m] = 1e-40f * static_cast<float>(m);
        sets.push_back(tiny);
    }
    // The extremes of the range and neighbours of zero.
    sets.push_back({kPi, -kPi + 1e-6f, 0.0f});
    sets.push_back({kPi, std::nextafter(kPi, 0.0f)});
    sets.push_back({0.5f});
    sets.push_back({-0.0f, 0.0f, 1e-45f, -1e-45f});
    return sets;
}

TEST(LargestGap, BucketsGiveTheSortedScansGapBitForBit) {
    const std::vector<std::vector<float>> sets = hard_sets();
    const std::vector<float> device = device_gaps(sets);
    ASSERT_EQ(device.size(), sets.size());
    std::size_t mismatches = 0;
    for (std::size_t s = 0; s < sets.size(); ++s) {
        const float expected = sorted_largest_gap(sets[s]);
        if (bits_of(device[s]) != bits_of(expected)) {
            if (++mismatches <= 5) {
                ADD_FAILURE() << "set " << s << " of " << sets[s].size() << " angles: buckets "
                              << device[s] << ", sorted " << expected;
            }
        }
    }
    EXPECT_EQ(mismatches, 0u) << "of " << sets.size() << " sets";
}

}  // namespace
}  // namespace lidar_refine
