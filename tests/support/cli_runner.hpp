#pragma once
// Runs the lidar-refine binary as a user would and captures exit code, stdout and stderr.

#include <string>

namespace lidar_refine::testing {

struct CliResult {
    int exit_code = -1;
    std::string out;
    std::string err;
};

/// Runs `lidar-refine ARGS` (ARGS is passed to /bin/sh as is, so quote paths with spaces).
/// `env` is prepended, e.g. "LIDAR_REFINE_THREADS=1".
CliResult run_cli(const std::string& args, const std::string& env = "");

/// A fresh empty directory under the test temp dir, removed by the destructor.
class TempDir {
  public:
    explicit TempDir(const std::string& name);
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::string& path() const { return path_; }
    std::string file(const std::string& name) const { return path_ + "/" + name; }
    /// Names of the entries in the directory, sorted.
    std::string listing() const;

  private:
    std::string path_;
};

/// Whole file content; empty string if it cannot be read.
std::string read_file_bytes(const std::string& path);
bool file_exists(const std::string& path);

}  // namespace lidar_refine::testing
