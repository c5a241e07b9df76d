#pragma once
// The subcommands of lidar-refine. Each takes its arguments (after the command name), writes
// results to stdout, and throws on error; main() turns exceptions into exit codes.

#include <cstdio>
#include <string>
#include <vector>

#include "cli/arguments.hpp"

namespace lidar_refine {
struct SceneOptions;
}

namespace lidar_refine::cli {

int run_refine(const std::vector<std::string>& args);
int run_info(const std::vector<std::string>& args);
int run_synth(const std::vector<std::string>& args);
int run_eval(const std::vector<std::string>& args);
int run_convert(const std::vector<std::string>& args);
int run_devices(const std::vector<std::string>& args);
int run_bench(const std::vector<std::string>& args);
int run_validate(const std::vector<std::string>& args);
int run_render(const std::vector<std::string>& args);
int run_tile(const std::vector<std::string>& args);
int run_merge(const std::vector<std::string>& args);

/// Runs `arguments` (the command name first, as after the program name on a command line):
/// prints errors on stderr and returns the exit status (0, 1 or 2).
int run_command_line(const std::vector<std::string>& arguments);

/// Sends the library's warnings to stderr, prefixed "lidar-refine: warning:".
void log_warnings_to_stderr();

/// The option table of `synth`'s scene flags (--points, --sampling, --noise, ...), writing into
/// `options`: shared with `bench`.
std::vector<OptionSpec> scene_option_table(SceneOptions& options);

/// Parses the options of `synth` (the flags after SCENE OUTPUT, no positional argument) into
/// `options`, as the command does: the scene's own noise unless --noise is given.
void parse_scene_flags(const std::vector<std::string>& flags, SceneOptions& options);

/// Prints the top-level usage to `out`.
void print_usage(std::FILE* out);

}  // namespace lidar_refine::cli
