#pragma once
// What a batch prints as it goes. On stdout, unless --quiet: one line per file when it is done
// (refined, skipped), and a last line with the totals. On stderr: each failure, and, only when
// stderr is a terminal, a line rewritten in place with the files and points done and the time
// left (from the input bytes still to do at the rate so far); with one job it also shows the
// current file's stage. Safe to call from the batch's worker threads.

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "cli/batch_outcome.hpp"
#include "cli/batch_plan.hpp"
#include "lidar_refine/log.hpp"

namespace lidar_refine::cli {

class BatchProgress {
  public:
    BatchProgress(const std::vector<BatchFile>& files, bool quiet, int jobs);

    /// The sink for file `index`'s stages: empty unless a terminal shows one file at a time.
    ProgressSink stage_sink(std::size_t index);

    /// Prints file `index`'s line and moves the overall line on.
    void file_done(std::size_t index, const BatchOutcome& outcome);

    /// Clears the overall line and prints the totals.
    void batch_done(const std::vector<BatchOutcome>& outcomes, const std::string& output_dir);

  private:
    std::string file_label(std::size_t index) const;
    std::string overall_line() const;
    void draw(const std::string& stage_text);  // the caller holds mutex_

    const std::vector<BatchFile>& files_;
    const bool quiet_;
    const bool terminal_;
    const bool one_at_a_time_;
    const std::chrono::steady_clock::time_point start_;
    std::uintmax_t bytes_total_ = 0;
    std::uintmax_t bytes_done_ = 0;
    std::size_t files_done_ = 0;
    std::size_t files_failed_ = 0;
    std::size_t points_done_ = 0;
    double estimate_seconds_ = 0.0;  ///< time left, as estimated at estimate_time_
    std::chrono::steady_clock::time_point estimate_time_;
    std::mutex mutex_;
};

}  // namespace lidar_refine::cli
