#pragma once
// Command-line parsing shared by the subcommands: one table of options per command, the same
// strings feeding parsing, error messages and --help.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lidar_refine::cli {

/// A usage mistake: unknown option, missing or malformed value (exit code 2).
class UsageError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// One option: its flag, the names of its values (empty for a switch), help text, and the
/// action that stores the parsed values.
struct OptionSpec {
    std::string flag;
    std::vector<std::string> value_names;
    std::string help;
    std::function<void(const std::vector<std::string>& values)> apply;
};

/// Splits `args` into positional arguments and applies the options in `table`.
/// Throws UsageError for an unknown flag or a missing value.
std::vector<std::string> parse_arguments(const std::vector<std::string>& args,
                                         const std::vector<OptionSpec>& table,
                                         const std::string& command);

/// Whether `args` asks for help (`--help` or `-h` anywhere).
bool has_help_flag(const std::vector<std::string>& args);

/// Formats `table` for --help.
std::string format_option_help(const std::vector<OptionSpec>& table);

/// Formats `table` as a Markdown table (the README's parameter table is generated from it).
std::string format_option_markdown(const std::vector<OptionSpec>& table);

// Value parsers: throw UsageError "FLAG: 'TEXT' is not a number" and the like.
double parse_double(const std::string& flag, const std::string& text);
long long parse_integer(const std::string& flag, const std::string& text);

/// Stores into a double / int / size_t / string; the lambda captures the destination.
std::function<void(const std::vector<std::string>&)> store_double(double& target,
                                                                  const std::string& flag);
std::function<void(const std::vector<std::string>&)> store_int(int& target,
                                                               const std::string& flag);
std::function<void(const std::vector<std::string>&)> store_string(std::string& target);
std::function<void(const std::vector<std::string>&)> store_true(bool& target);

}  // namespace lidar_refine::cli
