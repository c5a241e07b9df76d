// The only place that turns exceptions into exit codes: 0 success, 2 usage errors (including
// parameters out of range), 1 input or runtime errors. Every error is one line on stderr.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/version.hpp"

namespace {

using lidar_refine::cli::UsageError;

int dispatch(const std::string& command, const std::vector<std::string>& args) {
    namespace cli = lidar_refine::cli;
    if (command == "refine") return cli::run_refine(args);
    if (command == "info") return cli::run_info(args);
    if (command == "synth") return cli::run_synth(args);
    if (command == "eval") return cli::run_eval(args);
    if (command == "convert") return cli::run_convert(args);
    if (command == "devices") return cli::run_devices(args);
    if (command == "--version" || command == "version") {
        std::printf("lidar-refine %s\n", lidar_refine::kVersion);
        return 0;
    }
    if (command == "--help" || command == "-h" || command == "help") {
        cli::print_usage(stdout);
        return 0;
    }
    throw UsageError("unknown command '" + command + "' (see lidar-refine --help)");
}

// Keeps multi-line messages (a kernel build log) readable while the first line stays the summary.
void print_error(const char* what) { std::fprintf(stderr, "lidar-refine: error: %s\n", what); }

}  // namespace

int main(int argc, char** argv) {
    lidar_refine::set_log_sink([](lidar_refine::LogLevel level, const std::string& message) {
        if (level == lidar_refine::LogLevel::kWarning) {
            std::fprintf(stderr, "lidar-refine: warning: %s\n", message.c_str());
        }
    });
    if (argc < 2) {
        lidar_refine::cli::print_usage(stderr);
        return 2;
    }
    const std::vector<std::string> args(argv + 2, argv + argc);
    try {
        return dispatch(argv[1], args);
    } catch (const UsageError& e) {
        print_error(e.what());
        return 2;
    } catch (const lidar_refine::InvalidParameter& e) {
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
