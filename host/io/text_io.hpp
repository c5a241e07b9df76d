#pragma once
// Whole-file reading and locale-independent number text for the PLY and XYZ readers and writers.
// std::from_chars / std::to_chars are used instead of iostreams: they ignore the global locale
// (a German locale must not turn "1.5" into an error) and are several times faster on the
// multi-million-line tiles users feed in.

#include <cstdint>
#include <string>
#include <string_view>

namespace lidar_refine {

/// The whole content of `path`. Throws IoError "<component>: cannot open 'path': <reason>"
/// when the file is missing, is a directory, or cannot be read.
std::string read_file_bytes(const std::string& path, const char* component);

/// Parses the whole of `token` as a double (a leading '+' is accepted). Returns false on
/// text garbage, trailing junk or a value out of double range; nan and inf parse as such.
bool parse_double(std::string_view token, double& value);

/// Parses the whole of `token` as a float, rounding the decimal text once (not via double).
bool parse_float(std::string_view token, float& value);

/// Parses the whole of `token` as an integer in [lo, hi]. Accepts integral decimal text such
/// as "12.0" or "1e2", which some writers emit for integer properties.
bool parse_integer(std::string_view token, std::int64_t lo, std::int64_t hi, std::int64_t& value);

/// Appends `value` with `digits` significant digits (17 round-trips any double, 9 any float).
void append_general(std::string& out, double value, int digits);

/// Appends `value` in fixed notation with `decimals` digits after the point.
void append_fixed(std::string& out, double value, int decimals);

/// Appends an integer in decimal.
void append_integer(std::string& out, std::int64_t value);

/// Splits `text` at ' ', '\t', '\r', '\v' and '\f'; calls `on_token(token)` for each token
/// until it returns false. Returns the number of tokens visited.
template <typename OnToken>
std::size_t for_each_token(std::string_view text, OnToken&& on_token) {
    std::size_t count = 0;
    std::size_t i = 0;
    const std::size_t n = text.size();
    const auto is_space = [](char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
    };
    while (i < n) {
        while (i < n && is_space(text[i])) ++i;
        if (i == n) break;
        const std::size_t start = i;
        while (i < n && !is_space(text[i])) ++i;
        ++count;
        if (!on_token(text.substr(start, i - start))) break;
    }
    return count;
}

/// `text` without leading and trailing whitespace (including '\r' of CRLF files).
std::string_view trim(std::string_view text);

/// A short, printable excerpt of `token` for error messages (at most 32 characters).
std::string quote_token(std::string_view token);

}  // namespace lidar_refine
