#include "opencl/runtime/kernel_source.hpp"

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "lidar_refine/error.hpp"

namespace lidar_refine::opencl {
namespace {

// Headers may include headers; this bounds a cycle that the include guards would not stop.
constexpr int kMaxIncludeDepth = 8;

std::string raw_source(const std::string& file) {
    if (const char* dir = std::getenv("LIDAR_REFINE_KERNEL_DIR"); dir != nullptr && *dir) {
        std::ifstream in(std::string(dir) + "/" + file, std::ios::binary);
        if (!in) {
            throw Error("opencl: kernel file '" + file +
                        "' not found in LIDAR_REFINE_KERNEL_DIR '" + dir + "'");
        }
        std::ostringstream text;
        text << "#line 1 \"" << file << "\"\n" << in.rdbuf();
        return text.str();
    }
    for (const auto& [name, text] : embedded_kernel_sources()) {
        if (name == file) return text;
    }
    throw Error("opencl: no embedded kernel source '" + file + "'");
}

// The header named by a line `#include "name"` (spaces allowed around `#`), or "" for any other
// line. A hand-written match: std::regex trips GCC 12's -Wmaybe-uninitialized under sanitizers.
std::string included_header(const std::string& line) {
    std::size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos || line[i] != '#') return {};
    i = line.find_first_not_of(" \t", i + 1);
    if (i == std::string::npos || line.compare(i, 7, "include") != 0) return {};
    i = line.find_first_not_of(" \t", i + 7);
    if (i == std::string::npos || line[i] != '"') return {};
    const std::size_t end = line.find('"', i + 1);
    if (end == std::string::npos || end == i + 1) return {};
    return line.substr(i + 1, end - i - 1);
}

void expand(const std::string& file, int depth, std::set<std::string>& included, std::string& out) {
    if (depth > kMaxIncludeDepth) {
        throw Error("opencl: includes nested deeper than " + std::to_string(kMaxIncludeDepth) +
                    " at '" + file + "'");
    }
    std::istringstream lines(raw_source(file));
    std::string line;
    // Line 0 is the `#line 1` marker, so the k-th line read after it is line k of the file.
    int number = 0;
    while (std::getline(lines, line)) {
        const std::string header = number > 0 ? included_header(line) : std::string();
        if (!header.empty()) {
            if (included.insert(header).second) expand(header, depth + 1, included, out);
            out += "#line " + std::to_string(number + 1) + " \"" + file + "\"\n";
        } else {
            out += line;
            out += '\n';
        }
        ++number;
    }
}

}  // namespace

std::string kernel_source(const std::string& file) {
    std::set<std::string> included;
    std::string out;
    expand(file, 0, included, out);
    return out;
}

}  // namespace lidar_refine::opencl
