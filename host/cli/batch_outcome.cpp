#include "cli/batch_outcome.hpp"

#include <algorithm>

#include "cli/json_writer.hpp"

namespace lidar_refine::cli {
namespace {

const char* status_name(BatchStatus status) {
    switch (status) {
        case BatchStatus::kPending:
            return "pending";
        case BatchStatus::kRefined:
            return "refined";
        case BatchStatus::kSkipped:
            return "skipped";
        case BatchStatus::kFailed:
            return "failed";
    }
    return "pending";
}

}  // namespace

std::size_t count_status(const std::vector<BatchOutcome>& outcomes, BatchStatus status) {
    return static_cast<std::size_t>(
        std::count_if(outcomes.begin(), outcomes.end(),
                      [status](const BatchOutcome& outcome) { return outcome.status == status; }));
}

std::string format_batch_report(const std::vector<BatchFile>& files,
                                const std::vector<BatchOutcome>& outcomes,
                                const BatchOptions& options, double seconds) {
    JsonWriter json;
    json.begin_object();
    json.begin_object("batch")
        .field("files", files.size())
        .field("refined", count_status(outcomes, BatchStatus::kRefined))
        .field("skipped", count_status(outcomes, BatchStatus::kSkipped))
        .field("failed", count_status(outcomes, BatchStatus::kFailed))
        .field("pending", count_status(outcomes, BatchStatus::kPending))
        .field("output_dir", options.output_dir)
        .field("jobs", options.jobs)
        .field("seconds", seconds)
        .end_object();
    json.begin_array("files");
    for (std::size_t i = 0; i < files.size(); ++i) {
        const BatchOutcome& outcome = outcomes[i];
        json.begin_object()
            .field("input", files[i].input)
            .field("output", files[i].output)
            .field("status", status_name(outcome.status));
        if (outcome.status == BatchStatus::kFailed) json.field("error", outcome.error);
        if (outcome.status == BatchStatus::kRefined || outcome.status == BatchStatus::kFailed) {
            json.field("seconds", outcome.seconds);
        }
        if (outcome.status == BatchStatus::kRefined) {
            json.field("input_points", outcome.run.input_points)
                .field("output_points", outcome.run.output_points)
                .raw("report", format_refine_report(outcome.run));
        }
        json.end_object();
    }
    json.end_array();
    json.end_object();
    return json.text() + "\n";
}

}  // namespace lidar_refine::cli
