// The kernels' eight-lane helpers against the scalar code they stand for, on the device.
// kernels/common.clh: lr_atan2_8 (eight angles a call, as the boundary kernel and the feature
// detector compute a neighbourhood's) against lr_atan2 one pair at a time: equal bit for bit on
// random pairs of every magnitude and on the pairs that take each branch and edge (both zeros of
// either sign, the axes, the diagonals where the octant test ties, subnormals, the largest
// floats), in every lane. kernels/colour_pass.clh: near_mask (which of eight slots the
// up-sampling scans must test) against the scalar distance test of each slot, at radii that put a
// slot exactly on the sphere and one float inside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "opencl/runtime/kernel_args.hpp"
#include "opencl/runtime/session.hpp"
#include "support/float_bits.hpp"
#include "support/opencl_fixtures.hpp"

namespace lidar_refine {
namespace {

using testing::bits_of;

// Work-item g computes lanes 8g .. 8g + 7 both ways.
const char* const kAnglesKernel =
    "__kernel void angles(__global const float* ys, __global const float* xs, const int groups, "
    "__global float* lanes, __global float* scalars) {\n"
    "    const int g = get_global_id(0);\n"
    "    if (g >= groups) return;\n"
    "    vstore8(lr_atan2_8(vload8(g, ys), vload8(g, xs)), g, lanes);\n"
    "    for (int k = 8 * g; k < 8 * g + 8; ++k) scalars[k] = lr_atan2(ys[k], xs[k]);\n"
    "}\n";

struct Pairs {
    std::vector<float> y, x;
    void add(float yv, float xv) {
        y.push_back(yv);
        x.push_back(xv);
    }
};

Pairs hard_pairs() {
    Pairs pairs;
    const float big = std::numeric_limits<float>::max();
    const float sub = std::numeric_limits<float>::denorm_min();
    const std::vector<float> edges{0.0f,  -0.0f, 1.0f, -1.0f,  0.5f,    -0.5f, 3.0f,
                                   -3.0f, sub,   -sub, 1e-38f, -1e-38f, big,   -big};
    for (const float y : edges) {
        for (const float x : edges) pairs.add(y, x);
    }
    // Each edge value against every lane position: a lane must not see its neighbours.
    for (std::size_t shift = 0; shift < 8; ++shift) {
        for (std::size_t k = 0; k < 8; ++k) pairs.add(k == shift ? 0.0f : 1.0f, 0.0f);
    }
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::uniform_int_distribution<int> exponent(-40, 38);
    for (int round = 0; round < 20000; ++round) {
        const float y = std::ldexp(unit(rng), exponent(rng));
        const float x = std::ldexp(unit(rng), exponent(rng));
        pairs.add(y, x);
        pairs.add(unit(rng), unit(rng));
        // Near the diagonal, where |y| > |x| flips.
        const float d = unit(rng);
        pairs.add(d, std::nextafter(d, round % 2 == 0 ? 2.0f : -2.0f));
    }
    while (pairs.y.size() % 8 != 0) pairs.add(1.0f, 1.0f);
    return pairs;
}

TEST(Atan2Lanes, EightAtOnceGiveTheScalarAnglesBitForBit) {
    const Pairs pairs = hard_pairs();
    const std::size_t n = pairs.y.size();
    opencl::Session session{OpenClOptions{}};
    const opencl::KernelHandle kernel =
        testing::build_snippet_kernel(session, "common.clh", kAnglesKernel, "angles");
    ASSERT_NE(kernel.get(), nullptr);
    opencl::Buffer<float> ys(session.context()), xs(session.context());
    opencl::Buffer<float> lanes(session.context()), scalars(session.context());
    ys.upload(session.queue(), pairs.y);
    xs.upload(session.queue(), pairs.x);
    lanes.resize(session.queue(), n);
    scalars.resize(session.queue(), n);
    opencl::KernelArgs(kernel.get())
        .buffer(ys)
        .buffer(xs)
        .value(static_cast<std::int32_t>(n / 8))
        .buffer(lanes)
        .buffer(scalars);
    session.enqueue(kernel.get(), n / 8);
    const std::vector<float> vector_angles = lanes.download(session.queue());
    const std::vector<float> scalar_angles = scalars.download(session.queue());
    std::size_t mismatches = 0;
    for (std::size_t k = 0; k < n; ++k) {
        if (bits_of(vector_angles[k]) == bits_of(scalar_angles[k])) continue;
        if (++mismatches <= 5) {
            ADD_FAILURE() << "atan2(" << pairs.y[k] << ", " << pairs.x[k] << "): lanes "
                          << vector_angles[k] << ", scalar " << scalar_angles[k];
        }
    }
    EXPECT_EQ(mismatches, 0u) << "of " << n << " pairs";
    // The scalar answers are angles: within (-pi, pi], and 0 for (0, 0).
    EXPECT_EQ(bits_of(scalar_angles[0]), bits_of(0.0f));
    for (std::size_t k = 0; k < n; ++k) {
        ASSERT_TRUE(scalar_angles[k] >= -3.1415927f && scalar_angles[k] <= 3.1415927f) << k;
    }
}

// Work-item q measures query q against every slot, one run of eight at a time, both ways; with
// `boundary` it first writes the scalar squared distance of slot q % count (the host then asks
// at exactly that radius).
const char* const kMaskKernel =
    "__kernel void masks(__global float* pos, const int stride, const int count,\n"
    "                    __global const float* corner, __global const float* queries,\n"
    "                    const int query_count, __global uint* lanes, __global uint* scalars,\n"
    "                    __global float* boundary) {\n"
    "    const int q = get_global_id(0);\n"
    "    if (q >= query_count) return;\n"
    "    Grid g;\n"
    "    g.pos = pos;\n"
    "    g.stride = stride;\n"
    "    g.corner = vload4(0, corner);\n"
    "    const float3 at = vload3(0, queries + 4 * q);\n"
    "    const float r_sq = queries[4 * q + 3];\n"
    "    boundary[q] = distance_sq(slot_position(&g, q % count), at);\n"
    "    const int runs = (count + 7) / 8;\n"
    "    for (int run = 0; run < runs; ++run) {\n"
    "        const int s = 8 * run, n = min(8, count - s);\n"
    "        lanes[q * runs + run] = near_mask(&g, s, n, at, r_sq);\n"
    "        uint m = 0;\n"
    "        for (int k = 0; k < n; ++k)\n"
    "            if (distance_sq(slot_position(&g, s + k), at) <= r_sq) m |= 1u << k;\n"
    "        scalars[q * runs + run] = m;\n"
    "    }\n"
    "}\n";

struct MaskRun {
    std::vector<std::uint32_t> lanes, scalars;
    std::vector<float> boundary;
};

MaskRun run_masks(opencl::Session& session, cl_kernel kernel, const std::vector<float>& fields,
                  int stride, int count, const std::vector<float>& corner,
                  const std::vector<float>& queries) {
    const int query_count = static_cast<int>(queries.size() / 4);
    const int runs = (count + 7) / 8;
    opencl::Buffer<float> pos(session.context()), corner_buffer(session.context()),
        query_buffer(session.context()), boundary(session.context());
    opencl::Buffer<std::uint32_t> lanes(session.context()), scalars(session.context());
    pos.upload(session.queue(), fields);
    corner_buffer.upload(session.queue(), corner);
    query_buffer.upload(session.queue(), queries);
    lanes.resize(session.queue(), static_cast<std::size_t>(query_count * runs));
    scalars.resize(session.queue(), static_cast<std::size_t>(query_count * runs));
    boundary.resize(session.queue(), static_cast<std::size_t>(query_count));
    opencl::KernelArgs(kernel)
        .buffer(pos)
        .value(static_cast<std::int32_t>(stride))
        .value(static_cast<std::int32_t>(count))
        .buffer(corner_buffer)
        .buffer(query_buffer)
        .value(static_cast<std::int32_t>(query_count))
        .buffer(lanes)
        .buffer(scalars)
        .buffer(boundary);
    session.enqueue(kernel, static_cast<std::size_t>(query_count));
    MaskRun out{lanes.download(session.queue()), scalars.download(session.queue()),
                boundary.download(session.queue())};
    out.lanes.resize(static_cast<std::size_t>(query_count * runs));
    out.scalars.resize(out.lanes.size());
    out.boundary.resize(static_cast<std::size_t>(query_count));
    return out;
}

TEST(NearMask, SetsABitExactlyWhereTheScalarTestPasses) {
    // 203 slots (a short last run) a few metres around a corner far from the origin, as hi/lo
    // pairs; one slot not a number.
    const int count = 203, stride = 211;
    const double corner_x = 85123.37, corner_y = 443210.81;
    std::vector<float> fields(6 * stride, 0.0f);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> local(-0.5, 4.5), height(-1.0, 1.0);
    for (int s = 0; s < count; ++s) {
        const double xyz[3] = {corner_x + local(rng), corner_y + local(rng), height(rng)};
        for (int c = 0; c < 3; ++c) {
            const float hi = static_cast<float>(xyz[c]);
            fields[c * stride + s] = hi;
            fields[(c + 3) * stride + s] = static_cast<float>(xyz[c] - static_cast<double>(hi));
        }
    }
    fields[17] = std::nanf("");
    const float cx = static_cast<float>(corner_x), cy = static_cast<float>(corner_y);
    const std::vector<float> corner{cx, static_cast<float>(corner_x - cx), cy,
                                    static_cast<float>(corner_y - cy)};
    std::vector<float> queries;
    std::uniform_real_distribution<float> at(0.0f, 4.0f), radius(0.2f, 2.5f);
    for (int q = 0; q < 400; ++q) {
        const float r = radius(rng);
        queries.insert(queries.end(), {at(rng), at(rng), 0.5f * at(rng) - 1.0f, r * r});
    }

    opencl::Session session{OpenClOptions{}};
    const opencl::KernelHandle kernel =
        testing::build_snippet_kernel(session, "colour_pass.clh", kMaskKernel, "masks",
                                      "-DLR_MAX_NEIGHBOURS=64 -DLR_MAX_TRIED=16");
    ASSERT_NE(kernel.get(), nullptr);
    const MaskRun first = run_masks(session, kernel.get(), fields, stride, count, corner, queries);
    // Again at radii through one slot exactly and one float inside it.
    std::vector<float> edges = queries;
    for (std::size_t q = 0; q < edges.size() / 4; ++q) {
        const float d = first.boundary[q];
        edges[4 * q + 3] = q % 2 == 0 || !std::isfinite(d) ? d : std::nextafter(d, 0.0f);
    }
    const int runs = (count + 7) / 8;
    std::size_t hits = 0;
    for (const MaskRun& r :
         {first, run_masks(session, kernel.get(), fields, stride, count, corner, edges)}) {
        std::size_t mismatches = 0;
        for (std::size_t m = 0; m < r.lanes.size(); ++m) {
            const bool full = static_cast<int>(m % runs) < runs - 1;
            const std::uint32_t want = full ? r.scalars[m] : r.lanes[m] | r.scalars[m];
            hits += static_cast<std::size_t>(__builtin_popcount(r.scalars[m]));
            // A full run's mask is the scalar test's; a short run's holds every slot.
            if (r.lanes[m] != want || (!full && r.lanes[m] != 0x7u)) ++mismatches;
        }
        EXPECT_EQ(mismatches, 0u) << "of " << r.lanes.size() << " runs";
    }
    EXPECT_GT(hits, 5000u);
}

}  // namespace
}  // namespace lidar_refine
