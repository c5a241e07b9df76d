#include "cli/batch_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <new>
#include <thread>

#include "cli/batch_outcome.hpp"
#include "cli/batch_progress.hpp"
#include "cli/refine_file.hpp"
#include "cli/warning_context.hpp"
#include "core/parallel.hpp"
#include "core/timing.hpp"
#include "lidar_refine/backend.hpp"
#include "lidar_refine/io.hpp"

namespace lidar_refine::cli {
namespace {

// `label` names the file in its warnings, as in the batch's lines.
BatchOutcome refine_one(const BatchFile& file, const std::string& label,
                        const RefineCommandOptions& options, const CheckedRefineOptions& checked,
                        bool skip_existing, const ProgressSink& progress) {
    BatchOutcome outcome;
    std::error_code error;
    // Outputs are renamed into place whole, so one that exists is complete.
    if (skip_existing && std::filesystem::exists(file.output, error)) {
        outcome.status = BatchStatus::kSkipped;
        return outcome;
    }
    const auto start = Clock::now();
    const ScopedWarningContext context(label);
    try {
        outcome.run = refine_file(file.input, file.output, options, checked, progress);
        outcome.status = BatchStatus::kRefined;
    } catch (const std::bad_alloc&) {
        outcome.status = BatchStatus::kFailed;
        outcome.error = "out of memory";
    } catch (const std::exception& e) {
        outcome.status = BatchStatus::kFailed;
        outcome.error = e.what();
    }
    outcome.seconds = seconds_since(start);
    return outcome;
}

}  // namespace

int run_refine_batch(const std::vector<BatchFile>& files, const RefineCommandOptions& options,
                     const CheckedRefineOptions& checked, const BatchOptions& batch) {
    // Opened before any file: --backend opencl with no device fails once, not once a file.
    const std::unique_ptr<Backend> device = open_device_for_many_clouds(options);

    const auto start = std::chrono::steady_clock::now();
    std::vector<BatchOutcome> outcomes(files.size());
    BatchProgress progress(files, options.quiet, batch.jobs);
    std::mutex report_mutex;
    std::string report_error;  // the first failed report write; later files still run
    auto finish = [&](std::size_t index, BatchOutcome outcome) {
        progress.file_done(index, outcome);
        std::lock_guard<std::mutex> lock(report_mutex);
        outcomes[index] = std::move(outcome);
        if (options.report_path.empty() || !report_error.empty()) return;
        try {
            write_file_atomically(options.report_path, format_batch_report(files, outcomes, batch,
                                                                           seconds_since(start)));
        } catch (const std::exception& e) {
            report_error = e.what();
        }
    };

    const std::size_t jobs =
        std::min<std::size_t>(static_cast<std::size_t>(batch.jobs), files.size());
    // Each job gets its share of the host threads; files stay independent, so their outputs do
    // not depend on how many run at once.
    const std::size_t threads_per_job = std::max<std::size_t>(1, host_thread_count() / jobs);
    std::atomic<std::size_t> next{0};
    auto work = [&] {
        ScopedHostThreadLimit limit(threads_per_job);
        for (std::size_t i = next++; i < files.size(); i = next++) {
            finish(i, refine_one(files[i], batch_file_label(files, i), options, checked,
                                 batch.skip_existing, progress.stage_sink(i)));
        }
    };
    std::vector<std::thread> workers;
    for (std::size_t j = 1; j < jobs; ++j) workers.emplace_back(work);
    work();
    for (auto& worker : workers) worker.join();

    progress.batch_done(outcomes, batch.output_dir);
    if (!report_error.empty()) {
        std::fprintf(stderr, "lidar-refine: error: batch report: %s\n", report_error.c_str());
        return 1;
    }
    return count_status(outcomes, BatchStatus::kFailed) > 0 ? 1 : 0;
}

}  // namespace lidar_refine::cli
