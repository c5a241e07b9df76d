#include "support/backend_params.hpp"

#if LIDAR_REFINE_WITH_OPENCL
#include "support/opencl_fixtures.hpp"
#endif

namespace lidar_refine::testing {

std::vector<BackendKind> backend_kinds() {
    std::vector<BackendKind> kinds{BackendKind::kReference};
    if (LIDAR_REFINE_WITH_OPENCL) kinds.push_back(BackendKind::kOpenCl);
    return kinds;
}

void PrintTo(BackendKind kind, std::ostream* out) {
    *out << (kind == BackendKind::kReference ? "reference" : "opencl");
}

std::string backend_kind_name(const ::testing::TestParamInfo<BackendKind>& info) {
    return info.param == BackendKind::kReference ? "reference" : "opencl";
}

Backend& backend_of(BackendKind kind, std::unique_ptr<Backend>& owned) {
#if LIDAR_REFINE_WITH_OPENCL
    if (kind == BackendKind::kOpenCl) return shared_opencl_backend();
#endif
    if (!owned) owned = make_reference_backend();
    return *owned;
}

Backend& BackendTest::backend() { return backend_of(GetParam(), reference_); }

}  // namespace lidar_refine::testing
