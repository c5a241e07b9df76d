#pragma once
// Helpers for the I/O tests: files written byte by byte, little-endian packing independent of
// the library's own coding, and capture of logged warnings.

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace lidar_refine::testing {

/// Writes `bytes` to `path` as they are (fails the test if it cannot).
void write_file(const std::string& path, const std::string& bytes);

/// Builds a little-endian byte string value by value.
class LittleEndian {
  public:
    template <typename T>
    LittleEndian& put(T value) {
        unsigned char raw[sizeof(T)];
        std::memcpy(raw, &value, sizeof(T));
        if (!host_is_little_endian()) {
            for (std::size_t i = 0; i < sizeof(T) / 2; ++i) {
                std::swap(raw[i], raw[sizeof(T) - 1 - i]);
            }
        }
        bytes_.append(reinterpret_cast<const char*>(raw), sizeof(T));
        return *this;
    }
    const std::string& bytes() const { return bytes_; }

  private:
    static bool host_is_little_endian() {
        const std::uint16_t one = 1;
        unsigned char first = 0;
        std::memcpy(&first, &one, 1);
        return first == 1;
    }
    std::string bytes_;
};

/// Reads a little-endian T at `offset` of `bytes`.
template <typename T>
T get_little_endian(const std::string& bytes, std::size_t offset) {
    unsigned char raw[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) {
        raw[i] = static_cast<unsigned char>(bytes.at(offset + i));
    }
    const std::uint16_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    if (first != 1) {
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    }
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return value;
}

/// Collects the warnings logged while it lives (installs a log sink, restores silence after).
class CapturedWarnings {
  public:
    CapturedWarnings();
    ~CapturedWarnings();
    CapturedWarnings(const CapturedWarnings&) = delete;
    CapturedWarnings& operator=(const CapturedWarnings&) = delete;
    const std::vector<std::string>& messages() const { return *messages_; }

  private:
    // Heap-held so that the sink's pointer stays valid whatever happens to this object.
    std::unique_ptr<std::vector<std::string>> messages_;
};

}  // namespace lidar_refine::testing
