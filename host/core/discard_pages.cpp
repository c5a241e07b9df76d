#include "core/discard_pages.hpp"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace lidar_refine {

void discard_pages(void* begin, std::size_t bytes) {
#if defined(__linux__)
    const long page_size = ::sysconf(_SC_PAGESIZE);
    if (page_size <= 0 || bytes == 0) return;
    const auto page = static_cast<std::uintptr_t>(page_size);
    const auto start = reinterpret_cast<std::uintptr_t>(begin);
    const std::uintptr_t first = (start + page - 1) / page * page;
    const std::uintptr_t last = (start + bytes) / page * page;
    if (last <= first) return;
    // Advice, not a requirement: a refusal leaves the pages resident, which is only slower to
    // give back.
    static_cast<void>(::madvise(reinterpret_cast<void*>(first), last - first, MADV_DONTNEED));
#else
    static_cast<void>(begin);
    static_cast<void>(bytes);
#endif
}

}  // namespace lidar_refine
