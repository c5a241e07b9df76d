// The colour passes' slot layout (host/opencl/colour_grid.hpp) against a brute-force layout of
// the same cells: which cells are kept (every occupied one and the ring around it), in key
// order, each one's 3 x 3 block, its slots, and the colours. Both ways of finding the cells are
// covered: a compact cloud (at most a cell a point: the table over the grid's keys) and a
// scattered one (the sorted keys). No device is needed.
#include "opencl/colour_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <vector>

namespace lidar_refine::opencl {
namespace {

// A cell's place as the grid anchors it (x = y = 0), from a point away from cell borders.
CellPlace place_of(const Eigen::Vector3d& p, double width) {
    return {static_cast<std::int64_t>(std::floor(p.x() / width)),
            static_cast<std::int64_t>(std::floor(p.y() / width))};
}

// Points jittered around cell centres (never within 10% of a border, so that no rounding
// decides their cell).
std::vector<Eigen::Vector3d> cell_centred_points(const std::vector<CellPlace>& cells, int per_cell,
                                                 double width, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.4 * width, 0.4 * width);
    std::vector<Eigen::Vector3d> points;
    for (int k = 0; k < per_cell; ++k) {
        for (const CellPlace& c : cells) {
            points.emplace_back((static_cast<double>(c.first) + 0.5) * width + jitter(rng),
                                (static_cast<double>(c.second) + 0.5) * width + jitter(rng),
                                jitter(rng));
        }
    }
    return points;
}

void expect_layout(const std::vector<Eigen::Vector3d>& points, double width,
                   const ColourGridRoom& room) {
    const ColourGrid grid(points, width, room);
    // Brute force: the kept places, ordered as keys are (row, then column).
    std::map<CellPlace, int> occupied;
    for (const Eigen::Vector3d& p : points) ++occupied[place_of(p, width)];
    std::set<std::pair<std::int64_t, std::int64_t>> kept;  // (row, column)
    for (const auto& [place, count] : occupied) {
        for (int dy = -room.ring; dy <= room.ring; ++dy) {
            for (int dx = -room.ring; dx <= room.ring; ++dx) {
                kept.insert({place.second + dy, place.first + dx});
            }
        }
    }
    ASSERT_EQ(grid.cell_count(), kept.size());
    std::map<CellPlace, int> cell_at;
    std::size_t c = 0;
    for (const auto& [row, column] : kept) {
        ASSERT_EQ(grid.places()[c], CellPlace(column, row)) << "cell " << c;
        cell_at[{column, row}] = static_cast<int>(c);
        ++c;
    }
    for (c = 0; c < grid.cell_count(); ++c) {
        const CellPlace place = grid.places()[c];
        const auto found = occupied.find(place);
        const int count = found == occupied.end() ? 0 : found->second;
        EXPECT_EQ(grid.count()[c], count) << "cell " << c;
        EXPECT_EQ(grid.capacity()[c], count + std::max(room.per_cell, count)) << "cell " << c;
        if (c + 1 < grid.cell_count()) {
            EXPECT_EQ(grid.start()[c + 1], grid.start()[c] + grid.capacity()[c]);
        }
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const auto neighbour = cell_at.find({place.first + dx, place.second + dy});
                const int expected = neighbour == cell_at.end() ? -1 : neighbour->second;
                EXPECT_EQ(grid.block()[9 * c + 3 * (dy + 1) + dx + 1], expected) << "cell " << c;
            }
        }
    }
    EXPECT_EQ(grid.slot_count(),
              static_cast<std::size_t>(grid.start().back() + grid.capacity().back()));
    // A cell's points fill its first slots in cloud order.
    std::map<int, int> next_slot;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const int cell = cell_at.at(place_of(points[i], width));
        const int slot = grid.start()[cell] + next_slot[cell]++;
        EXPECT_EQ(grid.slot_of_point()[i], static_cast<std::uint32_t>(slot)) << "point " << i;
    }
    // The colours partition the cells by (column mod 3, row mod 3).
    std::vector<int> seen(grid.cell_count(), 0);
    for (int colour = 0; colour < ColourGrid::kColours; ++colour) {
        for (std::size_t k = grid.colour_offset(colour); k < grid.colour_offset(colour + 1); ++k) {
            const auto cell = static_cast<std::size_t>(grid.colour_cells()[k]);
            ++seen[cell];
            const CellPlace place = grid.places()[cell];
            const auto mod3 = [](std::int64_t v) { return static_cast<int>(((v % 3) + 3) % 3); };
            EXPECT_EQ(mod3(place.first) + 3 * mod3(place.second), colour) << "cell " << cell;
        }
    }
    for (const int s : seen) EXPECT_EQ(s, 1);
}

TEST(ColourGrid, ACompactCloudLaysOutItsCellsAsTheBruteForce) {
    // 30 x 20 occupied cells with holes, 3 points each: fewer cells than points.
    std::vector<CellPlace> cells;
    for (std::int64_t y = 0; y < 20; ++y) {
        for (std::int64_t x = 0; x < 30; ++x) {
            if ((x - 12) * (x - 12) + (y - 9) * (y - 9) > 9) cells.emplace_back(x + 7, y - 4);
        }
    }
    const std::vector<Eigen::Vector3d> points = cell_centred_points(cells, 3, 2.0, 1);
    ColourGridRoom room;
    expect_layout(points, 2.0, room);
    room.ring = 3;
    expect_layout(points, 2.0, room);
}

TEST(ColourGrid, AScatteredCloudLaysOutItsCellsAsTheBruteForce) {
    // Clusters kilometres apart: far more cells in the grid's extent than points.
    const std::vector<CellPlace> cells{{0, 0}, {1, 0}, {500, 3}, {-200, 800}, {501, 4}};
    const std::vector<Eigen::Vector3d> points = cell_centred_points(cells, 4, 2.5, 2);
    ColourGridRoom room;
    expect_layout(points, 2.5, room);
    room.ring = 2;
    expect_layout(points, 2.5, room);
}

}  // namespace
}  // namespace lidar_refine::opencl
