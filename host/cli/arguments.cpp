#include "cli/arguments.hpp"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace lidar_refine::cli {

std::vector<std::string> parse_arguments(const std::vector<std::string>& args,
                                         const std::vector<OptionSpec>& table,
                                         const std::string& command) {
    std::vector<std::string> positional;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (arg.size() < 2 || arg[0] != '-' || arg == "-") {
            positional.push_back(arg);
            continue;
        }
        // Accept --flag=value as well as --flag value.
        std::string flag = arg;
        std::vector<std::string> values;
        const auto eq = arg.find('=');
        if (eq != std::string::npos && arg.rfind("--", 0) == 0) {
            flag = arg.substr(0, eq);
            values.push_back(arg.substr(eq + 1));
        }
        const OptionSpec* spec = nullptr;
        for (const auto& candidate : table) {
            if (candidate.flag == flag) spec = &candidate;
        }
        if (spec == nullptr) {
            throw UsageError(command + ": unknown option '" + flag + "' (see --help)");
        }
        const std::size_t wanted = spec->value_names.size();
        if (!values.empty() && wanted != 1) {
            throw UsageError(command + ": option '" + flag + "' takes " + std::to_string(wanted) +
                             " values, not '=VALUE'");
        }
        while (values.size() < wanted) {
            if (i + 1 >= args.size()) {
                throw UsageError(command + ": option '" + flag + "' needs a value (" +
                                 spec->value_names[values.size()] + ")");
            }
            values.push_back(args[++i]);
        }
        spec->apply(values);
    }
    return positional;
}

bool has_help_flag(const std::vector<std::string>& args) {
    for (const auto& arg : args) {
        if (arg == "--help" || arg == "-h") return true;
    }
    return false;
}

std::string format_option_help(const std::vector<OptionSpec>& table) {
    std::ostringstream out;
    for (const auto& spec : table) {
        std::string left = "  " + spec.flag;
        for (const auto& name : spec.value_names) left += " " + name;
        out << left;
        if (left.size() < 30) {
            out << std::string(30 - left.size(), ' ');
        } else {
            out << "\n" << std::string(30, ' ');
        }
        out << spec.help << "\n";
    }
    return out.str();
}

std::string format_option_markdown(const std::vector<OptionSpec>& table) {
    std::ostringstream out;
    out << "| option | meaning |\n|---|---|\n";
    for (const auto& spec : table) {
        out << "| `" << spec.flag;
        for (const auto& name : spec.value_names) out << " " << name;
        out << "` | " << spec.help << " |\n";
    }
    return out.str();
}

double parse_double(const std::string& flag, const std::string& text) {
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE ||
        !std::isfinite(value)) {
        throw UsageError(flag + ": '" + text + "' is not a finite number");
    }
    return value;
}

long long parse_integer(const std::string& flag, const std::string& text) {
    errno = 0;
    char* end = nullptr;
    const long long value = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
        throw UsageError(flag + ": '" + text + "' is not an integer");
    }
    return value;
}

std::function<void(const std::vector<std::string>&)> store_double(double& target,
                                                                  const std::string& flag) {
    return [&target, flag](const std::vector<std::string>& v) {
        target = parse_double(flag, v.at(0));
    };
}

std::function<void(const std::vector<std::string>&)> store_int(int& target,
                                                               const std::string& flag) {
    return [&target, flag](const std::vector<std::string>& v) {
        const long long value = parse_integer(flag, v.at(0));
        if (value < INT_MIN || value > INT_MAX) {
            throw UsageError(flag + ": '" + v.at(0) + "' is out of range");
        }
        target = static_cast<int>(value);
    };
}

std::function<void(const std::vector<std::string>&)> store_string(std::string& target) {
    return [&target](const std::vector<std::string>& v) { target = v.at(0); };
}

std::function<void(const std::vector<std::string>&)> store_true(bool& target) {
    return [&target](const std::vector<std::string>&) { target = true; };
}

}  // namespace lidar_refine::cli
