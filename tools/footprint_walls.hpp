#pragma once
// Building footprints from a BGT export (semicolon-separated, the polygon as WKT in the last
// column) and the walls of their outlines, for tools/wall_spread_table. World x-y, metres.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace lidar_refine::tools {

/// Edges shorter than this are bays and offsets, not walls (metres).
inline constexpr double kMinWallLength = 4.0;

using Ring = std::vector<Eigen::Vector2d>;

struct Footprint {
    std::string id;           // bag_pand_id
    std::vector<Ring> rings;  // outer ring first, then courtyards; world x-y, metres
};

struct Wall {
    std::size_t footprint = 0;
    Eigen::Vector2d start;    // world x-y, metres
    Eigen::Vector2d along;    // unit
    Eigen::Vector2d outward;  // unit, away from the building
    double length = 0.0;      // metres
    // Coincides with edges of another footprint (a party wall between attached houses): the
    // roof there may run on, so a boundary point marks a roof step, not the wall.
    bool shared = false;
};

/// The footprints of a BGT export: id from column bag_pand_id, rings from wkt_epsg28992. Throws
/// std::runtime_error naming the file and line for anything it cannot read.
std::vector<Footprint> read_footprints(const std::string& path);

/// Every edge of at least kMinWallLength of every ring, oriented outward, with party walls
/// (at least half the edge within 0.2 m and 5 degrees of another footprint's edges) marked shared.
std::vector<Wall> walls_of(const std::vector<Footprint>& footprints);

}  // namespace lidar_refine::tools
