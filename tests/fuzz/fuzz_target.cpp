#include "fuzz_target.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace lidar_refine::fuzz {

std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("lidar_refine_fuzz_" + std::to_string(::getpid()) + "_" + name))
                                 .string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path;
}

}  // namespace lidar_refine::fuzz
