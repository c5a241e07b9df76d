#pragma once
/// @file error.hpp
/// Exceptions thrown by lidar-refine. Messages start with the component and name the value,
/// e.g. "las: point count 1200 exceeds file size (expected 33600 bytes, got 1024)".

#include <stdexcept>
#include <string>

namespace lidar_refine {

/// Base of every exception the library throws.
class Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// A parameter is outside its documented range (CLI exit code 2).
class InvalidParameter : public Error {
  public:
    using Error::Error;
};

/// A file could not be read or written, or its content is malformed (CLI exit code 1).
class IoError : public Error {
  public:
    using Error::Error;
};

/// The input is well-formed but cannot be processed (NaN coordinates, empty cloud, ...).
class InputError : public Error {
  public:
    using Error::Error;
};

/// An OpenCL call failed; carries the error code and the failing call.
class OpenClError : public Error {
  public:
    OpenClError(const std::string& call, int code)
        : Error("opencl: " + call + " failed with error " + std::to_string(code)),
          call_(call),
          code_(code) {}
    const std::string& call() const { return call_; }
    int code() const { return code_; }

  private:
    std::string call_;
    int code_;
};

/// An OpenCL program failed to build; carries the build log.
class KernelBuildError : public Error {
  public:
    KernelBuildError(const std::string& kernel, const std::string& log)
        : Error("opencl: kernel '" + kernel + "' failed to build:\n" + log), log_(log) {}
    const std::string& log() const { return log_; }

  private:
    std::string log_;
};

/// No OpenCL device matched what was asked for.
class NoDeviceError : public Error {
  public:
    using Error::Error;
};

}  // namespace lidar_refine
