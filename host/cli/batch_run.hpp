#pragma once
// `lidar-refine refine INPUT... --output-dir DIR`: every file of the plan refined in turn (or
// --jobs at once), each written atomically; a file that fails is reported and the rest go on.

#include <string>
#include <vector>

#include "cli/batch_options.hpp"
#include "cli/batch_plan.hpp"
#include "cli/refine_job.hpp"
#include "cli/refine_options.hpp"

namespace lidar_refine::cli {

/// Runs the batch and returns the exit status: 0 when no file failed, 1 otherwise. Writes the
/// batch report to options.report_path (when set) after every file, so an interrupted batch
/// leaves the report of the files done.
int run_refine_batch(const std::vector<BatchFile>& files, const RefineCommandOptions& options,
                     const CheckedRefineOptions& checked, const BatchOptions& batch);

}  // namespace lidar_refine::cli
