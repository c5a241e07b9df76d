#pragma once
/// @file opencl.hpp
/// The OpenCL engine (algorithm.md section 4): device discovery and choice, and the factory of the
/// OpenCL backend. The kernels are embedded in the library at build time and built lazily, once
/// per (kernel, build options, device) in a process.
///
/// CLI wiring (host/cli):
/// - `lidar-refine devices` prints list_opencl_devices(), one line per device:
///   `[index] platform / device (type, OpenCL version, compute units, global memory)`.
/// - `--device TEXT` sets OpenClOptions::device (see there for what TEXT may be).
/// - `--backend opencl` calls make_opencl_backend(), which throws NoDeviceError when nothing
///   matches; `--backend serial` uses the serial reference; `--backend auto` (the default) calls
///   make_auto_backend(): OpenCL when a device exists, otherwise the serial reference with one
///   warning line, or NoDeviceError when OpenCL is required.
///
/// Environment:
/// - `LIDAR_REFINE_OPENCL_DEVICE`: the device selector when OpenClOptions::device is empty.
/// - `LIDAR_REFINE_REQUIRE_OPENCL=1`: a missing device is an error everywhere, also for `auto`
///   (CI sets it so that the OpenCL tests can never pass by falling back or skipping).
/// - `LIDAR_REFINE_KERNEL_DIR`: during development, read kernels/*.cl from this folder instead
///   of the embedded copies.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lidar_refine {

class Backend;

/// How the OpenCL backend picks its device and launches its kernels.
struct OpenClOptions {
    /// Device selector. Empty = `LIDAR_REFINE_OPENCL_DEVICE`, and when that is unset too, the
    /// first GPU, else the first device of any kind. A number selects the device of that index
    /// in list_opencl_devices(); any other text selects the first device whose
    /// "platform / device" name contains it (case-insensitive), e.g. "pocl", "nvidia", "A100".
    std::string device;
    /// Work-group size of every kernel launch, work-items. Default 0 = the engine's choice (64).
    /// Results never depend on it (one work-item per point, no cross-item reductions). Must not
    /// exceed the device's limit (InvalidParameter when the backend is made) nor a kernel's
    /// (InvalidParameter when the kernel is first used).
    std::size_t work_group_size = 0;
    /// Treat a missing device as an error in make_auto_backend() (also set by the environment
    /// variable `LIDAR_REFINE_REQUIRE_OPENCL=1`). Default false.
    bool require = false;
};

/// One OpenCL device as reported by its platform.
struct OpenClDeviceInfo {
    std::size_t index = 0;  ///< position in list_opencl_devices(), what `--device N` takes
    std::string platform;   ///< platform name, e.g. "Portable Computing Language"
    std::string name;       ///< device name, e.g. "pthread-skylake-avx512-AMD EPYC"
    std::string type;       ///< "GPU", "CPU", "accelerator" or "other"
    std::string version;    ///< CL_DEVICE_VERSION, e.g. "OpenCL 3.0 PoCL ..."
    std::uint32_t compute_units = 0;
    std::uint64_t global_memory_bytes = 0;

    /// "platform / device", the text a `--device` selector is matched against.
    std::string full_name() const;
    /// One line for `lidar-refine devices`.
    std::string describe() const;
};

/// Every OpenCL device of every platform, in platform then device order. Empty (no throw) when
/// no OpenCL platform is installed. Throws OpenClError when a platform query itself fails.
std::vector<OpenClDeviceInfo> list_opencl_devices();

/// The device `options` selects (see OpenClOptions::device). Throws NoDeviceError naming the
/// selector and the devices that were looked through.
OpenClDeviceInfo select_opencl_device(const OpenClOptions& options);

/// Whether OpenCL is required: `options.require` or `LIDAR_REFINE_REQUIRE_OPENCL` set to a value
/// other than "" and "0".
bool opencl_required(const OpenClOptions& options);

/// The OpenCL backend on the selected device: its own in-order command queue and buffers, on a
/// context (with its program cache) that every backend on that device in the process shares, so
/// a second backend builds no kernel again. One backend object serves one thread at a time.
/// Throws NoDeviceError when no device matches, InvalidParameter for a work-group size above
/// the device's limit, OpenClError when the device cannot be opened.
///
/// Differs from the serial reference: computes in float32 on the local frame (algorithm.md D1), so
/// results agree with the reference within the tolerances of
/// tests/opencl/opencl_equivalence_test.cpp, and are byte-identical across runs, PoCL thread counts
/// and work-group sizes.
std::unique_ptr<Backend> make_opencl_backend(const OpenClOptions& options);

/// `--backend auto`: the OpenCL backend when a device matches; otherwise, unless OpenCL is
/// required (then NoDeviceError), the serial reference and one warning through log_warning()
/// saying why.
std::unique_ptr<Backend> make_auto_backend(const OpenClOptions& options);

/// Below this many points `--backend auto` runs the serial reference when the selected device is
/// a CPU and the engine keeps its kernel binaries between runs: the engine's start-up on PoCL
/// (context, kernels from the stored binaries: about 0.1 s) costs more than its passes save. The
/// default refine meets the reference at about 12k points and gains 1.25x at 20k and 1.4x at
/// 30k; the smoothing step alone ties at 20k-30k (docs/performance.md, "Where `auto` switches,
/// after this round").
/// Not applied to GPUs, where no crossover has been measured.
constexpr std::size_t kAutoCpuEngineMinimumPoints = 20000;
/// The same where the engine keeps no kernel binaries (opencl_kernel_binaries_kept() false): each
/// start then builds every program from source, 0.5 s more, and the default refine meets the
/// reference at about 60k points.
constexpr std::size_t kAutoCpuEngineMinimumPointsUncached = 60000;

/// Whether the engine keeps its kernel binaries between runs: the environment names a folder for
/// them (LIDAR_REFINE_KERNEL_CACHE, XDG_CACHE_HOME or HOME; README, "Backends"). False in a build
/// without the engine.
bool opencl_kernel_binaries_kept();

/// The threshold `--backend auto` applies on a CPU device now: kAutoCpuEngineMinimumPoints, or
/// kAutoCpuEngineMinimumPointsUncached where no kernel binaries are kept.
std::size_t auto_cpu_engine_minimum_points();

/// Whether `--backend auto` runs the serial reference for a cloud of `point_count` points although
/// a device exists: the selected device is a CPU (checked without starting it) and the cloud has
/// fewer than auto_cpu_engine_minimum_points() points. False when no device matches.
bool auto_prefers_reference(const OpenClOptions& options, std::size_t point_count);

/// make_auto_backend() for a cloud of `point_count` points: the serial reference where
/// auto_prefers_reference() (with one log_info() line saying why), otherwise as above.
std::unique_ptr<Backend> make_auto_backend(const OpenClOptions& options, std::size_t point_count);

}  // namespace lidar_refine
