#include "cli/batch_progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "core/timing.hpp"

namespace lidar_refine::cli {
namespace {

std::string duration_text(double seconds) {
    const long s = static_cast<long>(seconds + 0.5);
    if (s < 120) return std::to_string(s) + " s";
    if (s < 7200) return std::to_string(s / 60) + " min";
    return std::to_string(s / 3600) + " h " + std::to_string(s / 60 % 60) + " min";
}

std::string points_text(std::size_t points) {
    char buffer[32];
    if (points >= 1000000) {
        std::snprintf(buffer, sizeof buffer, "%.1fM", static_cast<double>(points) / 1e6);
    } else {
        std::snprintf(buffer, sizeof buffer, "%zu", points);
    }
    return buffer;
}

}  // namespace

BatchProgress::BatchProgress(const std::vector<BatchFile>& files, bool quiet, int jobs)
    : files_(files),
      quiet_(quiet),
      terminal_(!quiet && ::isatty(STDERR_FILENO)),
      one_at_a_time_(jobs == 1),
      start_(std::chrono::steady_clock::now()) {
    for (const auto& file : files) bytes_total_ += file.input_bytes;
}

std::string BatchProgress::file_label(std::size_t index) const {
    return batch_file_label(files_, index);
}

std::string BatchProgress::overall_line() const {
    std::string line =
        "batch " + std::to_string(files_done_) + "/" + std::to_string(files_.size()) + " files";
    if (files_failed_ > 0) line += " (" + std::to_string(files_failed_) + " failed)";
    line += ", " + points_text(points_done_) + " points";
    if (bytes_done_ > 0 && bytes_done_ < bytes_total_) {
        const double left = estimate_seconds_ - seconds_since(estimate_time_);
        line += ", " + duration_text(left > 0.0 ? left : 0.0) + " left";
    }
    return line;
}

void BatchProgress::draw(const std::string& stage_text) {
    std::fprintf(stderr, "\r\033[K%s%s", overall_line().c_str(), stage_text.c_str());
    std::fflush(stderr);
}

ProgressSink BatchProgress::stage_sink(std::size_t index) {
    if (!terminal_ || !one_at_a_time_) return {};
    return [this, index](const std::string& stage, double fraction) {
        std::lock_guard<std::mutex> lock(mutex_);
        draw(" | " + file_label(index) + ": " + stage + " " +
             std::to_string(static_cast<int>(100.0 * fraction)) + "%");
    };
}

void BatchProgress::file_done(std::size_t index, const BatchOutcome& outcome) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++files_done_;
    if (outcome.status == BatchStatus::kSkipped) {
        // A skipped file is neither work done nor work left: the rate stays that of real work.
        bytes_total_ -= files_[index].input_bytes;
    } else {
        bytes_done_ += files_[index].input_bytes;
    }
    if (outcome.status == BatchStatus::kRefined) points_done_ += outcome.run.input_points;
    // The time left at the rate so far, fixed when a file ends and counted down until the next:
    // a rate taken between two ends would make it grow while a large file runs.
    estimate_time_ = std::chrono::steady_clock::now();
    if (bytes_done_ > 0) {
        estimate_seconds_ = seconds_since(start_) *
                            static_cast<double>(bytes_total_ - bytes_done_) /
                            static_cast<double>(bytes_done_);
    }
    if (terminal_) std::fprintf(stderr, "\r\033[K");
    if (outcome.status == BatchStatus::kFailed) {
        ++files_failed_;
        std::fprintf(stderr, "lidar-refine: error: %s: %s\n", file_label(index).c_str(),
                     outcome.error.c_str());
    } else if (!quiet_) {
        if (outcome.status == BatchStatus::kSkipped) {
            std::printf("refine %s: skipped, %s exists\n", file_label(index).c_str(),
                        files_[index].output.c_str());
        } else {
            const RefineRun& run = outcome.run;
            std::printf("refine %s -> %s: %zu -> %zu points, %.1f s (%s backend)\n",
                        file_label(index).c_str(), files_[index].output.c_str(), run.input_points,
                        run.output_points, outcome.seconds, run.refine.smoothing.backend.c_str());
        }
        std::fflush(stdout);
    }
    if (terminal_) draw("");
}

void BatchProgress::batch_done(const std::vector<BatchOutcome>& outcomes,
                               const std::string& output_dir) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (terminal_) std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    if (quiet_) return;
    std::printf(
        "refine: batch of %zu files: %zu refined, %zu skipped, %zu failed, %s points in "
        "%.1f s -> %s\n",
        files_.size(), count_status(outcomes, BatchStatus::kRefined),
        count_status(outcomes, BatchStatus::kSkipped), count_status(outcomes, BatchStatus::kFailed),
        points_text(points_done_).c_str(), seconds_since(start_), output_dir.c_str());
}

}  // namespace lidar_refine::cli
