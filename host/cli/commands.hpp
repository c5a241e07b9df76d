#pragma once
// The subcommands of lidar-refine. Each takes its arguments (after the command name), writes
// results to stdout, and throws on error; main() turns exceptions into exit codes.

#include <cstdio>
#include <string>
#include <vector>

namespace lidar_refine::cli {

int run_refine(const std::vector<std::string>& args);
int run_info(const std::vector<std::string>& args);
int run_synth(const std::vector<std::string>& args);
int run_eval(const std::vector<std::string>& args);
int run_convert(const std::vector<std::string>& args);
int run_devices(const std::vector<std::string>& args);

/// Prints the top-level usage to `out`.
void print_usage(std::FILE* out);

}  // namespace lidar_refine::cli
