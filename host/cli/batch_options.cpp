#include "cli/batch_options.hpp"

namespace lidar_refine::cli {

std::vector<OptionSpec> batch_option_table(BatchOptions& o) {
    return {
        {"--output-dir",
         {"DIR"},
         "refine every INPUT (files, folders, --input-list) into DIR, names kept (a batch)",
         store_string(o.output_dir)},
        {"--suffix",
         {"TEXT"},
         "batch: added to each output name before its extension (default: none)",
         store_string(o.suffix)},
        {"--output-format",
         {"EXT"},
         "batch: las, ply or xyz for every output (default: the input's format)",
         store_string(o.output_format)},
        {"--input-list",
         {"FILE"},
         "batch: more inputs, one path a line ('#' comments); may be repeated",
         [&o](const std::vector<std::string>& v) { o.input_lists.push_back(v.at(0)); }},
        {"--skip-existing",
         {},
         "batch: leave inputs whose output exists (outputs are written whole or not at all)",
         store_true(o.skip_existing)},
        {"--jobs",
         {"N"},
         "batch: files refined at once, sharing the cores (default 1)",
         store_int(o.jobs, "--jobs")},
    };
}

}  // namespace lidar_refine::cli
