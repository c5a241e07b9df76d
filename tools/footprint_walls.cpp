// Footprint reading and wall extraction for tools/wall_spread_table.
#include "footprint_walls.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "lidar_refine/params.hpp"

namespace lidar_refine::tools {
namespace {

constexpr double kSharedDistance = 0.2;  // metres: edges of two footprints closer are one wall

std::vector<std::string> split(const std::string& line, char separator) {
    std::vector<std::string> fields;
    std::istringstream in(line);
    std::string field;
    while (std::getline(in, field, separator)) fields.push_back(field);
    return fields;
}

Ring parse_ring(const std::string& text) {
    Ring ring;
    for (const std::string& pair : split(text, ',')) {
        std::istringstream xy(pair);
        double x = 0.0, y = 0.0;
        if (!(xy >> x >> y)) throw std::runtime_error("footprints: bad vertex '" + pair + "'");
        ring.emplace_back(x, y);
    }
    if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    return ring;
}

std::vector<Ring> parse_polygon(const std::string& wkt) {
    const std::string prefix = "POLYGON((";
    if (wkt.compare(0, prefix.size(), prefix) != 0 || wkt.size() < prefix.size() + 2 ||
        wkt.compare(wkt.size() - 2, 2, "))") != 0) {
        throw std::runtime_error("footprints: not a WKT POLYGON: " + wkt.substr(0, 40));
    }
    std::vector<Ring> rings;
    std::size_t begin = prefix.size();
    while (begin < wkt.size()) {
        const std::size_t end = wkt.find(')', begin);
        rings.push_back(parse_ring(wkt.substr(begin, end - begin)));
        const std::size_t next = wkt.find('(', end);
        if (next == std::string::npos) break;
        begin = next + 1;
    }
    return rings;
}

double signed_area(const Ring& ring) {
    double twice = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const Eigen::Vector2d& a = ring[i];
        const Eigen::Vector2d& b = ring[(i + 1) % ring.size()];
        twice += a.x() * b.y() - b.x() * a.y();
    }
    return 0.5 * twice;
}

// Length of `other` lying within kSharedDistance of `wall`'s segment, measured along `wall`.
double overlap_along(const Wall& wall, const Wall& other) {
    if (std::abs(wall.along.dot(other.along)) < std::cos(degrees_to_radians(5.0))) return 0.0;
    const Eigen::Vector2d other_end = other.start + other.length * other.along;
    if (std::abs((other.start - wall.start).dot(wall.outward)) > kSharedDistance ||
        std::abs((other_end - wall.start).dot(wall.outward)) > kSharedDistance) {
        return 0.0;
    }
    const double t0 = (other.start - wall.start).dot(wall.along);
    const double t1 = (other_end - wall.start).dot(wall.along);
    return std::max(0.0, std::min(wall.length, std::max(t0, t1)) - std::max(0.0, std::min(t0, t1)));
}

void mark_shared_walls(std::vector<Wall>& walls) {
    for (Wall& wall : walls) {
        double covered = 0.0;
        for (const Wall& other : walls) {
            if (other.footprint != wall.footprint) covered += overlap_along(wall, other);
        }
        wall.shared = covered >= 0.5 * wall.length;
    }
}

}  // namespace

std::vector<Footprint> read_footprints(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("footprints: cannot open " + path);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split(line, ';');
    const auto column = [&](const std::string& name) {
        const auto it = std::find(header.begin(), header.end(), name);
        if (it == header.end()) throw std::runtime_error("footprints: no column " + name);
        return static_cast<std::size_t>(it - header.begin());
    };
    const std::size_t id_column = column("bag_pand_id");
    const std::size_t wkt_column = column("wkt_epsg28992");
    std::vector<Footprint> footprints;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        const std::vector<std::string> fields = split(line, ';');
        if (fields.size() <= std::max(id_column, wkt_column)) {
            throw std::runtime_error("footprints: short line '" + line.substr(0, 40) + "'");
        }
        footprints.push_back({fields[id_column], parse_polygon(fields[wkt_column])});
    }
    return footprints;
}

std::vector<Wall> walls_of(const std::vector<Footprint>& footprints) {
    std::vector<Wall> walls;
    for (std::size_t f = 0; f < footprints.size(); ++f) {
        for (std::size_t r = 0; r < footprints[f].rings.size(); ++r) {
            const Ring& ring = footprints[f].rings[r];
            // The building lies left of a counter-clockwise outer ring and right of a
            // counter-clockwise courtyard ring.
            const bool left_inside = (signed_area(ring) > 0.0) == (r == 0);
            for (std::size_t i = 0; i < ring.size(); ++i) {
                const Eigen::Vector2d edge = ring[(i + 1) % ring.size()] - ring[i];
                if (edge.norm() < kMinWallLength) continue;
                Wall wall;
                wall.footprint = f;
                wall.start = ring[i];
                wall.length = edge.norm();
                wall.along = edge / wall.length;
                const Eigen::Vector2d right(wall.along.y(), -wall.along.x());
                wall.outward = left_inside ? right : Eigen::Vector2d(-right);
                walls.push_back(wall);
            }
        }
    }
    mark_shared_walls(walls);
    return walls;
}

}  // namespace lidar_refine::tools
