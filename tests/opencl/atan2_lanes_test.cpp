// kernels/common.clh: lr_atan2_8 (eight angles a call, as the boundary kernel and the feature
// detector compute a neighbourhood's) against lr_atan2 one pair at a time, on the device: equal
// bit for bit on random pairs of every magnitude and on the pairs that take each branch and
// edge (both zeros of either sign, the axes, the diagonals where the octant test ties,
// subnormals, the largest floats), in every lane.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "opencl/runtime/kernel_args.hpp"
#include "opencl/runtime/kernel_source.hpp"
#include "opencl/runtime/session.hpp"

namespace lidar_refine {
namespace {

std::uint32_t bits_of(float v) {
    std::uint32_t b = 0;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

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
    const std::string source = opencl::kernel_source("common.clh") + kAnglesKernel;
    const opencl::ProgramHandle program = session.device().build("angles", source, "");
    cl_int code = CL_SUCCESS;
    const opencl::KernelHandle kernel(clCreateKernel(program.get(), "angles", &code));
    ASSERT_EQ(code, CL_SUCCESS);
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

}  // namespace
}  // namespace lidar_refine
