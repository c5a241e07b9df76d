#pragma once
// The options that make `lidar-refine refine` a batch: many inputs into one output folder. Kept
// apart from refine_option_table, whose flags are the algorithm's parameters (the Python
// package turns those into keywords).

#include <string>
#include <vector>

#include "cli/arguments.hpp"

namespace lidar_refine::cli {

struct BatchOptions {
    std::string output_dir;                ///< non-empty: a batch
    std::string suffix;                    ///< added to each output's stem
    std::string output_format;             ///< las, ply or xyz; empty = the input's
    std::vector<std::string> input_lists;  ///< files naming one input a line
    bool skip_existing = false;            ///< leave files whose output exists alone
    int jobs = 1;                          ///< files refined at once

    bool is_batch() const { return !output_dir.empty(); }
};

/// The table for `options`; the lambdas write into it, so it must outlive the table.
std::vector<OptionSpec> batch_option_table(BatchOptions& options);

}  // namespace lidar_refine::cli
