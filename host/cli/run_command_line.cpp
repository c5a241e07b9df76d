// The only place that turns exceptions into exit codes: 0 success, 2 usage errors (including
// parameters out of range), 1 input or runtime errors. Every error is one line on stderr (a
// kernel build log follows its summary line). main() and the Python package's
// `python -m lidar_refine` both run commands through here.
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "cli/warning_context.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/version.hpp"

namespace lidar_refine::cli {
namespace {

int dispatch(const std::string& command, const std::vector<std::string>& args) {
    if (command == "refine") return run_refine(args);
    if (command == "info") return run_info(args);
    if (command == "synth") return run_synth(args);
    if (command == "eval") return run_eval(args);
    if (command == "convert") return run_convert(args);
    if (command == "devices") return run_devices(args);
    if (command == "bench") return run_bench(args);
    if (command == "validate") return run_validate(args);
    if (command == "render") return run_render(args);
    if (command == "tile") return run_tile(args);
    if (command == "merge") return run_merge(args);
    if (command == "--version" || command == "version") {
        std::printf("lidar-refine %s\n", kVersion);
        return 0;
    }
    if (command == "--help" || command == "-h" || command == "help") {
        print_usage(stdout);
        return 0;
    }
    throw UsageError("unknown command '" + command + "' (see lidar-refine --help)");
}

void print_error(const char* what) { std::fprintf(stderr, "lidar-refine: error: %s\n", what); }

}  // namespace

void log_warnings_to_stderr() {
    // On a terminal a progress line may be waiting on stderr: clear it first (the next update
    // redraws it), so the warning is a line of its own.
    const bool terminal = ::isatty(STDERR_FILENO) != 0;
    set_log_sink([terminal](LogLevel level, const std::string& message) {
        if (level != LogLevel::kWarning) return;
        const std::string& context = warning_context();
        std::fprintf(stderr, "%slidar-refine: warning: %s%s%s\n", terminal ? "\r\033[K" : "",
                     context.c_str(), context.empty() ? "" : ": ", message.c_str());
    });
}

int run_command_line(const std::vector<std::string>& arguments) {
    if (arguments.empty()) {
        print_usage(stderr);
        return 2;
    }
    const std::vector<std::string> args(arguments.begin() + 1, arguments.end());
    try {
        return dispatch(arguments[0], args);
    } catch (const UsageError& e) {
        print_error(e.what());
        return 2;
    } catch (const InvalidParameter& e) {
        print_error(e.what());
        return 2;
    } catch (const std::bad_alloc&) {
        print_error("out of memory");
        return 1;
    } catch (const std::exception& e) {
        print_error(e.what());
        return 1;
    }
}

}  // namespace lidar_refine::cli
