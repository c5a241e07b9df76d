// `lidar-refine convert INPUT OUTPUT`: reads and writes with no processing, e.g. LAS to PLY, or a
// LAS rewrite that recomputes header counts and bounds. Attributes are kept as `refine` keeps them.
#include <cstdio>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "lidar_refine/io.hpp"

namespace lidar_refine::cli {

int run_convert(const std::vector<std::string>& args) {
    bool quiet = false;
    bool ascii = false;
    const std::vector<OptionSpec> table = {
        {"--ply-ascii",
         {},
         "write PLY as ascii instead of binary little endian",
         store_true(ascii)},
        {"--quiet", {}, "print nothing on success", store_true(quiet)},
    };
    if (has_help_flag(args)) {
        std::printf("usage: lidar-refine convert INPUT OUTPUT [options]\n\noptions:\n%s",
                    format_option_help(table).c_str());
        return 0;
    }
    const auto positional = parse_arguments(args, table, "convert");
    if (positional.size() != 2) {
        throw UsageError("convert: expected INPUT OUTPUT, got " +
                         std::to_string(positional.size()) + " arguments");
    }
    check_point_cloud_output(positional[1]);
    const PointCloud cloud = read_point_cloud(positional[0]);
    WriteOptions options;
    options.ply_binary = !ascii;
    write_point_cloud(positional[1], cloud, options);
    if (!quiet) std::printf("convert: %zu points -> %s\n", cloud.size(), positional[1].c_str());
    return 0;
}

}  // namespace lidar_refine::cli
