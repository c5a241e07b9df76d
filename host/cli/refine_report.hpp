#pragma once
// What one `refine` run did: the JSON report (--report) and the summary printed on stdout.

#include <string>

#include "lidar_refine/params.hpp"
#include "lidar_refine/refine.hpp"

namespace lidar_refine::cli {

struct RefineRun {
    std::string input_path;
    std::string output_path;
    std::size_t input_points = 0;
    std::size_t selected_points = 0;  ///< points of the chosen classes, refined
    std::size_t output_points = 0;
    double read_seconds = 0.0;
    double write_seconds = 0.0;
    bool auto_chose_reference = false;  ///< `--backend auto` took the reference for the size
    RefineReport refine;                ///< what refine_point_cloud did, parameters used included
};

/// The run as JSON (one object, newline-terminated): what --report writes, and the Python
/// package's report dict.
std::string format_refine_report(const RefineRun& run);

/// Writes the run as JSON to `path` (atomically).
void write_refine_report(const std::string& path, const RefineRun& run);

/// A few lines for a person: counts, spacing, seconds per stage, the output path.
void print_refine_summary(const RefineRun& run);

}  // namespace lidar_refine::cli
