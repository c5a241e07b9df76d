#include "io/text_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

// Closes the descriptor on every path out of read_file_bytes.
class FileDescriptor {
  public:
    explicit FileDescriptor(int fd) : fd_(fd) {}
    ~FileDescriptor() {
        if (fd_ >= 0) ::close(fd_);
    }
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    int get() const { return fd_; }

  private:
    int fd_;
};

[[noreturn]] void throw_open_error(const std::string& path, const char* component,
                                   const char* reason) {
    throw IoError(std::string(component) + ": cannot open '" + path + "': " + reason);
}

std::string_view without_plus(std::string_view token) {
    // from_chars rejects a leading '+', which C's strtod and most writers accept.
    if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') {
        token.remove_prefix(1);
    }
    return token;
}

}  // namespace

std::string read_file_bytes(const std::string& path, const char* component) {
    const FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) throw_open_error(path, component, std::strerror(errno));
    struct stat info {};
    if (::fstat(fd.get(), &info) != 0) throw_open_error(path, component, std::strerror(errno));
    if (S_ISDIR(info.st_mode)) throw_open_error(path, component, "it is a directory");
    // A device or a pipe has no end to read to (/dev/zero would fill the memory).
    if (!S_ISREG(info.st_mode)) {
        throw IoError(std::string(component) + ": '" + path +
                      "' is not a regular file (devices, pipes and sockets are not read)");
    }
    std::string bytes;
    bytes.reserve(static_cast<std::size_t>(info.st_size));
    char chunk[1 << 16];
    for (;;) {
        const ssize_t got = ::read(fd.get(), chunk, sizeof chunk);
        if (got < 0) {
            if (errno == EINTR) continue;
            throw IoError(std::string(component) + ": reading '" + path +
                          "' failed: " + std::strerror(errno));
        }
        if (got == 0) break;
        bytes.append(chunk, static_cast<std::size_t>(got));
    }
    return bytes;
}

bool parse_double(std::string_view token, double& value) {
    token = without_plus(token);
    const char* end = token.data() + token.size();
    const auto result = std::from_chars(token.data(), end, value);
    return result.ec == std::errc() && result.ptr == end;
}

bool parse_float(std::string_view token, float& value) {
    token = without_plus(token);
    const char* end = token.data() + token.size();
    const auto result = std::from_chars(token.data(), end, value);
    return result.ec == std::errc() && result.ptr == end;
}

bool parse_integer(std::string_view token, std::int64_t lo, std::int64_t hi, std::int64_t& value) {
    token = without_plus(token);
    const char* end = token.data() + token.size();
    const auto result = std::from_chars(token.data(), end, value);
    if (result.ec == std::errc() && result.ptr == end) return value >= lo && value <= hi;
    double real = 0.0;
    if (!parse_double(token, real) || !std::isfinite(real) || real != std::floor(real)) {
        return false;
    }
    if (real < static_cast<double>(lo) || real > static_cast<double>(hi)) return false;
    value = static_cast<std::int64_t>(real);
    return true;
}

void append_general(std::string& out, double value, int digits) {
    char buffer[64];
    const auto result =
        std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, digits);
    out.append(buffer, result.ptr);
}

void append_fixed(std::string& out, double value, int decimals) {
    // Fixed notation of 1e308 needs 309 digits before the point.
    char buffer[400];
    const auto result =
        std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
    out.append(buffer, result.ptr);
}

void append_integer(std::string& out, std::int64_t value) {
    char buffer[24];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, result.ptr);
}

std::string_view trim(std::string_view text) {
    const auto is_space = [](char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
    };
    while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
    while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
    return text;
}

std::string quote_token(std::string_view token) {
    constexpr std::size_t kMaxShown = 32;
    std::string shown;
    for (const char c : token.substr(0, kMaxShown)) {
        const auto u = static_cast<unsigned char>(c);
        shown += (u >= 0x20 && u < 0x7f) ? c : '?';
    }
    if (token.size() > kMaxShown) shown += "...";
    return "'" + shown + "'";
}

}  // namespace lidar_refine
