#pragma once
// What every fuzz target shares: the input bytes as a file a reader can open (the readers take
// paths), and the rule that the library may refuse an input only with its own exceptions.

#include <cstddef>
#include <cstdint>
#include <string>

namespace lidar_refine::fuzz {

/// Writes `data` to a file of this process named `name` (extension included) in the temporary
/// folder, replacing the previous input, and returns its path.
std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name);

}  // namespace lidar_refine::fuzz

/// The libFuzzer entry, defined by each target.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
