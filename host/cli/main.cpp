// The program: signal handling, warnings on stderr, then the command (run_command_line.cpp
// turns exceptions into exit codes).
#include <csignal>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "lidar_refine/io.hpp"

namespace {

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

}  // namespace

int main(int argc, char** argv) {
    install_signal_handlers();
    lidar_refine::cli::log_warnings_to_stderr();
    return lidar_refine::cli::run_command_line(std::vector<std::string>(argv + 1, argv + argc));
}
