#pragma once
// One file refined: read, checked, refined on the chosen backend, written atomically. What
// `refine INPUT OUTPUT` does, and what a batch does for each of its files.

#include <string>

#include "cli/refine_job.hpp"
#include "cli/refine_options.hpp"
#include "cli/refine_report.hpp"
#include "lidar_refine/log.hpp"

namespace lidar_refine::cli {

/// Refines `input_path` into `output_path` (its format from its extension) and returns what the
/// run did. The output is written completely or not at all; throws on any error (unreadable or
/// invalid input, a cloud with no points, a failed write).
RefineRun refine_file(const std::string& input_path, const std::string& output_path,
                      const RefineCommandOptions& options, const CheckedRefineOptions& checked,
                      const ProgressSink& progress);

}  // namespace lidar_refine::cli
