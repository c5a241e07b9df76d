#pragma once
// A float's bit pattern, for tests that hold kernels to another computation's floats bit for bit
// (a comparison of values would let -0 equal 0 and never let NaN equal itself).

#include <cstdint>
#include <cstring>

namespace lidar_refine::testing {

inline std::uint32_t bits_of(float v) {
    std::uint32_t b = 0;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

}  // namespace lidar_refine::testing
