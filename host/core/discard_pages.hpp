#pragma once
/// @file discard_pages.hpp
/// Handing the memory of a buffer that is about to be freed back to the system piece by piece.

#include <cstddef>

namespace lidar_refine {

/// Returns the whole memory pages inside [begin, begin + bytes) to the system (Linux:
/// madvise(MADV_DONTNEED)); their content is lost (they read as zeros). For a large array being
/// copied elsewhere and freed right after: freeing the copied part as the copy proceeds keeps the
/// two from being resident in full at once. Pages only partly inside the range are kept, so
/// neighbouring allocations are never touched. A no-op elsewhere.
void discard_pages(void* begin, std::size_t bytes);

}  // namespace lidar_refine
