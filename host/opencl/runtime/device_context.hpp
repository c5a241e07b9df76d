#pragma once
// One OpenCL context per device, shared by every backend object on that device in the process,
// with the per-(kernel, options) cache of built programs (boost.compute's program_cache idea).
// Backends hold it through shared_ptr; it is released when the last of them goes.

#include <CL/cl.h>

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "opencl/runtime/cl_handle.hpp"
#include "opencl/runtime/device_selection.hpp"
#include "opencl/runtime/program_binary_cache.hpp"

namespace lidar_refine::opencl {

class DeviceContext {
  public:
    /// The shared context of `entry`'s device, created on first use.
    static std::shared_ptr<DeviceContext> for_device(const DeviceEntry& entry);

    explicit DeviceContext(const DeviceEntry& entry);
    DeviceContext(const DeviceContext&) = delete;
    DeviceContext& operator=(const DeviceContext&) = delete;

    cl_context context() const { return context_.get(); }
    cl_device_id device() const { return entry_.device; }
    const OpenClDeviceInfo& info() const { return entry_.info; }

    /// The built program of kernels/`kernel`.cl with build `options` (appended to
    /// "-cl-std=CL1.2"): built on first request, then the same program every time. Thread-safe.
    /// The first request loads the device binary an earlier run stored (ProgramBinaryCache)
    /// where there is one for exactly this source, options and driver, and stores it otherwise.
    /// Throws KernelBuildError with the build log.
    cl_program program(const std::string& kernel, const std::string& options);

    /// Builds `source` as program `kernel` without caching. Throws KernelBuildError with the
    /// build log when the compiler rejects it or the options.
    ProgramHandle build(const std::string& kernel, const std::string& source,
                        const std::string& options) const;

    /// How many programs program() has built (cache misses) so far.
    std::size_t build_count() const;
    /// How many of those came from stored binaries.
    std::size_t binary_loads() const;

  private:
    // The program of a stored binary, or a null handle when the driver refuses it.
    ProgramHandle build_from_binary(const std::vector<unsigned char>& binary,
                                    const std::string& options) const;

    DeviceEntry entry_;
    ContextHandle context_;
    ProgramBinaryCache binaries_;
    mutable std::mutex mutex_;
    std::map<std::pair<std::string, std::string>, ProgramHandle> programs_;
    std::size_t build_count_ = 0;
    std::size_t binary_loads_ = 0;
};

}  // namespace lidar_refine::opencl
