#pragma once
// The slot layout of the engine's colour-pass up-sampling (docs/decisions.md, "Engine
// up-sampling: colour passes"): the x-y cells a work-item each runs, the slots of each cell
// (its points first, by cloud index, then room for the points inserted into it), the 3 x 3
// block of every cell, and the cells of each of the 9 colours (column mod 3, row mod 3). Two
// cells of one colour are 3 cells apart, so their blocks never overlap.

#include <CL/cl.h>

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace lidar_refine::opencl {

/// A cell's column and row in the grid of its width anchored at x = y = 0.
using CellPlace = std::pair<std::int64_t, std::int64_t>;

/// How much room the grid leaves; grown when a run overflows. Room changes no result: slot ids
/// keep their order (by cell key, then position in the cell) and colours their cells whatever
/// the room.
struct ColourGridRoom {
    int ring = 1;            ///< empty cells kept around the occupied ones, in cells
    double per_point = 1.0;  ///< room for insertions per point a cell holds
    int per_cell = 32;       ///< room for insertions every cell has at least
    /// Cells that ran out of room before, and how many slots more they get.
    std::map<CellPlace, int> grown;
};

class ColourGrid {
  public:
    static constexpr int kColours = 9;

    /// The cells of width `width` metres (> 0) over `points` (finite), with `room`.
    ColourGrid(const std::vector<Eigen::Vector3d>& points, double width,
               const ColourGridRoom& room);

    std::size_t cell_count() const { return start_.size(); }
    /// Each cell's place: the same cell has the same place whatever the room.
    const std::vector<CellPlace>& places() const { return places_; }
    /// Slots in all: the point fields' stride.
    std::size_t slot_count() const { return slot_count_; }
    /// Cloud index of each point's slot (points.size() entries).
    const std::vector<std::uint32_t>& slot_of_point() const { return slot_of_point_; }

    /// Per cell: first slot, room, points it holds now (its points at construction).
    const std::vector<cl_int>& start() const { return start_; }
    const std::vector<cl_int>& capacity() const { return capacity_; }
    const std::vector<cl_int>& count() const { return count_; }
    /// 9 per cell: the cell (dx, dy) away at 3 (dy + 1) + dx + 1, -1 where the grid has none.
    const std::vector<cl_int>& block() const { return block_; }
    /// 4 per cell: its corner's x and y as float hi, lo pairs (x hi, x lo, y hi, y lo).
    const std::vector<cl_float>& corner() const { return corner_; }
    /// The cells of colour c are colour_cells()[colour_offset(c) .. colour_offset(c + 1)).
    const std::vector<cl_int>& colour_cells() const { return colour_cells_; }
    std::size_t colour_offset(int colour) const { return colour_offsets_[colour]; }

  private:
    std::vector<CellPlace> places_;
    std::vector<cl_int> start_, capacity_, count_, block_;
    std::vector<cl_float> corner_;
    std::vector<cl_int> colour_cells_;
    std::array<std::size_t, kColours + 1> colour_offsets_{};
    std::vector<std::uint32_t> slot_of_point_;
    std::size_t slot_count_ = 0;
};

}  // namespace lidar_refine::opencl
