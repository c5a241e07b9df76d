#pragma once
// Stage tests that hold for every backend: TEST_P over the reference and, in builds with the
// engine, the OpenCL backend (a missing device fails the opencl instances; it never skips them).
//
//   class NormalSmoothingTest : public testing::BackendTest {};
//   TEST_P(NormalSmoothingTest, ...) { smooth_normals(cloud, params, backend()); }
//   INSTANTIATE_BACKEND_TESTS(NormalSmoothingTest);
//
// Instances are named Backends/Suite.Test/reference and .../opencl; the sanitizer leg leaves
// out every test whose name says opencl (PoCL is unreliable under ASan).

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "lidar_refine/backend.hpp"

namespace lidar_refine::testing {

enum class BackendKind { kReference, kOpenCl };

/// The backends of this build: the reference, then OpenCL when the engine is built.
std::vector<BackendKind> backend_kinds();

/// Prints the kind as its name in test messages.
void PrintTo(BackendKind kind, std::ostream* out);

/// "reference" or "opencl", the instance name.
std::string backend_kind_name(const ::testing::TestParamInfo<BackendKind>& info);

/// The backend of `kind`: a fresh reference backend kept in `owned`, or the process's OpenCL one.
Backend& backend_of(BackendKind kind, std::unique_ptr<Backend>& owned);

class BackendTest : public ::testing::TestWithParam<BackendKind> {
  protected:
    /// The backend of this instance: a fresh reference backend, or the process's OpenCL one.
    Backend& backend();
    bool is_reference() const { return GetParam() == BackendKind::kReference; }
    /// A tolerance stated for double arithmetic (`reference`), widened to 1e-6 (metres, or of a
    /// unit vector's length) for the float32 kernels.
    double tolerance(double reference) const {
        return is_reference() ? reference : std::max(reference, 1e-6);
    }

  private:
    std::unique_ptr<Backend> reference_;
};

}  // namespace lidar_refine::testing

#define INSTANTIATE_BACKEND_TESTS(suite)                                                    \
    INSTANTIATE_TEST_SUITE_P(Backends, suite,                                               \
                             ::testing::ValuesIn(::lidar_refine::testing::backend_kinds()), \
                             ::lidar_refine::testing::backend_kind_name)
