#include "core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>
#include <vector>

namespace lidar_refine {

namespace {

// 0 = no limit on this thread.
thread_local std::size_t thread_limit = 0;

std::size_t configured_thread_count() {
    if (const char* env = std::getenv("LIDAR_REFINE_THREADS")) {
        const long value = std::strtol(env, nullptr, 10);
        if (value > 0) return static_cast<std::size_t>(value);
    }
    return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace

std::size_t host_thread_count() {
    const std::size_t configured = configured_thread_count();
    return thread_limit == 0 ? configured : std::min(configured, thread_limit);
}

ScopedHostThreadLimit::ScopedHostThreadLimit(std::size_t threads) : previous_(thread_limit) {
    thread_limit = std::max<std::size_t>(1, threads);
}

ScopedHostThreadLimit::~ScopedHostThreadLimit() { thread_limit = previous_; }

void parallel_for_chunks(std::size_t count,
                         const std::function<void(std::size_t, std::size_t)>& body) {
    // Small loops are not worth a thread start.
    constexpr std::size_t kMinChunk = 2048;
    const std::size_t threads = std::min(host_thread_count(), (count + kMinChunk - 1) / kMinChunk);
    if (threads <= 1) {
        if (count > 0) body(0, count);
        return;
    }
    std::vector<std::exception_ptr> errors(threads);
    std::vector<std::thread> workers;
    workers.reserve(threads);
    for (std::size_t t = 0; t < threads; ++t) {
        const std::size_t begin = count * t / threads;
        const std::size_t end = count * (t + 1) / threads;
        workers.emplace_back([&, t, begin, end] {
            try {
                body(begin, end);
            } catch (...) {
                errors[t] = std::current_exception();
            }
        });
    }
    for (auto& worker : workers) worker.join();
    for (const auto& error : errors) {
        if (error) std::rethrow_exception(error);
    }
}

void parallel_for_tasks(std::size_t count, const std::function<void(std::size_t)>& task) {
    // Every task runs even after one fails, on one thread as on many, so that the exception
    // re-thrown (the lowest task's) never depends on the scheduling.
    std::atomic<std::size_t> next{0};
    std::vector<std::exception_ptr> errors(count);
    auto work = [&] {
        for (std::size_t t = next++; t < count; t = next++) {
            try {
                task(t);
            } catch (...) {
                errors[t] = std::current_exception();
            }
        }
    };
    const std::size_t threads = std::min(host_thread_count(), count);
    if (threads <= 1) {
        work();
    } else {
        std::vector<std::thread> workers;
        workers.reserve(threads);
        for (std::size_t w = 0; w < threads; ++w) workers.emplace_back(work);
        for (auto& worker : workers) worker.join();
    }
    for (const auto& error : errors) {
        if (error) std::rethrow_exception(error);
    }
}

}  // namespace lidar_refine
