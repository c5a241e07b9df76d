#pragma once
/// @file parallel.hpp
/// The host's one threading primitive.

#include <algorithm>
#include <cstddef>
#include <functional>
#include <vector>

namespace lidar_refine {

/// Number of worker threads host loops use: LIDAR_REFINE_THREADS if set, else all cores; at
/// most the calling thread's ScopedHostThreadLimit while one is alive.
std::size_t host_thread_count();

/// Caps host_thread_count() for the loops the constructing thread starts, until destroyed: a
/// batch running several files at once gives each its share of the cores instead of letting
/// every file start a thread per core. Results never depend on the thread count. Scopes nest;
/// the innermost wins. Not shared with other threads (thread_local).
class ScopedHostThreadLimit {
  public:
    explicit ScopedHostThreadLimit(std::size_t threads);
    ~ScopedHostThreadLimit();
    ScopedHostThreadLimit(const ScopedHostThreadLimit&) = delete;
    ScopedHostThreadLimit& operator=(const ScopedHostThreadLimit&) = delete;

  private:
    std::size_t previous_;
};

/// Runs `body(begin, end)` over [0, count) split into contiguous chunks on host_thread_count()
/// threads. Deterministic as long as `body` writes only to its own range. Exceptions thrown by
/// `body` are re-thrown on the calling thread (the first one, by chunk order).
void parallel_for_chunks(std::size_t count,
                         const std::function<void(std::size_t, std::size_t)>& body);

/// Runs `task(t)` for every t in [0, count) on host_thread_count() threads, each thread taking
/// the next task not yet started: for a few dozen heavy tasks of uneven cost (parallel_for_chunks
/// would run fewer than 2048 items on one thread). Deterministic as long as `task` writes only
/// to task t's own output. Every task runs even when one throws; the lowest task's exception is
/// then re-thrown on the calling thread.
void parallel_for_tasks(std::size_t count, const std::function<void(std::size_t)>& task);

/// Runs `body(i)` for every i in [0, count) on the chunks of parallel_for_chunks: the per-point
/// loop of every pass, which writes only point i's own output.
template <class Body>
void parallel_for_each_point(std::size_t count, const Body& body) {
    parallel_for_chunks(count, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) body(i);
    });
}

/// Sorts `values` by `less` on host_thread_count() threads: a fixed number of pieces (by the
/// size alone) sorted at once, then merged pairwise. Under a total order (or one whose
/// equivalent elements are equal) that is std::sort's result, whatever the thread count.
template <class T, class Less>
void parallel_sort(std::vector<T>& values, const Less& less) {
    constexpr std::size_t kPieceFloor = std::size_t{1} << 16;
    const std::size_t n = values.size();
    std::size_t pieces = 1;
    while (pieces < 8 && n / (2 * pieces) >= kPieceFloor) pieces *= 2;
    const auto bound = [&](std::size_t k) {
        return values.begin() + static_cast<std::ptrdiff_t>(n * k / pieces);
    };
    parallel_for_tasks(pieces, [&](std::size_t k) { std::sort(bound(k), bound(k + 1), less); });
    for (std::size_t width = 1; width < pieces; width *= 2) {
        parallel_for_tasks(pieces / (2 * width), [&](std::size_t pair) {
            const std::size_t k = 2 * width * pair;
            std::inplace_merge(bound(k), bound(k + width), bound(k + 2 * width), less);
        });
    }
}

}  // namespace lidar_refine
