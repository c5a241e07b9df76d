#pragma once
// Checked OpenCL calls and owning handles for OpenCL objects. Every OpenCL call in the engine
// goes through check(), so a failure always names the call and its error code.

#include <CL/cl.h>

#include <utility>

namespace lidar_refine::opencl {

/// Throws OpenClError(call, code) unless code is CL_SUCCESS.
void check(cl_int code, const char* call);

/// Owns one reference to an OpenCL object; releases it on destruction. Move-only.
template <class T, cl_int (*Release)(T)>
class Handle {
  public:
    Handle() = default;
    explicit Handle(T object) : object_(object) {}
    ~Handle() { reset(); }
    Handle(Handle&& other) noexcept : object_(std::exchange(other.object_, nullptr)) {}
    Handle& operator=(Handle&& other) noexcept {
        if (this != &other) {
            reset();
            object_ = std::exchange(other.object_, nullptr);
        }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;

    T get() const { return object_; }
    explicit operator bool() const { return object_ != nullptr; }

    void reset() {
        // A destructor never throws, so a failed release is ignored: nothing could recover it.
        if (object_ != nullptr) static_cast<void>(Release(object_));
        object_ = nullptr;
    }

  private:
    T object_ = nullptr;
};

using ContextHandle = Handle<cl_context, clReleaseContext>;
using QueueHandle = Handle<cl_command_queue, clReleaseCommandQueue>;
using ProgramHandle = Handle<cl_program, clReleaseProgram>;
using KernelHandle = Handle<cl_kernel, clReleaseKernel>;
using MemHandle = Handle<cl_mem, clReleaseMemObject>;

}  // namespace lidar_refine::opencl
