#include "opencl/runtime/device_context.hpp"

#include <vector>

#include "lidar_refine/error.hpp"
#include "opencl/runtime/kernel_source.hpp"

namespace lidar_refine::opencl {
namespace {

// OpenCL C 1.2 everywhere, so a kernel that builds on PoCL builds on any GPU's compiler. No
// fast-math: the equivalence tolerances assume IEEE float32 arithmetic.
constexpr const char* kBaseOptions = "-cl-std=CL1.2";

std::string build_log(cl_program program, cl_device_id device) {
    std::size_t size = 0;
    if (clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size) !=
        CL_SUCCESS) {
        return "(the build log could not be read)";
    }
    std::string log(size, '\0');
    check(clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr),
          "clGetProgramBuildInfo");
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

std::string all_options_of(const std::string& options) {
    return options.empty() ? std::string(kBaseOptions) : std::string(kBaseOptions) + " " + options;
}

std::string device_string(cl_device_id device, cl_device_info what) {
    std::size_t size = 0;
    if (clGetDeviceInfo(device, what, 0, nullptr, &size) != CL_SUCCESS || size == 0) return {};
    std::string text(size, '\0');
    if (clGetDeviceInfo(device, what, size, text.data(), nullptr) != CL_SUCCESS) return {};
    while (!text.empty() && text.back() == '\0') text.pop_back();
    return text;
}

// Everything a binary depends on: the device and its driver, the options and the source.
std::string binary_key(const DeviceEntry& entry, const std::string& all_options,
                       const std::string& source) {
    return entry.info.platform + "\n" + entry.info.name + "\n" + entry.info.version + "\n" +
           device_string(entry.device, CL_DRIVER_VERSION) + "\n" + all_options + "\n" + source;
}

// The device's binary of a built program; empty if the driver gives none.
std::vector<unsigned char> program_binary(cl_program program) {
    std::size_t size = 0;
    if (clGetProgramInfo(program, CL_PROGRAM_BINARY_SIZES, sizeof size, &size, nullptr) !=
            CL_SUCCESS ||
        size == 0) {
        return {};
    }
    std::vector<unsigned char> binary(size);
    unsigned char* data = binary.data();
    if (clGetProgramInfo(program, CL_PROGRAM_BINARIES, sizeof data, &data, nullptr) != CL_SUCCESS) {
        return {};
    }
    return binary;
}

}  // namespace

std::shared_ptr<DeviceContext> DeviceContext::for_device(const DeviceEntry& entry) {
    static std::mutex registry_mutex;
    static std::map<cl_device_id, std::weak_ptr<DeviceContext>> registry;
    const std::lock_guard<std::mutex> lock(registry_mutex);
    std::weak_ptr<DeviceContext>& slot = registry[entry.device];
    std::shared_ptr<DeviceContext> shared = slot.lock();
    if (!shared) {
        shared = std::make_shared<DeviceContext>(entry);
        slot = shared;
    }
    return shared;
}

DeviceContext::DeviceContext(const DeviceEntry& entry)
    : entry_(entry), binaries_(ProgramBinaryCache::from_environment()) {
    const cl_context_properties properties[] = {
        CL_CONTEXT_PLATFORM, reinterpret_cast<cl_context_properties>(entry.platform), 0};
    cl_int code = CL_SUCCESS;
    context_ =
        ContextHandle(clCreateContext(properties, 1, &entry_.device, nullptr, nullptr, &code));
    check(code, "clCreateContext");
}

cl_program DeviceContext::program(const std::string& kernel, const std::string& options) {
    const std::lock_guard<std::mutex> lock(mutex_);
    auto key = std::make_pair(kernel, options);
    auto found = programs_.find(key);
    if (found != programs_.end()) return found->second.get();
    const std::string source = kernel_source(kernel + ".cl");
    const std::string cache_key = binary_key(entry_, all_options_of(options), source);
    ProgramHandle built;
    if (const auto binary = binaries_.load(cache_key)) built = build_from_binary(*binary, options);
    if (built) {
        ++binary_loads_;
    } else {
        built = build(kernel, source, options);
        binaries_.store(cache_key, program_binary(built.get()));
    }
    ++build_count_;
    return programs_.emplace(std::move(key), std::move(built)).first->second.get();
}

ProgramHandle DeviceContext::build_from_binary(const std::vector<unsigned char>& binary,
                                               const std::string& options) const {
    const unsigned char* data = binary.data();
    const std::size_t size = binary.size();
    cl_int status = CL_SUCCESS;
    cl_int code = CL_SUCCESS;
    ProgramHandle program(
        clCreateProgramWithBinary(context_.get(), 1, &entry_.device, &size, &data, &status, &code));
    if (code != CL_SUCCESS || status != CL_SUCCESS || !program) return ProgramHandle();
    const std::string all_options = all_options_of(options);
    if (clBuildProgram(program.get(), 1, &entry_.device, all_options.c_str(), nullptr, nullptr) !=
        CL_SUCCESS) {
        return ProgramHandle();  // a binary the driver no longer takes: build from source
    }
    return program;
}

ProgramHandle DeviceContext::build(const std::string& kernel, const std::string& source,
                                   const std::string& options) const {
    const char* text = source.c_str();
    const std::size_t length = source.size();
    cl_int code = CL_SUCCESS;
    ProgramHandle program(clCreateProgramWithSource(context_.get(), 1, &text, &length, &code));
    check(code, "clCreateProgramWithSource");
    const std::string all_options = all_options_of(options);
    code = clBuildProgram(program.get(), 1, &entry_.device, all_options.c_str(), nullptr, nullptr);
    if (code == CL_BUILD_PROGRAM_FAILURE || code == CL_INVALID_BUILD_OPTIONS) {
        std::string log = build_log(program.get(), entry_.device);
        if (code == CL_INVALID_BUILD_OPTIONS) log = "invalid build options '" + all_options + "'";
        throw KernelBuildError(kernel, log);
    }
    check(code, "clBuildProgram");
    return program;
}

std::size_t DeviceContext::build_count() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return build_count_;
}

std::size_t DeviceContext::binary_loads() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return binary_loads_;
}

}  // namespace lidar_refine::opencl
