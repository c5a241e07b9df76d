#pragma once
// What `lidar-refine validate` prints and writes: the stage table, the failing stages with their
// worst points, and the same as JSON for --report.

#include <cstdio>
#include <string>
#include <vector>

#include "cli/stage_validation.hpp"

namespace lidar_refine::cli {

/// Where the compared cloud came from, for the headings and the report.
struct ValidationInput {
    std::string path;
    std::size_t file_points = 0;  ///< points in the file
    std::string classes;          ///< the --classes rule applied, in words
    /// Per point of the compared cloud, its index in the file (class selection); empty = same.
    std::vector<std::uint32_t> file_index;
};

/// The file index of a compared point.
std::size_t file_index_of(const ValidationInput& input, std::size_t index);

/// The table: one row per compared stage, the host stages and the tolerances.
void print_validation_table(std::FILE* out, const ValidationInput& input,
                            const ValidationResult& result);

/// Each failing stage with its worst points (file index, world position, both values).
void print_validation_failures(std::FILE* out, const ValidationInput& input,
                               const ValidationResult& result);

/// The same as JSON, one entry per stage (host stages marked "compared": false).
std::string format_validation_report(const ValidationInput& input, const ValidationResult& result);

}  // namespace lidar_refine::cli
