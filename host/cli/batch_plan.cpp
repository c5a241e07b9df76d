#include "cli/batch_plan.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <system_error>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"

namespace lidar_refine::cli {
namespace fs = std::filesystem;
namespace {

// More would only queue: each file gets at least one core's share.
constexpr int kMaxJobs = 256;

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

// .txt is left out of folders: a folder of surveys often holds a readme too. Named on the
// command line, a .txt cloud is taken.
bool is_point_cloud_name(const fs::path& path) {
    const std::string ext = lower(path.extension().string());
    return ext == ".las" || ext == ".laz" || ext == ".ply" || ext == ".xyz";
}

void add_folder(const fs::path& folder, std::vector<std::string>& inputs) {
    std::vector<std::string> found;
    std::error_code error;
    for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
        if (it->is_regular_file(error) && is_point_cloud_name(it->path())) {
            found.push_back(it->path().string());
        }
    }
    if (error) {
        throw InputError("refine: cannot list the folder '" + folder.string() +
                         "': " + error.message());
    }
    std::sort(found.begin(), found.end());
    inputs.insert(inputs.end(), found.begin(), found.end());
}

void add_list(const std::string& list_path, std::vector<std::string>& inputs) {
    std::ifstream list(list_path);
    if (!list) throw InputError("refine: cannot read the input list '" + list_path + "'");
    std::string line;
    while (std::getline(list, line)) {
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        const auto last = line.find_last_not_of(" \t\r");
        inputs.push_back(line.substr(first, last - first + 1));
    }
}

std::string output_extension(const fs::path& input, const std::string& format) {
    return format.empty() ? input.extension().string() : "." + format;
}

// Two spellings of one file (a relative and an absolute path, a link) compare equal.
std::string identity(const std::string& path) {
    std::error_code error;
    const fs::path canonical = fs::weakly_canonical(path, error);
    return error ? fs::absolute(path).lexically_normal().string() : canonical.string();
}

void check_options(const BatchOptions& options) {
    if (options.jobs < 1 || options.jobs > kMaxJobs) {
        throw UsageError("--jobs: " + std::to_string(options.jobs) + " is not between 1 and " +
                         std::to_string(kMaxJobs));
    }
    const std::string& format = options.output_format;
    if (!format.empty() && format != "las" && format != "ply" && format != "xyz") {
        throw UsageError("--output-format: '" + format + "' is not one of las, ply, xyz");
    }
    if (options.suffix.find('/') != std::string::npos) {
        throw UsageError("--suffix: '" + options.suffix + "' must not contain '/'");
    }
}

void make_output_folder(const std::string& folder) {
    std::error_code error;
    fs::create_directories(folder, error);
    if (error || !fs::is_directory(folder)) {
        throw IoError("refine: cannot make the output folder '" + folder +
                      "': " + (error ? error.message() : "a file of that name exists"));
    }
}

}  // namespace

std::string batch_file_label(const std::vector<BatchFile>& files, std::size_t index) {
    return "[" + std::to_string(index + 1) + "/" + std::to_string(files.size()) + "] " +
           files[index].input;
}

std::vector<BatchFile> plan_batch(const std::vector<std::string>& inputs,
                                  const BatchOptions& options) {
    check_options(options);
    std::vector<std::string> paths;
    for (const auto& input : inputs) {
        std::error_code error;
        if (fs::is_directory(input, error)) {
            add_folder(input, paths);
        } else {
            paths.push_back(input);
        }
    }
    for (const auto& list : options.input_lists) add_list(list, paths);
    if (paths.empty()) {
        throw UsageError(
            "refine: --output-dir needs at least one input (a file, a folder with "
            "point clouds, or --input-list)");
    }
    make_output_folder(options.output_dir);

    std::vector<BatchFile> files;
    std::map<std::string, std::string> input_of_output;
    for (const auto& path : paths) {
        const fs::path input(path);
        BatchFile file;
        file.input = path;
        file.output =
            (fs::path(options.output_dir) / (input.stem().string() + options.suffix +
                                             output_extension(input, options.output_format)))
                .string();
        const std::string output_id = identity(file.output);
        if (output_id == identity(path)) {
            throw UsageError("refine: the output of '" + path +
                             "' would overwrite it; give --suffix or another --output-dir");
        }
        const auto [it, inserted] = input_of_output.emplace(output_id, path);
        if (!inserted) {
            throw UsageError("refine: '" + it->second + "' and '" + path +
                             "' would both be written to '" + file.output +
                             "'; rename one or refine them in two batches");
        }
        std::error_code error;
        const auto bytes = fs::file_size(input, error);
        file.input_bytes = error ? 0 : bytes;
        files.push_back(file);
    }
    check_output_writable(files.front().output);
    return files;
}

}  // namespace lidar_refine::cli
