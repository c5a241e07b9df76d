// Device discovery and choice: `--device`, LIDAR_REFINE_OPENCL_DEVICE, LIDAR_REFINE_REQUIRE_OPENCL.
#include "opencl/runtime/device_selection.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <string>

#include "lidar_refine/error.hpp"
#include "opencl/runtime/cl_handle.hpp"

namespace lidar_refine {
namespace opencl {
namespace {

// The ICD loader's code for "no platform installed" (cl_khr_icd); not an error for listing.
constexpr cl_int kPlatformNotFound = -1001;

std::string platform_string(cl_platform_id platform, cl_platform_info what) {
    std::size_t size = 0;
    check(clGetPlatformInfo(platform, what, 0, nullptr, &size), "clGetPlatformInfo");
    std::string text(size, '\0');
    check(clGetPlatformInfo(platform, what, size, text.data(), nullptr), "clGetPlatformInfo");
    while (!text.empty() && (text.back() == '\0' || text.back() == ' ')) text.pop_back();
    return text;
}

std::string device_string(cl_device_id device, cl_device_info what) {
    std::size_t size = 0;
    check(clGetDeviceInfo(device, what, 0, nullptr, &size), "clGetDeviceInfo");
    std::string text(size, '\0');
    check(clGetDeviceInfo(device, what, size, text.data(), nullptr), "clGetDeviceInfo");
    while (!text.empty() && (text.back() == '\0' || text.back() == ' ')) text.pop_back();
    return text;
}

template <class T>
T device_value(cl_device_id device, cl_device_info what) {
    T value{};
    check(clGetDeviceInfo(device, what, sizeof(T), &value, nullptr), "clGetDeviceInfo");
    return value;
}

std::string type_name(cl_device_type type) {
    if (type & CL_DEVICE_TYPE_GPU) return "GPU";
    if (type & CL_DEVICE_TYPE_CPU) return "CPU";
    if (type & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
    return "other";
}

std::vector<cl_platform_id> platforms() {
    cl_uint count = 0;
    const cl_int code = clGetPlatformIDs(0, nullptr, &count);
    if (code == kPlatformNotFound || (code == CL_SUCCESS && count == 0)) return {};
    check(code, "clGetPlatformIDs");
    std::vector<cl_platform_id> ids(count);
    check(clGetPlatformIDs(count, ids.data(), nullptr), "clGetPlatformIDs");
    return ids;
}

std::vector<cl_device_id> devices_of(cl_platform_id platform) {
    cl_uint count = 0;
    const cl_int code = clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, 0, nullptr, &count);
    if (code == CL_DEVICE_NOT_FOUND || (code == CL_SUCCESS && count == 0)) return {};
    check(code, "clGetDeviceIDs");
    std::vector<cl_device_id> ids(count);
    check(clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, count, ids.data(), nullptr),
          "clGetDeviceIDs");
    return ids;
}

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

bool is_index(const std::string& text) {
    return !text.empty() && text.size() < 10 &&
           std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
}

// The selector and where it came from, for messages.
struct Selector {
    std::string text;
    const char* source;
};

Selector effective_selector(const OpenClOptions& options) {
    if (!options.device.empty()) return {options.device, "--device"};
    const char* env = std::getenv("LIDAR_REFINE_OPENCL_DEVICE");
    if (env != nullptr && *env != '\0') return {env, "LIDAR_REFINE_OPENCL_DEVICE"};
    return {"", ""};
}

[[noreturn]] void no_match(const Selector& selector, const std::vector<DeviceEntry>& all) {
    std::ostringstream message;
    if (selector.text.empty()) {
        message << "opencl: no OpenCL device found (no OpenCL platform or device is installed; "
                   "on a machine without a GPU driver install pocl-opencl-icd)";
    } else {
        message << "opencl: no OpenCL device matches '" << selector.text << "' (from "
                << selector.source << ": a device index or part of a \"platform / device\" "
                << "name); present: ";
        if (all.empty()) message << "none";
        for (std::size_t i = 0; i < all.size(); ++i) {
            message << (i ? ", " : "") << "[" << all[i].info.index << "] "
                    << all[i].info.full_name();
        }
    }
    throw NoDeviceError(message.str());
}

}  // namespace

std::vector<DeviceEntry> enumerate_devices() {
    // PoCL 3.1 initialises its platform on the first query without a lock: two threads asking at
    // once (a batch's --jobs, each starting a backend) crash inside libpocl. One at a time.
    static std::mutex enumeration_mutex;
    const std::lock_guard<std::mutex> lock(enumeration_mutex);
    std::vector<DeviceEntry> entries;
    for (cl_platform_id platform : platforms()) {
        const std::string platform_name = platform_string(platform, CL_PLATFORM_NAME);
        for (cl_device_id device : devices_of(platform)) {
            DeviceEntry entry;
            entry.platform = platform;
            entry.device = device;
            entry.info.index = entries.size();
            entry.info.platform = platform_name;
            entry.info.name = device_string(device, CL_DEVICE_NAME);
            entry.info.type = type_name(device_value<cl_device_type>(device, CL_DEVICE_TYPE));
            entry.info.version = device_string(device, CL_DEVICE_VERSION);
            entry.info.compute_units = device_value<cl_uint>(device, CL_DEVICE_MAX_COMPUTE_UNITS);
            entry.info.global_memory_bytes =
                device_value<cl_ulong>(device, CL_DEVICE_GLOBAL_MEM_SIZE);
            entries.push_back(entry);
        }
    }
    return entries;
}

DeviceEntry find_device(const OpenClOptions& options) {
    const Selector selector = effective_selector(options);
    const std::vector<DeviceEntry> all = enumerate_devices();
    if (selector.text.empty()) {
        for (const DeviceEntry& entry : all) {
            if (entry.info.type == "GPU") return entry;
        }
        if (!all.empty()) return all.front();
        no_match(selector, all);
    }
    if (is_index(selector.text)) {
        const auto index = static_cast<std::size_t>(std::stoul(selector.text));
        if (index < all.size()) return all[index];
        no_match(selector, all);
    }
    const std::string wanted = lower(selector.text);
    for (const DeviceEntry& entry : all) {
        if (lower(entry.info.full_name()).find(wanted) != std::string::npos) return entry;
    }
    no_match(selector, all);
}

}  // namespace opencl

std::vector<OpenClDeviceInfo> list_opencl_devices() {
    std::vector<OpenClDeviceInfo> infos;
    for (const auto& entry : opencl::enumerate_devices()) infos.push_back(entry.info);
    return infos;
}

OpenClDeviceInfo select_opencl_device(const OpenClOptions& options) {
    return opencl::find_device(options).info;
}

}  // namespace lidar_refine
