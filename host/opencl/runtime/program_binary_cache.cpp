#include "opencl/runtime/program_binary_cache.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

#include "io/atomic_file.hpp"

namespace lidar_refine::opencl {
namespace {

// Bump when the entry layout changes: older entries then never match.
constexpr const char* kMagic = "lidar-refine program binary 1\n";

std::string environment(const char* name) {
    const char* value = std::getenv(name);
    return value != nullptr ? std::string(value) : std::string();
}

// FNV-1a, 64 bits: a file name only (the entry holds its whole key and is compared in full).
std::string hex_hash(const std::string& text) {
    std::uint64_t hash = 14695981039346656037ull;
    for (const char c : text) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 1099511628211ull;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
    return hex;
}

// An entry: the magic line, the key's length and the binary's hash on a line each, the key, the
// binary. The hash catches a damaged binary before it reaches the driver.
std::string entry_header(const std::string& key, const std::string& binary_hash) {
    return std::string(kMagic) + std::to_string(key.size()) + "\n" + binary_hash + "\n";
}

}  // namespace

ProgramBinaryCache ProgramBinaryCache::from_environment() {
    const std::string named = environment("LIDAR_REFINE_KERNEL_CACHE");
    if (named == "off" || named == "0") return ProgramBinaryCache("");
    if (!named.empty()) return ProgramBinaryCache(named);
    const std::string xdg = environment("XDG_CACHE_HOME");
    if (!xdg.empty()) return ProgramBinaryCache(xdg + "/lidar-refine/kernels");
    const std::string home = environment("HOME");
    if (!home.empty()) return ProgramBinaryCache(home + "/.cache/lidar-refine/kernels");
    return ProgramBinaryCache("");
}

ProgramBinaryCache::ProgramBinaryCache(std::string folder) : folder_(std::move(folder)) {}

std::string ProgramBinaryCache::path_for(const std::string& key) const {
    return folder_ + "/" + hex_hash(key) + ".bin";
}

std::optional<std::vector<unsigned char>> ProgramBinaryCache::load(const std::string& key) const {
    if (!enabled()) return std::nullopt;
    std::ifstream in(path_for(key), std::ios::binary);
    if (!in) return std::nullopt;
    const std::string entry((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t key_start = entry_header(key, hex_hash(std::string())).size();
    const std::size_t binary_start = key_start + key.size();
    if (in.bad() || entry.size() <= binary_start) return std::nullopt;
    const std::string binary = entry.substr(binary_start);
    if (entry.compare(0, key_start, entry_header(key, hex_hash(binary))) != 0 ||
        entry.compare(key_start, key.size(), key) != 0) {
        return std::nullopt;
    }
    return std::vector<unsigned char>(binary.begin(), binary.end());
}

void ProgramBinaryCache::store(const std::string& key,
                               const std::vector<unsigned char>& binary) const {
    if (!enabled() || binary.empty()) return;
    std::error_code ignored;
    std::filesystem::create_directories(folder_, ignored);
    try {
        AtomicFile file(path_for(key));
        const std::string bytes(binary.begin(), binary.end());
        file.stream() << entry_header(key, hex_hash(bytes)) << key << bytes;
        file.commit();
    } catch (const std::exception&) {
        // A cache that cannot be written only costs the next run its build from source.
    }
}

}  // namespace lidar_refine::opencl
