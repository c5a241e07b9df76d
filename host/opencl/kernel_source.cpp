#include "opencl/kernel_source.hpp"

#include <cstdlib>
#include <fstream>
#include <regex>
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

void expand(const std::string& file, int depth, std::set<std::string>& included, std::string& out) {
    if (depth > kMaxIncludeDepth) {
        throw Error("opencl: includes nested deeper than " + std::to_string(kMaxIncludeDepth) +
                    " at '" + file + "'");
    }
    static const std::regex include_line(R"re(^\s*#\s*include\s*"([^"]+)".*$)re");
    std::istringstream lines(raw_source(file));
    std::string line;
    // Line 0 is the `#line 1` marker, so the k-th line read after it is line k of the file.
    int number = 0;
    std::smatch match;
    while (std::getline(lines, line)) {
        if (number > 0 && std::regex_match(line, match, include_line)) {
            const std::string header = match[1];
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
