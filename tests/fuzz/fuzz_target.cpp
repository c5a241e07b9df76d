#include "fuzz_target.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

namespace lidar_refine::fuzz {
namespace {

// The process's scratch files, removed when it exits (libFuzzer ends a timed run with exit(), so
// static destructors run): every run of tools/fuzz.sh left one file per target in the temporary
// directory before.
class ScratchFiles {
  public:
    ~ScratchFiles() {
        for (const std::string& path : paths_) std::remove(path.c_str());
    }
    void add(const std::string& path) { paths_.insert(path); }

  private:
    std::set<std::string> paths_;
};

ScratchFiles& scratch_files() {
    static ScratchFiles files;
    return files;
}

}  // namespace

std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("lidar_refine_fuzz_" + std::to_string(::getpid()) + "_" + name))
                                 .string();
    scratch_files().add(path);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path;
}

}  // namespace lidar_refine::fuzz
