#include "opencl/runtime/cl_handle.hpp"

#include "lidar_refine/error.hpp"

namespace lidar_refine::opencl {

void check(cl_int code, const char* call) {
    if (code != CL_SUCCESS) throw OpenClError(call, code);
}

}  // namespace lidar_refine::opencl
