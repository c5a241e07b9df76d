#pragma once
// Built programs kept on disk between runs, as the device's own binaries. PoCL keeps a cache of
// its own, but it finds an entry by hashing the preprocessed source: every clBuildProgram from
// source runs clang's preprocessor over opencl-c.h first, about 0.5 s of every engine start on
// this CPU (a dozen programs), cached or not. A program created from its binary skips
// that step. docs/performance.md, "Kernel binaries kept between runs", has the measurements.
//
// Where: LIDAR_REFINE_KERNEL_CACHE names the folder ("off" or "0" turns the cache off); else
// $XDG_CACHE_HOME/lidar-refine/kernels; else $HOME/.cache/lidar-refine/kernels; with none of
// them set there is no cache. An entry holds its whole key (device, driver, build options and
// the kernel's full source) and is used only when that key matches exactly, so a changed
// kernel, option or driver never runs a stale binary. Entries are written through a temporary
// and renamed, so concurrent runs read whole entries; a failure to read or write one is not an
// error (the program is built from source as without the cache).

#include <optional>
#include <string>
#include <vector>

namespace lidar_refine::opencl {

class ProgramBinaryCache {
  public:
    /// The cache the environment names (see above); disabled where it names none.
    static ProgramBinaryCache from_environment();
    /// A cache in `folder`; "" disables it.
    explicit ProgramBinaryCache(std::string folder);

    bool enabled() const { return !folder_.empty(); }
    const std::string& folder() const { return folder_; }

    /// The binary stored under exactly `key`, if there is one that reads back whole.
    std::optional<std::vector<unsigned char>> load(const std::string& key) const;
    /// Stores `binary` under `key`, replacing an older entry; does nothing when disabled or when
    /// the folder cannot be written.
    void store(const std::string& key, const std::vector<unsigned char>& binary) const;

    /// The file an entry for `key` lives in.
    std::string path_for(const std::string& key) const;

  private:
    std::string folder_;
};

}  // namespace lidar_refine::opencl
