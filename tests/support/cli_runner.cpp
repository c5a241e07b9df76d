#include "support/cli_runner.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace lidar_refine::testing {

namespace fs = std::filesystem;

CliResult run_cli(const std::string& args, const std::string& env) {
    static int counter = 0;
    const std::string base = (fs::temp_directory_path() / ("lr_cli_" + std::to_string(::getpid()) +
                                                           "_" + std::to_string(counter++)))
                                 .string();
    const std::string command = env + (env.empty() ? "" : " ") + "'" + LIDAR_REFINE_CLI_PATH +
                                "' " + args + " >'" + base + ".out' 2>'" + base +
                                ".err' </dev/null";
    const int status = std::system(command.c_str());
    CliResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_file_bytes(base + ".out");
    result.err = read_file_bytes(base + ".err");
    fs::remove(base + ".out");
    fs::remove(base + ".err");
    return result;
}

TempDir::TempDir(const std::string& name) {
    path_ = (fs::temp_directory_path() / ("lr_test_" + name + "_" + std::to_string(::getpid())))
                .string();
    fs::remove_all(path_);
    fs::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ignored;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ignored);
    fs::remove_all(path_, ignored);
}

std::string TempDir::listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(path_)) {
        names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    std::string text;
    for (const auto& n : names) text += n + "\n";
    return text;
}

std::string read_file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    return content.str();
}

bool file_exists(const std::string& path) { return fs::exists(path); }

}  // namespace lidar_refine::testing
