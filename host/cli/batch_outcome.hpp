#pragma once
// What became of one file of a batch, and the batch report (--report) built from them.

#include <string>
#include <vector>

#include "cli/batch_plan.hpp"
#include "cli/refine_report.hpp"

namespace lidar_refine::cli {

enum class BatchStatus { kPending, kRefined, kSkipped, kFailed };

struct BatchOutcome {
    BatchStatus status = BatchStatus::kPending;
    std::string error;     ///< kFailed: the message, as the single-file command prints it
    double seconds = 0.0;  ///< read to write, kRefined and kFailed
    RefineRun run;         ///< kRefined: what refine did
};

/// How many outcomes have `status`.
std::size_t count_status(const std::vector<BatchOutcome>& outcomes, BatchStatus status);

/// The batch as JSON: totals, then one entry per file in the batch's order, each with its
/// status ("pending", "refined", "skipped", "failed"), error, seconds and, when refined, the
/// single-file report (format_refine_report) under "report".
std::string format_batch_report(const std::vector<BatchFile>& files,
                                const std::vector<BatchOutcome>& outcomes,
                                const BatchOptions& options, double seconds);

}  // namespace lidar_refine::cli
