#pragma once
/// @file backend.hpp
/// The compute backend every stage runs on, as an opaque handle: the serial reference
/// (make_reference_backend, double precision, the oracle) or the OpenCL engine
/// (make_opencl_backend and make_auto_backend in opencl.hpp, float32 kernels). One backend
/// object serves one thread at a time; it may be reused for any number of clouds.

#include <memory>
#include <string>

namespace lidar_refine {

class ComputeBackend;

class Backend {
  public:
    virtual ~Backend() = default;
    Backend(const Backend&) = delete;
    Backend& operator=(const Backend&) = delete;

    /// Short name for reports: "reference", or "opencl (DEVICE)".
    virtual std::string name() const = 0;

  private:
    // The passes are an internal interface (host/pipeline/compute_backend.hpp); only it derives.
    Backend() = default;
    friend class ComputeBackend;
};

/// The serial reference backend: double precision, written from the paper's equations; per-point
/// loops run on host threads (LIDAR_REFINE_THREADS), deterministic on any thread count.
std::unique_ptr<Backend> make_reference_backend();

}  // namespace lidar_refine
