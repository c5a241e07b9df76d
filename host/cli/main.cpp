// The only place that turns exceptions into exit codes: 0 success, 2 usage errors (including
// parameters out of range), 1 input or runtime errors. Every error is one line on stderr.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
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

// SIGINT, SIGTERM, SIGHUP: delete the temporaries of the outputs being written, then die of the
// signal as usual (the exit status still says which). SIGXFSZ is ignored, so a write past the
// file size limit fails with EFBIG, reported as a write error, and the temporary is removed.
extern "C" void remove_temporaries_and_die(int signal_number) {
    lidar_refine::remove_pending_temporaries();
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
}

void install_signal_handlers() {
    for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
        std::signal(signal_number, remove_temporaries_and_die);
    }
    std::signal(SIGXFSZ, SIG_IGN);
}

// Keeps multi-line messages (a kernel build log) readable while the first line stays the summary.
void print_error(const char* what) { std::fprintf(stderr, "lidar-refine: error: %s\n", what); }

}  // namespace

int main(int argc, char** argv) {
    install_signal_handlers();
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
