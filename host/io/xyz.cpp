// XYZ / TXT reader and writer: one point per line, `x y z` or `x y z nx ny nz`.

#include <cmath>
#include <string_view>

#include "io/atomic_file.hpp"
#include "io/text_io.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"

namespace lidar_refine {
namespace {

constexpr std::size_t kMaxColumns = 6;
constexpr int kDecimals = 6;  // micrometres: far below any LiDAR accuracy

bool is_comment_or_blank(std::string_view line) {
    return line.empty() || line[0] == '#' || (line.size() >= 2 && line[0] == '/' && line[1] == '/');
}

[[noreturn]] void throw_line_error(const std::string& path, std::size_t line_number,
                                   const std::string& problem) {
    throw IoError("xyz: '" + path + "' line " + std::to_string(line_number) + ": " + problem);
}

// Parses the values of one data line; returns how many there were (at most kMaxColumns + 1,
// which is enough to report a wrong column count).
std::size_t parse_line(const std::string& path, std::size_t line_number, std::string_view line,
                       double (&values)[kMaxColumns]) {
    std::size_t count = 0;
    for_each_token(line, [&](std::string_view token) {
        if (count == kMaxColumns) {
            ++count;
            return false;
        }
        double value = 0.0;
        if (!parse_double(token, value)) {
            throw_line_error(path, line_number,
                             "value " + quote_token(token) +
                                 " is not a number (expected whitespace-separated x y z "
                                 "[nx ny nz])");
        }
        if (!std::isfinite(value)) {
            throw_line_error(path, line_number, "value " + quote_token(token) + " is not finite");
        }
        values[count++] = value;
        return true;
    });
    return count;
}

}  // namespace

PointCloud read_xyz(const std::string& path) {
    const std::string bytes = read_file_bytes(path, "xyz");
    std::vector<Eigen::Vector3d> world;
    std::vector<Eigen::Vector3d> normals;
    // Real lines hold 25-40 bytes ("84890.881 447480.461 1.962"); reserving from that estimate
    // avoids regrowing on multi-million-point tiles without over-allocating much.
    world.reserve(bytes.size() / 24);
    std::size_t columns = 0;
    std::size_t first_data_line = 0;
    std::size_t line_number = 0;
    std::size_t begin = 0;
    while (begin < bytes.size()) {
        std::size_t end = bytes.find('\n', begin);
        if (end == std::string::npos) end = bytes.size();
        ++line_number;
        const std::string_view line = trim(std::string_view(bytes).substr(begin, end - begin));
        begin = end + 1;
        if (is_comment_or_blank(line)) continue;
        double values[kMaxColumns];
        const std::size_t count = parse_line(path, line_number, line, values);
        if (columns == 0) {
            if (count != 3 && count != kMaxColumns) {
                throw_line_error(path, line_number,
                                 "has " + std::to_string(count) +
                                     " values; expected 3 (x y z) or 6 (x y z nx ny nz)");
            }
            columns = count;
            first_data_line = line_number;
        } else if (count != columns) {
            throw_line_error(path, line_number,
                             "has " + std::to_string(count) + " values but line " +
                                 std::to_string(first_data_line) + " has " +
                                 std::to_string(columns));
        }
        world.emplace_back(values[0], values[1], values[2]);
        if (columns == kMaxColumns) normals.emplace_back(values[3], values[4], values[5]);
    }
    // No data line (an empty file, only comments): a valid cloud of 0 points, as written.
    PointCloud cloud = make_point_cloud(std::move(world));
    cloud.normals = std::move(normals);
    return cloud;
}

void write_xyz(const std::string& path, const PointCloud& cloud, const WriteOptions& options) {
    validate_point_cloud(cloud, "xyz: writing '" + path + "'");
    const bool with_normals = options.write_normals && cloud.has_normals();
    AtomicFile file(path);
    std::string text;
    constexpr std::size_t kFlushBytes = 1 << 20;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d p = cloud.world(i);
        for (int k = 0; k < 3; ++k) {
            if (k > 0) text += ' ';
            append_fixed(text, p[k], kDecimals);
        }
        if (with_normals) {
            for (int k = 0; k < 3; ++k) {
                text += ' ';
                append_fixed(text, cloud.normals[i][k], kDecimals);
            }
        }
        text += '\n';
        if (text.size() >= kFlushBytes) {
            file.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
            text.clear();
        }
    }
    file.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
    file.commit();
}

}  // namespace lidar_refine
