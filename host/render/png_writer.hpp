#pragma once
// PNG encoding with libpng (Debian's libpng-dev): settings fixed and no time stamp, so the same
// picture gives the same bytes on every run.

#include <string>

#include "render/image.hpp"

namespace lidar_refine::render {

/// `image` as the bytes of an 8-bit RGB PNG: zlib level 9, every row filter tried (libpng's
/// choice is deterministic), no tIME or text chunks. Throws IoError if libpng fails.
std::string encode_png(const Image& image);

/// Writes `image` to `path` as encode_png's bytes through a temporary renamed into place
/// (AtomicFile), so the file is complete or absent. Throws IoError naming the file.
void write_png(const std::string& path, const Image& image);

}  // namespace lidar_refine::render
