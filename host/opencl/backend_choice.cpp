// What every build has of lidar_refine/opencl.hpp, with or without the engine: the device
// descriptions, the "required" rule and the choice of `--backend auto`.
#include <cstdlib>
#include <sstream>
#include <string>

#include "lidar_refine/backend.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/opencl.hpp"

namespace lidar_refine {

std::string OpenClDeviceInfo::full_name() const { return platform + " / " + name; }

std::string OpenClDeviceInfo::describe() const {
    std::ostringstream line;
    line << "[" << index << "] " << full_name() << " (" << type << ", " << version << ", "
         << compute_units << " compute units, " << (global_memory_bytes >> 20) << " MiB)";
    return line.str();
}

bool opencl_required(const OpenClOptions& options) {
    if (options.require) return true;
    const char* env = std::getenv("LIDAR_REFINE_REQUIRE_OPENCL");
    return env != nullptr && std::string(env) != "" && std::string(env) != "0";
}

std::unique_ptr<Backend> make_auto_backend(const OpenClOptions& options) {
    try {
        return make_opencl_backend(options);
    } catch (const NoDeviceError& e) {
        if (opencl_required(options)) throw;
        log_warning(std::string(e.what()) + "; using the serial reference backend");
        return make_reference_backend();
    }
}

std::size_t auto_cpu_engine_minimum_points() {
    return opencl_kernel_binaries_kept() ? kAutoCpuEngineMinimumPoints
                                         : kAutoCpuEngineMinimumPointsUncached;
}

bool auto_prefers_reference(const OpenClOptions& options, std::size_t point_count) {
    if (point_count >= auto_cpu_engine_minimum_points()) return false;
    try {
        return select_opencl_device(options).type == "CPU";
    } catch (const NoDeviceError&) {
        return false;
    }
}

std::unique_ptr<Backend> make_auto_backend(const OpenClOptions& options, std::size_t point_count) {
    if (!auto_prefers_reference(options, point_count)) return make_auto_backend(options);
    log_info("backend auto: " + std::to_string(point_count) + " points, fewer than " +
             std::to_string(auto_cpu_engine_minimum_points()) +
             " on a CPU device: using the serial reference backend, which is faster there "
             "(--backend opencl runs the engine)");
    return make_reference_backend();
}

}  // namespace lidar_refine
